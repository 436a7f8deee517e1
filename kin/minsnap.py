r"""Minimum-snap trajectories (report Part III, Eqs. 48-55).

``M`` polynomial segments through ``M + 1`` waypoints in ``D`` dimensions,
segment ``k`` of order ``n`` in its own local time ``0 <= tau <= T_k``. The
start and end derivatives 1..k are given (rest by default, k = 3), interior
derivatives 1..3 are continuous, and the cost is the summed integral of the
squared 4th derivative (snap), Eq. 48.

Two solvers give the same trajectory:

* ``method="cvxpy"`` writes Eq. 50 literally, ``min a^T Q a`` subject to
  ``A_eq a = d_eq``, in the coefficients of every segment expressed in
  *normalised* time ``s = tau / T_k`` (so that long and short segments have
  coefficients of the same size), and solves it with cvxpy and the Clarabel
  interior-point solver. Bounds on speed and acceleration and a spherical
  keep-out zone can be added as inequality constraints.
* ``method="fast"`` (order 7) uses that a degree-7 segment is fixed by
  position, velocity, acceleration and jerk at its two ends (Hermite form).
  The unknowns are then the free derivatives at the waypoints, the cost is a
  quadratic form in them that couples only neighbouring waypoints, and its
  optimum solves a banded symmetric positive definite system
  (``scipy.linalg.solveh_banded``): time and memory linear in ``M``, no
  Python loop over segments. This is the reduced formulation of Richter, Bry
  and Roy (2013) and the banded structure exploited by MINCO (Wang et al. 2022).

Units: whatever the waypoints are in (mm here) and seconds.
"""

import time
import warnings
from math import factorial

import numpy as np
import scipy.linalg
import scipy.sparse as sps
import scipy.sparse.linalg  # noqa: F401  (sps.linalg)

from ._check import choice, finite_array
from .ppoly import PiecewisePolynomial, falling_factorial

__all__ = ["min_snap", "MinSnapTrajectory", "snap_matrix", "allocate_times"]


def snap_matrix(order, T=1.0):
    r"""Hessian ``Q`` of :math:`\int_0^T (p^{(4)})^2 dt` in the coefficients ``a_0..a_n`` (ascending).

    ``Q[i, j] = i!/(i-4)! j!/(j-4)! T^(i+j-7) / (i+j-7)`` for ``i, j >= 4``. Works
    for numbers and for sympy symbols ``T``.

    Examples
    --------
    >>> snap_matrix(5)[4:, 4:].tolist()        # the report's entries 576, 1440 / 2 and 4800 at T = 1
    [[576.0, 1440.0], [1440.0, 4800.0]]
    """
    numeric = isinstance(T, (int, float, np.floating))
    Q = np.zeros((order + 1, order + 1)) if numeric else [[0] * (order + 1) for _ in range(order + 1)]
    for i in range(4, order + 1):
        for j in range(4, order + 1):  # a small (n+1)^2 table, built once
            value = factorial(i) // factorial(i - 4) * factorial(j) // factorial(j - 4) * T ** (i + j - 7) / (i + j - 7)
            if numeric:
                Q[i, j] = value
            else:
                Q[i][j] = value
    return Q


def _derivative_rows(order, r, s):
    """Row vector that evaluates the r-th derivative (in s) of sum_j c_j s^j at s (0 or 1)."""
    j = np.arange(order + 1)
    return falling_factorial(j, r) * (float(s) ** np.maximum(j - r, 0))


class MinSnapTrajectory(PiecewisePolynomial):
    """A piecewise polynomial from :func:`min_snap`, with its cost and solver report.

    Attributes
    ----------
    coefficients : ndarray, shape (M, order + 1, D)
        Ascending powers of local time (s).
    durations : ndarray, shape (M,)
    normalised : ndarray, shape (M, order + 1, D)
        The same segments in normalised time ``s = tau / T_k``.
    info : dict
        ``method``, ``residual`` (largest constraint violation relative to the
        waypoint scale), ``status`` and ``solve_time`` where available.
    """

    def __init__(self, normalised, durations, info):
        T = np.asarray(durations, float)
        j = np.arange(normalised.shape[1])
        super().__init__(normalised / T[:, None, None] ** j[None, :, None], T)
        self.normalised = normalised
        self.info = info

    def snap_cost(self):
        r"""The objective of Eq. 48, :math:`\sum_k \int_0^{T_k} \lVert p_k^{(4)} \rVert^2 d\tau`, all dimensions."""
        Q = snap_matrix(self.order)
        w = self.durations ** -7.0
        return float(np.einsum("k,kid,ij,kjd->", w, self.normalised, Q, self.normalised))

    def jumps(self, nu):
        """Jump of the ``nu``-th derivative at each interior waypoint, shape (M - 1, D)."""
        c = self.normalised
        T = self.durations
        end = np.einsum("j,kjd->kd", _derivative_rows(self.order, nu, 1.0), c[:-1]) / T[:-1, None] ** nu
        start = np.einsum("j,kjd->kd", _derivative_rows(self.order, nu, 0.0), c[1:]) / T[1:, None] ** nu
        return start - end


def _inputs(waypoints, durations, start, end, order):
    W = finite_array(waypoints, "waypoints", ndim=(1, 2))
    W = W[:, None] if W.ndim == 1 else W
    if len(W) < 2:
        raise ValueError(f"min_snap needs at least 2 waypoints, got {len(W)}")
    M, D = len(W) - 1, W.shape[1]
    T = finite_array(durations, "durations", ndim=(0, 1))
    T = np.full(M, float(T)) if T.ndim == 0 else T
    if T.shape != (M,):
        raise ValueError(f"durations must have shape ({M},) for {M + 1} waypoints, got {T.shape}")
    if np.any(T <= 0):
        k = int(np.argmax(T <= 0))
        raise ValueError(f"durations must be positive: segment {k} has duration {T[k]:g} s")
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 4:
        raise ValueError(f"order must be an integer >= 4 (the cost is the 4th derivative), got {order!r}")
    ends = []
    for value, name in ((start, "start"), (end, "end")):
        v = np.zeros((3, D)) if value is None else finite_array(value, name, ndim=(1, 2))
        v = v[:, None] if v.ndim == 1 and D == 1 else v
        if v.ndim != 2 or v.shape[1] != D or not 0 <= v.shape[0] <= 3:
            raise ValueError(f"{name} must have shape (k, {D}) with k <= 3 derivatives, got {np.shape(value)}")
        ends.append(v)
    # unknowns per segment n + 1; equations: 2 positions per segment, 3 continuity per interior waypoint, ends
    dof = M * (order + 1) - (2 * M + 3 * (M - 1) + len(ends[0]) + len(ends[1]))
    if dof < 0:
        raise ValueError(f"order {order} is too low for these constraints: {M} segment(s) of {order + 1} coefficients "
                         f"cannot meet {M * (order + 1) - dof} conditions (k = {len(ends[0])} at the start, "
                         f"{len(ends[1])} at the end); raise the order or give fewer end derivatives")
    return W, T, ends[0], ends[1]


def min_snap(waypoints, durations, order=7, start=None, end=None, method="auto", *, max_speed=None,
             max_accel=None, keep_out=None, samples_per_segment=20):
    """Minimum-snap piecewise polynomial through waypoints (Eq. 48).

    Parameters
    ----------
    waypoints : array_like, shape (M + 1, D) or (M + 1,)
        Positions (mm); a 1-D list is one dimension.
    durations : array_like, shape (M,) or float
        Segment durations (s), positive.
    order : int
        Polynomial order n of every segment (default 7).
    start, end : array_like, shape (k, D), optional
        Derivatives 1..k (velocity, acceleration, jerk; k <= 3) at the first and
        last waypoint. ``None`` means rest: zeros with k = 3.
    method : {"auto", "fast", "cvxpy"}
        ``"auto"`` is ``"fast"`` without inequality constraints, else ``"cvxpy"``.
    max_speed, max_accel : float or array_like, shape (D,), optional
        Bounds on ``|p'|`` and ``|p''|`` per axis, imposed at
        ``samples_per_segment`` times along every segment (cvxpy only).
    keep_out : (centre, radius), optional
        A sphere (mm) that the samples must stay out of, linearised as the
        half-spaces tangent to it facing the unconstrained solution (cvxpy only).
    samples_per_segment : int
        Sample times per segment for the inequality constraints.

    Returns
    -------
    MinSnapTrajectory

    Raises
    ------
    ValueError
        For fewer than 2 waypoints, non-positive durations, mismatched shapes,
        NaN, an order too low for the constraints, a method that cannot take
        the problem, infeasible bounds (naming the constraint), or a solver
        that does not report an optimal solution.

    Examples
    --------
    >>> traj = min_snap([[0.0], [1.0]], [1.0], order=5, start=[[1.0], [0.0]], end=[[0.0], [0.0]], method="cvxpy")
    >>> traj.coefficients[0, ::-1, 0].round(6).tolist()          # the report's a* = [3, -7, 4, 0, 1, 0]
    [3.0, -7.0, 4.0, 0.0, 1.0, 0.0]
    >>> fast = min_snap([[0, 0], [1, 2], [3, 1]], [1.0, 2.0])     # order 7, rest at both ends
    >>> fast.coefficients.shape, fast.info["method"]
    ((2, 8, 2), 'fast')
    """
    choice(method, "method", ("auto", "fast", "cvxpy"))
    W, T, v0, v1 = _inputs(waypoints, durations, start, end, order)
    inequalities = max_speed is not None or max_accel is not None or keep_out is not None
    if method == "auto":
        method = "cvxpy" if inequalities else "fast"
    if method == "fast":
        if inequalities:
            raise ValueError('bounds and keep-out zones need a QP solver: use method="cvxpy"')
        if order != 7:
            raise ValueError(f'method="fast" solves order 7 (position to jerk at both ends of each segment); '
                             f'for order {order} use method="cvxpy"')
        return _fast(W, T, v0, v1)
    return _cvxpy(W, T, v0, v1, order, max_speed, max_accel, keep_out, samples_per_segment)


# ----------------------------------------------------------------------------- fast (order 7)
def _fast(W, T, v0, v1):
    """Order 7 through the optimality conditions, a banded square system (MINCO, Wang et al. 2022).

    The minimum-snap optimum is the piecewise degree-7 polynomial that meets the
    waypoints, has derivatives 1..6 continuous at every interior waypoint
    (integrating the cost by parts leaves no other stationary point), and
    meets the given end derivatives, with ``p^(7-r) = 0`` for every end
    derivative ``r <= 3`` left free. That is 8 equations per segment for its 8
    coefficients: a banded system, assembled without a loop over segments and
    solved by LU with partial pivoting in O(M). Coefficients are in normalised
    time, and each row is scaled to a largest entry of 1, so that durations
    spread over [0.02, 50] s lose no segment's information to rounding.
    """
    t_start = time.perf_counter()
    M, D = W.shape[0] - 1, W.shape[1]
    n = 8
    at0 = np.array([_derivative_rows(7, r, 0.0) for r in range(7)])   # (7, 8): derivative r at s = 0
    at1 = np.array([_derivative_rows(7, r, 1.0) for r in range(7)])   # at s = 1
    half = 7                                                          # rows reach at most 7 columns either way
    ab = np.zeros((2 * half + 1, n * M))                              # LAPACK band storage: ab[half + i - j, j]
    rhs = np.zeros((n * M, D))

    def put(row, col, value):
        """Scatter entries A[row, col] = value (broadcast arrays) into the band storage."""
        row, col, value = np.broadcast_arrays(row, col, value)
        ab[half + row - col, col] = value

    # start: position, the given derivatives, and p^(7-r)(0) = 0 for each free derivative r
    start_orders = [0] + [r for r in range(1, 4) if r <= len(v0)] + [7 - r for r in range(1, 4) if r > len(v0)]
    for i, r in enumerate(start_orders):  # four rows; derivative r at s = 0 touches coefficient r only
        put(i, r, at0[r, r])
    rhs[0] = W[0]
    rhs[1:1 + len(v0)] = v0 * T[0] ** np.arange(1, len(v0) + 1)[:, None]
    if M > 1:
        k = np.arange(M - 1)[:, None]                                 # interior node between segments k, k + 1
        base = 4 + 8 * k                                              # its first row
        j = np.arange(n)[None, :]
        put(base, 8 * k + j, at1[0][None, :])                         # p_k(1) = w_{k+1}
        for r in range(1, 7):  # continuity of derivative r, every node at once; T_k^r p_k^(r)(T_k) = T_k^r p_k+1^(r)(0)
            ratio = (T[:-1, None] / T[1:, None]) ** r * at0[r, r]
            scale = np.maximum(at1[r].max(), ratio)                   # each row's largest entry becomes 1
            put(base + r, 8 * k + j[:, r:], at1[r][None, r:] / scale)
            put(base + r, 8 * (k + 1) + r, -ratio / scale)
        put(base + 7, 8 * (k + 1), 1.0)                               # p_{k+1}(0) = w_{k+1}
        rhs[base[:, 0]] = W[1:-1]
        rhs[base[:, 0] + 7] = W[1:-1]
    end_orders = [0] + [r for r in range(1, 4) if r <= len(v1)] + [7 - r for r in range(1, 4) if r > len(v1)]
    last = n * M - 4
    for i, r in enumerate(end_orders):
        scale = at1[r].max()
        put(last + i, 8 * (M - 1) + np.arange(r, n), at1[r, r:] / scale)
        if 1 <= r <= len(v1):
            rhs[last + i] = v1[r - 1] * T[-1] ** r / scale
    rhs[last] = W[-1]
    used = np.flatnonzero(np.any(ab != 0, axis=1))                  # keep only the occupied diagonals
    ab = ab[used[0]:used[-1] + 1]
    lower, upper = int(used[-1] - half), int(half - used[0])
    try:
        coef = scipy.linalg.solve_banded((lower, upper), ab, rhs, check_finite=False)
    except np.linalg.LinAlgError as exc:  # pragma: no cover - the optimality system is regular
        raise ValueError(f"the minimum-snap optimality system is singular: {exc}") from exc
    traj = MinSnapTrajectory(coef.reshape(M, n, D), T, {"method": "fast"})
    traj.info.update(residual=_residual(traj, W, v0, v1), status="optimal", solve_time=time.perf_counter() - t_start,
                     bandwidth=(lower, upper))
    return traj


def _residual(traj, W, v0, v1):
    """Largest violation of the equality constraints, relative to the waypoint scale."""
    c, T, n = traj.normalised, traj.durations, traj.order
    scale = max(float(np.max(np.abs(W))), float(np.max(np.ptp(W, axis=0))), 1e-300)
    start_pos = c[:, 0] - W[:-1]
    end_pos = np.einsum("j,kjd->kd", _derivative_rows(n, 0, 1.0), c) - W[1:]
    worst = max(np.abs(start_pos).max(), np.abs(end_pos).max())
    if len(T) > 1:
        local = np.minimum(T[:-1], T[1:])[:, None]                   # each node's own time scale
        for r in range(1, 4):
            worst = max(worst, np.abs(traj.jumps(r) * local**r).max())
    for r, value in enumerate(v0, start=1):
        worst = max(worst, np.abs(_derivative_rows(n, r, 0.0) @ c[0] / T[0] ** r - value).max() * T[0] ** r)
    for r, value in enumerate(v1, start=1):
        worst = max(worst, np.abs(_derivative_rows(n, r, 1.0) @ c[-1] / T[-1] ** r - value).max() * T[-1] ** r)
    return float(worst / scale)


# ----------------------------------------------------------------------------- cvxpy (Eq. 50)
def qp_matrices(W, T, v0, v1, order):
    """Eq. 50 in normalised coefficients: ``Q`` (block diagonal) and ``A_eq a = d_eq``, all sparse.

    Returns
    -------
    Q : scipy.sparse matrix, shape (M (n + 1), M (n + 1))
        ``sum_k T_k^-7 c_k^T Qbar c_k``.
    A_eq : scipy.sparse matrix, shape (rows, M (n + 1))
    d_eq : ndarray, shape (rows, D)
        Every row scaled so that its largest coefficient is 1.
    """
    M, D = W.shape[0] - 1, W.shape[1]
    m = order + 1
    Q = sps.kron(sps.diags(T**-7.0), snap_matrix(order), format="csr")    # block diagonal, T_k^-7 Qbar
    at0 = np.array([_derivative_rows(order, r, 0.0) for r in range(4)])
    at1 = np.array([_derivative_rows(order, r, 1.0) for r in range(4)])
    j = np.arange(m)
    blocks = []                                                       # (rows, cols, values, right-hand sides)

    def add(n_rows, block, left, value, right_block=None, right=None):
        """n_rows constraint rows: left (n_rows, m) on segment `block`, optional right on `right_block`."""
        r = np.arange(n_rows)[:, None]
        rr, cc, vv = [np.broadcast_to(r, left.shape)], [block[:, None] * m + j], [left]
        if right is not None:
            rr.append(np.broadcast_to(r, right.shape))
            cc.append(right_block[:, None] * m + j)
            vv.append(right)
        big = np.max(np.abs(np.concatenate(vv, axis=1)), axis=1)     # each row scaled to a largest entry of 1
        blocks.append(([x.ravel() for x in rr], [x.ravel() for x in cc], [(x / big[:, None]).ravel() for x in vv],
                       np.asarray(value, float).reshape(n_rows, D) / big[:, None]))

    k = np.arange(M)
    add(M, k, np.tile(at0[0], (M, 1)), W[:-1])                        # p_k(0) = w_k
    add(M, k, np.tile(at1[0], (M, 1)), W[1:])                         # p_k(1) = w_{k+1}
    if len(v0):
        r = np.arange(1, len(v0) + 1)
        add(len(v0), np.zeros(len(v0), int), at0[r], v0 * T[0] ** r[:, None])
    if len(v1):
        r = np.arange(1, len(v1) + 1)
        add(len(v1), np.full(len(v1), M - 1), at1[r], v1 * T[-1] ** r[:, None])
    if M > 1:
        kk = np.repeat(np.arange(M - 1), 3)
        r = np.tile(np.arange(1, 4), M - 1)
        ratio = (T[kk] / T[kk + 1]) ** r
        add(3 * (M - 1), kk, at1[r], np.zeros((3 * (M - 1), D)), kk + 1, -ratio[:, None] * at0[r])
    rows, cols, vals, rhs, offset = [], [], [], [], 0
    for rr, cc, vv, d in blocks:  # the five kinds of rows, each already vectorised
        rows += [x + offset for x in rr]
        cols += cc
        vals += vv
        rhs.append(d)
        offset += len(d)
    A = sps.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(offset, M * m))
    A.eliminate_zeros()
    return Q, A, np.concatenate(rhs)


def _cvxpy(W, T, v0, v1, order, max_speed, max_accel, keep_out, samples):
    import cvxpy as cp

    t_start = time.perf_counter()
    M, D = W.shape[0] - 1, W.shape[1]
    m = order + 1
    _, A, d = qp_matrices(W, T, v0, v1, order)  # Q enters through its factor F below
    # Scale the problem: with a = sigma_k z_k, sigma_k = (T_k / T_min)^3.5, every segment's snap weight
    # T_k^-7 becomes the same, so the objective is sum_k z_k^T Qbar z_k (up to T_min^-7) whatever the durations.
    evals, evecs = np.linalg.eigh(snap_matrix(order))
    keep = evals > 1e-12 * evals.max()
    Rbar = np.sqrt(evals[keep])[:, None] * evecs[:, keep].T
    sigma = (T / T.min()) ** 3.5
    Sg = sps.diags(np.repeat(sigma, m))
    F = sps.kron(sps.eye(M), Rbar, format="csr")
    A = A @ Sg
    big = abs(A).max(axis=1).toarray().ravel()                       # row equilibration after the scaling
    A = sps.diags(1.0 / big) @ A
    d = d / big[:, None]
    z = cp.Variable((M * m, D))
    x = Sg @ z
    constraints = [A @ z == d]
    names = ["equality"]
    if max_speed is not None or max_accel is not None or keep_out is not None:
        s = (np.arange(samples) + 0.5) / samples
        for r, bound, name in ((1, max_speed, "speed"), (2, max_accel, "acceleration")):
            if bound is None:
                continue
            b = np.broadcast_to(finite_array(bound, f"max_{name}"), (D,))
            if np.any(b <= 0):
                raise ValueError(f"max_{name} must be positive, got {b}")
            E = _evaluation_matrix(order, r, s, T, M)           # physical r-th derivative at the samples
            need = np.abs(np.diff(W, axis=0)) / T[:, None] if r == 1 else None
            if need is not None and np.any(need > b * (1 + 1e-12)):
                k, dim = np.argwhere(need > b)[0]
                raise ValueError(f"max_speed is infeasible: segment {k} needs an average speed of {need[k, dim]:.4g} "
                                 f"along axis {dim}, above the bound {b[dim]:.4g}")
            constraints += [E @ x <= b[None, :], -(E @ x) <= b[None, :]]
            names += [name, name]
        if keep_out is not None:
            centre, radius = keep_out
            c = finite_array(centre, "keep_out centre", last=D, ndim=(1,))
            rad = float(finite_array(radius, "keep_out radius"))
            E0 = _evaluation_matrix(order, 0, s, T, M)
            E1 = _evaluation_matrix(order, 1, s, T, M)
            names.append("keep-out sphere")
    # tolerances: equality-only problems reach 1e-12; with inequalities 1e-8, where interior-point methods stall
    tol = 1e-12 if len(names) == 1 else 1e-8

    def solve(extra):
        problem = cp.Problem(cp.Minimize(cp.sum_squares(F @ z)), constraints + extra)
        try:
            with warnings.catch_warnings():  # the status is checked below; cvxpy's warning would only repeat it
                warnings.simplefilter("ignore", UserWarning)
                problem.solve(solver=cp.CLARABEL, tol_gap_abs=tol, tol_gap_rel=tol, tol_feas=tol, max_iter=400)
        except cp.error.SolverError as exc:
            raise ValueError(f"the QP solver failed: {exc}") from exc
        if problem.status in ("infeasible", "infeasible_inaccurate"):
            raise ValueError("the minimum-snap QP is infeasible: no trajectory meets the "
                             + ", ".join(sorted(set(names[1:]))) + " constraints together with the waypoints")
        if problem.status != "optimal":
            raise ValueError(f"the QP solver did not report an optimal solution (status: {problem.status})")
        return problem

    if keep_out is None:
        problem = solve([])
    else:
        # Sequential convex programming: linearise the sphere as the tangent half-space facing each sample of the
        # current path, solve, and linearise again about the result (three rounds). A sample inside the sphere is
        # pushed sideways, perpendicular to the path (over the top when the path runs through the centre).
        nominal = min_snap(W, T, order=7, start=v0, end=v1, method="fast")
        t_glob = (np.concatenate([[0.0], np.cumsum(T)])[:-1, None] + s[None, :] * T[:, None]).ravel()
        p_nom, v_nom = nominal(t_glob), nominal(t_glob, 1)
        for _ in range(3):  # a fixed number of linearisation rounds
            normal = _keep_out_normals(p_nom - c, v_nom, rad)
            problem = solve([cp.sum(cp.multiply(normal, E0 @ x), axis=1) >= normal @ c + rad])
            p_nom, v_nom = E0 @ (Sg @ z.value), E1 @ (Sg @ z.value)
    a = np.asarray(Sg @ z.value)
    info = {"method": "cvxpy"}
    if len(names) == 1:
        # Polish (as OSQP does): the interior-point answer meets A a = d only to the solver's tolerance in
        # the scaled rows, 1e-5 relative when durations differ 1000-fold; one least-norm correction onto
        # the equality constraints brings that to rounding level and moves the cost by far less than its
        # own tolerance. Not applied with inequality constraints, which it could cross.
        A0, d0 = sps.diags(big) @ A @ sps.diags(1.0 / np.repeat(sigma, m)), d * big[:, None]
        info["residual_before_polish"] = float(np.abs(A0 @ a - d0).max())
        a = a + A0.T @ sps.linalg.spsolve((A0 @ A0.T).tocsc(), d0 - A0 @ a).reshape(len(d0), D)
    normalised = a.reshape(M, m, D)
    traj = MinSnapTrajectory(normalised, T, info)
    traj.info.update(residual=_residual(traj, W, v0, v1), status=problem.status,
                     solve_time=time.perf_counter() - t_start)
    return traj


def _keep_out_normals(offset, velocity, radius):
    """Unit normals of the tangent half-spaces for samples at ``offset`` from a sphere's centre, shape (K, D)."""
    D = offset.shape[1]
    length = np.linalg.norm(offset, axis=1, keepdims=True)
    tangent = velocity / np.maximum(np.linalg.norm(velocity, axis=1, keepdims=True), 1e-300)
    side = offset - np.sum(offset * tangent, axis=1, keepdims=True) * tangent
    up = np.eye(D)[-1] - tangent * tangent[:, -1:]                     # "over the top": +z made perpendicular
    up = np.where(np.linalg.norm(up, axis=1, keepdims=True) > 1e-9, up, np.eye(D)[0])
    side = np.where(np.linalg.norm(side, axis=1, keepdims=True) > 1e-6 * radius, side, up)
    n = np.where(length >= radius, offset, side)                       # outside: radial; inside: sideways
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def _evaluation_matrix(order, r, s, T, M):
    """Sparse matrix giving the physical r-th derivative at normalised sample times s of every segment."""
    m = order + 1
    j = np.arange(m)
    base = falling_factorial(j, r)[None, :] * s[:, None] ** np.maximum(j - r, 0)[None, :]   # (samples, m)
    return sps.kron(sps.diags(T ** -float(r)), base, format="csr")


# ----------------------------------------------------------------------------- time allocation
def allocate_times(waypoints, total, method="equal", *, order=7, start=None, end=None):
    """Segment durations (s) summing to ``total``.

    Parameters
    ----------
    waypoints : array_like, shape (M + 1, D)
    total : float
        Total time (s).
    method : {"equal", "distance", "optimal"}
        Equal durations; proportional to the segment lengths; or those that
        minimise the snap cost for the fixed total (gradient descent on the
        durations as in Richter et al., here quasi-Newton on log-durations with
        the fast solver, the sum held fixed by a softmax).

    Returns
    -------
    ndarray, shape (M,)

    Examples
    --------
    >>> allocate_times([[0, 0], [3, 4], [3, 5]], 6.0, "distance").round(6).tolist()
    [5.0, 1.0]
    """
    choice(method, "method", ("equal", "distance", "optimal"))
    W = finite_array(waypoints, "waypoints", ndim=(1, 2))
    W = W[:, None] if W.ndim == 1 else W
    total = float(finite_array(total, "total"))
    if total <= 0:
        raise ValueError(f"total time must be positive, got {total:g} s")
    M = len(W) - 1
    if M < 1:
        raise ValueError(f"allocate_times needs at least 2 waypoints, got {len(W)}")
    lengths = np.linalg.norm(np.diff(W, axis=0), axis=1)
    if method == "equal" or M == 1:
        return np.full(M, total / M)
    if np.any(lengths <= 0):
        raise ValueError("a segment of zero length cannot get a distance-based duration")
    dist = total * lengths / lengths.sum()
    if method == "distance":
        return dist
    from scipy.optimize import minimize

    def durations(z):
        e = np.exp(z - z.max())
        return total * e / e.sum()

    def cost(z):
        return np.log(min_snap(W, durations(z), order=order, start=start, end=end, method="fast").snap_cost())

    result = minimize(cost, np.log(dist), method="BFGS", options={"gtol": 1e-8, "maxiter": 200})
    return durations(result.x)
