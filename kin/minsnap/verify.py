"""Minimum snap: every answer checked before it is returned (waypoints, continuity, optimality)."""

from __future__ import annotations

import time
from math import factorial
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from .options import _TINY, CONSTRAINT_TOL, OPTIMALITY_TOL, WAYPOINT_TOL
from .problem import _Scaled
from .result import MinSnapTrajectory, SolveReport

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- checks (both methods)
def _natural(S: _Scaled, c: NDArray[np.float64], e: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each segment's size (nondimensional): its step and its largest Taylor coefficient, shape (M,)."""
    size = np.maximum(np.abs(c[:, 1:]).max(axis=(1, 2)), np.abs(e[:, 1:]).max(axis=(1, 2)))
    return np.maximum(np.maximum(size, np.abs(S.dP).max(axis=1)), _TINY)


def _knot_mismatch(
    S: _Scaled, c: NDArray[np.float64], e: NDArray[np.float64], orders: range, size: NDArray[np.float64]
) -> float:
    """Largest relative jump of the given derivative orders at the interior knots.

    Both the jump and its natural scale are multiplied by the later segment's ``Tb^nu``, so only the
    ratio of the durations is raised to a power (and the arrays are a few temporaries, at 1e4 segments
    the largest cost of the check).
    """
    if len(S.Tn) < 2 or len(orders) == 0:
        return 0.0
    lo, hi = orders.start, orders.stop
    ratio = (S.Tn[1:] / S.Tn[:-1])[:, None, None] ** np.arange(lo, hi)[None, :, None]  # (Tb / Ta)^nu
    jump = e[:-1, lo:hi] * ratio
    np.subtract(c[1:, lo:hi], jump, out=jump)
    np.abs(jump, out=jump)
    jump /= np.maximum(size[:-1, None, None] * ratio, size[1:, None, None])
    return float(jump.max())


def _residuals(
    S: _Scaled, c: NDArray[np.float64], e: NDArray[np.float64], optimality: bool
) -> tuple[float, float | None]:
    """(constraint residual, optimality residual or None), both relative to the natural scales."""
    inp = S.inp
    r, n, M = inp.r, inp.n, len(S.Tn)
    size = _natural(S, c, e)
    worst = _knot_mismatch(S, c, e, range(1, r), size)
    worst = max(worst, float(np.max(np.abs(c[:, 0]))), float(np.max(np.abs(e[:, 0] - S.dP))))
    for v, coeff, T, k in ((inp.v0, c, S.Tn[0], 0), (inp.v1, e, S.Tn[-1], M - 1)):
        for i, row in enumerate(v, start=1):
            given = row * S.Tref**i / S.L * T**i / factorial(i)  # as a normalised Taylor coefficient
            worst = max(worst, float(np.max(np.abs(coeff[k, i] - given))) / max(size[k], float(np.abs(given).max())))
    if n < 2 * r - 1:
        worst = max(worst, float(np.max(np.abs(c[:, n + 1 :]) / size[:, None, None])))
    if not optimality:
        return worst, None
    opt = _knot_mismatch(S, c, e, range(r, 2 * r - 1), size)
    for coeff, k, given in ((c, 0, len(inp.v0)), (e, M - 1, len(inp.v1))):
        for i in range(given + 1, r):  # a free derivative i gives the natural condition p^(2r-1-i) = 0
            opt = max(opt, float(np.max(np.abs(coeff[k, 2 * r - 1 - i]))) / size[k])
    return worst, opt


def _verified(
    S: _Scaled,
    c: NDArray[np.float64],
    e: NDArray[np.float64],
    optimality: bool,
    t_start: float,
    costs: NDArray[np.float64] | None,
    **report: Any,
) -> MinSnapTrajectory:  # report: SolveReport fields
    """Check an answer and build the trajectory, or refuse it."""
    inp = S.inp
    residual, opt = _residuals(S, c, e, optimality)
    what = f"for durations spread over a ratio of {S.spread:.3g}"
    if not residual <= CONSTRAINT_TOL:
        raise ValueError(
            f"min_snap refused its own answer: the continuity, end or degree conditions are violated "
            f"by {residual:.1e} (relative), above {CONSTRAINT_TOL:.0e}, {what}"
        )
    if opt is not None and not opt <= OPTIMALITY_TOL:
        raise ValueError(
            f"min_snap refused its own answer: the optimality conditions (continuity of derivatives "
            f"{inp.r}..{2 * inp.r - 2}) are violated by {opt:.1e} (relative), above "
            f"{OPTIMALITY_TOL:.0e}, {what}"
        )
    n = inp.n
    normalised, normalised_end = c[:, : n + 1] * S.L, e[:, : n + 1] * S.L
    normalised[:, 0], normalised_end[:, 0] = inp.W[:-1], inp.W[1:]  # the waypoints, exactly
    if not (np.all(np.isfinite(normalised)) and np.all(np.isfinite(normalised_end))):
        raise ValueError(
            f"the trajectory's coefficients overflow floating point {what}: its segments swing far "
            f"beyond the waypoints; even out the durations"
        )
    fields: dict[str, Any] = dict(optimality=opt, derivative=inp.r, order=n, spread=S.spread, **report)
    if costs is not None:  # nondimensional -> (waypoint units)^2 / s^(2r - 1)
        costs = costs * (S.L**2 * S.Tref ** (1.0 - 2 * inp.r))
    traj = MinSnapTrajectory(
        normalised, normalised_end, inp.T, inp.r, SolveReport(residual=residual, solve_time=0.0, **fields), costs
    )
    scale = max(float(np.abs(inp.W).max()), _TINY)
    miss = float(np.max(np.abs(traj(traj.breaks) - inp.W))) / scale
    if not miss <= WAYPOINT_TOL:
        raise ValueError(
            f"min_snap refused its own answer: it misses a waypoint by {miss:.1e} of the waypoint "
            f"scale, above {WAYPOINT_TOL:.0e}"
        )
    traj.report = SolveReport(residual=max(residual, miss), solve_time=time.perf_counter() - t_start, **fields)
    return traj
