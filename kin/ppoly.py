r"""Piecewise polynomials in local time, the common currency of the trajectory generators.

Segment ``k`` is :math:`p_k(\tau) = \sum_j c_{k,j} \tau^j` for :math:`0 \le \tau \le T_k`, starting at
global time :math:`t_0 + T_0 + \dots + T_{k-1}`. Local time keeps the powers small (the report's
global-time form, Eq. 49, grows as :math:`t^n`). :meth:`PiecewisePolynomial.to_ppoly` hands the
same curve to :class:`scipy.interpolate.PPoly`, whose evaluation, derivatives and integrals agree.

Units: time in seconds; the values in whatever the coefficients carry (rad for joints, mm for positions).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._check import durations as _check_durations
from ._check import finite_array, finite_scalar, integer

if TYPE_CHECKING:  # pragma: no cover
    from scipy.interpolate import PPoly

__all__ = ["PiecewisePolynomial", "falling_factorial"]

#: Slack on the time range (s): a time this far outside ``[t0, t0 + duration]`` is clamped, not refused.
TIME_SLACK = 1e-9


def falling_factorial(j: ArrayLike, r: int) -> NDArray[np.float64]:
    r"""The falling factorial :math:`j (j-1) \cdots (j-r+1) = j! / (j-r)!`, and 0 where ``j < r``.

    It is the factor by which differentiating :math:`\tau^j` ``r`` times scales the coefficient,
    :math:`\frac{d^r}{d\tau^r}\tau^j = \frac{j!}{(j-r)!}\tau^{j-r}`.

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
    j = np.asarray(j)
    out = np.ones(j.shape)
    for i in range(r):  # r factors (r is a derivative order, a handful at most)
        out = out * (j - i)
    return np.where(j >= r, out, 0.0)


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
            raise ValueError(f"coefficients need at least one segment, one power and one dimension, "
                             f"got shape {c.shape}")
        self.coefficients = c
        self.durations = _check_durations(durations, c.shape[0])
        self.t0 = finite_scalar(t0, "t0", unit="s")
        self.breaks = self.t0 + np.concatenate([[0.0], np.cumsum(self.durations)])
        if not np.all(np.isfinite(self.breaks)) or np.any(np.diff(self.breaks) <= 0):
            raise ValueError(f"the segment boundaries t0 + cumulative durations are not increasing in floating point "
                             f"(t0 = {self.t0:g} s, durations from {self.durations.min():g} to "
                             f"{self.durations.max():g} s): shift t0 or rescale time")

    @property
    def order(self) -> int:
        """Polynomial order n (degree of the segments)."""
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
        """Coefficients of the ``nu``-th derivative in local time, shape (M, max(n + 1 - nu, 0), D)."""
        nu = integer(nu, "nu", minimum=0)
        c = self.coefficients
        factor = falling_factorial(np.arange(c.shape[1]), nu)
        return (c * factor[None, :, None])[:, nu:]

    def segment_of(self, t: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        """Segment index and local time of global times ``t`` (s), each shape (N,).

        A time on a boundary belongs to the later segment, except the final time.
        """
        t = np.atleast_1d(finite_array(t, "t"))
        lo, hi = self.breaks[0], self.breaks[-1]
        outside = (t < lo - TIME_SLACK) | (t > hi + TIME_SLACK)
        if np.any(outside):
            raise ValueError(f"time {t[outside][0]:g} s is outside the trajectory [{lo:g}, {hi:g}] s")
        k = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.durations) - 1)
        tau = np.clip(t - self.breaks[k], 0.0, self.durations[k])
        return k, tau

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
        """
        nu = integer(nu, "nu", minimum=0)
        k, tau = self.segment_of(t)
        if nu > self.order:
            return np.zeros((len(k), self.dimensions))
        c = self.derivative_coefficients(nu)[k]              # (N, n + 1 - nu, D)
        out = c[:, -1]
        for j in range(c.shape[1] - 2, -1, -1):              # Horner over the powers, not over samples
            out = out * tau[:, None] + c[:, j]
        return out

    def integral_of_squared(self, nu: int) -> float:
        r"""Exact :math:`\sum_k \int_0^{T_k} \lVert p_k^{(\nu)}(\tau) \rVert^2 d\tau`, summed over dimensions.

        Only the segments' interiors count: a jump of a lower derivative at a boundary (which would
        make the true integral infinite) is not seen here; see :meth:`jumps`.

        Examples
        --------
        >>> pp = PiecewisePolynomial([[[1.0], [2.0], [3.0]]], [2.0])   # 1 + 2 t + 3 t^2 on [0, 2]
        >>> pp.integral_of_squared(1)                                  # int_0^2 (2 + 6t)^2 dt
        152.0
        """
        c = self.derivative_coefficients(nu)                   # (M, m, D)
        m = c.shape[1]
        if m == 0:
            return 0.0
        p = np.arange(m)
        powers = p[:, None] + p[None, :] + 1                   # int_0^T tau^(i+j) = T^(i+j+1) / (i+j+1)
        H = self.durations[:, None, None] ** powers / powers   # (M, m, m)
        return float(np.einsum("kid,kij,kjd->", c, H, c))

    def jumps(self, nu: int) -> NDArray[np.float64]:
        """Jump ``p_{k+1}^(nu)(0) - p_k^(nu)(T_k)`` of the nu-th derivative at each interior boundary, (M - 1, D)."""
        c = self.derivative_coefficients(nu)
        if c.shape[1] == 0:
            return np.zeros((len(self.durations) - 1, self.dimensions))
        powers = self.durations[:-1, None] ** np.arange(c.shape[1])[None, :]   # (M - 1, m)
        end = np.einsum("km,kmd->kd", powers, c[:-1])
        return c[1:, 0] - end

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
        return (f"PiecewisePolynomial({len(self.durations)} segments of order {self.order}, "
                f"{self.dimensions} dimension(s), t in [{self.breaks[0]:g}, {self.breaks[-1]:g}] s)")
