r"""Obstacles: clearance of the arm from a sphere, and paths that keep it (report section 1.5, Fig. 10).

* :func:`sphere_clearance`, :func:`link_clearance`: distances from a sphere's surface (mm).
* :func:`avoid_sphere`: a path from A to B that keeps a required clearance from a
  spherical obstacle along its whole length, for the end effector and every link,
  returned as a :class:`kin.trajectory.Trajectory` with a :class:`ClearanceReport`.

Lengths in mm, angles in rad, times in s.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from ._check import finite_array
from .errors import Unreachable
from .trajectory import Trajectory, check_motion, joint_path, keyframe_joints, sample_times, speed_profile

__all__ = ["Sphere", "ClearanceReport", "sphere_clearance", "link_clearance", "avoid_sphere"]


class Sphere(NamedTuple):
    """A spherical obstacle: centre (mm), shape (3,), and radius (mm)."""

    centre: np.ndarray
    radius: float


@dataclass(frozen=True, eq=False)
class ClearanceReport:
    """What a plan round a sphere keeps (all in mm; clearance is the distance from the sphere's surface).

    Attributes
    ----------
    sphere : Sphere
        The obstacle.
    required : float
        ``min(D, start clearance, goal clearance)``: what the plan had to keep.
    min_end, min_link : float
        Smallest clearance of the end effector and of any link, over every sample.
    end : ndarray, shape (N,)
        End-effector clearance per sample.
    links : ndarray, shape (N, 4)
        Clearance of base column, upper arm, forearm and wrist per sample.
    waypoints : ndarray, shape (4, 3)
        Start, the two tangent points of the detour, goal.
    start, goal : float
        Clearance of the start and of the goal.
    """

    sphere: Sphere
    required: float
    min_end: float
    min_link: float
    end: np.ndarray
    links: np.ndarray
    waypoints: np.ndarray
    start: float
    goal: float


def sphere_clearance(points, centre, radius):
    """Distance from points to the surface of a sphere (mm); negative inside.

    Parameters
    ----------
    points : array_like, shape (..., 3)
    centre : array_like, shape (3,)
    radius : float
    """
    return np.linalg.norm(np.asarray(points, float) - np.asarray(centre, float), axis=-1) - float(radius)


def link_clearance(arm, q, centre, radius):
    """Clearance of every link segment of the arm from a sphere (mm), shape (N, 4).

    The segments are base column, upper arm, forearm and wrist offset, each
    the straight line between consecutive joint origins; the clearance is the
    distance from the sphere's centre to the segment, minus the radius.
    """
    T = arm.transforms(np.atleast_2d(q))
    pts = np.concatenate([np.zeros(T.shape[:1] + (1, 3)), T[:, [0, 2, 3, 4]][..., :3, 3]], axis=1)  # (N, 5, 3)
    a, b = pts[:, :-1], pts[:, 1:]
    ab = b - a
    c = np.asarray(centre, float)
    u = np.clip(np.einsum("nki,nki->nk", c - a, ab) / np.maximum(np.einsum("nki,nki->nk", ab, ab), 1e-300), 0, 1)
    closest = a + u[..., None] * ab
    return np.linalg.norm(closest - c, axis=-1) - float(radius)


def _detour(A, B, c, rho, normal):
    """Shortest path from A to B around the ball (c, rho) in the half-plane through AB towards ``normal``.

    In the plane through A and B spanned by ``u = (B - A)/|B - A|`` and ``normal``
    (orthogonal to u) the ball is a disc (c', rho'); the path is a tangent from
    A, a clockwise arc round the disc (seen with u right and normal up), and a
    tangent to B. Returns the three pieces' function of arc length and their lengths.
    """
    u = (B - A) / np.linalg.norm(B - A)
    n = normal - u * (normal @ u)
    n /= np.linalg.norm(n)
    h = (c - A) @ np.cross(u, n)                               # offset of the centre from the plane
    if abs(h) >= rho:
        return None
    r2 = np.sqrt(rho**2 - h**2)
    o = np.array([(c - A) @ u, (c - A) @ n])                  # disc centre in plane coordinates (A at origin)
    a2, b2 = -o, np.array([(B - A) @ u, 0.0]) - o
    dA, dB = np.hypot(*a2), np.hypot(*b2)
    if dA < r2 - 1e-9 or dB < r2 - 1e-9:
        return None
    gA, gB = np.arccos(min(1.0, r2 / dA)), np.arccos(min(1.0, r2 / dB))
    phiA, phiB = np.arctan2(a2[1], a2[0]) - gA, np.arctan2(b2[1], b2[0]) + gB
    sweep = np.mod(phiA - phiB, 2 * np.pi)                    # clockwise from phiA to phiB
    tA = o + r2 * np.array([np.cos(phiA), np.sin(phiA)])
    tB = o + r2 * np.array([np.cos(phiB), np.sin(phiB)])
    lengths = np.array([np.hypot(*tA), r2 * sweep, np.hypot(*(np.array([(B - A) @ u, 0.0]) - tB))])

    def point(s):
        """Points at arc lengths s (N,) along the detour, shape (N, 3)."""
        s1, s2 = lengths[0], lengths[0] + lengths[1]
        w1 = np.clip(s / max(lengths[0], 1e-300), 0, 1)[:, None] * tA
        ang = phiA - np.clip((s - s1) / r2, 0, sweep)
        w2 = o + r2 * np.stack([np.cos(ang), np.sin(ang)], axis=-1)
        Bp = np.array([(B - A) @ u, 0.0])
        w3 = tB + np.clip((s - s2) / max(lengths[2], 1e-300), 0, 1)[:, None] * (Bp - tB)
        w = np.where((s <= s1)[:, None], w1, np.where((s <= s2)[:, None], w2, w3))
        return A + w[:, :1] * u + w[:, 1:] * n

    return point, lengths


def avoid_sphere(arm, start, goal, centre, radius, safe_distance, speed, *, profile="constant", accel=None,
                 dt=0.05, t0=0.0, q0=None, limits=True, directions=24):
    """Move from ``start`` to ``goal`` keeping clear of a sphere along the whole path.

    The required clearance (distance from the sphere's surface) is
    ``min(D, clearance of start, clearance of goal)``: never below the safe
    distance D, except where the path must leave or reach a keyframe that is
    closer. If the straight segment keeps it, that segment is the plan;
    otherwise the path is the shortest one round the inflated ball of radius
    ``R + required`` in a plane through start and goal: tangent, arc,
    tangent (the geodesic when the plane holds the centre). Planes through
    the start-goal line are tried from the shortest path up (``directions``
    of them) until the arm can follow one on a single IK branch, within the
    ranges, with none of its links inside the sphere.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    start, goal : array_like, shape (5,)
        Poses (mm, rad); the wrist angles are interpolated along the path.
    centre : array_like, shape (3,)
        Centre of the obstacle (mm).
    radius, safe_distance : float
        R and D (mm), R > 0, D >= 0.
    speed : float
        End-effector speed (mm/s).
    profile, accel, dt, t0, q0, limits
        As in :func:`straight_line`.
    directions : int
        Number of detour planes to try.

    Returns
    -------
    Trajectory
        With ``clearance``, a :class:`ClearanceReport` (the sphere, the required
        clearance, the smallest clearance of the end effector and of the links
        over every sample, the per-sample clearances and the waypoints).

    Warns
    -----
    UserWarning
        When the start or goal itself lies inside the safe distance.

    Raises
    ------
    ValueError
        When the start or goal is inside the sphere, or no detour can be followed.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     plan = avoid_sphere(Lynxmotion(L3=0.0), [500, 250, 100, 0, 0], [500, 0, 100, 0, 0],
    ...                         [500, 125, 100], 50.0, 100.0, speed=20.0)
    >>> round(plan.clearance.required, 6), bool(plan.clearance.min_end >= 75.0 - 1e-9)
    (75.0, True)
    """
    A5, B5 = (finite_array(v, n, last=5, ndim=(1,)) for v, n in ((start, "start"), (goal, "goal")))
    c = finite_array(centre, "centre", last=3, ndim=(1,))
    R, D = float(finite_array(radius, "radius")), float(finite_array(safe_distance, "safe_distance"))
    if R <= 0 or D < 0:
        raise ValueError(f"radius must be > 0 and safe_distance >= 0 mm, got R = {R:g}, D = {D:g}")
    accel = check_motion(speed, accel, profile, dt)
    A, B = A5[:3], B5[:3]
    if np.linalg.norm(B - A) <= 1e-9:
        raise ValueError("start and goal are at the same position: there is nothing to plan")
    cA, cB = sphere_clearance(A, c, R), sphere_clearance(B, c, R)
    for name, cl in (("start", cA), ("goal", cB)):
        if cl < 0:
            raise ValueError(f"no plan: the {name} is inside the obstacle ({-cl:.3f} mm below its surface)")
        if cl < D:
            warnings.warn(f"the {name} lies {cl:.1f} mm from the obstacle, inside the safe distance D = {D:g} mm; "
                          f"the path keeps at least {min(D, cA, cB):.1f} mm", stacklevel=2)
    need = min(D, cA, cB)
    rho = R + need
    u = (B - A) / np.linalg.norm(B - A)
    s_line = np.clip((c - A) @ u, 0, np.linalg.norm(B - A))
    candidates = []
    if np.linalg.norm(A + s_line * u - c) >= rho - 1e-9:         # the straight segment already keeps clear
        L = np.linalg.norm(B - A)
        candidates.append(((lambda s: A + (s / L)[:, None] * (B - A)), np.array([L, 0.0, 0.0])))
    else:
        towards = (c - A) - u * ((c - A) @ u)
        e1 = -towards if np.linalg.norm(towards) > 1e-9 else np.cross(u, [0.0, 0.0, 1.0])
        if np.linalg.norm(e1) < 1e-9:
            e1 = np.cross(u, [1.0, 0.0, 0.0])
        e1 /= np.linalg.norm(e1)
        e2 = np.cross(u, e1)
        for ang in 2 * np.pi * np.arange(directions) / directions:  # candidate planes, not samples
            found = _detour(A, B, c, rho, np.cos(ang) * e1 + np.sin(ang) * e2)
            if found is not None:
                candidates.append(found)
        candidates.sort(key=lambda cand: cand[1].sum())
    failures = []
    for point, lengths in candidates:
        total = lengths.sum()
        T, fs, fsd, _ = speed_profile(total, float(speed), profile, float(accel))
        t = sample_times(np.array([t0, t0 + T]), dt)
        # sample the pieces' joints exactly as well, so the clearance check sees every corner
        s = np.clip(np.unique(np.concatenate([fs(t - t0), np.cumsum(lengths)[:2]])), 0, total)
        s = s[np.concatenate([[True], np.diff(s) > 1e-9 * total])]  # drop repeats (a piece of zero length)
        t = t0 + _invert(fs, s, T)
        pos = point(s)
        frac = (s / total)[:, None]
        poses = np.column_stack([pos, A5[3:] + frac * (B5[3:] - A5[3:])])
        poses[-1, :3], poses[0, :3] = B, A
        try:
            q_start = q0 if q0 is not None else keyframe_joints(arm, A5[None], limits=limits)[0]
            q = joint_path(arm, poses, t, q0=q_start, limits=limits, name="sphere avoidance")
        except Unreachable as exc:
            failures.append(str(exc))
            continue
        links = link_clearance(arm, q, c, R)
        if links.min() < 0:
            failures.append(f"a link passes {-links.min():.1f} mm inside the sphere")
            continue
        p = arm.fk(q)[:, :3]
        clearance = sphere_clearance(p, c, R)
        dirn = np.gradient(pos, axis=0)
        norm = np.linalg.norm(dirn, axis=1, keepdims=True)
        report = ClearanceReport(sphere=Sphere(c.copy(), R), required=float(need), min_end=float(clearance.min()),
                                 min_link=float(links.min()), end=clearance, links=links,
                                 waypoints=np.vstack([A, point(np.cumsum(lengths)[:2]), B]), start=float(cA),
                                 goal=float(cB))
        qd = np.gradient(q, t, axis=0)
        return Trajectory(t=t, q=q, qd=qd, qdd=np.gradient(qd, t, axis=0), p=p, keyframe_times=np.array([t0, t0 + T]),
                          name="sphere avoidance", pd=dirn / np.where(norm > 0, norm, 1) * fsd(t - t0)[:, None],
                          clearance=report, continuity=0 if profile == "constant" else 1)
    raise ValueError("no plan: none of the detours round the sphere can be followed by the arm ("
                     + "; ".join(sorted(set(failures))[:3]) + ")")


def _invert(fs, s, T):
    """Times tau in [0, T] with fs(tau) = s for a non-decreasing fs (vectorised bisection, 60 halvings)."""
    lo, hi = np.zeros_like(s), np.full_like(s, T)
    for _ in range(60):  # fixed number of halvings of the whole array
        mid = 0.5 * (lo + hi)
        below = fs(mid) < s
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)
