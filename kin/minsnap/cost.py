"""Minimum snap: the cost, exactly: the Hermite basis, its cost factor and the snap matrix (Eq. 51, Eq. 55)."""

from __future__ import annotations

from fractions import Fraction
from functools import cache
from math import comb, factorial
from typing import TYPE_CHECKING, Any, NamedTuple, overload

import numpy as np
from numpy.typing import NDArray

from .._check import finite_scalar, integer
from ..ppoly import falling_factorial
from .options import FLOAT_EXPONENT_LIMIT, MAX_ORDER, Derivative, _derivative_order, _short

if TYPE_CHECKING:  # pragma: no cover
    import sympy


# ----------------------------------------------------------------------------- exact tables
def _ff(j: int, r: int) -> int:
    """Falling factorial j (j-1) ... (j-r+1), 0 for j < r (exact integers for the rational tables)."""
    return factorial(j) // factorial(j - r) if j >= r else 0


def _inverse(A: list[list[Fraction]]) -> list[list[Fraction]]:
    """Exact inverse by Gauss-Jordan (a handful of rows, once per derivative order)."""
    n = len(A)
    rows = [row[:] + [Fraction(int(i == j)) for j in range(n)] for i, row in enumerate(A)]
    for c in range(n):
        p = next(i for i in range(c, n) if rows[i][c] != 0)
        rows[c], rows[p] = rows[p], rows[c]
        rows[c] = [x / rows[c][c] for x in rows[c]]
        for i in range(n):
            if i != c and rows[i][c] != 0:
                f = rows[i][c]
                rows[i] = [x - f * y for x, y in zip(rows[i], rows[c], strict=True)]
    return [row[n:] for row in rows]


def _inner(a: list[Fraction], b: list[Fraction], r: int) -> Fraction:
    """Exact int_0^1 f^(r) g^(r) ds for polynomials with ascending coefficients a and b."""
    m = len(a)
    return sum(
        (
            a[i] * b[j] * _ff(i, r) * _ff(j, r) / (i + j - 2 * r + 1)
            for i in range(r, m)
            for j in range(r, m)
            if a[i] and b[j]
        ),
        Fraction(0),
    )


def _ldl(A: list[list[Fraction]]) -> tuple[list[list[Fraction]], list[Fraction]]:
    """Exact LDL^T of a symmetric positive definite rational matrix."""
    n = len(A)
    L = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    d = [Fraction(0)] * n
    for j in range(n):
        d[j] = A[j][j] - sum((L[j][k] ** 2 * d[k] for k in range(j)), Fraction(0))
        for i in range(j + 1, n):
            L[i][j] = (A[i][j] - sum((L[i][k] * L[j][k] * d[k] for k in range(j)), Fraction(0))) / d[j]
    return L, d


def _shift(columns: list[list[Fraction]]) -> list[list[Fraction]]:
    """Taylor coefficients about s = 1 (powers of s - 1) of polynomials given about s = 0 (columns)."""
    top = len(columns)
    return [
        [sum((comb(l, j) * columns[l][a] for l in range(j, top)), Fraction(0)) for a in range(len(columns[0]))]
        for j in range(top)
    ]


def _floats(rows: list[list[Fraction]]) -> NDArray[np.float64]:
    return np.array([[float(x) for x in row] for row in rows], dtype=float).reshape(len(rows), -1)


class _Tables(NamedTuple):
    """Fixed matrices of the Hermite form for derivative r and order n (floats of exact rationals).

    Hermite data ``u = [p(0), p'(0), .., p^(r-1)(0), p(1), p'(1), .., p^(r-1)(1)]`` in normalised time.
    """

    B0: NDArray[np.float64]  # (n' + 1, 2r): u -> Taylor coefficients about s = 0 (n' = max(n, 2r - 1))
    B1: NDArray[np.float64]  # (n' + 1, 2r): u -> Taylor coefficients about s = 1, powers of (s - 1)
    F: NDArray[np.float64]  # (r, 2r): cost factor, int_0^1 (p^(r))^2 ds = |F u|^2
    H: NDArray[np.float64]  # (2r, 2r): the cost's matrix F^T F
    Bb0: NDArray[np.float64]  # (n' + 1, nb): bubbles' Taylor coefficients about s = 0 (orthonormal in the cost)
    Bb1: NDArray[np.float64]  # (n' + 1, nb): about s = 1


@cache
def _tables(r: int, n: int) -> _Tables:
    """The Hermite basis of degree 2r - 1 on [0, 1], its cost factor, and the bubbles up to degree n."""
    m = 2 * r
    top = max(n, m - 1) + 1
    V = [[Fraction(_ff(j, i)) if j == i else Fraction(0) for j in range(m)] for i in range(r)]
    V += [[Fraction(_ff(j, i)) for j in range(m)] for i in range(r)]
    B0 = _inverse(V) + [[Fraction(0)] * m for _ in range(top - m)]  # monomial coefficients of the Hermite basis
    columns = [[B0[i][a] for i in range(top)] for a in range(m)]
    H = [[_inner(a, b, r) for b in columns] for a in columns]
    hi = [[Fraction(_ff(i, r) * _ff(j, r), i + j - 2 * r + 1) for j in range(r, m)] for i in range(r, m)]
    L, d = _ldl(hi)  # exact hi = L diag(d) L^T
    LB = [[sum((L[k][i] * B0[k + r][a] for k in range(r)), Fraction(0)) for a in range(m)] for i in range(r)]
    F = np.sqrt(_floats([d]))[0][:, None] * _floats(LB)  # one rounding per entry, then the sqrt
    basis: list[list[Fraction]] = []
    for j in range(top - m):  # bubbles s^r (1 - s)^r s^j, Gram-Schmidt in the cost's inner product (exact)
        v = [Fraction(0)] * top
        for a in range(r + 1):
            v[r + a + j] += (-1) ** a * comb(r, a)
        for b in basis:
            v = [x - _inner(v, b, r) / _inner(b, b, r) * y for x, y in zip(v, b, strict=True)]
        basis.append(v)
    norms = np.sqrt([float(_inner(b, b, r)) for b in basis])
    bubbles = [[b[i] for b in basis] for i in range(top)]
    Bb0 = _floats(bubbles) / norms if basis else np.zeros((top, 0))
    Bb1 = _floats(_shift(bubbles)) / norms if basis else np.zeros((top, 0))
    return _Tables(_floats(B0), _floats(_shift(B0)), F, _floats(H), Bb0, Bb1)


# ----------------------------------------------------------------------------- the cost as a quadratic form
@overload
def snap_matrix(
    order: int, T: float | np.floating | np.integer = 1.0, *, derivative: Derivative = 4
) -> NDArray[np.float64]: ...


@overload
def snap_matrix(order: int, T: sympy.Expr, *, derivative: Derivative = 4) -> sympy.Matrix: ...


def snap_matrix(order: int, T: Any = 1.0, *, derivative: Derivative = 4) -> Any:
    r"""Matrix ``Q`` with :math:`\int_0^T (p^{(r)})^2 dt = a^T Q a` for ``p = sum_j a_j t^j`` (Eq. 51).

    The report's example: the quintic of Eq. 51, its derivatives (Eq. 52, Eq. 53, Eq. 54) and its snap
    (Eq. 55) squared and integrated.

    ``Q[i, j] = i!/(i-r)! j!/(j-r)! T^(i+j-2r+1) / (i+j-2r+1)`` for ``i, j >= r``, zero elsewhere. This
    is the per-segment block of Eq. 50's ``Q``; the Hessian of the cost is ``2 Q``.

    Parameters
    ----------
    order : int
        Polynomial order ``n`` (``0 <= n <=`` :data:`MAX_ORDER`); ``Q`` is ``(n + 1, n + 1)``.
    T : float or sympy expression
        Segment duration (s), positive. A sympy expression gives an exact sympy matrix.
    derivative : {2, 3, 4, 5} or its name
        ``r``: 4 (snap) by default, 3 jerk, 5 crackle, 2 acceleration.

    Returns
    -------
    ndarray, shape (n + 1, n + 1), or sympy.Matrix for a symbolic ``T``
        Coefficients ascending (``a_0`` first), unlike the report's highest-first order.

    Examples
    --------
    >>> snap_matrix(5)[4:, 4:].tolist()        # the report's 576 and 4800; its cross term 720 should be 1440
    [[576.0, 1440.0], [1440.0, 4800.0]]
    >>> import sympy
    >>> snap_matrix(5, sympy.Symbol("T"))[5, 5]
    4800*T**3
    """
    n = integer(order, "order", minimum=0, maximum=MAX_ORDER)
    r = _derivative_order(derivative)
    if type(T).__module__.split(".")[0] == "sympy":
        import sympy

        if not isinstance(T, sympy.Expr):
            raise ValueError(f"T must be a positive number or a sympy expression, got {_short(T)}")
        return sympy.Matrix(
            n + 1,
            n + 1,
            lambda i, j: (
                sympy.Integer(_ff(i, r) * _ff(j, r)) * T ** (i + j - 2 * r + 1) / (i + j - 2 * r + 1)
                if i >= r and j >= r
                else sympy.Integer(0)
            ),
        )
    duration = finite_scalar(T, "T", unit="s")
    if duration <= 0:
        raise ValueError(f"T must be positive, got {duration:g} s")
    top = max(2 * n + 1 - 2 * r, 1)
    if top * abs(np.log10(duration)) > FLOAT_EXPONENT_LIMIT:
        raise ValueError(
            f"T = {duration:g} s is outside the floating-point range of snap_matrix for order {n}: "
            f"its entries grow as T^{top}; express time in other units"
        )
    i = np.arange(n + 1)
    power = i[:, None] + i[None, :] - 2 * r + 1
    f = falling_factorial(i, r)  # Eq. 55's factors i (i-1) (i-2) (i-3) for r = 4
    return np.where(power > 0, np.outer(f, f) * duration ** np.maximum(power, 0) / np.maximum(power, 1), 0.0)
