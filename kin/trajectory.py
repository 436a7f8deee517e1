r"""Trajectories between keyframes for the Lynxmotion arm (report section 1.5).

Every generator returns a :class:`Trajectory`: sample times ``t`` in seconds,
joint angles ``q`` (rad), velocities ``qd`` (rad/s) and accelerations ``qdd``
(rad/s^2), and the end-effector positions ``p`` (mm), computed by the FK of
``q`` so that they show what the arm actually does.

* :func:`free_motion`: a cubic (Eqs. 22-30) or quintic per joint and segment,
  at rest at every keyframe, built on :class:`PiecewisePolynomial`.
* :func:`straight_line`: the end effector moves along the segments between
  keyframes at a given speed, arriving at each keyframe exactly at
  ``length / speed`` (constant profile) or with a trapezoidal speed profile.
* :func:`kin.obstacles.avoid_sphere` (in its own module): a path from A to B that
  keeps a required clearance from a spherical obstacle along its whole length.

Lengths in mm, angles in rad, times in s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from ._check import choice, finite_array
from ._check import durations as _durations
from .errors import Unreachable
from .ppoly import PiecewisePolynomial

if TYPE_CHECKING:  # pragma: no cover
    from .obstacles import ClearanceReport

__all__ = ["Trajectory", "SpeedProfile", "keyframe_joints", "free_motion", "straight_line", "speed_profile",
           "sample_times", "joint_path", "check_motion"]


@dataclass(eq=False)
class Trajectory:
    """Joint and end-effector samples of a motion.

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s).
    q, qd, qdd : ndarray, shape (N, 5)
        Joint angles (rad), velocities (rad/s), accelerations (rad/s^2).
    p : ndarray, shape (N, 3)
        End-effector positions from the FK of ``q`` (mm).
    keyframe_times : ndarray, shape (K,)
        Times at which the keyframes are reached (s).
    name : str
    pd : ndarray, shape (N, 3), optional
        End-effector velocity (mm/s), where the generator knows it.
    spline : PiecewisePolynomial, optional
        The joint-space piecewise polynomial, for motions that are one (free motion).
    clearance : kin.obstacles.ClearanceReport, optional
        Clearances from an obstacle, for motions planned around one.
    continuity : int, optional
        The motion's continuity class: the highest derivative order of ``q(t)`` that is continuous
        everywhere on ``[t[0], t[-1]]`` (0: the velocity jumps somewhere; 1: the acceleration jumps;
        ...). The generator records it; integrals of squared higher derivatives are infinite.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    p: np.ndarray
    keyframe_times: np.ndarray
    name: str = ""
    pd: np.ndarray | None = None
    spline: PiecewisePolynomial | None = None
    clearance: ClearanceReport | None = None
    continuity: int | None = None

    @property
    def duration(self):
        """Duration (s)."""
        return float(self.t[-1] - self.t[0])

    def path_length(self):
        """Length of the end-effector path (mm), summed over the samples."""
        return float(np.sum(np.linalg.norm(np.diff(self.p, axis=0), axis=1)))

    def peak_joint_speed(self):
        """Largest absolute joint velocity over all joints and samples (rad/s)."""
        return float(np.max(np.abs(self.qd)))

    def squared_jerk(self):
        """Integral over time of the squared joint jerk, summed over joints (rad^2/s^5).

        The jerk is the time derivative of ``qdd`` by second-order finite
        differences on the samples.
        """
        jerk = np.gradient(self.qdd, self.t, axis=0)
        return float(np.trapezoid(np.sum(jerk**2, axis=1), self.t))

    def summary(self):
        """The comparison figures: duration (s), path length (mm), peak joint speed (rad/s), squared jerk."""
        return {"duration [s]": self.duration, "path length [mm]": self.path_length(),
                "peak joint speed [rad/s]": self.peak_joint_speed(),
                "integral of squared jerk [rad^2/s^5]": self.squared_jerk()}

    def at(self, time):
        """Index of the sample nearest to ``time`` (s), for scrubbing along the trajectory."""
        return int(np.argmin(np.abs(self.t - float(time))))

    def to_csv(self, path):
        """Write ``t, theta1..theta5, x, y, z`` (s, rad, mm) to a CSV file with a header line."""
        data = np.column_stack([self.t, self.q, self.p])
        header = "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,theta5_rad,x_mm,y_mm,z_mm"
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


def keyframe_joints(arm, keyframes, *, limits=True, elbow="up", shoulder="front"):
    """Check a task (Eq. 21) and return the joint vector of every keyframe.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    keyframes : array_like, shape (K, 5)
        Poses ``[x, y, z, psi, mu]`` (mm, rad).
    limits : bool
        Require every keyframe solution to lie within the joint ranges.
    elbow, shoulder : str
        Preferred branch (see :meth:`kin.lynx.Lynxmotion.ik`).

    Returns
    -------
    q : ndarray, shape (K, 5)

    Raises
    ------
    kin.Unreachable
        Naming the first keyframe that cannot be reached (within the ranges).

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> keyframe_joints(Lynxmotion(L3=0.0), TABLE2).shape
    (5, 5)
    """
    P = finite_array(keyframes, "keyframes", last=5, ndim=(2,))
    q = arm.ik(P, elbow=elbow, shoulder=shoulder, limits=limits)
    bad = np.isnan(q[:, 0])
    if bad.any():
        k = int(np.argmax(bad))
        try:
            arm.ik(P[k], elbow=elbow, shoulder=shoulder, limits=limits)
        except Unreachable as exc:
            raise Unreachable(f"keyframe K{k} cannot be reached: {exc}") from None
    return q


def sample_times(breaks, dt):
    """Sample times with spacing <= dt that include every break exactly (vectorised)."""
    T = np.diff(breaks)
    n = np.maximum(1, np.ceil(T / dt - 1e-9).astype(int))
    seg = np.repeat(np.arange(len(T)), n)
    local = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    t = breaks[seg] + T[seg] * local / n[seg]
    return np.append(t, breaks[-1])


def free_motion(arm, q_keyframes, durations=2.0, *, kind="cubic", dt=0.01, t0=0.0, times=None):
    r"""Joint-space motion through keyframes, at rest at each one (Eqs. 22-30).

    Per joint and segment, ``kind="cubic"`` solves Eqs. 24-26:
    :math:`\theta(\tau) = \theta_0 + \Delta\,(3s^2 - 2s^3)`, :math:`s = \tau / T`,
    i.e. coefficients :math:`[p_3, p_2, p_1, p_0] = [-2\Delta/T^3, 3\Delta/T^2, 0, \theta_0]`;
    ``kind="quintic"`` also has zero acceleration at the keyframes:
    :math:`\theta_0 + \Delta\,(10s^3 - 15s^4 + 6s^5)`.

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
        Sample at these times instead (s, within the trajectory).

    Returns
    -------
    Trajectory
        With ``spline``, the :class:`kin.ppoly.PiecewisePolynomial` of the joints.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> arm = Lynxmotion(L3=0.0)
    >>> traj = free_motion(arm, keyframe_joints(arm, TABLE2, limits=False, elbow="down"))
    >>> traj.spline.coefficients[0, ::-1, 1].round(5).tolist()   # p_{2,1}, highest power first
    [-0.01405, 0.04215, 0.0, -0.37174]
    """
    choice(kind, "kind", ("cubic", "quintic"))
    Q = finite_array(q_keyframes, "q_keyframes", last=5, ndim=(2,))
    if len(Q) < 2:
        raise ValueError(f"free_motion needs at least 2 keyframes, got {len(Q)}")
    T = _durations(durations, len(Q) - 1)
    if float(finite_array(dt, "dt")) <= 0:
        raise ValueError(f"dt must be positive, got {dt}")
    delta = np.diff(Q, axis=0)                                    # (M, 5)
    Tc = T[:, None]
    c = np.zeros((len(T), 6 if kind == "quintic" else 4, 5))
    c[:, 0] = Q[:-1]
    if kind == "cubic":
        c[:, 2], c[:, 3] = 3 * delta / Tc**2, -2 * delta / Tc**3
    else:
        c[:, 3], c[:, 4], c[:, 5] = 10 * delta / Tc**3, -15 * delta / Tc**4, 6 * delta / Tc**5
    spline = PiecewisePolynomial(c, T, t0=t0)
    t = sample_times(spline.breaks, dt) if times is None else np.atleast_1d(finite_array(times, "times"))
    q = spline(t)
    return Trajectory(t=t, q=q, qd=spline(t, 1), qdd=spline(t, 2), p=arm.fk(q)[:, :3],
                      keyframe_times=spline.breaks, name=f"free motion ({kind})", spline=spline,
                      continuity=1 if kind == "cubic" else 2)


class SpeedProfile(NamedTuple):
    """A time law along a path piece: its duration (s) and arc length s(tau) (mm), speed and acceleration."""

    duration: float
    s: Callable[[np.ndarray], np.ndarray]
    sd: Callable[[np.ndarray], np.ndarray]
    sdd: Callable[[np.ndarray], np.ndarray]


def speed_profile(length, speed, profile="constant", accel=None):
    """The time law of one path piece of ``length`` mm at ``speed`` mm/s.

    ``"constant"``: ``s = speed * tau``. ``"trapezoid"``: accelerate at ``accel`` (mm/s^2, default
    ``speed`` per 0.5 s) to ``speed``, cruise, decelerate to rest; a piece too short to reach
    ``speed`` gets a triangle. The arguments are assumed checked (see :func:`check_motion`).

    Examples
    --------
    >>> law = speed_profile(100.0, 50.0, "trapezoid", accel=100.0)   # 0.5 s ramps, 1.5 s cruise
    >>> law.duration, float(law.sd(np.array([1.0]))[0])
    (2.5, 50.0)
    """
    if profile == "constant":
        T = length / speed
        return SpeedProfile(T, (lambda tau: speed * tau), (lambda tau: np.full_like(tau, speed)),
                            (lambda tau: 0 * tau))
    accel = speed / 0.5 if accel is None else accel
    ramp = speed / accel
    if length >= speed * ramp:                                    # accelerate, cruise, decelerate
        T, v, ta = length / speed + ramp, speed, ramp
    else:                                                         # too short to reach the speed: a triangle
        ta = np.sqrt(length / accel)
        T, v = 2 * ta, accel * ta

    def s(tau):
        return np.where(tau < ta, 0.5 * accel * tau**2,
                        np.where(tau <= T - ta, 0.5 * accel * ta**2 + v * (tau - ta),
                                 length - 0.5 * accel * (T - tau) ** 2))

    def sd(tau):
        return np.where(tau < ta, accel * tau, np.where(tau <= T - ta, v, accel * (T - tau)))

    def sdd(tau):
        return np.where(tau < ta, accel, np.where(tau <= T - ta, 0.0, -accel))

    return SpeedProfile(T, s, sd, sdd)


def joint_path(arm, poses, t, *, q0=None, limits=True, name="path"):
    """IK along sampled poses on one branch; refuse, naming time and point, where the arm cannot follow.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    poses : array_like, shape (N, 5)
        Poses along the path (mm, rad).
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
    >>> from kin.lynx import Lynxmotion
    >>> joint_path(Lynxmotion(), [[400, 0, 200, 0, 0], [900, 0, 200, 0, 0]], [0.0, 1.0])
    Traceback (most recent call last):
    ...
    kin.errors.Unreachable: path: the point (900.0, 0.0, 200.0) mm at t = 1.000 s cannot be reached
    """
    poses = finite_array(poses, "poses", last=5, ndim=(2,))
    t = finite_array(t, "t", ndim=(1,))
    if len(t) != len(poses):
        raise ValueError(f"t must have one time per pose: {len(t)} times for {len(poses)} poses")
    q = arm.ik_path(poses, q0=q0)
    bad = np.isnan(q[:, 0])
    if limits and not bad.all():
        bad |= ~np.where(bad, True, arm.within_limits(np.nan_to_num(q)))
    if bad.any():
        i = int(np.argmax(bad))
        x, y, z = poses[i, :3]
        why = "cannot be reached" if np.isnan(q[i, 0]) else "is only reachable outside the joint ranges"
        raise Unreachable(f"{name}: the point ({x:.1f}, {y:.1f}, {z:.1f}) mm at t = {t[i]:.3f} s {why}")
    return q


def _from_poses(arm, poses, t, keyframe_times, name, q0, limits, *, pd=None, continuity=None):
    """A Trajectory that follows sampled poses (joint velocities by finite differences)."""
    q = joint_path(arm, poses, t, q0=q0, limits=limits, name=name)
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    return Trajectory(t=t, q=q, qd=qd, qdd=qdd, p=arm.fk(q)[:, :3], keyframe_times=keyframe_times, name=name, pd=pd,
                      continuity=continuity)


def check_motion(speed, accel, profile, dt):
    """Check the timing arguments of a Cartesian motion; return the acceleration (default: ``speed`` in 0.5 s)."""
    choice(profile, "profile", ("constant", "trapezoid"))
    accel = speed / 0.5 if accel is None else accel
    for value, name in ((speed, "speed"), (dt, "dt")) + (((accel, "accel"),) if profile == "trapezoid" else ()):
        v = float(finite_array(value, name))
        if v <= 0:
            raise ValueError(f"{name} must be positive, got {v:g}")
    return accel


def straight_line(arm, keyframes, speed, *, profile="constant", accel=None, dt=0.05, t0=0.0, q0=None,
                  limits=True):
    """The end effector on straight segments between keyframes (Eqs. 31-32, corrected timing).

    Segment ``k`` of length ``l_k`` takes ``l_k / speed`` seconds with the
    constant profile, so every keyframe is reached exactly at the time the
    report's Eq. 32 intends (its Appendix C steps a fixed increment per tick and
    overshoots the keyframe). The trapezoidal profile accelerates at
    ``accel`` to ``speed``, cruises and decelerates, so the velocity is zero
    at every keyframe; a segment too short to reach ``speed`` gets a triangular
    profile. The wrist angles ``psi, mu`` are interpolated linearly along with
    the position. IK runs at every sample and keeps one branch along the path.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    keyframes : array_like, shape (K, 5)
        Poses (mm, rad), K >= 2, no two consecutive ones at the same position.
    speed : float
        End-effector speed (mm/s), positive.
    profile : {"constant", "trapezoid"}
    accel : float
        Acceleration of the trapezoid (mm/s^2); default ``speed`` per 0.5 s.
    dt : float
        Largest sample spacing (s); keyframe times are always samples.
    t0 : float
        Start time (s).
    q0 : array_like, shape (5,), optional
        Starting joint vector: the branch is the one nearest to it. Default:
        the first keyframe's solution within the ranges.
    limits : bool
        Require every sample within the joint ranges.

    Returns
    -------
    Trajectory
        ``pd`` holds the commanded end-effector velocity (mm/s), shape (N, 3).

    Raises
    ------
    ValueError
        For a zero-length segment, a non-positive speed, accel or dt, or NaN.
    kin.Unreachable
        Naming the time and point where the path leaves the workspace or the ranges.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> traj = straight_line(Lynxmotion(L3=0.0), TABLE2, speed=50.0)
    >>> traj.keyframe_times.round(4).tolist()
    [0.0, 4.3589, 8.1006, 13.1996, 19.6803]
    """
    P = finite_array(keyframes, "keyframes", last=5, ndim=(2,))
    if len(P) < 2:
        raise ValueError(f"straight_line needs at least 2 keyframes, got {len(P)}")
    accel = check_motion(speed, accel, profile, dt)
    step = np.diff(P, axis=0)
    lengths = np.linalg.norm(step[:, :3], axis=1)
    if np.any(lengths <= 1e-9):
        k = int(np.argmax(lengths <= 1e-9))
        raise ValueError(f"keyframes K{k} and K{k + 1} are at the same position: a straight segment of zero "
                         f"length has no direction or duration (remove the repeat, or use free_motion to dwell)")
    laws = [speed_profile(length, float(speed), profile, float(accel)) for length in lengths]  # one per segment
    T = np.array([law[0] for law in laws])
    breaks = t0 + np.concatenate([[0.0], np.cumsum(T)])
    t = sample_times(breaks, dt)
    k = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, len(T) - 1)
    tau = np.clip(t - breaks[k], 0.0, T[k])
    s, sd = np.empty_like(t), np.empty_like(t)
    for j, (_, fs, fsd, _) in enumerate(laws):  # the few segments; each evaluates all of its samples at once
        mask = k == j
        s[mask], sd[mask] = fs(tau[mask]), fsd(tau[mask])
    frac = np.clip(s / lengths[k], 0.0, 1.0)
    poses = P[k] + frac[:, None] * step[k]
    poses[-1] = P[-1]
    direction = step[k, :3] / lengths[k, None]
    q0 = keyframe_joints(arm, P[:1], limits=limits)[0] if q0 is None else q0
    # constant speed: the velocity turns at every interior keyframe; trapezoid: the acceleration jumps
    return _from_poses(arm, poses, t, breaks, f"straight line ({profile}, {speed:g} mm/s)", q0, limits,
                       pd=direction * sd[:, None], continuity=0 if profile == "constant" else 1)


