"""White-box tests of kin.parallel's private steps: one leg on floats and arrays, the univariate polynomial of the direct kinematics, its roots and polish."""

import math

import numpy as np
import pytest

import kin.parallel as P
import kin.parallel.fk as P_fk
import kin.parallel.model as P_model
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


def test_companion_roots_trim_each_end_alone():
    lead = np.array([2.0, -3.0, 1.0, 0.0], dtype=complex)  # (z - 1)(z - 2), a zero leading term
    np.testing.assert_allclose(np.sort_complex(P_fk._companion_roots(lead)), [1.0, 2.0], atol=1e-12)
    trail = np.array([0.0, 2.0, -3.0, 1.0], dtype=complex)  # z (z - 1)(z - 2): the root 0 dropped
    np.testing.assert_allclose(np.sort_complex(P_fk._companion_roots(trail)), [1.0, 2.0], atol=1e-12)
    inner = np.array([1.0, 0.0, -1.0], dtype=complex)  # a zero inside stays
    np.testing.assert_allclose(np.sort_complex(P_fk._companion_roots(inner)), [-1.0, 1.0], atol=1e-12)
    # negligible means relative to the largest coefficient: 1e-14 against 1e4 is dropped, against 1 it is not
    tiny = np.array([2e4, -3e4, 1e4, 1e-14], dtype=complex)
    assert P_fk._companion_roots(tiny).size == 2
    assert P_fk._companion_roots(np.array([2.0, -3.0, 1.0, 1e-14], dtype=complex)).size == 3


def test_companion_roots_match_numpy_and_drop_vanishing_ends(rng):
    for degree in (1, 2, 4, 6):
        c = rng.normal(size=degree + 1) + 1j * rng.normal(size=degree + 1)
        ours = np.sort_complex(P_fk._companion_roots(c))
        theirs = np.sort_complex(np.roots(c[::-1]))
        np.testing.assert_allclose(ours, theirs, rtol=1e-9)
    c = np.array([0.0, 0.0, 2.0, -3.0, 1.0, 0.0, 1e-30], dtype=complex)  # z^2 (z - 1)(z - 2): a degree-2 core
    np.testing.assert_allclose(np.sort_complex(P_fk._companion_roots(c)), [1.0, 2.0], atol=1e-12)
    assert P_fk._companion_roots(np.array([0.0, 3.0, 0.0], dtype=complex)).size == 0


def test_polish_converges_quadratically_from_a_perturbed_start():
    robot = Planar3RRR()
    pose = np.array([30.0, -20.0, 0.3])
    theta = robot.ik(*pose, "-+-")
    s = robot._scale
    E = ((robot.base_joints[:, 0] + 1j * robot.base_joints[:, 1]) + robot.SA * np.exp(1j * theta)) / s
    start = ((pose + [0.5, -0.4, 3e-3]) * [1 / s, 1 / s, 1])[None, :]
    r, L = robot.r / s, robot.L / s
    X, res, taken = P_fk._polish(start, E, r, L)
    assert res[0] < 1e-15 and same_pose(X[0] * [s, s, 1], pose) < 1e-11
    assert 3 <= taken <= 5 < FK_NEWTON_STEPS  # stops once converged, well before the limit
    X1, res1, taken1 = P_fk._polish(start, E, r, L, steps=1)
    X0, res0, taken0 = P_fk._polish(start, E, r, L, steps=0)
    assert (taken0, taken1) == (0, 1)
    assert res0[0] > 1e-4 > res1[0] > 1e-12  # one step is not enough: the loop really iterates
    np.testing.assert_array_equal(X0, start)
    Xc, resc, takenc = P_fk._polish(X, E, r, L)  # already converged: no step at all
    assert takenc == 0 and resc[0] == res[0]


def test_polish_falls_back_to_least_squares(monkeypatch):
    robot = Planar3RRR()
    pose = np.array([30.0, -20.0, 0.3])
    theta = robot.ik(*pose, "-+-")
    s = robot._scale
    E = ((robot.base_joints[:, 0] + 1j * robot.base_joints[:, 1]) + robot.SA * np.exp(1j * theta)) / s
    start = ((pose + [0.5, -0.4, 3e-3]) * [1 / s, 1 / s, 1])[None, :]
    want = P_fk._polish(start, E, robot.r / s, robot.L / s)

    def singular(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    monkeypatch.setattr(np.linalg, "solve", singular)
    got = P_fk._polish(start, E, robot.r / s, robot.L / s)
    np.testing.assert_allclose(got[0], want[0], atol=1e-14)
    assert got[2] == want[2] and got[1][0] < 1e-15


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
