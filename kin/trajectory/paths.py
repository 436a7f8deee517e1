"""Trajectories: path geometry (:class:`PathGeometry`, :class:`Line`, Eq. 31) and the exact motions behind them."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array
from ..lynx import Lynxmotion
from ..ppoly import JUMP_RTOL, PiecewiseChebyshev, PiecewisePolynomial
from .options import BREAK_RTOL, MIN_LENGTH, _norms
from .timing import SpeedProfile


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
        self.direction = step / self.length  # Eq. 31: d pose / ds, unit in position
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
    s0, s1, s2, s3, s4 = (float(leg.law.law.segment_values(k, t, nu)[0, 0]) for nu in range(5))
    g1, g2, g3, g4 = leg.geometry.derivatives(np.array([s0]), np.array([geo_piece], dtype=np.intp))[0]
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
