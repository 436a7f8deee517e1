"""Trajectories between keyframes (section 1.5): free motion, straight line, sphere avoidance."""

import warnings

import numpy as np
import pytest

from kin import Unreachable
from kin.lynx import Lynxmotion
from kin.obstacles import avoid_sphere, link_clearance, sphere_clearance
from kin.ppoly import PiecewisePolynomial
from kin.report import TABLE2
from kin.trajectory import free_motion, keyframe_joints, straight_line


@pytest.fixture
def arm():
    return Lynxmotion(L3=0.0)


@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_free_motion_boundary_conditions(kind, rng):
    arm = Lynxmotion()
    for _ in range(20):
        Q = rng.uniform(-3, 3, (rng.integers(2, 7), 5))
        T = rng.uniform(0.5, 5.0, len(Q) - 1)
        traj = free_motion(arm, Q, T, kind=kind, t0=rng.uniform(-5, 5))
        spline = traj.spline
        b = spline.breaks
        np.testing.assert_allclose(spline(b), Q, atol=1e-12)
        for end in (b[1:], b[:-1]):  # both sides of every keyframe
            np.testing.assert_allclose(spline(end, 1), 0.0, atol=1e-12)
            if kind == "quintic":
                np.testing.assert_allclose(spline(end, 2), 0.0, atol=1e-12)
        np.testing.assert_allclose(traj.t[[0, -1]], b[[0, -1]], atol=0)
        assert set(np.round(b, 12)) <= set(np.round(traj.t, 12))


def test_report_first_segment_coefficients(arm):
    q = keyframe_joints(arm, TABLE2, limits=False, elbow="down")
    c = free_motion(arm, q).spline.coefficients[0, ::-1, 1]
    np.testing.assert_allclose(c, [-0.01405, 0.04215, 0.0, -0.3717], atol=6e-5)   # the report's p_{2,1}


def test_free_motion_start_equal_to_goal_and_offset_times(arm):
    q = keyframe_joints(arm, TABLE2[:1])
    traj = free_motion(arm, np.vstack([q, q]), 3.0, t0=10.0, times=np.linspace(10, 13, 7))
    np.testing.assert_allclose(traj.q, np.repeat(q, 7, axis=0))
    np.testing.assert_array_equal(traj.qd, 0.0)
    assert traj.t[0] == 10.0 and traj.duration == 3.0


def test_piecewise_polynomial_outside_and_integral():
    pp = PiecewisePolynomial([[[1.0], [2.0], [3.0]]], [2.0])   # 1 + 2 t + 3 t^2 on [0, 2]
    with pytest.raises(ValueError, match="outside the trajectory"):
        pp([2.5])
    # int_0^2 (2 + 6t)^2 dt = 4*2 + 24*2 + 36*8/3 = 152
    assert np.isclose(pp.integral_of_squared(1), 152.0)


@pytest.mark.parametrize("profile", ["constant", "trapezoid"])
def test_straight_line_on_segments_and_on_time(arm, profile):
    speed = 40.0
    traj = straight_line(arm, TABLE2, speed, profile=profile, dt=0.02)
    lengths = np.linalg.norm(np.diff(TABLE2[:, :3], axis=0), axis=1)
    if profile == "constant":
        np.testing.assert_allclose(np.diff(traj.keyframe_times), lengths / speed, rtol=1e-14)
    for k, tk in enumerate(traj.keyframe_times):
        i = np.argmin(np.abs(traj.t - tk))
        assert abs(traj.t[i] - tk) < 1e-12
        assert np.linalg.norm(traj.p[i] - TABLE2[k, :3]) < 1e-9
    seg = np.clip(np.searchsorted(traj.keyframe_times, traj.t, side="right") - 1, 0, len(lengths) - 1)
    a, b = TABLE2[seg, :3], TABLE2[seg + 1, :3]
    u = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
    off = (traj.p - a) - np.sum((traj.p - a) * u, axis=1, keepdims=True) * u
    assert np.linalg.norm(off, axis=1).max() <= 1e-9
    v = np.linalg.norm(traj.pd, axis=1)
    assert v.max() <= speed * (1 + 1e-12)
    if profile == "trapezoid":
        idx = [np.argmin(np.abs(traj.t - tk)) for tk in traj.keyframe_times]
        np.testing.assert_allclose(v[idx], 0.0, atol=1e-9)
    assert arm.within_limits(traj.q).all()
    assert np.abs(np.diff(traj.q, axis=0)).max() < 0.1   # one branch, no jumps


def test_straight_line_leaving_the_workspace_names_time_and_point():
    arm = Lynxmotion(L1=250.0, L2=400.0, L3=0.0)    # a hole of radius 150 mm round the shoulder
    poses = np.array([[250.0, 10.0, 100.0, 0, 0], [-250.0, 10.0, 100.0, 0, 0]])
    with pytest.raises(Unreachable, match=r"at t = \d+\.\d+ s cannot be reached"):
        straight_line(arm, poses, 50.0, limits=False)


@pytest.mark.parametrize("seed", range(8))
def test_avoidance_keeps_the_clearance(seed):
    rng = np.random.default_rng(seed)
    arm = Lynxmotion()
    A, B = np.array([450.0, -150, 150, 0, 0]), np.array([300.0, 300, 250, 0, 0])
    c = A[:3] + rng.uniform(0.3, 0.7) * (B[:3] - A[:3]) + rng.normal(0, 15, 3)
    R, D = rng.uniform(20, 60), rng.uniform(10, 80)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        plan = avoid_sphere(arm, A, B, c, R, D, speed=60.0, dt=0.02)
    need = min(D, sphere_clearance(A[:3], c, R), sphere_clearance(B[:3], c, R))
    assert np.isclose(plan.clearance.required, need)
    assert sphere_clearance(plan.p, c, R).min() >= need - 1e-6
    assert plan.clearance.min_end >= need - 1e-6
    assert link_clearance(arm, plan.q, c, R).min() >= 0
    np.testing.assert_allclose(plan.p[[0, -1]], [A[:3], B[:3]], atol=1e-9)


def test_report_case_warns_and_holds_75_mm(arm):
    with pytest.warns(UserWarning, match="inside the safe distance"):
        plan = avoid_sphere(arm, [500, 250, 100, 0, 0], [500, 0, 100, 0, 0], [500, 125, 100], 50.0, 100.0, 20.0)
    assert plan.clearance.min_end >= 75.0 - 1e-9


def test_avoidance_errors(arm):
    with pytest.raises(ValueError, match="goal is inside the obstacle"):
        avoid_sphere(arm, [500, 250, 100, 0, 0], [500, 0, 100, 0, 0], [500, 10, 100], 50.0, 10.0, 20.0)
    with pytest.raises(ValueError, match="no plan: none of the detours"), warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        # a sphere round the shoulder: the end effector keeps clear, the upper arm cannot
        avoid_sphere(arm, [300, 300, 100, 0, 0], [300, -300, 100, 0, 0], [0, 0, 100], 50.0, 100.0, 20.0)


def test_csv_export(arm, tmp_path):
    traj = straight_line(arm, TABLE2[:2], 50.0)
    path = tmp_path / "traj.csv"
    traj.to_csv(path)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert open(path).readline().startswith("t_s,theta1_rad")
    np.testing.assert_allclose(data, np.column_stack([traj.t, traj.q, traj.p]), rtol=1e-9, atol=1e-9)


def test_summary_figures(arm):
    traj = free_motion(arm, keyframe_joints(arm, TABLE2))
    s = traj.summary()
    assert s["duration [s]"] == 8.0
    assert s["path length [mm]"] > np.linalg.norm(np.diff(TABLE2[:, :3], axis=0), axis=1).sum() - 1e-6
    assert s["peak joint speed [rad/s]"] > 0 and s["integral of squared jerk [rad^2/s^5]"] > 0


@pytest.mark.parametrize("call, exc, match", [
    (lambda a: straight_line(a, np.vstack([TABLE2[:2], TABLE2[1:2]]), 50.0), ValueError, "same position"),
    (lambda a: straight_line(a, TABLE2, 0.0), ValueError, "speed must be positive"),
    (lambda a: straight_line(a, TABLE2, -5.0), ValueError, "speed must be positive"),
    (lambda a: straight_line(a, TABLE2, 5.0, profile="trapezoid", accel=0.0), ValueError, "accel must be positive"),
    (lambda a: straight_line(a, TABLE2[:1], 5.0), ValueError, "at least 2 keyframes"),
    (lambda a: free_motion(a, np.zeros((3, 5)), [1.0, 0.0]), ValueError, "segment 1 has duration 0"),
    (lambda a: free_motion(a, np.zeros((3, 5)), [1.0, -2.0]), ValueError, "must be positive"),
    (lambda a: free_motion(a, np.zeros((3, 5)), [1.0, 2.0, 3.0]), ValueError, "shape \\(2,\\)"),
    (lambda a: free_motion(a, np.zeros((3, 5)), kind="linear"), ValueError, "kind must be one of"),
    (lambda a: keyframe_joints(a, np.vstack([TABLE2, [900, 0, 100, 0, 0]])), Unreachable, "keyframe K5"),
    (lambda a: straight_line(a, np.vstack([TABLE2[:1], [np.nan, 0, 0, 0, 0]]), 5.0), ValueError, "finite"),
    (lambda a: avoid_sphere(a, TABLE2[0], TABLE2[0], [0, 0, 0], 10.0, 5.0, 5.0), ValueError, "same position"),
])
def test_bad_input(arm, call, exc, match):
    with pytest.raises(exc, match=match):
        call(arm)
