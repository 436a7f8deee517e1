"""Minimum snap against an exact rational reference (python-flint), for durations spread up to MAX_SPREAD.

The reference is written here, independently of kin: the KKT system of Eq. 50 in the local-time
monomial coefficients of every segment (positions at both ends, continuity of derivatives 1..r-1,
end derivatives; cost matrix 2 Q), with the float inputs converted exactly to rationals and solved
exactly. What is compared, each relative to the segment's own size ``S_k`` (its step, or the largest
excursion of the exact trajectory from its start waypoint):

* the trajectory at 11 times per segment (evaluated from the nearer break, as ``traj`` does);
* derivatives 1..2r-2 at both ends of every segment (the continuous ones), relative to
  ``S_k nu! / T_k^nu``, and the jumps of those derivatives at the waypoints;
* the cost (relative), and the waypoints (exactly, by construction).
"""

from fractions import Fraction
from math import factorial

import numpy as np
import pytest

import kin.minsnap as ms
import kin.minsnap.fast as ms_fast
import kin.minsnap.qp as ms_qp
import kin.minsnap.refine as ms_refine
from kin.minsnap import MAX_SPREAD, min_snap
from kin.ppoly import PiecewisePolynomial

from .minsnap_reference import ACCURACY, cost, errors, evaluate, exact, ff, kkt_solution
from .minsnap_reference import q as rational

#: The accuracy promised for durations spread up to MAX_SPREAD (measured: about 1e-12).


def durations(pattern, spread, M, rng):
    if pattern == "long-short":
        logs = np.where(np.arange(M) % 2 == 0, np.log10(spread), 0.0)
    elif pattern == "short-long":
        logs = np.where(np.arange(M) % 2 == 0, 0.0, np.log10(spread))
    else:
        logs = rng.uniform(0.0, np.log10(spread), M)
        logs[0], logs[-1] = 0.0, np.log10(spread)
    return 10.0**logs


CASES = [
    (r, spread, pattern, method)
    for r in (2, 3, 4, 5)
    for spread in (1.0, 1e2, 1e4, MAX_SPREAD)
    for pattern in ("long-short", "short-long", "random")
    for method in ("fast", "cvxpy")
    if not (spread == 1.0 and pattern != "random")
]


@pytest.mark.parametrize("r, spread, pattern, method", CASES)
def test_agrees_with_exact_reference(r, spread, pattern, method):
    rng = np.random.default_rng([r, int(np.log10(spread)), len(pattern), len(method)])
    M, D = int(rng.integers(3, 7)), int(rng.integers(1, 3))
    W = rng.normal(0.0, 100.0, (M + 1, D))
    T = durations(pattern, spread, M, rng)
    k0, k1 = int(rng.integers(0, r)), int(rng.integers(0, r))
    if M + 1 + k0 + k1 <= r:  # else a global polynomial of degree < r fits: zero cost, nothing to compare
        k0 = r - 1
    v0, v1 = rng.normal(0.0, 30.0, (k0, D)), rng.normal(0.0, 30.0, (k1, D))
    traj = min_snap(W, T, start=v0, end=v1, derivative=r, method=method)
    assert np.array_equal(traj(traj.breaks), W)  # the waypoints, exactly
    p, d, j, c = errors(traj, W, T, r, v0, v1)
    assert p <= ACCURACY and d <= ACCURACY and j <= ACCURACY and c <= ACCURACY, (p, d, j, c)
    assert traj.report.method == method and traj.report.spread == pytest.approx(T.max() / T.min())


@pytest.mark.parametrize("method", ["fast", "cvxpy"])
def test_issue_example_hits_its_waypoints(method):
    W = np.array([[0, 0, 0], [100, 50, 20], [200, -30, 60], [150, 80, 0]], float)
    T = np.array([1 / 300, 1.0, 300.0])
    traj = min_snap(W, T, method=method)
    assert np.array_equal(traj(traj.breaks), W)  # was off by 16.7 mm (cvxpy 26.3 mm)
    zero = np.zeros((3, 3))
    p, d, j, c = errors(traj, W, T, 4, zero, zero)
    assert max(p, d, j, c) <= ACCURACY


@pytest.mark.parametrize("method", ["fast", "cvxpy"])
def test_spread_beyond_the_verified_range_is_refused(method):
    W = [[0, 0, 0], [100, 50, 20], [200, -30, 60], [150, 80, 0]]
    with pytest.raises(ValueError, match=r"spread over a ratio of 1e\+12 .* above 1e\+06, .* accuracy of 1e-09"):
        min_snap(W, [1e-6, 1.0, 1e6], method=method)  # was off by 6e17 mm
    min_snap(W, [1.0, 1.0, MAX_SPREAD], method=method)  # the limit itself is accepted


STIFF = (np.array([[0.0, 10.0], [80.0, -40.0], [120.0, 30.0], [60.0, 90.0]]), np.array([1e4, 1.0, 1e4]))


def test_refinement_is_what_brings_the_backward_error_down(monkeypatch):
    W, T = STIFF
    traj = min_snap(W, T)
    assert traj.report.backward_error <= 2.5e-16 and traj.report.refinement_steps >= 1
    monkeypatch.setattr(ms_fast, "MAX_REFINEMENT_STEPS", 0)
    monkeypatch.setattr(ms_fast, "MAX_EXTENDED_STEPS", 0)  # the LU path's refinement in twice the precision too
    with pytest.raises(ValueError, match=r"solved only to a backward error of .* \(limit 1e-13\) .* ratio of 1e\+04"):
        min_snap(W, T)


def test_no_pivoting_where_the_normal_equations_suffice():
    # durations within a factor of 100: the banded Cholesky factor of the normal equations (half-width 2r - 3),
    # refined on the augmented system; without it the pivoted LU (half-width 2r - 2) would answer
    rng = np.random.default_rng(23)
    for r in (2, 3, 4, 5):
        W, T = rng.normal(0.0, 100.0, (7, 2)), rng.uniform(0.5, 50.0, 6)
        traj = min_snap(W, T, derivative=r)
        assert traj.report.bandwidth == 2 * r - 3, r
        zero = np.zeros((r - 1, 2))
        assert max(errors(traj, W, T, r, zero, zero)) <= ACCURACY


def test_ill_spread_durations_fall_back_to_the_pivoted_lu(monkeypatch):
    # a short segment between two 1e4 times longer ones: cond(H) ~ 5e13, refinement with the Cholesky
    # factor shrinks the backward error by only 0.02 a step, so the augmented system's LU takes over
    W, T = STIFF
    traj = min_snap(W, T)
    # one step in working precision, one with residuals in twice the precision (at rounding level at once)
    assert traj.report.bandwidth == 6 and traj.report.refinement_steps == 2
    zero = np.zeros((3, 2))
    assert max(errors(traj, W, T, 4, zero, zero)) <= ACCURACY
    stiffer = np.array([MAX_SPREAD, 1.0, MAX_SPREAD])  # cond(H) ~ 2e16: the normal equations diverge
    assert max(errors(min_snap(W, stiffer), W, stiffer, 4, zero, zero)) <= ACCURACY
    no_fallback = ms_fast._normal_solver  # the "fallback" is the normal equations again

    def normal_again(B):
        return no_fallback(B, np.empty((len(B.value), *B.c.shape)))

    monkeypatch.setattr(ms_fast, "_augmented_solver", normal_again)
    with pytest.raises(ValueError, match=r"solved only to a backward error of .* ratio of 1e\+06"):
        min_snap(W, stiffer)


def test_error_free_products_and_sums_are_exact():
    rng = np.random.default_rng(8)
    a = rng.standard_normal(500) * 10.0 ** rng.integers(-100, 100, 500)  # no product underflows or overflows
    b = rng.standard_normal(500) * 10.0 ** rng.integers(-100, 100, 500)
    for f, exact_of in ((ms_refine.two_product, lambda x, y: x * y), (ms_refine.two_sum, lambda x, y: x + y)):
        hi, lo = f(a, b)
        for x, y, h, e in zip(a, b, hi, lo):
            assert Fraction(h) + Fraction(e) == exact_of(Fraction(x), Fraction(y)) and h == float(exact_of(x, y))


@pytest.mark.parametrize("long_row, block", [(False, 2048), (True, 2048), (False, 7)])
def test_sparse_residual_is_that_of_exact_arithmetic_rounded(monkeypatch, long_row, block):
    """Padded rows, rows too unequal for padding (one full row), and blocks of rows: each residual within
    2 ulps of its exact value, where the working-precision one is off by more than 1e-6 of the largest."""
    import scipy.sparse as sps

    monkeypatch.setattr(ms_refine, "ROW_BLOCK", block)
    rng = np.random.default_rng(9)
    K = sps.random(60, 60, density=0.2, random_state=rng, format="lil")
    if long_row:
        K[5, :] = 1.0
    K = sps.csr_matrix(K)
    K.data = rng.standard_normal(K.nnz) * 10.0 ** rng.integers(-8, 8, K.nnz)
    y = rng.standard_normal(60) * 10.0 ** rng.integers(-8, 8, 60)
    b = K @ y * (1 + 1e-12 * rng.standard_normal(60))  # residuals far below the terms: all cancellation
    got = ms_refine.sparse_residual(K, y, b)
    dense = K.toarray()
    for i in range(60):
        want = Fraction(b[i]) - sum(Fraction(a) * Fraction(x) for a, x in zip(dense[i], y) if a)
        assert abs(got[i] - float(want)) <= 2 * np.spacing(abs(float(want))) + 1e-300, i
    assert np.max(np.abs((b - K @ y) - got)) > 1e-6 * np.max(np.abs(got))  # working precision is far off here


def _lu_blocks(W, T, r, v0, v1):
    from kin.minsnap.problem import _inputs, _scale

    return ms_fast._blocks(_scale(_inputs(W, T, None, v0, v1, r)))


def test_extended_residuals_are_those_of_the_lu_system_in_exact_arithmetic(monkeypatch):
    """The residuals (knots, rows) of the augmented system whose entries are ``F c`` rounded, at random x and
    lambda: each within 2 ulps of its exact value (the working-precision residual is off by ~1e-3 relative here)."""
    W, T = STIFF
    B = _lu_blocks(W, T, 4, np.zeros((3, 2)), np.zeros((3, 2)))
    rng = np.random.default_rng(4)
    D, M1, q = B.value.shape
    x = rng.standard_normal((D, M1, q)) * 10.0 ** rng.integers(-6, 6, (D, M1, q))
    lam = rng.standard_normal((D, M1 - 1, len(B.F)))
    knots, rows = ms_fast._extended_residuals(B, x, lam)
    A = B.F[None] * B.c[:, None]
    fx = np.vectorize(Fraction, otypes=[object])
    Af, xf, lf = fx(A), fx(x), fx(lam)
    X = np.concatenate([xf[:, :-1], xf[:, 1:]], axis=2)
    want_rows = fx(B.b) + lf - np.einsum("kai,dki->dka", Af, X)
    want_knots = np.zeros(x.shape, dtype=object) * Fraction(0)
    want_knots[:, :-1] -= np.einsum("kai,dka->dki", Af[:, :, :q], lf)
    want_knots[:, 1:] -= np.einsum("kai,dka->dki", Af[:, :, q:], lf)
    want_knots[:, B.fixed] = fx(B.value[:, B.fixed]) - xf[:, B.fixed]
    for got, want in ((rows, want_rows), (knots, want_knots)):
        w = want.astype(float)
        assert np.all(np.abs(got - w) <= 2 * np.spacing(np.abs(w)) + 1e-300), np.abs(got - w).max()
    monkeypatch.setattr(ms_fast, "_EXTENDED_BLOCK", 1)  # blocks of one segment: the same bits
    for got, again in zip((knots, rows), ms_fast._extended_residuals(B, x, lam)):
        np.testing.assert_array_equal(got, again)


def _crackle():
    from .test_fast_paths_fuzz import _CRACKLE_T, _CRACKLE_V0, _CRACKLE_V1, _CRACKLE_W

    return np.array(_CRACKLE_W), np.array(_CRACKLE_T), 5, np.array(_CRACKLE_V0), np.array(_CRACKLE_V1)


def _extended_correction(W, T, r, v0, v1):
    """The largest relative change of the LU path's answer by one more step in twice the precision."""
    B = _lu_blocks(W, T, r, v0, v1)
    x, lam, _, _, kl = ms_fast._solve_blocks(B)
    assert kl == 2 * r - 2  # the LU path
    x = np.ascontiguousarray(x.transpose(2, 0, 1))
    dx, _ = ms_fast._augmented_solver(B)(*ms_fast._extended_residuals(B, x, lam))
    return float(np.max(np.abs(dx) / (np.abs(x) + np.abs(x).max())))


def test_the_lu_answer_is_refined_in_twice_the_precision(monkeypatch):
    """The crackle at a duration spread of 1e5 (its derivatives were 6.6e-9 off with a backward error of 8.5e-16):
    the answer is a fixed point of refinement in twice the precision, which it is not without that refinement."""
    problem = _crackle()
    assert _extended_correction(*problem) <= ms_refine.EXTENDED_TARGET
    monkeypatch.setattr(ms_fast, "MAX_EXTENDED_STEPS", 0)
    assert _extended_correction(*problem) > 1e-12


def _polish_correction(monkeypatch, W, T, r, v0, v1):
    """The largest relative change of the polishing KKT solve's answer by one more step in twice the precision."""
    import scipy.sparse as sps

    from kin.minsnap.problem import _inputs, _scale

    seen = []
    real = ms_qp.refine_extended

    def spy(residuals, correction, parts, max_steps):
        parts, steps = real(residuals, correction, parts, max_steps)
        delta = correction(*residuals(*parts))
        seen.append(float(np.max(np.abs(delta[0]) / (np.abs(parts[0]) + np.abs(parts[0]).max()))))
        return parts, steps

    monkeypatch.setattr(ms_qp, "refine_extended", spy)
    qp = ms_qp._qp_structure(_scale(_inputs(W, T, None, v0, v1, r)))
    ms_qp._kkt_solve(qp, sps.csr_matrix((0, qp.size * W.shape[1])), np.zeros(0))  # the polish without inequalities
    return seen[-1]


def test_the_polishing_kkt_solve_is_refined_in_twice_the_precision(monkeypatch):
    """The crackle at a duration spread of 1e5 (the polished derivatives were 2.0e-9 off, backward error 3.5e-16):
    the polished answer is a fixed point of refinement in twice the precision, which it is not without it."""
    problem = _crackle()
    assert _polish_correction(monkeypatch, *problem) <= ms_refine.EXTENDED_TARGET
    monkeypatch.setattr(ms_qp, "MAX_EXTENDED_STEPS", 0)
    assert _polish_correction(monkeypatch, *problem) > 1e-13  # measured 1.7e-12 without, 2.6e-17 with it


def test_corrections_that_do_not_shrink_end_the_refinement_in_twice_the_precision():
    B = _lu_blocks(*STIFF, 4, np.zeros((3, 2)), np.zeros((3, 2)))
    x, lam, _, _, _ = ms_fast._solve_blocks(B)
    x = np.ascontiguousarray(x.transpose(2, 0, 1))
    step = np.full_like(x, 1e-6)

    def stalled(res_knots, res_rows):  # a correction solver whose steps never shrink
        return step, np.zeros_like(res_rows)

    x1, _, steps = ms_fast._refine_extended(B, stalled, x, lam)
    assert steps == 1 and np.array_equal(x1, x + step)  # the second step, as large as the first, is not taken


def test_refinement_only_when_the_first_backward_error_asks(monkeypatch):
    calls = []
    real = ms_fast._PBTRS

    def counted(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(ms_fast, "_PBTRS", counted)
    jerk = min_snap([0.0, 1.0, 3.0], [1.0, 2.0], derivative="jerk")  # the first solve is within 8 eps already
    assert jerk.report.refinement_steps == 0 and len(calls) == 1
    assert jerk.report.backward_error <= ms_fast.REFINEMENT_TARGET
    calls.clear()
    snap = min_snap([0.0, 1.0, 3.0], [1.0, 2.0])  # the first solve misses it: one step
    assert snap.report.refinement_steps == 1 and len(calls) == 2 and snap.report.bandwidth == 5


def test_waypoints_need_the_evaluation_from_the_nearer_end(monkeypatch):
    W = np.array([[0.0], [100.0], [250.0]])
    T = np.array([1.0, 1e6])  # the long segment swings ~1e20 mm away: Horner from tau = 0 loses it
    traj = min_snap(W, T)
    assert np.array_equal(traj(traj.breaks), W)
    assert np.abs(PiecewisePolynomial.__call__(traj, traj.breaks) - W).max() > 1.0
    monkeypatch.setattr(ms.MinSnapTrajectory, "__call__", PiecewisePolynomial.__call__)
    with pytest.raises(ValueError, match=r"misses a waypoint by .* of the waypoint scale, above 1e-12"):
        min_snap(W, T)


def test_cost_comes_from_the_solver_rows():
    # a short segment between long ones is nearly a cubic: its snap is far below its size, and integrating
    # the coefficients loses it, where the solver's own residual rows keep it
    W, T = STIFF[0], np.array([1e6, 1.0, 1e6])
    zero = np.zeros((3, 2))
    C, Tq = exact(W, T, 4, zero, zero)
    J = cost(C, Tq, 4)
    traj = min_snap(W, T)
    assert abs(traj.cost() - J) <= 1e-12 * J
    assert abs(traj._coefficient_integral(4) - J) > 1e-3 * J
    assert traj.integral_of_squared(4) == traj.snap_cost() == traj.cost() and len(traj.segment_costs) == 3


def test_integral_of_squared_of_the_minimised_derivative_is_the_cost():
    # issue 23: 8.2e-9 relative for 10 segments of 1 s .. 1e4 s, where the cost was right to 2e-16; these
    # orders of the same durations lose 1.2e-9, 4.5e-10 and 2.6e-10 to integrating the coefficients
    for seed in (1798, 967, 65):
        rng = np.random.default_rng(seed)
        T, W = rng.permutation(np.logspace(0.0, 4.0, 10)), rng.normal(0.0, 100.0, (11, 3))
        zero = np.zeros((3, 3))
        C, Tq = exact(W, T, 4, zero, zero)
        J = cost(C, Tq, 4)
        traj = min_snap(W, T)
        assert abs(traj.integral_of_squared(4) - J) <= 1e-12 * J, (seed, traj.integral_of_squared(4) / J - 1)


def test_many_segments_need_the_band():
    # a dense KKT matrix for 20 000 segments would need 150 GB; the band of the normal equations 3 MB
    rng = np.random.default_rng(4)
    M = 20_000
    W = rng.normal(0.0, 100.0, (M + 1, 3))
    T = np.exp(rng.uniform(np.log(0.1), np.log(10.0), M))
    traj = min_snap(W, T)
    assert traj.report.bandwidth == 5 and traj.report.backward_error <= 1e-15
    assert np.array_equal(traj(traj.breaks), W)
    scale = np.maximum(
        np.abs(traj.normalised).max(axis=(1, 2))[:-1] / T[:-1] ** 6,
        np.abs(traj.normalised).max(axis=(1, 2))[1:] / T[1:] ** 6,
    )
    assert np.max(np.abs(traj.jumps(6)).max(axis=1) / scale) <= 1e-9 * factorial(6)


def test_polishing_is_what_makes_cvxpy_accurate(monkeypatch):
    W, T = STIFF
    traj = min_snap(W, T, method="cvxpy")
    assert traj.report.polished and traj.report.solver_error is not None
    zero = np.zeros((3, 2))
    assert max(errors(traj, W, T, 4, zero, zero)) <= ACCURACY
    monkeypatch.setattr(ms_qp, "_polish", lambda *args: None)
    with pytest.raises(ValueError, match=r"could not be polished and verified, .* \(above 1e\+02\)"):
        min_snap(W, T, method="cvxpy")
    mild = min_snap(W, [1.0, 2.0, 3.0], method="cvxpy")  # within MAX_UNPOLISHED_SPREAD: Clarabel's own
    assert not mild.report.polished and mild.report.solver_error is None and mild.segment_costs is None


def _exact_with_active_speeds(W, T, r, active):
    """The exact optimum (rest at both ends, D = 1) with speed rows ``sign v(s T_k) = vmax`` as equalities.

    Written here, independently of kin: monomial coefficients per segment, the KKT system
    ``[2 Q, A^T; A, 0] [c; nu] = [0; d]`` solved in rationals. Returns (coefficients, Tq, the multipliers
    nu of the active rows), coefficients as :func:`tests.minsnap_reference.exact` gives them.
    """
    import flint

    M, m = len(T), 2 * r
    N, Tq = M * m, [rational(t) for t in T]
    rows = []  # (dict column -> value, right-hand side)

    def deriv(k, nu, tau):  # the nu-th derivative of segment k at local time tau
        return {k * m + j: flint.fmpq(ff(j, nu)) * tau ** (j - nu) for j in range(nu, m)}

    for k in range(M):
        rows += [(deriv(k, 0, flint.fmpq(0)), rational(W[k, 0])), (deriv(k, 0, Tq[k]), rational(W[k + 1, 0]))]
    for k in range(M - 1):
        for nu in range(1, r):
            row = deriv(k, nu, Tq[k])
            for key, val in deriv(k + 1, nu, flint.fmpq(0)).items():
                row[key] = row.get(key, flint.fmpq(0)) - val
            rows.append((row, flint.fmpq(0)))
    for nu in range(1, r):
        rows += [(deriv(0, nu, flint.fmpq(0)), flint.fmpq(0)), (deriv(M - 1, nu, Tq[-1]), flint.fmpq(0))]
    first = len(rows)
    for k, s, sign, vmax in active:
        rows.append(({key: sign * val for key, val in deriv(k, 1, s * Tq[k]).items()}, rational(vmax)))
    sol = kkt_solution([(row, [b]) for row, b in rows], Tq, r, 1)
    coeffs = [[[sol[k * m + j, 0]] for j in range(m)] for k in range(M)]
    return coeffs, Tq, [sol[N + first + i, 0] for i in range(len(active))]


def test_polish_with_an_active_speed_bound_is_the_exact_optimum_of_the_sampled_qp():
    """A crackle with an active speed bound at its samples: the exact optimum, certified in rationals (every
    sampled bound holds, the active ones with multipliers >= 0: the KKT conditions of the convex QP), against
    the polished answer, to ACCURACY in the trajectory, its derivatives 1..2r-1 and the cost."""
    import flint

    W, T, r, samples = np.array([[0.0], [100.0], [40.0], [160.0], [90.0]]), np.array([1.0, 100.0, 1.0, 30.0]), 5, 8
    vmax = 3.0 * 120.0  # three times the fastest average speed
    traj = min_snap(W, T, derivative=r, max_speed=vmax, method="cvxpy", samples_per_segment=samples)
    assert traj.report.polished and traj.report.refinement_steps >= 1
    s = [flint.fmpq(2 * i + 1, 2 * samples) for i in range(samples)]
    speed = np.array([traj(traj.breaks[k] + (np.arange(samples) + 0.5) / samples * T[k], 1)[:, 0] for k in range(4)])
    active = [(k, s[i], int(np.sign(speed[k, i])), vmax) for k, i in zip(*np.nonzero(np.abs(speed) > vmax * 0.999))]
    assert active  # the bound binds
    C, Tq, nu = _exact_with_active_speeds(W, T, r, active)
    assert all(x >= 0 for x in nu)  # the exact multipliers: each active bound pushes the right way
    bound = rational(vmax)
    for k in range(4):  # and every sampled bound holds exactly
        for si in s:
            v = sum((ff(j, 1) * C[k][j][0] * (si * Tq[k]) ** (j - 1) for j in range(1, 2 * r)), flint.fmpq(0))
            assert -bound <= v <= bound, (k, si)
    sizes = []
    for k in range(4):
        tau = np.linspace(0.0, 1.0, 11) * T[k]
        ref = np.array([evaluate(C, k, rational(t), 0) for t in tau])
        sizes.append(max(np.abs(ref - W[k]).max(), np.abs(W[k + 1] - W[k]).max()))  # the segment's own size
        assert np.abs(traj(traj.breaks[k] + tau) - ref).max() <= ACCURACY * sizes[k]
    worst = 0.0
    for k in range(4):
        for nu_ in range(1, 2 * r):
            for coeffs, tau_ in ((traj.normalised, flint.fmpq(0)), (traj.normalised_end, Tq[k])):
                want = evaluate(C, k, tau_, nu_)
                # relative to the natural scale, or to the value where the active bounds make it far larger
                scale = max(sizes[k] * factorial(nu_) / T[k] ** nu_, float(np.abs(want).max()))
                got = factorial(nu_) * coeffs[k, nu_] / T[k] ** nu_
                worst = max(worst, float(np.abs(got - want).max()) / scale)
    assert worst <= ACCURACY, worst
    J = cost(C, Tq, r)
    assert abs(traj.cost() - J) <= ACCURACY * J


def test_more_active_bounds_than_unknowns_are_refused_without_blas_noise(capfd):
    """Clarabel's answer at a spread of 1e5 marks 34 sampled bounds active for 12 unknowns: the polishing KKT
    system is singular, and SuperLU printed 'On entry to DTRSV parameter number 6 had an illegal value' (and
    DGEMV) on it, seven times; the count alone refuses it now, and the answer is refused as before."""
    W, T = np.array([[0.0], [100.0], [40.0], [160.0], [90.0]]), np.array([1.0, 1e5, 1.0, 1e5])
    with pytest.raises(ValueError, match=r"could not be polished and verified, .* ratio of 1e\+05"):
        min_snap(W, T, derivative=5, max_speed=2 * 120.0, method="cvxpy", samples_per_segment=8)
    out, err = capfd.readouterr()
    assert "illegal value" not in out + err, out + err
