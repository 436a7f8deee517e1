"""The IK construction of the report's Figs. 4-6 drawn from the numbers of one solution."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from matplotlib.patches import Arc

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    pass


__all__ = ["ik_plane_view", "ik_top_view"]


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

    The shoulder (joint 2), elbow (joint 3) and wrist centre (joint 4) with the angles of Eq. 10 to Eq. 14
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
    P = W + L3 * np.array([np.sin(psi), -np.cos(psi)])  # Eq. 9, corrected: the wrist offset along (sin, -cos)
    theta = np.arctan2(W[1] - S[1], W[0] - S[0])  # Eq. 13
    _plane_links(ax, arm, S, E, W, P, t2)
    _plane_angles(ax, arm, S, E, W, t2, t3, psi, theta)
    ax.text(
        0.02,
        0.98,
        _plane_values(d1, W, t2, t3, psi, theta),
        transform=ax.transAxes,
        va="top",
        fontsize=7.5,
        bbox=dict(boxstyle="round", fc="white", ec="0.8", alpha=0.9),
    )
    ax.set_aspect("equal")
    ax.set_xlabel(r"$X$: along the arm's plane, $\sqrt{x^2 + y^2}$ [mm]")
    ax.set_ylabel("z [mm]")
    ax.set_title(r"arm plane: the triangle of Eqs. 10 to 14 (Figs. 4-5)")


def _plane_links(ax, arm, S, E, W, P, t2):
    """The base, the links L1, L2 (and L3 to the end of the chain), the line S-W, and the joints' names."""
    d1, L1, L2, L3 = arm.dimensions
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
    for a, b, name, side in ((S, E, "$L_1$", -1), (E, W, "$L_2$", 1), (W, P, "$L_3$", 1)):
        if np.hypot(*(b - a)) > 0:
            normal = np.array([-(b - a)[1], (b - a)[0]]) / np.hypot(*(b - a))
            ax.annotate(name, 0.5 * (a + b) + side * 0.07 * L1 * normal, ha="center", va="center", fontsize=9)


def _plane_angles(ax, arm, S, E, W, t2, t3, psi, theta):
    """The arcs of theta2, theta and alpha at the shoulder, theta_C and theta3 at the elbow, psi at the wrist."""
    L1, L3 = arm.L1, arm.L3
    r = 0.18 * L1
    _angle_arc(ax, S, r, 0.0, t2, r"$\theta_2$", colour="tab:blue", text_radius=1.35 * r)
    _angle_arc(ax, S, 2.1 * r, 0.0, theta, r"$\theta$", colour="tab:orange", text_radius=2.45 * r)
    _angle_arc(ax, S, 3.1 * r, theta, t2, r"$\alpha$", colour="tab:green", text_radius=3.5 * r)
    back = t2 + np.pi  # from the elbow: towards the shoulder, and along the forearm
    stop = t2 + t3 + (2 * np.pi if t3 < 0 and back > t2 + t3 + np.pi else 0.0)
    _angle_arc(ax, E, 0.8 * r, back, stop, r"$\theta_C$", colour="tab:red", text_radius=1.25 * r)
    _angle_arc(ax, E, 1.7 * r, t2, t2 + t3, r"$\theta_3$", colour="tab:blue", text_radius=2.1 * r)
    if L3 > 0:
        label_at = -np.pi / 2 + psi / 2 + (0.9 if psi >= 0 else -0.9)  # beside the link, not on it
        _angle_arc(ax, W, 0.5 * L3, -np.pi / 2, -np.pi / 2 + psi, "", colour="tab:purple")
        where = W + 0.55 * L3 * np.array([np.cos(label_at), np.sin(label_at)])
        ax.annotate(r"$\psi$", where, color="tab:purple", ha="center", va="center", fontsize=9)


def _plane_values(d1, W, t2, t3, psi, theta):
    """The numbers of each step, with the report's equation for it (Eq. 9 to Eq. 14)."""
    X4, Z4 = W[0], W[1]
    return "\n".join(
        [
            rf"$X_4 = {X4:.1f}$, $Z_4 - d_1 = {Z4 - d1:.1f}$ mm (Eq. 9, corrected)",
            rf"$\theta = \mathrm{{atan2}}(Z_4 - d_1, X_4) = {np.degrees(theta):.1f}°$ (Eq. 13)",
            rf"$\theta_C = {np.degrees(np.pi - abs(t3)):.1f}°$ (Eq. 10, Eq. 11), "
            rf"$\theta_3 = \pi - \theta_C = {np.degrees(t3):.1f}°$ (Eq. 12)",
            rf"$\alpha = \mathrm{{atan2}}(L_2 s\theta_3, L_1 + L_2 c\theta_3) = {np.degrees(abs(theta - t2)):.1f}°$"
            " (Eq. 13)",
            rf"$\theta_2 = \theta {'-' if t3 > 0 else '+'} \alpha = {np.degrees(t2):.1f}°$ (Eq. 14, sign corrected)",
            rf"$\psi = {np.degrees(psi):.1f}°$: $L_3$ along $(\sin\psi, -\cos\psi)$",
        ]
    )
