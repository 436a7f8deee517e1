"""The arm moving along a trajectory, as a matplotlib animation that plays offline in a saved notebook."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from .arm import ArmDrawing, arm_axes

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    pass


__all__ = ["animate_arm", "offline_jshtml"]


def animate_arm(arm, trajectory, frames=30, figsize=(4.2, 3.8), dpi=100, *, interval=120):
    """A matplotlib animation of the arm along a trajectory (embed with :func:`offline_jshtml`).

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    trajectory : kin.trajectory.Trajectory
    frames : int
        Number of frames (at least 2), evenly spaced in time (each the nearest sample).
    figsize : (float, float)
        Figure size (in).
    dpi : float
        Resolution of the frames (dots per inch), at least 100 for a readable figure.
    interval : float
        Delay between frames (ms).

    Returns
    -------
    matplotlib.animation.FuncAnimation

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> from kin.trajectory import free_motion, keyframe_joints
    >>> arm = Lynxmotion(L3=0.0)
    >>> animation = animate_arm(arm, free_motion(arm, keyframe_joints(arm, TABLE2), dt=0.1), frames=3)
    >>> len(list(animation.new_frame_seq())), offline_jshtml(animation).count("<img id=")
    (3, 1)
    """
    if not isinstance(frames, (int, np.integer)) or isinstance(frames, bool) or frames < 2:
        raise ValueError(f"frames must be an integer >= 2, got {frames!r}")

    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    ax = arm_axes(fig.add_subplot(projection="3d"), arm)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # a small figure: few ticks, so their labels do not overlap
        axis.set_major_locator(MaxNLocator(4))
    ax.tick_params(labelsize=7)
    ax.plot(*trajectory.p.T, color="tab:green", lw=1)
    drawing = ArmDrawing(ax, arm, trajectory.q[0], frame_size=40)
    title = ax.set_title("", fontsize=9)
    times = np.linspace(trajectory.t[0], trajectory.t[-1], int(frames))
    idx = [trajectory.at(time) for time in times]

    def step(i):
        title.set_text(f"{trajectory.name}\nt = {trajectory.t[i]:.2f} s")
        return drawing.update(trajectory.q[i]) + [title]

    return FuncAnimation(fig, step, frames=idx, interval=interval, blit=False)


#: The player's Font Awesome icons, as characters that every font has (no stylesheet to fetch).
_PLAYER_ICONS = {
    "fa fa-minus": "\u2212",
    "fa fa-fast-backward": "\u23ee",
    "fa fa-step-backward": "\u25c1|",
    "fa fa-play fa-flip-horizontal": "\u25c0",
    "fa fa-pause": "\u2016",
    "fa fa-play": "\u25b6",
    "fa fa-step-forward": "|\u25b7",
    "fa fa-fast-forward": "\u23ed",
    "fa fa-plus": "+",
}


def offline_jshtml(animation, **kwargs):
    """The animation as matplotlib's JavaScript player, with controls that need no network.

    ``animation.to_jshtml(**kwargs)`` links Font Awesome's stylesheet from a CDN for the icons of
    its buttons; offline (or behind a firewall) the buttons are blank. This removes the link and
    writes each icon as a plain character (the buttons keep their titles and labels).

    Parameters
    ----------
    animation : matplotlib.animation.Animation
    **kwargs
        Passed to ``to_jshtml`` (``fps``, ``embed_frames``, ``default_mode``).

    Returns
    -------
    str
        HTML, e.g. for ``IPython.display.HTML``.

    Examples
    --------
    >>> from matplotlib.animation import FuncAnimation
    >>> from matplotlib.figure import Figure
    >>> fig = Figure(figsize=(1, 1), dpi=100)
    >>> line, = fig.add_subplot().plot([0, 1], [0, 1])
    >>> html = offline_jshtml(FuncAnimation(fig, lambda i: [line], frames=2))
    >>> "http" in html, 'class="fa' in html, "\u25b6" in html
    (False, False, True)
    """
    html = animation.to_jshtml(**kwargs)
    html = re.sub(r"<link[^>]*font-awesome[^>]*>", "", html, flags=re.S)
    for css, text in _PLAYER_ICONS.items():
        html = html.replace(f'<i class="{css}"></i>', f'<span aria-hidden="true">{text}</span>')
    if "http" in html or 'class="fa' in html:  # pragma: no cover - a matplotlib whose player changed
        raise RuntimeError("the animation player still refers to web resources: update kin.plotting._PLAYER_ICONS")
    return html
