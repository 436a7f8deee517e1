"""ik_path: one branch along a path, carried across gaps, vectorised with a prefix scan (issue 10)."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kin import Unreachable, wrap
from kin.lynx import BRANCHES, REACH_RTOL, Lynxmotion
from kin.trajectory import straight_line

from .conftest import ARMS


def loop_path(arm, poses, q0=None, elbow="up", shoulder="front"):
    """The plain per-sample Python loop that ik_path must equal: ik(..., near=previous), gaps stepped over."""
    out = np.full((len(poses), 5), np.nan)
    previous = None if q0 is None else np.asarray(q0, dtype=float)
    reach = [len(arm.ik_all(pose)) > 0 for pose in poses]
    tol = REACH_RTOL * (arm.d1 + arm.L1 + arm.L2 + arm.L3)
    on_axis = [math.hypot(pose[0], pose[1]) <= tol for pose in poses]
    for i, pose in enumerate(poses):
        solutions = arm.ik_all(pose)
        if len(solutions) == 0:
            continue  # no branch reaches it: a NaN row, the branch carries on
        turn = 0.0  # on the base axis: theta1 of the reachable sample before
        if on_axis[i]:  # (after, at the start), as the front shoulder has it
            near = [j for j in range(i - 1, -1, -1) if reach[j] and not on_axis[j]]
            near = near or [j for j in range(i + 1, len(poses)) if reach[j] and not on_axis[j]]
            near = near or [reach.index(True)]  # all on the axis: the first reachable sample's
            turn = math.atan2(poses[near[0]][1], poses[near[0]][0])
            turn -= math.atan2(pose[1], pose[0])  # from the front shoulder's theta1 there
        turned = np.array([turn, 0, 0, 0, 0])
        if previous is None:
            try:
                q = wrap(arm.ik(pose, elbow=elbow, shoulder=shoulder) + turned)
            except Unreachable:
                q = wrap(solutions[0] + turned)  # the first branch (in BRANCHES order) that reaches it
        elif on_axis[i]:  # ik(near=previous) among the turned solutions
            solutions = solutions + turned
            if q0 is not None and not any(reach[j] and not on_axis[j] for j in range(i)):
                solutions[:, 0] = q0[0]  # the start on the axis keeps q0's theta1, any shoulder
            q = solutions[int(np.argmin(np.sum(wrap(solutions - previous) ** 2, axis=1)))]
            q = previous + wrap(q - previous)
        else:
            q = arm.ik(pose, near=previous)
        out[i] = q
        previous = q
    return out


def polyline(waypoints, counts):
    pieces = [np.linspace(a, b, n, endpoint=False) for a, b, n in zip(waypoints[:-1], waypoints[1:], counts)]
    return np.vstack(pieces + [np.asarray(waypoints[-1:])])


pose_values = st.tuples(
    st.floats(-800, 800), st.floats(-800, 800), st.floats(-500, 900), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi)
)


@given(
    dims=st.sampled_from(list(ARMS.values())),
    waypoints=st.lists(pose_values, min_size=2, max_size=4),
    counts=st.lists(st.integers(2, 40), min_size=3, max_size=3),
    q0=st.one_of(st.none(), st.lists(st.floats(-7, 7), min_size=5, max_size=5)),
    branch=st.sampled_from(BRANCHES),
)
def test_property_ik_path_equals_the_per_sample_loop(dims, waypoints, counts, q0, branch):
    arm = Lynxmotion(**dims)
    poses = polyline(np.array(waypoints), counts)
    shoulder, elbow = branch
    got = arm.ik_path(poses, q0=q0, elbow=elbow, shoulder=shoulder)
    want = loop_path(arm, poses, q0=q0, elbow=elbow, shoulder=shoulder)
    np.testing.assert_array_equal(np.isnan(got[:, 0]), np.isnan(want[:, 0]))  # NaN only where no branch reaches
    ok = ~np.isnan(got[:, 0])
    assert np.isnan(got[~ok]).all()
    if ok.any():
        # the same branch at every sample; the representatives agree except where a joint steps by exactly pi,
        # which either sign of pi takes equally well
        np.testing.assert_allclose(wrap(got[ok] - want[ok]), 0.0, atol=1e-9)
        np.testing.assert_allclose(got[ok][0], want[ok][0], atol=1e-9)
        pos_err = np.abs(arm.fk(got[ok])[:, :3] - poses[ok, :3]).max()
        assert pos_err <= 1e-9
        steps = np.diff(got[ok], axis=0)
        assert np.all(np.abs(steps) <= np.pi + 1e-12)  # never a 2 pi jump
        np.testing.assert_allclose(np.abs(steps), np.abs(wrap(steps)), atol=1e-9)  # each the shortest way round


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
@pytest.mark.parametrize("n", [2, 3, 51, 64, 200])
def test_line_over_the_base_axis_keeps_theta1(dims, n):
    """Through the base axis the front shoulder's theta1 flips by pi; the path switches shoulder instead."""
    arm = Lynxmotion(**dims)
    z = arm.d1 + 0.3 * (arm.L1 + arm.L2)
    line = np.linspace([-300, 0, z, 0.2, 0], [300, 0, z, 0.2, 0], n)
    q = arm.ik_path(line)
    assert np.isfinite(q).all()
    np.testing.assert_allclose(arm.fk(q)[:, :3], line[:, :3], atol=1e-9)
    assert np.ptp(q[:, 0]) < 1e-9  # the base does not turn
    step = np.abs(np.diff(q, axis=0)).max()
    assert step < 4.0 * 600 / (n - 1) / min(arm.L1, arm.L2)  # joint steps as small as the motion
    per_sample = arm.ik(line)  # the named branch sample by sample: a pi jump
    if n > 2:
        assert np.abs(np.diff(per_sample[:, 0])).max() > 3.0


def test_path_keeps_one_branch():
    arm = Lynxmotion()
    s = np.linspace(0, 1, 2001)[:, None]
    path = (1 - s) * [450, -200, 150, -0.3, -3.0] + s * [300, 350, 350, 0.4, 3.0]
    q = arm.ik_path(path)
    assert np.max(np.abs(np.diff(q, axis=0))) < 0.02  # no jumps between branches
    np.testing.assert_allclose(q[0], arm.ik(path[0]), atol=1e-12)  # starts on the named branch
    assert np.ptp(q[:, 4]) > 5.9 and np.all(np.diff(q[:, 4]) > 0)  # mu unwrapped through +-pi: 6 rad of roll
    got = arm.fk(q)
    assert np.abs(got[:, :3] - path[:, :3]).max() <= 1e-9 and np.abs(wrap(got[:, 3:] - path[:, 3:])).max() <= 1e-12
    q0 = arm.ik(path[0], elbow="down")
    qd = arm.ik_path(path, q0=q0)
    np.testing.assert_allclose(qd[0], q0, atol=1e-12)
    assert np.all(np.sign(qd[:, 2]) == np.sign(q0[2]))  # stayed elbow-down
    np.testing.assert_allclose(arm.ik_path(path, elbow="down"), qd, atol=1e-12)
    turned = arm.ik_path(path, q0=q0 + 2 * np.pi)  # the representative nearest to q0
    np.testing.assert_allclose(turned, qd + 2 * np.pi, atol=1e-9)
    back = arm.ik_path(path, shoulder="back")
    np.testing.assert_allclose(back[0], arm.ik(path[0], shoulder="back"), atol=1e-12)


def test_gap_carries_the_branch_across():
    arm = Lynxmotion()
    a, far, b = [450, -100, 200, 0.1, 0], [1500, 0, 200, 0.1, 0], [450, 100, 200, 0.1, 0]
    path = np.vstack([np.linspace(a, far, 30), np.linspace(far, b, 30)])
    unreachable = np.array([len(arm.ik_all(p)) == 0 for p in path])
    assert unreachable.any() and not unreachable.all()
    for elbow in ("up", "down"):
        q = arm.ik_path(path, elbow=elbow)
        np.testing.assert_array_equal(np.isnan(q[:, 0]), unreachable)
        sign = np.sign(q[~unreachable, 2])
        assert np.all(sign == (-1 if elbow == "up" else 1))  # the same elbow after the gap
        np.testing.assert_allclose(q, loop_path(arm, path, elbow=elbow), atol=1e-9)


def test_start_unreachable_then_only_the_back_shoulder():
    """No NaN where another branch reaches: the first samples are out of reach, the next only from behind."""
    arm = Lynxmotion(L1=400.0, L2=250.0, L3=100.0)
    only_back = [60.0, 0.0, arm.d1, np.pi / 2, 0.0]  # front wrist centre too close to the shoulder
    assert len(arm.ik_all(only_back)) == 2 and np.all(np.abs(arm.ik_all(only_back)[:, 0]) > 3)
    path = np.array([[2000.0, 0, 0, 0, 0]] * 3 + [only_back] * 3 + [[2000.0, 0, 0, 0, 0]] + [only_back])
    q = arm.ik_path(path)
    np.testing.assert_array_equal(np.isnan(q[:, 0]), [True] * 3 + [False] * 3 + [True, False])
    np.testing.assert_allclose(q[3], arm.ik(only_back, shoulder="back"), atol=1e-12)
    np.testing.assert_allclose(q[[4, 5, 7]], np.repeat(q[3:4], 3, axis=0), atol=1e-12)
    np.testing.assert_allclose(q, loop_path(arm, path), atol=1e-12)


def test_all_unreachable_and_empty():
    arm = Lynxmotion()
    assert np.isnan(arm.ik_path(np.full((4, 5), 2000.0))).all()
    assert arm.ik_path(np.zeros((0, 5))).shape == (0, 5)
    one = arm.ik_path([[400.0, 0, 200, 0, 0]])
    np.testing.assert_allclose(one[0], arm.ik([400.0, 0, 200, 0, 0]), atol=1e-12)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda a: a.ik_path(np.zeros(5)), r"poses must have 2 dimension\(s\), got shape \(5,\)"),
        (lambda a: a.ik_path(np.zeros((3, 4))), "poses must have 5 entries along its last axis"),
        (lambda a: a.ik_path([[0, 0, np.nan, 0, 0]]), "poses must be finite"),
        (lambda a: a.ik_path(np.zeros((3, 5)), q0=np.zeros((3, 5))), r"q0 must have 1 dimension\(s\)"),
        (lambda a: a.ik_path(np.zeros((3, 5)), q0=[0, 0, 0]), "q0 must have 5 entries"),
        (lambda a: a.ik_path(np.zeros((3, 5)), q0=[0, 0, np.inf, 0, 0]), "q0 must be finite"),
        (lambda a: a.ik_path(np.zeros((3, 5)), elbow="left"), "elbow must be one of"),
        (lambda a: a.ik_path(np.zeros((3, 5)), shoulder=1), "shoulder must be one of"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call(Lynxmotion())


@pytest.mark.parametrize("L3", [0.0, 100.0])
@pytest.mark.parametrize("psi", [np.pi / 2, 0.4])
def test_a_sample_on_the_base_axis_carries_theta1(L3, psi):
    # the line crosses the base axis at a sample; atan2(0, 0) = 0 there would swing theta1 by pi/2 twice
    arm = Lynxmotion(L3=L3)
    line = np.linspace([0.0, -150.0, 300.0, psi, 0.0], [0.0, 150.0, 300.0, psi, 0.0], 301)
    assert np.hypot(*line[150, :2]) == 0.0
    q = arm.ik_path(line)
    np.testing.assert_allclose(arm.fk(q)[:, :3], line[:, :3], atol=1e-9)
    steps = np.abs(np.diff(q, axis=0)).max()
    assert steps < 0.01, f"a jump of {steps:.3g} rad between neighbours 1 mm apart"
    assert q[150, 0] == pytest.approx(q[149, 0], abs=1e-12)


def test_straight_line_over_the_base_axis_moves_at_the_line_speed():
    arm = Lynxmotion(L3=100.0)
    keys = np.array([[0.0, -150.0, 300.0, np.pi / 2, 0.0], [0.0, 150.0, 300.0, np.pi / 2, 0.0]])
    traj = straight_line(arm, keys, 50.0, dt=0.01, limits=False)
    np.testing.assert_allclose(traj.pd, np.tile([0.0, 50.0, 0.0], (len(traj.t), 1)), atol=1e-9)
    assert np.abs(traj.qd).max() < 1.0  # rad/s: no swing round the axis


def test_q0_keeps_its_theta1_where_the_path_starts_on_the_base_axis():
    arm = Lynxmotion()
    p0 = np.array([0.0, 0.0, 400.0, 0.3, 0.0])
    path = np.linspace(p0, p0 + [0, 0, 50, 0, 0], 3)
    for solution in arm.ik_all(p0):  # each shoulder's and elbow's other joints
        q0 = solution.copy()
        q0[0] = 2.0  # on the axis any theta1 reaches the pose
        q = arm.ik_path(path, q0=q0)
        np.testing.assert_allclose(q[0], q0, atol=1e-12)
        np.testing.assert_allclose(q[:, 0], 2.0, atol=1e-12)
        np.testing.assert_allclose(arm.fk(q)[:, :3], path[:, :3], atol=1e-9)


def test_a_path_that_starts_on_the_base_axis_takes_theta1_from_its_first_sample_off_it():
    # without q0 the samples on the axis (theta1 free) take the theta1 of the first sample after them
    # (atan2(10, 0) = pi/2), not of a later one; the path then turns towards +x
    arm = Lynxmotion()
    xy = [(0, 0)] * 3 + [(0, 10), (10, 10), (30, 10)]
    P = np.array([[x, y, 400.0, 0.0, 0.0] for x, y in xy], dtype=float)
    q = arm.ik_path(P)
    expected = [math.pi / 2] * 4 + [math.atan2(10, 10), math.atan2(10, 30)]
    np.testing.assert_allclose(q[:, 0], expected, rtol=0, atol=1e-12)
