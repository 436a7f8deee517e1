"""Piecewise polynomials in local time: :class:`PiecewisePolynomial`, the common currency of the trajectories."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import durations as _check_durations
from .._check import finite_array, finite_scalar, integer, positive_scalar

if TYPE_CHECKING:  # pragma: no cover
    from scipy.interpolate import PPoly


#: Slack on the time range (s): a time this far outside ``[t0, t0 + duration]`` is clamped, not refused.
TIME_SLACK = 1e-9

#: A derivative "jumps" at a boundary when its two one-sided values differ by more than this fraction of
#: their size (rounding in the coefficients leaves about 1e-15; a real jump is far larger).
JUMP_RTOL = 1e-10

#: :meth:`PiecewiseChebyshev.fit` stops doubling the nodes when the last Chebyshev coefficients are below
#: this fraction of the function's variation on the piece (or at the rounding level of its values).
FIT_TOL = 1e-13

#: ... and when a second fit on other nodes agrees with the first to this fraction of the variation (a small
#: tail alone can be aliasing: a mode above the nodes' reach folds onto a lower one).
FIT_AGREE_RTOL = 1e-10

#: Coefficients below this fraction of the variation are rounding noise and are dropped (chopped), so
#: that differentiating the series does not amplify them.
CHOP_TOL = 1e-14

#: Relative tolerance of the figures computed from a Chebyshev fit (integrals of squared derivatives,
#: largest derivatives), checked against a second fit on other nodes before returning.
QUAD_RTOL = 1e-6

#: Relative tolerance of :meth:`PiecewiseChebyshev.integral_of_norm` (adaptive quadrature), and its most
#: subintervals per piece.
NORM_RTOL = 1e-9
QUAD_LIMIT = 200

#: Most Chebyshev nodes per piece; a function that needs more is not smooth enough there.
MAX_NODES = 1024

#: A piece whose series needs more terms than this is halved: differentiating a series of m terms
#: amplifies its rounding by about m^2 per derivative, so short series keep the derivatives accurate.
SPLIT_TERMS = 24

#: Most halvings of one piece (so at most 2^6 = 64 sub-pieces).
MAX_SPLITS = 6
_FIRST_NODES = 16

#: A root of a derivative counts as real (a candidate extreme) when its imaginary part is below this (in
#: units of the segment, s = tau / T, or of the Chebyshev variable x).
ROOT_IMAG_TOL = 1e-9

#: The rounding level of a series: this many machine epsilons of its largest coefficient.
ROUNDING_EPS = 32 * np.finfo(float).eps


def falling_factorial(j: ArrayLike, r: int) -> NDArray[np.float64]:
    r"""The falling factorial :math:`j (j-1) \cdots (j-r+1) = j! / (j-r)!`, and 0 where ``j < r``.

    It is the factor by which differentiating :math:`\tau^j` ``r`` times scales the coefficient,
    :math:`\frac{d^r}{d\tau^r}\tau^j = \frac{j!}{(j-r)!}\tau^{j-r}`: the factors of the report's
    derivatives of a quintic, Eq. 52 (``r = 1``), Eq. 53 (2), Eq. 54 (3) and Eq. 55 (4).

    Parameters
    ----------
    j : array_like of int
        Powers (>= 0).
    r : int
        Derivative order (>= 0).

    Returns
    -------
    ndarray of float, the shape of ``j``

    Examples
    --------
    >>> falling_factorial(np.arange(7), 4).tolist()
    [0.0, 0.0, 0.0, 0.0, 24.0, 120.0, 360.0]
    """
    r = integer(r, "r", minimum=0)
    jj = finite_array(j, "j")
    if np.any(jj < 0) or np.any(jj != np.round(jj)):
        raise ValueError(f"j must hold non-negative integer powers, got {jj.ravel()[:5].tolist()}")
    out = np.ones(jj.shape)
    with np.errstate(over="ignore", invalid="ignore"):
        for i in range(min(r, int(jj.max(initial=0)) + 1)):  # r factors; beyond max(j) every entry is 0 anyway
            out = out * (jj - i)
    if not np.all(np.isfinite(out)):
        raise ValueError(f"the falling factorial of j up to {jj.max():g} over r = {r} factors overflows floating point")
    return np.where(jj >= r, out, 0.0)


def _scaled_by_duration(c: NDArray[np.float64], T: NDArray[np.float64]) -> NDArray[np.float64]:
    """``c[k, j, d] * T[k] ** j``: the coefficients in the unit variable ``s = tau / T`` (overflow-safe)."""
    j = np.arange(c.shape[1])
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        b = c * (T[:, None] ** j[None, :])[:, :, None]
    if np.all(np.isfinite(b)):
        return b
    with np.errstate(divide="ignore", over="ignore", under="ignore", invalid="ignore"):  # through logarithms
        logs = np.log(np.abs(c)) + (j[None, :] * np.log(T)[:, None])[:, :, None]
        return np.where(c == 0, 0.0, np.sign(c) * np.exp(logs))


class PiecewisePolynomial:
    r"""Polynomial segments in local time, evaluated at global times (vectorised).

    Parameters
    ----------
    coefficients : array_like, shape (M, n + 1, D)
        Ascending powers of local time, per segment and dimension.
    durations : array_like, shape (M,) or float
        Segment durations (s), positive.
    t0 : float
        Start time (s).

    Attributes
    ----------
    coefficients : ndarray, shape (M, n + 1, D)
    durations : ndarray, shape (M,)
    t0 : float
    breaks : ndarray, shape (M + 1,)
        Global times of the segment boundaries (s).

    Examples
    --------
    >>> pp = PiecewisePolynomial([[[0.0], [0.0], [3.0], [-2.0]]], [1.0])   # 3 t^2 - 2 t^3
    >>> pp([0.0, 0.5, 1.0])[:, 0].tolist(), float(pp([0.5], nu=1)[0, 0])
    ([0.0, 0.5, 1.0], 1.5)
    """

    def __init__(self, coefficients: ArrayLike, durations: ArrayLike, t0: float = 0.0) -> None:
        c = finite_array(coefficients, "coefficients", ndim=(3,))
        if c.shape[0] == 0 or c.shape[1] == 0 or c.shape[2] == 0:
            raise ValueError(
                f"coefficients need at least one segment, one power and one dimension, got shape {c.shape}"
            )
        self.coefficients = c
        self.durations = _check_durations(durations, c.shape[0])
        self.t0 = finite_scalar(t0, "t0", unit="s")
        with np.errstate(over="ignore", invalid="ignore"):
            self.breaks = self.t0 + np.concatenate([[0.0], np.cumsum(self.durations)])
        if not np.all(np.isfinite(self.breaks)) or np.any(np.diff(self.breaks) <= 0):
            raise ValueError(
                f"the segment boundaries t0 + cumulative durations are not increasing in floating point "
                f"(t0 = {self.t0:g} s, durations from {self.durations.min():g} to "
                f"{self.durations.max():g} s): shift t0 or rescale time"
            )

    @property
    def order(self) -> int:
        """Polynomial order n (degree of the segments).

        Examples
        --------
        >>> pp = PiecewisePolynomial(np.zeros((3, 4, 2)), [1.0, 2.0, 0.5])
        >>> pp.order, pp.dimensions, pp.duration
        (3, 2, 3.5)
        """
        return self.coefficients.shape[1] - 1

    @property
    def dimensions(self) -> int:
        """Number of dimensions D."""
        return self.coefficients.shape[2]

    @property
    def duration(self) -> float:
        """Total duration (s)."""
        return float(self.breaks[-1] - self.t0)

    def derivative_coefficients(self, nu: int) -> NDArray[np.float64]:
        """Coefficients of the ``nu``-th derivative in local time, shape (M, max(n + 1 - nu, 0), D).

        Examples
        --------
        >>> PiecewisePolynomial([[[1.0], [2.0], [3.0]]], [1.0]).derivative_coefficients(1)[0, :, 0].tolist()
        [2.0, 6.0]
        """
        nu = integer(nu, "nu", minimum=0)
        c = self.coefficients
        if nu > self.order:
            return np.zeros((c.shape[0], 0, c.shape[2]))
        factor = falling_factorial(np.arange(c.shape[1]), nu)
        with np.errstate(over="ignore", invalid="ignore"):
            out = (c * factor[None, :, None])[:, nu:]
        if not np.all(np.isfinite(out)):
            raise ValueError(
                f"the coefficients of derivative nu = {nu} overflow floating point "
                f"(largest coefficient {np.abs(c).max():.3g}): rescale time or values"
            )
        return out

    def segment_of(self, t: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Segment index and local time of global times ``t`` (s), each shape (N,).

        A time on a boundary belongs to the later segment, except the final time.

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[0.0]], [[1.0]]], [1.0, 2.0])
        >>> k, tau = pp.segment_of([0.5, 1.0, 3.0])
        >>> k.tolist(), tau.tolist()
        ([0, 1, 1], [0.5, 0.0, 2.0])
        """
        t = np.atleast_1d(finite_array(t, "t", ndim=(0, 1)))
        lo, hi = self.breaks[0], self.breaks[-1]
        outside = (t < lo - TIME_SLACK) | (t > hi + TIME_SLACK)
        if np.any(outside):
            raise ValueError(f"t must lie within the curve's time range [{lo:g}, {hi:g}] s, got {t[outside][0]:g} s")
        k = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.durations) - 1)
        tau = np.clip(t - self.breaks[k], 0.0, self.durations[k])
        return k, tau

    def segment_values(self, k: ArrayLike, tau: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """The ``nu``-th derivative of segment ``k`` at its local time ``tau``, shape (N, D).

        Unlike :meth:`__call__`, this chooses the segment, so it gives the one-sided values at a
        boundary: the end of segment ``k`` is ``segment_values(k, durations[k])``.

        Parameters
        ----------
        k : array_like of int, shape (N,)
            Segment indices.
        tau : array_like, shape (N,)
            Local times (s), within ``[0, durations[k]]``.
        nu : int
            Derivative order.

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0])   # up, then down
        >>> pp.segment_values([0, 1], [1.0, 0.0], nu=1)[:, 0].tolist()             # slope either side of t = 1
        [1.0, -1.0]
        """
        nu = integer(nu, "nu", minimum=0)
        kk = np.atleast_1d(finite_array(k, "k", ndim=(0, 1)))
        tt = np.atleast_1d(finite_array(tau, "tau", ndim=(0, 1)))
        if kk.shape != tt.shape:
            raise ValueError(f"k and tau must have the same shape, got {kk.shape} and {tt.shape}")
        if np.any(kk != np.round(kk)) or np.any(kk < 0) or np.any(kk >= len(self.durations)):
            raise ValueError(f"k must hold segment indices 0..{len(self.durations) - 1}, got {kk.tolist()[:5]}")
        ki = kk.astype(np.intp)
        if np.any(tt < -TIME_SLACK) or np.any(tt > self.durations[ki] + TIME_SLACK):
            raise ValueError(f"tau must lie within each segment's duration, got {tt.tolist()[:5]} s")
        return self._horner(self.derivative_coefficients(nu)[ki], np.clip(tt, 0.0, self.durations[ki]))

    def _horner(self, c: NDArray[np.float64], tau: NDArray[np.float64]) -> NDArray[np.float64]:
        """Evaluate per-sample coefficients ``c`` (N, m, D) at ``tau`` (N,), refusing an overflow."""
        if c.shape[1] == 0:
            return np.zeros((len(tau), self.dimensions))
        out = c[:, -1]
        with np.errstate(over="ignore", invalid="ignore"):
            for j in range(c.shape[1] - 2, -1, -1):  # Horner over the powers, not over samples
                out = out * tau[:, None] + c[:, j]
        if not np.all(np.isfinite(out)):
            raise ValueError("the polynomial's values overflow floating point at these times: rescale time or values")
        return out

    def __call__(self, t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """Values (``nu = 0``) or ``nu``-th derivatives at global times ``t``.

        Parameters
        ----------
        t : array_like, shape (N,)
            Times (s) within ``[t0, t0 + duration]`` (:data:`TIME_SLACK` of slack).
        nu : int
            Derivative order (>= 0).

        Returns
        -------
        ndarray, shape (N, D)

        Examples
        --------
        >>> PiecewisePolynomial([[[0.0], [2.0]]], [1.0])([0.25, 1.0])[:, 0].tolist()
        [0.5, 2.0]
        """
        nu = integer(nu, "nu", minimum=0)
        k, tau = self.segment_of(t)
        return self._horner(self.derivative_coefficients(nu)[k], tau)

    def integral_of_squared(self, nu: int) -> float:
        r"""Exact :math:`\sum_k \int_0^{T_k} \lVert p_k^{(\nu)}(\tau) \rVert^2 d\tau`, summed over dimensions.

        Only the segments' interiors count: a jump of a lower derivative at a boundary (which makes
        the true integral over the whole curve infinite) is not seen here; see :meth:`jumps` and
        :meth:`measured_continuity`. Each segment is integrated in its unit time :math:`s = \tau / T_k`, so
        durations of 1e-50 or 1e50 s do not overflow on the way.

        Parameters
        ----------
        nu : int
            Derivative order (>= 0): 3 for the squared jerk, 4 for the snap of Eq. 48.

        Returns
        -------
        float
            In (units of the values)^2 / s^(2 nu - 1).

        Raises
        ------
        ValueError
            If the integral itself exceeds the floating-point range.

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[1.0], [2.0], [3.0]]], [2.0])   # 1 + 2 t + 3 t^2 on [0, 2]
        >>> pp.integral_of_squared(1)                                  # int_0^2 (2 + 6t)^2 dt
        152.0
        """
        c = self.derivative_coefficients(nu)  # (M, m, D)
        m = c.shape[1]
        if m == 0:
            return 0.0
        T = self.durations
        b = _scaled_by_duration(c, T)  # p^(nu)(s T) = sum_j b_j s^j
        p = np.arange(m)
        hilbert = 1.0 / (p[:, None] + p[None, :] + 1)  # int_0^1 s^(i+j) ds
        with np.errstate(over="ignore", invalid="ignore", under="ignore"):
            per_segment = np.sum(b * np.matmul(hilbert, b), axis=(1, 2))  # b_k^T H b_k, summed over dimensions
            total = float(np.sum(per_segment * T))
        if not math.isfinite(total):
            raise ValueError(
                f"the integral of the squared derivative nu = {nu} exceeds the floating-point range "
                f"(durations up to {T.max():g} s): rescale time or values"
            )
        return total

    def jumps(self, nu: int) -> NDArray[np.float64]:
        """Jump ``p_{k+1}^(nu)(0) - p_k^(nu)(T_k)`` of the nu-th derivative at each interior boundary, (M - 1, D).

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0])
        >>> pp.jumps(0).tolist(), pp.jumps(1).tolist()
        ([[0.0]], [[-2.0]])
        """
        left, right = self._one_sided(nu)
        return right - left

    def _one_sided(self, nu: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Left and right values of derivative ``nu`` at the interior boundaries, each (M - 1, D)."""
        M = len(self.durations)
        k = np.arange(M - 1)
        left = self.segment_values(k, self.durations[:-1], nu) if M > 1 else np.zeros((0, self.dimensions))
        right = self.derivative_coefficients(nu)[1:, 0] if self.order >= nu else np.zeros((M - 1, self.dimensions))
        return left, right

    def measured_continuity(self, rtol: float = JUMP_RTOL) -> float:
        r"""The highest derivative order that is continuous at every interior boundary.

        0 means the first derivative (the velocity) jumps somewhere, 1 the second, and so on;
        ``math.inf`` for a curve with no jump at all (a single segment, or segments that join
        smoothly to every order). ``-1`` if the values themselves jump. A derivative jumps where
        its two one-sided values differ by more than ``rtol`` times its largest size on the curve
        (so that the rounding left in a derivative that is zero on both sides is not a jump).
        Measured from the coefficients; a motion that knows its class by construction states it as
        a ``continuity`` attribute instead (:attr:`kin.trajectory.Trajectory.continuity`,
        :attr:`kin.minsnap.MinSnapTrajectory.continuity`).

        The integral of the squared derivative :math:`\nu` over the whole curve is finite exactly
        when the continuity is at least :math:`\nu - 1`.

        Parameters
        ----------
        rtol : float
            Relative size of a jump that counts (default :data:`JUMP_RTOL`).

        Returns
        -------
        int or math.inf

        Examples
        --------
        >>> PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0]).measured_continuity()   # a corner
        0
        >>> PiecewisePolynomial([[[0.0], [1.0]]], [1.0]).measured_continuity()
        inf
        """
        rtol = positive_scalar(rtol, "rtol")
        for nu in range(self.order + 1):  # derivatives above the order are zero on both sides
            left, right = self._one_sided(nu)
            bound = np.abs(_scaled_by_duration(self.derivative_coefficients(nu), self.durations)).sum(axis=1)
            if np.any(np.abs(right - left) > rtol * float(bound.max())):  # |p^(nu)| <= sum_j |b_j| per segment
                return nu - 1
        return math.inf

    def max_abs(self, nu: int = 1) -> NDArray[np.float64]:
        """The largest absolute value of the ``nu``-th derivative over the whole curve, per dimension, (D,).

        Exact: each segment's extremes are at its ends or at the real roots of the next derivative
        (a loop over segments and dimensions, each a small polynomial, not over samples).

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[0.0], [0.0], [3.0], [-2.0]]], [1.0])   # 3 t^2 - 2 t^3
        >>> pp.max_abs(1).tolist()                                            # 6 t - 6 t^2 peaks at t = 1/2
        [1.5]
        """
        c = self.derivative_coefficients(nu)
        if c.shape[1] == 0:
            return np.zeros(self.dimensions)
        b = _scaled_by_duration(c, self.durations)  # in s = tau / T on [0, 1]
        best = np.zeros(self.dimensions)
        for k in range(b.shape[0]):
            for d in range(b.shape[2]):
                poly = np.polynomial.Polynomial(b[k, :, d])
                crit = poly.deriv().roots() if b.shape[1] > 2 else np.array([])
                re, im = np.real(crit), np.imag(crit)
                real = re[(np.abs(im) <= ROOT_IMAG_TOL) & (re > 0) & (re < 1)]
                best[d] = max(best[d], float(np.max(np.abs(poly(np.concatenate([[0.0, 1.0], real]))))))
        return best

    def to_ppoly(self) -> PPoly:
        """The same curve as a :class:`scipy.interpolate.PPoly` (breakpoints ``breaks``, local powers).

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 2.0])
        >>> sp = pp.to_ppoly()
        >>> float(sp(2.0)[0]), float(sp.integrate(0.0, 3.0)[0])
        (0.0, 0.5)
        """
        from scipy.interpolate import PPoly

        # PPoly holds c[m, i] * (x - breaks[i])^(k - m): highest power first, segments on axis 1
        return PPoly(np.moveaxis(self.coefficients[:, ::-1, :], 0, 1).copy(), self.breaks, extrapolate=False)

    def __repr__(self) -> str:
        return (
            f"PiecewisePolynomial({len(self.durations)} segments of order {self.order}, "
            f"{self.dimensions} dimension(s), t in [{self.breaks[0]:g}, {self.breaks[-1]:g}] s)"
        )
