"""Minimum snap: the QP in the same unknowns, with bounds and a keep-out sphere (cvxpy, Clarabel, polish)."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, finite_scalar
from ..ppoly import falling_factorial
from .cost import _tables
from .options import (
    _TINY,
    ACTIVE_DUAL,
    ACTIVE_SLACK,
    BACKWARD_ERROR_TOL,
    FEASIBILITY_SLACK,
    INEQUALITY_TOL,
    KEEP_OUT_ON_AXIS,
    KEEP_OUT_VERTICAL,
    LOOSE_BOUND,
    MAX_QP_ROWS,
    MAX_QP_UNKNOWNS,
    MAX_REFINEMENT_STEPS,
    MAX_UNPOLISHED_SPREAD,
    QP_MAX_ITER,
    QP_TOL,
    QP_TOL_INEQUALITY,
    REFINEMENT_TARGET,
    SCP_ROUNDS,
    _short,
    _Sparse,
)
from .problem import _Inputs, _scale, _Scaled, _taylor
from .refine import MAX_EXTENDED_STEPS, backward_error, refine_extended, sparse_residual
from .result import MinSnapTrajectory
from .verify import _natural, _verified

if TYPE_CHECKING:  # pragma: no cover
    pass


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
    """A speed or acceleration bound: one positive number, or one per axis, shape (D,)."""
    b = finite_array(value, name, ndim=(0, 1))
    if b.ndim == 1 and b.shape != (D,):
        raise ValueError(f"{name} must be a number or have shape ({D},), one bound per axis; got shape {b.shape}")
    b = np.broadcast_to(b, (D,)).astype(float)
    if np.any(b <= 0):
        raise ValueError(f"{name} must be positive, got {b.tolist()}")
    return b


def _keep_out(value: Any, D: int) -> tuple[NDArray[np.float64], float]:
    """The keep-out sphere ``(centre, radius)``: a centre of D coordinates and a positive radius (mm)."""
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
        with np.errstate(over="ignore"):  # a bound beyond the floating-point range: an infinite row, left out
            bn = b * S.Tref**nu / S.L  # the bound in nondimensional units
        big = np.maximum(abs(E).max(axis=1).toarray().ravel(), _TINY)
        Es = sps.diags(1.0 / big) @ E
        for sign in (1.0, -1.0):
            mats.append(_stack_dims(sign * Es, D))
            with np.errstate(over="ignore", invalid="ignore"):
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

    Refined in working precision to a componentwise backward error at rounding level, then with residuals in
    twice the precision (:func:`_refine_kkt`). Returns vec(z) (nz D,), the multipliers of ``rows``, each
    segment's nondimensional cost, refinement steps (both kinds) and the backward error.
    """
    D = qp.S.inp.W.shape[1]
    G = _stack_dims(qp.cost[0], D)
    g = qp.cost[1].T.ravel()
    C: _Sparse = sps.vstack([_stack_dims(qp.equality[0], D), rows], format="csr")
    d = np.concatenate([qp.equality[1].T.ravel(), rhs])
    nr, nz, ne = G.shape[0], G.shape[1], C.shape[0]
    K = sps.bmat([[-sps.eye(nr), G, None], [G.T, None, C.T], [None, C, sps.csr_matrix((ne, ne))]], format="csc")
    b = np.concatenate([g, np.zeros(nz), d])
    singular = ValueError(
        "the constraints do not determine the trajectory (the KKT system is singular): the "
        "order is too low for them, or active bounds conflict"
    )
    if ne > nz:  # more equalities than unknowns: singular, and SuperLU's BLAS calls print errors on it
        raise singular
    try:
        lu = spla.splu(K, permc_spec="MMD_AT_PLUS_A")  # a symmetric ordering keeps the pivots of the band
    except RuntimeError as exc:
        raise singular from exc
    y = lu.solve(b)
    absK = abs(K)
    steps, berr = 0, np.inf
    for steps in range(MAX_REFINEMENT_STEPS + 1):
        res = b - K @ y
        berr = backward_error([(res, absK @ np.abs(y) + np.abs(b))])
        if berr <= REFINEMENT_TARGET or steps == MAX_REFINEMENT_STEPS:
            break
        y = y + lu.solve(res)
    y, more = _refine_kkt(K, lu, b, y, slice(nr, nr + nz))
    if more:
        berr = backward_error([(b - K @ y, absK @ np.abs(y) + np.abs(b))])
    steps += more
    if not np.all(np.isfinite(y)) or not berr <= BACKWARD_ERROR_TOL:
        raise ValueError(
            f"the KKT system of the QP was solved only to a backward error of {berr:.1e} (limit "
            f"{BACKWARD_ERROR_TOL:.0e}) for durations spread over a ratio of {qp.S.spread:.3g}"
        )
    lam = y[:nr].reshape(D, len(qp.S.Tn), -1)
    costs = np.sum(lam**2, axis=(0, 2))
    return y[nr : nr + nz], y[nr + nz + qp.equality[0].shape[0] * D :], costs, steps, berr


def _refine_kkt(
    K: _Sparse, lu: Any, b: NDArray[np.float64], y: NDArray[np.float64], unknowns: slice
) -> tuple[NDArray[np.float64], int]:
    """Refine the KKT solve with residuals in twice the precision: (y, steps).

    Steps are taken until a correction of ``y[unknowns]`` (the QP's unknowns) is at rounding level.
    A backward error at rounding level leaves the polished answer about ``eps cond`` off (2.0e-9 of the natural
    scale in the crackle's derivatives at a duration spread of 1e5); these residuals, of ``K`` as stored, take
    it to the rounding of that system's solution.
    """
    rest = np.ones(len(y), dtype=bool)
    rest[unknowns] = False

    def split(v: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return v[unknowns], v[rest]

    def join(answer: NDArray[np.float64], others: NDArray[np.float64]) -> NDArray[np.float64]:
        v = np.empty(len(y))
        v[unknowns], v[rest] = answer, others
        return v

    def residuals(answer: NDArray[np.float64], others: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...] | None:
        res = sparse_residual(K, join(answer, others), b)
        return None if res is None else split(res)

    (answer, others), steps = refine_extended(
        residuals, lambda ra, ro: split(lu.solve(join(ra, ro))), split(y), MAX_EXTENDED_STEPS
    )
    return join(answer, others), steps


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
    """``method="cvxpy"``: the QP in the waypoint derivatives, with bounds and a keep-out sphere (Eq. 50).

    The speed and acceleration bounds at ``samples`` times per segment and the sphere (by sequential convex
    programming) are linear inequalities in the same unknowns as the fast solver's, so the waypoints are hit
    by construction. Clarabel's answer is polished (its active inequalities as equalities, the KKT system
    solved directly) and checked against every inequality and condition before it is returned.
    """
    bounds, sphere = _qp_limits_or_refuse(inp, max_speed, max_accel, keep_out, samples)
    S = _scale(inp)
    qp = _qp_structure(S)
    s = _samples(samples)
    if qp.size == 0:  # the conditions leave nothing free: one trajectory, feasible or not
        return _determined(qp, bounds, sphere, s, t_start)
    every = _bound_rows(qp, bounds, s)
    every = _rows(every, every.b < np.inf)  # a bound beyond the floating-point range binds nothing
    loose = every.b > LOOSE_BOUND  # rows that far from binding only spoil the solver's scaling: left out
    z, duals, status, ineq, rounds = _solve_bounded(qp, _rows(every, ~loose), sphere, s)
    left_out = _rows(every, loose)  # checked below with the others
    if np.any(left_out.A @ z.T.ravel() > left_out.b):  # one binds after all: solve with every row
        z, duals, status, ineq, rounds = _solve_bounded(qp, every, sphere, s)
        left_out = _rows(every, np.zeros(len(loose), dtype=bool))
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
    _inequalities_hold_or_refuse(_join(ineq, left_out), vec)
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


def _rows(ineq: _Inequalities, keep: NDArray[np.bool_]) -> _Inequalities:
    return _Inequalities(ineq.A[keep], ineq.b[keep], ineq.names, ineq.scale[keep])


def _solve_bounded(
    qp: _QP, ineq: _Inequalities, sphere: tuple[NDArray[np.float64], float] | None, s: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], str, _Inequalities, int]:
    """Clarabel on the bound rows, and on the keep-out sphere by sequential convex programming."""
    if sphere is None:
        z, duals, status = _solve_qp(qp, ineq)
        return z, duals, status, ineq, 0
    return _sequential_convex(qp, ineq, sphere, s)


def _qp_limits_or_refuse(
    inp: _Inputs, max_speed: ArrayLike | None, max_accel: ArrayLike | None, keep_out: Any, samples: int
) -> tuple[list[tuple[int, NDArray[np.float64], str]], tuple[NDArray[np.float64], float] | None]:
    """The bounds ``(derivative, bound, name)`` and the sphere, checked; refused above the QP's size limits."""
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
    return bounds, sphere


def _inequalities_hold_or_refuse(ineq: _Inequalities, vec: NDArray[np.float64]) -> None:
    """Refuse an answer that violates a bound or the keep-out zone at a sample by more than INEQUALITY_TOL."""
    if ineq.A.shape[0]:
        violation = float(np.max((ineq.A @ vec - ineq.b) / np.maximum(ineq.scale, _TINY)))
        if violation > INEQUALITY_TOL:
            raise ValueError(
                f"min_snap refused the QP's answer: it violates the {', '.join(sorted(set(ineq.names)))} "
                f"constraints by {violation:.1e} of their bound, above {INEQUALITY_TOL:.0e}"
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
