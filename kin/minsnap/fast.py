"""Minimum snap: the linear-time solver, the least squares of the derivatives at the waypoints.

The cost of segment ``k`` in scaled units is ``|A_k [x_k; x_{k+1}] - b_k|^2`` (Eq. 50 in the Hermite form),
with ``A_k = F diag(c_k)``: one fixed cost factor ``F`` (r, 2q) of the Hermite basis and a positive column
scale per segment. The optimum solves the augmented system

    lambda_k = A_k [x_k; x_{k+1}] - b_k,     sum_k A_k^T lambda_k = 0 (into each knot),

whose knot unknowns alone satisfy the normal equations ``H x = A^T b``: ``H`` is symmetric positive definite
and block tridiagonal (q x q blocks, half-bandwidth 2q - 1), so a banded Cholesky factor needs no pivoting.
Squaring the condition number is repaired by refining the *augmented* system with that factor (the corrected
semi-normal equations): the componentwise backward error is measured on the augmented rows and a step is
taken only while it asks for one. Where the durations make ``H`` too ill-conditioned for that (a short
segment between much longer ones: cond(H) grows about as the spread^3 for the snap, 5e13 at 1e4), the
steps stall and the augmented system's banded LU with partial pivoting (half-bandwidth 2r - 2) takes over.
There a backward error at rounding level still leaves a forward error of about eps times the system's
condition (6.6e-9 of the natural scale in the crackle's derivatives at a spread of 1e5), so the LU's answer is
refined again with residuals computed as if in twice the precision (error-free products and sums, Dot2),
until a correction is at rounding level: the answer is then the system's solution to about its rounding.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .cost import _tables
from .options import (
    _GBTRF,
    _GBTRS,
    _NAMES,
    _PBTRF,
    _PBTRS,
    ACCURACY,
    BACKWARD_ERROR_TOL,
    MAX_REFINEMENT_STEPS,
    REFINEMENT_TARGET,
)
from .problem import _hermite, _Inputs, _scale, _Scaled, _taylor
from .refine import MAX_EXTENDED_STEPS, backward_error, dot2, refine_extended, two_sum
from .result import MinSnapTrajectory
from .verify import _verified


# ----------------------------------------------------------------------------- fast: the least squares by segment
class _Blocks(NamedTuple):
    """The least squares by segment, dimension-major (``x[d, j, i]``: derivative ``i + 1`` at knot ``j``).

    Rows ``lambda_k = F (c_k * [x_k; x_{k+1}]) - b_k``; ``x = value`` where given (only at the end
    knots; ``c`` is 0 there). With ``d`` first, a knot vector is a Fortran-ordered right-hand side
    for LAPACK as it stands, and every product with ``F`` is one matrix product over all segments.
    """

    F: NDArray[np.float64]  # (r, 2q) the cost factor's columns of the knot derivatives
    c: NDArray[np.float64]  # (M, 2q) column scales of both knots of each segment, >= 0
    b: NDArray[np.float64]  # (D, M, r)
    fixed: NDArray[np.bool_]  # (M + 1, q)
    value: NDArray[np.float64]  # (D, M + 1, q)


def _blocks(S: _Scaled) -> _Blocks:
    """Scaled blocks of the least squares; given end derivatives moved to the right-hand side."""
    r = S.inp.r
    q = r - 1
    tab = _tables(r, S.inp.n).F
    F = np.concatenate([tab[:, 1:r], tab[:, r + 1 :]], axis=1)
    # segment k's rows carry alpha_k, its knots' columns beta_j and the knot-to-segment time units
    c = np.concatenate([S.left * S.beta[:-1, None], S.right * S.beta[1:, None]], axis=1) * S.alpha[:, None]
    value = np.ascontiguousarray(np.moveaxis(S.fixed_x, 2, 0))
    b = -(S.alpha[:, None] * tab[:, r])[None] * S.dP.T[:, :, None]
    b[:, 0] -= (c[0, :q] * value[:, 0]) @ F[:, :q].T  # only the end knots have given values
    b[:, -1] -= (c[-1, q:] * value[:, -1]) @ F[:, q:].T
    c[0, :q] *= ~S.fixed[0]
    c[-1, q:] *= ~S.fixed[-1]
    return _Blocks(F, c, b, S.fixed, value)


def _rows(
    F: NDArray[np.float64], c: NDArray[np.float64], x: NDArray[np.float64], work: NDArray[np.float64]
) -> NDArray[np.float64]:
    """``F (c_k * [x_k; x_{k+1}])`` for every segment: (D, M + 1, q) -> (D, M, r), one matrix product.

    ``work`` (D, M, 2q) is scratch: at 1e4 segments fresh temporaries of this size cost more in page
    faults than the products themselves.
    """
    q = c.shape[1] // 2
    work[:, :, :q] = x[:, :-1]
    work[:, :, q:] = x[:, 1:]
    work *= c
    return (work.reshape(-1, 2 * q) @ F.T).reshape(len(x), len(c), len(F))


def _into_knots(
    F: NDArray[np.float64], c: NDArray[np.float64], lam: NDArray[np.float64], work: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The transpose of :func:`_rows`: ``sum_k A_k^T lambda_k`` gathered at each knot, (D, M, r) -> (D, M + 1, q)."""
    D, M, _ = lam.shape
    q = c.shape[1] // 2
    np.matmul(lam.reshape(-1, len(F)), F, out=work.reshape(-1, 2 * q))
    work *= c
    out = np.empty((D, M + 1, q))
    out[:, :-1] = work[:, :, :q]
    out[:, -1] = 0.0
    out[:, 1:] += work[:, :, q:]
    return out


def _normal_band(B: _Blocks) -> NDArray[np.float64]:
    """Lower band storage (``H[i, j]`` at ``ab[i - j, j]``) of ``H = sum_k A_k^T A_k``, unknowns knot by knot.

    Segment k's block is ``G * (c_k c_k^T)`` with ``G = F^T F``; each band entry is a product of two
    columns of ``c`` for all segments at once. Given derivatives get a 1 on the diagonal.
    """
    M, q2 = B.c.shape
    q = q2 // 2
    G, c = B.F.T @ B.F, np.ascontiguousarray(B.c.T)
    band = np.zeros((M + 1, q, 2 * q))  # [knot, column, offset]
    for i in range(q):
        for j in range(i, q):  # the diagonal blocks, lower triangle: row j, column i of both knots
            band[:-1, i, j - i] = G[j, i] * c[j] * c[i]
            band[1:, i, j - i] += G[q + j, q + i] * c[q + j] * c[q + i]
        for j in range(q):  # the block below: row x_{k+1, j}, column x_{k, i}
            band[:-1, i, q + j - i] = G[q + j, i] * c[q + j] * c[i]
    band[:, :, 0] += B.fixed  # x = value where given
    return band.reshape(-1, 2 * q).T


def _augmented_band(B: _Blocks, kl: int) -> NDArray[np.float64]:
    """LAPACK band storage (Fortran order, ``A[i, j]`` at ``ab[2 kl + i - j, j]``) of the augmented system.

    Unknowns block by block, ``x_k`` (q) then ``lambda_k`` (r), ``x_M`` last. The matrix is periodic
    with period ``p = 2r - 1``, so it is filled as ``G[k, j, row] = ab[row, k p + j]``, one assignment
    per kind of entry for all segments at once.
    """
    M, q2 = B.c.shape
    r, q = len(B.F), q2 // 2
    AL = B.F[None, :, :q] * B.c[:, None, :q]  # (M, r, q)
    AR = B.F[None, :, q:] * B.c[:, None, q:]
    p = q + r
    G = np.zeros((M + 1, p, 3 * kl + 1))
    a, i = (g.ravel() for g in np.meshgrid(np.arange(r), np.arange(q), indexing="ij"))
    G[:M, i, 2 * kl + q + a - i] = AL[:, a, i]  # row lambda_k,a, column x_k,i
    G[:M, q + a, 2 * kl - q - a + i] = AL[:, a, i]  # row x_k,i, column lambda_k,a
    G[1:, i, 2 * kl + q + a - p - i] = AR[:, a, i]  # row lambda_k,a, column x_k+1,i
    G[:M, q + a, 2 * kl - q - a + p + i] = AR[:, a, i]  # row x_k+1,i, column lambda_k,a
    G[:M, q + np.arange(r), 2 * kl] = -1.0
    G[:, :q, 2 * kl] = B.fixed  # x = value where given
    return G.reshape(-1, 3 * kl + 1).T[:, : M * p + q]


#: The normal equations give way to the pivoted LU when a refinement step shrinks the backward error by less than
#: this: their factor is then too inaccurate (its error ~ eps cond(H)) for a few steps to reach REFINEMENT_TARGET.
_SLOW_REFINEMENT = 1e-3

_Pair = tuple[NDArray[np.float64], NDArray[np.float64]]
_Correction = Callable[[NDArray[np.float64], NDArray[np.float64]], _Pair]


def _normal_solver(B: _Blocks, work: NDArray[np.float64]) -> _Correction | None:
    """The augmented system solved through the banded Cholesky factor of ``H`` (None if it is not positive definite).

    For residuals (r_x, r_lambda): ``H dx = r_x + A^T r_lambda`` on the free knots, ``dx = r_x`` on the
    given ones, then ``dlambda = A dx - r_lambda``.
    """
    chol, info = _PBTRF(_normal_band(B), lower=1, overwrite_ab=1)
    if info != 0:
        return None
    D = len(B.value)

    def correction(res_knots: NDArray[np.float64], res_rows: NDArray[np.float64]) -> _Pair:
        rhs = _into_knots(B.F, B.c, res_rows, work)
        rhs[:, B.fixed] = 0.0
        rhs += res_knots
        z, _ = _PBTRS(chol, rhs.reshape(D, -1).T, lower=1, overwrite_b=1)  # (N, D) Fortran-ordered: no copy
        dx = z.T.reshape(rhs.shape)
        dlam = _rows(B.F, B.c, dx, work)
        dlam -= res_rows
        return dx, dlam

    return correction


def _augmented_solver(B: _Blocks) -> _Correction:
    """The augmented system solved through a banded LU with partial pivoting (half-bandwidth 2r - 2)."""
    D, M1, q = B.value.shape
    r = len(B.F)
    kl = 2 * r - 2
    lu, piv, info = _GBTRF(_augmented_band(B, kl), kl, kl, overwrite_ab=1)
    if info != 0:
        raise ValueError(
            "the optimality system is singular: the waypoints and end conditions do not determine the trajectory"
        )

    def correction(res_knots: NDArray[np.float64], res_rows: NDArray[np.float64]) -> _Pair:
        blocks = np.concatenate([res_knots[:, :-1], res_rows], axis=2).reshape(D, -1)
        z, _ = _GBTRS(lu, kl, kl, np.concatenate([blocks, res_knots[:, -1]], axis=1).T, piv)
        blocks = z.T[:, :-q].reshape(D, M1 - 1, q + r)
        dx = np.concatenate([blocks[:, :, :q], z.T[:, None, -q:]], axis=1)
        return dx, np.ascontiguousarray(blocks[:, :, q:])

    return correction


def _residuals(
    B: _Blocks, x: NDArray[np.float64], lam: NDArray[np.float64], work: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
    """Residuals of the augmented system (rows, knots) and its componentwise backward error."""
    absF, given = np.abs(B.F), B.fixed
    res_rows = _rows(B.F, B.c, x, work)
    res_rows -= lam
    np.subtract(B.b, res_rows, out=res_rows)
    abs_lam = np.abs(lam)
    scale_rows = _rows(absF, B.c, np.abs(x), work)
    scale_rows += abs_lam
    scale_rows += np.abs(B.b)
    res_knots = _into_knots(B.F, B.c, lam, work)
    np.negative(res_knots, out=res_knots)
    scale_knots = _into_knots(absF, B.c, abs_lam, work)
    ends = [0, -1]  # only the end knots have given values: rows x = value
    value, xe = B.value[:, ends], x[:, ends]
    res_knots[:, ends] = np.where(given[ends], value - xe, res_knots[:, ends])
    scale_knots[:, ends] = np.where(given[ends], np.abs(xe) + np.abs(value), scale_knots[:, ends])
    return res_knots, res_rows, backward_error([(res_rows, scale_rows), (res_knots, scale_knots)])


# ----------------------------------------------------------------------------- residuals in twice the precision
#: Segments per block of the residuals in twice the precision: their temporaries (about 20 arrays of
#: D x r x block doubles) stay within a few MB at any number of segments.
_EXTENDED_BLOCK = 4096


def _extended_residuals(
    B: _Blocks, x: NDArray[np.float64], lam: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]] | None:
    """The augmented system's residuals (knots, rows), each computed as if in twice the precision, then rounded.

    The system is the LU's own (entries ``F c`` rounded as in :func:`_augmented_band`), so that refining with
    these residuals converges to its solution rounded, not to the working-precision limit ``eps cond``. None if
    a product overflows (no better answer than the one at hand).
    """
    D, M1, q = x.shape
    r = len(B.F)
    rows = np.empty_like(lam)
    left, right = np.empty((2, D, M1 - 1, q)), np.empty((2, D, M1 - 1, q))  # (sum, correction) per segment
    with np.errstate(over="ignore", invalid="ignore"):
        for k0 in range(0, M1 - 1, _EXTENDED_BLOCK):  # blocks of segments, not one segment at a time
            k = slice(k0, min(k0 + _EXTENDED_BLOCK, M1 - 1))
            A = B.F[None] * B.c[k, None]  # (m, r, 2q)
            X = np.concatenate([x[:, :-1][:, k], x[:, 1:][:, k]], axis=2)  # (D, m, 2q)
            s, c = two_sum(B.b[:, k], lam[:, k])  # rows: b + lambda - A [x_k; x_k+1]
            s, c2 = dot2(s, [(-A[None, :, :, i], X[:, :, None, i]) for i in range(2 * q)])
            rows[:, k] = s + (c + c2)
            zero = np.zeros((D, len(A), q))  # knots: -(A_k^T lambda_k at the left knot, A_k^T lambda_k at the right)
            left[:, :, k] = dot2(zero, [(-A[None, :, a, :q], lam[:, k, a, None]) for a in range(r)])
            right[:, :, k] = dot2(zero, [(-A[None, :, a, q:], lam[:, k, a, None]) for a in range(r)])
        knots = np.zeros(x.shape)
        knots[:, :-1] = left[0] + left[1]
        total, e = two_sum(left[0, :, 1:], right[0, :, :-1])  # inner knots: both segments' sums, then corrections
        knots[:, 1:-1] = total + (left[1, :, 1:] + right[1, :, :-1] + e)
        knots[:, -1] = right[0, :, -1] + right[1, :, -1]
    ends = [0, -1]
    knots[:, ends] = np.where(B.fixed[ends], B.value[:, ends] - x[:, ends], knots[:, ends])
    if not (np.isfinite(rows).all() and np.isfinite(knots).all()):
        return None
    return knots, rows


def _refine_extended(
    B: _Blocks, correction: _Correction, x: NDArray[np.float64], lam: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], int]:
    """Refine with residuals in twice the precision until a correction is at rounding level: (x, lambda, steps).

    A componentwise backward error at rounding level still leaves the LU path's forward error at about
    ``cond eps`` (6.6e-9 of the natural scale in the crackle's derivatives at a duration spread of 1e5);
    residuals in twice the precision take it to the rounding of the answer (4.7e-13 there).
    """
    (x, lam), steps = refine_extended(
        lambda x, lam: _extended_residuals(B, x, lam), correction, (x, lam), MAX_EXTENDED_STEPS
    )
    return x, lam, steps


def _refine(
    B: _Blocks, correction: _Correction, slowest: float, work: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], int, float]:
    """Solve the augmented system and refine it while its componentwise backward error asks for it.

    Returns (x, lambda, steps, backward error). A step is taken only above REFINEMENT_TARGET, and
    refinement stops early when a step shrinks the backward error by less than the factor ``slowest``.
    """
    x, lam = correction(np.where(B.fixed, B.value, 0.0), B.b)  # the residuals of zero
    steps, berr, previous = 0, np.inf, np.inf
    for steps in range(MAX_REFINEMENT_STEPS + 1):
        res_knots, res_rows, berr = _residuals(B, x, lam, work)
        if berr <= REFINEMENT_TARGET or steps == MAX_REFINEMENT_STEPS or berr > slowest * previous:
            break
        previous = berr
        dx, dlam = correction(res_knots, res_rows)
        x += dx
        lam += dlam
    return x, lam, steps, berr


def _solve_blocks(B: _Blocks) -> tuple[NDArray[np.float64], NDArray[np.float64], int, float, int]:
    """The knot unknowns: (x (M + 1, q, D), lambda (D, M, r), steps, backward error, half-width of the band).

    First the banded Cholesky factor of the normal equations (no pivoting, half-width 2q - 1 = 2r - 3);
    where the durations make them too ill-conditioned for refinement to converge quickly (a short
    segment between much longer ones), the banded LU with partial pivoting of the augmented system
    (half-width 2r - 2), refined the same way.
    """
    D, M1, q = B.value.shape
    work = np.empty((D, M1 - 1, 2 * q))
    correction = _normal_solver(B, work)
    if correction is not None:
        x, lam, steps, berr = _refine(B, correction, _SLOW_REFINEMENT, work)
        if berr <= REFINEMENT_TARGET:
            return np.ascontiguousarray(x.transpose(1, 2, 0)), lam, steps, berr, 2 * q - 1
    lu = _augmented_solver(B)
    x, lam, steps, berr = _refine(B, lu, np.inf, work)
    x, lam, more = _refine_extended(B, lu, x, lam)
    _, _, berr = _residuals(B, x, lam, work)
    return np.ascontiguousarray(x.transpose(1, 2, 0)), lam, steps + more, berr, 2 * q


def _fast_knots(S: _Scaled) -> tuple[NDArray[np.float64], NDArray[np.float64], int, float, int]:
    """Solve for the scaled knot unknowns.

    Returns x (M + 1, q, D), each segment's nondimensional cost (M,), the refinement steps, the
    backward error and the half-width.
    """
    x, lam, steps, berr, kl = _solve_blocks(_blocks(S))
    if not berr <= BACKWARD_ERROR_TOL:
        raise ValueError(
            f"the minimum-{_NAMES[S.inp.r]} optimality system was solved only to a backward error of "
            f"{berr:.1e} (limit {BACKWARD_ERROR_TOL:.0e}) for durations spread over a ratio of "
            f"{S.spread:.3g}: the answer would not reach the promised accuracy of {ACCURACY:.0e}"
        )
    return x, np.sum(lam**2, axis=(0, 2)), steps, berr, kl


def _fast(inp: _Inputs, t_start: float) -> MinSnapTrajectory:
    """``method="fast"``: the linear-time banded solve of the derivatives at the waypoints, checked (Eq. 50)."""
    S = _scale(inp)
    x, costs, steps, berr, kl = _fast_knots(S)
    c, e = _taylor(S, _hermite(S, x))
    return _verified(
        S,
        c,
        e,
        True,
        t_start,
        costs,
        method="fast",
        status="optimal",
        backward_error=berr,
        refinement_steps=steps,
        bandwidth=kl,
        polished=False,
        solver_error=None,
        rounds=0,
    )
