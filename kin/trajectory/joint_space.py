"""Trajectories in joint space: cubic (Eq. 22) and quintic free motion, and joint paths."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import durations as _durations
from .._check import finite_array, finite_scalar, option, positive_scalar
from ..errors import Unreachable
from ..lynx import Lynxmotion
from ..ppoly import PiecewisePolynomial
from .container import Trajectory
from .keyframes import _beyond_reach, _finite_or_refuse, _times, sample_times
from .options import MAX_JOINT_ANGLE, Kind, _arm, _flag, _joint_vector, _keyframe_array, _text
from .paths import _SplineMotion
from .rates import _task_velocity


def free_motion(
    arm: Lynxmotion,
    q_keyframes: ArrayLike,
    durations: ArrayLike = 2.0,
    *,
    kind: Kind = "cubic",
    dt: float = 0.01,
    t0: float = 0.0,
    times: ArrayLike | None = None,
) -> Trajectory:
    r"""Joint-space motion through keyframes, at rest at each one: the cubic of Eq. 22, or a quintic.

    Per joint and segment of duration :math:`T`, ``kind="cubic"`` is Eq. 22 with the velocity of Eq. 23,
    and solves the conditions Eq. 24, Eq. 25 and Eq. 26:
    :math:`\theta(\tau) = \theta_0 + \Delta\,(3s^2 - 2s^3)`, :math:`s = \tau / T`, i.e. coefficients
    :math:`[p_3, p_2, p_1, p_0] = [-2\Delta/T^3, 3\Delta/T^2, 0, \theta_0]` (the report's ``getCoeff``
    is this with :math:`T = 2` written in: see :func:`kin.report.get_coeff`); ``kind="quintic"`` also has
    zero acceleration at the keyframes: :math:`\theta_0 + \Delta\,(10s^3 - 15s^4 + 6s^5)`. The example
    below is the report's worked example, Eq. 27, Eq. 28, Eq. 29 and Eq. 30: :math:`p_{2,1}` from K0 to K1.
    Appendix B's free motion is this cubic, sampled every 0.01 s (its velocity plot is not:
    :func:`kin.report.appendix_b_velocity`).

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    q_keyframes : array_like, shape (K, 5)
        Joint vectors at the keyframes (rad), K >= 2.
    durations : float or array_like, shape (K - 1,)
        Segment durations (s); the report's equal allocation is 2 s each.
    kind : {"cubic", "quintic"}
    dt : float
        Largest sample spacing (s); keyframe times are always samples.
    t0 : float
        Start time (s).
    times : array_like, optional
        Sample at these times instead (s, strictly increasing, within the trajectory).

    Returns
    -------
    Trajectory
        With ``spline``, the :class:`kin.ppoly.PiecewisePolynomial` of the joints, ``pd`` the end-effector
        velocity ``J(q) qd`` (mm/s), and ``continuity`` from the spline's jumps (1 for the cubic and 2 for the quintic
        through interior keyframes; ``math.inf`` for a single segment).

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> arm = Lynxmotion(L3=0.0)
    >>> traj = free_motion(arm, keyframe_joints(arm, TABLE2, limits=False, elbow="down"))
    >>> traj.spline.coefficients[0, ::-1, 1].round(5).tolist()   # p_{2,1}, highest power first
    [-0.01405, 0.04215, 0.0, -0.37174]
    """
    arm = _arm(arm)
    option(kind, "kind", ("cubic", "quintic"))
    Q = _keyframe_array(q_keyframes, "q_keyframes", at_least=2)
    if np.abs(Q).max() > MAX_JOINT_ANGLE:
        raise ValueError(
            f"q_keyframes must hold angles below {MAX_JOINT_ANGLE:g} rad in size, got {np.abs(Q).max():g} rad"
        )
    T = _durations(durations, len(Q) - 1)
    dt = positive_scalar(dt, "dt", unit="s")
    t0 = finite_scalar(t0, "t0", unit="s")
    delta = np.diff(Q, axis=0)  # (M, 5)
    Tc = T[:, None]
    c = np.zeros((len(T), 6 if kind == "quintic" else 4, 5))
    c[:, 0] = Q[:-1]  # Eq. 24: each segment starts at its keyframe
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if kind == "cubic":  # Eq. 25 and Eq. 26: the next keyframe at T, at rest at both ends (p1 = 0)
            c[:, 2], c[:, 3] = 3 * delta / Tc**2, -2 * delta / Tc**3
        else:
            c[:, 3], c[:, 4], c[:, 5] = 10 * delta / Tc**3, -15 * delta / Tc**4, 6 * delta / Tc**5
    too_fast = (
        f"durations down to {T.min():g} s are too short for floating point: the joint "
        f"accelerations overflow (use longer durations)"
    )
    _finite_or_refuse([c], too_fast)
    spline = PiecewisePolynomial(c, T, t0=t0)
    t = sample_times(spline.breaks, dt) if times is None else _times(times, spline.breaks)
    try:
        q, qd, qdd = spline(t), spline(t, 1), spline(t, 2)  # Eq. 22 and its derivatives (Eq. 23)
    except ValueError:
        raise ValueError(too_fast) from None
    motion = _SplineMotion(arm, spline)
    with np.errstate(over="ignore", invalid="ignore"):
        pd = _task_velocity(arm, q, qd)
    _finite_or_refuse([pd], too_fast)
    return Trajectory(
        t=t,
        q=q,
        qd=qd,
        qdd=qdd,
        p=arm.fk(q)[:, :3],
        keyframe_times=spline.breaks,
        name=f"free motion ({kind})",
        pd=pd,
        spline=spline,
        continuity=motion.continuity,
        motion=motion,
    )


def joint_path(
    arm: Lynxmotion,
    poses: ArrayLike,
    t: ArrayLike,
    *,
    q0: ArrayLike | None = None,
    limits: bool = True,
    name: str = "path",
) -> NDArray[np.float64]:
    """IK along sampled poses on one branch; refuse, naming time and point, where the arm cannot follow.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    poses : array_like, shape (N, 5)
        Poses along the path (mm, rad), N >= 1.
    t : array_like, shape (N,)
        Their times (s), for the message.
    q0 : array_like, shape (5,), optional
        Joint vector the path starts from (its branch is kept).
    limits : bool
        Also require every sample within the joint ranges.
    name : str
        What the path is, for the message.

    Returns
    -------
    q : ndarray, shape (N, 5)
        Joint angles (rad), continuous along the path.

    Raises
    ------
    kin.Unreachable
        At the first sample that cannot be reached (or only outside the ranges).

    Examples
    --------
    >>> joint_path(Lynxmotion(), [[400, 0, 200, 0, 0], [900, 0, 200, 0, 0]], [0.0, 1.0])
    Traceback (most recent call last):
    ...
    kin.errors.Unreachable: path: the point (900.0, 0.0, 200.0) mm at t = 1.000 s cannot be reached
    """
    arm = _arm(arm)
    poses = _keyframe_array(poses, "poses")
    t = finite_array(t, "t", ndim=(1,))
    if len(t) != len(poses):
        raise ValueError(f"t must have one time per pose: {len(t)} times for {len(poses)} poses")
    start = None if q0 is None else _joint_vector(q0, "q0")
    limits = _flag(limits, "limits")
    name = _text(name, "name")
    far = _beyond_reach(arm, poses)  # no IK (nor overflow) for points no arm of this size reaches
    q = np.full((len(poses), 5), np.nan)
    if far > 0:
        q[:far] = arm.ik_path(poses[:far], q0=start)
    bad = np.isnan(q[:, 0])
    if limits and not bad.all():
        bad |= ~np.where(bad, True, arm.within_limits(np.nan_to_num(q)))
    if bad.any():
        i = int(np.argmax(bad))
        point = ", ".join(f"{v:.1f}" if abs(v) < 1e6 else f"{v:.6g}" for v in poses[i, :3])
        why = "cannot be reached" if np.isnan(q[i, 0]) else "is only reachable outside the joint ranges"
        raise Unreachable(f"{name}: the point ({point}) mm at t = {t[i]:.3f} s {why}")
    return q
