"""The shapes that figures and panels draw, as arrays of points in millimetres (numpy only, no plotting).

Both the static matplotlib figures (:mod:`kin.plotting`) and the panels drawn in
the browser (:mod:`kin.widgets`) take their geometry from here, so a figure and
a panel of the same thing cannot disagree. A polyline is an array of shape
``(n, 2)`` or ``(n, 3)``; a row of NaN breaks it into pieces.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .lynx import Lynxmotion

__all__ = [
    "ELLIPSE_SECONDS",
    "Bounds",
    "arm_reach_box",
    "chain_points",
    "frame_axes",
    "joined",
    "section_outline",
    "sphere_wireframe",
    "velocity_ellipse_points",
    "wrist_reach",
]

Bounds = tuple[tuple[float, float], tuple[float, float], tuple[float, float]]
#: The velocity ellipse is drawn as the distance (mm) moved in this time (s).
ELLIPSE_SECONDS = 0.25


def joined(pieces: Sequence[np.ndarray], dim: int) -> np.ndarray:
    """Polylines ``pieces`` (each shape (n, dim)) as one polyline with a NaN row between them."""
    gap = np.full((1, dim), np.nan)
    if not len(pieces):
        return np.empty((0, dim))
    return np.vstack([np.vstack([np.asarray(p, float), gap]) for p in pieces])[:-1]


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


def chain_points(transforms: np.ndarray) -> np.ndarray:
    """The base and the origins of frames {1}..{5} (the end of the chain), shape (6, 3) (mm).

    ``transforms`` is ``arm.transforms(q)``, shape (5, 4, 4) (Eq. 3).

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> arm = Lynxmotion()
    >>> chain_points(arm.transforms([0, np.pi / 2, 0, 0, 0]))[:, 2].tolist()
    [0.0, 100.0, 100.0, 400.0, 700.0, 700.0]
    """
    T = np.asarray(transforms, float)
    return np.vstack([np.zeros(3), T[:, :3, 3]])


def frame_axes(transforms: np.ndarray, size: float) -> list[np.ndarray]:
    """The x, y and z axes of each frame as segments of length ``size`` (mm) from its origin.

    Returns three polylines (x, y, z), each shape (3 * n_frames, 3): origin, tip, a NaN row.
    """
    T = np.asarray(transforms, float)
    origins = T[:, :3, 3]
    out = []
    for k in range(3):
        tips = origins + size * T[:, :3, k]
        out.append(np.stack([origins, tips, np.full_like(origins, np.nan)], axis=1).reshape(-1, 3))
    return out


def sphere_wireframe(centre: Any, radius: float, n: int = 12) -> np.ndarray:
    """Points of a wireframe sphere as one polyline with NaN breaks, shape (M, 3) (mm).

    Examples
    --------
    >>> pts = sphere_wireframe([0, 0, 0], 2.0)
    >>> bool(np.allclose(np.linalg.norm(pts[~np.isnan(pts[:, 0])], axis=1), 2.0))
    True
    """
    c = np.asarray(centre, float)
    u = np.linspace(0, 2 * np.pi, 4 * n + 1)
    lat = np.linspace(-np.pi / 2, np.pi / 2, n + 1)[1:-1, None]  # parallels
    rings = list(np.stack([np.cos(lat) * np.cos(u), np.cos(lat) * np.sin(u), np.sin(lat) + 0 * u], axis=-1))
    v = np.linspace(-np.pi / 2, np.pi / 2, 2 * n + 1)
    for lon in np.linspace(0, np.pi, n // 2 + 1)[:-1]:  # meridians (full circles)
        ring = np.column_stack([np.cos(v) * np.cos(lon), np.cos(v) * np.sin(lon), np.sin(v)])
        rings.append(np.vstack([ring, (ring * [-1, -1, 1])[::-1]]))
    gap = np.full((1, 3), np.nan)
    return c + radius * np.vstack([np.vstack([r, gap]) for r in rings])


def velocity_ellipse_points(arm: Lynxmotion, q: Any, *, seconds: float = ELLIPSE_SECONDS, n: int = 73) -> np.ndarray:
    """The velocity ellipse of the end of the chain in the arm's vertical plane, as points in frame {0} (mm).

    The in-plane velocities ``(r_dot, z_dot)`` reachable with the pitch psi held
    (``theta4_dot = -(theta2_dot + theta3_dot)``, as the pose's Jacobian holds it) and shoulder and
    elbow rates of unit norm, ``|(theta2_dot, theta3_dot)| = 1`` rad/s, fill an ellipse: the image of
    the unit circle under the (r, z) rows of :meth:`kin.lynx.Lynxmotion.jacobian` on those rates, whose
    semi-axes are its singular values (mm/s per rad/s) along the left singular vectors. It is drawn
    about the end of the chain, scaled by ``seconds`` (mm = mm/s x s). At a stretched or folded elbow
    (where det J = 0) it flattens to a segment.

    Returns
    -------
    ndarray, shape (n, 3)
        A closed polyline (the last point is the first).

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> pts = velocity_ellipse_points(Lynxmotion(), [0.3, 0.8, -0.7, 0.2, 0.1])
    >>> pts.shape, bool(np.allclose(pts[0], pts[-1]))
    ((73, 3), True)
    """
    q = np.asarray(q, dtype=float)
    J = arm.jacobian(q)
    c, s = np.cos(q[0]), np.sin(q[0])
    held = J[:, 1:3] - J[:, 3:4]  # d / d theta2, d / d theta3 with theta4 keeping psi
    U, S, _ = np.linalg.svd(np.array([c * held[0] + s * held[1], held[2]]))  # rows r (along the plane), z
    t = np.linspace(0.0, 2 * np.pi, n)
    rz = (U * S) @ np.array([np.cos(t), np.sin(t)]) * seconds  # (2, n): r and z offsets (mm)
    end = arm.fk(q)[:3]
    return end + np.column_stack([c * rz[0], s * rz[0], rz[1]])


def wrist_reach(arm: Lynxmotion, x: float, y: float, shoulder: str = "front", samples: int = 121) -> list[np.ndarray]:
    """Where the wrist centre can be: circles about the shoulder in the vertical plane through ``(x, y)`` (mm).

    The outer circle has radius ``L1 + L2``; the inner one, radius ``|L1 - L2|``, is returned only when that
    radius is not zero. The back shoulder's plane is turned by pi.
    """
    azimuth = np.arctan2(y, x) + (np.pi if shoulder == "back" else 0.0)
    angles = np.linspace(0.0, 2.0 * np.pi, samples)
    radii = [float(arm.L1 + arm.L2)]
    inner = abs(float(arm.L1 - arm.L2))
    if inner > 1e-9 * radii[0]:  # a circle of radius 0 is a point: neither drawn nor listed
        radii.append(inner)
    return [
        np.column_stack(
            [r * np.cos(angles) * np.cos(azimuth), r * np.cos(angles) * np.sin(azimuth), arm.d1 + r * np.sin(angles)]
        )
        for r in radii
    ]


def section_outline(arm: Lynxmotion, max_step: float = 0.02) -> np.ndarray:
    """The exact workspace boundary in the arm's vertical plane as ``(r, z)`` points on both sides, shape (n, 2).

    Raises ``ValueError`` where :meth:`kin.lynx.Lynxmotion.workspace_section` does (limited theta1, theta3, theta4).
    Place it in the plane at azimuth ``phi`` with ``r cos(phi), r sin(phi), z``.
    """
    section = arm.workspace_section(max_step)
    half = joined([arc.points(max_step) for arc in section.arcs], 2)
    return joined([half, half * [-1.0, 1.0]], 2)
