"""Closed-form inverse kinematics of the Lynxmotion arm (section 1.4, corrected)."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import kin
from kin import Unreachable, wrap
from kin.lynx import BRANCHES, Lynxmotion
from kin.report import TABLE2, TABLE3

from .conftest import ARMS


def pose_error(arm, q, pose):
    """Largest position error (mm) and angle error modulo 2 pi (rad)."""
    got = arm.fk(q)
    return (np.abs(got[..., :3] - pose[..., :3]).max(), np.abs(wrap(got[..., 3:] - pose[..., 3:])).max())


def all_branches(arm, poses):
    return np.stack([arm.ik(poses, elbow=e, shoulder=s) for s, e in BRANCHES], axis=1)


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
def test_every_configuration_is_recovered(dims, rng):
    arm = Lynxmotion(**dims)
    q = wrap(rng.uniform(-np.pi, np.pi, (20000, 5)))
    pose = arm.fk(q)
    sols = all_branches(arm, pose)  # (N, 4, 5)
    gap = np.abs(wrap(sols - q[:, None, :])).max(axis=2)
    assert np.all(np.nanmin(gap, axis=1) < 1e-7)  # q is one of the branches
    ok = ~np.isnan(sols[..., 0])
    assert ok.any(axis=1).all()
    pos_err, ang_err = pose_error(arm, sols[ok], np.repeat(pose[:, None], 4, axis=1)[ok])
    assert pos_err <= 1e-9 and ang_err <= 1e-12


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
@given(q=arrays(float, 5, elements=st.floats(-np.pi, np.pi)))
def test_property_ik_all_contains_q_and_maps_back(dims, q):
    arm = Lynxmotion(**dims)
    pose = arm.fk(q)
    assume(np.hypot(pose[0], pose[1]) > 1e-6)  # on the base axis theta1 is free: tested separately
    assume(arm.L1 != arm.L2 or np.cos(q[2]) > -1 + 1e-9)  # wrist on the shoulder: theta2 free, tested separately
    # within 1e-4 rad of a stretched or folded elbow the position fixes theta3 only to about sqrt(rounding):
    # those poses are tested separately (one clean solution, position exact)
    assume(abs(np.sin(q[2])) > 1e-4)
    sols = arm.ik_all(pose)
    assert 1 <= len(sols) <= 4
    assert np.all((sols > -np.pi) & (sols <= np.pi))
    assert np.min(np.abs(wrap(sols - q)).max(axis=1)) < 1e-6
    pos_err, ang_err = pose_error(arm, sols, np.broadcast_to(pose, sols.shape))
    assert pos_err <= 1e-9 and ang_err <= 1e-12


def wrist_distance(arm, pose, shoulder="front"):
    """Independent: distance from the shoulder to the wrist centre, L3 back along (sin psi, -cos psi)."""
    d1, L1, L2, L3 = arm.dimensions
    rho = np.hypot(pose[0], pose[1]) * (1 if shoulder == "front" else -1)
    return np.hypot(rho - L3 * np.sin(pose[3]), pose[2] - d1 + L3 * np.cos(pose[3]))


@pytest.mark.parametrize("dims", [dict(), dict(L1=400.0, L2=250.0, L3=100.0)], ids=["report", "L1>L2"])
@given(pose=arrays(float, 5, elements=st.floats(-700, 700)))
def test_property_reachable_poses_round_trip(dims, pose):
    arm = Lynxmotion(**dims)
    pose = pose.copy()
    pose[3:] = wrap(pose[3:] / 100)
    D = wrist_distance(arm, pose)
    outer, inner = arm.L1 + arm.L2, abs(arm.L1 - arm.L2)
    try:
        q = arm.ik(pose)
    except Unreachable as exc:
        # independently out of reach, and the message says which limit and by how much
        if D > outer:
            assert f"{D - outer:.6g} mm beyond the reach L1 + L2 = {outer:g} mm" in str(exc)
        else:
            assert D < inner, f"ik refused a pose whose wrist centre is {D} mm from the shoulder"
            assert f"{inner - D:.6g} mm closer than |L1 - L2| = {inner:g} mm" in str(exc)
        assert np.isnan(arm.ik(pose[None])[0]).all()
        return
    assert inner - 1e-9 <= D <= outer + 1e-9
    pos_err, ang_err = pose_error(arm, q, pose)
    assert pos_err <= 1e-9 and ang_err <= 1e-12
    np.testing.assert_allclose(arm.ik(pose[None])[0], q, atol=1e-12)  # batch path = single path


def test_table3_is_the_elbow_down_branch():
    arm = Lynxmotion(L3=0.0)
    np.testing.assert_allclose(arm.ik(TABLE2, elbow="down").round(4), TABLE3, atol=1e-12)


def test_report_branch_is_outside_the_shoulder_range_and_elbow_up_inside():
    arm = Lynxmotion(L3=0.0)
    assert not arm.within_limits(arm.ik(TABLE2, elbow="down")).any()
    up = arm.ik(TABLE2, elbow="up")
    assert arm.within_limits(up).all()
    np.testing.assert_allclose(arm.ik(TABLE2, limits=True), up)
    np.testing.assert_allclose(arm.ik(TABLE2, elbow="down", limits=True), up)


def test_default_wrist_offset_round_trip():
    arm = Lynxmotion()  # L3 = 150 mm: the report's Eq. 18 does not invert Eq. 6 here
    sols = arm.ik_all(TABLE2[1])
    assert len(sols) == 4
    pos_err, ang_err = pose_error(arm, sols, np.broadcast_to(TABLE2[1], sols.shape))
    assert pos_err <= 1e-9 and ang_err <= 1e-12


def test_report_wrist_step_fails_with_offset():
    # Eq. 9 takes the offset along (cos psi, sin psi); with L3 = 150 its answer misses the target
    arm = Lynxmotion()
    x, y, z, psi = 350.0, 300.0, 250.0, 0.3
    X4, Z4 = np.hypot(x, y) - arm.L3 * np.cos(psi), z - arm.L3 * np.sin(psi)
    c3 = (X4**2 + (Z4 - arm.d1) ** 2 - arm.L1**2 - arm.L2**2) / (2 * arm.L1 * arm.L2)
    t3 = np.arccos(c3)
    t2 = np.arctan2(Z4 - arm.d1, X4) - np.arctan2(arm.L2 * np.sin(t3), arm.L1 + arm.L2 * np.cos(t3))
    q = [np.arctan2(y, x), t2, t3, psi - t2 - t3, 0]
    assert np.linalg.norm(arm.fk(q)[:3] - [x, y, z]) > 50
    assert pose_error(arm, arm.ik([x, y, z, psi, 0]), np.array([x, y, z, psi, 0]))[0] < 1e-9


@pytest.mark.parametrize("dims", [dict(), dict(L1=250.0, L2=400.0)], ids=["equal", "unequal"])
def test_stretched_elbow_gives_one_solution(dims):
    arm = Lynxmotion(**dims)
    pose = arm.fk([0.3, 0.5, 0.0, 0.2, 0.1])
    sols = arm.ik_all(pose)
    front = sols[np.isclose(sols[:, 0], 0.3)]
    assert len(front) == 1 and front[0, 2] == 0.0
    for eps in (1e-13, -1e-13):  # rounding past the reach: still one clean solution, no NaN
        nudged = pose + [eps * 600, 0, 0, 0, 0]
        q = arm.ik(nudged)
        assert np.isfinite(q).all()
        assert pose_error(arm, q, nudged)[0] < 1e-9


def test_folded_elbow_gives_one_solution():
    arm = Lynxmotion(L1=250.0, L2=400.0)
    pose = arm.fk([-1.0, 0.7, np.pi, 0.4, 0.0])
    sols = arm.ik_all(pose)
    assert np.sum(np.isclose(sols[:, 0], -1.0)) == 1
    assert pose_error(arm, sols, np.broadcast_to(pose, sols.shape))[0] < 1e-9


def test_folded_equal_links_wrist_on_shoulder():
    arm = Lynxmotion()
    pose = arm.fk([0.2, 0.9, np.pi, 0.1, 0.0])  # forearm back onto the upper arm: wrist at the shoulder
    sols = arm.ik_all(pose)
    front = sols[np.isclose(sols[:, 0], 0.2)]
    assert len(front) == 1 and np.isfinite(sols).all()  # folded: one front solution, not two
    np.testing.assert_allclose(front[0, 1:3], [np.pi / 2, np.pi])  # documented choice: upper arm vertical
    assert pose_error(arm, sols, np.broadcast_to(pose, sols.shape))[0] < 1e-9


def test_end_on_base_axis():
    arm = Lynxmotion()
    pose = np.array([0.0, 0.0, 500.0, 0.0, 0.0])
    sols = arm.ik_all(pose)
    assert len(sols) == 4 and np.isfinite(sols).all()
    np.testing.assert_allclose(sols[:2, 0], 0.0)  # documented choice: theta1 = 0 in front
    np.testing.assert_allclose(sols[2:, 0], np.pi)  # and pi behind
    assert pose_error(arm, sols, np.broadcast_to(pose, sols.shape))[0] < 1e-9


def test_wrist_centre_on_axis_theta1_fixed_by_offset():
    arm = Lynxmotion()
    # wrist centre on the z axis, the offset L3 sin(psi) puts the end point off it
    pose = np.array([150 * np.cos(0.7), 150 * np.sin(0.7), 350.0, np.pi / 2, 0.0])
    q = arm.ik(pose)
    assert np.isclose(q[0], 0.7)
    assert pose_error(arm, q, pose)[0] < 1e-9


def test_unreachable_single_raises_with_reason():
    arm = Lynxmotion(L3=0.0)
    with pytest.raises(Unreachable, match=r"100 mm beyond the reach L1 \+ L2 = 600 mm"):
        arm.ik([700, 0, 100, 0, 0])
    assert issubclass(Unreachable, ValueError)
    short = Lynxmotion(L1=400.0, L2=250.0, L3=0.0)
    with pytest.raises(Unreachable, match=r"100 mm closer than \|L1 - L2\| = 150 mm"):
        short.ik([50, 0, 100, 0, 0])


def test_unreachable_pose_gives_empty_ik_all():
    assert Lynxmotion().ik_all([2000, 0, 0, 0, 0]).shape == (0, 5)


def test_batch_gives_nan_rows_not_errors():
    arm = Lynxmotion()
    poses = np.array([TABLE2[0], [2000, 0, 0, 0, 0], TABLE2[2]])
    q = arm.ik(poses)
    assert q.shape == (3, 5)
    assert np.isnan(q[1]).all() and np.isfinite(q[[0, 2]]).all()


def test_no_solution_within_limits():
    arm = Lynxmotion(L3=0.0)
    pose = arm.fk([0.0, -1.2, 0.3, 0.0, 0.0])  # well below the shoulder, reached only with theta2 < 0
    assert len(arm.ik_all(pose)) > 0
    with pytest.raises(Unreachable, match="within the joint ranges"):
        arm.ik(pose, limits=True)


def test_within_limits():
    arm = Lynxmotion()
    q = np.array(
        [
            [0, 0, 0, 0, 0],
            [0, np.pi, 0, 0, 0],
            [0, -0.1, 0, 0, 0],
            [0, 2 * np.pi + 0.1, 0, 0, 0],
            [-3, 1, -3, -3, 100.0],
        ]
    )
    np.testing.assert_array_equal(arm.within_limits(q), [True, True, False, True, True])
    assert arm.within_limits(q[0]) == np.True_


def test_near_picks_the_closest_branch_and_unwraps():
    arm = Lynxmotion()
    pose = TABLE2[1]
    for s, e in BRANCHES:
        target = arm.ik(pose, elbow=e, shoulder=s)
        prev = target + 0.05 + 2 * np.pi  # near that branch, one turn away
        q = arm.ik(pose, near=prev)
        np.testing.assert_allclose(q, target + 2 * np.pi, atol=1e-12)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda a: a.ik([1, 2, np.nan, 0, 0]), "finite"),
        (lambda a: a.ik([1, 2, 3]), "5 entries"),
        (lambda a: a.ik([300, 0, 200, 0, 0], elbow="sideways"), "elbow must be one of"),
        (lambda a: a.ik([300, 0, 200, 0, 0], shoulder="left"), "shoulder must be one of"),
        (lambda a: a.ik_all(np.zeros((2, 5))), "one pose"),
        (lambda a: a.ik(np.zeros((3, 5)), near=np.zeros((2, 5))), "near must have shape"),
        (lambda a: a.ik_path(np.zeros(5)), r"poses must have 2 dimension"),
        (lambda a: a.ik([300, 0, 200, np.inf, 0]), "finite"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call(Lynxmotion())


@pytest.mark.parametrize("dims, ends", [(dict(L3=0.0), "stretched"), (dict(L1=400.0, L2=250.0, L3=0.0), "folded")])
@pytest.mark.parametrize("delta", [1e-4, 1e-7, 1e-10])  # beyond the reach tolerance (1e-12 of the arm)
def test_half_angle_elbow_keeps_its_digits(dims, ends, delta):
    """Near a stretched or folded elbow, theta3 is exact to the rounding of D (acos of Eq. 11 would lose half)."""
    import mpmath

    arm = Lynxmotion(**dims)
    outer, inner = arm.L1 + arm.L2, abs(arm.L1 - arm.L2)
    D = outer * (1 - delta) if ends == "stretched" else inner * (1 + delta)
    pose = np.array([D, 0.0, arm.d1, 0.0, 0.0])  # wrist centre on the x axis: D is exact in the kernel
    with mpmath.workdps(50):
        Dm, L1, L2 = mpmath.mpf(D), mpmath.mpf(arm.L1), mpmath.mpf(arm.L2)
        exact = 2 * mpmath.atan(mpmath.sqrt(((L1 + L2) ** 2 - Dm**2) / (Dm**2 - (L1 - L2) ** 2)))
    for q in (arm.ik(pose, elbow="down"), arm.ik(pose[None], elbow="down")[0]):
        assert q[2] > 0
        assert abs(q[2] - float(exact)) <= 1e-14 * float(exact), (q[2], float(exact))


def test_branch_signs_and_order():
    arm = Lynxmotion()
    pose = np.array([350.0, 200.0, 300.0, 0.4, 0.3])
    sols = arm.ik_all(pose)
    assert len(sols) == 4
    np.testing.assert_allclose(sols[:2, 0], np.arctan2(200, 350), atol=1e-15)  # front: atan2(y, x)
    np.testing.assert_allclose(sols[2:, 0], np.arctan2(200, 350) - np.pi, atol=1e-15)  # back: + pi, wrapped
    assert sols[0, 2] < 0 < sols[1, 2] and sols[2, 2] > 0 > sols[3, 2]  # elbow up / down
    np.testing.assert_array_equal(sols[:, 4], 0.3)
    for (s, e), row in zip(BRANCHES, sols):
        np.testing.assert_allclose(arm.ik(pose, elbow=e, shoulder=s), row, atol=1e-15)
    assert np.all((sols > -np.pi) & (sols <= np.pi))
    wrapped = arm.ik(pose + [0, 0, 0, 4 * np.pi, 6 * np.pi])
    np.testing.assert_allclose(wrapped, sols[0], atol=1e-12)  # wrapped to (-pi, pi]


def test_near_without_limits_and_with_limits():
    arm = Lynxmotion(L3=0.0)
    down = arm.ik(TABLE2, elbow="down")
    np.testing.assert_allclose(arm.ik(TABLE2, near=down + 0.01), down, atol=1e-12)
    np.testing.assert_allclose(arm.ik(TABLE2[0], near=down[0]), down[0], atol=1e-12)
    up = arm.ik(TABLE2, elbow="up")
    np.testing.assert_allclose(wrap(arm.ik(TABLE2, near=down, limits=True)), up, atol=1e-12)  # within ranges
    q = arm.ik(TABLE2, near=up[0] + 2 * np.pi)  # one near vector for the whole batch
    np.testing.assert_allclose(q, up + 2 * np.pi, atol=1e-9)
    with pytest.raises(Unreachable, match="within the joint ranges"):
        arm.ik([0.0, 0.0, -150.0, 0.0, 0.0], near=[0, 0, 0, 0, 0], limits=True)


def test_no_solution_within_limits_message():
    arm = Lynxmotion(L3=0.0)
    pose = arm.fk([0.0, -1.2, 0.3, 0.0, 0.0])
    with pytest.raises(
        Unreachable,
        match=r"is reachable but no solution lies within the joint ranges "
        r"\(theta2 in \[0, 180\] deg; the solutions have theta2 = -0\.9000, -1\.2000, -2\.2416, -1\.9416 rad\)",
    ):
        arm.ik(pose, limits=True)
    with pytest.raises(Unreachable, match=r"beyond the reach L1 \+ L2 = 600 mm .*\(back shoulder\)"):
        arm.ik([900, 0, 100, 0, 0], shoulder="back", limits=True)
    assert np.isnan(arm.ik(np.array([pose, TABLE2[0]]), limits=True)[0]).all()


def test_no_solution_within_limits_names_each_joint_out_of_range():
    # theta1 limited to (-0.2, 0.3) rad: the pose's theta1 is atan2(250, 500) = 0.4636 (front) or 0.4636 - pi (back),
    # all four out of range; the back-shoulder pair also has theta2 outside [0, 180] deg
    limits = list(Lynxmotion().limits)
    limits[0] = (-0.2, 0.3)
    arm = Lynxmotion(limits=tuple(limits))
    with pytest.raises(Unreachable) as caught:
        arm.ik([500, 250, 100, 0, 0], limits=True)
    message = str(caught.value)
    assert (
        "theta1 in [-11.4592, 17.1887] deg; the solutions have theta1 = 0.4636, 0.4636, -2.6779, -2.6779 rad" in message
    )
    assert "theta2 in [0, 180] deg; the solutions have theta2 = " in message
    assert "theta3" not in message and "theta4" not in message and "theta5" not in message


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda a: a.ik([300, 0, 200, 0, 0], elbow=["up"]), "elbow must be one of 'up', 'down'; got"),
        (lambda a: a.ik([300, 0, 200, 0, 0], shoulder=np.zeros(3)), "shoulder must be one of 'front', 'back'"),
        (lambda a: a.ik([300, 0, 200, 0, 0], limits="yes"), "limits must be True or False"),
        (lambda a: a.ik([300, 0, 200, 0, 0], near=[0, 0, np.nan, 0, 0]), "near must be finite"),
        (lambda a: a.ik([300, 0, 200, 0, 0], near=[0, 0, 0]), "near must have 5 entries"),
        (lambda a: a.ik_all([1, 2, 3]), "pose must have 5 entries"),
        (lambda a: a.ik_all(np.zeros((2, 5))), r"pose must be one pose of shape \(5,\), got shape \(2, 5\)"),
        (lambda a: a.ik_all("abc"), "pose must be numeric"),
    ],
)
def test_bad_options(call, match):
    with pytest.raises(ValueError, match=match):
        call(Lynxmotion())


def test_single_calls_wrap_minus_pi_to_pi():
    arm = Lynxmotion()
    pose = [400.0, 0.0, 200.0, 0.0, -np.pi]
    assert arm.ik(pose)[4] == np.pi and arm.ik(np.array(pose)[None])[0, 4] == np.pi
    assert np.all(arm.ik_all(pose)[:, 4] == np.pi)
    q = arm.ik([400.0, 0.0, 200.0, 0.0, 3 * np.pi / 2])  # out of range: wrapped
    assert q[4] == pytest.approx(-np.pi / 2)
    inside = [400.0, 0.0, 200.0, 0.0, 0.1]
    assert arm.ik(inside)[4] == 0.1  # in range: bit for bit


def test_ik_of_one_pose_in_another_dtype_names_the_reach():
    # a float32 pose skips the fast path; out of reach it must say by how much, as the fast path does
    pose = np.array([900.0, 0.0, 100.0, 0.0, 0.0], dtype=np.float32)
    with pytest.raises(kin.Unreachable, match=r"pose \[900, 0, 100, 0, 0\]: wrist centre is 312.414 mm beyond"):
        Lynxmotion().ik(pose)


def test_ik_near_of_three_dimensions_is_refused():
    with pytest.raises(ValueError, match=r"near must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"):
        Lynxmotion().ik([400.0, 0.0, 100.0, 0.0, 0.0], near=np.zeros((2, 2, 5)))


@pytest.mark.parametrize("name", ["L1", "L2"])
def test_a_link_too_short_for_the_arm_is_named_with_the_arm_size(name):
    # d1 + L1 + L2 + L3 = 100 + 300 + 1e-9 + 150 mm; the message names the link and that sum
    with pytest.raises(
        ValueError,
        match=rf"^{name} = 1e-09 mm is too short beside the arm's size d1 \+ L1 \+ L2 "
        r"\+ L3 = 550 mm: L1 and L2 must each be at least 1e-09 of it",
    ):
        Lynxmotion(**{name: 1e-9})


def test_a_far_near_still_reproduces_the_pose_and_a_farther_one_is_refused():
    # the solution is near + a wrapped difference: up to MAX_NEAR_ANGLE its rounding stays within the reach tolerance
    from kin.lynx import ANGLE_TOL, MAX_NEAR_ANGLE, MAX_NEAR_ROLL, REACH_RTOL

    arm = Lynxmotion()
    rng = np.random.default_rng(4)
    q = rng.uniform(-np.pi, np.pi, (2000, 5))
    q[:, 1] = rng.uniform(0.1, 3.0, 2000)
    poses = arm.fk(q)
    tol = REACH_RTOL * (arm.d1 + arm.L1 + arm.L2 + arm.L3)
    limit = np.array([MAX_NEAR_ANGLE] * 4 + [MAX_NEAR_ROLL])
    for sign in (1.0, -1.0):
        near = sign * (limit - rng.uniform(0.0, 4.0, (2000, 5)))
        solved = arm.ik(poses, near=near)
        assert np.abs(arm.fk(solved)[:, :3] - poses[:, :3]).max() <= tol
        assert np.abs(wrap(arm.fk(solved)[:, 3:] - poses[:, 3:])).max() <= ANGLE_TOL
        assert np.all(np.abs(solved - near) <= np.pi + 1e-9)  # the representative nearest to near
    path = arm.ik_path(poses[:50], q0=-limit)
    assert np.abs(arm.fk(path)[:, :3] - poses[:50, :3]).max() <= tol
    for big in (1.0001, 1e3, 1e13):
        with pytest.raises(ValueError, match=r"near must hold theta1..theta4 of at most 1000 rad in size, got"):
            arm.ik(poses[0], near=[0.0, 0.0, big * MAX_NEAR_ANGLE, 0.0, 0.0])
        with pytest.raises(ValueError, match=r"near must hold theta5 of at most 1e\+06 rad in size, got"):
            arm.ik(poses[:2], near=np.full((2, 5), [0, 0, 0, 0, -big * MAX_NEAR_ROLL]))
        with pytest.raises(ValueError, match=r"q0 must hold theta1..theta4 of at most 1000 rad"):
            arm.ik_path(poses[:2], q0=np.full(5, big * MAX_NEAR_ANGLE))
