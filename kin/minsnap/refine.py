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
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def two_product(a: _Array, b: _Array) -> _Pair:
    """``a b`` as the rounded product and its exact error (Dekker, no fused multiply-add), elementwise.

    Exact while neither the product's error underflows nor a split overflows (``|a|, |b| < 1e290``,
    ``|a b| > 1e-290``): the scaled systems' entries and unknowns are within a few dozen decades of 1.
    """
    p = a * b
    t = SPLITTER * a
    ah = t - (t - a)
    t = SPLITTER * b
    bh = t - (t - b)
    al, bl = a - ah, b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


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


def sparse_residual(K: _Sparse, y: _Array, b: _Array) -> _Array | None:
    """``b - K y`` for a sparse matrix, computed as if in twice the precision, then rounded (None on overflow).

    Every row's products are summed by Dot2, all rows at once: one pass per position within a row (as
    many passes as the longest row has entries). Rows of similar lengths (the KKT systems' are) are laid
    out padded, one contiguous vector per position; very unequal ones are gathered position by position.
    """
    K = K.tocsr()
    counts = np.diff(K.indptr)
    width, n = int(counts.max(initial=0)), len(b)
    with np.errstate(over="ignore", invalid="ignore"):
        p, e = two_product(-K.data, y[K.indices])
        if width * n <= 4 * K.nnz + n:  # padded: zeros add nothing, exactly
            row = np.repeat(np.arange(n), counts)
            at = (np.arange(K.nnz) - K.indptr[row], row)
            P, E = np.zeros((width, n)), np.zeros((width, n))
            P[at], E[at] = p, e
            s, c = b.astype(float, copy=True), E.sum(axis=0)
            for i in range(width):
                s, f = two_sum(s, P[i])
                c += f
        else:
            s, c = b.astype(float, copy=True), np.zeros(n)
            for i in range(width):
                rows = np.flatnonzero(counts > i)
                at = K.indptr[rows] + i
                s[rows], f = two_sum(s[rows], p[at])
                c[rows] += e[at] + f
        res = s + c
    return res if np.isfinite(res).all() else None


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
