"""Minimum snap: the QP of Eq. 50 written out literally (:func:`qp_matrices`), for the notebook."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import scipy.sparse as sps
from numpy.typing import ArrayLike, NDArray

from ..ppoly import falling_factorial
from .options import Derivative
from .problem import _inputs

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- Eq. 50 literally
class QPMatrices(NamedTuple):
    """Eq. 50 in the coefficients of every segment in local time: minimise ``a^T Q a`` s.t. ``A_eq a = d_eq``.

    Attributes
    ----------
    Q : scipy.sparse.csr_matrix, shape (M (n + 1), M (n + 1))
        Block diagonal, one :func:`snap_matrix` per segment; the Hessian of the cost is ``2 Q``.
    A_eq : scipy.sparse.csr_matrix, shape (rows, M (n + 1))
        Positions at both ends of each segment, continuity of derivatives ``1..r-1`` at the interior
        waypoints, the given start and end derivatives (in that order).
    d_eq : ndarray, shape (rows, D)
        Waypoints (mm), zeros for the continuity rows, the given end derivatives.

    Examples
    --------
    >>> qp = qp_matrices([[0.0], [1.0], [3.0]], [1.0, 2.0])
    >>> qp.Q.shape, qp.A_eq.shape, qp.d_eq.shape       # 2 x 8 coefficients; 4 + 3 + 6 conditions
    ((16, 16), (13, 16), (13, 1))
    """

    Q: sps.csr_matrix
    A_eq: sps.csr_matrix
    d_eq: NDArray[np.float64]


def qp_matrices(
    waypoints: ArrayLike,
    durations: ArrayLike,
    order: int | None = None,
    start: ArrayLike | None = None,
    end: ArrayLike | None = None,
    *,
    derivative: Derivative = 4,
) -> QPMatrices:
    """The QP of Eq. 50 as the report states it, for small problems and for teaching.

    Appendix H hands this QP (one segment, Table 6's constraints) to MATLAB's ``quadprog``.

    Unknowns ``a = [a_{0,0..n}, a_{1,0..n}, ...]``: segment ``k``'s coefficients of
    :math:`\\tau^j` in local time, ascending. The solvers of :func:`min_snap` do not use this form:
    its entries grow as :math:`T^{2n+1-2r}` and its constraint rows mix :math:`T^0` with
    :math:`T^n`, so it is badly conditioned once durations differ.

    Parameters
    ----------
    waypoints, durations, order, start, end, derivative
        As for :func:`min_snap`.

    Returns
    -------
    QPMatrices

    Examples
    --------
    >>> qp = qp_matrices([0.0, 1.0], [1.0], order=5, start=[[1.0], [0.0]], end=[[0.0], [0.0]])
    >>> qp.A_eq.toarray()[:, ::-1].astype(int).tolist()[:2]      # Table 6's first two rows at T = 1
    [[0, 0, 0, 0, 0, 1], [1, 1, 1, 1, 1, 1]]
    >>> qp.Q.shape, qp.d_eq[:, 0].tolist()
    ((6, 6), [0.0, 1.0, 1.0, 0.0, 0.0, 0.0])
    """
    inp = _inputs(waypoints, durations, order, start, end, derivative)
    W, T, r, n = inp.W, inp.T, inp.r, inp.n
    M, D, m = len(T), W.shape[1], n + 1
    i = np.arange(m)
    power = i[:, None] + i[None, :] - 2 * r + 1
    f = falling_factorial(i, r)
    unit = np.where(power > 0, np.outer(f, f) / np.maximum(power, 1), 0.0)
    blocks = unit[None] * T[:, None, None] ** np.maximum(power, 0)[None]
    Q = sps.csr_matrix(sps.bsr_matrix((blocks, np.arange(M), np.arange(M + 1)), shape=(M * m, M * m)))

    def at(nu: int, tau: NDArray[np.float64]) -> NDArray[np.float64]:  # rows: derivative nu at local times tau
        return falling_factorial(i, nu)[None, :] * np.where(i >= nu, tau[:, None] ** np.maximum(i - nu, 0), 0.0)

    seg = np.arange(M)
    # (first segment of each row, its coefficients, right-hand side); a continuity row spans two segments
    parts: list[tuple[NDArray[Any], NDArray[np.float64], NDArray[np.float64]]] = []
    parts.append((seg, at(0, np.zeros(M)), W[:-1]))
    parts.append((seg, at(0, T), W[1:]))
    for nu in range(1, r):
        left, right = at(nu, T[:-1]), -at(nu, np.zeros(M - 1))
        parts.append((seg[:-1], np.hstack([left, right]), np.zeros((M - 1, D))))
    for v, k, tau in ((inp.v0, 0, 0.0), (inp.v1, M - 1, float(T[-1]))):
        for nu, row in enumerate(v, start=1):
            parts.append((np.array([k]), at(nu, np.array([tau])), row[None, :]))
    rows, cols, vals, rhs, offset = [], [], [], [], 0
    for block, coeff, value in parts:  # the few kinds of rows, each vectorised over segments
        width = coeff.shape[1]
        rr = np.repeat(offset + np.arange(len(block)), width)
        cc = block[:, None] * m + np.arange(width)[None, :]
        rows.append(rr.ravel())
        cols.append(cc.ravel())
        vals.append(coeff.ravel())
        rhs.append(value)
        offset += len(block)
    A = sps.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(offset, M * m))
    A.eliminate_zeros()
    return QPMatrices(Q, A, np.concatenate(rhs).astype(float))
