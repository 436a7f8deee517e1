"""Minimum snap: iterative refinement with residuals in twice the precision, shared by both solvers.

A componentwise backward error at rounding level still leaves a forward error of about eps times the
system's condition (the crackle's derivatives 6.6e-9 of their natural scale at a duration spread of 1e5).
Residuals computed as if in twice the precision (error-free products and sums, Dot2 of Ogita, Rump and
Oishi) let refinement converge to the stored system's solution rounded instead: each correction is
taken while it is at most half the one before, until it is at rounding level.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import NDArray

from .options import _EPS, _TINY, _Sparse

_Array = NDArray[np.float64]
_Pair = tuple[_Array, _Array]

SPLITTER = 2.0**27 + 1.0  # Dekker's split of a double into two halves of 26 bits

#: Refinement in twice the precision: steps until a correction is at rounding level, at most this many.
MAX_EXTENDED_STEPS = 4

#: A correction at rounding level: every ``|dx_i| <= EXTENDED_TARGET (|x_i| + max |x|)`` (a few units of eps);
#: one that is not half the one before ends the refinement without being taken.
EXTENDED_TARGET = 8 * _EPS


def two_sum(a: _Array, b: _Array) -> _Pair:
    """``a + b`` as the rounded sum and its exact error (Knuth), elementwise.

    >>> s, e = two_sum(np.array([1.0]), np.array([1e-17]))
    >>> float(s[0]), float(e[0])
    (1.0, 1e-17)
    """
    shape = np.broadcast_shapes(np.shape(a), np.shape(b))
    s, e = np.empty(shape), np.empty(shape)
    _two_sum_into(a, b, s, e, np.empty((2, *shape)))
    return s, e


def two_product(a: _Array, b: _Array) -> _Pair:
    """``a b`` as the rounded product and its exact error (Dekker, no fused multiply-add), elementwise.

    Exact while neither the product's error underflows nor a split overflows (``|a|, |b| < 1e290``,
    ``|a b| > 1e-290``): the scaled systems' entries and unknowns are within a few dozen decades of 1.
    """
    shape = np.broadcast_shapes(np.shape(a), np.shape(b))
    p, e = np.empty(shape), np.empty(shape)
    _two_product_into(a, b, p, e, np.empty((5, *shape)))
    return p, e


def dot2(start: _Array, terms: Sequence[tuple[_Array, _Array]]) -> _Pair:
    """``start + sum a b`` over (a, b) pairs as a sum and its correction, as if in twice the precision (Dot2)."""
    s, c = start, np.zeros_like(start)
    for a, b in terms:
        p, e = two_product(a, b)
        s, f = two_sum(s, p)
        c += e + f
    return s, c


def backward_error(parts: Sequence[tuple[_Array, _Array]]) -> float:
    """Componentwise backward error ``max_i |r_i| / (|A| |z| + |b|)_i`` over (residual, scale) parts.

    The denominators are floored at rounding level of the largest one, so that a row whose every
    term is negligible beside the rest of the system does not count.
    """
    floor = _EPS * max(float(scale.max()) for _, scale in parts) + _TINY
    return max(float(np.max(np.abs(res) / (scale + floor))) for res, scale in parts)


#: Rows per block of :func:`sparse_residual`; its arithmetic is done in place in scratch of a block's size,
#: since fresh temporaries of a whole system's size cost more in page faults than the arithmetic itself.
ROW_BLOCK = 2048


def _two_product_into(a: _Array, b: _Array, p: _Array, e: _Array, w: _Array) -> None:
    """:func:`two_product` into ``p`` and ``e`` (arrays of the broadcast shape), with scratch ``w`` (5, *shape).

    ``p = a b``; ``a`` and ``b`` split into 26-bit halves ``ah + al``, ``bh + bl`` (Dekker); then
    ``e = (((ah bh - p) + ah bl) + al bh) + al bl``, the product's exact error.
    """
    ah, bh, al, bl, t = w
    np.multiply(a, b, out=p)
    np.multiply(SPLITTER, a, out=t)
    np.subtract(t, a, out=ah)
    np.subtract(t, ah, out=ah)
    np.multiply(SPLITTER, b, out=t)
    np.subtract(t, b, out=bh)
    np.subtract(t, bh, out=bh)
    np.subtract(a, ah, out=al)
    np.subtract(b, bh, out=bl)
    np.multiply(ah, bh, out=e)
    e -= p
    for x, y in ((ah, bl), (al, bh), (al, bl)):
        np.multiply(x, y, out=t)
        e += t


def _two_sum_into(a: _Array, b: _Array, s: _Array, e: _Array, w: _Array) -> None:
    """:func:`two_sum` into ``s`` and ``e`` (neither may be ``a`` or ``b``), with scratch ``w`` (2, *shape).

    ``s = a + b``, ``bb = s - a``, ``e = (a - (s - bb)) + (b - bb)``, the sum's exact error (Knuth).
    """
    bb, t = w
    np.add(a, b, out=s)
    np.subtract(s, a, out=bb)
    np.subtract(s, bb, out=t)
    np.subtract(a, t, out=e)
    np.subtract(b, bb, out=t)
    e += t


def sparse_residual(K: _Sparse, y: _Array, b: _Array) -> _Array | None:
    """``b - K y`` for a sparse matrix, computed as if in twice the precision, then rounded (None on overflow).

    Every row's products are summed by Dot2, a block of rows at once: one pass per position within a row
    (as many passes as the block's longest row has entries). Rows of similar lengths (the KKT systems' are)
    are laid out padded, one contiguous vector per position; very unequal ones are gathered position by
    position.
    """
    K = K.tocsr()
    res = np.empty(len(b))
    with np.errstate(over="ignore", invalid="ignore"):
        for r0 in range(0, len(b), ROW_BLOCK):
            r1 = min(r0 + ROW_BLOCK, len(b))
            start, stop = int(K.indptr[r0]), int(K.indptr[r1])
            res[r0:r1] = _block_residual(
                K.data[start:stop], y[K.indices[start:stop]], K.indptr[r0 : r1 + 1] - start, b[r0:r1]
            )
    return res if np.isfinite(res).all() else None


def _block_residual(data: _Array, values: _Array, indptr: NDArray[np.intp], b: _Array) -> _Array:
    """``b - sum data values`` by rows (CSR ``indptr``) in twice the precision, rounded: one block of rows."""
    counts = np.diff(indptr)
    width, n = int(counts.max(initial=0)), len(b)
    s = b.astype(float, copy=True)
    if width * n > 4 * len(data) + n:  # very unequal rows: gathered position by position
        p, e = two_product(-data, values)
        c = np.zeros(n)
        for i in range(width):
            rows = np.flatnonzero(counts > i)
            at = indptr[rows] + i
            s[rows], f = two_sum(s[rows], p[at])
            c[rows] += e[at] + f
        return s + c
    # padded, row by row (zeros add nothing, exactly): entry j of row i at i * width + j
    at = np.arange(len(data)) + np.repeat(np.arange(n) * width - indptr[:-1], counts)
    A, X = np.zeros(width * n), np.zeros(width * n)
    A[at], X[at] = data, values
    np.negative(A, out=A)
    P, E = np.empty((n, width)).T, np.empty((n, width)).T  # (width, n) views: position i of every row is P[i]
    _two_product_into(A, X, P.T.reshape(-1), E.T.reshape(-1), np.empty((5, width * n)))
    c, other, f, w = E.sum(axis=0), np.empty(n), np.empty(n), np.empty((2, n))
    for i in range(width):
        _two_sum_into(s, P[i], other, f, w)
        c += f
        s, other = other, s
    return s + c


def refine_extended(
    residuals: Callable[..., tuple[_Array, ...] | None],
    correction: Callable[..., tuple[_Array, ...]],
    parts: tuple[_Array, ...],
    max_steps: int = MAX_EXTENDED_STEPS,
) -> tuple[tuple[_Array, ...], int]:
    """Refine ``parts`` with residuals in twice the precision until a correction is at rounding level.

    ``residuals(*parts)`` gives the residuals in twice the precision (None: no better answer than the one
    at hand), ``correction(*res)`` the solve of the factored system; the size of a correction is measured
    on ``parts[0]`` (the answer; the rest are multipliers); at most ``max_steps`` steps. Returns (parts, steps taken).
    """
    steps, previous = 0, np.inf
    for steps in range(1, max_steps + 1):
        res = residuals(*parts)
        if res is None:
            return parts, steps - 1
        delta = correction(*res)
        x = np.abs(parts[0])
        size = float(np.max(np.abs(delta[0]) / (x + x.max(initial=0.0) + _TINY), initial=0.0))
        if size > 0.5 * previous:  # the corrections do not shrink: keep the answer at hand
            return parts, steps - 1
        parts, previous = tuple(a + d for a, d in zip(parts, delta)), size
        if size <= EXTENDED_TARGET:
            break
    return parts, steps
