"""Trajectories in task space: straight lines (Eq. 31, Eq. 32) and any path geometry, followed by the IK."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import Unreachable
from ..lynx import REACH_RTOL, Lynxmotion
from .container import Trajectory
from .joint_space import joint_path
from .keyframes import _finite_or_refuse, keyframe_joints, sample_times
from .options import JOIN_RTOL, MIN_LENGTH, RATE_RTOL, Profile, _arm, _joint_vector, _keyframe_array, _norms, _text
from .paths import Line, PathGeometry, _Leg, _PathMotion
from .rates import _joint_rates
from .timing import Timing


def _motion_followed_or_refuse(
    arm: Lynxmotion,
    q: NDArray[np.float64],
    t: NDArray[np.float64],
    velocity: NDArray[np.float64],
    acceleration: NDArray[np.float64],
    rates: NDArray[np.float64],
    accels: NDArray[np.float64],
    name: str,
) -> None:
    """Refuse a path whose ``J qd`` misses its velocity or ``J qdd + Jdot qd`` its acceleration (positions).

    At such a sample the arm is at a singularity: the velocity needs unbounded joint rates, or the joint rates
    are not fixed by the end effector's motion (e.g. arriving at rest with the elbow stretched, where
    ``qd = 0`` is not the motion's limit).
    """
    tiny = np.finfo(float).tiny
    speed = np.linalg.norm(rates, axis=1)
    miss = np.linalg.norm(velocity - rates, axis=1)
    bound = RATE_RTOL * max(float(speed.max()), tiny)
    if np.any(miss > bound):
        k = int(np.argmax(miss > bound))
        where = arm.singularity(q[k]) or "near a singularity"
        raise Unreachable(
            f"{name}: at t = {t[k]:.6g} s the end effector cannot move at the path's rate: the arm is "
            f"{where}, and J qd misses the wanted velocity {_fmt_vec(rates[k])} mm/s by {miss[k]:.3g} "
            f"mm/s (more than kin.trajectory.RATE_RTOL = {RATE_RTOL:g} of the path's speed)"
        )
    miss = np.linalg.norm(acceleration - accels, axis=1)
    size = arm.d1 + arm.L1 + arm.L2 + arm.L3
    bound = RATE_RTOL * max(float(np.linalg.norm(accels, axis=1).max() + speed.max() ** 2 / size), tiny)
    if np.any(miss > bound):
        k = int(np.argmax(miss > bound))
        where = arm.singularity(q[k]) or "near a singularity"
        raise Unreachable(
            f"{name}: at t = {t[k]:.6g} s the arm is {where}, where the joint rates are not fixed by "
            f"the end effector's motion: J qdd + Jdot qd misses the path's acceleration by "
            f"{miss[k]:.3g} mm/s^2 (more than kin.trajectory.RATE_RTOL = {RATE_RTOL:g} of its scale); "
            f"end the path short of the singularity"
        )


def _steps_explained_or_refuse(
    q: NDArray[np.float64], qd: NDArray[np.float64], qdd: NDArray[np.float64], t: NDArray[np.float64], name: str
) -> None:
    """Refuse a joint path that moves between two samples by more than its rates allow (a turn in no time)."""
    if len(t) < 2:
        return
    dt = np.diff(t)[:, None]
    step = np.abs(np.diff(q, axis=0))
    allowed = (
        dt * (np.abs(qd[:-1]) + np.abs(qd[1:]))
        + dt**2 * (np.abs(qdd[:-1]) + np.abs(qdd[1:]))
        + 1e-9 * (1.0 + np.abs(q[1:]))
    )
    bad = step > allowed
    if bad.any():
        k, j = (int(v) for v in np.argwhere(bad)[0])
        raise Unreachable(
            f"{name}: theta{j + 1} must turn by {math.degrees(step[k, j]):.4g} deg between t = "
            f"{t[k]:.6g} s and {t[k + 1]:.6g} s while its rates allow {math.degrees(allowed[k, j]):.3g} "
            f"deg (the end of the chain is on the base axis at a corner, so theta1 would turn in no "
            f"time): pause there, or move the corner off the axis"
        )


def _axis_resolved_or_refuse(
    arm: Lynxmotion, q: NDArray[np.float64], p: NDArray[np.float64], t: NDArray[np.float64], name: str
) -> None:
    """Refuse a path whose samples change shoulder (front to back) without the path going through the base axis.

    Between two such samples the arm would have to pass the axis, which the path does not: the samples hide a
    swing of theta1 by about pi (a path passing close to the axis, faster than its samples can show).
    """
    if len(t) < 2:
        return
    tol = REACH_RTOL * (arm.d1 + arm.L1 + arm.L2 + arm.L3)
    front = np.cos(q[:, 0] - np.arctan2(p[:, 1], p[:, 0])) > 0
    a, b = p[:-1, :2], p[1:, :2]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    miss = np.abs(cross) / np.maximum(np.linalg.norm(b - a, axis=1), np.finfo(float).tiny)  # chord from axis (mm)
    swap = (front[:-1] != front[1:]) & (miss > tol)  # a sample on the axis has its chord within tol too
    if swap.any():
        k = int(np.argmax(swap))
        swing = abs(
            math.remainder(float(np.arctan2(p[k + 1, 1], p[k + 1, 0]) - np.arctan2(p[k, 1], p[k, 0])), 2 * math.pi)
        )
        raise Unreachable(
            f"{name}: between t = {t[k]:.6g} s and {t[k + 1]:.6g} s the end of the chain passes "
            f"{miss[k]:.3g} mm from the base axis, not through it, and theta1 swings by "
            f"{math.degrees(swing):.4g} deg there, faster than the samples show (they change from the "
            f"{'front' if front[k] else 'back'} to the {'front' if front[k + 1] else 'back'} shoulder): "
            f"sample finer, or pass through the axis or further from it"
        )


def _fmt_vec(v: NDArray[np.float64]) -> str:
    return "[" + ", ".join(f"{x:.4g}" for x in v) + "]"


def follow_path(
    arm: Lynxmotion,
    geometries: Sequence[PathGeometry],
    timing: Timing | float,
    *,
    q0: ArrayLike | None = None,
    limits: bool = True,
    name: str = "path",
) -> Trajectory:
    """Move the end effector along path geometries one after the other, each timed by ``timing`` (Eq. 32).

    Each geometry is a leg with its own :class:`SpeedProfile` (so with the trapezoid the arm stops at
    the end of each). The breaks of the motion (leg ends, profile corners, the joints inside a
    geometry) are samples; the IK runs at every sample on one branch (:func:`joint_path`).

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    geometries : sequence of PathGeometry
        The legs (e.g. :class:`Line`), each starting where the previous one ends.
    timing : Timing or float
        The time law and sampling; a number is the speed (mm/s) with the defaults of :class:`Timing`.
    q0 : array_like, shape (5,), optional
        Starting joint vector (its branch is kept). Default: the first pose's solution within the ranges.
    limits : bool
        Require every sample within the joint ranges.
    name : str
        The trajectory's name (and what the path is, in a message).

    Returns
    -------
    Trajectory
        ``qd`` and ``qdd`` by resolved rate from the exact pose rates (``J qd = xd``,
        ``J qdd = xdd - Jdot qd``), ``pd = J(q) qd`` the end-effector velocity (mm/s), ``motion`` the exact
        path, ``continuity`` its class.

    Raises
    ------
    ValueError
        For legs that do not join, a timing out of range, or too many samples.
    kin.Unreachable
        Naming the time and point where the path leaves the workspace or the ranges.

    Examples
    --------
    >>> traj = follow_path(Lynxmotion(L3=0.0), [Line([500, 250, 100, 0, 0], [350, 300, 250, 0, 0])], 50.0)
    >>> round(traj.duration, 6), traj.continuity          # one straight segment at constant speed: smooth
    (4.358899, inf)
    """
    arm = _arm(arm)
    timing = timing if isinstance(timing, Timing) else Timing(timing)
    _geometries_joined_or_refuse(geometries)
    name = _text(name, "name")
    legs, t_end = _timed_legs(geometries, timing)
    motion = _PathMotion(arm, legs)
    t = _motion_samples(motion, timing, t_end)
    poses = motion.poses(t)
    first = poses[0]
    start = keyframe_joints(arm, first[None], limits=limits)[0] if q0 is None else _joint_vector(q0, "q0")
    q = joint_path(arm, poses, t, q0=start, limits=limits, name=name)
    motion.sample_t, motion.sample_q = t, q
    qd, qdd, pd = _rates_followed_or_refuse(arm, motion, q, t, timing, name)
    p = arm.fk(q)[:, :3]
    _axis_resolved_or_refuse(arm, q, p, t, name)
    return Trajectory(
        t=t,
        q=q,
        qd=qd,
        qdd=qdd,
        p=p,
        keyframe_times=np.array([leg.t0 for leg in legs] + [t_end]),
        name=name,
        pd=pd,
        continuity=motion.continuity,
        motion=motion,
    )


def _geometries_joined_or_refuse(geometries: Sequence[PathGeometry]) -> None:
    """Refuse anything but a non-empty sequence of path geometries, each starting where the one before ends."""
    if isinstance(geometries, (str, bytes)) or not isinstance(geometries, Sequence) or not geometries:
        raise ValueError(f"geometries must be a non-empty sequence of path geometries, got {geometries!r:.40}")
    for i, g in enumerate(geometries):
        if not isinstance(g, PathGeometry):
            raise ValueError(f"geometries[{i}] must be a PathGeometry (e.g. a Line), got {g!r:.40}")
    ends = [(g.pose(np.array([g.length]))[0], h.pose(np.array([0.0]))[0]) for g, h in zip(geometries, geometries[1:])]
    for i, (end, start) in enumerate(ends):
        if np.abs(end - start).max() > JOIN_RTOL * max(1.0, float(np.abs(end).max())):
            raise ValueError(f"geometries[{i + 1}] must start where geometries[{i}] ends: {start} != {end}")


def _timed_legs(geometries: Sequence[PathGeometry], timing: Timing) -> tuple[list[_Leg], float]:
    """Each geometry with its own speed profile (Eq. 32), one after the other from ``timing.t0``; and the end time."""
    legs, t_start = [], timing.t0
    for g in geometries:
        law = timing.law(g.length)
        if not (math.isfinite(t_start + law.duration) and t_start + law.duration > t_start):
            raise ValueError(
                f"at speed {timing.speed:g} mm/s a leg of {g.length:g} mm lasts {law.duration:.3g} s, "
                f"which does not advance the clock from t0 = {timing.t0:g} s in floating point"
            )
        legs.append(_Leg(g, law, t_start))
        t_start = t_start + law.duration
    return legs, t_start


def _motion_samples(motion: _PathMotion, timing: Timing, t_end: float) -> NDArray[np.float64]:
    """The sample times of a path motion (its breaks among them), or a message that names the speed."""
    try:
        return sample_times(motion.breaks, timing.dt)
    except ValueError as exc:
        raise ValueError(
            f"at speed {timing.speed:g} mm/s (accel {timing.accel:g} mm/s^2) the motion lasts "
            f"{t_end - timing.t0:.3g} s: {exc}"
        ) from None


def _rates_followed_or_refuse(
    arm: Lynxmotion, motion: _PathMotion, q: NDArray[np.float64], t: NDArray[np.float64], timing: Timing, name: str
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Joint rates and accelerations by resolved rate on the exact pose rates, and the end-effector velocity.

    Checked before returning: finite, the path's own velocity and acceleration reproduced, and every step
    between samples explained by the rates.
    """
    with np.errstate(over="ignore", invalid="ignore"):
        rates, accels = motion.pose_rates(t), motion.pose_accelerations(t)
        qd, qdd, bias = _joint_rates(arm, q, rates, accels)
        J = arm.jacobian(q)[:, :3]  # the position rows, once for the velocity and the acceleration
        pd = np.einsum("nij,nj->ni", J, qd)
        reached = np.einsum("nij,nj->ni", J, qdd) + bias[:, :3]
    _finite_or_refuse(
        [qd, qdd, pd],
        f"the motion is too fast for floating point: speed {timing.speed:g} mm/s and "
        f"accel {timing.accel:g} mm/s^2 make the joint accelerations overflow",
    )
    _motion_followed_or_refuse(arm, q, t, pd, reached, rates[:, :3], accels[:, :3], name)
    _steps_explained_or_refuse(q, qd, qdd, t, name)
    return qd, qdd, pd


def straight_line(
    arm: Lynxmotion,
    keyframes: ArrayLike,
    speed: float | Timing,
    *,
    profile: Profile = "constant",
    accel: float | None = None,
    dt: float = 0.05,
    t0: float = 0.0,
    q0: ArrayLike | None = None,
    limits: bool = True,
) -> Trajectory:
    r"""The end effector on straight segments between keyframes (Eq. 31; Eq. 32 with corrected timing).

    Segment :math:`i` of length :math:`\ell_i = \lVert K_{i+1} - K_i \rVert` takes :math:`\ell_i / v`
    seconds with the constant profile, so every keyframe is reached exactly at the time the report's
    Eq. 32 intends (it prints :math:`\lVert \mathbf{d}_i \rVert / v` of a unit vector, and its
    Appendix C steps a fixed increment per tick and overshoots the keyframe). The trapezoidal profile
    accelerates at ``accel`` to ``speed``, cruises and decelerates, so the velocity is zero at every
    keyframe; a segment too short to reach ``speed`` gets a triangular profile. The wrist angles
    ``psi, mu`` are interpolated linearly along with the position. IK runs at every sample and keeps
    one branch along the path.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    keyframes : array_like, shape (K, 5)
        Poses (mm, rad), K >= 2, no two consecutive ones at the same position.
    speed : float or Timing
        End-effector speed (mm/s), positive; or a whole :class:`Timing` (then leave the four timing
        keywords at their defaults).
    profile : {"constant", "trapezoid"}
    accel : float, optional
        Acceleration of the trapezoid (mm/s^2); default ``speed`` per 0.5 s.
    dt : float
        Largest sample spacing (s); keyframe times and profile corners are always samples.
    t0 : float
        Start time (s).
    q0 : array_like, shape (5,), optional
        Starting joint vector: the branch is the one nearest to it. Default: the first keyframe's
        solution within the ranges.
    limits : bool
        Require every sample within the joint ranges.

    Returns
    -------
    Trajectory
        ``qd``, ``qdd`` exact from the Jacobian and its time derivative (as :func:`follow_path`), ``pd`` the
        end-effector velocity ``J(q) qd`` (mm/s), shape (N, 3); ``continuity`` 0 (constant speed, the
        velocity turns at the keyframes) or 1 (trapezoid).

    Raises
    ------
    ValueError
        For a zero-length segment, a non-positive speed, accel or dt, NaN, or too many samples.
    kin.Unreachable
        Naming the keyframe, or the time and point where the path leaves the workspace or the ranges.

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> traj = straight_line(Lynxmotion(L3=0.0), TABLE2, speed=50.0)
    >>> traj.keyframe_times.round(4).tolist()
    [0.0, 4.3589, 8.1006, 13.1996, 19.6803]
    """
    arm = _arm(arm)
    if isinstance(speed, Timing):
        if (profile, accel, dt, t0) != ("constant", None, 0.05, 0.0):
            raise ValueError("speed is a Timing: give profile, accel, dt and t0 in it, not as keywords as well")
        timing = speed
    else:
        timing = Timing(speed, profile, accel, dt, t0)
    P = _keyframe_array(keyframes, "keyframes", at_least=2)
    with np.errstate(over="ignore", invalid="ignore"):
        lengths = _norms(np.diff(P, axis=0)[:, :3])
    short = ~(lengths > MIN_LENGTH)
    if short.any():
        k = int(np.argmax(short))
        raise ValueError(
            f"keyframes K{k} and K{k + 1} are at the same position: a straight segment of zero "
            f"length has no direction or duration (remove the repeat, or use free_motion to dwell)"
        )
    start = _joint_vector(q0, "q0") if q0 is not None else None
    keys = keyframe_joints(arm, P, limits=limits)  # every keyframe first: name the one out of reach
    lines = [Line(a, b) for a, b in zip(P[:-1], P[1:])]
    return follow_path(
        arm,
        lines,
        timing,
        q0=keys[0] if start is None else start,
        limits=limits,
        name=f"straight line ({timing.profile}, {timing.speed:g} mm/s)",
    )
