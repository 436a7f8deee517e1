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
* :func:`avoid_sphere`: a path from A to B that keeps a required clearance from
  a spherical obstacle along its whole length.

Lengths in mm, angles in rad, times in s.
"""

import warnings
from dataclasses import dataclass, field

import numpy as np

from ._check import choice, finite_array
from .errors import Unreachable

__all__ = ["PiecewisePolynomial", "Trajectory", "keyframe_joints", "free_motion", "straight_line",
           "avoid_sphere", "sphere_clearance", "link_clearance", "TABLE2"]

#: The keyframes of the report's Table 2 / Eq. 21: rows [x, y, z, psi, mu] (mm, rad).
TABLE2 = np.array([[500.0, 250.0, 100.0, 0.0, 0.0],
                   [350.0, 300.0, 250.0, 0.0, 0.0],
                   [200.0, 400.0, 300.0, 0.0, 0.0],
                   [150.0, 200.0, 150.0, 0.0, 0.0],
                   [400.0, 0.0, 100.0, 0.0, 0.0]])


def _durations(durations, m):
    T = finite_array(durations, "durations")
    T = np.broadcast_to(T, (m,)).astype(float) if T.ndim == 0 else T
    if T.shape != (m,):
        raise ValueError(f"durations must be a scalar or have shape ({m},) for {m} segments, got {T.shape}")
    if np.any(T <= 0):
        k = int(np.argmax(T <= 0))
        raise ValueError(f"durations must be positive: segment {k} has duration {T[k]:g} s")
    return T


class PiecewisePolynomial:
    r"""Polynomial segments in local time, evaluated at global times (vectorised).

    Segment ``k`` is :math:`p_k(\tau) = \sum_j c_{k,j} \tau^j` for
    :math:`0 \le \tau \le T_k`, starting at global time
    :math:`t_0 + T_0 + \dots + T_{k-1}`. Local time keeps the powers small
    (the report's global-time form grows as :math:`t^n`).

    Parameters
    ----------
    coefficients : array_like, shape (M, n + 1, D)
        Ascending powers of local time, per segment and dimension.
    durations : array_like, shape (M,)
        Segment durations (s), positive.
    t0 : float
        Start time (s).

    Examples
    --------
    >>> pp = PiecewisePolynomial([[[0.0], [0.0], [3.0], [-2.0]]], [1.0])   # 3 t^2 - 2 t^3
    >>> pp([0.0, 0.5, 1.0])[:, 0].tolist(), float(pp([0.5], nu=1)[0, 0])
    ([0.0, 0.5, 1.0], 1.5)
    """

    def __init__(self, coefficients, durations, t0=0.0):
        c = finite_array(coefficients, "coefficients", ndim=(3,))
        self.coefficients = c
        self.durations = _durations(durations, c.shape[0])
        self.t0 = float(finite_array(t0, "t0"))
        self.breaks = self.t0 + np.concatenate([[0.0], np.cumsum(self.durations)])

    @property
    def order(self):
        """Polynomial order n (degree of the segments)."""
        return self.coefficients.shape[1] - 1

    @property
    def duration(self):
        """Total duration (s)."""
        return float(self.breaks[-1] - self.t0)

    def derivative_coefficients(self, nu):
        """Coefficients of the ``nu``-th derivative, shape (M, n + 1 - nu, D)."""
        c = self.coefficients
        j = np.arange(c.shape[1])
        factor = np.ones(c.shape[1])
        for i in range(nu):  # falling factorial j (j-1) ... (j-nu+1), nu is small
            factor = factor * (j - i)
        return (c * factor[None, :, None])[:, nu:]

    def __call__(self, t, nu=0):
        """Values (``nu = 0``) or ``nu``-th derivatives at global times ``t``.

        Parameters
        ----------
        t : array_like, shape (N,)
            Times (s) within ``[t0, t0 + duration]`` (1e-9 s of slack).
        nu : int
            Derivative order.

        Returns
        -------
        ndarray, shape (N, D)
        """
        t = np.atleast_1d(finite_array(t, "t"))
        if isinstance(nu, bool) or not isinstance(nu, (int, np.integer)) or nu < 0:
            raise ValueError(f"nu must be a non-negative integer, got {nu!r}")
        lo, hi = self.breaks[0], self.breaks[-1]
        if np.any(t < lo - 1e-9) or np.any(t > hi + 1e-9):
            bad = t[(t < lo - 1e-9) | (t > hi + 1e-9)][0]
            raise ValueError(f"time {bad:g} s is outside the trajectory [{lo:g}, {hi:g}] s")
        k = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.durations) - 1)
        tau = np.clip(t - self.breaks[k], 0.0, self.durations[k])
        if nu > self.order:
            return np.zeros((len(t), self.coefficients.shape[2]))
        c = self.derivative_coefficients(nu)[k]              # (N, n + 1 - nu, D)
        out = c[:, -1]
        for j in range(c.shape[1] - 2, -1, -1):              # Horner over the powers, not over samples
            out = out * tau[:, None] + c[:, j]
        return out

    def integral_of_squared(self, nu):
        r"""Exact :math:`\sum_k \int_0^{T_k} \lVert p_k^{(\nu)}(\tau) \rVert^2 d\tau`, summed over dimensions."""
        c = self.derivative_coefficients(nu)                   # (M, m, D)
        m = c.shape[1]
        if m == 0:
            return 0.0
        p = np.arange(m)
        powers = p[:, None] + p[None, :] + 1                   # int_0^T tau^(i+j) = T^(i+j+1) / (i+j+1)
        H = self.durations[:, None, None] ** powers / powers   # (M, m, m)
        return float(np.einsum("kid,kij,kjd->", c, H, c))


@dataclass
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
    info : dict
        Extra figures of a generator (clearances, the path, ...).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    p: np.ndarray
    keyframe_times: np.ndarray
    name: str = ""
    info: dict = field(default_factory=dict)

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


def _sample_times(breaks, dt):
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
        With ``info["spline"]``, the :class:`PiecewisePolynomial` of the joints.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> arm = Lynxmotion(L3=0.0)
    >>> traj = free_motion(arm, keyframe_joints(arm, TABLE2, limits=False, elbow="down"))
    >>> traj.info["spline"].coefficients[0, ::-1, 1].round(5).tolist()   # p_{2,1}, highest power first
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
    t = _sample_times(spline.breaks, dt) if times is None else np.atleast_1d(finite_array(times, "times"))
    q = spline(t)
    return Trajectory(t=t, q=q, qd=spline(t, 1), qdd=spline(t, 2), p=arm.fk(q)[:, :3],
                      keyframe_times=spline.breaks, name=f"free motion ({kind})", info={"spline": spline})


def _time_law(length, speed, profile, accel):
    """Duration and arc-length functions s(tau), sdot(tau) of one path piece (mm, s)."""
    if profile == "constant":
        T = length / speed
        return T, (lambda tau: speed * tau), (lambda tau: np.full_like(tau, speed)), (lambda tau: 0 * tau)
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

    return T, s, sd, sdd


def _follow(arm, poses, t, keyframe_times, name, q0, limits, *, pd=None, info=None):
    """IK along sampled poses on one branch, with reachability and limit checks naming time and point."""
    q = arm.ik_path(poses, q0=q0)
    bad = np.isnan(q[:, 0])
    if limits and not bad.all():
        bad |= ~np.where(bad, True, arm.within_limits(np.nan_to_num(q)))
    if bad.any():
        i = int(np.argmax(bad))
        x, y, z = poses[i, :3]
        why = "cannot be reached" if np.isnan(q[i, 0]) else "is only reachable outside the joint ranges"
        raise Unreachable(f"{name}: the point ({x:.1f}, {y:.1f}, {z:.1f}) mm at t = {t[i]:.3f} s {why}")
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    info = dict(info or {})
    if pd is not None:
        info["end_effector_velocity"] = pd
    return Trajectory(t=t, q=q, qd=qd, qdd=qdd, p=arm.fk(q)[:, :3], keyframe_times=keyframe_times, name=name,
                      info=info)


def _check_motion(speed, accel, profile, dt):
    """Check the timing arguments; return the acceleration (default: reach ``speed`` in 0.5 s)."""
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
        ``info["end_effector_velocity"]`` holds the commanded velocity (mm/s), shape (N, 3).

    Raises
    ------
    ValueError
        For a zero-length segment, a non-positive speed, accel or dt, or NaN.
    kin.Unreachable
        Naming the time and point where the path leaves the workspace or the ranges.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> traj = straight_line(Lynxmotion(L3=0.0), TABLE2, speed=50.0)
    >>> traj.keyframe_times.round(4).tolist()
    [0.0, 4.3589, 8.1006, 13.1996, 19.6803]
    """
    P = finite_array(keyframes, "keyframes", last=5, ndim=(2,))
    if len(P) < 2:
        raise ValueError(f"straight_line needs at least 2 keyframes, got {len(P)}")
    accel = _check_motion(speed, accel, profile, dt)
    step = np.diff(P, axis=0)
    lengths = np.linalg.norm(step[:, :3], axis=1)
    if np.any(lengths <= 1e-9):
        k = int(np.argmax(lengths <= 1e-9))
        raise ValueError(f"keyframes K{k} and K{k + 1} are at the same position: a straight segment of zero "
                         f"length has no direction or duration (remove the repeat, or use free_motion to dwell)")
    laws = [_time_law(length, float(speed), profile, float(accel)) for length in lengths]  # one per segment
    T = np.array([law[0] for law in laws])
    breaks = t0 + np.concatenate([[0.0], np.cumsum(T)])
    t = _sample_times(breaks, dt)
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
    return _follow(arm, poses, t, breaks, f"straight line ({profile}, {speed:g} mm/s)", q0, limits,
                   pd=direction * sd[:, None])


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
        With ``info`` holding ``required_clearance``, ``min_clearance`` (end
        effector, every sample), ``min_link_clearance`` (every link, every
        sample), ``clearance`` and ``link_clearance`` per sample, and
        ``waypoints`` (start, tangent points, goal).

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
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     plan = avoid_sphere(Lynxmotion(L3=0.0), [500, 250, 100, 0, 0], [500, 0, 100, 0, 0],
    ...                         [500, 125, 100], 50.0, 100.0, speed=20.0)
    >>> round(plan.info["required_clearance"], 6), bool(plan.info["min_clearance"] >= 75.0 - 1e-9)
    (75.0, True)
    """
    A5, B5 = (finite_array(v, n, last=5, ndim=(1,)) for v, n in ((start, "start"), (goal, "goal")))
    c = finite_array(centre, "centre", last=3, ndim=(1,))
    R, D = float(finite_array(radius, "radius")), float(finite_array(safe_distance, "safe_distance"))
    if R <= 0 or D < 0:
        raise ValueError(f"radius must be > 0 and safe_distance >= 0 mm, got R = {R:g}, D = {D:g}")
    accel = _check_motion(speed, accel, profile, dt)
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
        T, fs, fsd, _ = _time_law(total, float(speed), profile, float(accel))
        t = _sample_times(np.array([t0, t0 + T]), dt)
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
            traj = _follow(arm, poses, t, np.array([t0, t0 + T]), "sphere avoidance", q_start, limits)
        except Unreachable as exc:
            failures.append(str(exc))
            continue
        links = link_clearance(arm, traj.q, c, R)
        if links.min() < 0:
            failures.append(f"a link passes {-links.min():.1f} mm inside the sphere")
            continue
        clearance = sphere_clearance(traj.p, c, R)
        dirn = np.gradient(pos, axis=0)
        norm = np.linalg.norm(dirn, axis=1, keepdims=True)
        traj.info.update(required_clearance=float(need), min_clearance=float(clearance.min()),
                         min_link_clearance=float(links.min()), clearance=clearance, link_clearance=links,
                         end_effector_velocity=dirn / np.where(norm > 0, norm, 1) * fsd(t - t0)[:, None],
                         waypoints=np.vstack([A, point(np.cumsum(lengths)[:2]), B]), start_clearance=cA,
                         goal_clearance=cB)
        return traj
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
