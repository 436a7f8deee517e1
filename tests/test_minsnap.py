"""Minimum-snap trajectories (Part III): the report's example, fast vs cvxpy, optimality, errors."""

import numpy as np
import pytest
import sympy as sp

from kin.minsnap import allocate_times, min_snap, qp_matrices, snap_matrix


def test_report_example_coefficients():
    traj = min_snap([0.0, 1.0], [1.0], order=5, start=[[1.0], [0.0]], end=[[0.0], [0.0]], method="cvxpy")
    np.testing.assert_allclose(traj.coefficients[0, ::-1, 0], [3, -7, 4, 0, 1, 0], atol=1e-6)
    assert traj.info["status"] == "optimal"


def test_snap_matrix_symbolic_matches_integral():
    T = sp.Symbol("T", positive=True)
    a = sp.symbols("a0:6")
    x = sum(a[i] * sp.Symbol("t") ** i for i in range(6))
    J = sp.integrate(sp.diff(x, sp.Symbol("t"), 4) ** 2, (sp.Symbol("t"), 0, T))
    Q = sp.Matrix(snap_matrix(5, T))
    vec = sp.Matrix(a)
    assert sp.expand((vec.T * Q * vec)[0] - J) == 0
    assert snap_matrix(5)[5, 5] == 4800 and snap_matrix(5)[4, 4] == 576 and snap_matrix(5)[4, 5] == 1440


@pytest.mark.parametrize("seed", range(6))
def test_fast_and_cvxpy_agree(seed):
    rng = np.random.default_rng(seed)
    M, D = rng.integers(1, 9), rng.integers(1, 4)
    W = rng.normal(0, 200, (M + 1, D))
    T = rng.uniform(0.3, 4.0, M)
    k0, k1 = rng.integers(0, 4, 2)
    start, end = rng.normal(0, 50, (k0, D)), rng.normal(0, 50, (k1, D))
    fast = min_snap(W, T, start=start, end=end, method="fast")
    qp = min_snap(W, T, start=start, end=end, method="cvxpy")
    t = np.linspace(0, T.sum(), 400)
    scale = np.abs(W).max()
    assert np.abs(fast(t) - qp(t)).max() <= 1e-6 * scale
    assert abs(fast.snap_cost() - qp.snap_cost()) <= 1e-6 * qp.snap_cost()
    for traj in (fast, qp):
        assert traj.info["residual"] <= 1e-8
        np.testing.assert_allclose(traj(np.concatenate([[0], np.cumsum(T)])), W, atol=1e-8 * scale)
    if k0:
        np.testing.assert_allclose(fast([0.0], nu=1)[0], start[0], atol=1e-8 * scale)


def test_cost_does_not_decrease_in_feasible_directions(rng):
    W = rng.normal(0, 100, (5, 2))
    T = rng.uniform(0.5, 2.0, 4)
    traj = min_snap(W, T)
    from kin.minsnap import _inputs
    Wc, Tc, v0, v1 = _inputs(W, T, None, None, 7)
    Q, A, _ = qp_matrices(Wc, Tc, v0, v1, 7)
    null = np.linalg.svd(A.toarray())[2][A.shape[0]:]          # feasible directions: A z = 0
    x = traj.normalised.reshape(-1, 2)
    base = np.einsum("id,ij,jd->", x, Q.toarray(), x)
    for _ in range(10):
        z = null.T @ rng.normal(size=(len(null), 2))
        for eps in (1e-3, 1.0):
            y = x + eps * z * np.abs(x).max()
            assert np.einsum("id,ij,jd->", y, Q.toarray(), y) >= base * (1 - 1e-12)


def test_higher_derivatives_come_out_continuous(rng):
    W = rng.normal(0, 100, (6, 3))
    traj = min_snap(W, rng.uniform(0.5, 2, 5))
    scale = np.abs(W).max()
    for nu in (4, 5, 6):
        T = traj.durations
        local = np.minimum(T[:-1], T[1:])[:, None] ** nu
        assert np.abs(traj.jumps(nu) * local).max() <= 1e-8 * scale
    assert np.abs(traj.jumps(7)).max() > 1e-6              # only up to the 6th


def test_wide_duration_spread_is_solved():
    rng = np.random.default_rng(11)
    M = 30
    T = np.exp(rng.uniform(np.log(0.02), np.log(50), M))
    W = rng.normal(0, 100, (M + 1, 3))
    fast = min_snap(W, T, method="fast")
    qp = min_snap(W, T, method="cvxpy")
    assert fast.info["residual"] <= 1e-6 and qp.info["residual"] <= 1e-6 and qp.info["status"] == "optimal"
    assert abs(fast.snap_cost() - qp.snap_cost()) <= 1e-8 * qp.snap_cost()


def test_speed_bound_is_respected():
    W = np.array([[0.0, 0.0], [100.0, 0.0], [100.0, 100.0]])
    T = np.array([2.0, 2.0])
    free = min_snap(W, T)
    t = np.linspace(0, 4, 801)
    peak = np.abs(free(t, 1)).max()
    bounded = min_snap(W, T, max_speed=0.9 * peak, samples_per_segment=60)
    assert bounded.info["method"] == "cvxpy"
    assert np.abs(bounded(t, 1)).max() <= 0.9 * peak * 1.02       # imposed at samples: a little slack between
    assert bounded.snap_cost() >= free.snap_cost()


def test_keep_out_sphere():
    W = np.array([[0.0, 0.0, 0.0], [200.0, 0.0, 0.0]])
    traj = min_snap(W, [4.0], order=11, keep_out=([100.0, 10.0, 0.0], 40.0), samples_per_segment=80)
    p = traj(np.linspace(0, 4, 400))
    assert np.linalg.norm(p - [100.0, 10.0, 0.0], axis=1).min() >= 40.0 - 1.0


def test_time_allocation():
    W = np.array([[0.0, 0], [3.0, 4.0], [3.0, 5.0], [10.0, 5.0]])
    np.testing.assert_allclose(allocate_times(W, 9.0, "equal"), [3.0, 3.0, 3.0])
    np.testing.assert_allclose(allocate_times(W, 13.0, "distance"), [5.0, 1.0, 7.0])
    best = allocate_times(W, 9.0, "optimal")
    assert np.isclose(best.sum(), 9.0)
    for other in (allocate_times(W, 9.0, "equal"), allocate_times(W, 9.0, "distance")):
        assert min_snap(W, best).snap_cost() <= min_snap(W, other).snap_cost()


@pytest.mark.parametrize("kwargs, match", [
    (dict(waypoints=[[0.0]], durations=[]), "at least 2 waypoints"),
    (dict(waypoints=[0.0, 1.0, 2.0], durations=[1.0, 0.0]), "segment 1 has duration 0"),
    (dict(waypoints=[0.0, 1.0], durations=[-1.0]), "must be positive"),
    (dict(waypoints=[0.0, 1.0, 2.0], durations=[1.0]), "durations must have shape"),
    (dict(waypoints=[0.0, np.nan], durations=[1.0]), "finite"),
    (dict(waypoints=[[0.0, 1.0], [1.0, 2.0]], durations=[1.0], start=np.zeros((3, 3))), "start must have shape"),
    (dict(waypoints=[0.0, 1.0], durations=[1.0], order=5), "order 5 is too low"),
    (dict(waypoints=[0.0, 1.0], durations=[1.0], order=9, method="fast"), 'use method="cvxpy"'),
    (dict(waypoints=[0.0, 1.0], durations=[1.0], max_speed=1.0, method="fast"), 'use method="cvxpy"'),
    (dict(waypoints=[0.0, 10.0], durations=[1.0], max_speed=5.0), "max_speed is infeasible: segment 0"),
    (dict(waypoints=[0.0, 1.0], durations=[1.0], method="osqp"), "method must be one of"),
])
def test_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        min_snap(**kwargs)
