"""Minimum snap: the public entry point :func:`min_snap`, which picks the solver and checks its answer."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

from .._check import integer
from .fast import _fast
from .options import _NAMES, MAX_SPREAD, Derivative, Method, _option
from .problem import _inputs, _spread
from .qp import _cvxpy
from .result import MinSnapTrajectory

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- the public entry point
def min_snap(
    waypoints: ArrayLike,
    durations: ArrayLike,
    order: int | None = None,
    start: ArrayLike | None = None,
    end: ArrayLike | None = None,
    method: Method = "auto",
    *,
    derivative: Derivative = 4,
    max_speed: ArrayLike | None = None,
    max_accel: ArrayLike | None = None,
    keep_out: tuple[ArrayLike, float] | None = None,
    samples_per_segment: int = 20,
) -> MinSnapTrajectory:
    r"""Minimum-snap (or jerk, or crackle) piecewise polynomial through waypoints (Eq. 48).

    Eq. 48 is solved as the QP of Eq. 50 (``method="cvxpy"``) or its banded optimality system
    (``method="fast"``), each segment in its own local time (Eq. 49, where the report writes global time).

    Minimises :math:`\sum_k \int_0^{T_k} \lVert p_k^{(r)}(\tau) \rVert^2 d\tau` over piecewise
    polynomials of order ``n`` that pass the waypoints, have derivatives ``1..r-1`` continuous at
    the interior ones and meet the given start and end derivatives.

    Which derivative: ``derivative = 4`` (snap, Eq. 48) by default, 3 the jerk, 5 the crackle, 2
    the acceleration (the natural cubic spline). The optimum is a polynomial of degree ``2r - 1`` on
    every segment, with derivatives up to ``2r - 2`` continuous: integrating the cost by parts
    leaves no other stationary point. So a higher order with the same cost gives the *same curve*:
    the extra freedom of a segment (polynomials vanishing with ``r - 1`` derivatives at both ends)
    is orthogonal to the optimum in the cost, and only costs more unless bounds or a keep-out zone
    use it. To change the curve, change the derivative, not the order.

    Parameters
    ----------
    waypoints : array_like, shape (M + 1, D) or (M + 1,)
        Positions (mm); a 1-D list is one dimension.
    durations : array_like, shape (M,) or float
        Segment durations (s), positive, longest / shortest at most :data:`MAX_SPREAD`.
    order : int, optional
        Polynomial order ``n`` of every segment, ``r <= n <=`` :data:`MAX_ORDER`; default ``2r - 1``.
    start, end : array_like, shape (k, D), optional
        Derivatives ``1..k`` (mm/s, mm/s^2, ...) at the first and last waypoint, ``k <= r - 1``.
        ``None`` means rest (zeros, ``k = r - 1``); ``[]`` leaves that end free.
    method : {"auto", "fast", "cvxpy"}
        ``"fast"``: the banded solver (order >= 2r - 1, no inequalities). ``"cvxpy"``: the QP (Eq. 50)
        with Clarabel, polished. ``"auto"``: fast where it applies, else cvxpy.
    derivative : {2, 3, 4, 5, "acceleration", "jerk", "snap", "crackle"}
        ``r``, the derivative whose squared integral is minimised.
    max_speed, max_accel : float or array_like, shape (D,), optional
        Bounds on :math:`|p'|` (mm/s) and :math:`|p''|` (mm/s^2) per axis, imposed at
        ``samples_per_segment`` times along every segment (cvxpy).
    keep_out : (centre, radius), optional
        A sphere (mm) that the samples stay out of, by sequential convex programming (cvxpy).
    samples_per_segment : int
        Sample times per segment for the inequalities, ``>= 1``.

    Returns
    -------
    MinSnapTrajectory
        ``traj(t, nu)`` evaluates it; ``traj.report`` (a :class:`SolveReport`) says how it was solved.

    Raises
    ------
    ValueError
        For bad or inconsistent input (naming the argument), problems out of range (durations spread
        beyond :data:`MAX_SPREAD`, sizes beyond the documented limits), infeasible bounds (naming the
        constraint), a solver failure, or an answer that fails its checks.

    Examples
    --------
    >>> traj = min_snap([[0.0], [1.0]], [1.0], order=5, start=[[1.0], [0.0]], end=[[0.0], [0.0]], method="cvxpy")
    >>> traj.coefficients[0, ::-1, 0].round(6).tolist()          # the report's a* = [3, -7, 4, 0, 1, 0]
    [3.0, -7.0, 4.0, 0.0, 1.0, 0.0]
    >>> fast = min_snap([[0, 0], [1, 2], [3, 1]], [1.0, 2.0])     # order 7, rest at both ends
    >>> fast.coefficients.shape, fast.report.method, fast.report.bandwidth
    ((2, 8, 2), 'fast', 5)
    >>> min_snap([0.0, 1.0, 3.0], [1/300, 1.0], derivative="jerk").order
    5
    """
    t_start = time.perf_counter()
    _option(method, "method", ("auto", "fast", "cvxpy"))
    inp = _inputs(waypoints, durations, order, start, end, derivative)
    samples = integer(samples_per_segment, "samples_per_segment", minimum=1)
    inequalities = max_speed is not None or max_accel is not None or keep_out is not None
    if method == "auto":
        method = "cvxpy" if inequalities or inp.n < 2 * inp.r - 1 else "fast"
    if method == "fast":
        if inequalities:
            raise ValueError('bounds and keep-out zones need a QP solver: use method="cvxpy"')
        if inp.n < 2 * inp.r - 1:
            raise ValueError(
                f'method="fast" solves order {2 * inp.r - 1} or higher for minimum '
                f"{_NAMES[inp.r]} (position to derivative {inp.r - 1} at both ends of each segment); "
                f'for order {inp.n} use method="cvxpy"'
            )
        _spread(inp.T, MAX_SPREAD, "fast")
        return _fast(inp, t_start)
    _spread(inp.T, MAX_SPREAD, "cvxpy")
    return _cvxpy(inp, t_start, max_speed, max_accel, keep_out, samples)
