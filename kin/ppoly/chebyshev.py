"""Piecewise Chebyshev fits of smooth curves: :class:`PiecewiseChebyshev` (integrals, maxima)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.polynomial import chebyshev as cheb
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, integer
from .polynomial import (
    _FIRST_NODES,
    CHOP_TOL,
    FIT_AGREE_RTOL,
    FIT_TOL,
    MAX_NODES,
    MAX_SPLITS,
    NORM_RTOL,
    QUAD_LIMIT,
    QUAD_RTOL,
    ROOT_IMAG_TOL,
    ROUNDING_EPS,
    SPLIT_TERMS,
    TIME_SLACK,
)

if TYPE_CHECKING:  # pragma: no cover
    pass


# --------------------------------------------------------------------------------------- Chebyshev pieces
def _nodes(n: int) -> NDArray[np.float64]:
    """Chebyshev points of the first kind in [-1, 1], ascending."""
    return -np.cos(np.pi * (np.arange(n) + 0.5) / n)


def _coefficients(values: NDArray[np.float64]) -> NDArray[np.float64]:
    """Chebyshev coefficients (n, D) of the interpolant through values (n, D) at :func:`_nodes` (n)."""
    n = len(values)
    c = cheb.chebvander(_nodes(n), n - 1).T @ values * (2.0 / n)
    c[0] /= 2
    return c


def _levels(c: NDArray[np.float64]) -> tuple[float, float]:
    """The variation scale of a series (its largest non-constant coefficient) and its rounding floor."""
    variation = float(np.abs(c[1:]).max(initial=0.0))
    floor = ROUNDING_EPS * float(np.abs(c).max(initial=0.0))
    return variation, floor


def _difference(c: NDArray[np.float64], other: NDArray[np.float64]) -> float:
    """The largest difference of two series' coefficients (the shorter padded with zeros)."""
    d = np.zeros((max(len(c), len(other)), c.shape[1]))
    d[: len(c)] += c
    d[: len(other)] -= other
    return float(np.abs(d).max())


def _agree(c: NDArray[np.float64], other: NDArray[np.float64]) -> bool:
    """Whether two fits of one function (on different nodes) agree to FIT_AGREE_RTOL or their rounding."""
    variation, floor = _levels(c)
    return _difference(c, other) <= max(FIT_AGREE_RTOL * variation, 100 * floor)


def _chop(c: NDArray[np.float64]) -> NDArray[np.float64]:
    """Drop the trailing coefficients that are rounding noise (below CHOP_TOL of the variation)."""
    variation, floor = _levels(c)
    keep = np.nonzero(np.abs(c).max(axis=1) > max(CHOP_TOL * variation, floor))[0]
    return c[: (keep[-1] + 1 if len(keep) else 1)]


class PiecewiseChebyshev:
    r"""A curve made of Chebyshev series, one per piece, evaluated at global times.

    On piece :math:`i`, :math:`f(t) = \sum_j c_{i,j} T_j(x)` with
    :math:`x = 2 (t - b_i) / (b_{i+1} - b_i) - 1`. Build one with :meth:`fit`.

    Parameters
    ----------
    coefficients : sequence of array_like, each shape (n_i, D), or ndarray (P, n, D)
        The Chebyshev coefficients of each piece (any number of terms per piece).
    breaks : array_like, shape (P + 1,)
        Piece boundaries (s), increasing.

    Attributes
    ----------
    coefficients : list of ndarray
    breaks : ndarray, shape (P + 1,)
    check : PiecewiseChebyshev or None
        An independent fit of the same function (other nodes), set by :meth:`fit`: every figure
        computed from this one is compared with it and refused beyond :data:`QUAD_RTOL`.

    Examples
    --------
    >>> f = PiecewiseChebyshev([[[0.5], [0.5]]], [0.0, 2.0])     # (1 + x) / 2 = t / 2 on [0, 2]
    >>> f([1.0, 2.0])[:, 0].tolist(), f([1.0], nu=1)[0, 0].item()
    ([0.5, 1.0], 0.5)
    """

    def __init__(self, coefficients: Sequence[ArrayLike], breaks: ArrayLike) -> None:
        b = finite_array(breaks, "breaks", ndim=(1,))
        if len(b) < 2 or np.any(np.diff(b) <= 0):
            raise ValueError(f"breaks must hold at least 2 increasing times, got {b.tolist()[:6]}")
        if isinstance(coefficients, np.ndarray) and coefficients.ndim == 3:
            coefficients = list(coefficients)
        if isinstance(coefficients, (str, bytes)) or not isinstance(coefficients, Sequence):
            raise ValueError(
                f"coefficients must be a sequence of (n, D) arrays, one per piece, got {type(coefficients).__name__}"
            )
        if len(coefficients) != len(b) - 1:
            raise ValueError(f"coefficients must hold one array per piece: {len(coefficients)} for {len(b) - 1} pieces")
        cs = [finite_array(c, f"coefficients[{i}]", ndim=(2,)) for i, c in enumerate(coefficients)]
        if any(c.shape[0] == 0 for c in cs) or len({c.shape[1] for c in cs}) != 1 or cs[0].shape[1] == 0:
            raise ValueError(
                f"coefficients must be non-empty arrays with the same number of dimensions, "
                f"got shapes {[c.shape for c in cs][:6]}"
            )
        self.coefficients = cs
        self.breaks = b
        self.check: PiecewiseChebyshev | None = None

    @property
    def dimensions(self) -> int:
        """Number of dimensions D.

        Examples
        --------
        >>> PiecewiseChebyshev([np.zeros((3, 2))], [0.0, 1.0]).dimensions
        2
        """
        return self.coefficients[0].shape[1]

    @classmethod
    def fit(
        cls, f: Callable[[NDArray[np.float64], int], ArrayLike], breaks: ArrayLike, *, max_nodes: int = MAX_NODES
    ) -> PiecewiseChebyshev:
        """Fit ``f`` on each piece to rounding accuracy; attach an independent check fit.

        On each piece the number of Chebyshev nodes doubles from 16 until the last coefficients
        fall below :data:`FIT_TOL` of the function's variation there (or its rounding level); the
        coefficients below :data:`CHOP_TOL` are then dropped, and a piece that still needs more than
        :data:`SPLIT_TERMS` terms is halved (so the fit's breaks may be finer than ``breaks``). A small
        tail can be aliasing (T_23 at 16 nodes is -T_9), so a piece is kept only when a second fit on
        other nodes (the :attr:`check`) agrees with it to :data:`FIT_AGREE_RTOL`; else it is refitted
        with twice the nodes. ``f``
        must be smooth (analytic) inside every piece; it need not be at the breaks.

        Parameters
        ----------
        f : callable
            ``f(t, i)`` gives the values at times ``t`` (s, shape (N,), ascending, inside piece ``i``)
            as an array of shape (N, D).
        breaks : array_like, shape (P + 1,)
            Piece boundaries (s).
        max_nodes : int
            Most nodes per piece (default :data:`MAX_NODES`).

        Raises
        ------
        ValueError
            If ``f`` returns non-finite values or the wrong shape, or a piece needs more than
            ``max_nodes`` nodes (the function is not smooth there).

        Examples
        --------
        >>> fit = PiecewiseChebyshev.fit(lambda t, i: np.sin(t)[:, None], [0.0, np.pi])
        >>> round(fit.integral_of_squared(1), 12)                 # int_0^pi cos^2 = pi / 2
        1.570796326795
        """
        if not callable(f):
            raise ValueError(f"f must be a function f(t, piece) -> values of shape (N, D), got {f!r}")
        b = finite_array(breaks, "breaks", ndim=(1,))
        if len(b) < 2 or np.any(np.diff(b) <= 0):
            raise ValueError(f"breaks must hold at least 2 increasing times, got {b.tolist()[:6]}")
        max_nodes = integer(max_nodes, "max_nodes", minimum=_FIRST_NODES, maximum=MAX_NODES)
        todo = [(float(b[i]), float(b[i + 1]), i, 0, _FIRST_NODES) for i in range(len(b) - 1)]
        done: list[tuple[float, float, int, NDArray[np.float64], NDArray[np.float64]]] = []
        while todo:  # the pieces (a handful), each halved while its series is long, each fitted at once
            a, e, i, depth, first = todo.pop(0)
            raw = cls._fit_piece(f, a, e, i, max_nodes, first)
            c = _chop(raw)
            if len(c) > SPLIT_TERMS and depth < MAX_SPLITS:
                mid = 0.5 * (a + e)
                todo[:0] = [(a, mid, i, depth + 1, _FIRST_NODES), (mid, e, i, depth + 1, _FIRST_NODES)]
                continue
            # the check: other nodes (about 1.5 times as many), so independent rounding; a small tail can be
            # aliasing (T_23 sampled at 16 nodes is -T_9), which other nodes fold elsewhere: then refit
            check = _chop(_coefficients(cls._sample(f, a, e, i, len(c) + len(c) // 2 + 4)))
            if _agree(c, check):
                done.append((a, e, i, c, check))
            elif 2 * len(raw) > max_nodes:
                raise ValueError(
                    f"the function is not resolved on the piece [{a:g}, {e:g}] s with {len(raw)} Chebyshev "
                    f"nodes (fits on two sets of nodes differ by {_difference(c, check):.1e} for a "
                    f"variation of {_levels(c)[0]:.1e}): it is not smooth there, e.g. it passes close to a singularity"
                )
            else:
                todo.insert(0, (a, e, i, depth, 2 * len(raw)))
        breaks_out = np.array([d[0] for d in done] + [done[-1][1]])
        out = cls([d[3] for d in done], breaks_out)
        out.check = cls([d[4] for d in done], breaks_out)
        return out

    @staticmethod
    def _sample(
        f: Callable[[NDArray[np.float64], int], ArrayLike], a: float, b: float, i: int, n: int
    ) -> NDArray[np.float64]:
        t = a + (b - a) * (_nodes(n) + 1) / 2
        y = np.asarray(f(t, i), dtype=float)
        if y.ndim != 2 or len(y) != n:
            raise ValueError(f"f must return an array of shape (N, D) for N times, got shape {y.shape}")
        if not np.all(np.isfinite(y)):
            raise ValueError(f"f returned non-finite values on the piece [{a:g}, {b:g}] s")
        return y

    @classmethod
    def _fit_piece(
        cls,
        f: Callable[[NDArray[np.float64], int], ArrayLike],
        a: float,
        b: float,
        i: int,
        max_nodes: int,
        first: int,
    ) -> NDArray[np.float64]:
        n = first
        while True:
            c = _coefficients(cls._sample(f, a, b, i, n))
            variation, floor = _levels(c)
            tail = float(np.abs(c[-3:]).max())
            if tail <= max(FIT_TOL * variation, floor):
                return c
            if 2 * n > max_nodes:
                raise ValueError(
                    f"the function is not resolved on the piece [{a:g}, {b:g}] s with {n} Chebyshev "
                    f"nodes (last coefficients {tail:.1e} of a variation of {variation:.1e}): it is not "
                    f"smooth there, e.g. it passes close to a singularity"
                )
            n *= 2

    def _piece_of(self, t: ArrayLike) -> tuple[NDArray[np.intp], NDArray[np.float64]]:
        t = np.atleast_1d(finite_array(t, "t", ndim=(0, 1)))
        lo, hi = self.breaks[0], self.breaks[-1]
        outside = (t < lo - TIME_SLACK) | (t > hi + TIME_SLACK)
        if np.any(outside):
            raise ValueError(f"t must lie within [{lo:g}, {hi:g}] s, got {t[outside][0]:g} s")
        i = np.clip(np.searchsorted(self.breaks, t, side="right") - 1, 0, len(self.coefficients) - 1)
        h = np.diff(self.breaks)[i]
        x = np.clip(2 * (t - self.breaks[i]) / h - 1, -1.0, 1.0)
        return i, x

    def __call__(self, t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """Values or ``nu``-th derivatives (per s^nu) at times ``t`` (s), shape (N, D).

        A time on a break belongs to the later piece, except the final time.

        Examples
        --------
        >>> PiecewiseChebyshev([[[0.0], [1.0]]], [0.0, 2.0])([0.5], nu=1).tolist()    # x = t - 1
        [[1.0]]
        """
        nu = integer(nu, "nu", minimum=0)
        i, x = self._piece_of(t)
        out = np.zeros((len(x), self.dimensions))
        for p in np.unique(i):  # a loop over the pieces, each evaluating all of its times at once
            h = self.breaks[p + 1] - self.breaks[p]
            d = cheb.chebder(self.coefficients[p], nu, scl=2.0 / h, axis=0) if nu else self.coefficients[p]
            if len(d):
                out[i == p] = cheb.chebval(x[i == p], d).T
        return out

    def _integral(self, nu: int) -> tuple[float, float]:
        """The integral of the squared ``nu``-th derivative, and its natural scale (for an absolute floor)."""
        total, scale = 0.0, 0.0
        for p, c in enumerate(self.coefficients):
            h = self.breaks[p + 1] - self.breaks[p]
            variation, _ = _levels(c)
            with np.errstate(over="ignore", invalid="ignore"):
                if variation > 0:  # a constant piece adds nothing, however short (0 * inf would be NaN)
                    scale += h * (variation * (2.0 / h) ** nu) ** 2
                d = cheb.chebder(c, nu, scl=2.0 / h, axis=0) if nu else c
                if len(d) == 0 or not np.any(d):
                    continue
                x, w = np.polynomial.legendre.leggauss(len(d) + 1)  # exact for the squared series
                total += h / 2 * float(np.sum(w * np.sum(cheb.chebval(x, d) ** 2, axis=0)))
        if not (math.isfinite(total) and math.isfinite(scale)):
            raise ValueError(f"the integral of the squared derivative nu = {nu} exceeds the floating-point range")
        return total, scale

    def integral_of_squared(self, nu: int) -> float:
        r""":math:`\int \lVert f^{(\nu)}(t) \rVert^2 dt` over the pieces' interiors, summed over dimensions.

        Exact for the series; checked against :attr:`check` to :data:`QUAD_RTOL` relative (or
        :data:`QUAD_RTOL` of its natural scale :math:`\sum_i h_i (S_i (2/h_i)^\nu)^2`, :math:`S_i`
        the size of the variation on piece :math:`i`, when the integral is much smaller than that).

        Raises
        ------
        ValueError
            If the check fit disagrees beyond the tolerance.

        Examples
        --------
        >>> fit = PiecewiseChebyshev.fit(lambda t, i: np.exp(t)[:, None], [0.0, 1.0])
        >>> bool(abs(fit.integral_of_squared(2) / ((np.e**2 - 1) / 2) - 1) < 1e-10)
        True
        """
        nu = integer(nu, "nu", minimum=0)
        value, scale = self._integral(nu)
        if self.check is not None:
            other, _ = self.check._integral(nu)
            if abs(value - other) > QUAD_RTOL * max(abs(value), scale):
                raise ValueError(
                    f"the integral of the squared derivative nu = {nu} did not reach the tolerance "
                    f"{QUAD_RTOL:g}: two fits give {value:.10g} and {other:.10g}"
                )
        return float(value)

    def _max_abs(self, nu: int) -> tuple[NDArray[np.float64], float]:
        best = np.zeros(self.dimensions)
        scale = 0.0
        for p, c in enumerate(self.coefficients):  # pieces x dimensions, each a small series
            h = self.breaks[p + 1] - self.breaks[p]
            variation = _levels(c)[0]
            if variation > 0:  # a constant piece adds nothing, however short (0 * inf would be NaN)
                scale = max(scale, variation * (2.0 / h) ** nu)
            d = cheb.chebder(c, nu, scl=2.0 / h, axis=0) if nu else c
            if len(d) == 0:
                continue
            for k in range(self.dimensions):
                crit = cheb.chebroots(cheb.chebder(d[:, k])) if len(d) > 2 else np.array([])
                re, im = np.real(crit), np.imag(crit)
                x = np.concatenate([[-1.0, 1.0], re[(np.abs(im) <= ROOT_IMAG_TOL) & (np.abs(re) < 1)]])
                best[k] = max(best[k], float(np.max(np.abs(cheb.chebval(x, d[:, k])))))
        return best, scale

    def max_abs(self, nu: int = 1) -> NDArray[np.float64]:
        """The largest absolute ``nu``-th derivative over all pieces, per dimension, shape (D,).

        At the ends of the pieces or at the real roots of the next derivative of each series;
        checked against :attr:`check` to :data:`QUAD_RTOL` of the largest.

        Examples
        --------
        >>> fit = PiecewiseChebyshev.fit(lambda t, i: np.sin(t)[:, None], [0.0, 3.0])
        >>> round(float(fit.max_abs(0)[0]), 12)                    # sin peaks at pi / 2
        1.0
        """
        nu = integer(nu, "nu", minimum=0)
        value, scale = self._max_abs(nu)
        if self.check is not None:
            other, _ = self.check._max_abs(nu)
            if np.max(np.abs(value - other)) > QUAD_RTOL * max(float(np.max(value)), scale):
                raise ValueError(
                    f"the largest derivative nu = {nu} did not reach the tolerance {QUAD_RTOL:g}: "
                    f"two fits give {value.max():.10g} and {other.max():.10g}"
                )
        return value

    def integral_of_norm(self, nu: int = 1) -> float:
        r""":math:`\int \lVert f^{(\nu)}(t) \rVert dt` (the arc length for ``nu = 1``), to :data:`NORM_RTOL`.

        Adaptive Gauss-Kronrod quadrature (:func:`scipy.integrate.quad`) of the norm of the
        differentiated series on each piece: the norm is smooth except where the derivative vanishes
        (at a keyframe of a rest-to-rest motion, or where a one-dimensional curve turns), and the
        adaptive subdivision isolates those points. The error estimate is checked.

        Examples
        --------
        >>> circle = PiecewiseChebyshev.fit(lambda t, i: np.column_stack([np.cos(t), np.sin(t)]), [0.0, np.pi])
        >>> bool(abs(circle.integral_of_norm(1) - np.pi) < 1e-9)
        True
        """
        from scipy.integrate import quad

        nu = integer(nu, "nu", minimum=0)
        total = 0.0
        for p, c in enumerate(self.coefficients):
            h = self.breaks[p + 1] - self.breaks[p]
            d = cheb.chebder(c, nu, scl=2.0 / h, axis=0) if nu else c
            if len(d) == 0:
                continue
            value, error = quad(
                lambda x, d=d: float(np.linalg.norm(cheb.chebval(x, d))),
                -1.0,
                1.0,
                epsabs=0.0,
                epsrel=NORM_RTOL,
                limit=QUAD_LIMIT,
            )
            if not error <= 10 * NORM_RTOL * abs(value):  # pragma: no cover - the norm of a polynomial is tame
                raise ValueError(
                    f"the integral of the norm did not reach the tolerance {NORM_RTOL:g} on "
                    f"[{self.breaks[p]:g}, {self.breaks[p + 1]:g}] s"
                )
            total += h / 2 * value
        return float(total)

    def __repr__(self) -> str:
        terms = [len(c) for c in self.coefficients]
        return (
            f"PiecewiseChebyshev({len(terms)} pieces of {min(terms)}..{max(terms)} terms, "
            f"{self.dimensions} dimension(s), t in [{self.breaks[0]:g}, {self.breaks[-1]:g}] s)"
        )
