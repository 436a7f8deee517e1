"""Velocity kinematics of the arm (issue 12): Jacobians, det J, manipulability, singularities, resolved rate.

Expected values come from outside the code under test: central differences of ``arm.fk``, the frames of
``arm.transforms`` crossed by hand, and a closed form of det J written out here.
"""

import math
import warnings

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given
from hypothesis import strategies as st

from kin.lynx import DAMPING, DIMENSIONS, SINGULARITIES, THETA, Lynxmotion

from .conftest import ARMS

ARM_IDS = list(ARMS)
angle = st.floats(-math.pi, math.pi, allow_nan=False)
joints = st.lists(angle, min_size=5, max_size=5).map(np.array)


def random_q(rng, n):
    return rng.uniform(-np.pi, np.pi, (n, 5))


def central_jacobian(arm, q, h=1e-5):
    """d fk / dq by central differences, column by column (the reference)."""
    cols = []
    for k in range(5):
        e = np.zeros(5)
        e[k] = h
        cols.append((arm.fk(q + e) - arm.fk(q - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def det_by_hand(arm, q):
    """-L1 L2 sin(theta3) r with r the radial distance of the end of the chain, written out here."""
    t2, t3, t4 = q[..., 1], q[..., 2], q[..., 3]
    r = arm.L1 * np.cos(t2) + arm.L2 * np.cos(t2 + t3) + arm.L3 * np.sin(t2 + t3 + t4)
    return -arm.L1 * arm.L2 * np.sin(t3) * r


# ------------------------------------------------------------------------------------ the analytic Jacobian


@pytest.mark.parametrize("name", ARM_IDS)
def test_jacobian_matches_central_differences(name, rng):
    arm = Lynxmotion(**ARMS[name])
    q = random_q(rng, 300)
    J = arm.jacobian(q)
    fd = central_jacobian(arm, q)
    rel = np.abs(J - fd).max(axis=(1, 2)) / np.abs(J).max(axis=(1, 2))  # relative to the largest entry
    assert J.shape == (300, 5, 5)
    assert rel.max() <= 1e-6
    np.testing.assert_array_equal(J[:, 3], np.broadcast_to([0, 1, 1, 1, 0], (300, 5)))  # psi = t2 + t3 + t4
    np.testing.assert_array_equal(J[:, 4], np.broadcast_to([0, 0, 0, 0, 1], (300, 5)))  # mu = t5


@pytest.mark.parametrize("name", ARM_IDS)
def test_single_call_is_the_batch_row(name, rng):
    arm = Lynxmotion(**ARMS[name])
    q = random_q(rng, 4)
    for fn in (arm.jacobian, arm.geometric_jacobian):
        batch = fn(q)
        for i in range(4):
            np.testing.assert_allclose(fn(q[i]), batch[i], rtol=0, atol=1e-12)
            np.testing.assert_allclose(fn(q[i].tolist()), batch[i], rtol=0, atol=1e-12)  # the math fast path
    np.testing.assert_allclose(arm.manipulability(q[0]), arm.manipulability(q)[0], rtol=1e-15)
    assert isinstance(arm.manipulability(q[0]), float)


def test_jacobian_of_the_report_arm_at_home():
    # stretched along x with the wrist offset down: x moves with theta2..4 through L3, y with theta1 through 600 mm
    J = Lynxmotion().jacobian([0.0, 0.0, 0.0, 0.0, 0.0])
    np.testing.assert_allclose(J[:3], [[0, 150, 150, 150, 0], [600, 0, 0, 0, 0], [0, 600, 300, 0, 0]], atol=1e-12)


def test_symbolic_jacobian_is_the_derivative_of_eq6():
    arm = Lynxmotion()
    J = arm.symbolic_jacobian(symbolic_dimensions=True)
    pose = sp.Matrix([*arm.symbolic_position(symbolic_dimensions=True), THETA[1] + THETA[2] + THETA[3], THETA[4]])
    assert sp.simplify(J - pose.jacobian(THETA)) == sp.zeros(5, 5)
    assert J.free_symbols <= set(THETA) | set(DIMENSIONS)
    assert arm.symbolic_jacobian()[0, 1].free_symbols <= set(THETA)  # numbers substituted


def test_jacobian_dot_is_the_time_derivative_of_the_jacobian(rng):
    arm = Lynxmotion(**ARMS["L1!=L2"])
    q, qd = random_q(rng, 50), rng.normal(size=(50, 5))
    h = 1e-6
    fd = (arm.jacobian(q + h * qd) - arm.jacobian(q - h * qd)) / (2 * h)
    Jd = arm.jacobian_dot(q, qd)
    assert np.abs(Jd - fd).max() <= 1e-6 * np.abs(fd).max()
    np.testing.assert_array_equal(Jd[:, 3:], 0.0)
    np.testing.assert_allclose(arm.jacobian_dot(q[0], qd[0]), Jd[0], atol=1e-12)
    with pytest.raises(ValueError, match=r"qd must have the shape of q, \(5,\), got \(2, 5\)"):
        arm.jacobian_dot(q[0], qd[:2])


# ------------------------------------------------------------------------------------ the geometric Jacobian


@pytest.mark.parametrize("name", ARM_IDS)
def test_geometric_jacobian_from_the_frames(name, rng):
    arm = Lynxmotion(**ARMS[name])
    q = random_q(rng, 100)
    T = arm.transforms(q)  # (N, 5, 4, 4), computed independently of the Jacobians
    p = T[:, -1, :3, 3]
    z, o = T[:, :, :3, 2], T[:, :, :3, 3]  # joint i turns about z of frame {i} (modified DH)
    expected = np.concatenate([np.cross(z, p[:, None] - o), z], axis=-1).transpose(0, 2, 1)
    J0 = arm.geometric_jacobian(q)
    assert J0.shape == (100, 6, 5)
    np.testing.assert_allclose(J0, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(J0[:, :3], arm.jacobian(q)[:, :3], rtol=0, atol=1e-9)  # v rows = position rows


def test_geometric_jacobian_gives_the_angular_velocity(rng):
    # omega from the rotation: dR/dt R^T is the skew matrix of omega (central differences along a motion)
    arm = Lynxmotion(**ARMS["d1=0"])
    q, qd, h = random_q(rng, 20), rng.normal(size=(20, 5)), 1e-6
    R = arm.transforms(q)[:, -1, :3, :3]
    dR = (arm.transforms(q + h * qd)[:, -1, :3, :3] - arm.transforms(q - h * qd)[:, -1, :3, :3]) / (2 * h)
    W = dR @ R.transpose(0, 2, 1)
    omega = np.stack([W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]], axis=-1)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", arm.geometric_jacobian(q)[:, 3:], qd), omega, atol=1e-7)


# ------------------------------------------------------------------------------------ det J and manipulability


@pytest.mark.parametrize("name", ARM_IDS)
def test_det_against_the_closed_form(name, rng):
    arm = Lynxmotion(**ARMS[name])
    q = random_q(rng, 2000)
    expected = det_by_hand(arm, q)
    keep = np.abs(expected) > 1e-3 * arm.L1 * arm.L2 * (arm.L1 + arm.L2 + arm.L3)  # away from the singularities
    det = np.linalg.det(arm.jacobian(q[keep]))
    assert np.abs(det / expected[keep] - 1).max() <= 1e-12
    m = arm.manipulability(q)
    np.testing.assert_allclose(m, np.abs(expected), rtol=1e-13, atol=0)
    assert np.all(m >= 0)


@pytest.mark.slow  # sympy factors the 5 x 5 determinant
def test_det_factors_into_radial_distance_times_L1_L2_sin_theta3():
    arm = Lynxmotion()
    derived = arm.symbolic_jacobian_det(symbolic_dimensions=True)  # sympy's factorisation of det J
    d1, L1, L2, L3 = DIMENSIONS
    t1, t2, t3, t4, t5 = THETA
    r = L1 * sp.cos(t2) + L2 * sp.cos(t2 + t3) + L3 * sp.sin(t2 + t3 + t4)
    assert sp.expand(sp.expand_trig(derived - (-L1 * L2 * sp.sin(t3) * r))) == 0
    assert set(sp.Mul.make_args(sp.factor_terms(derived))) >= {L1, L2, sp.sin(t3)}
    direct = arm.symbolic_jacobian(symbolic_dimensions=True).det(method="berkowitz")
    rng = np.random.default_rng(7)
    for values in rng.uniform(-3, 3, (4, 9)):  # it is det J: 50 digits
        at = dict(zip([*THETA, *DIMENSIONS], [sp.Rational(round(v * 1000), 1000) for v in values]))
        assert abs(sp.N((direct - derived).subs(at), 50)) < 1e-40
    assert arm.symbolic_jacobian_det().free_symbols == {t2, t3, t4}  # numbers substituted


def test_manipulability_is_zero_exactly_at_the_singular_configurations():
    arm = Lynxmotion(L3=0.0)
    q = np.array(
        [
            [0.3, 0.8, 0.0, 0.2, 0.1],  # stretched
            [0.3, 0.8, np.pi, 0.2, 0.1],  # folded (sin(pi) is 1.2e-16)
            [0.3, np.pi / 2, 0.0, 0.0, 0.0],
        ]
    )  # straight up
    m = arm.manipulability(q)
    assert m[0] == 0.0 and m[2] == 0.0 and m[1] < 1e-5
    assert arm.manipulability([0.3, 0.8, -0.7, 0.2, 0.1]) > 1e6


# ------------------------------------------------------------------------------------ singularities


def test_singularity_names():
    arm = Lynxmotion()
    assert SINGULARITIES == ("elbow stretched", "elbow folded", "on the base axis")
    assert arm.singularity([0.3, 0.8, -0.7, 0.2, 0.1]) is None
    assert arm.singularity([0.3, 0.8, 0.0, 0.2, 0.1]) == "elbow stretched"
    assert arm.singularity([0.3, 0.8, 2 * np.pi, 0.2, 0.1]) == "elbow stretched"
    assert arm.singularity([0.3, 0.8, -np.pi, 0.2, 0.1]) == "elbow folded"
    # r = L1 cos(t2) + L2 cos(t2 + t3) + L3 sin(t2 + t3 + t4) = 0 with the elbow bent
    t2, t3 = 1.2, 0.9
    t4 = math.asin(-(300 * math.cos(t2) + 300 * math.cos(t2 + t3)) / 150) - t2 - t3
    assert arm.singularity([0.7, t2, t3, t4, 0.0]) == "on the base axis"
    assert arm.singularity([1.0, np.pi / 2, 0.0, -np.pi / 2, 0.0]) == "elbow stretched and on the base axis"
    folded_on_axis = Lynxmotion(L3=0.0).singularity([0.0, 0.4, np.pi, 0.0, 0.0])  # L1 = L2: the end is back home
    assert folded_on_axis == "elbow folded and on the base axis"


def test_singularity_vectorised_and_tolerance():
    arm = Lynxmotion()
    q = np.array([[0.3, 0.8, 1e-6, 0.2, 0.1], [0.3, 0.8, -0.7, 0.2, 0.1]])
    out = arm.singularity(q)
    assert out.shape == (2,) and out.dtype == object and list(out) == [None, None]
    assert list(arm.singularity(q, tol=1e-5)) == ["elbow stretched", None]
    assert list(arm.singularity(q, tol=0.0)) == [None, None]
    with pytest.raises(ValueError, match="tol"):
        arm.singularity(q, tol=-1.0)


def test_singular_configurations_are_where_ik_branches_merge():
    arm = Lynxmotion()
    q_stretched = np.array([0.3, 0.8, 0.0, 0.2, 0.1])
    assert arm.singularity(q_stretched) == "elbow stretched"
    assert len(arm.ik_frame(arm.transforms(q_stretched)[-1])) == 2  # one per shoulder: up and down coincide
    assert len(arm.ik_frame(arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1])) == 4


@given(joints)
def test_det_vanishes_exactly_where_a_singularity_is_named(q):
    arm = Lynxmotion(**ARMS["L1!=L2"])
    reach = arm.L1 + arm.L2 + arm.L3
    m = arm.manipulability(q)
    name = arm.singularity(q, tol=1e-6)
    bound = arm.L1 * arm.L2 * reach  # |det J| <= L1 L2 |sin t3| |r| with |r| <= reach
    if name is None:
        assert m > 1e-6 * 1e-6 * arm.L1 * arm.L2 * reach * 0.99
    else:
        assert m <= 1e-6 * bound * 1.01


# ------------------------------------------------------------------------------------ resolved rate


@given(joints, st.lists(st.floats(-100, 100), min_size=5, max_size=5).map(np.array))
def test_joint_rates_meet_the_pose_rate_away_from_singularities(q, xd):
    arm = Lynxmotion(**ARMS["L1!=L2"])
    assume(arm.manipulability(q) > 1e-2 * arm.L1 * arm.L2 * (arm.L1 + arm.L2 + arm.L3))
    qd = arm.joint_rates(q, xd)
    np.testing.assert_allclose(arm.jacobian(q) @ qd, xd, rtol=0, atol=1e-9 * (1 + np.abs(xd).max()))
    np.testing.assert_allclose(qd, np.linalg.solve(arm.jacobian(q), xd), rtol=1e-9, atol=1e-12)


@given(joints, st.lists(st.floats(-1, 1), min_size=5, max_size=5).map(np.array))
def test_fk_moves_by_J_qd(q, v):
    arm = Lynxmotion(**ARMS["L3=0"])
    h = 1e-6
    step = (arm.fk(q + h * v) - arm.fk(q - h * v)) / (2 * h)
    np.testing.assert_allclose(arm.jacobian(q) @ v, step, rtol=0, atol=1e-5)


def test_joint_rates_shapes_and_broadcasting(rng):
    arm = Lynxmotion()
    q = random_q(rng, 6)
    xd = rng.normal(size=(6, 5))
    qd = arm.joint_rates(q, xd)
    assert qd.shape == (6, 5)
    np.testing.assert_allclose(arm.joint_rates(q[2], xd[2]), qd[2], atol=1e-12)
    assert arm.joint_rates(q, xd[0]).shape == (6, 5)
    assert arm.joint_rates(q[0], xd).shape == (6, 5)
    with pytest.raises(ValueError, match=r"q and xd must have shapes that broadcast, got \(6, 5\) and \(4, 5\)"):
        arm.joint_rates(q, xd[:4])
    with pytest.raises(ValueError, match="damping"):
        arm.joint_rates(q, xd, damping=0.0)


def test_joint_rates_damped_at_a_singularity():
    arm = Lynxmotion(L3=0.0)
    home = np.zeros(5)  # stretched along x
    out = arm.joint_rates(home, [10.0, 0, 0, 0, 0])  # along the stretched arm: out of J's range
    assert np.abs(out).max() < 1e-4
    # a rate in J's range is still met, with the least joint motion: along z by the shoulder
    qd = arm.joint_rates(home, [0, 0, 60.0, 0, 0])
    np.testing.assert_allclose(arm.jacobian(home) @ qd, [0, 0, 60, 0, 0], atol=1e-9)
    # near the singularity: exact while the smallest normalised singular value is at least the damping, bounded below
    reach = arm.L1 + arm.L2
    for t3, exact in ((1e-3, True), (1e-9, False)):
        q = np.array([0.0, 0.3, t3, -0.3, 0.0])
        sigma = np.linalg.svd(arm.jacobian(q) / [[reach], [reach], [reach], [1], [1]], compute_uv=False).min()
        assert (sigma >= DAMPING) == exact
        qd = arm.joint_rates(q, [10.0, 0, 0, 0, 0])
        if exact:
            np.testing.assert_allclose(arm.jacobian(q) @ qd, [10, 0, 0, 0, 0], atol=1e-7)
        else:
            assert np.abs(qd).max() <= 10.0 / reach / DAMPING * 1.01  # bounded by 1 / damping
    lighter = arm.joint_rates([0.0, 0.3, 1e-3, -0.3, 0.0], [10.0, 0, 0, 0, 0], damping=0.1)
    heavier = arm.joint_rates([0.0, 0.3, 1e-3, -0.3, 0.0], [10.0, 0, 0, 0, 0])
    assert np.abs(lighter).max() < 0.01 * np.abs(heavier).max()  # more damping, smaller rates


def test_joint_rates_refuse_overflow():
    with pytest.raises(ValueError, match="makes the joint rates overflow with damping"):
        Lynxmotion().joint_rates([0.0, 0.3, 1e-12, -0.3, 0.0], [1e300, 0, 0, 0, 0], damping=1e-300)


# ------------------------------------------------------------------------------------ Appendix B as printed


def test_appendix_b_velocity_differs_from_J_qd():
    from kin.report import TABLE2, appendix_b_velocity
    from kin.trajectory import free_motion, keyframe_joints

    arm = Lynxmotion(L3=0.0)
    traj = free_motion(arm, keyframe_joints(arm, TABLE2))
    printed = appendix_b_velocity(arm, traj.qd)
    true = np.einsum("nij,nj->ni", arm.jacobian(traj.q)[:, :3], traj.qd)
    np.testing.assert_allclose(traj.pd, true, atol=1e-9)
    at_rest = traj.at(traj.keyframe_times[1])
    np.testing.assert_allclose(true[at_rest], 0.0, atol=1e-12)  # the arm is at rest there
    np.testing.assert_allclose(printed[at_rest], [600.0, 0.0, 100.0], atol=1e-9)  # Appendix B: the home position
    # the velocity is linear in the rates and depends on q; the printed one is neither
    q, qd = traj.q[50], traj.qd[50]
    np.testing.assert_allclose(arm.jacobian(q)[:3] @ (2 * qd), 2 * true[50], rtol=1e-12)
    assert np.linalg.norm(appendix_b_velocity(arm, 2 * qd) - 2 * printed[50]) > 100.0
    assert np.linalg.norm(printed - true, axis=1).min() > 100.0


def test_empty_batches_have_empty_results():
    arm, Z = Lynxmotion(), np.zeros((0, 5))
    assert arm.jacobian(Z).shape == (0, 5, 5) and arm.geometric_jacobian(Z).shape == (0, 6, 5)
    assert arm.manipulability(Z).shape == (0,) and arm.singularity(Z).shape == (0,)
    assert arm.jacobian_dot(Z, Z).shape == (0, 5, 5) and arm.joint_rates(Z, Z).shape == (0, 5)


def test_jacobian_dot_refuses_mismatched_shapes_and_overflow():
    arm = Lynxmotion()
    with pytest.raises(ValueError, match=r"qd must have the shape of q, \(1, 5\), got \(5,\)"):
        arm.jacobian_dot(np.zeros((1, 5)), np.zeros(5))
    with pytest.raises(ValueError, match=r"qd must have the shape of q, \(5,\), got \(1, 5\)"):
        arm.jacobian_dot(np.zeros(5), np.zeros((1, 5)))
    with pytest.raises(ValueError, match="qd up to 1e.306 rad/s makes Jdot overflow"):
        arm.jacobian_dot([0.3, 0.8, -0.7, 0.2, 0.1], [1e306, -1e306, 1e306, 1e306, 0])


def test_geometric_jacobian_of_one_configuration_given_in_another_dtype(rng):
    # a float32 or integer vector skips the fast path of one configuration: the batch path must still
    # return one (6, 5) matrix
    arm = Lynxmotion()
    q = rng.uniform(-1, 1, 5).astype(np.float32)
    J = arm.geometric_jacobian(q)
    assert J.shape == (6, 5)
    np.testing.assert_allclose(J, arm.geometric_jacobian(q.astype(float)), rtol=0, atol=1e-12)
    assert arm.geometric_jacobian(np.zeros(5, dtype=int)).shape == (6, 5)


def _on_axis_by(arm, t2, t3, r):
    """theta4 that puts the end of the chain at radial distance r (mm), the elbow bent by t3."""
    return math.asin((r - arm.L1 * math.cos(t2) - arm.L2 * math.cos(t2 + t3)) / arm.L3) - t2 - t3


def test_singularity_tolerances_are_inclusive_and_scaled_by_the_reach():
    arm = Lynxmotion()  # reach L1 + L2 + L3 = 750 mm
    # exactly singular in floating point, tol = 0: |sin theta3| <= 0 and |r| <= 0 hold, < would not
    assert arm.singularity([0.3, 0.8, 0.0, 0.2, 0.1], tol=0.0) == "elbow stretched"
    assert Lynxmotion(L1=300.0, L2=300.0).singularity([0.0, 0.0, math.pi, -math.pi, 0.0], tol=0.0) == (
        "on the base axis"
    )  # r = L1 - L2 + L3 sin(0) = 0 exactly
    # r = 0.5 um from the axis: within tol (750 mm) = 0.75 um at tol = 1e-6; not within tol (450 mm)
    # = 0.45 um, nor tol / (750 mm)
    q = [0.0, 1.2, 0.9, _on_axis_by(arm, 1.2, 0.9, 5e-4), 0.0]
    assert det_by_hand(arm, np.array(q)) == pytest.approx(-300 * 300 * math.sin(0.9) * 5e-4, rel=1e-6)
    assert arm.singularity(q, tol=1e-6) == "on the base axis"
    assert arm.singularity(q, tol=6e-7) is None


def test_jacobian_dot_overflow_is_refused_without_a_floating_point_warning():
    arm = Lynxmotion()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="qd up to 1e.306 rad/s makes Jdot overflow"):
            arm.jacobian_dot([0.3, 0.8, -0.7, 0.2, 0.1], [1e306, -1e306, 1e306, 1e306, 0])


def test_ik_refuses_a_pose_stack_of_three_dimensions():
    with pytest.raises(ValueError, match=r"pose must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"):
        Lynxmotion().ik(np.zeros((2, 2, 5)))


@pytest.mark.parametrize("lam, damped", [(1e-3, 1), (10.0, 5)])
def test_damped_joint_rates_follow_the_stated_formula(lam, damped):
    # near the stretched elbow one normalised singular value is below a damping of 1e-3 (all five below 10):
    # the damped least-squares formula of the docstring, written out here with the position rows divided by
    # the reach
    arm = Lynxmotion(**ARMS["L1!=L2"])
    q = np.array([0.2, 0.3, 1e-7, -0.3, 0.4])
    xd = np.array([10.0, -4.0, 7.0, 0.3, -0.2])
    S = np.diag([1 / 730.0] * 3 + [1.0, 1.0])  # reach L1 + L2 + L3 = 250 + 400 + 80 mm
    U, s, Vt = np.linalg.svd(S @ arm.jacobian(q))
    assert np.sum(s < lam) == damped
    expected = Vt.T @ (s / np.maximum(s, lam) ** 2 * (U.T @ (S @ xd)))
    np.testing.assert_allclose(arm.joint_rates(q, xd, damping=lam), expected, rtol=1e-9, atol=0)


@pytest.mark.parametrize(
    "q, xd, match",
    [
        (np.zeros(4), np.zeros(4), r"q must have 5 entries along its last axis, got shape \(4,\)"),
        (np.zeros((2, 2, 5)), np.zeros(5), r"q must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"),
        (np.zeros(5), np.zeros(4), r"xd must have 5 entries along its last axis, got shape \(4,\)"),
        (np.zeros(5), np.zeros((2, 2, 5)), r"xd must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"),
    ],
)
def test_joint_rates_check_each_argument(q, xd, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion().joint_rates(q, xd)


@pytest.mark.parametrize("method", ["jacobian", "geometric_jacobian", "manipulability", "singularity"])
def test_a_stack_of_three_dimensions_is_refused(method):
    with pytest.raises(ValueError, match=r"q must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"):
        getattr(Lynxmotion(), method)(np.zeros((2, 2, 5)))


def test_joint_rates_overflow_is_refused_without_a_floating_point_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="makes the joint rates overflow with damping"):
            Lynxmotion().joint_rates([0.0, 0.3, 1e-12, -0.3, 0.0], [1e300, 0, 0, 0, 0], damping=1e-300)
