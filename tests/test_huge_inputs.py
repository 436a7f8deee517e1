"""Huge and tiny inputs give a result or a clean ValueError, never a raw error or a leaked numpy warning (issue 23).

Each case was found by sampling the public API with entries near the floating-point limits; every call runs with
RuntimeWarning as an error (the project's setting for kin).
"""

import warnings

import numpy as np
import pytest

from kin import Lynxmotion, Planar3RRR, Unreachable, allocate_times, straight_line
from kin.mdh import chain, cumulative
from kin.obstacles import Sphere, avoid_sphere, detour_paths


@pytest.fixture(autouse=True)
def no_numpy_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        yield


@pytest.mark.parametrize("profile", ["trapezoid", "constant"])
@pytest.mark.parametrize("speed", [1e300, 1e155])
def test_a_straight_line_too_fast_for_floating_point_is_refused(profile, speed):
    # the trapezoid raised a raw OverflowError, then leaked an overflow from the norms of its accelerations
    keys = [[400, 100, 200, 0, 0], [450, 50, 250, 0, 0]]
    with pytest.raises(ValueError, match=r"the motion is too fast for floating point: speed 1e\+\d+ mm/s"):
        straight_line(Lynxmotion(L3=0.0), keys, speed, profile=profile)


def test_a_fast_straight_line_below_the_limit_is_followed():
    traj = straight_line(Lynxmotion(L3=0.0), [[400, 100, 200, 0, 0], [450, 50, 250, 0, 0]], 1e70, profile="trapezoid")
    assert np.all(np.isfinite(traj.qdd))


def test_batch_ik_frame_and_ik_of_poses_far_out_of_reach():
    arm = Lynxmotion()
    T = np.tile(arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1], (3, 1, 1))
    T[0, 0, 3], T[1, 2, 3] = 1e308, -1e308
    S = arm.ik_frame(T)
    assert np.isnan(S[:2]).all() and np.isfinite(S[2]).all()
    P = np.array([[1e308, 0, 0, 0, 0], [0, 1e308, -1e308, 0, 0], [400, 100, 250, 0.3, 0.1]])
    q = arm.ik(P, near=np.zeros(5))
    assert np.isnan(q[:2]).all() and np.allclose(arm.fk(q[2]), P[2], atol=1e-9)
    assert np.isnan(arm.ik_path(P)[:2]).all()
    with pytest.raises(ValueError, match=r"is not a rigid transform: its rotation is not orthonormal"):
        arm.ik_frame(np.where(np.eye(4) == 1, 1e308, 0.0))


def test_planar_jacobians_far_off_refuse_without_overflow():
    with pytest.raises(ValueError, match="theta does not close the legs"):
        Planar3RRR().jacobians(1e308, 0, 0, [0, 0, 0])


@pytest.mark.parametrize("method", ["fk", "transforms", "jacobian", "geometric_jacobian", "singularity"])
def test_joint_angles_whose_pitch_overflows_are_refused(method):
    arm = Lynxmotion()
    with pytest.raises(ValueError, match=r"q must keep \|theta2\| \+ \|theta3\| \+ \|theta4\| finite"):
        getattr(arm, method)(np.full((2, 5), 1e308))
    assert np.isfinite(arm.fk([0.0, 0.0, 0.0, 1e308, 1e308])).all()  # one huge angle in the pitch is fine


def test_a_chain_product_that_overflows_is_refused():
    links = np.tile(np.eye(4), (2, 1, 1))
    links[:, 0, 1] = links[:, 1, 0] = 1e200
    with pytest.raises(ValueError, match="make the chain product overflow"):
        chain(links)
    with pytest.raises(ValueError, match="make the chain product overflow"):
        cumulative(links)


def test_allocation_of_huge_steps_and_totals_is_refused():
    with pytest.raises(ValueError, match="waypoints up to 1e\\+308 apart make the segment lengths overflow"):
        allocate_times([[1e308], [-1e308], [0.0]], 3.0)
    with pytest.raises(ValueError, match=r"total must be at most .* s, got 1e\+308 s"):
        allocate_times([[0.0], [1.0], [3.0]], 1e308, "optimal")


def test_plans_round_a_sphere_from_far_away_are_refused():
    ball = Sphere([500, 125, 100], 50.0)
    start, goal = np.array([1e308, 125, 200, 0, 0]), np.array([400, 125, 200, 0, 0])
    with pytest.raises(ValueError, match="start must lie within 1e\\+100 mm of the origin"):
        detour_paths(start, goal, ball, 75.0)
    with pytest.raises(Unreachable, match=r"keyframe K0 cannot be reached: the point \(1e\+308, 125, 200\) mm"):
        avoid_sphere(Lynxmotion(), start, goal, ball, 100.0, 20.0)


def min_snap_case(**bounds):
    from kin import min_snap

    W, T = np.array([[0.0, 0.0], [30.0, 10.0], [50.0, 40.0]]), [1.0, 2.0]
    return min_snap(W, T, 9, keep_out=([10.0, 10.0], 1.0), samples_per_segment=10, **bounds)


@pytest.mark.parametrize("bound", [1e12, 1e16, 1e300, 1e308])
def test_a_bound_too_loose_to_bind_gives_the_unbounded_answer(bound):
    # 1e16 mm/s gave a 30x costlier trajectory (Clarabel's scaling broke on the row), 1e12 a solver failure,
    # 1e308 an overflow warning
    free = min_snap_case().cost()
    assert min_snap_case(max_speed=bound, max_accel=1000.0).cost() == pytest.approx(free, rel=1e-9)
    assert min_snap_case(max_accel=bound).cost() == pytest.approx(free, rel=1e-9)


def test_a_left_out_row_that_binds_is_solved_with(monkeypatch):
    import kin.minsnap.qp as qp

    tight = min_snap_case(max_speed=50.0)
    assert tight.cost() > 1.01 * min_snap_case().cost()  # the bound binds
    monkeypatch.setattr(qp, "LOOSE_BOUND", 0.0)  # every row left out first: the answer breaks them all
    again = min_snap_case(max_speed=50.0)
    assert again.cost() == pytest.approx(tight.cost(), rel=1e-9)
