"""Trajectories: timing along a path, the speed profile (constant speed or trapezoid) and :class:`Timing`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, finite_scalar, option, positive_scalar
from ..ppoly import PiecewisePolynomial
from .options import BREAK_RTOL, DEFAULT_RAMP_TIME, MIN_LENGTH, Profile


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
                coefficients, T = [[[0.0], [v]]], [length / v]  # Eq. 32 as intended: the leg's length over v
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
