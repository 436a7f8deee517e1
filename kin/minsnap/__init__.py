r"""Minimum-snap trajectories (report Part III: Eq. 48, Eq. 49, Eq. 50, and the example Eq. 51 and Eq. 55).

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
  So the solver scales the problem analytically first (each segment's rows by ``T_k^((1-2r)/2)``, each
  knot's unknowns by its shorter neighbour's time scale), factors the scaled normal equations by banded
  Cholesky (LAPACK ``pbtrf``, half-width ``2r - 3``, no pivoting) and refines on the augmented (KKT) form
  ``[-I, G; G^T, 0] [lambda; x] = [b; 0]``, which keeps the weighted rows apart, while the componentwise
  backward error asks for a step. Where the durations make the normal equations too ill-conditioned for
  that, the augmented system's banded LU (``gbtrf``, half-width ``2r - 2``) takes over, refined again with
  residuals in twice the precision (``refine``) until a correction is at rounding level. Time and memory
  are linear in ``M``; there is no Python loop over segments. The rows ``lambda_k`` are each segment's
  cost factor, so the cost itself comes out accurate even where it is far below the segments' size.
* ``method="cvxpy"`` hands the same reduced problem to cvxpy and the Clarabel interior-point solver,
  with speed and acceleration bounds at sample times and a spherical keep-out zone (sequential
  convex programming) as linear inequalities in the same unknowns, so that waypoints are still hit
  by construction. Orders above ``2r - 1`` add per-segment "bubble" polynomials (zero with their
  first ``r - 1`` derivatives at both ends, orthonormal in the cost); orders below add linear
  degree constraints. Clarabel alone loses accuracy on spread durations, so its answer is
  *polished* as OSQP does: its active inequalities are taken as equalities and the resulting KKT
  system is solved directly (sparse LU, iterative refinement, then refinement with residuals in twice the
  precision), and the result is accepted only if it satisfies every inequality with non-negative
  multipliers.

After every solve the answer is checked, and refused with a ``ValueError`` rather than returned
wrong: waypoints, continuity, end conditions (and degree constraints), the optimality conditions
(derivatives ``r..2r-2`` continuous and the natural conditions at free ends, where they apply), the
backward error of the linear system, and the inequalities at their samples. Accuracy against an
exact rational reference is tested to 1e-9 (measured ~1e-12) for durations spread up to
:data:`MAX_SPREAD`; beyond that a call is refused.

Each segment is evaluated from the nearer of its two ends (a Taylor expansion about each), so that a
long segment next to a short one keeps its precision at both ends.

Units: whatever the waypoints are in (mm in ``kin``) and seconds.

Modules
-------
``options`` (options, limits, tolerances), ``problem`` (the inputs, checked and scaled), ``cost`` (the exact
Hermite tables and :func:`snap_matrix`), ``result`` (:class:`MinSnapTrajectory`, :class:`SolveReport`), ``verify``
(the checks of every answer), ``fast`` (the linear-time banded solver), ``refine`` (refinement with residuals in
twice the precision, for both solvers), ``qp`` (the cvxpy QP and its polish), ``solve`` (:func:`min_snap`),
``qp_matrices`` (Eq. 50 literally) and ``allocation`` (:func:`allocate_times`).
"""

from .allocation import allocate_times
from .cost import snap_matrix
from .options import (
    ACCURACY,
    ACTIVE_DUAL,
    ACTIVE_SLACK,
    ALLOCATION_GTOL,
    ALLOCATION_MAX_ITER,
    ALLOCATION_SPREAD,
    ALLOCATION_TARGET,
    BACKWARD_ERROR_TOL,
    CONSTRAINT_TOL,
    DERIVATIVES,
    FEASIBILITY_SLACK,
    FLOAT_EXPONENT_LIMIT,
    INEQUALITY_TOL,
    KEEP_OUT_ON_AXIS,
    KEEP_OUT_VERTICAL,
    MAX_ORDER,
    MAX_QP_ROWS,
    MAX_QP_UNKNOWNS,
    MAX_REFINEMENT_STEPS,
    MAX_SEGMENTS,
    MAX_SPREAD,
    MAX_UNPOLISHED_SPREAD,
    OPTIMALITY_TOL,
    QP_MAX_ITER,
    QP_TOL,
    QP_TOL_INEQUALITY,
    REFINEMENT_TARGET,
    SCP_ROUNDS,
    WAYPOINT_TOL,
    Allocation,
    Derivative,
    Method,
)
from .qp_matrices import QPMatrices, qp_matrices
from .result import MinSnapTrajectory, SolveReport
from .solve import min_snap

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
