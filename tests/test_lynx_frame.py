"""Inverse kinematics of an end frame: the four physical solutions, and the pose vector's meaning (issue 14)."""

import math

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

import kin
from kin import Unreachable, wrap
from kin.lynx import BRANCHES, PLANE_TOL, RIGID_TOL, Lynxmotion

from .conftest import ARMS

FRAME_ARMS = {**ARMS, "L3=0, L1!=L2": dict(L1=260.0, L2=330.0, L3=0.0)}


def rotation(axis, angle):
    """Rodrigues: rotation by ``angle`` about the unit ``axis`` (independent of kin)."""
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def frame_error(arm, q, T):
    F = arm.transforms(q)[..., -1, :, :]
    return np.abs(F[..., :3, 3] - T[:3, 3]).max(), np.abs(F[..., :3, :3] - T[:3, :3]).max()


@pytest.mark.parametrize("dims", FRAME_ARMS.values(), ids=FRAME_ARMS.keys())
@given(q=arrays(float, 5, elements=st.floats(-np.pi, np.pi)))
def test_property_q_is_among_the_frame_solutions(dims, q):
    arm = Lynxmotion(**dims)
    T = arm.transforms(q)[-1]
    assume(np.hypot(T[0, 3], T[1, 3]) > 1e-6)  # on the base axis theta1 is free: tested separately
    assume(abs(np.sin(q[2])) > 1e-4)  # near a stretched or folded elbow: tested separately
    assume(arm.L1 != arm.L2 or np.cos(q[2]) > -1 + 1e-9)  # wrist centre on the shoulder: theta2 free
    sols = arm.ik_frame(T)
    assert sols.shape == (4, 5)
    assert np.all((sols > -np.pi) & (sols <= np.pi))
    assert np.min(np.abs(wrap(sols - q)).max(axis=1)) < 1e-6
    pos, rot = frame_error(arm, sols, T)
    assert pos <= 1e-9 and rot <= 1e-12
    # the four are distinct, and two of them are not solutions of q's own pose vector
    assert np.min([np.abs(wrap(a - b)).max() for i, a in enumerate(sols) for b in sols[i + 1 :]]) > 1e-6
    pose_sols = arm.ik_all(arm.fk(q))
    shared = [np.min(np.abs(wrap(pose_sols - s)).max(axis=1)) < 1e-6 for s in sols]
    assert sum(shared) == 2


@pytest.mark.parametrize("dims", FRAME_ARMS.values(), ids=FRAME_ARMS.keys())
def test_batch_equals_single_frames(dims, rng):
    arm = Lynxmotion(**dims)
    q = wrap(rng.uniform(-np.pi, np.pi, (300, 5)))
    T = arm.transforms(q)[:, -1]
    T[::7] = T[::7] @ np.diag([1.0, -1.0, -1.0, 1.0])  # some frames flipped about x5: mostly out of reach
    S = arm.ik_frame(T)
    assert S.shape == (300, 4, 5)
    for k in range(len(T)):
        rows = S[k][~np.isnan(S[k, :, 0])]
        np.testing.assert_allclose(arm.ik_frame(T[k]), rows, atol=1e-12)
        if len(rows):
            pos, rot = frame_error(arm, rows, T[k])
            assert pos <= 1e-9 and rot <= 1e-12
    found = ~np.isnan(S[..., 0])
    assert found[1::7].all()  # unflipped frames: all four
    poses = arm.pose_of_frame(T)
    np.testing.assert_allclose(poses[1], arm.pose_of_frame(T[1]), atol=1e-12)
    np.testing.assert_array_equal(np.isnan(poses[:, 0]), ~found.any(axis=1) & np.isnan(poses[:, 0]))


def test_frame_of_table2_keyframe_four_ways():
    arm = Lynxmotion()
    q = arm.ik([350.0, 300.0, 250.0, 0.3, 0.2])
    T = arm.transforms(q)[-1]
    sols = arm.ik_frame(T)
    assert len(sols) == 4
    for (shoulder, elbow), s in zip(BRANCHES, sols):
        front = shoulder == "front"
        assert (abs(wrap(s[0] - q[0])) < 1e-12) == front
        assert np.sign(s[2]) == (-1 if (elbow == "up") == front else 1)
    psi = sols[:, 1] + sols[:, 2] + sols[:, 3]
    np.testing.assert_allclose(wrap(psi[:2]), 0.3, atol=1e-12)  # front: the pose's psi and mu
    np.testing.assert_allclose(wrap(psi[2:]), -0.3, atol=1e-12)  # back: -psi and mu + pi
    np.testing.assert_allclose(wrap(sols[2:, 4] - 0.2 - np.pi), 0.0, atol=1e-12)


def test_pose_of_frame_and_the_back_shoulder_pose():
    arm = Lynxmotion()
    for q in ([0.3, 0.8, -0.7, 0.2, 0.1], [0.3, 2.4, 0.5, 0.2, 0.1], [-2.0, 0.4, 0.9, -1.0, 3.0]):
        T = arm.transforms(q)[-1]
        pose = arm.pose_of_frame(T)
        np.testing.assert_allclose(pose[:3], T[:3, 3], atol=1e-12)
        np.testing.assert_allclose(frame_error(arm, arm.ik(pose), T), 0.0, atol=1e-9)  # front shoulder reaches T
        back = pose + [0, 0, 0, 0, np.pi]
        back[3] = -pose[3]
        np.testing.assert_allclose(frame_error(arm, arm.ik(back, shoulder="back"), T), 0.0, atol=1e-9)
        # the same pose vector with the back shoulder is another tool orientation (where it reaches at all)
        other = arm.ik(pose[None], shoulder="back")[0]
        assert np.isnan(other).all() or frame_error(arm, other, T)[1] > 1e-3
        assert -np.pi < pose[3] <= np.pi and -np.pi < pose[4] <= np.pi


@pytest.mark.parametrize("dims", [dict(), dict(L1=250.0, L2=400.0)], ids=["equal", "unequal"])
def test_stretched_elbow_gives_one_solution_per_shoulder(dims):
    arm = Lynxmotion(**dims)
    T = arm.transforms([0.3, 0.5, 0.0, 0.2, 0.1])[-1]
    sols = arm.ik_frame(T)
    assert len(sols) == 2 and sols[0, 2] == 0.0
    np.testing.assert_allclose(wrap(sols[1, 0] - 0.3 - np.pi), 0.0, atol=1e-12)
    assert frame_error(arm, sols, T)[0] <= 1e-9
    S = arm.ik_frame(T[None])
    np.testing.assert_array_equal(np.isnan(S[0, :, 0]), [False, True, False, True])  # "down" repeats "up"


def test_folded_elbow_gives_one_solution_per_shoulder():
    arm = Lynxmotion(L1=250.0, L2=400.0)
    T = arm.transforms([-1.0, 0.7, np.pi, 0.4, 0.0])[-1]
    sols = arm.ik_frame(T)
    assert len(sols) == 2
    assert frame_error(arm, sols, T)[0] <= 1e-9


def test_base_axis_frames():
    arm = Lynxmotion()
    tilted = arm.transforms([0.8, 1.2, 0.9, 0.0, 0.3])[-1]  # choose a frame, then move it onto the axis
    T = tilted.copy()
    T[:3, 3] = [0.0, 0.0, 400.0]
    T[:3, :3] = rotation([0, 0, 1], 0.0) @ T[:3, :3]
    if abs(T[2, 2]) < 1 - 1e-9:  # tool axis not vertical: it fixes the plane
        sols = arm.ik_frame(T)
        assert 1 <= len(sols) <= 4
        axis_dir = np.arctan2(T[1, 2], T[0, 2])
        np.testing.assert_allclose(wrap(sols[:, 0] - axis_dir) * wrap(sols[:, 0] - axis_dir - np.pi), 0.0, atol=1e-12)
        pos, rot = frame_error(arm, sols, T)
        assert pos <= 1e-9 and rot <= 1e-12
    down = np.eye(4)
    down[:3, :3] = np.diag([1.0, -1.0, -1.0])  # tool axis straight down, on the axis
    down[:3, 3] = [0.0, 0.0, 500.0]
    sols = arm.ik_frame(down)
    assert len(sols) >= 2
    np.testing.assert_allclose(sols[:2, 0], 0.0, atol=1e-15)  # documented choice: theta1 = 0 in front
    pos, rot = frame_error(arm, sols, down)
    assert pos <= 1e-9 and rot <= 1e-12


@pytest.mark.parametrize("degrees", [0.001, 5.0, 30.0, 90.0])
def test_frame_rotated_out_of_the_plane_has_no_solution(degrees):
    arm = Lynxmotion()
    q = [0.3, 0.8, -0.7, 0.2, 0.1]
    T = arm.transforms(q)[-1]
    plane_normal = np.array([np.sin(q[0]), -np.cos(q[0]), 0.0])  # joints 2-4 turn about it
    axis = np.cross(T[:3, 2], plane_normal)  # turning about this tilts z5 out of the plane
    R = T.copy()
    R[:3, :3] = rotation(axis, np.radians(degrees)) @ T[:3, :3]
    assert arm.ik_frame(R).shape == (0, 5)
    with pytest.raises(
        Unreachable,
        match=rf"frame T: its tool axis \(z of frame \{{5\}}\) leaves the arm's "
        rf"vertical plane by {degrees:.6g} deg",
    ):
        arm.ik_frame(R, strict=True)
    with pytest.raises(Unreachable, match=rf"by {degrees:.6g} deg.*no pose vector describes it"):
        arm.pose_of_frame(R)
    assert np.isnan(arm.pose_of_frame(R[None])).all()
    # the arm follows the two other rotations: about the plane's normal (psi) and about the tool axis (mu)
    for follow in (plane_normal, T[:3, 2]):
        F = T.copy()
        F[:3, :3] = rotation(follow, np.radians(degrees)) @ T[:3, :3]
        F[:3, 3] = T[:3, 3]
        assert len(arm.ik_frame(F)) == 4


def test_small_tilts_within_the_plane_tolerance_are_accepted():
    arm = Lynxmotion()
    q = [0.3, 0.8, -0.7, 0.2, 0.1]
    T = arm.transforms(q)[-1]
    axis = np.cross(T[:3, 2], [np.sin(q[0]), -np.cos(q[0]), 0.0])
    for angle, count in ((0.5 * PLANE_TOL, 4), (3 * PLANE_TOL, 0)):
        R = T.copy()
        R[:3, :3] = rotation(axis, angle) @ T[:3, :3]
        sols = arm.ik_frame(R)
        assert len(sols) == count
        if count:
            assert frame_error(arm, sols, R)[1] <= 2 * PLANE_TOL


def test_out_of_reach_frame_message():
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    T[:3, 3] *= 3
    wrist = np.linalg.norm(T[:3, 3] - arm.L3 * T[:3, 2] - [0, 0, arm.d1])
    assert arm.ik_frame(T).shape == (0, 5)
    with pytest.raises(
        Unreachable,
        match=rf"frame T: its wrist centre is {wrist - 600:.6g} mm beyond the reach "
        rf"L1 \+ L2 = 600 mm of the shoulder \(distance {wrist:.6g} mm\)",
    ):
        arm.ik_frame(T, strict=True)
    with pytest.raises(Unreachable, match=r"frame T\[1\]: its wrist centre is"):
        arm.ik_frame(np.stack([np.eye(4) @ arm.transforms([0] * 5)[-1], T]), strict=True)
    near = Lynxmotion(L1=400.0, L2=250.0).transforms([0.0, 0.5, np.pi, 0.0, 0.0])[-1]
    wrist = near[:3, 3] - 150.0 * near[:3, 2]
    near[:3, 3] += 0.3 * ([0, 0, 100.0] - wrist) / np.linalg.norm([0, 0, 100.0] - wrist)  # 0.3 mm closer
    with pytest.raises(Unreachable, match=r"wrist centre is 0.3 mm closer than \|L1 - L2\| = 150 mm"):
        Lynxmotion(L1=400.0, L2=250.0).ik_frame(near, strict=True)
    assert arm.ik_frame(np.stack([T, T])).shape == (2, 4, 5) and np.isnan(arm.ik_frame(np.stack([T, T]))).all()


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda T: T * np.array([[1, 1, 1, 1], [1, 1, 1, 1], [1, 1, 1.01, 1], [1, 1, 1, 1]]), r"not orthonormal"),
        (lambda T: T @ np.diag([1.0, 1.0, -1.0, 1.0]), r"reflection \(det R = -1\)"),
        (lambda T: T + np.array([[0, 0, 0, 0]] * 3 + [[0, 0, 1e-6, 0]]), r"its last row is \[0, 0, 1e-06, 1\]"),
        (lambda T: np.diag([2.0, 2.0, 2.0, 1.0]), r"not orthonormal: R R\^T differs from the identity by 3"),
        (lambda T: T[:3], r"T must be a 4 x 4 homogeneous transform .* got shape \(3, 4\)"),
        (lambda T: T.ravel(), r"T must have 2 or 3 dimension"),
        (lambda T: np.where(np.eye(4) > 0, np.nan, T), "T must be finite"),
        (lambda T: "frame", "T must be numeric"),
    ],
)
def test_non_rigid_input_is_refused(make, match):
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    with pytest.raises(ValueError, match=match):
        arm.ik_frame(make(T))
    with pytest.raises(ValueError, match=match):
        arm.pose_of_frame(make(T))


def test_rigid_tolerance_is_stated_in_the_message_and_batches_name_the_frame():
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    slightly = T.copy()
    slightly[:3, :3] *= 1 + 0.2 * RIGID_TOL  # within the tolerance: accepted
    assert len(arm.ik_frame(slightly)) == 4
    bent = np.stack([T, T @ np.diag([1.0, 1.0, -1.0, 1.0])])
    with pytest.raises(
        ValueError, match=r"T\[1\] is not a rigid transform: .*\(tolerance kin.lynx.RIGID_TOL = 1e-09\)"
    ):
        arm.ik_frame(bent)
    with pytest.raises(ValueError, match="strict must be True or False"):
        arm.ik_frame(T, strict="yes")
    assert arm.ik_frame(np.zeros((0, 4, 4))).shape == (0, 4, 5)


def _far(arm, q, scale):
    """The end frame of q with its position scaled (same vertical plane, tool axis still in it)."""
    T = arm.transforms(q)[-1].copy()
    T[:3, 3] *= scale
    return T


def test_strict_ik_frame_of_a_stack_names_the_frame_and_its_wrist_distance():
    arm = Lynxmotion()
    good, far = arm.transforms([0.4, 0.9, -0.8, 0.3, 0.2])[-1], _far(arm, [0.4, 0.9, -0.8, 0.3, 0.2], 3.0)
    wrist = far[:3, 3] - arm.L3 * far[:3, 2] - [0.0, 0.0, arm.d1]  # the wrist centre, by hand
    beyond = float(np.linalg.norm(wrist)) - (arm.L1 + arm.L2)
    with pytest.raises(kin.Unreachable, match=rf"frame T\[1\]: its wrist centre is {beyond:.6g} mm beyond"):
        arm.ik_frame(np.stack([good, far]), strict=True)
    with pytest.raises(kin.Unreachable, match=rf"frame T: its wrist centre is {beyond:.6g} mm beyond"):
        arm.ik_frame(far, strict=True)


def test_a_tool_axis_normal_to_the_plane_up_to_rounding_is_90_degrees_out():
    # z of the frame is the plane's normal (0, 1, 0) lengthened by 3e-10 (within RIGID_TOL): the sine
    # of its angle to the plane is 1 + 3e-10, which must read as 90 deg, not arcsin's NaN
    T = np.array([[1.0, 0.0, 0.0, 200.0], [0.0, 0.0, 1.0 + 3e-10, 0.0], [0.0, -1.0, 0.0, 100.0], [0, 0, 0, 1]])
    arm = Lynxmotion()
    message = r"leaves the arm's vertical plane by 90 deg"
    with pytest.raises(kin.Unreachable, match=rf"frame T: its tool axis \(z of frame \{{5\}}\) {message}"):
        arm.ik_frame(T, strict=True)
    with pytest.raises(kin.Unreachable, match=rf"frame T\[0\]: its tool axis \(z of frame \{{5\}}\) {message}"):
        arm.ik_frame(T[None], strict=True)
    with pytest.raises(ValueError, match=message):
        arm.pose_of_frame(T)


def test_the_stack_check_names_the_frame_that_is_not_rigid():
    T = np.stack([np.eye(4), np.eye(4)])
    T[1, 3, 2] = 1e-3
    with pytest.raises(ValueError, match=r"T\[1\] is not a rigid transform: its last row is \[0, 0, 0\.001, 1\]"):
        Lynxmotion().ik_frame(T)


def test_the_single_frame_path_wraps_and_checks_as_the_batch_does():
    import math

    from kin.angles import wrap_unchecked
    from kin.lynx.checks import _rigid_one, _wrap_one

    rng = np.random.default_rng(8)
    x = np.concatenate([rng.uniform(-50, 50, 5000), [math.pi, -math.pi, 3 * math.pi, -3 * math.pi, 1e-300, -1e-17]])
    x = np.concatenate([x, np.nextafter(x, np.inf), np.nextafter(x, -np.inf)])
    assert np.array_equal(np.array([_wrap_one(v) for v in x.tolist()]), wrap_unchecked(x))
    arm = Lynxmotion()
    Q = rng.uniform(-np.pi, np.pi, (200, 5))
    T = arm.transforms(Q)[:, -1]
    assert all(_rigid_one(F.tolist()) for F in T)
    for F in T[:50]:  # the single frame's kernel is printed by sympy, which orders sums and products its own way:
        # the same solutions, the same branches kept, equal to rounding (5.7e-14 rad at worst over 2000 frames)
        batch = arm.ik_frame(F[None])[0]
        np.testing.assert_allclose(arm.ik_frame(F), batch[~np.isnan(batch[:, 0])], rtol=0, atol=1e-12)
    bent = T[0].copy()
    bent[0, 0] += 1e-6
    assert not _rigid_one(bent.tolist())
    with pytest.raises(ValueError, match="not a rigid transform"):
        arm.ik_frame(bent)


@pytest.mark.parametrize("dims", list(ARMS.values()), ids=list(ARMS))
def test_the_one_frame_kernel_agrees_with_the_batch_on_degenerate_frames(dims):
    # the single frame's printed kernel against the batch's arrays where branches merge or theta1 comes from the
    # tool axis: stretched and folded elbows, the arm straight up (on the base axis, tool vertical), psi = 0
    arm, rng = Lynxmotion(**dims), np.random.default_rng(3)
    Q = rng.uniform(-np.pi, np.pi, (120, 5))
    Q[0::4, 2], Q[1::4, 2] = 0.0, np.pi
    Q[2::4, 1:4] = [np.pi / 2, 0.0, 0.0]
    Q[3::4, 3] = -Q[3::4, 1] - Q[3::4, 2]
    T = arm.transforms(Q)[:, -1]
    S = arm.ik_frame(T)
    for k in range(len(T)):
        one, rows = arm.ik_frame(T[k]), S[k][~np.isnan(S[k, :, 0])]
        assert one.shape == rows.shape, k
        np.testing.assert_allclose(np.abs(wrap(one - rows)), 0.0, atol=1e-12)
        assert len(rows) >= 1
