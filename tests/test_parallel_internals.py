"""White-box tests of kin.parallel's private steps: one leg on floats and arrays, the univariate polynomial of the direct kinematics, its roots and polish."""

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import kin.parallel as P
import kin.parallel.fk as P_fk
import kin.parallel.model as P_model
from kin.errors import SelfMotion
from kin.parallel import FK_NEWTON_STEPS, Planar3RRR


def test_theta_is_in_minus_pi_pi():
    leg = P_model._Leg(1.0, -1.0, -1e-300, 0.0, 0.0)  # atan2 rounds to -pi here
    assert P_model._theta(P_model._MATH, leg, 1.0) == math.pi
    assert float(P_model._theta(P_model._NUMPY, leg, 1.0)) == math.pi
    leg = P_model._Leg(1.0, -1.0, -0.0, 0.0, 0.0)
    assert P_model._theta(P_model._MATH, leg, 1.0) == math.pi
    assert P_model._theta(P_model._MATH, P_model._Leg(1.0, -1.0, 1e-300, 0.0, 0.0), 1.0) == math.pi


def same_pose(a, b):
    """Distance between poses: position (mm) and angle (rad, wrapped)."""
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]), abs(math.remainder(a[2] - b[2], 2 * math.pi)))


def test_univariate_is_a_trigonometric_polynomial_of_degree_3():
    """8 samples determine F exactly: its series from their FFT reproduces F anywhere (and 64 samples see no
    frequency above 3)."""
    robot = Planar3RRR()
    rng = np.random.default_rng(7)
    for _ in range(5):
        theta = rng.uniform(-np.pi, np.pi, 3)
        s = robot.R
        E = ((robot.base_joints[:, 0] + 1j * robot.base_joints[:, 1]) + robot.SA * np.exp(1j * theta)) / s
        c = np.fft.rfft(P_fk._univariate(P_model._SAMPLES, E, robot.r / s, robot.L / s).F) / 8
        alpha = rng.uniform(-np.pi, np.pi, 50)
        series = c[0].real + 2 * sum((c[k] * np.exp(1j * k * alpha)).real for k in (1, 2, 3))
        direct = P_fk._univariate(np.exp(1j * alpha), E, robot.r / s, robot.L / s).F
        np.testing.assert_allclose(series, direct, rtol=1e-12, atol=1e-12 * np.abs(c).max())
        c64 = np.fft.rfft(P_fk._univariate(np.exp(2j * np.pi * np.arange(64) / 64), E, robot.r / s, robot.L / s).F) / 64
        assert np.abs(c64[4:]).max() < 1e-13 * np.abs(c64).max() < np.abs(c64[3])


def half_angle_product(alpha, roots, pair=None):
    """prod sin((alpha - root) / 2) over an even number of roots, times (c + cos(alpha - delta)) for pair =
    (c, delta): a trigonometric polynomial of degree 3 with exactly those real roots."""
    out = np.prod([np.sin(0.5 * (np.asarray(alpha) - g)) for g in roots], axis=0)
    return out if pair is None else out * (pair[0] + np.cos(np.asarray(alpha) - pair[1]))


def test_orientations_are_the_real_roots_whichever_sample_leads(rng):
    """The sextic in tan((alpha - beta) / 2) has the same real roots for every choice of the leading sample,
    roots at a sample (t = 0 for the opposite one) included; a pair of complex roots is left out."""
    samples = 2 * np.pi * np.arange(8) / 8
    cases = [(rng.uniform(-np.pi, np.pi, 6), None) for _ in range(20)]
    cases += [(rng.uniform(-np.pi, np.pi, 4), (rng.uniform(1.2, 3.0), rng.uniform(-np.pi, np.pi))) for _ in range(20)]
    cases.append((np.array([samples[1], samples[3], 0.4, -2.0, 2.9, -0.7]), None))  # roots at two samples
    for roots, pair in cases:
        F = half_angle_product(samples, roots, pair)
        want = np.sort(np.angle(np.exp(1j * roots)))
        for j in np.nonzero(np.abs(F) >= 0.05 * np.abs(F).max())[0]:
            got = np.sort(P_fk._orientations(F, int(j)))
            assert len(got) == len(want)
            gap = np.abs(np.angle(np.exp(1j * (got[:, None] - want[None, :])))).min(axis=1)
            assert gap.max() < 1e-9


def test_orientations_fall_back_to_numpy_where_geev_reports_failure(monkeypatch, rng):
    samples = 2 * np.pi * np.arange(8) / 8
    F = half_angle_product(samples, rng.uniform(-np.pi, np.pi, 6))
    j = int(np.abs(F).argmax())
    want = np.sort(P_fk._orientations(F, j))
    geev = P_fk._DGEEV
    monkeypatch.setattr(P_fk, "_DGEEV", lambda *args, **kwargs: (*geev(*args, **kwargs)[:4], 1))  # info = 1
    np.testing.assert_allclose(np.sort(P_fk._orientations(F, j)), want, atol=1e-12)
    monkeypatch.setattr(np.linalg, "eigvals", lambda M: np.array([]))  # the fallback is what answers
    assert P_fk._orientations(F, j) == []


def legs_of(robot, pose, mode):
    theta = robot.ik(*pose, mode)
    s = robot._scale
    E = ((robot.base_joints[:, 0] + 1j * robot.base_joints[:, 1]) + robot.SA * np.exp(1j * theta)) / s
    return E.tolist(), [robot.r / s * u for u in np.exp(1j * P.PHI).tolist()], robot.L / s, s


def test_newton_converges_quadratically_from_a_perturbed_start():
    robot = Planar3RRR()
    pose = np.array([30.0, -20.0, 0.3])
    e, rU, L, s = legs_of(robot, pose, "-+-")
    C0, a0 = complex(30.5, -20.4) / s, 0.3 + 3e-3
    C, a, res, taken, _ = P_fk._newton(C0, a0, e, rU, L)
    assert res < 1e-15 and same_pose((C.real * s, C.imag * s, a), pose) < 1e-11
    assert 3 <= taken <= 5 < FK_NEWTON_STEPS  # stops once converged, well before the limit
    _, _, res1, taken1, _ = P_fk._newton(C0, a0, e, rU, L, steps=1)
    C00, a00, res0, taken0, _ = P_fk._newton(C0, a0, e, rU, L, steps=0)
    assert (taken0, taken1) == (0, 1)
    assert res0 > 1e-4 > res1 > 1e-12  # one step is not enough: the loop really iterates
    assert (C00, a00) == (C0, a0)
    _, _, resc, takenc, _ = P_fk._newton(C, a, e, rU, L)  # already converged: no step at all
    assert takenc == 0 and resc == res


def test_newton_step_is_the_linear_solve_and_falls_back_to_least_squares(monkeypatch):
    robot = Planar3RRR()
    pose = np.array([30.0, -20.0, 0.3])
    e, rU, L, s = legs_of(robot, pose, "-+-")
    C0, a0 = complex(30.5, -20.4) / s, 0.3 + 3e-3
    p, w, m, _ = P_fk._legs(C0, a0, e, rU, L)
    J = np.array([[wi.real, wi.imag, -(wi.conjugate() * pi).imag] for wi, pi in zip(w, p)])
    d = np.linalg.solve(J, [0.5 * (mi - L) * (mi + L) for mi in m])
    dC, da = P_fk._newton_step(p, w, m, L)
    np.testing.assert_allclose([dC.real, dC.imag, da], d, rtol=1e-12, atol=1e-15)
    want = P_fk._newton(C0, a0, e, rU, L)
    monkeypatch.setattr(P_fk, "_newton_step", lambda *args: None)  # as if every matrix were singular
    got = P_fk._newton(C0, a0, e, rU, L)
    assert abs(got[0] - want[0]) < 1e-14 and abs(got[1] - want[1]) < 1e-14
    assert got[3] == want[3] and got[2] < 1e-15


def test_newton_stops_at_a_step_to_far_away_inf_or_nan(monkeypatch):
    """A diverging step ends the search with the best iterate (no OverflowError from abs() of a huge complex)."""
    robot = Planar3RRR()
    e, rU, L, s = legs_of(robot, np.array([30.0, -20.0, 0.3]), "-+-")
    C0, a0 = complex(30.5, -20.4) / s, 0.3 + 3e-3
    start = P_fk._legs(C0, a0, e, rU, L)[3]
    for step in [(complex(1.5e308, 1.5e308), 0.0), (0j, 1e200), (complex(math.nan, 0.0), 0.0), (0j, math.inf)]:
        monkeypatch.setattr(P_fk, "_newton_step", lambda *args, step=step: step)
        assert P_fk._newton(C0, a0, e, rU, L)[:4] == (C0, a0, start, 1)


def test_distinct_of_two_rows_and_of_positions():
    X = np.array([[0.1, 0.2, 0.5], [0.1, 0.2 + 0.7e-9, 0.5]])  # 0.7e-9 apart in y only: one pose
    assert len(P_fk._distinct(X)) == 1
    assert len(P_fk._distinct(X + [[0, 0, 0], [0, 0.5e-9, 0]])) == 2  # 1.2e-9 apart: two
    assert len(P_fk._distinct(np.array([[0.1, 0.2, 0.5], [0.1 + 2e-9, 0.2, 0.5]]))) == 2
    assert len(P_fk._distinct(np.array([[0.1, 0.2, 0.5], [0.1, 0.2, 0.5 + 2e-9]]))) == 2
    assert len(P_fk._distinct(X[:1])) == 1 and len(P_fk._distinct(X[:0])) == 0


def test_distinct_merges_only_the_same_pose():
    X = np.array([[0.1, 0.2, np.pi - 1e-12], [0.1, 0.2, -np.pi + 1e-12], [0.1, 0.2 + 1e-6, 0.5], [0.1, 0.2, 0.5]])
    out = P_fk._distinct(X)
    assert len(out) == 3
    np.testing.assert_array_equal(out[0], X[0])


def scaled_elbows(robot, theta):
    s = robot._scale
    return ((robot.base_joints[:, 0] + 1j * robot.base_joints[:, 1]) + robot.SA * np.exp(1j * np.asarray(theta))) / s


def test_rotation_sample_solves_the_linear_step_at_eight_orientations(rng):
    """C(alpha) of the sample satisfies legs 2 and 3 minus leg 1 (the linear step) at each listed alpha."""
    robot = Planar3RRR()
    E = scaled_elbows(robot, rng.uniform(-np.pi, np.pi, 3))
    r, L = robot.r / robot._scale, robot.L / robot._scale
    X = P_fk._rotation_sample(E, r, L)
    np.testing.assert_allclose(X[:, 2], np.pi * np.arange(-3, 5) / 4, atol=1e-15)
    a = r * np.exp(1j * X[:, 2])[:, None] * np.exp(1j * P.PHI) - E
    C = X[:, 0] + 1j * X[:, 1]
    sq = np.abs(C[:, None] + a) ** 2
    np.testing.assert_allclose(sq[:, 1:] - sq[:, :1], 0.0, atol=1e-12)


def test_on_continuum_tells_members_from_isolated_poses(rng):
    robot = Planar3RRR()
    E = scaled_elbows(robot, rng.uniform(-np.pi, np.pi, 3))
    r, L = robot.r / robot._scale, robot.L / robot._scale
    sample = P_fk._rotation_sample(E, r, L)
    rotation = P_fk._Continuum(False, sample, 0j)
    off = sample + [1e-3, -1e-3, 0.0]
    members = P_fk._on_continuum(rotation, np.vstack([sample, off]), E, r, L)
    assert members.tolist() == [True] * len(sample) + [False] * len(sample)
    translation = P_fk._Continuum(True, np.array([[0.1, 0.2, 0.5], [0.3, 0.1, 0.5]]), 0j)
    X = np.array(
        [
            [5.0, 5.0, 0.5 + 2 * np.pi],
            [0.0, 0.0, 0.5 + 1e-3],
            [0.0, 0.0, -0.5],
            [1.0, 1.0, 0.5 - 1e-9],
            [0.1, 0.2, 0.5 + np.pi],
        ]
    )
    assert P_fk._on_continuum(translation, X, E, r, L).tolist() == [True, False, False, True, False]


def test_distinct_skips_the_pairwise_comparison_when_the_orientations_are_apart(monkeypatch):
    X = np.array([[0.1, 0.2, -3.0], [0.1, 0.2, 0.5], [0.1, 0.2, 0.5 + 2.5e-9], [5.0, 0.2, 3.1]])
    assert len(P_fk._distinct(X)) == 4  # 2.5e-9 rad apart: beyond twice FK_SAME_POSE_TOL, no pair compared

    def boom(*args):
        raise AssertionError("compared pairwise")

    monkeypatch.setattr(P_fk.np, "hypot", boom)
    np.testing.assert_array_equal(P_fk._distinct(X), X)
    close = X.copy()
    close[2, 2] = 0.5 + 1.5e-9  # within twice the tolerance of its neighbour: the pairs are compared
    with pytest.raises(AssertionError, match="compared pairwise"):
        P_fk._distinct(close)
    wrapped = np.array([[0.1, 0.2, np.pi - 0.5e-9], [0.1, 0.2, -np.pi + 0.5e-9]])  # 1e-9 apart across +-pi
    with pytest.raises(AssertionError, match="compared pairwise"):
        P_fk._distinct(wrapped)


# ------------------------------------------------------------------------------------------ near a self-motion
def test_radius_is_the_first_order_bound_from_the_inverse_jacobian():
    """_radius = sqrt(3) (max |w_i| + L) / 2 ||J^-1||_F with J built here by numpy, and it bounds a real error:
    a pose moved by dX off an exact one has legs off by rho with |dX| <= rho * radius (to first order)."""
    robot = Planar3RRR()
    pose = np.array([30.0, -20.0, 0.3])
    e, rU, L, s = legs_of(robot, pose, "-+-")
    C, a = complex(pose[0], pose[1]) / s, pose[2]
    p, w, m, _ = P_fk._legs(C, a, e, rU, L)
    J = np.array([[wi.real, wi.imag, -(wi.conjugate() * pi).imag] for wi, pi in zip(w, p)])
    want = math.sqrt(3) * (max(m) + L) / 2 * np.linalg.norm(np.linalg.inv(J))
    assert P_fk._radius(p, w, m, L) == pytest.approx(want, rel=1e-12)
    rng = np.random.default_rng(5)
    for _ in range(20):
        d = rng.normal(size=3) * 1e-7
        *_, rho = P_fk._legs(C + complex(d[0], d[1]), a + d[2], e, rU, L)
        assert np.linalg.norm(d) <= rho * P_fk._radius(p, w, m, L)
    singular = (w[0], w[0], w[0])  # three equal rows: no inverse
    assert P_fk._radius(p, singular, m, L) == math.inf


def test_self_motion_distance_is_zero_at_a_self_motion_and_grows_with_the_offset():
    robot = Planar3RRR(r=290.0)
    s = robot._scale
    r, L = robot.r / s, robot.L / s
    E = scaled_elbows(robot, [0.5, 0.5, 0.5])
    assert P_fk._self_motion_distance(E.tolist(), r, L) < 1e-15  # a translated copy of the platform
    u = np.exp(1j * P.PHI)
    for d in (1e-3, 1e-6, 1e-9):
        moved = scaled_elbows(robot, [0.5, 0.5 + d, 0.5])
        centred = moved - moved.mean()
        spread = lambda a, c=centred: np.abs(c - r * np.exp(1j * a) * u)  # noqa: E731
        best = minimize_scalar(
            lambda a, f=spread: np.sum(f(a) ** 2), bounds=(-0.1, 0.1), method="bounded", options={"xatol": 1e-14}
        )
        want = spread(best.x).max()  # the centres' spread at the best-fitting turn, by a scalar search
        assert P_fk._self_motion_distance(moved.tolist(), r, L) == pytest.approx(want, rel=1e-6)
        assert 0.2 * robot.SA * d / s < want < robot.SA * d / s  # of the order of E_2's move
    coinciding = Planar3RRR(SA=290.0, L=130.0, R=290.0, r=130.0)  # elbows at the centre, L = r: a rotation
    E = scaled_elbows(coinciding, np.radians([270.0, 30.0, 150.0])).tolist()
    assert P_fk._self_motion_distance(E, coinciding.r / 290.0, coinciding.L / 290.0) < 1e-15


def test_resolve_merges_poses_within_their_radii_and_keeps_the_first():
    robot = Planar3RRR()
    rows = [(0.1, 0.2, 0.5 + 1e-12), (0.1 + 3e-8, 0.2, 0.5), (0.3, 0.2, 0.5), (0.1, 0.2, -1.0)]
    out = P_fk._resolve(robot, np.zeros(3), rows, [2e-8, 2e-8, 1e-14, 1e-14], 1e-7)
    assert out == [rows[3], rows[1], rows[2]]  # 3e-8 apart, within 4e-8: one mode, the first by alpha kept
    out = P_fk._resolve(robot, np.zeros(3), rows, [1e-8, 1e-8, 1e-14, 1e-14], 1e-7)
    assert len(out) == 4  # within 2e-8 only: two
    far = [(0.1, 0.2, 0.5), (0.1 + 1.5e-6, 0.2, 0.5), (0.3, 0.2, 0.5)]  # 1.5e-6 apart, radii summing to 1.8e-6
    assert len(P_fk._resolve(robot, np.zeros(3), far, [9e-7, 9e-7, 1e-14], 1e-7)) == 3  # merging capped at 1e-6
    with pytest.raises(SelfMotion, match=r"fixes 1 of the 2 poses only to 0\.00058 mm, above FK_RANK_TOL \* 290"):
        P_fk._resolve(robot, np.zeros(3), far[1:], [2e-6, 1e-14], 1e-7)
    seven = [(0.1 * k, 0.0, 0.0) for k in range(7)]
    with pytest.raises(SelfMotion, match="7 poses remain apart, more than a 3-RRR's six"):
        P_fk._resolve(robot, np.zeros(3), seven, [1e-14] * 7, 1e-7)
