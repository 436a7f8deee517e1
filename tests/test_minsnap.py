"""Minimum-snap trajectories (Part III): the report's example, the optimum's properties, the options, errors.

Independent checks: scipy's interpolating B-splines (the optimum of the squared r-th derivative is the
interpolating spline of degree 2r - 1, continuous up to derivative 2r - 2), the literal QP of Eq. 50
solved densely by numpy, sympy's integral of the squared snap. Accuracy against an exact rational
reference for spread durations is in ``test_minsnap_accuracy.py``.
"""

import dataclasses
import re
from math import factorial

import numpy as np
import pytest
import sympy as sp
from scipy.interpolate import CubicSpline, make_interp_spline

import kin.minsnap as ms
import kin.minsnap.qp as ms_qp
from kin.minsnap import DERIVATIVES, MinSnapTrajectory, SolveReport, allocate_times, min_snap, qp_matrices, snap_matrix
from kin.report import TABLE2, TABLE7

W4 = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 4.0]])
T4 = np.array([1.0, 2.0, 1.5])
W6 = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 4.0], [2.0, 5.0], [0.0, 3.0]])
T6 = np.array([1.0, 2.0, 1.5, 0.7, 1.2])


def breaks(T):
    return np.concatenate([[0.0], np.cumsum(T)])


# ----------------------------------------------------------------------------- the report's example (Table 7)
@pytest.mark.parametrize("method", ["cvxpy", "auto"])
def test_report_example_coefficients(method):
    x0, v0, a0 = TABLE7["start"]
    x1, v1, a1 = TABLE7["end"]
    traj = min_snap([x0, x1], [TABLE7["T"]], order=5, start=[v0, a0], end=[v1, a1], method=method)
    np.testing.assert_allclose(traj.coefficients[0, ::-1, 0], [3, -7, 4, 0, 1, 0], atol=1e-12)
    assert traj.report.method == "cvxpy" and traj.report.polished and traj.report.optimality is None
    assert traj.order == 5 and traj.report.order == 5 and traj.report.derivative == 4


def test_report_example_needs_the_qp_at_order_5():
    with pytest.raises(
        ValueError, match=r'method="fast" solves order 7 or higher for minimum snap .* use method="cvxpy"'
    ):
        min_snap([0.0, 1.0], [1.0], order=5, start=[1.0, 0.0], end=[0.0, 0.0], method="fast")


# ----------------------------------------------------------------------------- snap_matrix
def test_snap_matrix_symbolic_matches_the_integral():
    T, t = sp.Symbol("T", positive=True), sp.Symbol("t")
    a = sp.symbols("a0:8")
    x = sum(a[i] * t**i for i in range(8))
    for r in (3, 4, 5):
        J = sp.integrate(sp.diff(x, t, r) ** 2, (t, 0, T))
        Q = snap_matrix(7, T, derivative=r)
        assert isinstance(Q, sp.Matrix)
        vec = sp.Matrix(a)
        assert sp.expand((vec.T * Q * vec)[0] - J) == 0


def test_snap_matrix_numbers():
    Q = snap_matrix(5)
    assert Q[4:, 4:].tolist() == [[576.0, 1440.0], [1440.0, 4800.0]]  # the report's 720 is 1440
    assert np.all(Q[:4] == 0) and np.all(Q[:, :4] == 0)
    for T in (2, np.int64(2), np.float32(2.0), 2.0):  # np.int64 gave a list
        Q2 = snap_matrix(5, T)
        assert isinstance(Q2, np.ndarray) and Q2.dtype == float
        np.testing.assert_allclose(Q2[4:, 4:], [[576 * 2, 1440 * 4], [1440 * 4, 4800 * 8]])
    assert snap_matrix(3, derivative="jerk")[3, 3] == 36.0
    assert snap_matrix(2).shape == (3, 3) and not np.any(snap_matrix(3))


@pytest.mark.parametrize(
    "args, kwargs, match",
    [
        ((7, -1.0), {}, "T must be positive, got -1 s"),
        ((7, 0.0), {}, "T must be positive"),
        ((7, 1e40), {}, r"T = 1e\+40 s is outside the floating-point range of snap_matrix for order 7: .* T\^7"),
        ((7, "abc"), {}, "T must be a finite number"),
        ((16,), {}, "order must be <= 15"),
        ((-1,), {}, "order must be >= 0"),
        ((7.0,), {}, "order must be an integer"),
        ((7,), {"derivative": 6}, r"derivative must be one of 2 or 'acceleration', 3 or 'jerk', 4 or 'snap'"),
        ((7,), {"derivative": True}, "derivative must be one of"),
    ],
)
def test_snap_matrix_errors(args, kwargs, match):
    with pytest.raises(ValueError, match=match):
        snap_matrix(*args, **kwargs)


def test_snap_matrix_refuses_a_sympy_non_expression():
    with pytest.raises(ValueError, match="T must be a positive number or a sympy expression"):
        snap_matrix(5, sp.Matrix([1]))


# ----------------------------------------------------------------------------- the optimum
@pytest.mark.parametrize("r", [2, 3, 4, 5])
def test_optimum_is_scipys_interpolating_spline(r):
    # rest ends: derivatives 1..r-1 zero; free ends: the natural conditions, derivatives r..2r-2 zero
    x = breaks(T6)
    zeros = [(i, np.zeros(2)) for i in range(1, r)]
    natural = [(i, np.zeros(2)) for i in range(r, 2 * r - 1)]
    t = np.linspace(0, x[-1], 301)
    for bc, ends in ((zeros, None), (natural, [])):
        spline = make_interp_spline(x, W6, k=2 * r - 1, bc_type=(bc, bc))
        for method in ("fast", "cvxpy"):
            traj = min_snap(W6, T6, derivative=r, start=ends, end=ends, method=method)
            for nu in range(2 * r - 1):  # relative to the natural scale of the derivative, |W| nu! / T^nu
                natural = np.abs(W6).max() * factorial(nu) / T6.min() ** nu
                assert np.abs(traj(t, nu) - spline(t, nu)).max() <= 1e-10 * natural, (method, nu)  # scipy: LU


def test_minimum_acceleration_is_the_cubic_spline():
    x = breaks(T4)
    t = np.linspace(0, x[-1], 101)
    for bc, ends in (("natural", []), ("clamped", None)):
        np.testing.assert_allclose(
            min_snap(W4, T4, derivative="acceleration", start=ends, end=ends)(t),
            CubicSpline(x, W4, bc_type=bc)(t),
            atol=1e-12,
        )


def test_given_end_derivatives_are_met():
    rng = np.random.default_rng(1)
    v0, v1 = rng.normal(0, 3, (3, 2)), rng.normal(0, 3, (2, 2))
    for method in ("fast", "cvxpy"):
        traj = min_snap(W4, T4, start=v0, end=v1, method=method)
        for nu in (1, 2, 3):
            np.testing.assert_allclose(traj([0.0], nu)[0], v0[nu - 1], rtol=1e-12, atol=1e-12)
        for nu in (1, 2):
            np.testing.assert_allclose(traj([T4.sum()], nu)[0], v1[nu - 1], rtol=1e-12, atol=1e-12)
        assert np.abs(traj([T4.sum()], 4)[0]).max() < 1e-9  # jerk free at the end: its natural partner is 0


@pytest.mark.parametrize("seed", range(5))
def test_fast_and_cvxpy_agree(seed):
    rng = np.random.default_rng(seed)
    M, D = int(rng.integers(1, 9)), int(rng.integers(1, 4))
    W = rng.normal(0, 200, (M + 1, D))
    T = rng.uniform(0.3, 4.0, M)
    k0, k1 = rng.integers(0, 4, 2)
    start, end = rng.normal(0, 50, (k0, D)), rng.normal(0, 50, (k1, D))
    if M + 1 + k0 + k1 <= 4:
        start = rng.normal(0, 50, (3, D))
    fast = min_snap(W, T, start=start, end=end, method="fast")
    qp = min_snap(W, T, start=start, end=end, method="cvxpy")
    t = np.linspace(0, T.sum(), 400)
    assert np.abs(fast(t) - qp(t)).max() <= 1e-11 * np.abs(W).max()
    assert abs(fast.cost() - qp.cost()) <= 1e-12 * qp.cost()
    assert fast.report.method == "fast" and qp.report.method == "cvxpy" and qp.report.polished
    for traj in (fast, qp):
        assert traj.report.residual <= 1e-14 and traj.report.optimality <= 1e-12
        assert np.array_equal(traj(breaks(T)), W)


def test_the_literal_qp_has_the_same_optimum():
    # Eq. 50 as the report writes it, solved densely through its KKT conditions
    rng = np.random.default_rng(2)
    W = rng.normal(0, 100, (5, 2))
    T = rng.uniform(0.5, 2.0, 4)
    traj = min_snap(W, T)
    qp = qp_matrices(W, T)
    Q, A = qp.Q.toarray(), qp.A_eq.toarray()
    K = np.block([[2 * Q, A.T], [A, np.zeros((len(A), len(A)))]])
    a = np.linalg.solve(K, np.vstack([np.zeros((len(Q), 2)), qp.d_eq]))[: len(Q)]
    np.testing.assert_allclose(traj.coefficients.reshape(-1, 2), a, rtol=1e-8, atol=1e-8 * np.abs(a).max())
    x = traj.coefficients.reshape(-1, 2)
    np.testing.assert_allclose(A @ x, qp.d_eq, atol=1e-9 * np.abs(W).max())
    assert np.einsum("id,ij,jd->", x, Q, x) == pytest.approx(traj.cost(), rel=1e-12)
    null = np.linalg.svd(A)[2][len(A) :]  # feasible directions
    for _ in range(5):
        z = null.T @ rng.normal(size=(len(null), 2))
        y = x + 1e-3 * z * np.abs(x).max()
        assert np.einsum("id,ij,jd->", y, Q, y) > traj.cost()


def test_qp_matrices_layout():
    qp = qp_matrices([0.0, 1.0, 3.0], [1.0, 2.0], order=5, derivative="jerk", start=[1.0], end=[])
    assert qp.Q.shape == (12, 12) and qp.A_eq.shape == (2 * 2 + 2 * 1 + 1, 12)
    A = qp.A_eq.toarray()
    np.testing.assert_array_equal(A[0, :6], [1, 0, 0, 0, 0, 0])  # p_0(0)
    np.testing.assert_array_equal(A[3, 6:], [1, 2, 4, 8, 16, 32])  # p_1(T_1 = 2)
    np.testing.assert_array_equal(A[4], [0, 1, 2, 3, 4, 5, 0, -1, 0, 0, 0, 0])  # velocity continuity
    np.testing.assert_array_equal(A[6, :6], [0, 1, 0, 0, 0, 0])  # the given start velocity
    assert qp.d_eq[:, 0].tolist() == [0.0, 1.0, 1.0, 3.0, 0.0, 0.0, 1.0]
    np.testing.assert_array_equal(qp.Q.toarray()[6:, 6:], snap_matrix(5, 2.0, derivative=3))


def test_derivatives_up_to_2r_minus_2_come_out_continuous():
    rng = np.random.default_rng(3)
    W = rng.normal(0, 100, (6, 3))
    T = rng.uniform(0.5, 2, 5)
    for r in (3, 4, 5):
        traj = min_snap(W, T, derivative=r)
        local = np.minimum(T[:-1], T[1:])[:, None]
        for nu in range(1, 2 * r - 1):  # relative to the natural scale |W| nu! / T^nu
            assert np.abs(traj.jumps(nu) * local**nu).max() <= 1e-12 * np.abs(W).max() * factorial(nu), (r, nu)
        nu = 2 * r - 1
        assert np.abs(traj.jumps(nu) * local**nu).max() > 1e-3 * np.abs(W).max() * factorial(nu)
        assert not np.any(traj.jumps(2 * r)) and traj.jumps(0).shape == (4, 3)


@pytest.mark.parametrize("method", ["fast", "cvxpy"])
def test_a_higher_order_gives_the_same_curve(method):
    t = np.linspace(0, T4.sum(), 201)
    base = min_snap(W4, T4)
    for order in (8, 9, 11):
        traj = min_snap(W4, T4, order=order, method=method)
        assert traj.order == order and traj.coefficients.shape == (3, order + 1, 2)
        assert np.abs(traj(t) - base(t)).max() <= 1e-11 * np.abs(W4).max()
        assert traj.cost() == pytest.approx(base.cost(), rel=1e-11)
        assert np.abs(traj.coefficients[:, 8:]).max() <= 1e-9 * np.abs(base.coefficients).max()


def test_a_lower_order_with_the_qp():
    # order 5 through the keyframes of Table 2 at rest: one degree of freedom left; the dense KKT of Eq. 50 agrees
    W = TABLE2[:, :3]
    T = np.full(4, 2.0)
    traj = min_snap(W, T, order=5)
    assert traj.report.method == "cvxpy" and traj.order == 5 and traj.report.optimality is None
    qp = qp_matrices(W, T, order=5)
    Q, A = qp.Q.toarray(), qp.A_eq.toarray()
    K = np.block([[2 * Q, A.T], [A, np.zeros((len(A), len(A)))]])
    a = np.linalg.lstsq(K, np.vstack([np.zeros((len(Q), 3)), qp.d_eq]), rcond=None)[0][: len(Q)]
    np.testing.assert_allclose(traj.coefficients.reshape(-1, 3), a, atol=1e-8 * np.abs(a).max())
    assert traj.cost() > min_snap(W, T).cost()


def test_derivative_names_and_numbers():
    assert DERIVATIVES == {"acceleration": 2, "jerk": 3, "snap": 4, "crackle": 5}
    for name, r in DERIVATIVES.items():
        traj = min_snap(W4, T4, derivative=name)
        assert traj.derivative == r and traj.order == 2 * r - 1 and traj.report.bandwidth == 2 * r - 3
        assert traj.cost() == pytest.approx(min_snap(W4, T4, derivative=np.int64(r)).cost(), rel=1e-14)
        assert traj.cost() == pytest.approx(traj.integral_of_squared(r), rel=1e-12)
    ends = np.zeros((2, 2))  # the same end conditions for both
    jerk, snap = min_snap(W4, T4, derivative="jerk", start=ends, end=ends), min_snap(W4, T4, start=ends, end=ends)
    assert snap.snap_cost() < jerk.snap_cost() and jerk.integral_of_squared(3) < snap.integral_of_squared(3)


def test_rest_to_rest_closed_forms():
    # one segment at rest at both ends: the smoothstep polynomials, e.g. 10 s^3 - 15 s^4 + 6 s^5 for the jerk
    expected = {3: [0, 0, 0, 10, -15, 6], 4: [0, 0, 0, 0, 35, -84, 70, -20]}
    for r, coeffs in expected.items():
        traj = min_snap([0.0, 1.0], [1.0], derivative=r)
        np.testing.assert_allclose(traj.coefficients[0, :, 0], coeffs, atol=1e-12)
    assert min_snap([0.0, 1.0], [1.0], derivative=3).cost() == pytest.approx(720.0, rel=1e-14)
    assert min_snap([0.0, 2.0], [2.0]).cost() == pytest.approx(100800.0 * 4 / 2**7, rel=1e-14)


def test_motionless_waypoints_give_a_motionless_trajectory():
    for method in ("fast", "cvxpy"):
        traj = min_snap(np.ones((4, 2)) * 5.0, [1.0, 2.0, 3.0], method=method)
        assert np.array_equal(traj(np.linspace(0, 6, 13)), np.full((13, 2), 5.0))
        assert traj.cost() == 0.0


# ----------------------------------------------------------------------------- evaluation
def test_evaluation_from_both_ends_agrees_in_the_middle():
    traj = min_snap(W4, T4, derivative=5)
    mid = (breaks(T4)[:-1] + breaks(T4)[1:]) / 2
    for nu in range(0, 10):
        from_start = traj(mid - 1e-12, nu)
        from_end = traj(mid + 1e-12, nu)
        np.testing.assert_allclose(from_start, from_end, rtol=1e-9, atol=1e-9 * np.abs(from_end).max())
    assert not np.any(traj([0.5], nu=10)) and traj(0.5).shape == (1, 2)


def test_evaluation_errors():
    traj = min_snap(W4, T4)
    with pytest.raises(ValueError, match=r"t = 5 s is outside the trajectory \[0, 4.5\] s"):
        traj([5.0])
    with pytest.raises(ValueError, match="t must be finite"):
        traj([np.nan])
    with pytest.raises(ValueError, match="t must have 0 or 1 dimension"):
        traj(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="nu must be >= 0"):
        traj([1.0], nu=-1)
    with pytest.raises(ValueError, match="nu must be an integer"):
        traj.jumps(1.5)
    with pytest.raises(ValueError, match="nu must be >= 0"):
        traj.integral_of_squared(-2)
    assert traj.integral_of_squared(8) == 0.0 and traj.integral_of_squared(0) > 0


def test_integral_of_squared_is_exact():
    traj = min_snap(W4, T4)
    t = np.linspace(0, T4.sum(), 200_001)
    for nu in (0, 2, 4, 7):
        y = np.sum(traj(t, nu) ** 2, axis=1)
        assert traj.integral_of_squared(nu) == pytest.approx(np.trapezoid(y, t), rel=1e-6)


def test_trajectory_constructor_checks_its_input():
    traj = min_snap(W4, T4)
    c, e, report = traj.normalised, traj.normalised_end, traj.report
    copy = MinSnapTrajectory(c, e, T4, 4, report, traj.segment_costs)
    t = np.linspace(0, 4.5, 50)
    np.testing.assert_array_equal(copy(t), traj(t))
    assert copy.cost() == traj.cost()
    with pytest.raises(ValueError, match="normalised and normalised_end must have the same non-empty shape"):
        MinSnapTrajectory(c, e[:, :5], T4, 4, report)
    with pytest.raises(ValueError, match="report must be a SolveReport"):
        MinSnapTrajectory(c, e, T4, 4, {"method": "fast"})
    with pytest.raises(ValueError, match="segment_costs must be 3 non-negative numbers"):
        MinSnapTrajectory(c, e, T4, 4, report, [1.0, -1.0, 2.0])
    with pytest.raises(ValueError, match="durations must be positive"):
        MinSnapTrajectory(c, e, [1.0, 0.0, 1.0], 4, report)
    with pytest.raises(ValueError, match="put local-time coefficients of order 7 outside the floating-point range"):
        MinSnapTrajectory(c, e, [1e-50, 1.0, 1.0], 4, report)
    with pytest.raises(ValueError, match="derivative must be one of"):
        MinSnapTrajectory(c, e, T4, 7, report)


def test_solve_report_is_typed_and_checked():
    report = min_snap(W4, T4).report
    assert dataclasses.is_dataclass(report) and report.method == "fast" and report.status == "optimal"
    assert report.bandwidth == 5 and report.rounds == 0 and not report.polished and report.solver_error is None
    assert 0 < report.solve_time < 10 and report.spread == 2.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        report.status = "x"  # type: ignore[misc]
    fields = dataclasses.asdict(report)
    for name, bad, match in [
        ("method", "osqp", "method must be one of"),
        ("status", 3, "status must be a string"),
        ("spread", 0.5, "spread must be >= 1"),
        ("residual", -1.0, "residual must be non-negative"),
        ("optimality", np.nan, "optimality must be a finite number"),
        ("refinement_steps", -1, "refinement_steps must be >= 0"),
        ("bandwidth", 1.5, "bandwidth must be an integer"),
        ("polished", "yes", "polished must be True or False"),
        ("rounds", None, "rounds must be an integer"),
        ("order", 99, "order must be <= 15"),
        ("derivative", 9, "derivative must be one of"),
    ]:
        with pytest.raises(ValueError, match=match):
            SolveReport(**{**fields, name: bad})


# ----------------------------------------------------------------------------- extreme magnitudes
@pytest.mark.parametrize("T", [1e-50, 1e50, 1e-30])
def test_durations_beyond_floating_point_are_refused_in_the_users_terms(T):
    with pytest.raises(
        ValueError,
        match=r"durations from .* s with waypoints of size .* mm are outside the "
        r"floating-point range of order-7 polynomials .* in other units",
    ):
        min_snap(W4, T)


@pytest.mark.parametrize("T", [1e-15, 1e15])
def test_extreme_but_representable_durations_work(T):
    traj = min_snap(W4, [T, 2 * T, 1.5 * T])
    assert np.array_equal(traj(traj.breaks), W4) and np.isfinite(traj.cost()) and traj.cost() > 0
    ref = min_snap(W4, T4)
    assert traj.cost() == pytest.approx(ref.cost() * T**-7, rel=1e-12)  # J scales as T^(1 - 2r)
    np.testing.assert_allclose(traj(traj.breaks[1:2] + 0.25 * T, 1), ref([1.25], 1) / T, rtol=1e-12)


def test_huge_waypoints_are_refused():
    with pytest.raises(ValueError, match=r"waypoints of size 4e\+150 mm"):
        min_snap(W4 * 1e150, T4)
    assert np.array_equal(min_snap(W4 * 1e60, T4)(breaks(T4)), W4 * 1e60)


# ----------------------------------------------------------------------------- inequality constraints
def test_speed_bound_is_respected():
    W = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]])
    T = np.array([2.0, 2.0])
    free = min_snap(W, T)
    t = np.linspace(0, 4, 801)
    peak = np.abs(free(t, 1)).max()
    bounded = min_snap(W, T, max_speed=0.9 * peak, samples_per_segment=60)
    s = (np.arange(60) + 0.5) / 60
    samples = np.concatenate([s * 2.0, 2.0 + s * 2.0])
    assert np.abs(bounded(samples, 1)).max() <= 0.9 * peak * (1 + 1e-7)  # at the samples, to tolerance
    assert np.abs(bounded(t, 1)).max() <= 0.9 * peak * 1.02  # between them, a little slack
    assert bounded.report.method == "cvxpy" and bounded.report.optimality is None and bounded.report.polished
    assert bounded.cost() > free.cost()
    assert np.array_equal(bounded(breaks(T)), W)


def test_acceleration_bound_per_axis():
    W = np.array([[0.0, 0.0], [100.0, 10.0], [100.0, 100.0]])
    T = np.array([2.0, 2.0])
    free = min_snap(W, T)
    t = np.linspace(0, 4, 801)
    peak = np.abs(free(t, 2)).max(axis=0)
    limit = np.array([0.95 * peak[0], peak[1] * 2])  # 0.9 is infeasible at these durations
    bounded = min_snap(W, T, max_accel=limit, samples_per_segment=40)
    assert np.abs(bounded(t, 2)).max(axis=0)[0] <= limit[0] * 1.01
    assert np.abs(bounded(t, 2)).max(axis=0)[0] > 0.99 * limit[0]  # the bound is active
    with pytest.raises(ValueError, match="QP is infeasible: no trajectory meets the max_accel constraints"):
        min_snap(W, T, max_accel=[0.9 * peak[0], 2 * peak[1]], samples_per_segment=40)


def test_keep_out_sphere():
    W = np.array([[0.0, 0.0, 0.0], [200.0, 0.0, 0.0]])
    centre = np.array([100.0, 10.0, 0.0])
    traj = min_snap(W, [4.0], order=11, keep_out=(centre, 40.0), samples_per_segment=80)
    s = (np.arange(80) + 0.5) / 80
    assert np.linalg.norm(traj(4.0 * s) - centre, axis=1).min() >= 40.0 * (1 - 1e-7)  # exact at the samples
    assert np.linalg.norm(traj(np.linspace(0, 4, 400)) - centre, axis=1).min() >= 40.0 - 1.0
    assert traj.report.rounds == ms.SCP_ROUNDS and np.array_equal(traj(traj.breaks), W)
    free = min_snap(W, [4.0], order=11)
    assert np.linalg.norm(free(4.0 * s) - centre, axis=1).min() < 20.0


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (
            dict(max_speed=5.0),
            r"max_speed is infeasible: segment 0 needs an average speed of 10 along axis 0, "
            r"above the bound 5",
        ),
        (
            dict(keep_out=([2.0, 0.0], 3.0)),
            r"keep_out is infeasible: waypoint 0 lies 1 mm inside the sphere of radius 3",
        ),
        (
            dict(max_accel=1e-3),
            r"the minimum-snap QP is infeasible: no trajectory meets the max_accel constraints "
            r"together with the waypoints \(the end conditions leave nothing free\)",
        ),
    ],
)
def test_infeasible_problems(kwargs, match):
    with pytest.raises(ValueError, match=match):
        min_snap([[0.0, 0.0], [10.0, 0.0]], [1.0], **kwargs)


def test_the_qp_solvers_infeasible_verdict():
    with pytest.raises(
        ValueError,
        match=r"the minimum-snap QP is infeasible: no trajectory meets the max_accel, "
        r"max_speed constraints together with the waypoints$",
    ):
        min_snap([[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]], [1.0, 1.0], max_accel=1e-3, max_speed=100.0)


def test_a_determined_trajectory_within_its_bounds():
    traj = min_snap([[0.0, 0.0], [10.0, 0.0]], [1.0], max_accel=100.0, keep_out=([5.0, 20.0], 5.0))
    np.testing.assert_allclose(traj.coefficients[0, 4:, 0], [350, -840, 700, -200], rtol=1e-12)
    assert traj.report.method == "cvxpy" and not traj.report.polished and traj.cost() == pytest.approx(100800 * 100)
    with pytest.raises(ValueError, match="no trajectory meets the keep-out sphere constraints"):
        min_snap([[0.0, 0.0], [10.0, 0.0]], [1.0], keep_out=([5.0, 0.5], 1.0))


def test_solver_failure_is_reported(monkeypatch):
    import cvxpy as cp

    def fails(self, *args, **kwargs):
        raise cp.error.SolverError("Clarabel broke")

    monkeypatch.setattr(cp.Problem, "solve", fails)
    with pytest.raises(ValueError, match="the QP solver failed: Clarabel broke"):
        min_snap(W4, T4, method="cvxpy")


def test_solver_without_an_answer_is_reported(monkeypatch):
    import cvxpy as cp

    def gives_up(self, *args, **kwargs):
        self._status = "user_limit"

    monkeypatch.setattr(cp.Problem, "solve", gives_up)
    with pytest.raises(ValueError, match=r"the QP solver did not report an optimal solution \(status: user_limit\)"):
        min_snap(W4, T4, method="cvxpy", max_speed=10.0)


def test_a_wrong_optimal_answer_is_refused(monkeypatch):
    import cvxpy as cp

    def lies(self, *args, **kwargs):
        for v in self.variables():
            v.value = np.full(v.shape, 1e3)
        self._status = "optimal"

    monkeypatch.setattr(cp.Problem, "solve", lies)
    with pytest.raises(ValueError, match="violates the max_speed constraints"):
        min_snap(W4, T4, method="cvxpy", max_speed=5.0)
    good = min_snap(W4, T4, method="cvxpy")  # no inequalities: polishing repairs it
    assert good.report.polished and good.report.solver_error > 10.0
    assert good.cost() == pytest.approx(min_snap(W4, T4).cost(), rel=1e-12)


def test_qp_size_is_bounded_before_anything_is_built():
    with pytest.raises(
        ValueError,
        match=r"samples_per_segment = 100000 gives 1200000 inequality rows, above the "
        r"limit of 200000 \(kin.minsnap.MAX_QP_ROWS\)",
    ):
        min_snap(W4, T4, max_speed=10.0, samples_per_segment=100_000)
    W = np.zeros((40_001, 2))
    with pytest.raises(
        ValueError,
        match=r"the QP would have 240006 unknowns \(40000 segments x 2 dimensions\), above the limit of 200000 "
        r"\(kin.minsnap.MAX_QP_UNKNOWNS\)",
    ):
        min_snap(W, 1.0, method="cvxpy")
    with pytest.raises(ValueError, match="order must be <= 15"):
        min_snap(W4, T4, order=10**4, method="cvxpy")
    with pytest.raises(ValueError, match=r"1000002 waypoints make 1000001 segments, above the limit of 1000000"):
        min_snap(np.zeros((1_000_002, 1)), 1.0)


# ----------------------------------------------------------------------------- errors at the door
@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(waypoints=[[0.0]], durations=[]), "min_snap needs at least 2 waypoints, got 1"),
        (dict(waypoints=np.zeros((3, 0)), durations=[1.0, 1.0]), "waypoints must have at least one coordinate"),
        (dict(waypoints=[0.0, 1.0, 2.0], durations=[1.0, 0.0]), "durations must be positive: segment 1 has duration 0"),
        (dict(waypoints=[0.0, 1.0], durations=[-1.0]), "must be positive"),
        (dict(waypoints=[0.0, 1.0, 2.0], durations=[1.0]), r"durations must have shape \(2,\) for 3 waypoints"),
        (dict(waypoints=[0.0, np.nan], durations=[1.0]), "waypoints must be finite"),
        (
            dict(waypoints=[[0.0, 1.0], [1.0, 2.0]], durations=[1.0], start=np.zeros((3, 3))),
            r"start must have shape \(k, 2\): derivatives 1..k at the first waypoint with k <= 3 for minimum snap",
        ),
        (
            dict(waypoints=[[0.0, 1.0], [1.0, 2.0]], durations=[1.0], end=np.zeros((4, 2))),
            r"end must have shape \(k, 2\): derivatives 1..k at the last waypoint",
        ),
        (dict(waypoints=[[0.0, 1.0], [1.0, 2.0]], durations=[1.0], end=[1.0, 2.0]), r"end must have shape \(k, 2\)"),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], order=6), "order 6 is too low for these constraints: 1 segment"),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], order=3),
            r"order must be >= 4 for minimum snap \(the cost is the "
            r"integral of the squared derivative 4\), got 3",
        ),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], order=16), r"order must be <= 15 \(kin.minsnap.MAX_ORDER\)"),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], order=7.0), "order must be an integer"),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], start=[], end=[]),
            r"the minimum is not unique: 2 waypoints and 0 end derivatives leave polynomials of degree < 4 \(zero snap\) "
            r"free; give at least 2 start or end derivatives",
        ),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], order=9, method="fast", derivative=5, start=[], end=[]),
            "the minimum is not unique",
        ),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], max_speed=1.0, method="fast"), 'use method="cvxpy"'),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], method="osqp"), "method must be one of 'auto', 'fast', 'cvxpy'"),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], derivative="pop"), "derivative must be one of"),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], derivative=4.0), "derivative must be one of"),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], samples_per_segment=0), "samples_per_segment must be >= 1"),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], samples_per_segment=0, max_speed=5.0),
            "samples_per_segment must be >= 1",
        ),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], samples_per_segment=2.5),
            "samples_per_segment must be an integer",
        ),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], max_speed=-1.0), r"max_speed must be positive, got \[-1.0\]"),
        (
            dict(waypoints=[[0.0, 0], [1, 1]], durations=[1.0], max_accel=[1.0, 2.0, 3.0]),
            r"max_accel must be a number or have shape \(2,\), one bound per axis; got shape \(3,\)",
        ),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], keep_out=5.0),
            r"keep_out must be a \(centre, radius\) pair, got 5.0",
        ),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], keep_out="ab"), r"keep_out must be a \(centre, radius\) pair"),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], keep_out=([0.5, 0.0], 1.0)),
            r"keep_out centre must have 1 coordinates \(mm\), got shape \(2,\)",
        ),
        (
            dict(waypoints=[0.0, 1.0], durations=[1.0], keep_out=([0.5], 0.0)),
            "keep_out radius must be positive, got 0 mm",
        ),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], keep_out=([0.5], -2.0)), "keep_out radius must be positive"),
        (dict(waypoints=[0.0, 1.0], durations=[1.0], keep_out=([0.5], [1.0, 2.0])), "keep_out radius must be a finite"),
    ],
)
def test_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        min_snap(**kwargs)


def test_panel_calls_keep_working():
    # the min-snap panel calls min_snap(W, T, order=..., method=...) and allocate_times(W, total, method)
    W = TABLE2[:, :3]
    for allocation in ("equal", "distance", "optimal"):
        T = allocate_times(W, 8.0, allocation)
        for order in (5, 7, 9):
            traj = min_snap(W, T, order=order, method="fast" if order == 7 else "cvxpy")
            assert np.array_equal(traj(traj.breaks), W)


# ----------------------------------------------------------------------------- time allocation
def test_time_allocation():
    W = np.array([[0.0, 0], [3.0, 4.0], [3.0, 5.0], [10.0, 5.0]])
    np.testing.assert_allclose(allocate_times(W, 9.0, "equal"), [3.0, 3.0, 3.0])
    np.testing.assert_allclose(allocate_times(W, 13.0, "distance"), [5.0, 1.0, 7.0])
    best = allocate_times(W, 9.0, "optimal")
    assert best.sum() == pytest.approx(9.0, rel=1e-14)
    for other in (allocate_times(W, 9.0, "equal"), allocate_times(W, 9.0, "distance")):
        assert min_snap(W, best).cost() < min_snap(W, other).cost()
    J = min_snap(W, best).cost()
    for i in range(3):  # moving a little time between any two segments costs more: a true optimum
        for j in range(3):
            if i != j:
                moved = best.copy()
                moved[i] += 1e-3
                moved[j] -= 1e-3
                assert min_snap(W, moved).cost() > J


def test_optimal_allocation_of_table2_and_of_a_symmetric_path():
    T = allocate_times(TABLE2[:, :3], 8.0, "optimal")
    np.testing.assert_allclose(T, [2.38548, 0.97544, 1.98213, 2.65695], atol=1e-4)
    T3 = allocate_times([[0.0], [1.0], [2.0], [3.0]], 3.0, "optimal")  # symmetric, the ends slowed by rest
    assert T3[0] == pytest.approx(T3[2], rel=1e-5) and T3[1] < T3[0] and T3.sum() == pytest.approx(3.0)
    np.testing.assert_allclose(
        allocate_times([[0.0], [1.0], [2.0]], 2.0, "optimal", derivative="jerk"), [1.0, 1.0], rtol=1e-6
    )
    assert allocate_times([[0.0], [1.0]], 5.0, "optimal").tolist() == [5.0]


def test_motionless_optimal_allocation_is_any():
    np.testing.assert_allclose(allocate_times(np.ones((4, 2)), 6.0, "optimal"), [2.0, 2.0, 2.0])


@pytest.mark.parametrize(
    "args, kwargs, match",
    [
        (([[0.0], [1.0], [1.0]], 2.0, "distance"), {}, r"segment 1 has zero length \(waypoints 1 and 2 coincide\)"),
        (([[0.0], [1.0]], 0.0, "equal"), {}, "total time must be positive, got 0 s"),
        (([[0.0], [1.0]], -2.0, "equal"), {}, "total time must be positive"),
        (([[0.0], [1.0]], None, "equal"), {}, "total must be a finite number"),
        (([[0.0]], 1.0, "equal"), {}, "at least 2 waypoints"),
        (([[0.0], [1.0]], 1.0, "fastest"), {}, "method must be one of 'equal', 'distance', 'optimal'"),
        (
            ([[0.0], [1.0], [3.0]], 1.0, "optimal"),
            {"order": 5},
            "optimal time allocation uses the fast solver: order must be >= 7 for minimum snap, got 5",
        ),
        (([[0.0], [1.0], [3.0]], 1e40, "optimal"), {}, r"total = 1e\+40 s allows durations from"),
        (([[0.0], [1.0]], 1.0, "optimal"), {"order": 5}, "order 5 is too low"),
        (([[0.0], [1.0], [3.0]], 1.0, "optimal"), {"derivative": "pop"}, "derivative must be one of"),
    ],
)
def test_allocation_errors(args, kwargs, match):
    with pytest.raises(ValueError, match=match):
        allocate_times(*args, **kwargs)


def test_allocation_that_does_not_converge_is_refused(monkeypatch):
    import scipy.optimize

    class Stuck:
        def __init__(self, x0):
            self.x, self.nit = x0, 0

    monkeypatch.setattr(scipy.optimize, "minimize", lambda fun, x0, **kwargs: Stuck(np.asarray(x0) + 0.3))
    with pytest.raises(
        ValueError,
        match=r"the optimal time allocation did not converge: the gradient of log\(cost\) "
        r"is .* after 0 iterations \(limit 1e-06\); use 'distance'",
    ):
        allocate_times(TABLE2[:, :3], 8.0, "optimal")


def test_zero_length_segment_has_no_optimal_time():
    # the cost keeps falling as the zero-length segment's duration shrinks: the infimum is not attained
    W = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0], [2.0, 1.0]]
    with pytest.raises(
        ValueError,
        match=r"segment 1 has zero length \(waypoints 1 and 2 coincide\): the optimal "
        r"allocation would give it no time",
    ):
        allocate_times(W, 6.0, "optimal")
    costs = [min_snap(W, [3.0 - h / 2, h, 3.0 - h / 2]).cost() for h in (0.1, 0.01, 0.001)]
    assert costs[0] > costs[1] > costs[2]


def test_continuity_class():
    assert min_snap(W4, T4).continuity == 6 and min_snap(W4, T4, derivative="jerk").continuity == 4
    assert min_snap(W4, T4, max_speed=10.0).continuity == 3 and min_snap(W4, T4, order=5).continuity == 3


def test_a_determined_trajectory_is_checked_in_physical_units():
    # one segment at rest at both ends: nothing is free, the septic d (35 s^4 - 84 s^5 + 70 s^6 - 20 s^7)
    d, T, samples = 10.0, 2.0, 200
    s = (np.arange(samples) + 0.5) / samples
    peak = np.abs(420 * s**2 - 1680 * s**3 + 2100 * s**4 - 840 * s**5).max() * d / T**2  # at the samples
    W = [[0.0, 0.0], [d, 0.0]]
    ok = min_snap(W, [T], max_accel=peak * (1 + 1e-6), max_speed=100.0, samples_per_segment=samples)
    assert ok.report.optimality is None and ok.report.backward_error is None and ok.report.refinement_steps == 0
    assert ok.report.status == "optimal" and ok.report.method == "cvxpy"
    assert ok.cost() == pytest.approx(ok.integral_of_squared(4), rel=1e-12)
    with pytest.raises(
        ValueError,
        match=r"no trajectory meets the max_accel constraints together with the "
        r"waypoints \(the end conditions leave nothing free\)",
    ):
        min_snap(W, [T], max_accel=peak * (1 - 1e-6), samples_per_segment=samples)
    with pytest.raises(ValueError, match="no trajectory meets the max_speed, max_accel constraints"):
        min_snap(W, [T], max_accel=1.0, max_speed=6.0, samples_per_segment=samples)  # average 5, peak 10.9
    assert min_snap(W, [T], keep_out=([15.0, 0.0], 2.0)).report.rounds == 0  # beyond the path's end: clear


def test_long_values_are_shortened_in_messages():
    with pytest.raises(ValueError) as info:
        min_snap([0.0, 1.0], [1.0], method="x" * 100)
    assert str(info.value).endswith("got " + repr("x" * 100)[:57] + "...")
    with pytest.raises(ValueError) as info:
        min_snap([0.0, 1.0], [1.0], method="x" * 58)
    assert str(info.value).endswith("got " + repr("x" * 58))  # 60 characters: kept whole
    with pytest.raises(ValueError, match=r"got 'abc'$"):
        min_snap([0.0, 1.0], [1.0], derivative="abc")


def test_allocation_order_and_range_boundaries():
    W = TABLE2[:, :3]
    np.testing.assert_allclose(allocate_times(W, 8.0, "optimal", order=7), allocate_times(W, 8.0, "optimal"))
    np.testing.assert_allclose(allocate_times(W, 8.0, "optimal", order=9), allocate_times(W, 8.0, "optimal"))
    with pytest.raises(ValueError, match="order must be >= 7 for minimum snap, got 6"):
        allocate_times(W, 8.0, "optimal", order=6)
    np.testing.assert_allclose(
        allocate_times(W, 8.0, "optimal", order=5, derivative="jerk"), allocate_times(W, 8.0, "optimal", derivative=3)
    )
    with pytest.raises(ValueError, match=r"order must be <= 15 \(kin.minsnap.MAX_ORDER\)"):
        allocate_times(W, 8.0, "optimal", order=16)
    with pytest.raises(ValueError, match="order must be an integer"):
        allocate_times(W, 8.0, "optimal", order=7.0)
    # the allocation scales with the total (the cost is homogeneous in time), up to the range where every
    # allowed allocation still fits in floating point
    base = allocate_times(W, 8.0, "optimal")
    np.testing.assert_allclose(allocate_times(W, 8e12, "optimal"), base * 1e12, rtol=1e-5)
    np.testing.assert_allclose(allocate_times(W, 8e-12, "optimal"), base * 1e-12, rtol=1e-5)
    for total in (4e16, 4e-16):
        with pytest.raises(
            ValueError,
            match=re.escape(f"total = {total:g} s allows durations from") + ".* outside the "
            r"floating-point range",
        ):
            allocate_times(W, total, "optimal")
    start = [[50.0, 0.0, 0.0]]  # a given start velocity moves the optimum
    moved = allocate_times(W, 8.0, "optimal", start=start)
    assert np.abs(moved - base).max() > 1e-3 and moved.sum() == pytest.approx(8.0)
    J = min_snap(W, moved, start=start).cost()
    for i, j in ((0, 1), (1, 0), (2, 3)):
        shifted = moved.copy()
        shifted[i] += 1e-3
        shifted[j] -= 1e-3
        assert min_snap(W, shifted, start=start).cost() > J


def test_snap_matrix_small_orders_and_messages():
    assert not np.any(snap_matrix(2, 1e200))  # no entry reaches the snap: zeros
    assert snap_matrix(4, 1e40)[4, 4] == pytest.approx(576e40)  # T^1 only
    with pytest.raises(ValueError, match=r"T must be a finite number \(s\), got nan"):
        snap_matrix(5, np.nan)
    with pytest.raises(ValueError, match=r"T must be a positive number or a sympy expression, got Matrix\("):
        snap_matrix(5, sp.Matrix([1]))


def test_singular_kkt_is_reported(monkeypatch):
    def singular(*args, **kwargs):
        raise RuntimeError("Factor is exactly singular")

    monkeypatch.setattr(ms_qp.spla, "splu", singular)
    with pytest.raises(
        ValueError,
        match=r"the constraints do not determine the trajectory \(the KKT system is "
        r"singular\): the order is too low for them, or active bounds conflict",
    ):
        min_snap(W4, T4, method="cvxpy")


def test_kkt_backward_error_is_checked(monkeypatch):
    monkeypatch.setattr(ms_qp, "BACKWARD_ERROR_TOL", 1e-30)
    with pytest.raises(
        ValueError,
        match=r"the KKT system of the QP was solved only to a backward error of .* "
        r"\(limit 1e-30\) for durations spread over a ratio of 2",
    ):
        min_snap(W4, T4, method="cvxpy")


@pytest.mark.parametrize(
    "status, match",
    [
        ("infeasible_inaccurate", "the minimum-snap QP is infeasible: no trajectory meets the degree constraints"),
        ("infeasible", "the minimum-snap QP is infeasible: no trajectory meets the degree constraints"),
        ("user_limit", r"did not report an optimal solution \(status: user_limit\)"),
    ],
)
def test_solver_statuses(monkeypatch, status, match):
    import cvxpy as cp

    def answers(self, *args, **kwargs):  # a value, but the status the test asks for
        for v in self.variables():
            v.value = np.zeros(v.shape)
        self._status = status

    monkeypatch.setattr(cp.Problem, "solve", answers)
    with pytest.raises(ValueError, match=match):
        min_snap(TABLE2[:, :3], [2.0, 2.0, 2.0, 2.0], order=5)


def test_polishing_with_degree_constraints_and_an_active_bound():
    W = TABLE2[:, :3]
    T = np.array([2.0, 1.0, 2.5, 2.5])
    t = np.linspace(0, 8, 2001)
    peak = np.abs(min_snap(W, T, order=6)(t, 1)).max()
    bounded = min_snap(W, T, order=6, max_speed=0.9 * peak, samples_per_segment=30)
    assert bounded.report.polished and bounded.order == 6
    s = (np.arange(30) + 0.5) / 30
    samples = np.concatenate([b + s * d for b, d in zip(bounded.breaks[:-1], T)])
    assert np.abs(bounded(samples, 1)).max() <= 0.9 * peak * (1 + 1e-7)
    assert np.abs(bounded(samples, 1)).max() >= 0.9 * peak * (1 - 1e-7)  # active: on the bound


def test_bounds_with_unequal_durations_are_in_physical_units():
    W = np.array([[0.0, 0.0], [100.0, 10.0], [100.0, 100.0]])
    T = np.array([3.0, 4.0])  # the shortest is not 1 s
    t = np.linspace(0, 7, 1401)
    free = min_snap(W, T)
    peak_v, peak_a = np.abs(free(t, 1)).max(), np.abs(free(t, 2)).max()
    bounded = min_snap(W, T, max_speed=0.95 * peak_v, max_accel=0.97 * peak_a, samples_per_segment=40)
    s = (np.arange(40) + 0.5) / 40
    samples = np.concatenate([s * 3.0, 3.0 + s * 4.0])
    assert np.abs(bounded(samples, 1)).max() <= 0.95 * peak_v * (1 + 1e-7)
    assert np.abs(bounded(samples, 2)).max() <= 0.97 * peak_a * (1 + 1e-7)
    assert (
        max(np.abs(bounded(samples, 1)).max() / (0.95 * peak_v), np.abs(bounded(samples, 2)).max() / (0.97 * peak_a))
        > 1 - 1e-6
    )  # and some bound is active
    with pytest.raises(ValueError, match="max_speed must be positive, got"):
        min_snap(W, T, max_speed=0.0)


def test_more_messages():
    with pytest.raises(ValueError, match=r"keep_out radius must be a finite number \(mm\)"):
        min_snap(W4, T4, keep_out=([0.0, 0.0], np.nan))
    traj = min_snap(W4, T4)
    with pytest.raises(ValueError, match="nu must be >= 0"):
        traj.jumps(-1)
    assert traj.jumps(9).shape == (2, 2) and traj.jumps(7).shape == (2, 2)
