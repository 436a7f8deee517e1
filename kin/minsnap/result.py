"""Minimum snap: the result, a piecewise polynomial with its solve report (:class:`MinSnapTrajectory`)."""

from __future__ import annotations

from dataclasses import dataclass
from math import factorial
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import durations as _positive_durations
from .._check import finite_array, finite_scalar, integer
from ..ppoly import TIME_SLACK, PiecewisePolynomial, falling_factorial
from .options import FLOAT_EXPONENT_LIMIT, MAX_ORDER, Derivative, _derivative_order, _option, _short

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- results
@dataclass(frozen=True)
class SolveReport:
    """How :func:`min_snap` solved a problem and how well its answer meets the conditions.

    Attributes
    ----------
    method : {"fast", "cvxpy"}
    status : str
        ``"optimal"`` for the fast solver; the QP solver's status for cvxpy.
    derivative : int
        ``r``, the derivative whose squared integral is minimised.
    order : int
        Polynomial order ``n`` of every segment.
    spread : float
        Longest over shortest duration.
    residual : float
        Largest violation of the waypoints, continuity, end and degree conditions, relative to the
        natural scale (a segment's size over its duration to the power of the derivative order).
    optimality : float or None
        Largest relative violation of the optimality conditions (jumps of derivatives ``r..2r-2``,
        natural end conditions); ``None`` where inequalities or a lower order make them not apply.
    backward_error : float or None
        Componentwise backward error of the refined linear system (fast, or the polishing step).
    refinement_steps : int
        Steps of iterative refinement taken (on the fast solver's pivoted-LU path, also those with
        residuals in twice the precision, which bring its derivatives to about 1e-12 of their scale).
    solve_time : float
        Wall time of the call (s).
    bandwidth : int or None
        Half-width of the fast solver's band: ``2r - 3`` for the Cholesky factor of the normal equations,
        ``2r - 2`` where the durations made them too ill-conditioned and the augmented system's pivoted LU
        was used.
    polished : bool
        cvxpy: whether the QP solver's answer was polished by a direct KKT solve.
    solver_error : float or None
        cvxpy: the QP solver's own answer against the polished one (relative to each segment's size).
    rounds : int
        Sequential convex programming rounds for a keep-out sphere (0 without one).

    Examples
    --------
    >>> SolveReport("fast", "optimal", 4, 7, 1.0, 0.0, 1e-15, 1e-16, 2, 1e-3, 6, False, None, 0).method
    'fast'
    """

    method: Literal["fast", "cvxpy"]
    status: str
    derivative: int
    order: int
    spread: float
    residual: float
    optimality: float | None
    backward_error: float | None
    refinement_steps: int
    solve_time: float
    bandwidth: int | None
    polished: bool
    solver_error: float | None
    rounds: int

    def __post_init__(self) -> None:
        _option(self.method, "method", ("fast", "cvxpy"))
        if not isinstance(self.status, str):
            raise ValueError(f"status must be a string, got {_short(self.status)}")
        _derivative_order(self.derivative)
        integer(self.order, "order", minimum=0, maximum=MAX_ORDER)
        if finite_scalar(self.spread, "spread") < 1:
            raise ValueError(f"spread must be >= 1 (longest over shortest duration), got {self.spread:g}")
        for name in ("residual", "solve_time") + tuple(
            n for n in ("optimality", "backward_error", "solver_error") if getattr(self, n) is not None
        ):
            if finite_scalar(getattr(self, name), name) < 0:
                raise ValueError(f"{name} must be non-negative, got {getattr(self, name):g}")
        integer(self.refinement_steps, "refinement_steps", minimum=0)
        integer(self.rounds, "rounds", minimum=0)
        if self.bandwidth is not None:
            integer(self.bandwidth, "bandwidth", minimum=0)
        if not isinstance(self.polished, (bool, np.bool_)):
            raise ValueError(f"polished must be True or False, got {_short(self.polished)}")


class MinSnapTrajectory(PiecewisePolynomial):
    r"""A piecewise polynomial from :func:`min_snap`, evaluated from the nearer end of each segment.

    Eq. 49 in local time: segment ``k`` is a polynomial in :math:`\tau = t - T_{k-1}`, not in the global
    time ``t`` of the report (whose powers grow as :math:`t^n`).

    Parameters
    ----------
    normalised : array_like, shape (M, n + 1, D)
        Each segment's Taylor coefficients about its start in normalised time ``s = tau / T_k``
        (coefficient ``j`` of ``s^j``, in the waypoints' units).
    normalised_end : array_like, shape (M, n + 1, D)
        The same segments about their ends, in powers of ``s - 1``.
    durations : array_like, shape (M,)
        Segment durations (s).
    derivative : {2, 3, 4, 5} or its name
        The derivative whose squared integral was minimised.
    report : SolveReport
    segment_costs : array_like, shape (M,), optional
        Each segment's cost as the solver computed it (from its residual rows), used by :meth:`cost`.

    Attributes
    ----------
    coefficients : ndarray, shape (M, n + 1, D)
        Ascending powers of local time (the :class:`~kin.ppoly.PiecewisePolynomial` form, from the start).
    normalised, normalised_end : ndarray, shape (M, n + 1, D)
    derivative : int
    report : SolveReport
    segment_costs : ndarray, shape (M,), or None

    Examples
    --------
    >>> traj = min_snap([[0.0], [1.0], [3.0]], [1.0, 2.0])
    >>> traj([0.0, 1.0, 3.0])[:, 0].tolist(), traj.report.method
    ([0.0, 1.0, 3.0], 'fast')
    """

    def __init__(
        self,
        normalised: ArrayLike,
        normalised_end: ArrayLike,
        durations: ArrayLike,
        derivative: Derivative | int,
        report: SolveReport,
        segment_costs: ArrayLike | None = None,
    ) -> None:
        c = finite_array(normalised, "normalised", ndim=(3,))
        e = finite_array(normalised_end, "normalised_end", ndim=(3,))
        if c.shape != e.shape or 0 in c.shape:
            raise ValueError(
                f"normalised and normalised_end must have the same non-empty shape (M, n + 1, D), "
                f"got {c.shape} and {e.shape}"
            )
        T = _positive_durations(durations, c.shape[0])
        if not isinstance(report, SolveReport):
            raise ValueError(f"report must be a SolveReport, got {_short(report)}")
        self.derivative = _derivative_order(derivative)
        log_t = float(np.max(np.abs(np.log10(T))))
        if (c.shape[1] - 1) * log_t > FLOAT_EXPONENT_LIMIT:
            raise ValueError(
                f"durations from {T.min():g} to {T.max():g} s put local-time coefficients of order "
                f"{c.shape[1] - 1} outside the floating-point range; rescale time"
            )
        j = np.arange(c.shape[1])
        super().__init__(c / T[:, None, None] ** j[None, :, None], T)
        self.normalised = c
        self.normalised_end = e
        self._ends = np.stack([c, e])  # one gather per evaluation
        self.report = report
        self.segment_costs = None
        if segment_costs is not None:
            costs = finite_array(segment_costs, "segment_costs", ndim=(1,))
            if costs.shape != T.shape or np.any(costs < 0):
                raise ValueError(
                    f"segment_costs must be {len(T)} non-negative numbers, one per segment, got shape {costs.shape}"
                )
            self.segment_costs = costs

    @property
    def continuity(self) -> int:
        """The highest derivative continuous everywhere, as :attr:`kin.trajectory.Trajectory.continuity` states it.

        ``2r - 2`` where the optimality conditions were checked (no inequalities, order >= 2r - 1),
        else ``r - 1``, the continuity imposed.

        Examples
        --------
        >>> min_snap([0.0, 1.0, 3.0], [1.0, 2.0]).continuity
        6
        """
        r = self.derivative
        return 2 * r - 2 if self.report.optimality is not None else r - 1

    def _times(self, t: ArrayLike) -> NDArray[np.float64]:
        times = np.atleast_1d(finite_array(t, "t", ndim=(0, 1)))
        lo, hi = self.breaks[0], self.breaks[-1]
        outside = (times < lo - TIME_SLACK) | (times > hi + TIME_SLACK)
        if np.any(outside):
            raise ValueError(f"t = {times[outside][0]:g} s is outside the trajectory [{lo:g}, {hi:g}] s")
        return times

    def __call__(self, t: ArrayLike, nu: int = 0) -> NDArray[np.float64]:
        """Values (``nu = 0``) or ``nu``-th derivatives at global times ``t``, shape (N, D).

        Each sample is evaluated from the Taylor expansion about the nearer end of its segment, so
        positions at the waypoints are the waypoints exactly.

        Parameters
        ----------
        t : array_like, shape (N,) or scalar
            Times (s) within ``[0, duration]``.
        nu : int
            Derivative order (>= 0); units of the waypoints per s^nu.

        Examples
        --------
        >>> traj = min_snap([0.0, 2.0], [1.0])
        >>> traj([0.5], nu=1)[0, 0].round(6)     # peak speed of the rest-to-rest septic, 35/16 * 2 / 1
        np.float64(4.375)
        """
        nu = integer(nu, "nu", minimum=0)
        times = self._times(t)
        k, tau = self.segment_of(times)
        if nu > self.order:
            return np.zeros((len(k), self.dimensions))
        T = self.durations[k]
        at_end = tau > 0.5 * T
        # measured from the nearer break, so that both breaks map to s = 0 or s - 1 = 0 exactly
        before_end = np.clip(times - self.breaks[k + 1], -T, 0.0)
        C = self._ends[at_end.astype(np.intp), k, nu:]
        C = C * falling_factorial(np.arange(nu, self.order + 1), nu)[None, :, None]
        x = (np.where(at_end, before_end, tau) / T)[:, None]
        out = C[:, -1]
        for j in range(C.shape[1] - 2, -1, -1):  # Horner over the powers, not over samples
            out = out * x + C[:, j]
        return out / T[:, None] ** nu

    def jumps(self, nu: int) -> NDArray[np.float64]:
        """Jump ``p_{k+1}^(nu)(0) - p_k^(nu)(T_k)`` of the ``nu``-th derivative at each interior waypoint.

        Each side comes from its own segment's expansion about that waypoint (more precise than
        differencing the start expansion, which a long segment next to a short one would need).

        Returns
        -------
        ndarray, shape (M - 1, D)
            Units of the waypoints per s^nu.

        Examples
        --------
        >>> traj = min_snap([[0.0], [1.0], [3.0]], [1.0, 2.0])
        >>> bool(abs(traj.jumps(6)).max() < 1e-9), bool(abs(traj.jumps(7)).max() > 1.0)
        (True, True)
        """
        nu = integer(nu, "nu", minimum=0)
        if nu > self.order:
            return np.zeros((len(self.durations) - 1, self.dimensions))
        T = self.durations[:, None]
        f = float(factorial(nu))
        return f * (self.normalised[1:, nu] / T[1:] ** nu - self.normalised_end[:-1, nu] / T[:-1] ** nu)

    def integral_of_squared(self, nu: int) -> float:
        r"""Exact :math:`\sum_k \int_0^{T_k} \lVert p_k^{(\nu)} \rVert^2 d\tau`, summed over dimensions.

        For the minimised derivative ``nu = r`` this is :meth:`cost`, from the solver's own rows
        (accurate to rounding where a segment's cost is far below its size, which the coefficients,
        correct to rounding of that size, cannot resolve). For another ``nu`` it is computed in
        normalised time, each half of a segment from the expansion about its nearer end: the exact
        integral of the stored coefficients, so its error is theirs (1e-9 of each segment's scale
        ``(S_k nu! / T_k^nu)^2 T_k``, see the module notes), not a fraction of the value. The
        trajectory is continuous in derivatives up to ``2 r - 2``, so for ``nu <= 2 r - 1`` this
        is the whole integral (no impulses at the waypoints).

        Examples
        --------
        >>> traj = min_snap([0.0, 1.0], [1.0])
        >>> round(traj.integral_of_squared(4), 6)      # the rest-to-rest septic 35 s^4 - 84 s^5 + 70 s^6 - 20 s^7
        100800.0
        """
        nu = integer(nu, "nu", minimum=0)
        if nu == self.derivative and self.segment_costs is not None:
            return self.cost()
        return self._coefficient_integral(nu)

    def _coefficient_integral(self, nu: int) -> float:
        if nu > self.order:
            return 0.0
        f = falling_factorial(np.arange(nu, self.order + 1), nu)[None, :, None]
        p = np.arange(self.order + 1 - nu)
        power = p[:, None] + p[None, :] + 1
        near0 = 0.5**power / power  # int_0^(1/2) s^(i+j) ds
        near1 = -((-0.5) ** power) / power  # int_(-1/2)^0 x^(i+j) dx
        c, e = self.normalised[:, nu:] * f, self.normalised_end[:, nu:] * f
        per = np.einsum("kid,ij,kjd->k", c, near0, c) + np.einsum("kid,ij,kjd->k", e, near1, e)
        return float(np.sum(per * self.durations ** (1.0 - 2 * nu)))

    def cost(self) -> float:
        r"""The minimised objective, :math:`\sum_k \int_0^{T_k} \lVert p_k^{(r)} \rVert^2 d\tau` (Eq. 48 for r = 4).

        The solver's own value where it has one (:attr:`segment_costs`, from the rows of its least
        squares, accurate to rounding even where a short segment is nearly of degree ``< r`` and its
        cost is far below its size), else the integral of the coefficients' derivative ``r``.
        Units: (waypoint units)^2 / s^(2r - 1), e.g. mm^2/s^7 for the snap.

        Examples
        --------
        >>> round(min_snap([0.0, 1.0], [1.0], derivative="jerk").cost(), 6)   # the quintic: 720
        720.0
        """
        if self.segment_costs is not None:
            return float(np.sum(self.segment_costs))
        return self._coefficient_integral(self.derivative)

    def snap_cost(self) -> float:
        r"""The snap integral :math:`\sum_k \int_0^{T_k} \lVert p_k^{(4)} \rVert^2 d\tau` (Eq. 48), whatever r is.

        For a minimum-snap trajectory this is :meth:`cost`; otherwise the integral of the coefficients.

        Examples
        --------
        >>> round(min_snap([0.0, 1.0], [1.0]).snap_cost(), 6)
        100800.0
        >>> round(min_snap([0.0, 1.0], [1.0], derivative="jerk").snap_cost(), 6)  # the quintic: jerk free at the ends
        43200.0
        """
        return self.cost() if self.derivative == 4 else self.integral_of_squared(4)
