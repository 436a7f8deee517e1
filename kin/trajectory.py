r"""Trajectories between keyframes for the Lynxmotion arm (report section 1.5).

Every generator returns a :class:`Trajectory`: sample times ``t`` in seconds, joint angles ``q``
(rad), velocities ``qd`` (rad/s) and accelerations ``qdd`` (rad/s^2), the end-effector positions
``p`` (mm, the FK of ``q``, so they show what the arm actually does) and velocities ``pd`` (mm/s).
Behind the samples each trajectory keeps its exact :class:`Motion`, so that its figures (path length,
peak joint speed, integrals of squared derivatives) do not depend on the time step ``dt``.

* :func:`free_motion`: a cubic (Eqs. 22-30) or quintic per joint and segment, at rest at every
  keyframe, a :class:`kin.ppoly.PiecewisePolynomial`.
* :func:`straight_line`: the end effector moves along the segments between keyframes (Eq. 31),
  arriving at each keyframe exactly at ``length / speed`` (Eq. 32 as intended) with a constant speed,
  or at rest with a trapezoidal speed profile (:class:`SpeedProfile`).
* :func:`follow_path`: the same for any :class:`PathGeometry` (a :class:`Line`, or the detour round a
  sphere that :func:`kin.obstacles.avoid_sphere` builds), timed by a :class:`Timing`.

Continuity classes (:attr:`Trajectory.continuity`, the highest derivative of ``q(t)`` continuous
everywhere inside the motion): the cubic's acceleration jumps at the interior keyframes (1), the
quintic's jerk (2); the constant-speed line's velocity turns at every interior keyframe (0); the
trapezoid's acceleration jumps at the corners of the profile (1); a single straight segment at constant
speed is smooth (``math.inf``). The integral of the squared ``nu``-th derivative is finite exactly when
the continuity is at least ``nu - 1``, and :meth:`Trajectory.integral_of_squared` returns ``math.inf``
otherwise.

Lengths in mm, angles in rad, times in s.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._check import durations as _durations
from ._check import finite_array, finite_scalar, integer, option, positive_scalar
from .errors import DampedWarning, Unreachable
from .lynx import REACH_RTOL, Lynxmotion
from .ppoly import JUMP_RTOL, PiecewiseChebyshev, PiecewisePolynomial

if TYPE_CHECKING:  # pragma: no cover - obstacles imports this module
    from .obstacles import ClearanceReport

__all__ = [
    "BREAK_RTOL",
    "DEFAULT_RAMP_TIME",
    "DT_SLACK",
    "JOIN_RTOL",
    "MAX_JOINT_ANGLE",
    "MAX_SAMPLES",
    "MIN_LENGTH",
    "RATE_RTOL",
    "Line",
    "Motion",
    "PathGeometry",
    "SpeedProfile",
    "Timing",
    "Trajectory",
    "TrajectorySummary",
    "comparison_table",
    "follow_path",
    "free_motion",
    "joint_path",
    "keyframe_joints",
    "sample_times",
    "speed_profile",
    "straight_line",
]

Kind = Literal["cubic", "quintic"]
Profile = Literal["constant", "trapezoid"]
Space = Literal["joint", "task"]

#: Most samples one trajectory may hold. The IK along a path needs about 3 kB per sample on the way
#: (four branches, their distances), so 10^6 samples are about 3 GB and 10 s; above it a call refuses,
#: naming the number of samples it would need.
MAX_SAMPLES = 10**6
#: The trapezoid's default ramp: it reaches ``speed`` in this time (s), i.e. ``accel = speed / 0.5 s``.
DEFAULT_RAMP_TIME = 0.5
#: Shortest straight segment (mm): keyframes closer than this are "at the same position".
MIN_LENGTH = 1e-9
#: Largest joint angle a keyframe may hold (rad): beyond, the angle itself has lost its precision.
MAX_JOINT_ANGLE = 1e6
#: Sample times: a segment of ``T`` s gets ``ceil(T / dt - DT_SLACK)`` intervals, so that a duration that
#: is a whole number of steps up to rounding does not get one interval more.
DT_SLACK = 1e-9
#: Breaks of a motion closer than this fraction of its duration are one break; arc lengths this fraction
#: beyond a leg's length still count as on it.
BREAK_RTOL = 1e-12
#: Consecutive path geometries join when the end of one and the start of the next differ by less than this
#: fraction of their size (poses in mm and rad, at least 1).
JOIN_RTOL = 1e-9
#: The end effector's velocity ``J(q) qd`` along a path must match the path's own rate to this fraction of
#: the largest rate (a path through a singularity that needs unbounded joint rates is refused, not damped).
RATE_RTOL = 1e-6


# ------------------------------------------------------------------------------------------ checks


def _arm(arm: object) -> Lynxmotion:
    if not isinstance(arm, Lynxmotion):
        raise ValueError(f"arm must be a kin.lynx.Lynxmotion, got {type(arm).__name__} {arm!r:.40}")
    return arm


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r:.40}")
    return bool(value)


def _text(value: object, name: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{name} must be a string, got {type(value).__name__} {value!r:.40}")
    return value


def _joint_vector(value: object, name: str) -> NDArray[np.float64]:
    q = finite_array(value, name, last=5, ndim=(1,))
    if np.abs(q).max() > MAX_JOINT_ANGLE:
        raise ValueError(f"{name} must hold angles below {MAX_JOINT_ANGLE:g} rad in size, got {np.abs(q).max():g} rad")
    return q


def _keyframe_array(value: object, name: str, *, at_least: int = 1) -> NDArray[np.float64]:
    P = finite_array(value, name, last=5, ndim=(2,))
    if len(P) < at_least:
        raise ValueError(f"{name} must hold at least {at_least} pose(s) (rows of 5), got {len(P)}")
    return P


def _norms(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Euclidean norms along the last axis of (..., 3) vectors, without overflow (hypot)."""
    return np.hypot(np.hypot(v[..., 0], v[..., 1]), v[..., 2])


# ------------------------------------------------------------------------------------------ timing


@dataclass(frozen=True)
class Timing:
    """How a Cartesian motion is timed and sampled (shared by :func:`straight_line` and ``avoid_sphere``).

    Parameters
    ----------
    speed : float
        End-effector speed (mm/s), > 0: the constant speed, or the cruise speed of the trapezoid.
    profile : {"constant", "trapezoid"}
        The time law of every leg (:class:`SpeedProfile`).
    accel : float, optional
        Acceleration of the trapezoid (mm/s^2), > 0; default ``speed`` per :data:`DEFAULT_RAMP_TIME`.
    dt : float
        Largest sample spacing (s), > 0; the breaks of the motion are always samples.
    t0 : float
        Start time (s).

    Examples
    --------
    >>> Timing(50.0, "trapezoid").accel
    100.0
    >>> Timing(None)
    Traceback (most recent call last):
    ...
    ValueError: speed must be a finite number (mm/s), got None
    """

    speed: float
    profile: Profile = "constant"
    accel: float | None = None
    dt: float = 0.05
    t0: float = 0.0

    def __post_init__(self) -> None:
        speed = positive_scalar(self.speed, "speed", unit="mm/s")
        option(self.profile, "profile", ("constant", "trapezoid"))
        accel = speed / DEFAULT_RAMP_TIME if self.accel is None else positive_scalar(self.accel, "accel", unit="mm/s^2")
        object.__setattr__(self, "speed", speed)
        object.__setattr__(self, "accel", accel)
        object.__setattr__(self, "dt", positive_scalar(self.dt, "dt", unit="s"))
        object.__setattr__(self, "t0", finite_scalar(self.t0, "t0", unit="s"))

    def law(self, length: float) -> SpeedProfile:
        """The :class:`SpeedProfile` of a leg of ``length`` mm under this timing.

        Examples
        --------
        >>> Timing(50.0, "trapezoid").law(100.0).duration     # 2 s at 50 mm/s, plus a 0.5 s ramp
        2.5
        """
        return SpeedProfile(length, self.speed, self.profile, self.accel)


@dataclass(frozen=True, eq=False)
class SpeedProfile:
    r"""The time law :math:`s(\tau)` of one leg of ``length`` mm at ``speed`` mm/s, from rest or at speed.

    ``"constant"``: :math:`s = v \tau`, duration :math:`\ell / v` (Eq. 32 as intended).
    ``"trapezoid"``: accelerate at ``accel`` to ``speed``, cruise, decelerate to rest: duration
    :math:`\ell / v + v / a`. A leg shorter than :math:`v^2 / a` never reaches ``speed``: it gets a
    triangle, peak speed :math:`\sqrt{a \ell}` at :math:`\tau = \sqrt{\ell / a}`, duration
    :math:`2 \sqrt{\ell / a}`.

    Parameters
    ----------
    length : float
        Arc length of the leg (mm), > 0.
    speed : float
        Speed (mm/s), > 0.
    profile : {"constant", "trapezoid"}
    accel : float, optional
        Acceleration (mm/s^2), > 0; default ``speed`` per :data:`DEFAULT_RAMP_TIME`.

    Attributes
    ----------
    duration : float
        (s)
    peak_speed : float
        Highest speed reached (mm/s).
    ramp_time : float
        Time spent accelerating (s); 0 for the constant profile.
    law : kin.ppoly.PiecewisePolynomial
        :math:`s(\tau)` (mm) in pieces of degree <= 2 (ramp, cruise, ramp), one dimension.

    Examples
    --------
    >>> law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)   # 0.5 s ramps, 1.5 s cruise
    >>> law.duration, float(law.sd([1.0])[0]), law.peak_speed
    (2.5, 50.0, 50.0)
    >>> short = SpeedProfile(10.0, 50.0, "trapezoid", accel=100.0)  # too short for 50 mm/s: a triangle
    >>> round(short.peak_speed, 6), round(short.ramp_time, 6), round(short.duration, 6)
    (31.622777, 0.316228, 0.632456)
    """

    length: float
    speed: float
    profile: Profile = "constant"
    accel: float | None = None
    duration: float = field(init=False)
    peak_speed: float = field(init=False)
    ramp_time: float = field(init=False)
    law: PiecewisePolynomial = field(init=False, repr=False)

    def __post_init__(self) -> None:
        length = positive_scalar(self.length, "length", unit="mm")
        v = positive_scalar(self.speed, "speed", unit="mm/s")
        option(self.profile, "profile", ("constant", "trapezoid"))
        a = v / DEFAULT_RAMP_TIME if self.accel is None else positive_scalar(self.accel, "accel", unit="mm/s^2")
        with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
            if self.profile == "constant":
                coefficients, T = [[[0.0], [v]]], [length / v]
                peak, ramp = v, 0.0
            elif length >= v * (v / a):  # accelerate, cruise, decelerate
                ramp = v / a
                cruise = length / v - ramp
                s_ramp = 0.5 * v * ramp
                coefficients = [[[0.0], [0.0], [0.5 * a]], [[s_ramp], [v], [0.0]], [[length - s_ramp], [v], [-0.5 * a]]]
                T = [ramp, cruise, ramp]
                if not cruise > 0:  # exactly v^2 / a long: no cruise
                    coefficients, T = [coefficients[0], coefficients[2]], [ramp, ramp]
                peak = v
            else:  # too short to reach the speed: a triangle
                ramp = math.sqrt(length / a)
                peak = a * ramp
                coefficients = [[[0.0], [0.0], [0.5 * a]], [[0.5 * length], [peak], [-0.5 * a]]]
                T = [ramp, ramp]
        if not (all(math.isfinite(x) and x > 0 for x in T) and np.all(np.isfinite(coefficients))):
            raise ValueError(
                f"the speed profile is out of floating-point range: length {length:g} mm at "
                f"speed {v:g} mm/s with accel {a:g} mm/s^2 gives durations {T}"
            )
        try:
            law = PiecewisePolynomial(coefficients, T)
        except ValueError:  # e.g. ramps of 1e-300 s beside a cruise of seconds: the corners coincide
            raise ValueError(
                f"the speed profile cannot be represented in floating point: length {length:g} mm at "
                f"speed {v:g} mm/s with accel {a:g} mm/s^2 gives pieces of {T} s"
            ) from None
        for name, value in (
            ("length", length),
            ("speed", v),
            ("accel", a),
            ("duration", float(law.duration)),
            ("peak_speed", peak),
            ("ramp_time", ramp),
        ):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "law", law)

    def _tau(self, tau: ArrayLike) -> NDArray[np.float64]:
        t = np.atleast_1d(finite_array(tau, "tau", ndim=(0, 1)))
        if np.any(t < 0) or np.any(t > self.duration):
            raise ValueError(f"tau must lie within the leg's duration [0, {self.duration:g}] s, got {t.tolist()[:5]}")
        return t

    def s(self, tau: ArrayLike) -> NDArray[np.float64]:
        """Arc length (mm) at local times ``tau`` (s), shape (N,).

        Examples
        --------
        >>> SpeedProfile(100.0, 50.0, "trapezoid", 100.0).s([0.5, 2.5]).tolist()
        [12.5, 100.0]
        """
        return self.law(self._tau(tau))[:, 0]

    def sd(self, tau: ArrayLike) -> NDArray[np.float64]:
        """Speed (mm/s) at local times ``tau`` (s), shape (N,).

        Examples
        --------
        >>> SpeedProfile(100.0, 50.0, "trapezoid", 100.0).sd([0.25, 1.0]).tolist()
        [25.0, 50.0]
        """
        return self.law(self._tau(tau), 1)[:, 0]

    def sdd(self, tau: ArrayLike) -> NDArray[np.float64]:
        """Tangential acceleration (mm/s^2) at local times ``tau`` (s), shape (N,).

        Examples
        --------
        >>> SpeedProfile(100.0, 50.0, "trapezoid", 100.0).sdd([0.25, 1.0, 2.4]).tolist()
        [100.0, 0.0, -100.0]
        """
        return self.law(self._tau(tau), 2)[:, 0]

    def time_at(self, s: ArrayLike) -> NDArray[np.float64]:
        r"""The inverse of :meth:`s`: local times (s) at which arc lengths ``s`` (mm) are reached, shape (N,).

        Exact: on a piece :math:`s = c_0 + c_1\tau + c_2\tau^2` with :math:`c_1 \ge 0`, the root is
        :math:`\tau = 2\Delta / (c_1 + \sqrt{c_1^2 + 4 c_2 \Delta})`, :math:`\Delta = s - c_0`
        (the form without cancellation).

        Examples
        --------
        >>> law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)
        >>> law.time_at([0.0, 12.5, 50.0, 100.0]).tolist()
        [0.0, 0.5, 1.25, 2.5]
        """
        s = np.atleast_1d(finite_array(s, "s", ndim=(0, 1)))
        if np.any(s < -MIN_LENGTH) or np.any(s > self.length * (1 + BREAK_RTOL) + MIN_LENGTH):
            raise ValueError(f"s must lie within the leg [0, {self.length:g}] mm, got {s.tolist()[:5]}")
        c = self.law.coefficients[:, :, 0]  # (pieces, <= 3)
        c = np.pad(c, ((0, 0), (0, 3 - c.shape[1])))
        k = np.clip(np.searchsorted(c[:, 0], s, side="right") - 1, 0, len(c) - 1)
        delta = np.maximum(s - c[k, 0], 0.0)
        c1, c2 = c[k, 1], c[k, 2]
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            # divided by c1 first, so that c1^2 cannot overflow for a huge speed
            ratio = np.where(c1 > 0, delta / np.where(c1 > 0, c1, 1.0), 0.0)
            linear = 2 * ratio / (1 + np.sqrt(np.maximum(1 + 4 * (c2 / np.where(c1 > 0, c1, 1.0)) * ratio, 0.0)))
            from_rest = np.sqrt(np.maximum(delta / np.where(c2 > 0, c2, 1.0), 0.0))
            tau = np.where(c1 > 0, linear, from_rest)
        return np.clip(self.law.breaks[k] + np.clip(tau, 0.0, self.law.durations[k]), 0.0, self.duration)


def speed_profile(
    length: float, speed: float, profile: Profile = "constant", accel: float | None = None
) -> SpeedProfile:
    """The :class:`SpeedProfile` of one leg (a function form of the constructor).

    Examples
    --------
    >>> speed_profile(100.0, 50.0).duration
    2.0
    """
    return SpeedProfile(length, speed, profile, accel)


# ------------------------------------------------------------------------------------------ paths


@runtime_checkable
class PathGeometry(Protocol):
    """A path of poses ``[x, y, z, psi, mu]`` parametrised by the arc length ``s`` of its position (mm).

    It is made of pieces (lines, arcs) that meet at :attr:`joints`; :func:`follow_path` times it.
    """

    @property
    def length(self) -> float:
        """Arc length of the position (mm), > 0."""
        ...

    @property
    def joints(self) -> NDArray[np.float64]:
        """Arc lengths (mm) where the pieces meet, ascending inside ``(0, length)``."""
        ...

    @property
    def polynomial(self) -> bool:
        """True if the pose is linear in ``s`` on every piece (only lines)."""
        ...

    def pose(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Poses at arc lengths ``s`` (N,), shape (N, 5); exactly the end points at 0 and ``length``."""
        ...

    def derivatives(self, s: NDArray[np.float64], piece: NDArray[np.intp]) -> NDArray[np.float64]:
        """``d^k pose / ds^k`` for k = 1..4 at ``s`` (N,) on the given pieces (N,), shape (N, 4, 5)."""
        ...


class Line:
    """A straight segment from pose ``start`` to pose ``end`` (wrist angles interpolated along it; Eq. 31).

    Parameters
    ----------
    start, end : array_like, shape (5,)
        Poses ``[x, y, z, psi, mu]`` (mm, rad), at least :data:`MIN_LENGTH` apart in position.

    Examples
    --------
    >>> line = Line([0, 0, 0, 0, 0], [30, 40, 0, 1, 0])
    >>> line.length, line.pose(np.array([25.0]))[0].tolist()
    (50.0, [15.0, 20.0, 0.0, 0.5, 0.0])
    """

    polynomial = True

    def __init__(self, start: ArrayLike, end: ArrayLike) -> None:
        self.start = finite_array(start, "start", last=5, ndim=(1,))
        self.end = finite_array(end, "end", last=5, ndim=(1,))
        with np.errstate(over="ignore", invalid="ignore"):
            step = self.end - self.start
            self.length = float(_norms(step[:3]))
        if not math.isfinite(self.length) or not np.all(np.isfinite(step)):
            raise ValueError(
                f"start and end are too far apart for floating point: {self.start[:3]} and {self.end[:3]} mm"
            )
        if self.length <= MIN_LENGTH:
            raise ValueError(
                f"start and end are at the same position ({self.length:.3g} mm apart): a straight "
                f"segment of zero length has no direction or duration"
            )
        self.direction = step / self.length  # d pose / ds: unit in position
        self.joints = np.empty(0)

    def pose(self, s: NDArray[np.float64]) -> NDArray[np.float64]:
        """Poses at arc lengths ``s`` (mm, clamped to the segment), shape (N, 5).

        Examples
        --------
        >>> Line([0, 0, 0, 0, 0], [0, 0, 10, 0, 0]).pose(np.array([2.5, 99.0]))[:, 2].tolist()
        [2.5, 10.0]
        """
        s = np.clip(np.atleast_1d(finite_array(s, "s", ndim=(0, 1))), 0.0, self.length)
        out = self.start + s[:, None] * self.direction
        out[s >= self.length] = self.end
        return out

    def derivatives(self, s: NDArray[np.float64], piece: NDArray[np.intp]) -> NDArray[np.float64]:
        """``d^k pose / ds^k``, k = 1..4: the direction, then zeros, shape (N, 4, 5) (a line has one piece, 0).

        Examples
        --------
        >>> Line([0, 0, 0, 0, 0], [3, 4, 0, 0, 0]).derivatives(np.array([1.0]), np.array([0]))[0, :2].tolist()
        [[0.6, 0.8, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0]]
        """
        s = np.atleast_1d(finite_array(s, "s", ndim=(0, 1)))
        try:
            bad = bool(np.any(np.asarray(piece) != 0)) or np.shape(piece) not in ((), s.shape)
        except ValueError:  # nested sequences of different lengths
            bad = True
        if bad:
            raise ValueError(f"piece must be 0 (a line has one piece) for each s, got {piece!r:.40}")
        out = np.zeros((len(s), 4, 5))
        out[:, 0] = self.direction
        return out

    def __repr__(self) -> str:
        return f"Line({self.start.tolist()} -> {self.end.tolist()}, {self.length:.6g} mm)"


class _Leg(NamedTuple):
    geometry: PathGeometry
    law: SpeedProfile
    t0: float


def _one_sided(leg: _Leg, tau: float, law_piece: int, geo_piece: int) -> NDArray[np.float64]:
    r"""Time derivatives 1..4 of the pose at local time ``tau`` on given pieces, shape (4, 5) (Faa di Bruno).

    With :math:`g_k = d^k g / ds^k` and :math:`s_k = d^k s / d\tau^k`:
    :math:`\dot p = g_1 s_1`, :math:`\ddot p = g_2 s_1^2 + g_1 s_2`,
    :math:`p^{(3)} = g_3 s_1^3 + 3 g_2 s_1 s_2 + g_1 s_3`,
    :math:`p^{(4)} = g_4 s_1^4 + 6 g_3 s_1^2 s_2 + g_2 (3 s_2^2 + 4 s_1 s_3) + g_1 s_4`.
    """
    k = np.array([law_piece])
    t = np.array([min(max(tau - leg.law.law.breaks[law_piece], 0.0), leg.law.law.durations[law_piece])])
    s0, s1, s2, s3, s4 = (leg.law.law.segment_values(k, t, nu)[0, 0] for nu in range(5))  # float64: inf, not raise
    g1, g2, g3, g4 = leg.geometry.derivatives(np.array([s0]), np.array([geo_piece], dtype=np.intp))[0]
    with np.errstate(over="ignore", invalid="ignore"):  # a motion too fast for floating point is refused later
        return np.array(
            [
                g1 * s1,
                g2 * s1**2 + g1 * s2,
                g3 * s1**3 + 3 * g2 * s1 * s2 + g1 * s3,
                g4 * s1**4 + 6 * g3 * s1**2 * s2 + g2 * (3 * s2**2 + 4 * s1 * s3) + g1 * s4,
            ]
        )


@runtime_checkable
class Motion(Protocol):
    """The exact motion behind a :class:`Trajectory`'s samples (what its generator knows).

    ``q(t)`` is smooth (analytic) inside each piece between :attr:`breaks`.
    """

    @property
    def breaks(self) -> NDArray[np.float64]:
        """Times (s) that bound the smooth pieces, shape (P + 1,)."""
        ...

    @property
    def continuity(self) -> float:
        """The highest derivative of ``q(t)`` continuous at every break (int), or ``math.inf``."""
        ...

    @property
    def joint_spline(self) -> PiecewisePolynomial | None:
        """``q(t)`` as a piecewise polynomial, where it is one (free motion)."""
        ...

    @property
    def task_spline(self) -> PiecewisePolynomial | None:
        """``p(t)`` (mm) as a piecewise polynomial, where it is one (straight lines)."""
        ...

    @property
    def length(self) -> float | None:
        """Exact path length of the end effector (mm), where known."""
        ...

    def joint_fit(self) -> PiecewiseChebyshev:
        """``q(t)`` to rounding accuracy on every piece (rad)."""
        ...

    def task_fit(self) -> PiecewiseChebyshev:
        """``p(t)`` to rounding accuracy on every piece (mm)."""
        ...


class _SplineMotion:
    """Free motion: ``q(t)`` is the spline; ``p(t)`` its FK."""

    def __init__(self, arm: Lynxmotion, spline: PiecewisePolynomial) -> None:
        self.arm, self.joint_spline = arm, spline
        self.breaks = spline.breaks
        self.continuity = spline.measured_continuity()
        self.task_spline: PiecewisePolynomial | None = None
        self.length: float | None = None
        self._task: PiecewiseChebyshev | None = None

    def joint_fit(self) -> PiecewiseChebyshev:
        """The spline as Chebyshev series (exact: a polynomial is its own interpolant)."""
        return PiecewiseChebyshev.fit(lambda t, _i: self.joint_spline(t), self.breaks)

    def task_fit(self) -> PiecewiseChebyshev:
        if self._task is None:
            self._task = PiecewiseChebyshev.fit(lambda t, _i: self.arm.fk(self.joint_spline(t))[:, :3], self.breaks)
        return self._task


class _PathMotion:
    """Cartesian motion: legs, each a geometry timed by a speed profile; ``q(t)`` by the IK on one branch."""

    def __init__(self, arm: Lynxmotion, legs: Sequence[_Leg]) -> None:
        self.arm, self.legs = arm, list(legs)
        self.joint_spline: PiecewisePolynomial | None = None
        self.length = float(sum(leg.law.length for leg in legs))
        # smooth pieces: every leg cut at its profile's corners and at its geometry's joints
        times, leg_of, law_of, geo_of = [], [], [], []
        for j, leg in enumerate(self.legs):
            law = leg.law
            cuts = np.concatenate([law.law.breaks, law.time_at(leg.geometry.joints)])
            cuts = np.unique(cuts)
            cuts = cuts[np.concatenate([[True], np.diff(cuts) > BREAK_RTOL * law.duration])]
            cuts[-1] = law.duration
            mid = 0.5 * (cuts[:-1] + cuts[1:])
            times.append(leg.t0 + cuts[:-1])
            leg_of.append(np.full(len(mid), j))
            law_of.append(law.law.segment_of(mid)[0])
            geo_of.append(np.searchsorted(leg.geometry.joints, law.s(mid), side="right"))
        last = self.legs[-1]
        self.breaks = np.append(np.concatenate(times), last.t0 + last.law.duration)
        self.leg_of, self.law_of, self.geo_of = (np.concatenate(a).astype(np.intp) for a in (leg_of, law_of, geo_of))
        self.continuity = self._continuity()
        self.task_spline = self._task_spline()
        self.sample_t: NDArray[np.float64] | None = None  # the samples and their branch, set by follow_path
        self.sample_q: NDArray[np.float64] | None = None
        self._joints: PiecewiseChebyshev | None = None
        self._task: PiecewiseChebyshev | None = None

    def _local(self, p: int, t: float) -> float:
        leg = self.legs[self.leg_of[p]]
        return min(max(t - leg.t0, 0.0), leg.law.duration)

    def _continuity(self) -> float:
        """Compare the pose's derivatives 1..4 either side of every interior break."""
        sides = []
        for p in range(1, len(self.breaks) - 1):
            tb = self.breaks[p]
            left = _one_sided(
                self.legs[self.leg_of[p - 1]], self._local(p - 1, tb), self.law_of[p - 1], self.geo_of[p - 1]
            )
            right = _one_sided(self.legs[self.leg_of[p]], self._local(p, tb), self.law_of[p], self.geo_of[p])
            sides.append((p, left, right))
        if not sides:
            return math.inf
        parts = (slice(0, 3), slice(3, 5))  # positions (mm) and wrist angles (rad) apart
        scale = np.array(
            [
                [
                    max(float(np.abs(side[k][part]).max()) for _, left, right in sides for side in (left, right))
                    for part in parts
                ]
                for k in range(4)
            ]
        )
        result = math.inf
        for p, left, right in sides:
            here = math.inf
            for k in range(4):
                if any(
                    float(np.abs(right[k][part] - left[k][part]).max()) > JUMP_RTOL * scale[k, i]
                    for i, part in enumerate(parts)
                ):
                    here = k  # derivative k + 1 jumps: C^k
                    break
            if here == math.inf and not (
                self.legs[self.leg_of[p - 1]].geometry.polynomial and self.legs[self.leg_of[p]].geometry.polynomial
            ):
                here = 4  # compared up to the 4th derivative only
            result = min(result, here)
        return result

    def _task_spline(self) -> PiecewisePolynomial | None:
        """For lines, ``p(t) = P + g1 s(t)`` with ``s`` quadratic per piece: a piecewise polynomial."""
        if not all(leg.geometry.polynomial for leg in self.legs):
            return None
        coefficients = np.zeros((len(self.leg_of), 3, 3))
        for p in range(len(self.leg_of)):
            leg = self.legs[self.leg_of[p]]
            k = self.law_of[p]
            tau0 = self._local(p, self.breaks[p]) - leg.law.law.breaks[k]  # in the profile's piece
            tau0 = min(max(tau0, 0.0), leg.law.law.durations[k])
            c = np.array(
                [
                    leg.law.law.segment_values(np.array([k]), np.array([tau0]), nu)[0, 0] / math.factorial(nu)
                    for nu in range(3)
                ]
            )  # s(tau0 + u) = c0 + c1 u + c2 u^2
            s0 = float(c[0])
            g = leg.geometry
            point = g.pose(np.array([s0]))[0, :3]
            direction = g.derivatives(np.array([s0]), np.array([0], dtype=np.intp))[0, 0, :3]
            coefficients[p] = np.outer([1.0, 0.0, 0.0], point) + np.outer(c - [s0, 0, 0], direction)
        return PiecewisePolynomial(coefficients, np.diff(self.breaks), t0=float(self.breaks[0]))

    def poses(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Exact poses at times ``t`` (s), shape (N, 5)."""
        starts = np.array([leg.t0 for leg in self.legs])
        j = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(self.legs) - 1)
        out = np.empty((len(t), 5))
        for i, leg in enumerate(self.legs):  # a loop over the legs (keyframe segments), not samples
            mask = j == i
            tau = np.clip(t[mask] - leg.t0, 0.0, leg.law.duration)
            s = np.where(tau >= leg.law.duration, leg.law.length, leg.law.s(tau))
            out[mask] = leg.geometry.pose(s)
        return out

    def pose_rates(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Exact ``d pose / dt`` at times ``t`` (s), shape (N, 5) (mm/s, rad/s); a break takes the later piece."""
        p = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.leg_of) - 1)
        out = np.empty((len(t), 5))
        for j, leg in enumerate(self.legs):
            mask = self.leg_of[p] == j
            tau = np.clip(t[mask] - leg.t0, 0.0, leg.law.duration)
            s = np.clip(leg.law.s(tau), 0.0, leg.law.length)
            out[mask] = leg.geometry.derivatives(s, self.geo_of[p[mask]])[:, 0] * leg.law.sd(tau)[:, None]
        return out

    def pose_accelerations(self, t: NDArray[np.float64]) -> NDArray[np.float64]:
        """Exact ``d^2 pose / dt^2`` at times ``t`` (s), shape (N, 5) (mm/s^2, rad/s^2): ``g2 s'^2 + g1 s''``.

        A break takes the later piece, as in :meth:`pose_rates`.
        """
        p = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.leg_of) - 1)
        out = np.empty((len(t), 5))
        for j, leg in enumerate(self.legs):  # a loop over the legs, not samples
            mask = self.leg_of[p] == j
            tau = np.clip(t[mask] - leg.t0, 0.0, leg.law.duration)
            s = np.clip(leg.law.s(tau), 0.0, leg.law.length)
            g = leg.geometry.derivatives(s, self.geo_of[p[mask]])
            sd, sdd = leg.law.sd(tau)[:, None], leg.law.sdd(tau)[:, None]
            out[mask] = g[:, 1] * sd**2 + g[:, 0] * sdd
        return out

    def joints_on(self, t: NDArray[np.float64], piece: int) -> NDArray[np.float64]:
        """The IK at times ``t`` (ascending, inside one piece), on the branch the samples took (rad).

        The IK path starts from the last sample at or before ``t[0]`` (a break is a sample, so that
        sample is in the same piece) and follows the nearest solution from node to node.
        """
        if self.sample_t is None or self.sample_q is None:  # pragma: no cover - set by follow_path before any fit
            raise RuntimeError("the samples' branch is not known yet")
        i = max(int(np.searchsorted(self.sample_t, t[0], side="right")) - 1, 0)
        poses = self.poses(np.concatenate([[self.sample_t[i]], t]))
        q = self.arm.ik_path(poses, q0=self.sample_q[i])[1:]
        if np.isnan(q).any():
            raise ValueError(f"the path cannot be followed between the samples near t = {t[0]:.3f} s (piece {piece})")
        return q

    def joint_fit(self) -> PiecewiseChebyshev:
        if self._joints is None:
            self._joints = PiecewiseChebyshev.fit(self.joints_on, self.breaks)
        return self._joints

    def task_fit(self) -> PiecewiseChebyshev:
        if self._task is None:
            self._task = PiecewiseChebyshev.fit(lambda t, _i: self.poses(t)[:, :3], self.breaks)
        return self._task


# ------------------------------------------------------------------------------------------ the container


@dataclass(frozen=True)
class TrajectorySummary:
    """The comparison figures of one trajectory (:meth:`Trajectory.summary`), all exact or to tolerance.

    Attributes
    ----------
    name : str
    duration : float
        (s)
    path_length : float
        End-effector path length (mm).
    peak_joint_speed : float
        Largest absolute joint velocity (rad/s).
    squared_jerk : float
        Integral of the squared joint jerk, summed over the joints (rad^2/s^5); ``math.inf`` when a
        lower derivative jumps.
    continuity : int or math.inf
        The continuity class (see :attr:`Trajectory.continuity`).

    Examples
    --------
    >>> TrajectorySummary("line", 2.0, 100.0, 0.3, math.inf, 0).why_infinite.split(",")[0]
    'the velocity jumps (continuity C^0)'
    """

    name: str
    duration: float
    path_length: float
    peak_joint_speed: float
    squared_jerk: float
    continuity: float

    def __post_init__(self) -> None:
        _text(self.name, "name")
        for field_name in ("duration", "path_length", "peak_joint_speed"):
            object.__setattr__(
                self, field_name, positive_scalar(getattr(self, field_name), field_name, allow_zero=True)
            )
        jerk = self.squared_jerk
        if not (isinstance(jerk, (int, float, np.floating)) and jerk == math.inf):
            jerk = positive_scalar(jerk, "squared_jerk", allow_zero=True)
        object.__setattr__(self, "squared_jerk", float(jerk))
        object.__setattr__(self, "continuity", _continuity_class(self.continuity))

    @property
    def why_infinite(self) -> str:
        """Why the squared jerk is infinite (empty when it is finite).

        Examples
        --------
        >>> TrajectorySummary("quintic", 8.0, 1000.0, 1.0, 90.4, 2).why_infinite
        ''
        """
        return _why_infinite(self.continuity, 3) if math.isinf(self.squared_jerk) else ""


_DERIVATIVES = ("position", "velocity", "acceleration", "jerk", "snap")


def _continuity_class(value: object) -> float:
    """An integer >= -1, or math.inf (the continuity class)."""
    if isinstance(value, (float, np.floating)) and value == math.inf:
        return math.inf
    c = finite_scalar(value, "continuity")
    if c < -1 or c != int(c):
        raise ValueError(f"continuity must be an integer >= -1 or math.inf, got {value!r:.40}")
    return int(c)


def _why_infinite(continuity: float, nu: int) -> str:
    """Why the integral of the squared ``nu``-th derivative is infinite, for continuity < nu - 1 (nu <= 4)."""
    jumps = int(continuity) + 1  # the derivative that jumps: 0 .. nu - 1
    via = "" if jumps + 1 == nu else f" (and the {_DERIVATIVES[nu]} is a derivative of those)"
    return (
        f"the {_DERIVATIVES[jumps]} jumps (continuity C^{int(continuity)}), so the {_DERIVATIVES[jumps + 1]} "
        f"contains impulses{via}: the integral of the squared {_DERIVATIVES[nu]} is infinite"
    )


@dataclass(eq=False)
class Trajectory:
    """Joint and end-effector samples of a motion, with the exact motion behind them.

    ``eq=False``: two trajectories are equal only if they are the same object (comparing arrays
    elementwise has no single truth value).

    Attributes
    ----------
    t : ndarray, shape (N,)
        Sample times (s), increasing.
    q, qd, qdd : ndarray, shape (N, 5)
        Joint angles (rad), velocities (rad/s), accelerations (rad/s^2).
    p : ndarray, shape (N, 3)
        End-effector positions from the FK of ``q`` (mm).
    keyframe_times : ndarray, shape (K,)
        Times at which the keyframes are reached (s), non-decreasing (samples, unless ``times`` chose others).
    name : str
    pd : ndarray, shape (N, 3), optional
        End-effector velocity (mm/s): ``J(q) qd`` (position rows of :meth:`kin.lynx.Lynxmotion.jacobian`)
        for every generator.
    spline : PiecewisePolynomial, optional
        The joint-space piecewise polynomial, for motions that are one (free motion).
    clearance : kin.obstacles.ClearanceReport, optional
        Clearances from an obstacle, for motions planned around one (it holds its sphere).
    continuity : int or math.inf, optional
        The highest derivative order of ``q(t)`` that is continuous everywhere on ``[t[0], t[-1]]``:
        0 the velocity jumps somewhere, 1 the acceleration, ...; ``math.inf`` if none does. The
        generator records it.
    motion : Motion, optional
        The exact motion (recorded by the generators): the figures below are computed from it.

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> arm = Lynxmotion(L3=0.0)
    >>> traj = free_motion(arm, keyframe_joints(arm, TABLE2))
    >>> traj.continuity, traj.squared_jerk()          # the cubic's acceleration jumps at K1, K2, K3
    (1, inf)
    """

    t: NDArray[np.float64]
    q: NDArray[np.float64]
    qd: NDArray[np.float64]
    qdd: NDArray[np.float64]
    p: NDArray[np.float64]
    keyframe_times: NDArray[np.float64]
    name: str = ""
    pd: NDArray[np.float64] | None = None
    spline: PiecewisePolynomial | None = None
    clearance: ClearanceReport | None = None
    continuity: float | None = None
    motion: Motion | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        self.t = finite_array(self.t, "t", ndim=(1,))
        n = len(self.t)
        if n == 0 or np.any(np.diff(self.t) <= 0):
            raise ValueError(f"t must hold at least one time, strictly increasing, got {n} times")
        for name, width in (("q", 5), ("qd", 5), ("qdd", 5), ("p", 3)):
            value = finite_array(getattr(self, name), name, last=width, ndim=(2,))
            if len(value) != n:
                raise ValueError(f"{name} must have one row per time: {len(value)} rows for {n} times")
            setattr(self, name, value)
        if self.pd is not None:
            self.pd = finite_array(self.pd, "pd", last=3, ndim=(2,))
            if len(self.pd) != n:
                raise ValueError(f"pd must have one row per time: {len(self.pd)} rows for {n} times")
        self.keyframe_times = finite_array(self.keyframe_times, "keyframe_times", ndim=(1,))
        if np.any(np.diff(self.keyframe_times) < 0):
            raise ValueError(f"keyframe_times must be non-decreasing, got {self.keyframe_times.tolist()[:6]}")
        _text(self.name, "name")
        if self.spline is not None and not isinstance(self.spline, PiecewisePolynomial):
            raise ValueError(f"spline must be a kin.ppoly.PiecewisePolynomial or None, got {self.spline!r:.40}")
        from .obstacles import ClearanceReport  # here: obstacles imports this module

        if self.clearance is not None and not isinstance(self.clearance, ClearanceReport):
            raise ValueError(f"clearance must be a kin.obstacles.ClearanceReport or None, got {self.clearance!r:.40}")
        if self.motion is not None and not isinstance(self.motion, Motion):
            raise ValueError(f"motion must be a kin.trajectory.Motion or None, got {self.motion!r:.40}")
        if self.continuity is None and self.motion is not None:
            self.continuity = self.motion.continuity
        if self.continuity is not None:
            self.continuity = _continuity_class(self.continuity)

    @property
    def duration(self) -> float:
        """Duration (s).

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> free_motion(arm, keyframe_joints(arm, TABLE2), 1.5).duration
        6.0
        """
        return float(self.t[-1] - self.t[0])

    def path_length(self) -> float:
        """Length of the end-effector path (mm): exact for Cartesian motions, to 1e-9 for free motion.

        Free motion integrates the speed of the FK of the spline (:meth:`PiecewiseChebyshev.integral_of_norm`).
        A trajectory built from samples only (no :attr:`motion`) sums the chords between samples.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> round(straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0).path_length(), 6)
        984.015827
        """
        if self.motion is None:
            return float(np.sum(_norms(np.diff(self.p, axis=0))))
        if self.motion.length is not None:
            return float(self.motion.length)
        return self.motion.task_fit().integral_of_norm(1)

    def peak_joint_speed(self) -> float:
        """Largest absolute joint velocity over all joints and the whole motion (rad/s), not just the samples.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> q = keyframe_joints(arm, TABLE2)
        >>> bool(np.isclose(free_motion(arm, q).peak_joint_speed(), 1.5 * np.abs(np.diff(q, axis=0)).max() / 2))
        True
        """
        if self.motion is None:
            return float(np.max(np.abs(self.qd)))
        spline = self.motion.joint_spline
        peak = spline.max_abs(1) if spline is not None else self.motion.joint_fit().max_abs(1)
        return float(np.max(peak))

    def integral_of_squared(self, nu: int, space: Space = "joint") -> float:
        r"""Integral over the motion of the squared ``nu``-th time derivative, summed over components.

        ``space="joint"``: of ``q(t)`` (rad^2/s^(2 nu - 1)); ``space="task"``: of the end-effector
        position ``p(t)`` (mm^2/s^(2 nu - 1)). ``nu = 3`` is the squared jerk, ``nu = 4`` the snap
        of Eq. 48.

        * ``math.inf`` when derivative ``nu - 1`` jumps somewhere (:attr:`continuity` < ``nu - 1``):
          derivative ``nu`` then contains an impulse, whose square has no finite integral.
        * Exact where the motion is a piecewise polynomial (free motion in joint space, straight lines
          in task space): :meth:`kin.ppoly.PiecewisePolynomial.integral_of_squared`.
        * Otherwise (the IK along a path, the FK of a spline) from a Chebyshev fit of the motion on
          each smooth piece, evaluated through the exact path (not the samples) and differentiated
          exactly, to :data:`kin.ppoly.QUAD_RTOL` relative, checked against a second fit.

        None of these depends on the sample spacing ``dt``.

        Parameters
        ----------
        nu : int
            Derivative order (>= 0).
        space : {"joint", "task"}

        Raises
        ------
        ValueError
            For a trajectory built from samples only (no :attr:`motion`), or a tolerance not reached.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> quintic = free_motion(arm, keyframe_joints(arm, TABLE2), kind="quintic")
        >>> round(quintic.integral_of_squared(3), 6), quintic.integral_of_squared(4)
        (90.421138, inf)
        """
        nu = integer(nu, "nu", minimum=0)
        option(space, "space", ("joint", "task"))
        if self.motion is None:
            raise ValueError(
                "this Trajectory was built from samples only (motion is None): its integrals need "
                "the exact motion its generator records"
            )
        continuity = self.motion.continuity
        if nu >= 1 and continuity < nu - 1:
            return math.inf
        exact = self.motion.joint_spline if space == "joint" else self.motion.task_spline
        if exact is not None:
            return exact.integral_of_squared(nu)
        fit = self.motion.joint_fit() if space == "joint" else self.motion.task_fit()
        return fit.integral_of_squared(nu)

    def squared_jerk(self) -> float:
        r"""Integral of the squared joint jerk, summed over joints (rad^2/s^5): ``integral_of_squared(3)``.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0).squared_jerk()   # the velocity turns at K1..K3
        inf
        """
        return self.integral_of_squared(3, "joint")

    def summary(self) -> TrajectorySummary:
        """The comparison figures: duration, path length, peak joint speed, squared jerk, continuity.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> s = straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0).summary()
        >>> round(s.duration, 4), s.squared_jerk, s.why_infinite.split(",")[0]
        (19.6803, inf, 'the velocity jumps (continuity C^0)')
        """
        if self.continuity is None:
            raise ValueError("this Trajectory has no continuity class (built from samples only): no summary")
        return TrajectorySummary(
            self.name, self.duration, self.path_length(), self.peak_joint_speed(), self.squared_jerk(), self.continuity
        )

    def at(self, time: float) -> int:
        """Index of the sample nearest to ``time`` (s), for scrubbing; a time outside gives the nearest end.

        Examples
        --------
        >>> from kin.report import TABLE2
        >>> traj = straight_line(Lynxmotion(L3=0.0), TABLE2, 50.0)
        >>> traj.at(traj.keyframe_times[2]), bool(traj.t[traj.at(1e9)] == traj.t[-1])
        (163, True)
        """
        time = finite_scalar(time, "time", unit="s")
        i = int(np.clip(np.searchsorted(self.t, time), 1, len(self.t) - 1)) if len(self.t) > 1 else 0
        if len(self.t) > 1 and abs(self.t[i - 1] - time) <= abs(self.t[i] - time):
            i -= 1
        return i

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write ``t, theta1..theta5, x, y, z`` (s, rad, mm) to a CSV file with a header line.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> from kin.report import TABLE2
        >>> arm = Lynxmotion(L3=0.0)
        >>> with tempfile.TemporaryDirectory() as folder:
        ...     free_motion(arm, keyframe_joints(arm, TABLE2)).to_csv(pathlib.Path(folder) / "t.csv")
        """
        if not isinstance(path, (str, os.PathLike)) or (isinstance(path, str) and not path):
            raise ValueError(f"path must be a file name or path, got {path!r:.40}")
        data = np.column_stack([self.t, self.q, self.p])
        header = "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,theta5_rad,x_mm,y_mm,z_mm"
        np.savetxt(path, data, delimiter=",", header=header, comments="", fmt="%.10g")


def comparison_table(trajectories: Mapping[str, Trajectory]) -> str:
    """A text table of :meth:`Trajectory.summary` for several plans; ∞ for an infinite figure, with the reason.

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> arm = Lynxmotion(L3=0.0)
    >>> print(comparison_table({"line": straight_line(arm, TABLE2[:2], 50.0)}).splitlines()[1].split()[1:])
    ['4.36', '217.9', '0.235', '0.004335', 'C^∞']
    """
    if not isinstance(trajectories, Mapping) or not trajectories:
        raise ValueError(f"trajectories must be a non-empty mapping of names to Trajectory, got {trajectories!r:.40}")
    rows, notes = [], {}
    header = (
        f"{'plan':28s} {'duration [s]':>12s} {'path [mm]':>10s} {'peak joint speed [rad/s]':>25s} "
        f"{'∫ jerk² dt [rad²/s⁵]':>22s} {'continuity':>10s}"
    )
    for name, traj in trajectories.items():
        if not isinstance(traj, Trajectory):
            raise ValueError(f"trajectories[{name!r}] must be a Trajectory, got {traj!r:.40}")
        s = traj.summary()
        if math.isinf(s.squared_jerk):
            mark = "*" * (list(notes).index(s.why_infinite) + 1 if s.why_infinite in notes else len(notes) + 1)
            notes.setdefault(s.why_infinite, mark)
            jerk = f"∞{notes[s.why_infinite]}"
        else:
            jerk = f"{s.squared_jerk:.4g}"
        cont = "C^∞" if s.continuity == math.inf else f"C^{s.continuity:.0f}"
        rows.append(
            f"{name:28s} {s.duration:12.2f} {s.path_length:10.1f} {s.peak_joint_speed:25.3f} {jerk:>22s} {cont:>10s}"
        )
    return "\n".join([header, *rows, *(f"{mark} {why}" for why, mark in notes.items())])


# ------------------------------------------------------------------------------------------ generators


def keyframe_joints(
    arm: Lynxmotion,
    keyframes: ArrayLike,
    *,
    limits: bool = True,
    elbow: Literal["up", "down"] = "up",
    shoulder: Literal["front", "back"] = "front",
) -> NDArray[np.float64]:
    """Check a task (Eq. 21: every keyframe in the workspace) and return the joint vector of every keyframe.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    keyframes : array_like, shape (K, 5)
        Poses ``[x, y, z, psi, mu]`` (mm, rad), K >= 1.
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
    >>> from kin.report import TABLE2
    >>> keyframe_joints(Lynxmotion(L3=0.0), TABLE2).shape
    (5, 5)
    """
    arm = _arm(arm)
    P = _keyframe_array(keyframes, "keyframes")
    limits = _flag(limits, "limits")
    option(elbow, "elbow", ("up", "down"))
    option(shoulder, "shoulder", ("front", "back"))
    far = _beyond_reach(arm, P)
    if far < len(P):
        x, y, z = P[far, :3]
        raise Unreachable(
            f"keyframe K{far} cannot be reached: the point ({x:.4g}, {y:.4g}, {z:.4g}) mm is beyond "
            f"the arm's reach of {_reach(arm):g} mm from its base"
        )
    q = arm.ik(P, elbow=elbow, shoulder=shoulder, limits=limits)
    bad = np.isnan(q[:, 0])
    if bad.any():
        k = int(np.argmax(bad))
        try:
            arm.ik(P[k], elbow=elbow, shoulder=shoulder, limits=limits)
        except Unreachable as exc:
            raise Unreachable(f"keyframe K{k} cannot be reached: {exc}") from None
    return q


def _reach(arm: Lynxmotion) -> float:
    return arm.d1 + arm.L1 + arm.L2 + arm.L3


def _beyond_reach(arm: Lynxmotion, poses: NDArray[np.float64]) -> int:
    """Index of the first pose whose position no configuration can reach (a bound, no IK), or len(poses)."""
    far = np.abs(poses[:, :3]).max(axis=1) > _reach(arm)
    return int(np.argmax(far)) if far.any() else len(poses)


def sample_times(breaks: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Sample times with spacing <= ``dt`` that include every break exactly (vectorised).

    Parameters
    ----------
    breaks : array_like, shape (M + 1,)
        Increasing times (s) that must be samples (keyframes, corners of a speed profile, ...).
    dt : float
        Largest spacing (s), > 0.

    Returns
    -------
    ndarray, shape (N,)

    Raises
    ------
    ValueError
        Above :data:`MAX_SAMPLES` samples, naming how many the call would need.

    Examples
    --------
    >>> sample_times([0.0, 1.0, 1.25], 0.4).tolist()
    [0.0, 0.3333333333333333, 0.6666666666666666, 1.0, 1.25]
    """
    b = finite_array(breaks, "breaks", ndim=(1,))
    if len(b) < 2 or np.any(np.diff(b) <= 0):
        raise ValueError(f"breaks must hold at least 2 increasing times, got {b.tolist()[:6]}")
    dt = positive_scalar(dt, "dt", unit="s")
    T = np.diff(b)
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        need = float(np.sum(np.ceil(T / dt))) + 1
    if not need <= MAX_SAMPLES:
        raise ValueError(
            f"this call would need {need:.3g} samples (duration {b[-1] - b[0]:g} s / dt {dt:g} s), "
            f"above the limit of {MAX_SAMPLES:.0e} samples per trajectory (kin.trajectory.MAX_SAMPLES)"
        )
    n = np.maximum(1, np.ceil(T / dt - DT_SLACK).astype(np.int64))
    seg = np.repeat(np.arange(len(T)), n)
    local = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    t = b[seg] + T[seg] * local / n[seg]
    return np.append(t, b[-1])


def _times(times: object, breaks: NDArray[np.float64]) -> NDArray[np.float64]:
    t = np.atleast_1d(finite_array(times, "times", ndim=(0, 1)))
    if len(t) == 0 or np.any(np.diff(t) <= 0):
        raise ValueError(f"times must hold at least one time, strictly increasing, got {t.tolist()[:6]}")
    if len(t) > MAX_SAMPLES:
        raise ValueError(f"times holds {len(t)} samples, above the limit of {MAX_SAMPLES:.0e} per trajectory")
    if t[0] < breaks[0] or t[-1] > breaks[-1]:
        raise ValueError(
            f"times must lie within the trajectory [{breaks[0]:g}, {breaks[-1]:g}] s, got [{t[0]:g}, {t[-1]:g}] s"
        )
    return t


#: Largest rate or acceleration entry a motion may have: the checks after it square and sum them (norms, speed^2).
_SQUARE_LIMIT = 1e150


def _finite_or_refuse(arrays: Sequence[NDArray[np.float64]], why: str, limit: float = math.inf) -> None:
    if not all(np.all(np.abs(a) <= limit) for a in arrays):  # NaN fails too
        raise ValueError(why)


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
    r"""Joint-space motion through keyframes, at rest at each one (Eqs. 22-30).

    Per joint and segment of duration :math:`T`, ``kind="cubic"`` solves Eqs. 24-26:
    :math:`\theta(\tau) = \theta_0 + \Delta\,(3s^2 - 2s^3)`, :math:`s = \tau / T`, i.e. coefficients
    :math:`[p_3, p_2, p_1, p_0] = [-2\Delta/T^3, 3\Delta/T^2, 0, \theta_0]` (the report's ``getCoeff``
    is this with :math:`T = 2` written in: see :func:`kin.report.get_coeff`); ``kind="quintic"`` also has
    zero acceleration at the keyframes: :math:`\theta_0 + \Delta\,(10s^3 - 15s^4 + 6s^5)`.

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
    c[:, 0] = Q[:-1]
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        if kind == "cubic":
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
        q, qd, qdd = spline(t), spline(t, 1), spline(t, 2)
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


def _joint_rates(
    arm: Lynxmotion, q: NDArray[np.float64], rates: NDArray[np.float64], accels: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Joint velocities, accelerations (rad/s, rad/s^2) and ``Jdot qd`` at the samples, exact to rounding.

    Resolved rate on the exact pose rates and accelerations of the path: ``qd = J^-1 xd`` and
    ``qdd = J^-1 (xdd - Jdot qd)`` (:meth:`kin.lynx.Lynxmotion.joint_rates`, damped only where a singular value
    of the normalised Jacobian is below :data:`kin.lynx.DAMPING`). Rates that overflow come back as inf, for
    the caller's message.
    """
    try:
        with warnings.catch_warnings():  # damped rows are the caller's to refuse, with its own message
            warnings.simplefilter("ignore", DampedWarning)
            qd = arm.joint_rates(q, rates)
            bias = np.einsum("nij,nj->ni", arm.jacobian_dot(q, qd), qd)
            qdd = arm.joint_rates(q, accels - bias)
    except ValueError:
        inf = np.full_like(q, np.inf)
        return inf, inf, inf
    return qd, qdd, bias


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


def _task_velocity(arm: Lynxmotion, q: NDArray[np.float64], qd: NDArray[np.float64]) -> NDArray[np.float64]:
    """The end-effector velocity ``J(q) qd``, position rows (mm/s), shape (N, 3)."""
    return np.einsum("nij,nj->ni", arm.jacobian(q)[:, :3], qd)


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
    if isinstance(geometries, (str, bytes)) or not isinstance(geometries, Sequence) or not geometries:
        raise ValueError(f"geometries must be a non-empty sequence of path geometries, got {geometries!r:.40}")
    for i, g in enumerate(geometries):
        if not isinstance(g, PathGeometry):
            raise ValueError(f"geometries[{i}] must be a PathGeometry (e.g. a Line), got {g!r:.40}")
    ends = [(g.pose(np.array([g.length]))[0], h.pose(np.array([0.0]))[0]) for g, h in zip(geometries, geometries[1:])]
    for i, (end, start) in enumerate(ends):
        if np.abs(end - start).max() > JOIN_RTOL * max(1.0, float(np.abs(end).max())):
            raise ValueError(f"geometries[{i + 1}] must start where geometries[{i}] ends: {start} != {end}")
    name = _text(name, "name")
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
    motion = _PathMotion(arm, legs)
    try:
        t = sample_times(motion.breaks, timing.dt)
    except ValueError as exc:
        raise ValueError(
            f"at speed {timing.speed:g} mm/s (accel {timing.accel:g} mm/s^2) the motion lasts "
            f"{t_start - timing.t0:.3g} s: {exc}"
        ) from None
    poses = motion.poses(t)
    first = poses[0]
    start = keyframe_joints(arm, first[None], limits=limits)[0] if q0 is None else _joint_vector(q0, "q0")
    q = joint_path(arm, poses, t, q0=start, limits=limits, name=name)
    motion.sample_t, motion.sample_q = t, q
    with np.errstate(over="ignore", invalid="ignore"):
        rates, accels = motion.pose_rates(t), motion.pose_accelerations(t)
        qd, qdd, bias = _joint_rates(arm, q, rates, accels)
        J = arm.jacobian(q)[:, :3]  # the position rows, once for the velocity and the acceleration
        pd = np.einsum("nij,nj->ni", J, qd)
        reached = np.einsum("nij,nj->ni", J, qdd) + bias[:, :3]
    _finite_or_refuse(
        [qd, qdd, pd, reached, rates, accels],
        f"the motion is too fast for floating point: speed {timing.speed:g} mm/s and "
        f"accel {timing.accel:g} mm/s^2 make the joint accelerations overflow",
        _SQUARE_LIMIT,
    )
    _motion_followed_or_refuse(arm, q, t, pd, reached, rates[:, :3], accels[:, :3], name)
    _steps_explained_or_refuse(q, qd, qdd, t, name)
    p = arm.fk(q)[:, :3]
    _axis_resolved_or_refuse(arm, q, p, t, name)
    return Trajectory(
        t=t,
        q=q,
        qd=qd,
        qdd=qdd,
        p=p,
        keyframe_times=np.array([leg.t0 for leg in legs] + [t_start]),
        name=name,
        pd=pd,
        continuity=motion.continuity,
        motion=motion,
    )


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
    r"""The end effector on straight segments between keyframes (Eqs. 31-32, corrected timing).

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
