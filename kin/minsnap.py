r"""Minimum-snap trajectories (report Part III, Eqs. 48-55).

``M`` polynomial segments through ``M + 1`` waypoints in ``D`` dimensions, segment ``k`` of order
``n`` in its own local time :math:`0 \le \tau \le T_k`. The cost is the summed integral of the
squared ``r``-th derivative (Eq. 48 with ``r = 4``, the snap; ``r = 3`` is the jerk, ``r = 5`` the
crackle), the start and end derivatives ``1..k`` are given (rest by default, ``k = r - 1``) and
derivatives ``1..r-1`` are continuous at the interior waypoints.

**The unknowns are the derivatives at the waypoints.** A segment of degree ``2r - 1`` is fixed by
its position and derivatives ``1..r-1`` at both ends (its Hermite data), so writing every segment in
that form makes the waypoints the fixed knot values and derivatives ``1..r-1`` shared by the two
segments that meet at a knot: the waypoints are hit and the continuity holds *by construction*,
for any durations. Each segment's cost is ``T_k^(1-2r) |F u_k|^2`` with ``u_k`` its Hermite data in
normalised time ``s = tau / T_k`` and ``F`` a fixed ``r x 2r`` factor of the cost (exact rationals).

Two solvers share these reduced unknowns:

* ``method="fast"`` (no inequality constraints; order ``2r - 1``, or higher with zero
  coefficients, which is the same optimum). The optimum solves the least-squares problem
  :math:`\min \sum_k |\alpha_k (F u_k)|^2`, :math:`\alpha_k = T_k^{(1-2r)/2}`. Its normal equations
  are block-tridiagonal and SPD, but forming them adds the heavy weights of short segments to the
  light ones of long segments: errors reach 1e-9 when durations differ 100-fold and 1e-2 at
  10^4-fold (a short segment is then nearly of degree ``< r``, a direction its rounded cost matrix
  cannot see).
  So the solver keeps the weighted rows apart, in the augmented (KKT) form
  ``[-I, G; G^T, 0] [lambda; x] = [b; 0]``, ordered knot by knot into a band of half-width
  ``2r - 2``, scaled analytically (each segment's rows by ``T_k^((1-2r)/2)``, each knot's unknowns
  by its shorter neighbour's time scale), factored once by banded LU (LAPACK ``gbtrf``) and refined
  by a few steps of iterative refinement until the componentwise backward error is at rounding
  level. Time and memory are linear in ``M``; there is no Python loop over segments. The rows
  ``lambda_k`` are each segment's cost factor, so the cost itself comes out accurate even where it
  is far below the segments' size.
* ``method="cvxpy"`` hands the same reduced problem to cvxpy and the Clarabel interior-point solver,
  with speed and acceleration bounds at sample times and a spherical keep-out zone (sequential
  convex programming) as linear inequalities in the same unknowns, so that waypoints are still hit
  by construction. Orders above ``2r - 1`` add per-segment "bubble" polynomials (zero with their
  first ``r - 1`` derivatives at both ends, orthonormal in the cost); orders below add linear
  degree constraints. Clarabel alone loses accuracy on spread durations, so its answer is
  *polished* as OSQP does: its active inequalities are taken as equalities and the resulting KKT
  system is solved directly (sparse LU, iterative refinement), and the result is accepted only if
  it satisfies every inequality with non-negative multipliers.

After every solve the answer is checked, and refused with a ``ValueError`` rather than returned
wrong: waypoints, continuity, end conditions (and degree constraints), the optimality conditions
(derivatives ``r..2r-2`` continuous and the natural conditions at free ends, where they apply), the
backward error of the linear system, and the inequalities at their samples. Accuracy against an
exact rational reference is tested to 1e-9 (measured ~1e-12) for durations spread up to
:data:`MAX_SPREAD`; beyond that a call is refused.

Each segment is evaluated from the nearer of its two ends (a Taylor expansion about each), so that a
long segment next to a short one keeps its precision at both ends.

Units: whatever the waypoints are in (mm in ``kin``) and seconds.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from math import comb, factorial
from typing import TYPE_CHECKING, Any, Literal, NamedTuple, overload

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import get_lapack_funcs

from ._check import choice, finite_array, finite_scalar, integer
from ._check import durations as _positive_durations
from .ppoly import TIME_SLACK, PiecewisePolynomial, falling_factorial

if TYPE_CHECKING:  # pragma: no cover
    import sympy

__all__ = [
    "ACCURACY",
    "DERIVATIVES",
    "MinSnapTrajectory",
    "QPMatrices",
    "SolveReport",
    "allocate_times",
    "min_snap",
    "qp_matrices",
    "snap_matrix",
]

Method = Literal["auto", "fast", "cvxpy"]
Derivative = Literal[2, 3, 4, 5, "acceleration", "jerk", "snap", "crackle"]
Allocation = Literal["equal", "distance", "optimal"]

#: The derivatives whose squared integral can be minimised, by name (``derivative=`` of :func:`min_snap`).
DERIVATIVES = {"acceleration": 2, "jerk": 3, "snap": 4, "crackle": 5}
_NAMES = {v: k for k, v in DERIVATIVES.items()}

#: Highest polynomial order accepted (the QP's size and the monomials' conditioning grow with it).
MAX_ORDER = 15
#: Largest ratio longest / shortest duration accepted. Up to it the trajectory, its derivatives and the
#: cost are tested against an exact rational reference to 1e-9 relative (measured about 1e-12).
MAX_SPREAD = 1e6
#: Largest duration ratio for which an answer of the QP solver that cannot be polished is returned
#: (Clarabel alone: ~5e-9 relative at a ratio of 100, 5e-2 at 1000).
MAX_UNPOLISHED_SPREAD = 1e2
#: The relative accuracy promised up to MAX_SPREAD (trajectory, derivatives, cost; tested against exact rationals).
ACCURACY = 1e-9
#: Largest number of segments: the fast solver's band needs about 8 (2r - 1) (6r - 5) bytes per segment.
MAX_SEGMENTS = 10**6
#: Largest number of unknowns (segments x unknowns per segment x dimensions) given to the QP solver.
MAX_QP_UNKNOWNS = 2 * 10**5
#: Largest number of inequality rows (samples x bounds x dimensions) given to the QP solver.
MAX_QP_ROWS = 2 * 10**5
#: Every quantity a trajectory holds must stay within 10^(+-FLOAT_EXPONENT_LIMIT): with S the waypoint
#: scale (mm) and T a duration (s), 2 |log10 S| + (2n - 1) |log10 T| may not exceed it.
FLOAT_EXPONENT_LIMIT = 250.0
#: Waypoints are hit to this fraction of the waypoint scale (by construction: exactly, in practice).
WAYPOINT_TOL = 1e-12
#: Continuity, end conditions and degree constraints: largest violation relative to the natural scale
#: (each segment's own size divided by its duration to the power of the derivative order).
CONSTRAINT_TOL = 1e-10
#: Optimality conditions (jumps of derivatives r..2r-2, natural end conditions), relative as above.
OPTIMALITY_TOL = 1e-9
#: Largest componentwise backward error of the refined linear system that is accepted.
BACKWARD_ERROR_TOL = 1e-13
#: Iterative refinement stops after this many steps (it usually needs one or two) ...
MAX_REFINEMENT_STEPS = 6
#: ... or once the componentwise backward error is at this level (a few units of rounding).
REFINEMENT_TARGET = 8 * float(np.finfo(float).eps)
#: Clarabel's tolerances (gap and feasibility) without and with inequality constraints, and its iteration limit.
QP_TOL = 1e-10
QP_TOL_INEQUALITY = 1e-8
QP_MAX_ITER = 400
#: Rounding slack of the feasibility pre-checks (an average speed equal to the bound is feasible).
FEASIBILITY_SLACK = 1e-12
#: An inequality is satisfied if its violation is at most this, relative to its bound.
INEQUALITY_TOL = 1e-7
#: An inequality is taken as active for polishing when its slack is below this (relative) ...
ACTIVE_SLACK = 1e-6
#: ... or its multiplier above this fraction of the largest multiplier.
ACTIVE_DUAL = 1e-6
#: Linearisation rounds of the keep-out sphere (sequential convex programming).
SCP_ROUNDS = 3
#: A sample this close (relative to the radius) to the line through the centre along its path is pushed over the
#: top of the sphere rather than sideways; a path this close to vertical is pushed along x.
KEEP_OUT_ON_AXIS = 1e-6
KEEP_OUT_VERTICAL = 1e-9
#: Optimal time allocation: gradient norm of log(cost) over log(durations) at which it has converged, the
#: optimiser's own (tighter) target, and its iteration limit.
ALLOCATION_GTOL = 1e-6
ALLOCATION_TARGET = 1e-7
ALLOCATION_MAX_ITER = 200
#: Optimal time allocation keeps every duration within this factor of the others' geometric mean.
ALLOCATION_SPREAD = 1e3

_EPS = float(np.finfo(float).eps)
#: Floor of denominators that may be zero (a motionless segment, an empty row): far below any real scale.
_TINY = 1e-300
#: Internal sparse matrices (scipy's own annotations are unions of formats that pyright cannot narrow).
_Sparse = Any
_GBTRF, _GBTRS = get_lapack_funcs(("gbtrf", "gbtrs"), dtype=np.float64)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _option(value: Any, name: str, options: tuple[str, ...]) -> str:
    """``_check.choice`` for string options, refusing arrays first (whose ``in`` test raises numpy's error)."""
    if not isinstance(value, str):
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {_short(value)}")
    return choice(value, name, options)


def _derivative_order(value: Any) -> int:
    """``r`` from a name or a number, refused otherwise."""
    if isinstance(value, str) and value in DERIVATIVES:
        return DERIVATIVES[value]
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and int(value) in _NAMES:
        return int(value)
    options = ", ".join(f"{v} or {k!r}" for k, v in DERIVATIVES.items())
    raise ValueError(f"derivative must be one of {options}; got {_short(value)}")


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
    r"""Matrix ``Q`` with :math:`\int_0^T (p^{(r)})^2 dt = a^T Q a` for ``p = sum_j a_j t^j`` (Eqs. 51-55).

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
    f = falling_factorial(i, r)
    return np.where(power > 0, np.outer(f, f) * duration ** np.maximum(power, 0) / np.maximum(power, 1), 0.0)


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
        Steps of iterative refinement taken.
    solve_time : float
        Wall time of the call (s).
    bandwidth : int or None
        Half-width of the fast solver's band (``2r - 2``).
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


# ----------------------------------------------------------------------------- inputs
class _Inputs(NamedTuple):
    W: NDArray[np.float64]  # (M + 1, D)
    T: NDArray[np.float64]  # (M,)
    r: int
    n: int
    v0: NDArray[np.float64]  # (k0, D) start derivatives 1..k0
    v1: NDArray[np.float64]  # (k1, D) end derivatives 1..k1


def _waypoints(waypoints: ArrayLike) -> NDArray[np.float64]:
    W = finite_array(waypoints, "waypoints", ndim=(1, 2))
    W = W[:, None] if W.ndim == 1 else W
    if len(W) < 2:
        raise ValueError(f"min_snap needs at least 2 waypoints, got {len(W)}")
    if W.shape[1] == 0:
        raise ValueError("waypoints must have at least one coordinate, got shape (N, 0)")
    if len(W) - 1 > MAX_SEGMENTS:
        raise ValueError(
            f"{len(W)} waypoints make {len(W) - 1} segments, above the limit of {MAX_SEGMENTS} "
            f"(kin.minsnap.MAX_SEGMENTS)"
        )
    return W


def _ends(value: ArrayLike | None, name: str, D: int, r: int) -> NDArray[np.float64]:
    where = "first" if name == "start" else "last"
    if value is None:
        return np.zeros((r - 1, D))
    v = finite_array(value, name, ndim=(1, 2))
    if v.ndim == 1 and v.size == 0:
        return np.zeros((0, D))
    if v.ndim == 1 and D == 1:
        v = v[:, None]
    if v.ndim != 2 or v.shape[1] != D or v.shape[0] > r - 1:
        raise ValueError(
            f"{name} must have shape (k, {D}): derivatives 1..k at the {where} waypoint with "
            f"k <= {r - 1} for minimum {_NAMES[r]}; got shape {np.shape(value)}"
        )
    return v


def _inputs(
    waypoints: ArrayLike,
    durations: ArrayLike,
    order: int | None,
    start: ArrayLike | None,
    end: ArrayLike | None,
    derivative: Derivative,
    prefix: str = "",
) -> _Inputs:
    r = _derivative_order(derivative)
    W = _waypoints(waypoints)
    M, D = len(W) - 1, W.shape[1]
    T = finite_array(durations, "durations", ndim=(0, 1))
    if T.ndim == 1 and T.shape != (M,):
        raise ValueError(f"durations must have shape ({M},) for {M + 1} waypoints, got {T.shape}")
    T = _positive_durations(T, M)
    if order is None:
        n = 2 * r - 1
    else:
        n = integer(order, "order")
        if n < r:
            raise ValueError(
                f"order must be >= {r} for minimum {_NAMES[r]} (the cost is the integral of the "
                f"squared derivative {r}), got {n}"
            )
        if n > MAX_ORDER:
            raise ValueError(
                f"order must be <= {MAX_ORDER} (kin.minsnap.MAX_ORDER): the problem grows with the "
                f"order and monomials above it lose their precision; got {n}"
            )
    v0, v1 = _ends(start, "start", D, r), _ends(end, "end", D, r)
    inp = _Inputs(W, T, r, n, v0, v1)
    _check_range(inp, prefix)
    free = (M + 1) * (r - 1) - len(v0) - len(v1) + M * (n + 1 - 2 * r)
    if free < 0:
        raise ValueError(
            f"order {n} is too low for these constraints: {M} segment(s) of {n + 1} coefficients "
            f"cannot meet {M * (n + 1) - free} conditions (k = {len(v0)} at the start, {len(v1)} at the "
            f"end); raise the order or give fewer end derivatives"
        )
    if M + 1 + len(v0) + len(v1) < r:
        raise ValueError(
            f"the minimum is not unique: {M + 1} waypoints and {len(v0) + len(v1)} end derivatives "
            f"leave polynomials of degree < {r} (zero {_NAMES[r]}) free; give at least "
            f"{r - M - 1} start or end derivatives in total"
        )
    return inp


def _log_scale(inp: _Inputs) -> float:
    """log10 of the largest normalised quantity the data carry (waypoints, end derivatives x T^i)."""
    logs = [float(np.log10(np.abs(inp.W).max())) if np.any(inp.W) else 0.0]
    for v, T in ((inp.v0, inp.T[0]), (inp.v1, inp.T[-1])):
        for i, row in enumerate(v, start=1):
            if np.any(row):
                logs.append(float(np.log10(np.abs(row).max())) + i * float(np.log10(T)))
    return max(logs)


def _check_range(inp: _Inputs, prefix: str = "") -> None:
    """Refuse data whose trajectory could not be held in floating point, in the user's terms."""
    log_s = _log_scale(inp)
    log_t = float(np.max(np.abs(np.log10(inp.T))))
    need = 2 * abs(log_s) + (2 * inp.n - 1) * log_t
    if need > FLOAT_EXPONENT_LIMIT:
        raise ValueError(
            f"{prefix}durations from {inp.T.min():.3g} s to {inp.T.max():.3g} s with waypoints of size "
            f"{10**log_s:.3g} mm are outside the floating-point range of order-{inp.n} polynomials "
            f"in local time (coefficients ~ S / T^j and squared integrals ~ S^2 / T^(2j - 1), "
            f"j <= {inp.n}: 2 |log10 S| + {2 * inp.n - 1} |log10 T| = {need:.0f} > "
            f"{FLOAT_EXPONENT_LIMIT:.0f}); express time or distance in other units (e.g. ms or m)"
        )


def _spread(T: NDArray[np.float64], limit: float, method: str) -> float:
    spread = float(T.max() / T.min())
    if spread > limit:
        raise ValueError(
            f"durations spread over a ratio of {spread:.3g} between the longest and the shortest "
            f"segment, above {limit:.0e}, the ratio up to which the {method} solver is verified to a "
            f"relative accuracy of {ACCURACY:.0e} (about 1e-12 measured); the answer cannot be guaranteed "
            f"beyond it: even out the durations or split the motion"
        )
    return spread


# ----------------------------------------------------------------------------- scaling (both methods)
@dataclass(frozen=True)
class _Scaled:
    """The reduced problem in nondimensional units, with its analytic scaling.

    Lengths are in units of ``L`` (largest waypoint step), times in units of the shortest duration.
    The unknowns ``x[j, i]`` are the derivatives ``i + 1`` at knot ``j`` in units of the knot's own
    time scale ``h[j]`` (shorter neighbour), divided by ``beta[j] = h[j]^((2r-1)/2)``; segment ``k``'s
    cost rows are multiplied by ``alpha[k] = Tn[k]^((1-2r)/2)``. Then every entry is at most 1 and
    the short segments' rows are O(1).
    """

    inp: _Inputs
    L: float
    Tref: float
    Tn: NDArray[np.float64]  # (M,) durations / Tref
    h: NDArray[np.float64]  # (M + 1,) knot time scales
    alpha: NDArray[np.float64]  # (M,)
    beta: NDArray[np.float64]  # (M + 1,)
    dP: NDArray[np.float64]  # (M, D) waypoint steps / L
    left: NDArray[np.float64]  # (M, q) (Tn / h[:-1])^i, i = 1..q: knot units -> segment's normalised time
    right: NDArray[np.float64]  # (M, q) (Tn / h[1:])^i
    fixed: NDArray[np.bool_]  # (M + 1, q) given end derivatives
    fixed_x: NDArray[np.float64]  # (M + 1, q, D) their scaled values (0 elsewhere)
    spread: float


def _scale(inp: _Inputs) -> _Scaled:
    W, T, r = inp.W, inp.T, inp.r
    M, D, q = len(T), W.shape[1], r - 1
    Tref = float(T.min())
    Tn = T / Tref
    dW = np.diff(W, axis=0)
    # the length scale: the largest step, or a given end derivative over its segment (as a length)
    ends = [
        float(np.abs(v[i]).max()) * float(Tk) ** (i + 1)
        for v, Tk in ((inp.v0, T[0]), (inp.v1, T[-1]))
        for i in range(len(v))
    ]
    L = max([float(np.abs(dW).max())] + ends)
    L = L if L > 0 else 1.0
    h = np.empty(M + 1)
    h[0], h[-1] = Tn[0], Tn[-1]
    h[1:-1] = np.minimum(Tn[:-1], Tn[1:])
    i = np.arange(1, r)
    fixed = np.zeros((M + 1, q), dtype=bool)
    fixed_x = np.zeros((M + 1, q, D))
    beta = h ** ((2 * r - 1) / 2)
    for j, v in ((0, inp.v0), (M, inp.v1)):
        k = len(v)
        fixed[j, :k] = True
        # physical derivative v_i -> units L / Tref^i -> knot units h^i -> divided by beta
        fixed_x[j, :k] = v * ((Tref * h[j]) ** i[:k] / L)[:, None] / beta[j]
    return _Scaled(
        inp,
        L,
        Tref,
        Tn,
        h,
        Tn ** ((1 - 2 * r) / 2),
        beta,
        dW / L,
        (Tn / h[:-1])[:, None] ** i,
        (Tn / h[1:])[:, None] ** i,
        fixed,
        fixed_x,
        float(T.max() / Tref),
    )


def _hermite(S: _Scaled, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Scaled knot unknowns ``x`` (M + 1, q, D) -> every segment's normalised Hermite data (M, 2r, D)."""
    r = S.inp.r
    y = x * S.beta[:, None, None]
    U = np.zeros((len(S.Tn), 2 * r, x.shape[2]))
    U[:, r] = S.dP
    U[:, 1:r] = S.left[:, :, None] * y[:-1]
    U[:, r + 1 :] = S.right[:, :, None] * y[1:]
    return U


def _taylor(
    S: _Scaled, U: NDArray[np.float64], bubbles: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Nondimensional Taylor coefficients about both ends, shape (M, n' + 1, D), from Hermite data and bubbles."""
    tab = _tables(S.inp.r, S.inp.n)
    c, e = tab.B0 @ U, tab.B1 @ U
    if bubbles is not None and bubbles.shape[1]:
        c += tab.Bb0 @ bubbles
        e += tab.Bb1 @ bubbles
    return c, e


# ----------------------------------------------------------------------------- checks (both methods)
def _natural(S: _Scaled, c: NDArray[np.float64], e: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each segment's size (nondimensional): its step and its largest Taylor coefficient, shape (M,)."""
    size = np.maximum(np.abs(c[:, 1:]).max(axis=(1, 2)), np.abs(e[:, 1:]).max(axis=(1, 2)))
    return np.maximum(np.maximum(size, np.abs(S.dP).max(axis=1)), _TINY)


def _knot_mismatch(
    S: _Scaled, c: NDArray[np.float64], e: NDArray[np.float64], orders: range, size: NDArray[np.float64]
) -> float:
    """Largest relative jump of the given derivative orders at the interior knots."""
    if len(S.Tn) < 2 or len(orders) == 0:
        return 0.0
    nu = np.array(list(orders))[None, :, None]
    Ta, Tb = S.Tn[:-1, None, None], S.Tn[1:, None, None]
    jump = c[1:, nu[0, :, 0]] / Tb**nu - e[:-1, nu[0, :, 0]] / Ta**nu
    natural = np.maximum(size[:-1, None, None] / Ta**nu, size[1:, None, None] / Tb**nu)
    return float(np.max(np.abs(jump) / natural))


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


# ----------------------------------------------------------------------------- cvxpy: the QP in the same unknowns
@dataclass(frozen=True)
class _QP:
    """Sparse maps from the QP's unknowns ``z`` (free scaled knot unknowns, then scaled bubbles) (nz, D).

    Every map is ``matrix @ z + constant``: ``hermite`` gives the segments' Hermite data (M 2r rows),
    ``start``/``end`` their Taylor coefficients about s = 0 and s = 1 (M (n' + 1) rows), ``cost`` the
    scaled residual rows (the objective is their sum of squares), ``equality`` the degree constraints.
    """

    S: _Scaled
    free: NDArray[np.intp]  # positions of the free unknowns in the flattened (M + 1) q knots
    nb: int  # bubbles per segment
    hermite: tuple[_Sparse, NDArray[np.float64]]
    start: tuple[_Sparse, NDArray[np.float64]]
    end: tuple[_Sparse, NDArray[np.float64]]
    cost: tuple[_Sparse, NDArray[np.float64]]
    equality: tuple[_Sparse, NDArray[np.float64]]

    @property
    def size(self) -> int:
        return self.cost[0].shape[1]

    def unpack(self, z: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Z -> (Hermite data (M, 2r, D), bubble coefficients (M, nb, D)), nondimensional."""
        S = self.S
        M, D, r = len(S.Tn), z.shape[1], S.inp.r
        U = (self.hermite[0] @ z + self.hermite[1]).reshape(M, 2 * r, D)
        b = z[len(self.free) :].reshape(M, self.nb, D) / S.alpha[:, None, None]
        return U, b


def _qp_structure(S: _Scaled) -> _QP:
    """Scaling step of the QP: the reduced unknowns and the affine maps the objective and constraints use."""
    inp = S.inp
    r, n, M, D, q = inp.r, inp.n, len(S.Tn), inp.W.shape[1], inp.r - 1
    tab = _tables(r, n)
    top, nb = tab.B0.shape[0], tab.Bb0.shape[1]
    Nx = (M + 1) * q
    free = np.flatnonzero(~S.fixed.ravel())
    column = np.full(Nx, -1)
    column[free] = np.arange(len(free))
    nz = len(free) + M * nb
    k = np.arange(M)[:, None]
    i = np.arange(q)[None, :]
    rows = np.concatenate([(k * 2 * r + 1 + i).ravel(), (k * 2 * r + r + 1 + i).ravel()])
    knots = np.concatenate([(k * q + i).ravel(), ((k + 1) * q + i).ravel()])
    vals = np.concatenate([(S.left * S.beta[:-1, None]).ravel(), (S.right * S.beta[1:, None]).ravel()])
    const = np.zeros((M * 2 * r, D))
    const[k[:, 0] * 2 * r + r] = S.dP
    fixed_vals = S.fixed_x.reshape(Nx, D)
    fixed = column[knots] < 0
    np.add.at(const, rows[fixed], vals[fixed, None] * fixed_vals[knots[fixed]])
    keep = ~fixed
    Hm = sps.csr_matrix((vals[keep], (rows[keep], column[knots[keep]])), shape=(M * 2 * r, nz))
    eye = sps.eye(M, format="csr")
    bubble_cols = sps.hstack([sps.csr_matrix((M * nb, len(free))), sps.diags(np.repeat(1.0, M * nb))], format="csr")
    inv_alpha = sps.diags(np.repeat(1.0 / S.alpha, nb)) if nb else sps.csr_matrix((0, 0))

    def taylor(B: NDArray[np.float64], Bb: NDArray[np.float64]) -> tuple[_Sparse, NDArray[np.float64]]:
        mat = sps.kron(eye, sps.csr_matrix(B), format="csr") @ Hm
        if nb:
            mat = mat + sps.kron(eye, sps.csr_matrix(Bb), format="csr") @ inv_alpha @ bubble_cols
        return sps.csr_matrix(mat), (sps.kron(eye, sps.csr_matrix(B)) @ const).reshape(M * top, D)

    start, end = taylor(tab.B0, tab.Bb0), taylor(tab.B1, tab.Bb1)
    AF = sps.kron(sps.diags(S.alpha), sps.csr_matrix(tab.F), format="csr")
    # each segment's rows together: its r Hermite rows, then its nb bubble rows
    order = np.concatenate(
        [np.arange(M)[:, None] * r + np.arange(r), M * r + np.arange(M)[:, None] * nb + np.arange(nb)], axis=1
    ).ravel()
    stacked: _Sparse = sps.vstack([AF @ Hm, bubble_cols], format="csr")
    cost = sps.csr_matrix(stacked[order])
    cost_const = np.concatenate([-(AF @ const), np.zeros((M * nb, D))])[order]
    if n < 2 * r - 1:  # degree constraints: the Taylor coefficients above n vanish
        sel = (np.arange(M)[:, None] * top + np.arange(n + 1, top)[None, :]).ravel()
        E, e0 = start[0][sel], start[1][sel]
        big = np.maximum(abs(E).max(axis=1).toarray().ravel(), _TINY)
        equality = (sps.csr_matrix(sps.diags(1.0 / big) @ E), -e0 / big[:, None])
    else:
        equality = (sps.csr_matrix((0, nz)), np.zeros((0, D)))
    return _QP(S, free, nb, (Hm, const), start, end, (cost, cost_const), equality)


class _Inequalities(NamedTuple):
    """Linear inequalities ``A vec(z) <= b`` in the column-stacked unknowns (dimension-major), scaled rows."""

    A: _Sparse
    b: NDArray[np.float64]
    names: tuple[str, ...]  # which constraint each group of rows comes from (for messages)
    scale: NDArray[np.float64]  # each row's bound magnitude, for the relative violation


def _samples(samples: int) -> NDArray[np.float64]:
    """Normalised sample times of the inequalities, mid-points of equal parts (the ends are fixed anyway)."""
    return (np.arange(samples) + 0.5) / samples


def _evaluation(qp: _QP, nu: int, s: NDArray[np.float64]) -> tuple[_Sparse, NDArray[np.float64]]:
    """Rows giving the nondimensional nu-th derivative at normalised times s of every segment (M S rows)."""
    S = qp.S
    M = len(S.Tn)
    top = qp.start[0].shape[0] // M
    j = np.arange(top)
    near = s <= 0.5
    x = np.where(near, s, s - 1.0)
    basis = falling_factorial(j, nu)[None, :] * np.where(j >= nu, x[:, None] ** np.maximum(j - nu, 0), 0.0)
    scale = sps.diags(S.Tn ** -float(nu))
    rows0 = sps.kron(scale, sps.csr_matrix(basis * near[:, None]), format="csr")
    rows1 = sps.kron(scale, sps.csr_matrix(basis * ~near[:, None]), format="csr")
    mat = rows0 @ qp.start[0] + rows1 @ qp.end[0]
    return sps.csr_matrix(mat), rows0 @ qp.start[1] + rows1 @ qp.end[1]


def _bound(value: ArrayLike, name: str, D: int) -> NDArray[np.float64]:
    b = finite_array(value, name, ndim=(0, 1))
    if b.ndim == 1 and b.shape != (D,):
        raise ValueError(f"{name} must be a number or have shape ({D},), one bound per axis; got shape {b.shape}")
    b = np.broadcast_to(b, (D,)).astype(float)
    if np.any(b <= 0):
        raise ValueError(f"{name} must be positive, got {b.tolist()}")
    return b


def _keep_out(value: Any, D: int) -> tuple[NDArray[np.float64], float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"keep_out must be a (centre, radius) pair, got {_short(value)}")
    centre, radius = value
    c = finite_array(centre, "keep_out centre", ndim=(1,))
    if c.shape != (D,):
        raise ValueError(f"keep_out centre must have {D} coordinates (mm), got shape {c.shape}")
    rad = finite_scalar(radius, "keep_out radius", unit="mm")
    if rad <= 0:
        raise ValueError(f"keep_out radius must be positive, got {rad:g} mm")
    return c, rad


def _check_feasibility(
    inp: _Inputs, speed: NDArray[np.float64] | None, sphere: tuple[NDArray[np.float64], float] | None
) -> None:
    """Refuse, with the reason, problems that are infeasible whatever the solver."""
    if speed is not None:
        need = np.abs(np.diff(inp.W, axis=0)) / inp.T[:, None]
        if np.any(need > speed * (1 + FEASIBILITY_SLACK)):
            k, dim = np.argwhere(need > speed)[0]
            raise ValueError(
                f"max_speed is infeasible: segment {k} needs an average speed of {need[k, dim]:.4g} "
                f"along axis {dim}, above the bound {speed[dim]:.4g}"
            )
    if sphere is not None:
        inside = sphere[1] - np.linalg.norm(inp.W - sphere[0], axis=1)
        if np.any(inside > 0):
            k = int(np.argmax(inside))
            raise ValueError(
                f"keep_out is infeasible: waypoint {k} lies {inside[k]:.4g} mm inside the sphere of "
                f"radius {sphere[1]:g} mm"
            )


def _stack_dims(mat: _Sparse, D: int) -> _Sparse:
    """Rows acting on every dimension separately, on the column-stacked vec(z)."""
    return sps.kron(sps.eye(D), mat, format="csr")


def _bound_rows(qp: _QP, bounds: list[tuple[int, NDArray[np.float64], str]], s: NDArray[np.float64]) -> _Inequalities:
    """|nu-th derivative| <= bound per axis at the samples, as rows of A vec(z) <= b (nondimensional)."""
    S = qp.S
    D = S.inp.W.shape[1]
    mats, rhs, names, scales = [], [], [], []
    for nu, b, name in bounds:
        E, e0 = _evaluation(qp, nu, s)
        bn = b * S.Tref**nu / S.L  # the bound in nondimensional units
        big = np.maximum(abs(E).max(axis=1).toarray().ravel(), _TINY)
        Es = sps.diags(1.0 / big) @ E
        for sign in (1.0, -1.0):
            mats.append(_stack_dims(sign * Es, D))
            rhs.append(((bn[None, :] - sign * e0) / big[:, None]).T.ravel())
            scales.append(np.repeat(bn, len(big)) / np.tile(big, D))
            names.append(name)
    if not mats:
        return _Inequalities(sps.csr_matrix((0, qp.size * D)), np.zeros(0), (), np.zeros(0))
    return _Inequalities(sps.vstack(mats, format="csr"), np.concatenate(rhs), tuple(names), np.concatenate(scales))


def _keep_out_rows(
    qp: _QP, sphere: tuple[NDArray[np.float64], float], s: NDArray[np.float64], z: NDArray[np.float64]
) -> _Inequalities:
    """The sphere linearised about the trajectory z: n . p >= n . c + R at every sample, as A vec(z) <= b."""
    S = qp.S
    D, M = S.inp.W.shape[1], len(S.Tn)
    E0, e0 = _evaluation(qp, 0, s)
    E1, e1 = _evaluation(qp, 1, s)
    origin = np.repeat(S.inp.W[:-1], len(s), axis=0)  # each sample relative to its segment start
    offset = (E0 @ z + e0) * S.L + origin - sphere[0]
    normal = _keep_out_normals(offset, E1 @ z + e1, sphere[1])
    bound = (np.sum(normal * (sphere[0] - origin), axis=1) + sphere[1]) / S.L
    A = sps.hstack([sps.diags(-normal[:, d]) @ E0 for d in range(D)], format="csr")
    b = -bound + np.sum(normal * e0, axis=1)
    big = np.maximum(abs(A).max(axis=1).toarray().ravel(), _TINY)
    del M
    return _Inequalities(
        sps.csr_matrix(sps.diags(1.0 / big) @ A), b / big, ("keep-out sphere",), np.full(len(b), sphere[1] / S.L) / big
    )


def _keep_out_normals(offset: NDArray[np.float64], velocity: NDArray[np.float64], radius: float) -> NDArray[np.float64]:
    """Unit normals of the tangent half-spaces for samples at ``offset`` from a sphere's centre, shape (K, D)."""
    D = offset.shape[1]
    length = np.linalg.norm(offset, axis=1, keepdims=True)
    tangent = velocity / np.maximum(np.linalg.norm(velocity, axis=1, keepdims=True), _TINY)
    side = offset - np.sum(offset * tangent, axis=1, keepdims=True) * tangent
    up = np.eye(D)[-1] - tangent * tangent[:, -1:]  # "over the top": +z made perpendicular
    up = np.where(np.linalg.norm(up, axis=1, keepdims=True) > KEEP_OUT_VERTICAL, up, np.eye(D)[0])
    side = np.where(np.linalg.norm(side, axis=1, keepdims=True) > KEEP_OUT_ON_AXIS * radius, side, up)
    n = np.where(length >= radius, offset, side)  # outside: radial; inside: sideways
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _join(a: _Inequalities, b: _Inequalities) -> _Inequalities:
    return _Inequalities(
        sps.vstack([a.A, b.A], format="csr"),
        np.concatenate([a.b, b.b]),
        a.names + b.names,
        np.concatenate([a.scale, b.scale]),
    )


def _solve_qp(qp: _QP, ineq: _Inequalities) -> tuple[NDArray[np.float64], NDArray[np.float64], str]:
    """One Clarabel solve: (z (nz, D), inequality multipliers, status); infeasible or failed solves are refused."""
    import cvxpy as cp
    from cvxpy.error import SolverError

    D = qp.S.inp.W.shape[1]
    z = cp.Variable((qp.size, D))
    G, g = qp.cost
    constraints = []
    if qp.equality[0].shape[0]:
        constraints.append(qp.equality[0] @ z == qp.equality[1])
    if ineq.A.shape[0]:
        constraints.append(ineq.A @ cp.vec(z, order="F") <= ineq.b)
    problem = cp.Problem(cp.Minimize(cp.sum_squares(G @ z - g)), constraints)
    tol = QP_TOL_INEQUALITY if ineq.A.shape[0] else QP_TOL
    try:
        with warnings.catch_warnings():  # the status is checked below; cvxpy's warning would only repeat it
            warnings.simplefilter("ignore", UserWarning)
            problem.solve(solver=cp.CLARABEL, tol_gap_abs=tol, tol_gap_rel=tol, tol_feas=tol, max_iter=QP_MAX_ITER)
    except SolverError as exc:
        raise ValueError(f"the QP solver failed: {exc}") from exc
    status = str(problem.status)
    if status in ("infeasible", "infeasible_inaccurate"):
        raise ValueError(
            "the minimum-snap QP is infeasible: no trajectory meets the "
            + ", ".join(sorted(set(ineq.names)) or ["degree"])
            + " constraints together with the waypoints"
        )
    if status not in ("optimal", "optimal_inaccurate") or z.value is None:
        raise ValueError(f"the QP solver did not report an optimal solution (status: {status})")
    duals = np.zeros(ineq.A.shape[0])
    if ineq.A.shape[0] and constraints[-1].dual_value is not None:
        duals = np.asarray(constraints[-1].dual_value, dtype=float).ravel()
    return np.asarray(z.value, dtype=float), duals, status


def _kkt_solve(
    qp: _QP, rows: _Sparse, rhs: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], int, float]:
    """Least squares on the cost rows subject to ``rows vec(z) = rhs``, by the augmented system (sparse LU).

    Returns vec(z) (nz D,), the multipliers of ``rows``, each segment's nondimensional cost, refinement
    steps and the backward error.
    """
    D = qp.S.inp.W.shape[1]
    G = _stack_dims(qp.cost[0], D)
    g = qp.cost[1].T.ravel()
    C: _Sparse = sps.vstack([_stack_dims(qp.equality[0], D), rows], format="csr")
    d = np.concatenate([qp.equality[1].T.ravel(), rhs])
    nr, nz, ne = G.shape[0], G.shape[1], C.shape[0]
    K = sps.bmat([[-sps.eye(nr), G, None], [G.T, None, C.T], [None, C, sps.csr_matrix((ne, ne))]], format="csc")
    b = np.concatenate([g, np.zeros(nz), d])
    try:
        lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A")  # a symmetric ordering keeps the pivots of the band
    except RuntimeError as exc:
        raise ValueError(
            "the constraints do not determine the trajectory (the KKT system is singular): the "
            "order is too low for them, or active bounds conflict"
        ) from exc
    y = lu.solve(b)
    absK = abs(K)
    steps, berr = 0, np.inf
    for steps in range(MAX_REFINEMENT_STEPS + 1):
        res = b - K @ y
        berr = _backward_error([(res, absK @ np.abs(y) + np.abs(b))])
        if berr <= REFINEMENT_TARGET or steps == MAX_REFINEMENT_STEPS:
            break
        y = y + lu.solve(res)
    if not np.all(np.isfinite(y)) or not berr <= BACKWARD_ERROR_TOL:
        raise ValueError(
            f"the KKT system of the QP was solved only to a backward error of {berr:.1e} (limit "
            f"{BACKWARD_ERROR_TOL:.0e}) for durations spread over a ratio of {qp.S.spread:.3g}"
        )
    lam = y[:nr].reshape(D, len(qp.S.Tn), -1)
    costs = np.sum(lam**2, axis=(0, 2))
    return y[nr : nr + nz], y[nr + nz + qp.equality[0].shape[0] * D :], costs, steps, berr


def _polish(
    qp: _QP, ineq: _Inequalities, z: NDArray[np.float64], duals: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], int, float] | None:
    """Polishing step: the QP solver's active inequalities as equalities, solved exactly; None if not verified."""
    D = qp.S.inp.W.shape[1]
    vec = z.T.ravel()
    if ineq.A.shape[0]:
        slack = (ineq.b - ineq.A @ vec) / np.maximum(ineq.scale, _TINY)
        active = (slack <= ACTIVE_SLACK) | (duals > ACTIVE_DUAL * max(float(duals.max()), _TINY))
    else:
        active = np.zeros(0, dtype=bool)
    try:
        v, mult, costs, steps, berr = _kkt_solve(qp, ineq.A[active], ineq.b[active])
    except ValueError:
        if not ineq.A.shape[0]:
            raise
        return None
    if ineq.A.shape[0]:
        violation = (ineq.A @ v - ineq.b) / np.maximum(ineq.scale, _TINY)
        if np.any(violation > INEQUALITY_TOL) or np.any(mult < -ACTIVE_DUAL * max(float(np.abs(mult).max()), _TINY)):
            return None
    return v.reshape(D, -1).T, costs, steps, berr


def _cvxpy(
    inp: _Inputs, t_start: float, max_speed: ArrayLike | None, max_accel: ArrayLike | None, keep_out: Any, samples: int
) -> MinSnapTrajectory:
    D, M = inp.W.shape[1], len(inp.T)
    bounds = [
        (nu, _bound(value, name, D), name)
        for nu, value, name in ((1, max_speed, "max_speed"), (2, max_accel, "max_accel"))
        if value is not None
    ]
    sphere = _keep_out(keep_out, D) if keep_out is not None else None
    tab = _tables(inp.r, inp.n)
    unknowns = ((M + 1) * (inp.r - 1) + M * tab.Bb0.shape[1]) * D
    if unknowns > MAX_QP_UNKNOWNS:
        raise ValueError(
            f"the QP would have {unknowns} unknowns ({M} segments x {D} dimensions), above the limit of "
            f'{MAX_QP_UNKNOWNS} (kin.minsnap.MAX_QP_UNKNOWNS); use method="fast" without bounds'
        )
    inequality_rows = M * samples * (2 * D * len(bounds) + (sphere is not None))
    if inequality_rows > MAX_QP_ROWS:
        raise ValueError(
            f"samples_per_segment = {samples} gives {inequality_rows} inequality rows, above the limit "
            f"of {MAX_QP_ROWS} (kin.minsnap.MAX_QP_ROWS); use fewer samples per segment"
        )
    _check_feasibility(inp, next((b for nu, b, _ in bounds if nu == 1), None), sphere)
    S = _scale(inp)
    qp = _qp_structure(S)
    s = _samples(samples)
    if qp.size == 0:  # the conditions leave nothing free: one trajectory, feasible or not
        return _determined(qp, bounds, sphere, s, t_start)
    ineq = _bound_rows(qp, bounds, s)
    rounds = 0
    if sphere is None:
        z, duals, status = _solve_qp(qp, ineq)
    else:
        z, duals, status, ineq, rounds = _sequential_convex(qp, ineq, sphere, s)
    polished = _polish(qp, ineq, z, duals)
    U0, b0 = qp.unpack(z)
    vec = z.T.ravel()
    if polished is None:
        if S.spread > MAX_UNPOLISHED_SPREAD or status != "optimal":
            raise ValueError(
                f"the QP solver's answer (status {status}) could not be polished and verified, and for "
                f"durations spread over a ratio of {S.spread:.3g} (above {MAX_UNPOLISHED_SPREAD:.0e}) "
                f"its own accuracy is not enough; even out the durations"
            )
        U, bub, steps, berr, solver_error, costs = U0, b0, 0, None, None, None
    else:
        zp, costs, steps, berr = polished
        U, bub = qp.unpack(zp)
        vec = zp.T.ravel()
        size = _natural(S, *_taylor(S, U, bub))[:, None, None]
        solver_error = float(np.max(np.abs(U - U0) / size))
    if ineq.A.shape[0]:
        violation = float(np.max((ineq.A @ vec - ineq.b) / np.maximum(ineq.scale, _TINY)))
        if violation > INEQUALITY_TOL:
            raise ValueError(
                f"min_snap refused the QP's answer: it violates the {', '.join(sorted(set(ineq.names)))} "
                f"constraints by {violation:.1e} of their bound, above {INEQUALITY_TOL:.0e}"
            )
    c, e = _taylor(S, U, bub)
    unconstrained = not ineq.A.shape[0] and inp.n >= 2 * inp.r - 1
    return _verified(
        S,
        c,
        e,
        unconstrained,
        t_start,
        costs,
        method="cvxpy",
        status=status,
        backward_error=berr,
        refinement_steps=steps,
        bandwidth=None,
        polished=polished is not None,
        solver_error=solver_error,
        rounds=rounds,
    )


def _determined(
    qp: _QP,
    bounds: list[tuple[int, NDArray[np.float64], str]],
    sphere: tuple[NDArray[np.float64], float] | None,
    s: NDArray[np.float64],
    t_start: float,
) -> MinSnapTrajectory:
    """The case without unknowns: the conditions fix the trajectory; check it against the inequalities."""
    S = qp.S
    D = S.inp.W.shape[1]
    z = np.zeros((0, D))
    U, b = qp.unpack(z)
    names = []
    for nu, bound, name in bounds:
        values = _evaluation(qp, nu, s)[1] * S.L / S.Tref**nu
        if np.any(np.abs(values) > bound * (1 + INEQUALITY_TOL)):
            names.append(name)
    if sphere is not None:
        origin = np.repeat(S.inp.W[:-1], len(s), axis=0)
        p = _evaluation(qp, 0, s)[1] * S.L + origin
        if np.any(np.linalg.norm(p - sphere[0], axis=1) < sphere[1] * (1 - INEQUALITY_TOL)):
            names.append("keep-out sphere")
    if names:
        raise ValueError(
            "the minimum-snap QP is infeasible: no trajectory meets the "
            + ", ".join(names)
            + " constraints together with the waypoints (the end conditions leave nothing free)"
        )
    c, e = _taylor(S, U, b)
    costs = np.sum((qp.cost[0] @ z - qp.cost[1]).reshape(len(S.Tn), -1, D) ** 2, axis=(1, 2))
    return _verified(
        S,
        c,
        e,
        False,
        t_start,
        costs,
        method="cvxpy",
        status="optimal",
        backward_error=None,
        refinement_steps=0,
        bandwidth=None,
        polished=False,
        solver_error=None,
        rounds=0,
    )


def _sequential_convex(
    qp: _QP, bounds: _Inequalities, sphere: tuple[NDArray[np.float64], float], s: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], str, _Inequalities, int]:
    """Keep-out by sequential convex programming: linearise the sphere about the current path, solve, repeat.

    The first path is the equality-constrained optimum (a direct KKT solve). A sample inside the sphere
    is pushed sideways, perpendicular to the path (over the top when the path runs through the centre).
    """
    D = qp.S.inp.W.shape[1]
    vec = _kkt_solve(qp, sps.csr_matrix((0, qp.size * D)), np.zeros(0))[0]
    z = vec.reshape(D, -1).T
    duals, status, ineq = np.zeros(0), "optimal", bounds
    for _ in range(SCP_ROUNDS):  # a fixed number of linearisation rounds
        ineq = _join(bounds, _keep_out_rows(qp, sphere, s, z))
        z, duals, status = _solve_qp(qp, ineq)
    return z, duals, status, ineq, SCP_ROUNDS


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
    r"""Minimum-snap (or jerk, or crackle) piecewise polynomial through waypoints (Eqs. 48-50).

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
    ((2, 8, 2), 'fast', 6)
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
    with np.errstate(over="ignore"):  # steps beyond the floating-point range are refused here
        lengths = np.hypot.reduce(np.diff(W, axis=0), axis=1)
    if not np.all(np.isfinite(lengths)):
        raise ValueError(
            f"waypoints up to {np.abs(W).max():g} apart make the segment lengths overflow the floating-point range"
        )
    if total * ALLOCATION_SPREAD > np.finfo(float).max:
        raise ValueError(f"total must be at most {np.finfo(float).max / ALLOCATION_SPREAD:g} s, got {total:g} s")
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
    from scipy.optimize import minimize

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
    inp = inp._replace(T=first)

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
