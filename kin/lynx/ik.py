"""Inverse kinematics of poses ``[x, y, z, psi, mu]`` (Eq. 7): the closed-form kernel (Eq. 18) and its branches."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, flag, option
from ..angles import wrap_unchecked
from ..errors import Unreachable
from .checks import _five, _fmt, _near, _wrapped
from .model import _HALF_PI, _MATH, _NUMPY, BRANCHES, Elbow, Float, Shoulder, _Geometry, _Ops
from .workspace import _in_limits, _joints_in_limits

if TYPE_CHECKING:
    from .arm import Lynxmotion


def _plane_ik(ops: _Ops, g: _Geometry, u_end: Any, z: Any, psi: Any, sign: float) -> tuple[Any, Any, Any, Any, Any]:
    """Shoulder, elbow and wrist angles in the arm's plane, arrays or floats: Eq. 9 to Eq. 15, corrected.

    Line by line: the wrist centre (Eq. 9, corrected), cos theta3 (Eq. 10, as ``-cos theta_C``), theta3 by
    ``atan2`` (Eq. 11 and Eq. 12: no arccosine), the two angles of theta2 (Eq. 13) joined in one ``atan2``
    (Eq. 14) and theta4 (Eq. 15). With ``L3 = 0`` the same lines are Eq. 19.

    ``u_end`` is the end of the chain along the plane direction theta1 (mm), ``z`` its height,
    ``psi`` the pitch; ``sign`` is the sign of sin(theta3). Returns ``ok`` (within reach),
    theta2, theta3, theta4, and ``single`` (elbow stretched or folded: both elbows coincide).
    """
    # Eq. 9, corrected: the wrist centre (joint 4). The last link points along (sin psi, -cos psi) in the plane
    # (Eq. 6), not along (cos psi, sin psi) as Eq. 9 has it
    u = u_end - g.L3 * ops.sin(psi)
    v = z - g.d1 + g.L3 * ops.cos(psi)
    D = ops.hypot(u, v)
    Dc = ops.minimum(ops.maximum(D, g.inner), g.outer)  # a rounding past a reach limit is on the limit
    # tan^2(theta3 / 2) = ((L1+L2)^2 - D^2) / (D^2 - (L1-L2)^2), each factored as a difference times a sum, so a
    # stretched or folded elbow keeps its digits (the arccosine of the law of cosines, Eq. 11, loses half of them)
    num = ops.where(g.outer - D <= g.tol, 0.0, (g.outer - Dc) * (g.outer + Dc))
    den = ops.where(D - g.inner <= g.tol, 0.0, (Dc - g.inner) * (Dc + g.inner))
    total = num + den  # 4 L1 L2 away from the clamps; > 0 always, as MIN_LINK_RATIO keeps both links long
    c3 = (den - num) / total  # Eq. 10, corrected: cos theta3 = -cos theta_C = (D^2 - L1^2 - L2^2) / (2 L1 L2)
    s3 = sign * 2.0 * ops.sqrt(num) * ops.sqrt(den) / total
    t3 = ops.atan2(s3, c3)  # Eq. 11 and Eq. 12: theta3 = pi - theta_C, by atan2 (the elbow's branch in its sign)
    k1, k2 = g.L1 + g.L2 * c3, g.L2 * s3  # Eq. 13: tan alpha = k2 / k1, tan theta = v / u
    # Eq. 14, corrected: atan2(v, u) - atan2(k2, k1) as one atan2 (the second angle subtracted, as in Eq. 19,
    # where Eq. 14 adds it); a wrist centre on the shoulder (L1 = L2) leaves theta2 free: pi/2
    t2 = ops.where(D <= g.tol, _HALF_PI, ops.atan2(k1 * v - k2 * u, k1 * u + k2 * v))
    ok = (D <= g.outer + g.tol) & (D >= g.inner - g.tol)
    # num, den >= 0: "<= 0" is "== 0", and also a comparison for the symbolic ops that print ik_frame's kernel
    return ok, t2, t3, psi - t2 - t3, (num <= 0.0) | (den <= 0.0)  # Eq. 15: theta4 = psi - theta2 - theta3


#: The sign of sin(theta3) on each branch: "up" puts the elbow above the line from the shoulder to the wrist
#: centre, which the back shoulder (its arm plane turned round) reaches with the opposite sign.
_ELBOW_SIGN = {("front", "up"): -1.0, ("front", "down"): 1.0, ("back", "up"): 1.0, ("back", "down"): -1.0}


def _elbow_sign(shoulder: str, elbow: str) -> float:
    return _ELBOW_SIGN[shoulder, elbow]


def _solve(arm: Lynxmotion, P: Float, shoulder: str, elbow: str) -> tuple[Float, NDArray[np.bool_]]:
    """One branch for poses ``P`` of shape (N, 5).

    Joint angles wrapped to (-pi, pi] (NaN rows where out of reach), and whether the elbow is
    stretched or folded (both elbows coincide).
    """
    front = shoulder == "front"
    x, y, z, psi, mu = P.T  # Eq. 7: the pose; mu is theta5 (Eq. 16)
    rho = _NUMPY.hypot(x, y)  # Eq. 8: X_e, the end of the chain along the arm's plane (the bits of _solve_one's)
    with np.errstate(over="ignore", invalid="ignore"):  # a pose far out of reach overflows, and is NaN below
        ok, t2, t3, t4, single = _plane_ik(_NUMPY, arm._g, rho if front else -rho, z, psi, _elbow_sign(shoulder, elbow))
    # Eq. 17: theta1 = atan2(y, x), or + pi with the back shoulder; on the base axis atan2(0, 0) = 0: theta1 := 0
    # with the front shoulder, pi with the back one
    t1 = np.arctan2(y, x) + (0.0 if front else np.pi)
    q = wrap_unchecked(np.stack([t1, t2, t3, t4, mu], axis=-1))
    return np.where(ok[:, None], q, np.nan), ok & single


def _solve_one(arm: Lynxmotion, p: Sequence[float], shoulder: str, elbow: str) -> tuple[list[float], bool] | None:
    """One branch for one pose of Python floats (the fast path); None if out of reach."""
    front = shoulder == "front"
    x, y, z, psi, mu = p  # Eq. 7; mu is theta5 (Eq. 16)
    rho = _MATH.hypot(x, y)  # Eq. 8
    ok, t2, t3, t4, single = _plane_ik(_MATH, arm._g, rho if front else -rho, z, psi, _elbow_sign(shoulder, elbow))
    if not ok:
        return None
    return [math.atan2(y, x) + (0.0 if front else math.pi), t2, t3, t4, mu], single  # Eq. 17: theta1


def _branches(arm: Lynxmotion, P: Float) -> tuple[Float, NDArray[np.bool_]]:
    """All four branches for poses ``P`` of shape (N, 5).

    Solutions (N, 4, 5) in the order of :data:`BRANCHES` (NaN rows where a branch cannot reach), and
    (N, 4) True where a branch repeats the one before it (elbow stretched or folded: "down" repeats "up").
    """
    solved = [_solve(arm, P, s, e) for s, e in BRANCHES]  # four branches, not a loop over poses
    S = np.stack([q for q, _ in solved], axis=1)
    dup = np.stack([single & (b % 2 == 1) for b, (_, single) in enumerate(solved)], axis=1)
    return S, dup


def _reach_message(arm: Lynxmotion, pose: ArrayLike, shoulder: str) -> str:
    """Why ``pose`` cannot be reached with the given shoulder (for Unreachable)."""
    d1, _, _, L3 = arm.dimensions
    x, y, z, psi, _ = np.asarray(pose, dtype=float)
    rho = _MATH.hypot(x, y) * (1.0 if shoulder == "front" else -1.0)  # the lengths the IK decided on
    D = _MATH.hypot(rho - L3 * math.sin(psi), z - d1 + L3 * math.cos(psi))
    return f"pose {_fmt(pose)}: {_reach_words(arm, D)} ({shoulder} shoulder)"


def _reach_words(arm: Lynxmotion, D: float) -> str:
    """How far the wrist centre at distance ``D`` (mm) from the shoulder is out of reach."""
    L1, L2 = arm.L1, arm.L2
    if D > L1 + L2:
        return (
            f"wrist centre is {D - (L1 + L2):.6g} mm beyond the reach L1 + L2 = {L1 + L2:g} mm "
            f"of the shoulder (distance {D:.6g} mm)"
        )
    return (
        f"wrist centre is {abs(L1 - L2) - D:.6g} mm closer than |L1 - L2| = {abs(L1 - L2):g} mm "
        f"to the shoulder (distance {D:.6g} mm)"
    )


def _one_pose(pose: ArrayLike, name: str = "pose") -> list[float]:
    """One pose of shape (5,) as five floats (the fast path when it is one), else refused."""
    one = _five(pose)
    if one is None:
        P = finite_array(pose, name, last=5)
        if P.ndim != 1:
            raise ValueError(f"{name} must be one pose of shape (5,), got shape {P.shape}")
        one = P.tolist()
    return one


def ik_all(arm: Lynxmotion, pose: ArrayLike) -> Float:
    """Every inverse-kinematics solution of one pose: Eq. 18, corrected (Eq. 8 to Eq. 17 in :func:`_plane_ik`).

    Parameters
    ----------
    pose : array_like, shape (5,)
        ``[x, y, z, psi, mu]`` (mm, rad).

    Returns
    -------
    q : ndarray, shape (k, 5), 0 <= k <= 4
        The distinct solutions in the order front/up, front/down, back/up, back/down
        (:data:`BRANCHES`), angles wrapped to (-pi, pi]. A stretched or folded elbow gives one
        solution per shoulder, not two copies. An unreachable pose gives shape (0, 5). Two
        degenerate cases have a continuum of solutions, of which one representative is
        returned: when the end of the chain is on the base axis theta1 is free (the front
        solution takes theta1 = 0, the back one theta1 = pi); when L1 = L2 and the wrist
        centre sits on the shoulder theta2 is free (theta2 = pi/2, upper arm up).

    Notes
    -----
    The two shoulders give two different *tool orientations* for the same ``psi`` (the pose
    vector is joint-defined); the four physical ways to reach one end frame come from
    :meth:`ik_frame`.

    Examples
    --------
    >>> arm = Lynxmotion(L3=0.0)
    >>> np.round(arm.ik_all([500, 250, 100, 0, 0]), 4)      # K0 of Table 2
    array([[ 0.4636,  0.3717, -0.7435,  0.3717,  0.    ],
           [ 0.4636, -0.3717,  0.7435, -0.3717,  0.    ],
           [-2.6779,  2.7698,  0.7435,  2.7698,  0.    ],
           [-2.6779, -2.7698, -0.7435, -2.7698,  0.    ]])
    """
    p = _one_pose(pose)
    rows: list[list[float]] = []
    for shoulder in ("front", "back"):
        up = _solve_one(arm, p, shoulder, "up")
        if up is None:
            continue
        rows.append(up[0])
        if not up[1]:  # elbow neither stretched nor folded: the other elbow is a second solution
            down = _solve_one(arm, p, shoulder, "down")
            if down is not None:
                rows.append(down[0])
    return _wrapped(rows)


def ik(
    arm: Lynxmotion,
    pose: ArrayLike,
    elbow: Elbow = "up",
    shoulder: Shoulder = "front",
    *,
    near: ArrayLike | None = None,
    limits: bool = False,
) -> Float:
    """One inverse-kinematics solution per pose, vectorised over a batch: Eq. 18, corrected.

    The pose is Eq. 7; the kernel :func:`_plane_ik` holds Eq. 9 to Eq. 15, :func:`_solve` Eq. 8, Eq. 16 and
    Eq. 17. Appendix E's ``getIK``, the code behind Table 3, is :func:`kin.report.get_ik`.

    Parameters
    ----------
    pose : array_like, shape (5,) or (N, 5)
        ``[x, y, z, psi, mu]`` (mm, rad).
    elbow : {"up", "down"}
        "up": the elbow above the line from shoulder to wrist centre (theta3 <= 0 with the
        front shoulder); "down": below it, the branch of the report's Eq. 19 and Table 3.
    shoulder : {"front", "back"}
        "front": theta1 = atan2(y, x); "back": theta1 + pi, reaching over the back.
    near : array_like, shape (5,) or (N, 5), optional
        Previous joint vector(s). If given, the solution nearest to it (sum of squared
        wrapped angle differences) is returned instead of the named branch, with each angle
        the representative nearest to ``near`` so that a path has no 2 pi jumps. Angles up to
        :data:`MAX_NEAR_ANGLE` in size (theta5: :data:`MAX_NEAR_ROLL`).
    limits : bool
        Only accept solutions within the joint ranges: the named branch if it is within
        them, otherwise the first of :data:`BRANCHES` that is (with ``near``: the nearest
        one within them).

    Returns
    -------
    q : ndarray, shape (5,) or (N, 5)
        Joint angles (rad), wrapped to (-pi, pi] unless ``near`` is given. For a batch, rows
        that cannot be solved are NaN.

    Raises
    ------
    kin.Unreachable
        For a single pose that cannot be reached (the message says by how many mm), or has no
        solution within the joint ranges.
    ValueError
        For NaN, inf, a wrong shape, an unknown branch name or a ``near`` beyond
        :data:`MAX_NEAR_ANGLE` (theta5: :data:`MAX_NEAR_ROLL`).

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> q = arm.ik([400, 100, 250, 0.3, 0.1])
    >>> bool(np.allclose(arm.fk(q), [400, 100, 250, 0.3, 0.1], atol=1e-9))
    True
    >>> arm.ik([900, 0, 100, 0, 0])
    Traceback (most recent call last):
    ...
    kin.errors.Unreachable: pose [900, 0, 100, 0, 0]: wrist centre is 312.414 mm beyond the reach ... 600 mm ...
    """
    elbow_ = option(elbow, "elbow", ("up", "down"))
    shoulder_ = option(shoulder, "shoulder", ("front", "back"))
    with_limits = flag(limits, "limits")
    if near is None and not with_limits:
        one = _five(pose)
        if one is not None:  # one pose, one named branch: the scalar kernel
            solved = _solve_one(arm, one, shoulder_, elbow_)
            if solved is None:
                raise Unreachable(_reach_message(arm, one, shoulder_))
            return _wrapped([solved[0]])[0]
    P = finite_array(pose, "pose", last=5, ndim=(1, 2))
    single = P.ndim == 1
    P2 = P[None] if single else P
    if near is None and not with_limits:  # one named branch: solve only that one
        q, _ = _solve(arm, P2, shoulder_, elbow_)
        if single and np.isnan(q[0, 0]):
            raise Unreachable(_reach_message(arm, P, shoulder_))
        return q[0] if single else q
    S, _ = _branches(arm, P2)
    valid = ~np.isnan(S[..., 0])
    if with_limits:
        valid &= _in_limits(arm, np.nan_to_num(S))
    q, pick = _chosen(S, valid, BRANCHES.index((shoulder_, elbow_)), near)
    found = valid[np.arange(len(P2)), pick]
    q = np.where(found[:, None], q, np.nan)
    if single:
        if not found[0]:
            raise Unreachable(_why_not(arm, P, shoulder_, with_limits, S[0]))
        return q[0]
    return q


def _chosen(S: Float, valid: NDArray[np.bool_], first: int, near: ArrayLike | None) -> tuple[Float, NDArray[np.intp]]:
    """One solution per pose from its branches ``S`` (N, 4, 5), and the index of the branch picked (N,).

    With ``near``: the valid branch nearest to it (sum of squared wrapped differences), each angle the
    representative nearest to ``near``. Without: the first valid branch, the named one ``first`` tried first.
    """
    if near is not None:
        q0 = _near(near, "near", (1, 2))
        q0 = np.broadcast_to(q0, S[:, 0].shape) if q0.ndim == 1 else q0
        if q0.shape != S[:, 0].shape:
            raise ValueError(f"near must have shape (5,) or {S[:, 0].shape}, got {q0.shape}")
        diff = wrap_unchecked(S - q0[:, None, :])
        pick = np.argmin(np.where(valid, np.sum(diff**2, axis=-1), np.inf), axis=1)
        return q0 + np.take_along_axis(diff, pick[:, None, None], axis=1)[:, 0], pick
    order = np.array([first] + [b for b in range(4) if b != first])  # named branch first
    pick = order[np.argmax(valid[:, order], axis=1)]
    return np.take_along_axis(S, pick[:, None, None], axis=1)[:, 0], pick


def _why_not(arm: Lynxmotion, pose: Float, shoulder: str, limits: bool, solutions: Float) -> str:
    """Why ``ik`` found no solution for one pose: out of reach, or reachable only outside the joint ranges."""
    reachable = ~np.isnan(solutions[:, 0])
    if limits and reachable.any():
        outside = _outside(arm, solutions[reachable])
        return f"pose {_fmt(pose)} is reachable but no solution lies within the joint ranges ({outside})"
    return _reach_message(arm, pose, shoulder)


def _outside(arm: Lynxmotion, solutions: Float) -> str:
    """Each joint that some solution has out of its range: the range (deg) and those solutions' angles (rad)."""
    bad = ~_joints_in_limits(arm, solutions)
    parts = []
    for j in np.flatnonzero(bad.any(axis=0)):  # the five joints, not configurations
        lo, hi = np.degrees(arm.limits[j])
        values = ", ".join(f"{a:.4f}" for a in solutions[bad[:, j], j])
        parts.append(f"theta{j + 1} in [{lo:g}, {hi:g}] deg; the solutions have theta{j + 1} = {values} rad")
    return "; ".join(parts)
