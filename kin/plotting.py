"""Matplotlib drawings of the mechanisms for the notebooks' static figures (kept out of the maths modules).

Every drawing object creates its artists once and then only moves them
(``set_data_3d``), so the same object serves a figure and an animation. The
geometry comes from :mod:`kin.shapes`, which the panels drawn in the page
(:mod:`kin.widgets`) share; the panels themselves draw no matplotlib.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from matplotlib.animation import FuncAnimation
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Arc
from matplotlib.ticker import FixedLocator, MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3D
from mpl_toolkits.mplot3d.axes3d import Axes3D

from .shapes import arm_reach_box, sphere_wireframe, velocity_ellipse_points

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    from .lynx import Lynxmotion
    from .parallel import Planar3RRR
    from .ppoly import PiecewisePolynomial

__all__ = [
    "ArmDrawing",
    "Planar3RRRDrawing",
    "animate_arm",
    "arm_axes",
    "arm_reach_box",
    "line3d",
    "segments_view",
    "sphere_wireframe",
    "velocity_ellipse_points",
    "workspace_views",
]

_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z of each joint frame
LEGEND_PT = 9.0  # legends and axis labels are at least this size (pt); tick labels one point smaller


def line3d(ax: Axes3D, *args: Any, **kwargs: Any) -> Line3D:
    """``ax.plot(x, y, z, ...)`` for one line, typed as the ``Line3D`` it is."""
    return cast(Line3D, ax.plot(*args, **kwargs)[0])


def arm_axes(
    ax: Axes3D, arm: Lynxmotion, *, view: tuple[float, float] = (25.0, -60.0), zoom: float = 1.05, ticks: int = 4
) -> Axes3D:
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

    def __init__(
        self, ax: Axes3D, arm: Lynxmotion, q: Any = None, *, frames: bool = True, frame_size: float = 60.0, **style: Any
    ) -> None:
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

    def set_visible(self, visible: bool) -> None:
        """Show or hide the whole drawing (a hidden one is neither painted nor named in a legend)."""
        for artist in self.artists:
            artist.set_visible(visible)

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


def workspace_views(
    fig: Figure,
    points: Any,
    *,
    row: int = 0,
    rows: int = 1,
    title: str = "",
    colour: str = "tab:blue",
    size: float = 0.3,
) -> list[Axes]:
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
    ax3.scatter(
        *points.T,
        s=size,  # pyright: ignore[reportArgumentType] (the stub types s as int)
        color=colour,
        alpha=0.4,
        rasterized=True,
        depthshade=False,
    )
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

    def __init__(
        self,
        ax: Axes,
        robot: Planar3RRR,
        *,
        labels: bool = False,
        colour: str = "tab:blue",
        alpha: float = 1.0,
        boundary: bool = False,
    ) -> None:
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
            self.texts = [
                ax.annotate("", (0, 0), xytext=(5, 5), textcoords="offset points", fontsize=8) for _ in range(7)
            ]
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


def leg_diagram(ax, robot, pose, theta, leg=1, *, radius=None):
    r"""One leg of the 3-RRR robot with its angles, drawn from actual numbers (the report's Fig. 13).

    The base joint :math:`B_i`, the actuated link :math:`S_A` at the angle :math:`\theta_i` to the x axis,
    the elbow :math:`E_i`, the passive link :math:`L` at the angle :math:`\psi_i` (Eq. 41), the platform joint
    :math:`P_i`, and the leg vector :math:`P_i - B_i` (dashed), with the platform drawn faintly.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    robot : kin.parallel.Planar3RRR
    pose : (x, y, alpha)
        Platform pose (mm, mm, rad).
    theta : array_like, shape (3,)
        Actuated angles of a working mode of that pose (rad).
    leg : {1, 2, 3}
        Which leg to draw.
    radius : float, optional
        Radius of the angle arcs (mm); default a third of the shorter link.

    Returns
    -------
    list of matplotlib artists

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from kin.parallel import Planar3RRR
    >>> robot = Planar3RRR()
    >>> artists = leg_diagram(Figure().add_subplot(), robot, (0.0, 0.0, 0.0), robot.ik(0.0, 0.0, 0.0), leg=1)
    >>> [a.get_text() for a in artists if hasattr(a, "get_text")][:2]
    ['$\\theta_1 = -43.7°$', '$\\psi_1 = -160.9°$']
    """
    i = int(leg) - 1
    x, y, alpha = pose
    B = robot.base_joints[i]
    E = robot.elbows(theta)[i]
    P_all = robot.platform_joints(x, y, alpha)
    P = P_all[i]
    t, psi = float(np.asarray(theta)[i]), float(robot.passive_angles(x, y, alpha, theta)[i])
    rho = radius if radius is not None else min(robot.SA, robot.L) / 3
    artists = [
        ax.fill(*P_all.T, color="tab:blue", alpha=0.08, zorder=0)[0],
        ax.plot(*np.vstack([P_all, P_all[:1]]).T, color="tab:blue", lw=1, alpha=0.4)[0],
        ax.plot([B[0], P[0]], [B[1], P[1]], ls="--", color="tab:green", lw=1.2, label=f"$P_{leg} - B_{leg}$")[0],
        ax.plot([B[0], E[0]], [B[1], E[1]], color="k", lw=3, solid_capstyle="round", label="$S_A$")[0],
        ax.plot([E[0], P[0]], [E[1], P[1]], color="0.45", lw=2.5, solid_capstyle="round", label="$L$")[0],
        ax.plot(*np.array([B, E, P]).T, "o", color="k", ms=5, zorder=3)[0],
    ]

    def placed(direction):
        """Text alignment that puts a label on the side ``direction`` points to."""
        hx = "left" if direction[0] > 0.3 else "right" if direction[0] < -0.3 else "center"
        vy = "bottom" if direction[1] > 0.3 else "top" if direction[1] < -0.3 else "center"
        return {"ha": hx, "va": vy}

    anchors = [B, E, P]
    for origin, angle, name, colour in ((B, t, rf"\theta_{leg}", "tab:red"), (E, psi, rf"\psi_{leg}", "tab:purple")):
        artists.append(ax.plot([origin[0], origin[0] + 1.6 * rho], [origin[1]] * 2, ls=":", color=colour, lw=1)[0])
        arc = np.linspace(0.0, angle, 60)
        artists.append(ax.plot(origin[0] + rho * np.cos(arc), origin[1] + rho * np.sin(arc), color=colour, lw=1.5)[0])
        # a narrow angle gets its label across the reference line, clear of the link
        where = angle / 2 if abs(angle) >= np.radians(45) else -np.sign(angle) * np.radians(20)
        direction = np.array([np.cos(where), np.sin(where)])
        anchors.append(origin + 1.3 * rho * direction)
        artists.append(
            ax.annotate(
                f"${name} = {np.degrees(angle):.1f}°$",
                anchors[-1],
                color=colour,
                fontsize=9,
                bbox={"fc": "white", "ec": "none", "alpha": 0.75, "pad": 1},
                **placed(direction),
            )
        )
    for a, b, other, name in ((B, E, P, "$S_A$"), (E, P, B, "$L$")):
        d = (b - a) / np.hypot(*(b - a))
        up = np.array([-d[1], d[0]]) * (1 if d[0] >= 0 else -1)  # the upward normal of text written along the link
        side = up if np.dot(up, other - (a + b) / 2) < 0 else -up  # the side away from the other link
        artists.append(
            ax.annotate(
                f"{name} = {np.hypot(*(b - a)):.0f} mm",
                a + 0.62 * (b - a),
                xytext=6 * side,
                textcoords="offset points",
                fontsize=9,
                ha="center",
                va="bottom" if side is up else "top",
                rotation_mode="anchor",
                rotation=np.degrees(np.arctan2(d[1] * np.sign(d[0] or 1), abs(d[0]))),
            )
        )
    away_e = -((B - E) / np.hypot(*(B - E)) + (P - E) / np.hypot(*(P - E)))
    for point, away, name, colour in (
        (B, B - E, f"$B_{leg}$", "tab:red"),
        (E, away_e, f"$E_{leg}$", "k"),
        (P, P - E, f"$P_{leg}$", "tab:blue"),
    ):
        away = away / max(np.hypot(*away), 1e-300)
        artists.append(
            ax.annotate(
                name,
                point,
                xytext=10 * away,
                textcoords="offset points",
                color=colour,
                fontsize=11,
                fontweight="bold",
                **placed(away),
            )
        )
    corners = np.array(anchors)
    span = np.ptp(corners, axis=0).max()
    lo, hi = corners.min(axis=0) - 0.25 * span, corners.max(axis=0) + 0.25 * span
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    return artists


# ---------------------------------------------------------------------------------------------- Part I figures
# (appended by the arm: the exact workspace section, the IK construction of Figs. 4-6, the keyframes of Fig. 7)

__all__ += ["draw_frame", "ik_plane_view", "ik_top_view", "keyframe_arms", "workspace_section_view"]


def workspace_section_view(ax, section, *, points=None, slab=5.0, colour="tab:blue", label="exact boundary", size=0.5):
    """The exact workspace boundary in the XZ plane (both signs of x), over a thin slab of a sampled cloud.

    A solid of revolution is seen in its true shape only in a plane through its axis: the points of
    the cloud with ``|y| < slab`` lie in that plane, and the arcs of
    :meth:`kin.lynx.Lynxmotion.workspace_section` are drawn at ``x = +r`` and ``x = -r`` (its pieces on
    the base axis are inside the solid, not on its surface, and are left out).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    section : kin.lynx.WorkspaceSection
    points : array_like, shape (N, 3), optional
        Positions (mm), e.g. from ``arm.sample_workspace``.
    slab : float
        Half-thickness of the slab about y = 0 (mm).

    Returns
    -------
    list of Line2D
        The boundary lines (x >= 0 and x <= 0).
    """
    if points is not None:
        pts = np.asarray(points, float)
        near = np.abs(pts[:, 1]) < slab
        ax.scatter(
            pts[near, 0],
            pts[near, 2],
            s=size,
            color=colour,
            alpha=0.35,
            rasterized=True,
            label=f"samples with |y| < {slab:g} mm",
        )
    gap = np.full((1, 2), np.nan)
    line = np.vstack([np.vstack([arc.points(0.005), gap]) for arc in section.arcs])
    (right,) = ax.plot(line[:, 0], line[:, 1], color="k", lw=1.4, label=label)
    (left,) = ax.plot(-line[:, 0], line[:, 1], color="k", lw=1.4)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_aspect("equal")
    return [right, left]


def _angle_arc(ax, centre, radius, start, stop, label, *, colour, text_radius=None, fontsize=9):
    """An arc from angle ``start`` to ``stop`` (rad) about ``centre``, labelled at its middle."""
    lo, hi = sorted((start, stop))
    ax.add_patch(
        Arc(centre, 2 * radius, 2 * radius, theta1=np.degrees(lo), theta2=np.degrees(hi), color=colour, lw=1.2)
    )
    mid = 0.5 * (start + stop)
    rt = text_radius if text_radius is not None else radius * 1.25
    return ax.annotate(
        label,
        (centre[0] + rt * np.cos(mid), centre[1] + rt * np.sin(mid)),
        color=colour,
        ha="center",
        va="center",
        fontsize=fontsize,
    )


def ik_top_view(ax, arm, pose):
    """Fig. 6 of the report, from the numbers of one pose: the base angle theta1 seen from above.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    arm : kin.lynx.Lynxmotion
    pose : array_like, shape (5,)
        ``[x, y, z, psi, mu]`` (mm, rad).
    """
    x, y = float(pose[0]), float(pose[1])
    rho, t1 = np.hypot(x, y), np.arctan2(y, x)
    reach = arm.L1 + arm.L2 + arm.L3
    ax.annotate("", (0.35 * reach, 0), (0, 0), arrowprops=dict(arrowstyle="->", color="tab:red"))
    ax.annotate("", (0, 0.35 * reach), (0, 0), arrowprops=dict(arrowstyle="->", color="tab:green"))
    ax.annotate("$X_0$", (0.36 * reach, 0), color="tab:red", va="center")
    ax.annotate("$Y_0$", (0, 0.37 * reach), color="tab:green", ha="center")
    ax.plot([0, x], [0, y], color="0.2", lw=2, label="arm plane, front shoulder")
    ax.plot([0, -0.5 * x], [0, -0.5 * y], color="0.2", lw=1, ls="--", label=r"back shoulder ($\theta_1 + \pi$)")
    ax.plot([x], [y], "x", color="tab:red", ms=9, mew=2, label="target $(P_x, P_y)$")
    ax.plot([x, x], [0, y], color="0.6", lw=0.8, ls=":")
    _angle_arc(
        ax,
        (0, 0),
        0.22 * rho,
        0.0,
        t1,
        rf"$\theta_1 = {np.degrees(t1):.1f}°$",
        colour="tab:blue",
        text_radius=0.32 * rho,
    )
    ax.annotate(
        rf"$\sqrt{{P_x^2 + P_y^2}} = {rho:.1f}$ mm",
        (0.5 * x, 0.5 * y),
        xytext=(-12, 10),
        textcoords="offset points",
        rotation=np.degrees(t1),
        ha="center",
        fontsize=8,
    )
    ax.plot([0], [0], "ko", ms=5)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(r"top view: $\theta_1 = \mathrm{atan2}(P_y, P_x)$ (Fig. 6)")
    ax.legend(loc="lower right", fontsize=7)
    pad = 0.15 * rho
    ax.set_xlim(min(0, x, -0.5 * x) - pad, max(0, x, -0.5 * x) + 2 * pad)
    ax.set_ylim(min(0, y, -0.5 * y) - pad, max(0, y, 0.35 * reach) + 2 * pad)


def ik_plane_view(ax, arm, pose, q):
    """Figs. 4-5 of the report, from the numbers of one solution: the two-link triangle in the arm's plane.

    The shoulder (joint 2), elbow (joint 3) and wrist centre (joint 4) with the angles of Eqs. 10-14
    (theta, alpha, theta_C, theta3 = pi - theta_C, theta2) and the wrist offset L3 along
    (sin psi, -cos psi) from the wrist centre (the corrected Eq. 9).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    arm : kin.lynx.Lynxmotion
    pose : array_like, shape (5,)
        The target ``[x, y, z, psi, mu]`` (mm, rad).
    q : array_like, shape (5,)
        A solution of ``pose`` with the front shoulder (rad).
    """
    d1, L1, L2, L3 = arm.dimensions
    t2, t3, psi = float(q[1]), float(q[2]), float(pose[3])
    S = np.array([0.0, d1])
    E = S + L1 * np.array([np.cos(t2), np.sin(t2)])
    W = E + L2 * np.array([np.cos(t2 + t3), np.sin(t2 + t3)])
    P = W + L3 * np.array([np.sin(psi), -np.cos(psi)])
    theta = np.arctan2(W[1] - S[1], W[0] - S[0])
    ax.plot([0, 0], [0, d1], color="0.5", lw=3, solid_capstyle="butt")
    ax.plot(*np.array([S, E, W]).T, "o-", color="0.2", lw=2.5, ms=5)
    ax.plot(*np.array([W, P]).T, "o-", color="tab:purple", lw=2, ms=4)
    ax.plot(*np.array([S, W]).T, color="tab:orange", lw=1, ls="--")
    ax.plot([S[0], S[0] + 1.1 * np.hypot(*(W - S))], [S[1], S[1]], color="0.6", lw=0.8, ls=":")
    ax.plot(*np.array([E, E + 0.45 * L2 * np.array([np.cos(t2), np.sin(t2)])]).T, color="0.6", lw=0.8, ls=":")
    ax.plot([W[0], W[0]], [W[1], W[1] - 0.8 * max(L3, 0.2 * L2)], color="0.6", lw=0.8, ls=":")
    ax.plot(*P, "x", color="tab:red", ms=9, mew=2)
    for point, name, offset in (
        (S, r"$q_2$", (-8, -12)),
        (E, r"$q_3$", (6, -12)),
        (W, r"$q_4$", (8, 4)),
        (P, "end of chain", (8, -10)),
    ):
        ax.annotate(
            name, point, xytext=offset, textcoords="offset points", fontsize=8, ha="right" if offset[0] < 0 else "left"
        )
    r = 0.18 * L1
    _angle_arc(ax, S, r, 0.0, t2, r"$\theta_2$", colour="tab:blue", text_radius=1.35 * r)
    _angle_arc(ax, S, 2.1 * r, 0.0, theta, r"$\theta$", colour="tab:orange", text_radius=2.45 * r)
    _angle_arc(ax, S, 3.1 * r, theta, t2, r"$\alpha$", colour="tab:green", text_radius=3.5 * r)
    back = t2 + np.pi  # from the elbow: towards the shoulder, and along the forearm
    _angle_arc(
        ax,
        E,
        0.8 * r,
        back,
        t2 + t3 + (2 * np.pi if t3 < 0 and back > t2 + t3 + np.pi else 0.0),
        r"$\theta_C$",
        colour="tab:red",
        text_radius=1.25 * r,
    )
    _angle_arc(ax, E, 1.7 * r, t2, t2 + t3, r"$\theta_3$", colour="tab:blue", text_radius=2.1 * r)
    if L3 > 0:
        label_at = -np.pi / 2 + psi / 2 + (0.9 if psi >= 0 else -0.9)  # beside the link, not on it
        _angle_arc(ax, W, 0.5 * L3, -np.pi / 2, -np.pi / 2 + psi, "", colour="tab:purple")
        ax.annotate(
            r"$\psi$",
            W + 0.55 * L3 * np.array([np.cos(label_at), np.sin(label_at)]),
            color="tab:purple",
            ha="center",
            va="center",
            fontsize=9,
        )
    for a, b, name, side in ((S, E, "$L_1$", -1), (E, W, "$L_2$", 1), (W, P, "$L_3$", 1)):
        if np.hypot(*(b - a)) > 0:
            normal = np.array([-(b - a)[1], (b - a)[0]]) / np.hypot(*(b - a))
            ax.annotate(name, 0.5 * (a + b) + side * 0.07 * L1 * normal, ha="center", va="center", fontsize=9)
    X4, Z4 = W[0], W[1]
    values = "\n".join(
        [
            rf"$X_4 = {X4:.1f}$, $Z_4 - d_1 = {Z4 - d1:.1f}$ mm (Eq. 9, corrected)",
            rf"$\theta = \mathrm{{atan2}}(Z_4 - d_1, X_4) = {np.degrees(theta):.1f}°$ (Eq. 13)",
            rf"$\theta_C = {np.degrees(np.pi - abs(t3)):.1f}°$ (Eqs. 10-11), "
            rf"$\theta_3 = \pi - \theta_C = {np.degrees(t3):.1f}°$ (Eq. 12)",
            rf"$\alpha = \mathrm{{atan2}}(L_2 s\theta_3, L_1 + L_2 c\theta_3) = {np.degrees(abs(theta - t2)):.1f}°$"
            " (Eq. 13)",
            rf"$\theta_2 = \theta {'-' if t3 > 0 else '+'} \alpha = {np.degrees(t2):.1f}°$ (Eq. 14, sign corrected)",
            rf"$\psi = {np.degrees(psi):.1f}°$: $L_3$ along $(\sin\psi, -\cos\psi)$",
        ]
    )
    ax.text(
        0.02,
        0.98,
        values,
        transform=ax.transAxes,
        va="top",
        fontsize=7.5,
        bbox=dict(boxstyle="round", fc="white", ec="0.8", alpha=0.9),
    )
    ax.set_aspect("equal")
    ax.set_xlabel(r"$X$: along the arm's plane, $\sqrt{x^2 + y^2}$ [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(r"arm plane: the triangle of Eqs. 10-14 (Figs. 4-5)")


def draw_frame(ax, T, size=60.0, *, label=None, lw=2.0, alpha=1.0):
    """A coordinate frame (x red, y green, z blue) at the homogeneous transform ``T`` (mm) in 3D axes."""
    T = np.asarray(T, float)
    o = T[:3, 3]
    lines = [
        ax.plot(*np.array([o, o + size * T[:3, k]]).T, color=c, lw=lw, alpha=alpha)[0]
        for k, c in enumerate(_AXIS_COLOURS)
    ]
    if label:
        ax.text(*(o + 1.15 * size * T[:3, 2]), label, fontsize=8)
    return lines


def keyframe_arms(fig, arm, rows, *, targets=None, view=(20, -60)):
    """Fig. 7 of the report: the arm at every keyframe, one row per set of joint solutions.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    arm : kin.lynx.Lynxmotion
    rows : dict of str -> array_like, shape (K, 5)
        Row label and the joint angles (rad) at each keyframe. A pose outside the joint ranges is
        drawn faded, with its theta2 in red in the title.
    targets : array_like, shape (K, 3), optional
        The keyframe positions (mm), marked with a cross.

    Returns
    -------
    ndarray of Axes, shape (len(rows), K)
    """
    labels = list(rows)
    K = len(np.asarray(rows[labels[0]]))
    axes = np.empty((len(labels), K), dtype=object)
    lo, hi = np.degrees(arm.limits[1])
    joints = np.concatenate(
        [arm.transforms(np.asarray(q, float))[..., :3, 3].reshape(-1, 3) for q in rows.values()] + [np.zeros((1, 3))]
    )
    box_lo, box_hi = joints.min(axis=0) - 60.0, joints.max(axis=0) + 60.0
    for i, label in enumerate(labels):
        q = np.asarray(rows[label], float)
        inside = np.atleast_1d(arm.within_limits(q))
        for k in range(K):
            ax = arm_axes(fig.add_subplot(len(labels), K, i * K + k + 1, projection="3d"), arm, view=view)
            ax.set_xlim(box_lo[0], box_hi[0])
            ax.set_ylim(box_lo[1], box_hi[1])
            ax.set_zlim(box_lo[2], box_hi[2])
            ax.set_box_aspect(tuple(box_hi - box_lo))
            for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
                axis.set_major_locator(MaxNLocator(3))
            ax.set_xlabel("x [mm]", labelpad=-6, fontsize=7)
            ax.set_ylabel("y [mm]", labelpad=-6, fontsize=7)
            ax.set_zlabel("z [mm]", labelpad=-6, fontsize=7)
            ax.tick_params(labelsize=6, pad=-3)
            drawing = ArmDrawing(ax, arm, q[k], frame_size=50, color="0.25" if inside[k] else "tab:red")
            drawing.set_alpha(1.0 if inside[k] else 0.55)
            if targets is not None:
                ax.plot(*np.asarray(targets, float)[k, :3, None], "x", color="k", ms=6, mew=1.5)
            t2 = np.degrees(q[k, 1])
            ok = "" if inside[k] else f"\noutside [{lo:g}°, {hi:g}°]"
            ax.set_title(f"K{k}: θ2 = {t2:.1f}°{ok}", fontsize=8, color="k" if inside[k] else "tab:red")
            axes[i, k] = ax
        fig.text(0.005, 1 - (i + 0.5) / len(labels), label, rotation=90, va="center", fontsize=9)
    return axes


# ============================================================================ velocity (issue 12)
__all__ += ["manipulability_plane", "velocity_ellipse_points"]


def manipulability_plane(ax: Axes, arm: Lynxmotion, psi: float, *, n: int = 301) -> Any:
    """Manipulability |det J| over the arm's vertical plane (r, z) for the pitch ``psi``, with the singular loci.

    Each point is solved by :meth:`kin.lynx.Lynxmotion.ik` (elbow up; |det J| is the same for both
    elbows) and coloured by :meth:`kin.lynx.Lynxmotion.manipulability` over ``L1 L2 (L1 + L2 + L3)``
    (dimensionless); unreachable points are blank. The loci where ``det J = 0``: the base axis r = 0,
    and the circles where the wrist centre is ``L1 + L2`` (elbow stretched) or ``|L1 - L2|`` (folded)
    from the shoulder, shifted by the last link ``L3 (sin psi, -cos psi)``.

    Returns
    -------
    QuadMesh
        For a colour bar.
    """
    reach = arm.L1 + arm.L2 + arm.L3
    r = np.linspace(-reach, reach, n)
    z = np.linspace(arm.d1 - reach, arm.d1 + reach, n)
    R, Z = np.meshgrid(r, z)
    poses = np.column_stack([R.ravel(), np.zeros(R.size), Z.ravel(), np.full(R.size, psi), np.zeros(R.size)])
    q = arm.ik(poses)
    m = np.full(R.size, np.nan)
    ok = ~np.isnan(q[:, 0])
    m[ok] = arm.manipulability(q[ok]) / (arm.L1 * arm.L2 * reach)
    mesh = ax.pcolormesh(R, Z, m.reshape(R.shape), shading="auto", cmap="viridis", vmin=0.0)
    # the pose's r is signed along +x: r < 0 is reached with theta1 = pi, where the same loci are mirrored
    t = np.linspace(0.0, 2 * np.pi, 361)
    for sign in (1.0, -1.0):
        centre = np.array([sign * arm.L3 * np.sin(psi), arm.d1 - arm.L3 * np.cos(psi)])
        for radius, style, label in (
            (arm.L1 + arm.L2, "-", "elbow stretched"),
            (abs(arm.L1 - arm.L2), "--", "elbow folded"),
        ):
            kw: dict[str, Any] = {"label": label} if sign > 0 else {}
            if radius > 0:
                x = centre[0] + radius * np.cos(t)
                ax.plot(
                    np.where(sign * x >= 0, x, np.nan),
                    centre[1] + radius * np.sin(t),
                    style,
                    color="tab:red",
                    lw=1.4,
                    **kw,
                )  # each half-plane has its own loci
            else:
                ax.plot(*centre, "o", color="tab:red", ms=5, mfc="none", **kw)
    ax.axvline(0.0, color="tab:orange", lw=1.6, ls=":", label="on the base axis (r = 0)")
    ax.set_xlim(r[0], r[-1])
    ax.set_ylim(z[0], z[-1])
    ax.set_aspect("equal")
    ax.set_xlabel("r [mm] (along the arm's plane)")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"|det J| / (L1 L2 (L1+L2+L3)), ψ = {np.degrees(psi):.0f}°")
    return mesh


# ============================================================================ Part III figures
def segments_view(
    ax: Axes, spline: PiecewisePolynomial, dimension: int = 0, *, label: str = "x", unit: str = "mm", n: int = 60
) -> list[Line2D]:
    """One axis of a piecewise polynomial, each segment in its own colour, its breaks marked (the report's Fig. 15).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    spline : kin.ppoly.PiecewisePolynomial
        Any piecewise polynomial (a :class:`kin.minsnap.MinSnapTrajectory` too).
    dimension : int
        Which coordinate to draw.
    label, unit : str
        The coordinate's name and unit, for the axis label.
    n : int
        Points drawn per segment.

    Returns
    -------
    list of Line2D
        One line per segment, ``p_0 .. p_{M-1}``.

    Examples
    --------
    >>> import matplotlib.figure
    >>> from kin.ppoly import PiecewisePolynomial
    >>> ax = matplotlib.figure.Figure().add_subplot()
    >>> lines = segments_view(ax, PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-0.5]]], [1.0, 2.0]))
    >>> [line.get_label() for line in lines], float(lines[1].get_xdata()[-1])
    (['$p_{0}(t)$', '$p_{1}(t)$'], 3.0)
    """
    breaks = np.asarray(spline.breaks, dtype=float)
    lines: list[Line2D] = []
    for k, (t0, t1) in enumerate(zip(breaks[:-1], breaks[1:])):
        t = np.linspace(t0, t1, n)
        y = spline(t)[:, dimension]
        (line,) = ax.plot(t, y, lw=2, label=f"$p_{{{k}}}(t)$")
        lines.append(line)
    for tb in breaks:
        ax.axvline(tb, color="0.6", lw=0.8, ls="--", zorder=0)
    knots = spline(breaks)[:, dimension]
    ax.plot(breaks, knots, "ko", ms=4, label="waypoints")
    ax.set_xticks(breaks, [f"$t_{{{k}}}$\n{tb:.3g} s" for k, tb in enumerate(breaks)])
    ax.set_xlabel("time t")
    ax.set_ylabel(f"{label} [{unit}]")
    return lines
