"""Figures of the arm (Part I): its axes and drawing, workspace views and section, frames, keyframes, manipulability."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import FixedLocator, MaxNLocator
from mpl_toolkits.mplot3d.art3d import Line3D
from mpl_toolkits.mplot3d.axes3d import Axes3D

from ..shapes import arm_reach_box
from .style import _AXIS_COLOURS, LEGEND_PT, line3d

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    from ..lynx import Lynxmotion


__all__ = [
    "ArmDrawing",
    "arm_axes",
    "draw_frame",
    "keyframe_arms",
    "manipulability_plane",
    "workspace_section_view",
    "workspace_views",
]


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
