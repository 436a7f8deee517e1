"""Minimum snap: the linear-time solver, the banded KKT system of the derivatives at the waypoints."""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import NDArray

from .cost import _tables
from .options import (
    _EPS,
    _GBTRF,
    _GBTRS,
    _NAMES,
    _TINY,
    ACCURACY,
    BACKWARD_ERROR_TOL,
    MAX_REFINEMENT_STEPS,
    REFINEMENT_TARGET,
)
from .problem import _hermite, _Inputs, _scale, _Scaled, _taylor
from .result import MinSnapTrajectory
from .verify import _verified

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- fast: the banded KKT system
class _Blocks(NamedTuple):
    """The augmented system by blocks.

    Rows ``lambda_k``: ``AL_k x_k + AR_k x_{k+1} - lambda_k = b_k``; rows ``x_j``:
    ``AL_j^T lambda_j + AR_{j-1}^T lambda_{j-1} = 0``, or ``x = value`` where given.
    """

    AL: NDArray[np.float64]  # (M, r, q)
    AR: NDArray[np.float64]  # (M, r, q)
    b: NDArray[np.float64]  # (M, r, D)
    fixed: NDArray[np.bool_]  # (M + 1, q)
    value: NDArray[np.float64]  # (M + 1, q, D)


def _blocks(S: _Scaled) -> _Blocks:
    """Scaled blocks of the augmented system; given end derivatives moved to the right-hand side."""
    inp = S.inp
    r = inp.r
    F = _tables(r, inp.n).F
    AL = S.alpha[:, None, None] * F[None, :, 1:r] * S.left[:, None, :] * S.beta[:-1, None, None]
    AR = S.alpha[:, None, None] * F[None, :, r + 1 :] * S.right[:, None, :] * S.beta[1:, None, None]
    b = -(S.alpha[:, None] * F[None, :, r])[:, :, None] * S.dP[:, None, :]
    b[0] -= AL[0] @ S.fixed_x[0]  # only the end knots have given values
    b[-1] -= AR[-1] @ S.fixed_x[-1]
    AL[0] *= ~S.fixed[0]
    AR[-1] *= ~S.fixed[-1]
    return _Blocks(AL, AR, b, S.fixed, S.fixed_x)


def _band(B: _Blocks, kl: int) -> NDArray[np.float64]:
    """LAPACK band storage (Fortran order, ``A[i, j]`` at ``ab[2 kl + i - j, j]``) of the blocked system.

    Unknowns block by block, ``x_k`` (q) then ``lambda_k`` (r), ``x_M`` last. The matrix is periodic
    with period ``p = 2r - 1``, so it is filled as ``G[k, j, row] = ab[row, k p + j]``, one assignment
    per kind of entry for all segments at once.
    """
    M, r, q = B.AL.shape
    p = q + r
    G = np.zeros((M + 1, p, 3 * kl + 1))
    a, i = (g.ravel() for g in np.meshgrid(np.arange(r), np.arange(q), indexing="ij"))
    G[:M, i, 2 * kl + q + a - i] = B.AL[:, a, i]  # row lambda_k,a, column x_k,i
    G[:M, q + a, 2 * kl - q - a + i] = B.AL[:, a, i]  # row x_k,i, column lambda_k,a
    G[1:, i, 2 * kl + q + a - p - i] = B.AR[:, a, i]  # row lambda_k,a, column x_k+1,i
    G[:M, q + a, 2 * kl - q - a + p + i] = B.AR[:, a, i]  # row x_k+1,i, column lambda_k,a
    G[:M, q + np.arange(r), 2 * kl] = -1.0
    G[:, :q, 2 * kl] = np.where(B.fixed, 1.0, 0.0)  # x = value where given
    return G.reshape(-1, 3 * kl + 1).T[:, : M * p + q]


def _split(z: NDArray[np.float64], M: int, q: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Band-ordered unknowns -> (knots (M + 1, q, D), rows lambda (M, r, D))."""
    blocks = z[:-q].reshape(M, -1, z.shape[1])
    return np.concatenate([blocks[:, :q], z[None, -q:]]), blocks[:, q:]


def _join_blocks(x: NDArray[np.float64], lam: NDArray[np.float64]) -> NDArray[np.float64]:
    """Inverse of :func:`_split`, Fortran-ordered for LAPACK."""
    D = lam.shape[2]
    return np.asfortranarray(np.concatenate([np.concatenate([x[:-1], lam], axis=1).reshape(-1, D), x[-1]]))


def _backward_error(parts: list[tuple[NDArray[np.float64], NDArray[np.float64]]]) -> float:
    """Componentwise backward error ``max_i |r_i| / (|A| |z| + |b|)_i`` over (residual, scale) parts.

    The denominators are floored at rounding level of the largest one, so that a row whose every
    term is negligible beside the rest of the system does not count.
    """
    floor = _EPS * max(float(scale.max()) for _, scale in parts) + _TINY
    return max(float(np.max(np.abs(res) / (scale + floor))) for res, scale in parts)


def _solve_blocks(B: _Blocks) -> tuple[NDArray[np.float64], NDArray[np.float64], int, float, int]:
    """Banded LU (partial pivoting) and iterative refinement: (x, lambda, steps, backward error, half-width).

    The residual of each step is computed from the blocks (small batched products), with the same
    sums in absolute values for the componentwise backward error.
    """
    M, r, q = B.AL.shape
    kl = 2 * r - 2
    lu, piv, info = _GBTRF(_band(B, kl), kl, kl, overwrite_ab=1)
    if info != 0:
        raise ValueError(
            "the optimality system is singular: the waypoints and end conditions do not determine the trajectory"
        )
    A = np.concatenate([B.AL, B.AR], axis=2)  # (M, r, 2q): both knots of a segment
    AT = np.ascontiguousarray(np.swapaxes(A, 1, 2))
    absA, absAT = np.abs(A), np.abs(AT)
    free = ~B.fixed[:, :, None]
    x_rhs = np.where(free, 0.0, B.value)
    z, _ = _GBTRS(lu, kl, kl, _join_blocks(x_rhs, B.b), piv)
    steps, berr = 0, np.inf
    for steps in range(MAX_REFINEMENT_STEPS + 1):
        x, lam = _split(z, M, q)
        pair = np.concatenate([x[:-1], x[1:]], axis=1)  # (M, 2q, D)
        res_rows = B.b - (A @ pair - lam)
        scale_rows = absA @ np.abs(pair) + np.abs(lam) + np.abs(B.b)
        into, scale_into = AT @ lam, absAT @ np.abs(lam)  # (M, 2q, D), to the two knots
        knots = np.concatenate([into[:, :q], np.zeros_like(x[-1:])])
        knots[1:] += into[:, q:]
        scale_knots = np.concatenate([scale_into[:, :q], np.zeros_like(x[-1:])])
        scale_knots[1:] += scale_into[:, q:]
        res_knots = np.where(free, -knots, B.value - x)
        scale_knots = np.where(free, scale_knots, np.abs(x) + np.abs(B.value))
        berr = _backward_error([(res_rows, scale_rows), (res_knots, scale_knots)])
        if berr <= REFINEMENT_TARGET or steps == MAX_REFINEMENT_STEPS:
            break
        dz, _ = _GBTRS(lu, kl, kl, _join_blocks(res_knots, res_rows), piv)
        z = z + dz
    x, lam = _split(z, M, q)
    return x, lam, steps, berr, kl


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
    return x, np.sum(lam**2, axis=(1, 2)), steps, berr, kl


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
