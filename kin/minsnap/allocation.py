"""Minimum snap: time allocation, the durations that minimise the cost for a given total time."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_scalar, integer
from .cost import _tables
from .fast import _fast_knots
from .options import (
    _NAMES,
    ALLOCATION_GTOL,
    ALLOCATION_MAX_ITER,
    ALLOCATION_SPREAD,
    ALLOCATION_TARGET,
    Allocation,
    Derivative,
    _derivative_order,
    _option,
)
from .problem import _hermite, _Inputs, _inputs, _scale, _Scaled, _waypoints

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- time allocation
def _cost_and_gradient(S: _Scaled) -> tuple[float, NDArray[np.float64]]:
    """Optimal cost (nondimensional) and its gradient over the nondimensional durations (envelope theorem).

    With the physical knot derivatives held at their optimum, ``J_k = T^(1-2r) u^T H u`` and
    ``dJ_k/dT_k = T^(-2r) u^T (H o E) u``, ``E_ab = 1 - 2r + i_a + i_b`` (``i`` the derivative order
    of each Hermite datum, ``u`` in normalised time).
    """
    r = S.inp.r
    x, costs, _, _, _ = _fast_knots(S)
    U = _hermite(S, x)
    tab = _tables(r, S.inp.n)
    order = np.concatenate([np.arange(r), np.arange(r)])
    E = 1 - 2 * r + order[:, None] + order[None, :]
    grad = np.einsum("kad,ab,kbd->k", U, tab.H * E, U) * S.Tn ** (-2.0 * r)
    return float(np.sum(costs)), grad


def allocate_times(
    waypoints: ArrayLike,
    total: float,
    method: Allocation = "equal",
    *,
    order: int | None = None,
    start: ArrayLike | None = None,
    end: ArrayLike | None = None,
    derivative: Derivative = 4,
) -> NDArray[np.float64]:
    """Segment durations (s) summing to ``total``: equal, by distance, or minimising the cost.

    Parameters
    ----------
    waypoints : array_like, shape (M + 1, D) or (M + 1,)
        Positions (mm).
    total : float
        Total time (s), positive.
    method : {"equal", "distance", "optimal"}
        Equal durations; proportional to the segment lengths (every length must be positive); or those
        that minimise the cost of :func:`min_snap` for the fixed total (Richter et al.'s gradient descent
        on the durations; here quasi-Newton on log-durations with the exact gradient of the fast solver,
        each duration within :data:`ALLOCATION_SPREAD` of the mean).
    order, start, end, derivative
        As for :func:`min_snap` (``"optimal"`` only).

    Returns
    -------
    ndarray, shape (M,)

    Raises
    ------
    ValueError
        For bad input, a zero-length segment with ``"distance"``, or an optimisation that does not
        converge.

    Examples
    --------
    >>> allocate_times([[0, 0], [3, 4], [3, 5]], 6.0, "distance").round(6).tolist()
    [5.0, 1.0]
    >>> allocate_times([[0.0], [1.0], [2.0]], 2.0, "optimal").round(6).tolist()      # symmetric: equal halves
    [1.0, 1.0]
    """
    _option(method, "method", ("equal", "distance", "optimal"))
    W = _waypoints(waypoints)
    total = finite_scalar(total, "total", unit="s")
    if total <= 0:
        raise ValueError(f"total time must be positive, got {total:g} s")
    M = len(W) - 1
    lengths = np.linalg.norm(np.diff(W, axis=0), axis=1)
    if method == "equal" or M == 1:
        out = np.full(M, total / M)
        if method == "optimal":
            _inputs(W, out, order, start, end, derivative)
        return out
    if method == "distance":
        if np.any(lengths <= 0):
            k = int(np.argmax(lengths <= 0))
            raise ValueError(
                f"segment {k} has zero length (waypoints {k} and {k + 1} coincide): a distance-based "
                f"allocation would give it no time; use 'equal' or 'optimal'"
            )
        return total * lengths / lengths.sum()
    return _optimal_times(W, total, lengths, order, start, end, derivative)


def _optimal_times(
    W: NDArray[np.float64],
    total: float,
    lengths: NDArray[np.float64],
    order: int | None,
    start: ArrayLike | None,
    end: ArrayLike | None,
    derivative: Derivative,
) -> NDArray[np.float64]:
    """``method="optimal"``: the durations summing to ``total`` that minimise the cost (s), shape (M,).

    The durations are a softmax of free variables, each kept within ALLOCATION_SPREAD of the others' geometric
    mean; BFGS minimises the log of the physical cost with the exact gradient of the fast solver
    (:func:`_cost_and_gradient`), starting from the distance-based allocation, and the gradient is checked
    before the answer is returned.
    """
    M = len(lengths)
    r = _derivative_order(derivative)
    if order is not None and integer(order, "order") < 2 * r - 1:
        raise ValueError(
            f"optimal time allocation uses the fast solver: order must be >= {2 * r - 1} for "
            f"minimum {_NAMES[r]}, got {order}"
        )
    equal = np.full(M, total / M)
    prefix = f"total = {total:g} s allows "
    inp = _inputs(
        W,
        equal * np.concatenate([[ALLOCATION_SPREAD], np.full(M - 1, 1 / ALLOCATION_SPREAD)]),
        order,
        start,
        end,
        derivative,
        prefix,
    )._replace(T=equal)  # range checked at the extremes
    if np.any(lengths <= 0):
        if _cost_and_gradient(_scale(inp))[0] <= 0:
            return equal  # no motion: every allocation is optimal
        k = int(np.argmax(lengths <= 0))
        raise ValueError(
            f"segment {k} has zero length (waypoints {k} and {k + 1} coincide): the optimal allocation "
            f"would give it no time (the cost keeps falling as its duration shrinks); move the "
            f"waypoints apart or use 'equal'"
        )
    first = total * lengths / lengths.sum()
    return _log_cost_minimised(inp._replace(T=first), total, first)


def _log_cost_minimised(inp: _Inputs, total: float, first: NDArray[np.float64]) -> NDArray[np.float64]:
    """The durations (s) that minimise the log of the cost, by BFGS from ``first``; refused if not converged."""
    from scipy.optimize import minimize

    def durations(z: NDArray[np.float64]) -> NDArray[np.float64]:
        e = np.exp(z - z.max())
        return total * e / e.sum()

    def objective(z: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        T = durations(z)
        S = _scale(inp._replace(T=T))
        J, dJ = _cost_and_gradient(S)
        g = dJ / (S.Tref * J)  # d log J / dT (s^-1)
        # log of the physical cost: the nondimensional one moves its unit with the shortest duration
        log_cost = np.log(J) + 2 * np.log(S.L) + (1 - 2 * inp.r) * np.log(S.Tref)
        return float(log_cost), T * (g - np.dot(T, g) / total)

    bound = float(np.log(ALLOCATION_SPREAD))

    def bounded(u: NDArray[np.float64]) -> tuple[float, NDArray[np.float64]]:
        # z = bound tanh(u / bound): every duration within ALLOCATION_SPREAD of the others' geometric mean
        z = bound * np.tanh(u / bound)
        f, g = objective(z)
        return f, g * (1.0 - (z / bound) ** 2)

    z0 = np.log(first / first.mean())
    result = minimize(
        bounded,
        bound * np.arctanh(np.clip(z0 / bound, -0.999, 0.999)),
        jac=True,
        method="BFGS",
        options={"maxiter": ALLOCATION_MAX_ITER, "gtol": ALLOCATION_TARGET},
    )
    norm = float(np.linalg.norm(bounded(result.x)[1]))
    if not norm <= ALLOCATION_GTOL:
        raise ValueError(
            f"the optimal time allocation did not converge: the gradient of log(cost) is {norm:.1e} "
            f"after {result.nit} iterations (limit {ALLOCATION_GTOL:.0e}); use 'distance'"
        )
    return durations(bound * np.tanh(result.x / bound))
