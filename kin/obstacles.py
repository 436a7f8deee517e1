r"""Obstacles: clearance of the arm from a sphere, and paths that keep it (report section 1.5, Fig. 10).

* :class:`Sphere`: the obstacle; :func:`sphere_clearance`, :func:`link_clearance`: distances from
  its surface (mm).
* :func:`avoid_sphere`: a path from A to B that keeps a required clearance from a spherical obstacle
  along its whole length, for the end effector and every link, returned as a
  :class:`kin.trajectory.Trajectory` with a :class:`ClearanceReport` that holds its sphere. The
  path is the shortest one round the inflated ball in a plane through A and B (tangent, arc, tangent:
  tangent-continuous, so at constant speed the velocity never jumps, while the acceleration jumps where
  a tangent meets the arc).

The report's own plan (Appendix D) inserts one look-ahead point at :math:`(500 - R - D, 125, 100)`;
its two straight segments pass 46 mm from the surface, inside the safe distance (see
:func:`kin.report.look_ahead_point`).

Lengths in mm, angles in rad, times in s.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import replace
from typing import Any, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._check import finite_array, integer, positive_scalar
from .errors import Unreachable
from .lynx import Lynxmotion
from .sphere import ClearanceReport, Sphere, _distances, sphere_clearance  # re-exported: kin.obstacles.Sphere
from .trajectory import MIN_LENGTH, Line, PathGeometry, Timing, Trajectory, follow_path, keyframe_joints

__all__ = [
    "DEFAULT_DIRECTIONS",
    "GEOMETRY_TOL",
    "MAX_DIRECTIONS",
    "ClearanceReport",
    "Sphere",
    "avoid_sphere",
    "detour_paths",
    "link_clearance",
    "required_clearance",
    "sphere_clearance",
]

#: Detour planes tried round the start-goal line by default.
DEFAULT_DIRECTIONS = 24
#: Most detour planes one call may try (each may run the IK along a whole path).
MAX_DIRECTIONS = 360
#: Slack (mm) in the geometric tests: a segment this close to the inflated ball counts as touching it.
GEOMETRY_TOL = 1e-9


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r:.40}")
    return bool(value)


def _sphere(value: object) -> Sphere:
    """A :class:`Sphere` from a Sphere or a ``(centre, radius)`` pair, else refused."""
    if isinstance(value, Sphere):
        return value
    if isinstance(value, (tuple, list)) and len(value) == 2:
        try:
            return Sphere(*value)
        except ValueError as exc:
            raise ValueError(f"sphere: {exc}") from exc
    raise ValueError(f"sphere must be a kin.obstacles.Sphere (or a (centre, radius) pair), got {value!r:.60}")


def link_clearance(arm: Lynxmotion, q: ArrayLike, centre: ArrayLike, radius: float) -> NDArray[np.float64]:
    """Clearance of every link segment of the arm from a sphere (mm), shape (N, 4).

    The segments are base column, upper arm, forearm and wrist offset, each the straight line between
    consecutive joint origins; the clearance is the distance from the sphere's centre to the segment
    (the nearest point, clamped to the segment), minus the radius.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).
    centre : array_like, shape (3,)
        (mm)
    radius : float
        (mm), > 0.

    Examples
    --------
    >>> link_clearance(Lynxmotion(L3=0.0), [0, 0, 0, 0, 0], [300, 0, 200], 50.0).round(3).tolist()
    [[266.228, 50.0, 50.0, 266.228]]
    """
    if not isinstance(arm, Lynxmotion):
        raise ValueError(f"arm must be a kin.lynx.Lynxmotion, got {arm!r:.40}")
    qq = np.atleast_2d(finite_array(q, "q", last=5, ndim=(1, 2)))
    c = finite_array(centre, "centre", last=3, ndim=(1,))
    R = positive_scalar(radius, "radius", unit="mm")
    T = np.asarray(arm.transforms(qq), dtype=float)
    pts = np.concatenate([np.zeros(T.shape[:1] + (1, 3)), T[:, [0, 2, 3, 4]][..., :3, 3]], axis=1)  # (N, 5, 3)
    a, ab = pts[:, :-1], np.diff(pts, axis=1)
    length2 = np.sum(ab * ab, axis=-1)
    with np.errstate(over="ignore", invalid="ignore"):
        along = np.sum((c - a) * ab, axis=-1) / np.where(length2 > 0, length2, 1.0)  # +-inf clips to an end
    u = np.clip(np.nan_to_num(along), 0.0, 1.0)
    return _distances(a + u[..., None] * ab, c) - R


# ---------------------------------------------------------------------------------- the detour geometry


class _Detour:
    """The shortest path from A to B round a disc in one plane: tangent, clockwise arc, tangent.

    In the plane through A spanned by ``u = (B - A)/|B - A|`` and ``n`` (orthogonal to u) the ball
    (c, rho) is the disc (o, r); seen with u to the right and n up, the path leaves A along the tangent
    to the disc at ``phiA``, follows the circle clockwise through ``sweep``, and leaves along the
    tangent at ``phiB`` to B. Pieces of zero length (A or B on the circle) are dropped.
    """

    def __init__(
        self,
        A5: NDArray[np.float64],
        B5: NDArray[np.float64],
        u: NDArray[np.float64],
        n: NDArray[np.float64],
        o: NDArray[np.float64],
        r: float,
        phiA: float,
        sweep: float,
    ) -> None:
        self.A5, self.B5, self.u, self.n, self.o, self.r, self.phiA = A5, B5, u, n, o, r, phiA
        Bp = np.array([(B5[:3] - A5[:3]) @ u, 0.0])
        tA = o + r * np.array([math.cos(phiA), math.sin(phiA)])
        tB = o + r * np.array([math.cos(phiA - sweep), math.sin(phiA - sweep)])
        pieces = [("line", np.zeros(2), tA), ("arc", tA, tB), ("line", tB, Bp)]
        lengths = [float(np.hypot(*tA)), r * sweep, float(np.hypot(*(Bp - tB)))]
        kept = [(kind, a, b, ell) for (kind, a, b), ell in zip(pieces, lengths) if ell > MIN_LENGTH]
        self.kinds = [k[0] for k in kept]
        self.ends = [(k[1], k[2]) for k in kept]
        self.lengths = np.array([k[3] for k in kept])
        self.starts = np.concatenate([[0.0], np.cumsum(self.lengths)[:-1]])
        self.length = float(self.lengths.sum())
        self.joints = np.cumsum(self.lengths)[:-1]
        self.polynomial = "arc" not in self.kinds
        # the arc starts after the tangent from A, if there is one
        self.arc_start = float(self.starts[self.kinds.index("arc")]) if "arc" in self.kinds else 0.0
        self.rates = (B5[3:] - A5[3:]) / self.length  # wrist angles per mm, linear along the path

    def _plane(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        i = np.clip(np.searchsorted(self.joints, s, side="right"), 0, len(self.kinds) - 1)
        out = np.empty((len(s), 2))
        for j, kind in enumerate(self.kinds):  # three pieces at most, each evaluating its samples at once
            mask = i == j
            local = np.clip(s[mask] - self.starts[j], 0.0, self.lengths[j])
            a, b = self.ends[j]
            if kind == "line":
                out[mask] = a + (local / self.lengths[j])[:, None] * (b - a)
            else:
                phi = self.phiA - local / self.r
                out[mask] = self.o + self.r * np.column_stack([np.cos(phi), np.sin(phi)])
        return out

    def pose(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        s = np.clip(np.asarray(s, float), 0.0, self.length)
        w = self._plane(s)
        out = np.empty((len(s), 5))
        out[:, :3] = self.A5[:3] + w[:, :1] * self.u + w[:, 1:] * self.n
        out[:, 3:] = self.A5[3:] + s[:, None] * self.rates
        out[s <= 0] = self.A5
        out[s >= self.length] = self.B5
        return out

    def derivatives(self, s: NDArray[np.float64], piece: NDArray[np.intp]) -> NDArray[np.float64]:
        r"""d^k pose / ds^k, k = 1..4: lines (b - a)/l, then zeros; arcs r (-1/r)^k (cos, sin)(phi + k pi/2)."""
        s = np.atleast_1d(np.asarray(s, float))
        out = np.zeros((len(s), 4, 5))
        out[:, 0, 3:] = self.rates
        for j, kind in enumerate(self.kinds):
            mask = np.asarray(piece) == j
            a, b = self.ends[j]
            if kind == "line":
                w = np.tile(((b - a) / self.lengths[j])[None, None, :], (int(mask.sum()), 1, 1))
                w = np.concatenate([w, np.zeros((len(w), 3, 2))], axis=1)
            else:
                phi = self.phiA - np.clip(s[mask] - self.starts[j], 0.0, self.lengths[j]) / self.r
                k = np.arange(1, 5)
                angle = phi[:, None] + k[None, :] * np.pi / 2
                scale = self.r * (-1.0 / self.r) ** k
                w = scale[None, :, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
            out[mask, :, :3] = w[..., :1] * self.u + w[..., 1:] * self.n
        return out

    def waypoints(self) -> NDArray[np.float64]:
        """Start, the points where the pieces meet, goal (mm), shape (W, 3)."""
        return np.vstack([self.A5[:3], self.pose(self.joints)[:, :3], self.B5[:3]])


def _detours(
    A5: NDArray[np.float64], B5: NDArray[np.float64], c: NDArray[np.float64], rho: float, normals: NDArray[np.float64]
) -> list[_Detour]:
    """The detours in the half-planes towards each of ``normals`` (K, 3), vectorised over the planes."""
    A, B = A5[:3], B5[:3]
    u = (B - A) / np.linalg.norm(B - A)
    n = normals - np.outer(normals @ u, u)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    h = np.cross(u, n) @ (c - A)  # offset of the centre from each plane
    r = np.sqrt(np.maximum(rho**2 - h**2, 0.0))  # radius of the disc cut from the ball
    o = np.column_stack([np.full(len(n), (c - A) @ u), n @ (c - A)])  # disc centre, A at the origin
    a2 = -o
    b2 = np.array([(B - A) @ u, 0.0]) - o
    dA, dB = np.hypot(a2[:, 0], a2[:, 1]), np.hypot(b2[:, 0], b2[:, 1])
    ok = (np.abs(h) < rho) & (dA >= r - GEOMETRY_TOL) & (dB >= r - GEOMETRY_TOL)
    with np.errstate(invalid="ignore", divide="ignore"):
        gA = np.arccos(np.minimum(1.0, r / np.where(ok, dA, 1.0)))
        gB = np.arccos(np.minimum(1.0, r / np.where(ok, dB, 1.0)))
    phiA = np.arctan2(a2[:, 1], a2[:, 0]) - gA
    phiB = np.arctan2(b2[:, 1], b2[:, 0]) + gB
    sweep = np.mod(phiA - phiB, 2 * np.pi)  # clockwise from phiA to phiB
    return [_Detour(A5, B5, u, n[i], o[i], float(r[i]), float(phiA[i]), float(sweep[i])) for i in np.flatnonzero(ok)]


def required_clearance(start: ArrayLike, goal: ArrayLike, sphere: Sphere, safe_distance: float) -> float:
    """The clearance a plan from ``start`` to ``goal`` must keep: ``min(D, start's, goal's)`` (mm).

    Warns (``UserWarning``) when the start or the goal itself lies inside the safe distance D.

    Raises
    ------
    ValueError
        When the start or the goal is inside the sphere.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     required_clearance([500, 250, 100], [500, 0, 100], Sphere([500, 125, 100], 50.0), 100.0)
    75.0
    """
    A, B = (finite_array(v, name, ndim=(1,)) for v, name in ((start, "start"), (goal, "goal")))
    for v, name in ((A, "start"), (B, "goal")):
        if len(v) not in (3, 5):
            raise ValueError(f"{name} must be a position (3,) or a pose (5,), got shape {v.shape}")
    A, B = A[:3], B[:3]
    ball = _sphere(sphere)
    D = positive_scalar(safe_distance, "safe_distance", unit="mm", allow_zero=True)
    cA, cB = float(ball.clearance(A)), float(ball.clearance(B))
    for name, cl in (("start", cA), ("goal", cB)):
        if cl < 0:
            raise ValueError(f"no plan: the {name} is inside the obstacle ({-cl:.3f} mm below its surface)")
        if cl < D:
            warnings.warn(
                f"the {name} lies {cl:.1f} mm from the obstacle, inside the safe distance D = {D:g} mm; "
                f"the path keeps at least {min(D, cA, cB):.1f} mm",
                stacklevel=3,
            )
    return min(D, cA, cB)


def detour_paths(
    start: ArrayLike, goal: ArrayLike, sphere: Sphere, clearance: float, *, directions: int = DEFAULT_DIRECTIONS
) -> list[PathGeometry]:
    """Candidate paths from ``start`` to ``goal`` that keep ``clearance`` from the sphere, shortest first.

    If the straight segment keeps it, that segment alone. Otherwise the shortest path round the
    ball inflated to ``R + clearance`` in each of ``directions`` half-planes through the start-goal line
    (tangent, arc, tangent; the geodesic when the plane holds the centre), sorted by length.

    Parameters
    ----------
    start, goal : array_like, shape (5,)
        Poses (mm, rad); the wrist angles are interpolated along the path.
    sphere : Sphere
    clearance : float
        (mm), >= 0.
    directions : int
        Number of half-planes, 1 to :data:`MAX_DIRECTIONS`.

    Examples
    --------
    >>> paths = detour_paths([500, 250, 100, 0, 0], [500, 0, 100, 0, 0], Sphere([500, 125, 100], 50.0), 75.0)
    >>> round(paths[0].length, 3), round(125 * np.pi, 3)      # a half circle of radius R + 75 mm
    (392.699, 392.699)
    """
    A5 = finite_array(start, "start", last=5, ndim=(1,))
    B5 = finite_array(goal, "goal", last=5, ndim=(1,))
    ball = _sphere(sphere)
    need = positive_scalar(clearance, "clearance", unit="mm", allow_zero=True)
    directions = integer(directions, "directions", minimum=1, maximum=MAX_DIRECTIONS)
    A, B, c = A5[:3], B5[:3], ball.centre
    L = float(np.linalg.norm(B - A))
    if L <= MIN_LENGTH:
        raise ValueError("start and goal are at the same position: there is nothing to plan")
    for name, point in (("start", A), ("goal", B)):
        kept = float(ball.clearance(point))
        if kept < need - GEOMETRY_TOL:
            raise ValueError(
                f"clearance {need:g} mm is more than the {name} keeps ({kept:g} mm from the sphere): "
                f"no path from it can keep it (see required_clearance)"
            )
    rho = ball.radius + need
    u = (B - A) / L
    nearest = A + np.clip((c - A) @ u, 0.0, L) * u
    if np.linalg.norm(nearest - c) >= rho - GEOMETRY_TOL:  # the straight segment already keeps clear
        return [Line(A5, B5)]
    towards = (c - A) - u * ((c - A) @ u)
    e1 = -towards if np.linalg.norm(towards) > GEOMETRY_TOL else np.cross(u, [0.0, 0.0, 1.0])
    if np.linalg.norm(e1) < GEOMETRY_TOL:  # start-goal line along z and through the centre
        e1 = np.cross(u, [1.0, 0.0, 0.0])
    e1 = e1 / np.linalg.norm(e1)
    e2 = np.cross(u, e1)
    ang = 2 * np.pi * np.arange(directions) / directions
    normals = np.cos(ang)[:, None] * e1 + np.sin(ang)[:, None] * e2
    paths = _detours(A5, B5, c, rho, normals)
    return sorted(paths, key=lambda path: path.length)


@overload
def avoid_sphere(
    arm: Lynxmotion,
    start: ArrayLike,
    goal: ArrayLike,
    sphere: Sphere,
    safe_distance: float,
    timing: Timing | float,
    *,
    q0: ArrayLike | None = None,
    limits: bool = True,
    directions: int = DEFAULT_DIRECTIONS,
) -> Trajectory: ...


@overload
def avoid_sphere(
    arm: Lynxmotion,
    start: ArrayLike,
    goal: ArrayLike,
    sphere: ArrayLike,
    safe_distance: float,
    timing: float,
    speed: float,
    /,
    *,
    q0: ArrayLike | None = None,
    limits: bool = True,
    directions: int = DEFAULT_DIRECTIONS,
    **timing_keywords: Any,
) -> Trajectory: ...


def avoid_sphere(
    arm: Lynxmotion,
    start: ArrayLike,
    goal: ArrayLike,
    sphere: Any,
    safe_distance: float,
    timing: Any = None,
    *legacy: Any,
    q0: ArrayLike | None = None,
    limits: bool = True,
    directions: int = DEFAULT_DIRECTIONS,
    **timing_keywords: Any,
) -> Trajectory:
    """Move from ``start`` to ``goal`` keeping clear of a sphere along the whole path (Fig. 10, corrected).

    The required clearance (distance from the sphere's surface) is ``min(D, clearance of start,
    clearance of goal)`` (:func:`required_clearance`): never below the safe distance D, except where the
    path must leave or reach a keyframe that is closer. If the straight segment keeps it, that segment
    is the plan; otherwise the candidates of :func:`detour_paths` are tried from the shortest up until
    the arm can follow one on a single IK branch, within the ranges, with none of its links inside the
    sphere. The trajectory records its own :class:`ClearanceReport` (with the sphere). Appendix D
    instead inserts one look-ahead waypoint (:func:`kin.report.look_ahead_point`).

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    start, goal : array_like, shape (5,)
        Poses (mm, rad); the wrist angles are interpolated along the path.
    sphere : Sphere
        The obstacle (centre and radius R, mm).
    safe_distance : float
        D (mm), >= 0.
    timing : Timing or float
        Speed profile and sampling (:class:`kin.trajectory.Timing`); a number is the speed (mm/s).
    q0, limits
        As in :func:`kin.trajectory.straight_line`.
    directions : int
        Number of detour planes to try, 1 to :data:`MAX_DIRECTIONS`.

    The earlier form ``avoid_sphere(arm, start, goal, centre, radius, safe_distance, speed, profile=...,
    accel=..., dt=..., t0=...)`` is still accepted.

    Returns
    -------
    Trajectory
        With ``clearance``, a :class:`ClearanceReport`; ``continuity`` 1 for a detour with tangent lines
        (the acceleration jumps where they meet the arc), ``math.inf`` for a single arc or line at
        constant speed, 1 with the trapezoid.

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
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     plan = avoid_sphere(Lynxmotion(L3=0.0), [500, 250, 100, 0, 0], [500, 0, 100, 0, 0],
    ...                         Sphere([500, 125, 100], 50.0), 100.0, Timing(20.0))
    >>> round(plan.clearance.required, 6), bool(plan.clearance.min_end >= 75.0 - 1e-9), plan.continuity
    (75.0, True, inf)
    """
    ball, D, timing = _arguments(sphere, safe_distance, timing, legacy, timing_keywords)
    if not isinstance(arm, Lynxmotion):
        raise ValueError(f"arm must be a kin.lynx.Lynxmotion, got {arm!r:.40}")
    A5 = finite_array(start, "start", last=5, ndim=(1,))
    B5 = finite_array(goal, "goal", last=5, ndim=(1,))
    directions = integer(directions, "directions", minimum=1, maximum=MAX_DIRECTIONS)
    if np.linalg.norm(B5[:3] - A5[:3]) <= MIN_LENGTH:
        raise ValueError("start and goal are at the same position: there is nothing to plan")
    keyframe_joints(arm, np.vstack([A5, B5]), limits=_flag(limits, "limits"))  # name an end out of reach first
    need = required_clearance(A5, B5, ball, D)
    failures = []
    for path in detour_paths(A5, B5, ball, need, directions=directions):
        planned = _planned(arm, path, ball, need, A5, B5, timing, q0, limits)
        if isinstance(planned, str):
            failures.append(planned)
            continue
        return planned
    raise ValueError(
        f"no plan: none of the detours round the sphere (R = {ball.radius:g} mm, keeping {need:g} mm "
        f"with safe_distance D = {D:g} mm) can be followed by the arm (" + "; ".join(sorted(set(failures))[:3]) + ")"
    )


def _planned(
    arm: Lynxmotion,
    path: PathGeometry,
    ball: Sphere,
    need: float,
    A5: NDArray[np.float64],
    B5: NDArray[np.float64],
    timing: Timing,
    q0: ArrayLike | None,
    limits: bool,
) -> Trajectory | str:
    """One candidate path followed by the arm, with its clearance report; or why it cannot be (a message)."""
    try:
        traj = follow_path(arm, [path], timing, q0=q0, limits=limits, name="sphere avoidance")
    except Unreachable as exc:
        return str(exc)
    links = link_clearance(arm, traj.q, ball.centre, ball.radius)
    if links.min() < 0:
        return f"a link passes {-links.min():.1f} mm inside the sphere"
    end = ball.clearance(traj.p)
    waypoints = path.waypoints() if isinstance(path, _Detour) else np.vstack([A5[:3], B5[:3]])
    report = ClearanceReport(
        sphere=ball,
        required=need,
        min_end=float(end.min()),
        min_link=float(links.min()),
        end=end,
        links=links,
        waypoints=waypoints,
        start=float(ball.clearance(A5[:3])),
        goal=float(ball.clearance(B5[:3])),
    )
    return replace(traj, clearance=report)


def _arguments(
    sphere: Any, safe_distance: Any, timing: Any, legacy: tuple[Any, ...], keywords: dict[str, Any]
) -> tuple[Sphere, float, Timing]:
    """The obstacle, D and the timing, from the call's arguments (either form)."""
    if isinstance(sphere, Sphere) or (isinstance(sphere, (tuple, list)) and len(sphere) == 2 and not legacy):
        if keywords:
            raise ValueError(f"timing keywords {sorted(keywords)} are only for the earlier form; give them in a Timing")
        if timing is None:
            raise ValueError("timing must be a kin.trajectory.Timing or a speed in mm/s, got None")
        ball = _sphere(sphere)
        return (
            ball,
            positive_scalar(safe_distance, "safe_distance", unit="mm", allow_zero=True),
            (timing if isinstance(timing, Timing) else Timing(timing)),
        )
    # the earlier form: centre, radius, safe_distance, speed (positional or keyword), timing keywords
    speed = legacy[0] if legacy else keywords.pop("speed", None)
    unknown = set(keywords) - {"profile", "accel", "dt", "t0"}
    if len(legacy) > 1 or unknown:
        raise ValueError(
            f"avoid_sphere takes (arm, start, goal, sphere, safe_distance, timing); got extra "
            f"arguments {legacy[1:] if len(legacy) > 1 else sorted(unknown)}"
        )
    ball = Sphere(sphere, safe_distance)
    D = positive_scalar(timing, "safe_distance", unit="mm", allow_zero=True)
    return ball, D, Timing(speed, **keywords)
