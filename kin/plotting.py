"""Matplotlib drawings of the mechanisms (kept out of the maths modules).

Every drawing object creates its artists once and then only moves them
(``set_data_3d``), so the same object serves a static figure, a slider panel
that redraws in place, and an animation. :class:`Blitter` repaints only the
moving artists of a figure over a cached picture of the rest, which is what
lets a panel follow a dragged slider.
"""

from __future__ import annotations

import io
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backend_bases import DrawEvent, Event
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3D
from mpl_toolkits.mplot3d.axes3d import Axes3D

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    from .lynx import Lynxmotion
    from .parallel import Planar3RRR

__all__ = ["ArmDrawing", "Blitter", "MinSnapDrawing", "Planar3RRRDrawing", "WristReach", "arm_axes", "arm_reach_box",
           "figure_png", "legend_of_visible", "line3d", "sphere_wireframe", "workspace_views", "animate_arm"]

_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z of each joint frame
LEGEND_PT = 9.0  # legends and axis labels are at least this size (pt); tick labels one point smaller
Bounds = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]


def line3d(ax: Axes3D, *args: Any, **kwargs: Any) -> Line3D:
    """``ax.plot(x, y, z, ...)`` for one line, typed as the ``Line3D`` it is."""
    return cast(Line3D, ax.plot(*args, **kwargs)[0])


def arm_reach_box(arm: Lynxmotion) -> Bounds:
    """Axis limits ``((x0, x1), (y0, y1), (z0, z1))`` (mm) that hold every pose of ``arm`` and little more.

    The end of the chain stays within ``L1 + L2 + L3`` of the shoulder, which
    sits at height ``d1`` on the base axis. While the shoulder keeps to its
    range (``theta2`` in [0, pi], the upper arm level or above), the lowest
    point is the forearm and wrist hanging from a level upper arm,
    ``d1 - L2 - L3``; a range that lets the upper arm point down opens the
    whole sphere. The floor (z = 0) is always in view.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> arm_reach_box(Lynxmotion())
    ((-750.0, 750.0), (-750.0, 750.0), (-350.0, 850.0))
    """
    reach = float(arm.L1 + arm.L2 + arm.L3)
    low, high = (float(v) for v in arm.limits[1])
    upper_arm_down = low < 0.0 or high > np.pi
    z_low = arm.d1 - (reach if upper_arm_down else arm.L2 + arm.L3)
    return (-reach, reach), (-reach, reach), (float(min(0.0, z_low)), float(arm.d1 + reach))


BOX_3D = (-0.03, 0.0, 0.93, 1.0)  # where a figure's only 3D axes go (figure fractions) with zoom 1.05: all labels in


def arm_axes(ax: Axes3D, arm: Lynxmotion, *, view: tuple[float, float] = (25.0, -60.0), zoom: float = 1.05,
             ticks: int = 4) -> Axes3D:
    """Fixed, labelled 3D axes that hold every pose of ``arm`` (mm), scaled equally and filling the axes.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
    arm : kin.lynx.Lynxmotion
    view : (elev, azim) in degrees
    zoom : float
        How much of the axes area the box fills (matplotlib's ``set_box_aspect`` zoom).
    ticks : int
        At most this many intervals between ticks on each axis, so that the
        labels of a foreshortened axis do not run together.

    Returns
    -------
    Axes3D
        ``ax``, limited to :func:`arm_reach_box`.
    """
    (x0, x1), (y0, y1), (z0, z1) = arm_reach_box(arm)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_zlim(z0, z1)
    ax.set_box_aspect((x1 - x0, y1 - y0, z1 - z0), zoom=zoom)  # pyright: ignore[reportArgumentType] (stub: int)
    for axis, (lo, hi) in zip((ax.xaxis, ax.yaxis, ax.zaxis), ((x0, x1), (y0, y1), (z0, z1))):
        # no tick near either end: there the labels of two axes meet at a corner of the box
        values = MaxNLocator(ticks).tick_values(lo, hi)
        axis.set_major_locator(FixedLocator([v for v in values if lo + 0.1 * (hi - lo) < v < hi - 0.1 * (hi - lo)]))
    ax.tick_params(labelsize=LEGEND_PT - 1, pad=0)
    ax.set_xlabel("x [mm]", fontsize=LEGEND_PT, labelpad=2)
    ax.set_ylabel("y [mm]", fontsize=LEGEND_PT, labelpad=2)
    ax.set_zlabel("z [mm]", fontsize=LEGEND_PT, labelpad=2)
    ax.view_init(*view)
    return ax


class ArmDrawing:
    """The arm as a polyline through its joints, with the joint frames as short axes.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
        Axes to draw in (see :func:`arm_axes`).
    arm : kin.lynx.Lynxmotion
    q : array_like, shape (5,), optional
        Initial joint angles (rad); zeros if omitted.
    frames : bool
        Draw the x (red), y (green), z (blue) axes of frames {1}..{5}.
    frame_size : float
        Length of the drawn frame axes (mm).
    **style
        Passed to the link line (colour, alpha, label, ...).

    Attributes
    ----------
    transforms : ndarray, shape (5, 4, 4)
        The frames {1}..{5} in {0} of the pose last drawn (mm), from ``arm.transforms``.
    """

    def __init__(self, ax: Axes3D, arm: Lynxmotion, q: Any = None, *, frames: bool = True,
                 frame_size: float = 60.0, **style: Any) -> None:
        self.arm = arm
        self.frame_size = frame_size
        style = {"color": "0.25", "lw": 3, "marker": "o", "ms": 5} | style
        self.links = line3d(ax, [], [], [], **style)
        self.frames: list[Line3D] = [line3d(ax, [], [], [], color=c, lw=1.5) for c in _AXIS_COLOURS] if frames else []
        self.transforms = np.tile(np.eye(4), (5, 1, 1))
        self.update(np.zeros(5) if q is None else q)

    @property
    def artists(self) -> list[Line3D]:
        """Every artist this drawing moves."""
        return [self.links, *self.frames]

    def joint_points(self, q: Any) -> np.ndarray:
        """Base, joint origins and end of the chain, shape (6, 3) (mm)."""
        T = np.asarray(self.arm.transforms(q), float)
        return np.vstack([np.zeros(3), T[:, :3, 3]])

    def set_alpha(self, alpha: float) -> None:
        """Fade the whole drawing (0 transparent .. 1 opaque), e.g. to show a pose that is not valid."""
        for artist in self.artists:
            artist.set_alpha(alpha)

    def update(self, q: Any) -> list[Line3D]:
        """Move the drawing to joint angles ``q`` (rad); returns the changed artists."""
        T = np.asarray(self.arm.transforms(q), float)
        self.transforms = T
        pts = np.vstack([np.zeros(3), T[:, :3, 3]])
        self.links.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        origins = T[:, :3, 3]
        for k, line in enumerate(self.frames):
            tips = origins + self.frame_size * T[:, :3, k]
            seg = np.stack([origins, tips, np.full_like(origins, np.nan)], axis=1).reshape(-1, 3)
            line.set_data_3d(seg[:, 0], seg[:, 1], seg[:, 2])
        return self.artists


class WristReach:
    """Where the wrist centre can be: circles about the shoulder in the arm's vertical plane.

    The outer circle has radius ``L1 + L2``; the inner one, radius ``|L1 - L2|``,
    is drawn (and named in a legend) only when that radius is not zero.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.Axes3D
    arm : kin.lynx.Lynxmotion
    samples : int
        Points per circle.
    """

    def __init__(self, ax: Axes3D, arm: Lynxmotion, *, samples: int = 121) -> None:
        self.arm = arm
        self._angles = np.linspace(0.0, 2.0 * np.pi, samples)
        outer = line3d(ax, [], [], [], ls="--", lw=1.2, color="tab:orange", label="wrist reach L1 + L2")
        self.lines: list[Line3D] = [outer]
        self.radii = [float(arm.L1 + arm.L2)]
        inner = abs(float(arm.L1 - arm.L2))
        if inner > 1e-9 * self.radii[0]:  # a circle of radius 0 is a point: neither drawn nor listed
            self.lines.append(line3d(ax, [], [], [], ls=":", lw=1.2, color="tab:purple", label="wrist reach |L1 - L2|"))
            self.radii.append(inner)

    def update(self, x: float, y: float, shoulder: str = "front") -> list[Line3D]:
        """Put the circles in the vertical plane through the base axis and ``(x, y)`` (mm), on that shoulder's side."""
        azimuth = np.arctan2(y, x) + (np.pi if shoulder == "back" else 0.0)
        for line, radius in zip(self.lines, self.radii):
            u, v = radius * np.cos(self._angles), radius * np.sin(self._angles)
            line.set_data_3d(u * np.cos(azimuth), u * np.sin(azimuth), self.arm.d1 + v)
        return self.lines


def workspace_views(fig: Figure, points: Any, *, row: int = 0, rows: int = 1, title: str = "",
                    colour: str = "tab:blue", size: float = 0.3) -> list[Axes]:
    """A 3D point cloud and its XZ, XY and YZ views in one row of ``fig`` (report Fig. 3).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    points : array_like, shape (N, 3)
        Positions (mm).
    row, rows : int
        Which row of a ``rows`` x 4 grid to fill.
    title : str
        Put before each panel title.

    Returns
    -------
    list of Axes
    """
    points = np.asarray(points)
    ax3 = fig.add_subplot(rows, 4, 4 * row + 1, projection="3d")
    assert isinstance(ax3, Axes3D)
    axes: list[Axes] = [ax3]
    ax3.scatter(*points.T, s=size, color=colour, alpha=0.4, rasterized=True,  # pyright: ignore[reportArgumentType]
                depthshade=False)  # (the stub types s as int)
    ax3.set_xlabel("x [mm]")
    ax3.set_ylabel("y [mm]")
    ax3.set_zlabel("z [mm]")
    ax3.set_title(f"{title}3D")
    for k, (i, j, name) in enumerate([(0, 2, "XZ"), (0, 1, "XY"), (1, 2, "YZ")], start=2):
        ax = fig.add_subplot(rows, 4, 4 * row + k)
        ax.scatter(points[:, i], points[:, j], s=size, color=colour, alpha=0.3, rasterized=True)
        ax.set_xlabel(f"{'xyz'[i]} [mm]")
        ax.set_ylabel(f"{'xyz'[j]} [mm]")
        ax.set_aspect("equal")
        ax.set_title(f"{title}{name} plane")
        axes.append(ax)
    return axes


class Planar3RRRDrawing:
    """The 3-RRR robot in the plane: base, platform, and each leg B_i -> E_i -> P_i.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    robot : kin.parallel.Planar3RRR
    labels : bool
        Name the joints and frames (B_i, E_i, P_i, {B}, {C}).
    boundary : bool
        Also draw a line for the workspace boundary (see :meth:`set_boundary`).
    """

    def __init__(self, ax: Axes, robot: Planar3RRR, *, labels: bool = False, colour: str = "tab:blue",
                 alpha: float = 1.0, boundary: bool = False) -> None:
        self.robot = robot
        self.boundary: Line2D | None = None
        if boundary:
            (self.boundary,) = ax.plot([], [], color="tab:green", lw=1, label="workspace for this alpha")
        B = robot.base_joints
        ax.fill(*B.T, color="0.85", zorder=0)
        ax.plot(*np.vstack([B, B[:1]]).T, color="tab:red", lw=2, label="base")
        ax.plot(0, 0, "r+", ms=10)
        self._alpha = alpha
        (self.platform,) = ax.fill([0, 0, 0], [0, 0, 0], color=colour, alpha=0.25 * alpha, zorder=1)
        (self.outline,) = ax.plot([], [], color=colour, lw=2, alpha=alpha, label="platform")
        (self.actuated,) = ax.plot([], [], color="k", lw=3, alpha=alpha, solid_capstyle="round", label="S_A")
        (self.passive,) = ax.plot([], [], color="0.45", lw=2, alpha=alpha, label="L")
        (self.joints,) = ax.plot([], [], "o", color="k", ms=4, alpha=alpha)
        (self.centre,) = ax.plot([], [], "+", color=colour, ms=10, alpha=alpha)
        self.texts = []
        if labels:
            for i, b in enumerate(B, start=1):
                ax.annotate(f"$B_{i}$", b, xytext=(6, -10), textcoords="offset points", color="tab:red")
            ax.annotate("{B}", (0, 0), xytext=(6, -12), textcoords="offset points", color="tab:red")
            self.texts = [ax.annotate("", (0, 0), xytext=(5, 5), textcoords="offset points", fontsize=8)
                          for _ in range(7)]
        ax.set_aspect("equal")
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")

    @property
    def artists(self) -> list[Artist]:
        """Every artist :meth:`update`, :meth:`set_boundary` and :meth:`set_alpha` change."""
        moving: list[Artist] = [self.platform, self.outline, self.actuated, self.passive, self.joints, self.centre]
        return moving + ([self.boundary] if self.boundary is not None else []) + list(self.texts)

    def set_alpha(self, alpha: float) -> None:
        """Fade the mechanism (0 transparent .. 1 opaque), e.g. for a pose that cannot be reached."""
        self.platform.set_alpha(0.25 * alpha * self._alpha)
        for artist in (self.outline, self.actuated, self.passive, self.joints, self.centre):
            artist.set_alpha(alpha * self._alpha)

    def set_boundary(self, loops: Sequence[np.ndarray]) -> None:
        """Draw closed loops (each shape (n, 2), mm) as the workspace boundary, e.g. from ``workspace_boundary``."""
        if self.boundary is None:
            raise ValueError("this drawing was made without a boundary line: pass boundary=True")
        gap = np.full((1, 2), np.nan)
        pts = np.vstack([np.vstack([lp, gap]) for lp in loops]) if len(loops) else np.empty((0, 2))
        self.boundary.set_data(pts[:, 0], pts[:, 1])

    def update(self, x: float, y: float, alpha: float, theta: Any) -> list[Artist]:
        """Draw the pose ``(x, y, alpha)`` (mm, mm, rad) with actuated angles ``theta`` (rad, shape (3,))."""
        P = self.robot.platform_joints(x, y, alpha)
        E = self.robot.elbows(theta)
        B = self.robot.base_joints
        nan = np.full((3, 2), np.nan)
        self.platform.set_xy(P)
        self.outline.set_data(*np.vstack([P, P[:1]]).T)
        self.actuated.set_data(*np.stack([B, E, nan], axis=1).reshape(-1, 2).T)
        self.passive.set_data(*np.stack([E, P, nan], axis=1).reshape(-1, 2).T)
        self.joints.set_data(*np.vstack([B, E, P]).T)
        self.centre.set_data([x], [y])
        if self.texts:
            names = [f"$E_{i}$" for i in (1, 2, 3)] + [f"$P_{i}$" for i in (1, 2, 3)] + ["{C}"]
            for t, name, xy in zip(self.texts, names, [*E, *P, (x, y)]):
                t.set_text(name)
                t.xy = tuple(xy)  # pyright: ignore[reportAttributeAccessIssue] (the annotated point; no setter)
        return [self.platform, self.outline, self.actuated, self.passive, self.joints, self.centre]


def sphere_wireframe(centre: Any, radius: float, n: int = 12) -> np.ndarray:
    """Points of a wireframe sphere as one polyline with NaN breaks, shape (M, 3) (mm)."""
    c = np.asarray(centre, float)
    u = np.linspace(0, 2 * np.pi, 4 * n + 1)
    rings = []
    for lat in np.linspace(-np.pi / 2, np.pi / 2, n + 1)[1:-1]:  # parallels
        rings.append(np.column_stack([np.cos(lat) * np.cos(u), np.cos(lat) * np.sin(u), np.full_like(u, np.sin(lat))]))
    v = np.linspace(-np.pi / 2, np.pi / 2, 2 * n + 1)
    for lon in np.linspace(0, np.pi, n // 2 + 1)[:-1]:  # meridians (full circles)
        ring = np.column_stack([np.cos(v) * np.cos(lon), np.cos(v) * np.sin(lon), np.sin(v)])
        rings.append(np.vstack([ring, (ring * [-1, -1, 1])[::-1]]))
    gap = np.full((1, 3), np.nan)
    return c + radius * np.vstack([np.vstack([r, gap]) for r in rings])


class MinSnapDrawing:
    """Position, velocity and acceleration against time, one axes each, a line per axis of space.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    names : str
        One letter per dimension (``"xyz"``).
    units : str
        Unit of position (``"mm"``).

    Attributes
    ----------
    axes : list of 3 Axes
    lines : list of 3 lists of Line2D
        ``lines[nu][i]``: derivative ``nu`` (0 position, 1 velocity, 2 acceleration) of dimension ``i``.
    marks : Line2D
        The waypoints on the position axes.
    peak_speed : float
        The largest speed ``|p'(t)|`` among the drawn samples (mm/s).
    """

    colours = ("tab:red", "tab:green", "tab:cyan")

    def __init__(self, fig: Figure, names: str = "xyz", units: str = "mm") -> None:
        self.axes: list[Axes] = [fig.add_subplot(3, 1, i + 1) for i in range(3)]
        self.lines: list[list[Line2D]] = [[ax.plot([], [], color=c, label=n)[0] for c, n in zip(self.colours, names)]
                                          for ax in self.axes]
        (self.marks,) = self.axes[0].plot([], [], "ks", ms=4, label="waypoints")
        for ax, label in zip(self.axes, (f"position [{units}]", f"velocity [{units}/s]", f"acceleration [{units}/s²]")):
            ax.set_ylabel(label, fontsize=LEGEND_PT)
            ax.tick_params(labelsize=LEGEND_PT - 1)
            ax.grid(True)
        for ax in self.axes[:-1]:
            ax.tick_params(labelbottom=False)
        self.axes[0].legend(fontsize=LEGEND_PT, ncol=len(names) + 1, loc="upper right")
        self.axes[-1].set_xlabel("t [s]", fontsize=LEGEND_PT)
        self.peak_speed = float("nan")
        self._fitted = False

    @property
    def artists(self) -> list[Line2D]:
        """Every artist :meth:`update` moves."""
        return [line for row in self.lines for line in row] + [self.marks]

    def set_alpha(self, alpha: float) -> None:
        """Fade the curves, e.g. while they show a trajectory that is no longer the current one."""
        for artist in self.artists:
            artist.set_alpha(alpha)

    def update(self, t: np.ndarray, values: Sequence[np.ndarray], breaks: np.ndarray, waypoints: np.ndarray, *,
               tight: bool = True) -> bool:
        """Draw the curves ``values[nu]`` (shape (N, D)) at times ``t`` (s) and the waypoints at ``breaks``.

        A vertical limit moves only when a curve leaves its axes (then with
        headroom, so that a drag mostly repaints the curves alone) or, with
        ``tight``, when the curves fill less than half of it. Returns whether
        any limit changed, i.e. whether the axes themselves must be drawn again.
        """
        changed = False
        for ax, lines, data in zip(self.axes, self.lines, values):
            for i, line in enumerate(lines):
                line.set_data(t, data[:, i])
            lo, hi = float(np.min(data)), float(np.max(data))
            if ax is self.axes[0]:
                lo, hi = min(lo, float(np.min(waypoints))), max(hi, float(np.max(waypoints)))
            spread = hi - lo if hi > lo else max(1.0, abs(hi))
            old = ax.get_ylim()
            out = lo < old[0] or hi > old[1]
            loose = tight and spread < 0.5 * (old[1] - old[0])
            if out or loose or not self._fitted:
                pad = (0.08 if tight or not self._fitted else 0.25) * spread
                ax.set_ylim(lo - pad, hi + pad)
                changed = True
            if not np.allclose(ax.get_xlim(), (t[0], t[-1]), rtol=1e-9, atol=1e-12):
                ax.set_xlim(t[0], t[-1])
                changed = True
        self._fitted = True
        self.marks.set_data(breaks, waypoints[:, 0])
        self.peak_speed = float(np.max(np.linalg.norm(values[1], axis=1)))
        return changed


class Blitter:
    """Redraw a figure fast: repaint only its moving artists over a cached picture of everything else.

    The artists are marked animated, so a full draw of the figure (a panel's
    first picture, a rotated 3D view, ``savefig``) leaves them out; a
    ``draw_event`` hook then caches the picture and paints the artists on
    top, so every full draw still shows them. :meth:`blit` restores the
    cached picture, paints the artists in their new state and hands the
    pixels to the canvas (ipympl sends the changed pixels to the browser).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        On an Agg-based canvas (Agg, ipympl).
    artists : iterable of Artist
        The artists that move; painted in this order, after everything else.
    """

    def __init__(self, fig: Figure, artists: Iterable[Artist]) -> None:
        self.fig = fig
        self.artists = list(artists)
        for artist in self.artists:
            artist.set_animated(True)
        self._background: Any = None
        self._key: tuple[int, int, float] | None = None
        self.fig.canvas.mpl_connect("draw_event", self._on_draw)

    def swap(self, old: Artist | None, new: Artist | None) -> None:
        """Move ``new`` instead of ``old`` (either may be None): e.g. a legend made again for what is shown."""
        if old is not None and old in self.artists:
            self.artists.remove(old)
        if new is not None:
            new.set_animated(True)
            self.artists.append(new)

    def _canvas_key(self) -> tuple[int, int, float]:
        w, h = self.fig.canvas.get_width_height(physical=True)
        return int(w), int(h), float(self.fig.dpi)

    def _on_draw(self, event: Event) -> None:
        assert isinstance(event, DrawEvent)
        canvas = self.fig.canvas
        if isinstance(canvas, FigureCanvasAgg) and event.renderer is getattr(canvas, "renderer", None):
            self._background = canvas.copy_from_bbox(self.fig.bbox)
            self._key = self._canvas_key()
        self._paint(event.renderer)

    def _paint(self, renderer: Any) -> None:
        for artist in self.artists:
            if artist.get_visible():
                artist.draw(renderer)

    def blit(self, *, push: bool = True) -> bool:
        """Repaint the moving artists over the cached picture; False (nothing done) if there is none yet.

        With ``push`` (the default) the canvas is then told (``canvas.blit``), which is what sends the
        picture to a browser; without, only the canvas's pixel buffer changes (for timing).
        """
        canvas = self.fig.canvas
        if (self._background is None or not isinstance(canvas, FigureCanvasAgg)
                or self._key != self._canvas_key()):
            return False
        canvas.restore_region(self._background)
        self._paint(canvas.get_renderer())
        if push:
            canvas.blit(self.fig.bbox)
        return True


def legend_of_visible(ax: Axes, artists: Sequence[Artist], **kwargs: Any) -> Legend | None:
    """A legend that names only the artists that can be seen (visible, with data, not fully transparent).

    Returns the legend, or None (and no legend) when none of ``artists`` can be seen.
    """
    def seen(artist: Artist) -> bool:
        if not artist.get_visible() or (artist.get_alpha() == 0):
            return False
        if isinstance(artist, Line3D):
            data = np.column_stack([np.asarray(c, float).ravel() for c in artist.get_data_3d()])
        elif isinstance(artist, Line2D):
            data = np.asarray(artist.get_xydata(), float)
        else:
            return True
        return bool(data.size) and bool(np.isfinite(data).all(axis=1).any())

    handles = [a for a in artists if seen(a) and not str(a.get_label()).startswith("_")]
    old = ax.get_legend()
    if old is not None:
        old.remove()
    if not handles:
        return None
    kwargs = {"fontsize": LEGEND_PT} | kwargs
    return ax.legend(handles=handles, **kwargs)


def figure_png(fig: Figure, dpi: float | None = None) -> bytes:
    """The figure as PNG bytes (a full draw: every artist, animated ones included through a :class:`Blitter`)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi if dpi is not None else fig.dpi)
    return buf.getvalue()


def animate_arm(arm, trajectory, frames=30, figsize=(4.2, 3.8), dpi=60):
    """A matplotlib animation of the arm along a trajectory (embed with ``to_jshtml()``).

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    trajectory : kin.trajectory.Trajectory
    frames : int
        Number of frames, evenly spaced in time.

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    from matplotlib.animation import FuncAnimation
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    ax = arm_axes(fig.add_subplot(projection="3d"), arm)
    ax.plot(*trajectory.p.T, color="tab:green", lw=1)
    drawing = ArmDrawing(ax, arm, trajectory.q[0], frame_size=40)
    title = ax.set_title("")
    idx = np.unique(np.linspace(0, len(trajectory.t) - 1, frames).round().astype(int))

    def step(i):
        title.set_text(f"{trajectory.name}: t = {trajectory.t[i]:.2f} s")
        return drawing.update(trajectory.q[i]) + [title]

    return FuncAnimation(fig, step, frames=idx, interval=120, blit=False)
