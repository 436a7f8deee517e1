"""Figures of the planar 3-RRR robot (Part II): the mechanism, and one leg with its angles (Fig. 13)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.lines import Line2D

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    from ..parallel import Planar3RRR


__all__ = ["Planar3RRRDrawing", "leg_diagram"]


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
    B, E = robot.base_joints[i], robot.elbows(theta)[i]
    P_all = robot.platform_joints(x, y, alpha)
    P = P_all[i]
    t, psi = float(np.asarray(theta)[i]), float(robot.passive_angles(x, y, alpha, theta)[i])
    rho = radius if radius is not None else min(robot.SA, robot.L) / 3
    artists = _leg_links(ax, P_all, B, E, P, leg)
    angles, anchors = _leg_angles(ax, B, E, t, psi, rho, leg)
    artists += angles + _leg_lengths(ax, B, E, P) + _leg_joint_names(ax, B, E, P, leg)
    corners = np.array([B, E, P, *anchors])
    span = np.ptp(corners, axis=0).max()
    lo, hi = corners.min(axis=0) - 0.25 * span, corners.max(axis=0) + 0.25 * span
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    return artists


def _placed(direction):
    """Text alignment that puts a label on the side ``direction`` points to."""
    hx = "left" if direction[0] > 0.3 else "right" if direction[0] < -0.3 else "center"
    vy = "bottom" if direction[1] > 0.3 else "top" if direction[1] < -0.3 else "center"
    return {"ha": hx, "va": vy}


def _leg_links(ax, P_all, B, E, P, leg):
    """The platform (faint), the leg vector P_i - B_i (dashed), the links S_A and L, and the three joints."""
    return [
        ax.fill(*P_all.T, color="tab:blue", alpha=0.08, zorder=0)[0],
        ax.plot(*np.vstack([P_all, P_all[:1]]).T, color="tab:blue", lw=1, alpha=0.4)[0],
        ax.plot([B[0], P[0]], [B[1], P[1]], ls="--", color="tab:green", lw=1.2, label=f"$P_{leg} - B_{leg}$")[0],
        ax.plot([B[0], E[0]], [B[1], E[1]], color="k", lw=3, solid_capstyle="round", label="$S_A$")[0],
        ax.plot([E[0], P[0]], [E[1], P[1]], color="0.45", lw=2.5, solid_capstyle="round", label="$L$")[0],
        ax.plot(*np.array([B, E, P]).T, "o", color="k", ms=5, zorder=3)[0],
    ]


def _leg_angles(ax, B, E, t, psi, rho, leg):
    """The actuated angle theta_i at B_i and the passive angle psi_i at E_i (Eq. 41), from the x axis."""
    artists, anchors = [], []
    for origin, angle, name, colour in ((B, t, rf"\theta_{leg}", "tab:red"), (E, psi, rf"\psi_{leg}", "tab:purple")):
        artists.append(ax.plot([origin[0], origin[0] + 1.6 * rho], [origin[1]] * 2, ls=":", color=colour, lw=1)[0])
        arc = np.linspace(0.0, angle, 60)
        artists.append(ax.plot(origin[0] + rho * np.cos(arc), origin[1] + rho * np.sin(arc), color=colour, lw=1.5)[0])
        # a narrow angle gets its label across the reference line, clear of the link
        where = angle / 2 if abs(angle) >= np.radians(45) else -np.sign(angle) * np.radians(20)
        direction = np.array([np.cos(where), np.sin(where)])
        anchors.append(origin + 1.3 * rho * direction)
        bbox = {"fc": "white", "ec": "none", "alpha": 0.75, "pad": 1}
        text = f"${name} = {np.degrees(angle):.1f}°$"
        artists.append(ax.annotate(text, anchors[-1], color=colour, fontsize=9, bbox=bbox, **_placed(direction)))
    return artists, anchors


def _leg_lengths(ax, B, E, P):
    """The lengths of S_A and L, written along each link on the side away from the other."""
    artists = []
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
    return artists


def _leg_joint_names(ax, B, E, P, leg):
    """B_i, E_i and P_i, each written just outside the leg."""
    away_e = -((B - E) / np.hypot(*(B - E)) + (P - E) / np.hypot(*(P - E)))
    artists = []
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
                **_placed(away),
            )
        )
    return artists
