"""Trajectories between keyframes (section 1.5): free motion, straight lines, speed profiles, exact figures."""

import copy
import math
import time
import warnings

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from kin import Unreachable, trajectory
from kin.lynx import Lynxmotion
from kin.ppoly import PiecewisePolynomial
from kin.report import TABLE2
from kin.trajectory import (
    Line,
    SpeedProfile,
    Timing,
    Trajectory,
    TrajectorySummary,
    comparison_table,
    follow_path,
    free_motion,
    joint_path,
    keyframe_joints,
    sample_times,
    speed_profile,
    straight_line,
)


@pytest.fixture(scope="module")
def arm():
    return Lynxmotion(L3=0.0)


@pytest.fixture(scope="module")
def q_keys(arm):
    return keyframe_joints(arm, TABLE2)


def lengths_of(P):
    return np.linalg.norm(np.diff(np.asarray(P)[:, :3], axis=0), axis=1)


# ----------------------------------------------------------------------------------- an independent reference


def reference_ik(A, B, T, d1=100.0, L1=300.0, L2=300.0):
    """theta1..4(t) along the line A -> B in T seconds, in closed form with sympy (L3 = 0, psi = 0, elbow up)."""
    t = sp.Symbol("t", real=True)
    x, y, z = (sp.Float(A[i]) + sp.Float(B[i] - A[i]) * t / sp.Float(T) for i in range(3))
    r, h = sp.sqrt(x**2 + y**2), z - d1
    c3 = (r**2 + h**2 - L1**2 - L2**2) / (2 * L1 * L2)
    th3 = -sp.acos(c3)
    th2 = sp.atan2(h, r) + sp.atan2(L2 * sp.sqrt(1 - c3**2), L1 + L2 * c3)
    return t, [sp.atan2(y, x), th2, th3, -th2 - th3]


def reference_integral(A, B, T, nu):
    t, thetas = reference_ik(A, B, T)
    return sum(
        quad(sp.lambdify(t, sp.diff(e, t, nu) ** 2, "math"), 0, T, epsabs=0, epsrel=1e-13, limit=200)[0] for e in thetas
    )


# ----------------------------------------------------------------------------------- free motion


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
        assert traj.continuity == (1 if kind == "cubic" else 2) if len(Q) > 2 else traj.continuity == math.inf


def test_report_first_segment_coefficients(arm):
    q = keyframe_joints(arm, TABLE2, limits=False, elbow="down")
    c = free_motion(arm, q).spline.coefficients[0, ::-1, 1]
    np.testing.assert_allclose(c, [-0.01405, 0.04215, 0.0, -0.3717], atol=6e-5)  # the report's p_{2,1}


def test_free_motion_start_equal_to_goal_and_offset_times(arm):
    q = keyframe_joints(arm, TABLE2[:1])
    traj = free_motion(arm, np.vstack([q, q]), 3.0, t0=10.0, times=np.linspace(10, 13, 7))
    np.testing.assert_allclose(traj.q, np.repeat(q, 7, axis=0))
    np.testing.assert_array_equal(traj.qd, 0.0)
    assert traj.t[0] == 10.0 and traj.duration == 3.0
    assert traj.squared_jerk() == 0.0 and traj.continuity == math.inf


def test_free_motion_samples_the_spline(arm, q_keys):
    traj = free_motion(arm, q_keys, [1.0, 2.0, 1.5, 3.0], kind="quintic", dt=0.05)
    for nu, field in enumerate(("q", "qd", "qdd")):
        np.testing.assert_array_equal(getattr(traj, field), traj.spline(traj.t, nu))
    np.testing.assert_allclose(traj.p, arm.fk(traj.q)[:, :3], atol=1e-9)
    # the end-effector velocity against central differences of the FK of the spline
    h = 1e-6
    inner = traj.t[1:-1]
    fd = (arm.fk(traj.spline(inner + h))[:, :3] - arm.fk(traj.spline(inner - h))[:, :3]) / (2 * h)
    np.testing.assert_allclose(traj.pd[1:-1], fd, atol=1e-5)
    np.testing.assert_allclose(traj.pd[[0, -1]], 0.0, atol=1e-8)  # at rest at the ends (to 1e-11 of 300 mm/s)


def test_free_motion_exact_squared_jerk(arm, q_keys):
    Q, T = q_keys[:2], 2.5
    delta2 = float(np.sum(np.diff(Q, axis=0) ** 2))
    cubic = free_motion(arm, Q, T)
    quintic = free_motion(arm, Q, T, kind="quintic")
    assert cubic.squared_jerk() == pytest.approx(144 * delta2 / T**5, rel=1e-13)  # jerk -12 delta / T^3
    assert quintic.squared_jerk() == pytest.approx(720 * delta2 / T**5, rel=1e-13)  # the minimum-jerk 720
    assert quintic.integral_of_squared(4) == pytest.approx(43200 * delta2 / T**7, rel=1e-12)
    assert quintic.integral_of_squared(2) == pytest.approx(120 / 7 * delta2 / T**3, rel=1e-13)
    # through the interior keyframes the cubic's acceleration jumps: its jerk has impulses
    assert free_motion(arm, q_keys).squared_jerk() == math.inf
    assert free_motion(arm, q_keys).integral_of_squared(2) < math.inf
    assert free_motion(arm, q_keys, kind="quintic").integral_of_squared(4) == math.inf


def test_free_motion_figures_do_not_depend_on_dt(arm, q_keys):
    figures = []
    for dt in (0.1, 0.01, 0.001):
        quintic, cubic = free_motion(arm, q_keys, kind="quintic", dt=dt), free_motion(arm, q_keys, dt=dt)
        figures.append(
            (
                quintic.squared_jerk(),
                quintic.integral_of_squared(3, "task"),
                cubic.integral_of_squared(2),
                cubic.peak_joint_speed(),
                cubic.path_length(),
            )
        )
    np.testing.assert_allclose(figures[1:], [figures[0]] * 2, rtol=1e-9)
    # the samples' finite differences grow without bound instead (the report's kind of figure)
    cubic = [free_motion(arm, q_keys, dt=dt) for dt in (0.01, 0.001)]
    fd = [np.trapezoid(np.sum(np.gradient(c.qdd, c.t, axis=0) ** 2, axis=1), c.t) for c in cubic]
    assert fd[1] > 5 * fd[0]


def test_free_motion_task_space_is_checked_against_the_exact_joint_space(arm, q_keys):
    # in task space the FK of the spline: fitted; through one joint only theta1 moves, and p is a circle arc
    Q = np.array([q_keys[0], q_keys[0] + [1.0, 0, 0, 0, 0]])
    traj = free_motion(arm, Q, 2.0, kind="quintic")
    radius = np.hypot(*traj.p[0, :2])
    # |p'| = r theta1', |p''|^2 = r^2 (theta1''^2 + theta1'^4)
    joint = traj.spline
    expected = quad(lambda s: radius**2 * joint([s], 1)[0, 0] ** 2, 0, 2, epsabs=0, epsrel=1e-13)[0]
    assert traj.integral_of_squared(1, "task") == pytest.approx(expected, rel=1e-9)
    assert traj.path_length() == pytest.approx(radius * 1.0, rel=1e-9)


# ----------------------------------------------------------------------------------- speed profiles


def test_constant_profile():
    law = SpeedProfile(120.0, 40.0)
    assert (law.duration, law.peak_speed, law.ramp_time) == (3.0, 40.0, 0.0)
    np.testing.assert_allclose(law.s([0.0, 1.5, 3.0]), [0.0, 60.0, 120.0])
    np.testing.assert_array_equal(law.sd([0.0, 3.0]), [40.0, 40.0])
    assert law.law.measured_continuity() == math.inf


def test_trapezoid_peak_speed_and_arrival():
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)  # ramps of 0.5 s, 12.5 mm each
    assert law.duration == pytest.approx(2.5, rel=1e-15)  # length / v + v / a
    assert (law.peak_speed, law.ramp_time) == (50.0, 0.5)
    np.testing.assert_allclose(law.s([0.5, 2.0, 2.5]), [12.5, 87.5, 100.0], rtol=1e-15)
    np.testing.assert_allclose(law.sd([0.0, 0.25, 0.5, 1.0, 2.25, 2.5]), [0, 25, 50, 50, 25, 0], atol=1e-12)
    np.testing.assert_allclose(law.sdd([0.1, 1.0, 2.4]), [100.0, 0.0, -100.0])
    assert law.law.measured_continuity() == 1  # the acceleration jumps at the corners
    assert Timing(50.0, "trapezoid").law(100.0).ramp_time == trajectory.DEFAULT_RAMP_TIME


def test_triangle_peak_speed_and_arrival():
    law = SpeedProfile(10.0, 50.0, "trapezoid", accel=100.0)  # 10 mm < v^2 / a = 25 mm: a triangle
    assert law.ramp_time == pytest.approx(np.sqrt(0.1), rel=1e-15)  # sqrt(length / accel)
    assert law.peak_speed == pytest.approx(np.sqrt(1000.0), rel=1e-15)  # sqrt(accel * length) < 50
    assert law.duration == pytest.approx(2 * np.sqrt(0.1), rel=1e-15)
    np.testing.assert_allclose(law.s([law.ramp_time, law.duration]), [5.0, 10.0], rtol=1e-14)
    np.testing.assert_allclose(law.sd([law.ramp_time, law.duration]), [np.sqrt(1000.0), 0.0], atol=1e-12)
    assert len(law.law.durations) == 2


def test_trapezoid_exactly_without_cruise():
    law = SpeedProfile(25.0, 50.0, "trapezoid", accel=100.0)  # exactly v^2 / a
    assert len(law.law.durations) == 2 and law.duration == 1.0 and law.peak_speed == 50.0


def test_time_at_inverts_the_profile(rng):
    for law in (
        SpeedProfile(100.0, 50.0, "trapezoid", 100.0),
        SpeedProfile(10.0, 50.0, "trapezoid", 100.0),
        SpeedProfile(7.0, 3.0),
        speed_profile(1e-3, 1e3, "trapezoid", 1e9),
    ):
        tau = np.sort(np.concatenate([rng.uniform(0, law.duration, 200), law.law.breaks]))
        np.testing.assert_allclose(law.time_at(law.s(tau)), tau, rtol=0, atol=1e-12 * law.duration)
    with pytest.raises(ValueError, match=r"s must lie within the leg \[0, 7\] mm"):
        SpeedProfile(7.0, 3.0).time_at([8.0])
    with pytest.raises(ValueError, match="tau must lie within the leg's duration"):
        SpeedProfile(7.0, 3.0).s([-1.0])


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(length=0.0, speed=1.0), "length must be positive"),
        (dict(length=1.0, speed=-1.0), "speed must be positive"),
        (dict(length=1.0, speed=1.0, profile="ramp"), "profile must be one of 'constant', 'trapezoid'"),
        (dict(length=1.0, speed=1.0, profile="trapezoid", accel=0.0), "accel must be positive"),
        (dict(length=100.0, speed=1.0, profile="trapezoid", accel=1e300), "cannot be represented in floating point"),
    ],
)
def test_speed_profile_refuses(kwargs, match):
    with pytest.raises(ValueError, match=match):
        SpeedProfile(**kwargs)


def test_timing():
    timing = Timing(40.0, "trapezoid", dt=0.02, t0=-1.0)
    assert (timing.speed, timing.accel, timing.dt, timing.t0) == (40.0, 80.0, 0.02, -1.0)
    assert Timing(40.0, accel=10).accel == 10.0
    for kwargs, match in (
        (dict(speed=None), r"speed must be a finite number \(mm/s\), got None"),
        (dict(speed=1.0, dt="abc"), r"dt must be a finite number \(s\), got 'abc'"),
        (dict(speed=1.0, t0=math.nan), r"t0 must be a finite number \(s\)"),
        (dict(speed=1.0, t0=None), "t0 must be a finite number"),
        (dict(speed=1.0, accel=-2.0), "accel must be positive"),
    ):
        with pytest.raises(ValueError, match=match):
            Timing(**kwargs)


# ----------------------------------------------------------------------------------- sample times


def test_sample_times_include_the_breaks_and_keep_the_spacing(rng):
    for _ in range(20):
        b = np.cumsum(np.concatenate([[rng.uniform(-5, 5)], rng.uniform(0.01, 3.0, rng.integers(1, 6))]))
        dt = rng.uniform(0.005, 0.5)
        t = sample_times(b, dt)
        assert np.all(np.isin(b, t)) and np.all(np.diff(t) <= dt * (1 + 1e-12)) and np.all(np.diff(t) > 0)
        # as a plain loop over the segments would make them
        loop = np.concatenate(
            [
                np.linspace(a, c, max(1, math.ceil((c - a) / dt - trajectory.DT_SLACK)) + 1)[:-1]
                for a, c in zip(b[:-1], b[1:])
            ]
            + [b[-1:]]
        )
        np.testing.assert_allclose(t, loop, rtol=0, atol=1e-12)


def test_sample_times_whole_steps_get_no_extra_interval():
    assert len(sample_times([0.0, 1.0000000000000002], 0.1)) == 11  # 10 intervals, not 11 (DT_SLACK)
    assert len(sample_times([0.0, 1.0 + 1e-6], 0.1)) == 12  # a real remainder gets one more


def test_work_is_bounded_before_memory_is_touched(arm, q_keys):
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"would need 2e\+13 samples \(duration 20 s / dt 1e-12 s\)"):
        sample_times([0.0, 20.0], 1e-12)
    with pytest.raises(ValueError, match="samples per trajectory"):
        straight_line(arm, TABLE2, 50.0, dt=1e-12)
    with pytest.raises(ValueError, match="at speed 50 mm/s"):
        straight_line(arm, TABLE2, 50.0, dt=1e-9)
    with pytest.raises(ValueError, match=r"would need 4e\+52 samples \(duration 4e\+50 s"):
        free_motion(arm, q_keys, 1e50)
    assert time.perf_counter() - start < 2.0


# ----------------------------------------------------------------------------------- straight lines


@pytest.mark.parametrize("profile", ["constant", "trapezoid"])
def test_straight_line_on_segments_and_on_time(arm, profile):
    speed = 40.0
    traj = straight_line(arm, TABLE2, speed, profile=profile, dt=0.02)
    lengths = lengths_of(TABLE2)
    if profile == "constant":
        np.testing.assert_allclose(np.diff(traj.keyframe_times), lengths / speed, rtol=1e-14)
    else:  # each segment length / v + v / a, a = v / 0.5 s
        np.testing.assert_allclose(np.diff(traj.keyframe_times), lengths / speed + 0.5, rtol=1e-14)
    for k, tk in enumerate(traj.keyframe_times):
        i = traj.at(tk)
        assert traj.t[i] == tk
        assert np.linalg.norm(traj.p[i] - TABLE2[k, :3]) < 1e-9
    seg = np.clip(np.searchsorted(traj.keyframe_times, traj.t, side="right") - 1, 0, len(lengths) - 1)
    a, b = TABLE2[seg, :3], TABLE2[seg + 1, :3]
    u = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
    off = (traj.p - a) - np.sum((traj.p - a) * u, axis=1, keepdims=True) * u
    assert np.linalg.norm(off, axis=1).max() <= 1e-9
    v = np.linalg.norm(traj.pd, axis=1)
    assert v.max() == pytest.approx(speed, rel=1e-12)
    np.testing.assert_allclose(
        traj.pd / np.maximum(v, 1e-300)[:, None], np.where(v[:, None] > 0, u, traj.pd), atol=1e-12
    )
    if profile == "trapezoid":
        np.testing.assert_allclose(v[[traj.at(tk) for tk in traj.keyframe_times]], 0.0, atol=1e-9)
        assert traj.continuity == 1
    else:
        np.testing.assert_allclose(v, speed, rtol=1e-12)
        assert traj.continuity == 0
    assert arm.within_limits(traj.q).all()
    assert np.abs(np.diff(traj.q, axis=0)).max() < 0.1  # one branch, no jumps


def test_straight_line_corners_of_the_profile_are_samples(arm):
    traj = straight_line(arm, TABLE2[:2], 40.0, profile="trapezoid", accel=30.0, dt=0.3)
    ramp = 40.0 / 30.0
    for corner in (ramp, traj.duration - ramp):
        assert np.min(np.abs(traj.t - corner)) < 1e-12
    assert traj.motion.breaks.tolist() == pytest.approx([0.0, ramp, traj.duration - ramp, traj.duration])


def test_straight_line_joint_rates_are_exact(arm):
    """qd and qdd at the samples against the closed-form IK differentiated by sympy."""
    A, B, speed = TABLE2[0], TABLE2[1], 50.0
    T = np.linalg.norm(B[:3] - A[:3]) / speed
    traj = straight_line(arm, TABLE2[:2], speed, dt=0.1)
    t, thetas = reference_ik(A, B, T)
    for nu, field, tol in ((0, "q", 1e-12), (1, "qd", 1e-10), (2, "qdd", 1e-8)):
        exact = np.column_stack(
            [sp.lambdify(t, sp.diff(e, t, nu), "numpy")(traj.t) * np.ones_like(traj.t) for e in thetas]
        )
        np.testing.assert_allclose(getattr(traj, field)[:, :4], exact, rtol=0, atol=tol)
    # and they agree with finite differences of the samples to the order of dt^2
    fine = straight_line(arm, TABLE2[:2], speed, dt=0.001)
    np.testing.assert_allclose(np.gradient(fine.q, fine.t, axis=0)[1:-1], fine.qd[1:-1], atol=1e-5)


@pytest.mark.parametrize("nu", [1, 2, 3])
def test_joint_space_integrals_against_an_independent_reference(arm, nu):
    # one straight segment at constant speed is smooth: every integral is finite, and not a polynomial
    A, B, speed = TABLE2[3], TABLE2[4], 50.0
    traj = straight_line(arm, np.vstack([A, B]), speed, dt=0.5)
    assert traj.continuity == math.inf
    T = np.linalg.norm(B[:3] - A[:3]) / speed
    assert traj.integral_of_squared(nu) == pytest.approx(reference_integral(A, B, T, nu), rel=1e-7)


def test_straight_line_task_space_is_exact(arm):
    lengths = lengths_of(TABLE2)
    line = straight_line(arm, TABLE2, 50.0)
    assert line.motion.task_spline is not None
    assert line.integral_of_squared(1, "task") == pytest.approx(50.0 * lengths.sum(), rel=1e-13)  # v^2 T
    assert line.integral_of_squared(2, "task") == math.inf
    trap = straight_line(arm, TABLE2, 50.0, profile="trapezoid", accel=100.0)
    ta = 0.5
    per_leg = 2 * 100.0**2 * ta**3 / 3 + 50.0**2 * (lengths / 50.0 + ta - 2 * ta)  # ramps, then cruise
    assert trap.integral_of_squared(1, "task") == pytest.approx(per_leg.sum(), rel=1e-13)
    assert trap.integral_of_squared(2, "task") == pytest.approx(2 * 100.0**2 * ta * len(lengths), rel=1e-13)
    assert trap.path_length() == pytest.approx(lengths.sum(), rel=1e-15)


def test_straight_line_figures_do_not_depend_on_dt(arm):
    figures = []
    for dt in (0.05, 0.01, 0.002):
        line = straight_line(arm, TABLE2, 50.0, dt=dt)
        trap = straight_line(arm, TABLE2, 50.0, profile="trapezoid", dt=dt)
        figures.append(
            (
                line.integral_of_squared(1),
                trap.integral_of_squared(2),
                line.peak_joint_speed(),
                trap.peak_joint_speed(),
                line.path_length(),
                line.squared_jerk(),
                trap.squared_jerk(),
            )
        )
    np.testing.assert_allclose(np.array(figures[1:], dtype=float), np.array([figures[0]] * 2, dtype=float), rtol=1e-9)
    assert figures[0][-2:] == (math.inf, math.inf)


def test_peak_joint_speed_is_the_supremum(arm):
    traj = straight_line(arm, TABLE2, 50.0, profile="trapezoid", dt=0.002)
    fit = traj.motion.joint_fit()
    dense = np.linspace(traj.t[0], traj.t[-1], 200001)
    assert traj.peak_joint_speed() >= np.abs(fit(dense, 1)).max() * (1 - 1e-12)
    assert traj.peak_joint_speed() == pytest.approx(np.abs(traj.qd).max(), rel=1e-4)


def test_collinear_keyframes_at_constant_speed_do_not_turn(arm):
    A, B = TABLE2[0], TABLE2[1]
    three = np.vstack([A, 0.5 * (A + B), B])
    assert straight_line(arm, three, 50.0).continuity == math.inf  # same velocity either side
    assert straight_line(arm, three, 50.0, profile="trapezoid").continuity == 1
    back = np.vstack([A, B, A])  # a reversal at constant speed
    assert straight_line(arm, back, 50.0).continuity == 0


def test_straight_line_through_the_poses_exactly(arm):
    traj = straight_line(arm, TABLE2, 50.0, dt=0.07)
    poses = traj.motion.poses(traj.t)
    seg = np.clip(np.searchsorted(traj.keyframe_times, traj.t, side="right") - 1, 0, 3)
    frac = (traj.t - traj.keyframe_times[seg]) / np.diff(traj.keyframe_times)[seg]
    np.testing.assert_allclose(poses, TABLE2[seg] + frac[:, None] * (TABLE2[seg + 1] - TABLE2[seg]), atol=1e-9)
    rates = traj.motion.pose_rates(traj.t)
    np.testing.assert_allclose(rates[:, :3], traj.pd, rtol=0, atol=1e-12)


def test_straight_line_leaving_the_workspace_names_time_and_point():
    arm = Lynxmotion(L1=250.0, L2=400.0, L3=0.0)  # a hole of radius 150 mm round the shoulder
    poses = np.array([[250.0, 10.0, 100.0, 0, 0], [-250.0, 10.0, 100.0, 0, 0]])
    with pytest.raises(Unreachable, match=r"at t = \d+\.\d+ s cannot be reached"):
        straight_line(arm, poses, 50.0, limits=False)


def test_straight_line_with_a_timing_object(arm):
    timing = Timing(50.0, "trapezoid", accel=60.0, dt=0.1, t0=2.0)
    a = straight_line(arm, TABLE2, timing)
    b = straight_line(arm, TABLE2, 50.0, profile="trapezoid", accel=60.0, dt=0.1, t0=2.0)
    np.testing.assert_array_equal(a.q, b.q)
    assert a.t[0] == 2.0 and a.name == "straight line (trapezoid, 50 mm/s)"
    with pytest.raises(ValueError, match="give profile, accel, dt and t0 in it"):
        straight_line(arm, TABLE2, timing, dt=0.2)


def test_follow_path_checks_its_legs(arm):
    with pytest.raises(ValueError, match=r"geometries\[1\] must start where geometries\[0\] ends"):
        follow_path(arm, [Line(TABLE2[0], TABLE2[1]), Line(TABLE2[2], TABLE2[3])], 50.0)
    with pytest.raises(ValueError, match="non-empty sequence of path geometries"):
        follow_path(arm, [], 50.0)
    with pytest.raises(ValueError, match=r"geometries\[0\] must be a PathGeometry"):
        follow_path(arm, [TABLE2[0]], 50.0)
    with pytest.raises(ValueError, match="does not advance the clock from t0"):
        follow_path(arm, [Line(TABLE2[0], TABLE2[1])], Timing(50.0, t0=1e20))


def test_line():
    line = Line([0, 0, 0, 0, 0], [30, 40, 0, 1, 0])
    assert line.length == 50.0 and line.polynomial and line.joints.size == 0
    np.testing.assert_array_equal(
        line.pose(np.array([0.0, 50.0, 80.0])), [[0, 0, 0, 0, 0], [30, 40, 0, 1, 0], [30, 40, 0, 1, 0]]
    )
    d = line.derivatives(np.array([10.0]), np.array([0]))
    np.testing.assert_allclose(d[0, 0], [0.6, 0.8, 0, 0.02, 0])
    np.testing.assert_array_equal(d[0, 1:], 0.0)
    assert repr(line) == "Line([0.0, 0.0, 0.0, 0.0, 0.0] -> [30.0, 40.0, 0.0, 1.0, 0.0], 50 mm)"
    with pytest.raises(ValueError, match="same position"):
        Line([1, 2, 3, 0, 0], [1, 2, 3, 1, 0])
    with pytest.raises(ValueError, match="piece must be 0"):
        line.derivatives(np.array([1.0]), np.array([1]))
    with pytest.raises(ValueError, match="too far apart for floating point"):
        Line([-1e308, 0, 0, 0, 0], [1e308, 0, 0, 0, 0])


# ----------------------------------------------------------------------------------- the container


def test_trajectory_equality_is_identity(arm, q_keys):
    traj = free_motion(arm, q_keys)
    other = copy.copy(traj)
    assert traj == traj and not (traj == other) and traj != other  # no elementwise comparison, no error
    assert traj in [traj] and other not in [traj]


def test_at_is_the_nearest_sample(arm, q_keys, rng):
    traj = free_motion(arm, q_keys, dt=0.37)
    for time_ in np.concatenate([rng.uniform(-1, 9, 300), traj.t, 0.5 * (traj.t[1:] + traj.t[:-1])]):
        i = traj.at(time_)
        assert abs(traj.t[i] - time_) == np.min(np.abs(traj.t - time_))
    assert traj.at(-1e9) == 0 and traj.at(1e9) == len(traj.t) - 1
    with pytest.raises(ValueError, match=r"time must be a finite number \(s\), got nan"):
        traj.at(math.nan)


def test_summary_is_typed(arm, q_keys):
    s = free_motion(arm, q_keys, kind="quintic").summary()
    assert isinstance(s, TrajectorySummary)
    assert s.duration == 8.0 and s.continuity == 2 and s.why_infinite == ""
    assert s.path_length > lengths_of(TABLE2).sum()
    assert s.squared_jerk == pytest.approx(720 * float(np.sum(np.diff(q_keys, axis=0) ** 2)) / 2**5, rel=1e-12)
    cubic = free_motion(arm, q_keys).summary()
    assert cubic.squared_jerk == math.inf and cubic.why_infinite.startswith("the acceleration jumps (continuity C^1)")
    line = straight_line(arm, TABLE2, 50.0).summary()
    assert line.why_infinite.startswith("the velocity jumps (continuity C^0), so the acceleration contains impulses")


def test_comparison_table_prints_infinity_and_why(arm, q_keys):
    table = comparison_table(
        {
            "cubic": free_motion(arm, q_keys),
            "quintic": free_motion(arm, q_keys, kind="quintic"),
            "line": straight_line(arm, TABLE2, 50.0),
            "trapezoid": straight_line(arm, TABLE2, 50.0, profile="trapezoid"),
        }
    ).splitlines()
    assert table[0].split()[:3] == ["plan", "duration", "[s]"]
    assert table[1].split()[-2:] == ["∞*", "C^1"] and table[3].split()[-2:] == ["∞**", "C^0"]
    assert table[2].split()[-2:] == ["90.42", "C^2"]
    assert table[4].split()[-2:] == ["∞*", "C^1"]  # the same reason, the same mark
    assert table[5].startswith("* the acceleration jumps") and table[6].startswith("** the velocity jumps")
    with pytest.raises(ValueError, match="non-empty mapping"):
        comparison_table({})
    with pytest.raises(ValueError, match=r"trajectories\['x'\] must be a Trajectory"):
        comparison_table({"x": 1.0})


def test_trajectory_from_samples_only(arm, q_keys):
    full = free_motion(arm, q_keys, dt=0.1)
    bare = Trajectory(full.t, full.q, full.qd, full.qdd, full.p, full.keyframe_times)
    assert bare.path_length() == pytest.approx(np.sum(np.linalg.norm(np.diff(full.p, axis=0), axis=1)))
    assert bare.peak_joint_speed() == np.abs(full.qd).max()
    with pytest.raises(ValueError, match="built from samples only"):
        bare.squared_jerk()
    with pytest.raises(ValueError, match="no continuity class"):
        bare.summary()
    assert (
        Trajectory(full.t, full.q, full.qd, full.qdd, full.p, full.keyframe_times, motion=full.motion).continuity == 1
    )


@pytest.mark.parametrize(
    "change, match",
    [
        (dict(t=[]), "at least one time"),
        (dict(t=np.zeros(81)), "strictly increasing"),
        (dict(q=np.zeros((3, 5))), "q must have one row per time"),
        (dict(p=np.zeros((81, 5))), "3 entries"),
        (dict(pd=np.zeros((3, 3))), "pd must have one row per time"),
        (dict(name=3), "name must be a string"),
        (dict(keyframe_times=[2.0, 1.0]), "non-decreasing"),
        (dict(spline=1.0), "spline must be a kin.ppoly"),
        (dict(clearance=1.0), "clearance must be a kin.obstacles.ClearanceReport"),
        (dict(motion=1.0), "motion must be a kin.trajectory.Motion"),
        (dict(continuity=0.5), "integer >= -1"),
        (dict(continuity=-2), "integer >= -1"),
        (dict(continuity=True), "continuity must be a finite number"),
    ],
)
def test_trajectory_checks_its_fields(arm, q_keys, change, match):
    full = free_motion(arm, q_keys, dt=0.1)
    fields = dict(t=full.t, q=full.q, qd=full.qd, qdd=full.qdd, p=full.p, keyframe_times=full.keyframe_times)
    with pytest.raises(ValueError, match=match):
        Trajectory(**(fields | change))


def test_integral_options(arm, q_keys):
    traj = free_motion(arm, q_keys)
    with pytest.raises(ValueError, match="space must be one of 'joint', 'task'"):
        traj.integral_of_squared(2, "cartesian")
    with pytest.raises(ValueError, match="nu must be an integer"):
        traj.integral_of_squared(2.0)
    assert traj.integral_of_squared(0) == pytest.approx(traj.spline.integral_of_squared(0), rel=0)
    assert traj.integral_of_squared(1) == pytest.approx(traj.spline.integral_of_squared(1), rel=0)


def test_csv_export(arm, tmp_path):
    traj = straight_line(arm, TABLE2[:2], 50.0)
    path = tmp_path / "traj.csv"
    traj.to_csv(path)
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert open(path).readline().startswith("t_s,theta1_rad")
    np.testing.assert_allclose(data, np.column_stack([traj.t, traj.q, traj.p]), rtol=1e-9, atol=1e-9)
    with pytest.raises(ValueError, match="path must be a file name or path"):
        traj.to_csv(None)


# ----------------------------------------------------------------------------------- options and extremes


@pytest.mark.parametrize(
    "call, exc, match",
    [
        (
            lambda a: straight_line(a, np.vstack([TABLE2[:2], TABLE2[1:2]]), 50.0),
            ValueError,
            "K1 and K2 are at the same",
        ),
        (lambda a: straight_line(a, TABLE2, 0.0), ValueError, "speed must be positive"),
        (lambda a: straight_line(a, TABLE2, -5.0), ValueError, "speed must be positive"),
        (lambda a: straight_line(a, TABLE2, None), ValueError, r"speed must be a finite number \(mm/s\), got None"),
        (lambda a: straight_line(a, TABLE2, 5.0, profile="trapezoid", accel=0.0), ValueError, "accel must be positive"),
        (lambda a: straight_line(a, TABLE2, 5.0, dt="abc"), ValueError, "dt must be a finite number"),
        (lambda a: straight_line(a, TABLE2[:1], 5.0), ValueError, "at least 2 pose"),
        (lambda a: straight_line(a, TABLE2, 5.0, q0=[0, 1, 2]), ValueError, "q0 must have 5 entries"),
        (lambda a: straight_line(a, TABLE2, 5.0, q0=np.zeros((2, 5))), ValueError, "q0 must have 1 dimension"),
        (lambda a: straight_line(a, TABLE2, 5.0, limits="yes"), ValueError, "limits must be True or False"),
        (
            lambda a: straight_line(a, np.vstack([TABLE2[:1], [1e150, 0, 0, 0, 0]]), 5.0),
            Unreachable,
            r"keyframe K1 cannot be reached: the point \(1e\+150, 0, 0\) mm is beyond the arm's reach of 700 mm",
        ),
        (lambda a: straight_line(a, TABLE2[:2], 1e300), ValueError, "too fast for floating point: speed 1e\\+300"),
        (lambda a: straight_line(a, TABLE2[:2], 1e-300), ValueError, "at speed 1e-300 mm/s"),
        (lambda a: straight_line(1.0, TABLE2, 5.0), ValueError, "arm must be a kin.lynx.Lynxmotion"),
        (lambda a: free_motion(a, np.zeros((3, 5)), [1.0, 0.0]), ValueError, "segment 1 has duration 0"),
        (lambda a: free_motion(a, np.zeros((3, 5)), [1.0, -2.0]), ValueError, "must be positive"),
        (lambda a: free_motion(a, np.zeros((3, 5)), [1.0, 2.0, 3.0]), ValueError, "shape \\(2,\\)"),
        (lambda a: free_motion(a, np.zeros((3, 5)), kind="linear"), ValueError, "kind must be one of"),
        (lambda a: free_motion(a, np.zeros((3, 5)), t0=math.nan), ValueError, r"t0 must be a finite number \(s\)"),
        (lambda a: free_motion(a, np.zeros((3, 5)), t0=None), ValueError, "t0 must be a finite number"),
        (lambda a: free_motion(a, np.zeros((3, 5)), times=[]), ValueError, "times must hold at least one time"),
        (lambda a: free_motion(a, np.zeros((3, 5)), times=[1.0, 0.5]), ValueError, "strictly increasing"),
        (lambda a: free_motion(a, np.zeros((3, 5)), times=[5.0]), ValueError, r"times must lie within the trajectory"),
        (lambda a: free_motion(a, np.zeros((3, 5)), 1e-300), ValueError, "durations down to 1e-300 s are too short"),
        (lambda a: free_motion(a, np.zeros((1, 5))), ValueError, "at least 2 pose"),
        (lambda a: free_motion(a, np.full((2, 5), 1e7)), ValueError, "angles below 1e\\+06 rad"),
        (lambda a: free_motion(a, np.zeros((3, 5)), dt=0.0), ValueError, "dt must be positive"),
        (lambda a: keyframe_joints(a, np.vstack([TABLE2, [900, 0, 100, 0, 0]])), Unreachable, "keyframe K5"),
        (lambda a: keyframe_joints(a, TABLE2, elbow=np.zeros(3)), ValueError, "elbow must be one of 'up', 'down'"),
        (lambda a: keyframe_joints(a, np.zeros((0, 5))), ValueError, "at least 1 pose"),
        (lambda a: straight_line(a, np.vstack([TABLE2[:1], [np.nan, 0, 0, 0, 0]]), 5.0), ValueError, "finite"),
        (lambda a: joint_path(a, TABLE2, [0.0, 1.0]), ValueError, "one time per pose: 2 times for 5 poses"),
        (lambda a: joint_path(a, TABLE2, np.arange(5.0), name=3), ValueError, "name must be a string"),
        (
            lambda a: joint_path(a, np.array([[0.0, 0.0, -600.0, 0, 0]]), [0.0], name="dip"),
            Unreachable,
            r"dip: the point \(0.0, 0.0, -600.0\) mm at t = 0.000 s cannot be reached",
        ),
    ],
)
def test_bad_input(arm, call, exc, match):
    with pytest.raises(exc, match=match):
        call(arm)


def test_joint_path_outside_the_ranges(arm):
    q = keyframe_joints(arm, TABLE2[:1], limits=False, elbow="down")[0]  # theta2 < 0: out of range
    with pytest.raises(Unreachable, match="is only reachable outside the joint ranges"):
        joint_path(arm, TABLE2[:1], [0.0], q0=q)
    np.testing.assert_allclose(joint_path(arm, TABLE2[:1], [0.0], q0=q, limits=False)[0], q, atol=1e-12)


def test_far_points_are_refused_without_the_ik(arm, recwarn):
    poses = np.vstack([TABLE2[:2], [[1e300, 0.0, 0.0, 0.0, 0.0]]])
    with pytest.raises(Unreachable, match=r"path: the point \(1e\+300, 0.0, 0.0\) mm at t = 2.000 s cannot be"):
        joint_path(arm, poses, [0.0, 1.0, 2.0])
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_extreme_durations(arm, q_keys):
    tiny = free_motion(arm, q_keys[:2], 1e-50, kind="quintic")
    np.testing.assert_allclose(tiny.q[[0, -1]], q_keys[:2], atol=1e-12)
    assert tiny.squared_jerk() == pytest.approx(
        720 * float(np.sum(np.diff(q_keys[:2], axis=0) ** 2)) / 1e-250, rel=1e-12
    )
    huge = free_motion(arm, q_keys[:2], 1e50, times=[0.0, 5e49, 1e50])
    np.testing.assert_allclose(huge.q[1], q_keys[:2].mean(axis=0), atol=1e-12)
    assert huge.squared_jerk() == pytest.approx(
        720 * float(np.sum(np.diff(q_keys[:2], axis=0) ** 2)) / 1e250, rel=1e-12
    )


def test_limits_at_their_edges(arm, q_keys):
    step = 0.5e-3 * (TABLE2[1] - TABLE2[0]) / np.linalg.norm(TABLE2[1, :3] - TABLE2[0, :3])  # 0.5 um apart
    short = straight_line(arm, np.vstack([TABLE2[0], TABLE2[0] + 1000 * step]), 5.0, dt=0.01)  # a 0.5 mm segment
    assert short.path_length() == pytest.approx(0.5, rel=1e-12)
    with pytest.raises(ValueError, match="same position"):
        straight_line(arm, np.vstack([TABLE2[0], TABLE2[0] + 1e-7 * step]), 5.0)
    assert len(sample_times([0.0, 1.0], 1 / 9e5)) == 900001
    with pytest.raises(ValueError, match="would need 1.5e\\+06 samples"):
        sample_times([0.0, 1.0], 1 / 1.5e6)
    joint_path(arm, TABLE2[:1], [0.0], q0=q_keys[0] + [0, 0, 0, 0, 1e6 - 1])  # theta5 is free
    with pytest.raises(ValueError, match="q0 must hold angles below 1e\\+06 rad"):
        joint_path(arm, TABLE2[:1], [0.0], q0=q_keys[0] + [0, 0, 0, 0, 1e6 + 0.5])


def test_a_single_sample(arm, q_keys):
    traj = free_motion(arm, q_keys, times=[2.0])
    assert traj.at(-5.0) == traj.at(100.0) == 0 and traj.duration == 0.0
    np.testing.assert_allclose(traj.q[0], q_keys[1], atol=1e-12)


def test_free_motion_joint_fit_is_the_spline(arm, q_keys):
    traj = free_motion(arm, q_keys, kind="quintic")
    fit = traj.motion.joint_fit()
    t = np.linspace(0, 8, 801)
    np.testing.assert_allclose(fit(t, 1), traj.spline(t, 1), atol=1e-12)


def test_one_sample_per_leg_is_enough(arm):
    # with dt larger than every leg only the breaks are samples; the fit still follows the samples' branch
    coarse = straight_line(arm, TABLE2, 50.0, profile="trapezoid", dt=100.0)
    fine = straight_line(arm, TABLE2, 50.0, profile="trapezoid", dt=0.01)
    assert len(coarse.t) == len(coarse.motion.breaks)
    common = [fine.at(tb) for tb in coarse.t]
    np.testing.assert_allclose(coarse.q, fine.q[common], atol=1e-12)
    np.testing.assert_allclose(coarse.qd, fine.qd[common], atol=1e-9)
    assert coarse.integral_of_squared(2) == pytest.approx(fine.integral_of_squared(2), rel=1e-9)


def test_why_infinite_in_full():
    def why(c):
        return TrajectorySummary("x", 1.0, 1.0, 1.0, math.inf, c).why_infinite

    assert why(1) == (
        "the acceleration jumps (continuity C^1), so the jerk contains impulses: "
        "the integral of the squared jerk is infinite"
    )
    assert why(0) == (
        "the velocity jumps (continuity C^0), so the acceleration contains impulses (and the jerk is a "
        "derivative of those): the integral of the squared jerk is infinite"
    )
    assert why(-1) == (
        "the position jumps (continuity C^-1), so the velocity contains impulses (and the jerk is a "
        "derivative of those): the integral of the squared jerk is infinite"
    )
    assert TrajectorySummary("x", 1.0, 1.0, 1.0, 2.5, 2).why_infinite == ""


def test_defaults(arm, q_keys):
    free = free_motion(arm, q_keys)  # 2 s per segment, cubic, dt = 0.01 s, from t = 0
    assert len(free.t) == 801 and free.t[0] == 0.0 and free.duration == 8.0 and free.continuity == 1
    assert free.name == "free motion (cubic)"
    line = straight_line(arm, TABLE2, 50.0)  # constant speed, dt = 0.05 s, from t = 0
    steps = np.ceil(lengths_of(TABLE2) / 50.0 / 0.05)
    assert len(line.t) == steps.sum() + 1 and line.t[0] == 0.0 and line.continuity == 0
    assert line.name == "straight line (constant, 50 mm/s)"
    timing = Timing(50.0)
    assert (timing.profile, timing.dt, timing.t0, timing.accel) == ("constant", 0.05, 0.0, 100.0)
    assert speed_profile(100.0, 50.0).duration == 2.0
    path = follow_path(arm, [Line(TABLE2[0], TABLE2[1])], 50.0)
    assert path.name == "path" and path.integral_of_squared(2) == path.integral_of_squared(2, "joint")
    assert path.integral_of_squared(2) != path.integral_of_squared(2, "task")
    bare = Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times)
    assert (bare.name, bare.pd, bare.spline, bare.clearance, bare.continuity, bare.motion) == (
        "",
        None,
        None,
        None,
        None,
        None,
    )
    with pytest.raises(
        Unreachable, match=r"^path: the point \(650.0, 0.0, 100.0\) mm at t = 0.000 s cannot be reached$"
    ):
        joint_path(arm, [[650.0, 0, 100, 0, 0]], [0.0])
    with pytest.raises(
        Unreachable,
        match=r"^path: the point \(500.0, 250.0, 100.0\) mm at t = 0.000 s is only "
        r"reachable outside the joint ranges$",
    ):
        joint_path(arm, TABLE2[:1], [0.0], q0=keyframe_joints(arm, TABLE2[:1], limits=False, elbow="down")[0])


ARM = Lynxmotion(L3=0.0)


def test_comparison_table_header_and_smooth_row():
    table = comparison_table({"line one": straight_line(ARM, TABLE2[:2], 50.0)}).splitlines()
    assert table[0] == (
        "plan                         duration [s]  path [mm]  peak joint speed [rad/s]   ∫ jerk² dt [rad²/s⁵] continuity"
    )
    assert table[1].endswith("0.004335        C^∞")  # one segment at constant speed: smooth
    assert len(table) == 2  # no infinite figure, no note


def test_comparison_table_marks_each_reason_once():
    cubic = free_motion(ARM, keyframe_joints(ARM, TABLE2))
    table = comparison_table({"cubic": cubic, "again": cubic, "line": straight_line(ARM, TABLE2, 50.0)})
    rows = table.splitlines()
    assert rows[1].endswith("∞*        C^1") and rows[2].endswith("∞*        C^1")
    assert rows[3].endswith("∞**        C^0")
    assert rows[4].startswith("* the acceleration jumps (continuity C^1)")
    assert rows[5].startswith("** the velocity jumps (continuity C^0)")
    assert len(rows) == 6


def test_line_length_is_the_distance_in_position_only():
    line = Line([0, 0, 0, 0, 0], [30, 40, 0, 1, 2])  # the wrist angles do not count
    assert line.length == 50.0
    assert line.direction.tolist() == [0.6, 0.8, 0.0, 0.02, 0.04]


def test_line_pose_is_clamped_to_its_ends_exactly():
    a, b = [7.1, 270.3, -213.5, 269.2, -112.9], [-46.0, 196.6, -54.5, 29.8, -283.5]
    line = Line(a, b)  # start + length * direction misses b's psi by 1e-14 in floating point
    assert line.pose(np.array([line.length])).tolist() == [b]
    assert line.pose(np.array([line.length + 5.0, -5.0])).tolist() == [b, a]


def test_line_of_exactly_the_minimum_length_is_refused():
    with pytest.raises(ValueError, match=r"at the same position \(1e-09 mm apart\)"):
        Line([0, 0, 0, 0, 0], [trajectory.MIN_LENGTH, 0, 0, 0, 0])


def test_line_derivatives_take_a_scalar_and_refuse_a_matrix():
    line = Line([0, 0, 0, 0, 0], [3, 4, 0, 0, 0])
    d = line.derivatives(2.0, 0)
    assert d.shape == (1, 4, 5) and d[0, 0].tolist() == [0.6, 0.8, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"^s must have 0 or 1 dimension\(s\), got shape \(1, 1\)"):
        line.derivatives(np.array([[2.0]]), 0)


Q3 = keyframe_joints(ARM, TABLE2[:3])


def test_free_motion_takes_angles_of_exactly_the_largest_size():
    q = np.zeros((2, 5))
    q[:, 0] = trajectory.MAX_JOINT_ANGLE
    q[1, 4] = 0.5
    traj = free_motion(ARM, q, 2.0)
    assert traj.q[0, 0] == trajectory.MAX_JOINT_ANGLE and traj.q[-1, 4] == 0.5


def test_quintic_spline_is_of_degree_five():
    traj = free_motion(ARM, Q3, 2.0, kind="quintic")
    assert traj.spline.coefficients.shape == (2, 6, 5)


def _one_joint_move(delta=1.0, joint=0):
    q0 = keyframe_joints(ARM, TABLE2[:1])[0]
    q1 = q0.copy()
    q1[joint] += delta
    return free_motion(ARM, [q0, q1], 2.0)


def test_free_motion_figures_are_exact():
    """A cubic over T = 2 s by 1 rad: peak speed 1.5/T, integral of the squared jerk (12/T^3)^2 T."""
    traj = _one_joint_move()
    assert traj.peak_joint_speed() == 0.75  # not the peak acceleration 6/T^2 = 1.5
    assert traj.squared_jerk() == 4.5  # exact from the polynomial (a Chebyshev fit misses by 1e-14)


def test_free_motion_task_integral_is_of_the_position_only():
    """Turning theta2 alone moves the tip on a circle of radius R: |p'|^2 = R^2 theta2'^2 (psi turns too)."""
    delta = 0.5
    traj = _one_joint_move(delta, joint=1)
    chord = np.linalg.norm(traj.p[-1] - traj.p[0])
    radius = chord / (2 * math.sin(delta / 2))
    # integral of theta2'^2 for the cubic: 36 delta^2 / T^2 * T * integral_0^1 (s - s^2)^2 ds = 1.2 delta^2 / T
    expected = radius**2 * 1.2 * delta**2 / 2.0
    assert traj.integral_of_squared(1, "task") == pytest.approx(expected, rel=1e-10)


def _samples(t, q=None, p=None):
    n = len(t)
    q = np.zeros((n, 5)) if q is None else q
    p = np.zeros((n, 3)) if p is None else p
    return Trajectory(t=t, q=q, qd=np.zeros((n, 5)), qdd=np.zeros((n, 5)), p=p, keyframe_times=[t[0], t[-1]])


@pytest.mark.parametrize("time, index", [(-1.0, 0), (0.0, 0), (0.4, 0), (0.6, 1), (1.0, 1), (5.0, 1)])
def test_at_with_two_samples(time, index):
    assert _samples([0.0, 1.0]).at(time) == index


def test_at_a_tie_takes_the_earlier_sample():
    traj = _samples([0.0, 1.0, 2.0])
    assert [traj.at(x) for x in (0.5, 1.5, 1.6)] == [0, 1, 2]


def test_to_csv_writes_ten_significant_digits(tmp_path):
    q = np.array([[1.5e-12, 0.1, 0.2, 0.3, 0.4], [1 / 3, 0, 0, 0, 0]])
    p = np.array([[100.0, 200.0, 300.0], [1e20, 0, 0]])
    path = str(tmp_path / "t.csv")  # a plain string
    _samples([0.0, 0.5], q, p).to_csv(path)
    lines = open(path).read().splitlines()
    assert lines[0] == "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,theta5_rad,x_mm,y_mm,z_mm"
    assert lines[1:] == ["0,1.5e-12,0.1,0.2,0.3,0.4,100,200,300", "0.5,0.3333333333,0,0,0,0,1e+20,0,0"]


def test_summary_holds_a_float_jerk_and_an_integer_continuity():
    s = TrajectorySummary("still", 1.0, 0.0, 0.0, 0, 2.0)  # a zero squared jerk is allowed
    assert type(s.squared_jerk) is float and s.squared_jerk == 0.0
    assert type(s.continuity) is int and s.continuity == 2
    assert s.why_infinite == ""


class _JumpingMotion:
    """A motion whose position jumps at t = 1 s (continuity -1), as a user's own Motion may."""

    breaks = np.array([0.0, 1.0, 2.0])
    continuity = -1
    joint_spline = PiecewisePolynomial(np.zeros((2, 1, 5)), [1.0, 1.0])
    task_spline = None
    length = None

    def joint_fit(self):
        raise AssertionError("not needed")

    def task_fit(self):
        raise AssertionError("not needed")


def test_a_jumping_position_has_an_infinite_squared_velocity():
    traj = _samples([0.0, 1.0, 2.0])
    traj.motion = _JumpingMotion()
    assert traj.integral_of_squared(1) == math.inf
    assert traj.integral_of_squared(0) == 0.0


OUT_OF_RANGE = [-400.0, 0.0, -250.0, 0.0, 0.0]  # reachable, but only with theta2 outside [0, 180] deg


def test_straight_line_keeps_the_joint_ranges_by_default():
    with pytest.raises(Unreachable, match=r"keyframe K1 cannot be reached: .*no solution lies within the joint ranges"):
        straight_line(ARM, [[-400.0, 0.0, -150.0, 0.0, 0.0], OUT_OF_RANGE], 50.0)


def test_straight_line_without_ranges_takes_keyframes_outside_them():
    traj = straight_line(ARM, [[-400.0, 0.0, -150.0, 0.0, 0.0], OUT_OF_RANGE], 50.0, limits=False)
    np.testing.assert_allclose(traj.p[-1], OUT_OF_RANGE[:3], atol=1e-9)


def test_straight_line_starts_on_the_branch_of_q0():
    down = keyframe_joints(ARM, TABLE2[:1], elbow="down", limits=False)[0]
    traj = straight_line(ARM, TABLE2[:2], 50.0, q0=down, limits=False)
    np.testing.assert_allclose(traj.q[0], down, atol=1e-9)
    up = straight_line(ARM, TABLE2[:2], 50.0, limits=False)
    assert np.abs(up.q[0] - down).max() > 0.1  # the default branch is another
    # the exact motion behind the samples (its figures' source) stays on that branch between the samples
    np.testing.assert_allclose(traj.motion.joint_fit()(traj.t), traj.q, atol=1e-9)


def test_straight_line_of_huge_keyframes_is_refused_without_a_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(Unreachable, match=r"^keyframe K0 cannot be reached: the point \(1e\+308, 0, 0\) mm"):
            straight_line(ARM, [[1e308, 0, 0, 0, 0], [-1e308, 0, 0, 0, 0]], 50.0)


class _UnflaggedLine(Line):
    """A straight segment that does not declare itself polynomial: its task figures come from a fit."""

    polynomial = False


def test_task_integral_of_a_fitted_path_is_of_the_position_only():
    """At constant speed v along a line of length L: integral of |p'|^2 = v^2 L / v, the wrist turning or not."""
    a, b = TABLE2[0].copy(), TABLE2[1].copy()
    b[3] = 0.5  # psi turns by 0.5 rad along the way
    line = _UnflaggedLine(a, b)
    traj = follow_path(ARM, [line], Timing(50.0))
    assert traj.motion.task_spline is None  # the fit is used
    assert traj.integral_of_squared(1, "task") == pytest.approx(50.0 * line.length, rel=1e-9)


def test_timing_holds_floats():
    timing = Timing(50, dt=1, t0=2)
    assert [type(x) for x in (timing.speed, timing.dt, timing.t0)] == [float, float, float]
    assert (timing.speed, timing.dt, timing.t0) == (50.0, 1.0, 2.0)


def test_time_at_takes_a_number_and_the_ends_within_their_slack():
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)  # corners at 0.5 s (12.5 mm) and 2 s (87.5 mm)
    assert law.time_at(12.5).tolist() == [0.5]
    assert law.time_at([-trajectory.MIN_LENGTH]).tolist() == [0.0]  # just before the start: the start
    big = SpeedProfile(1e6, 50.0)
    assert big.time_at([1e6 + 5e-7]).tolist() == [big.duration]  # within BREAK_RTOL of the length


def test_time_at_slow_speeds_and_accelerations_below_one():
    """Speeds and accelerations below 1 (mm/s, mm/s^2) are as good as any: tau = s / v, and sqrt(2 s / a)."""
    assert SpeedProfile(10.0, 0.5).time_at([5.0]).tolist() == [10.0]
    slow = SpeedProfile(10.0, 1.0, "trapezoid", accel=0.5)  # 2 s ramps to 1 mm/s, 1 mm each
    np.testing.assert_allclose(slow.time_at([0.25, 1.0, 5.5]), [1.0, 2.0, 6.5], rtol=1e-15)
    slower = SpeedProfile(10.0, 0.5, "trapezoid", accel=0.25)  # ramps of 2 s (0.5 mm), 18 s of cruise
    np.testing.assert_allclose(slower.time_at([9.875]), [21.0], rtol=1e-15)  # 1 s into the last ramp


def test_speed_profile_fields_hold_the_resolved_values():
    law = SpeedProfile(100, 10.0, "trapezoid")  # accel defaults to speed / DEFAULT_RAMP_TIME = 20 mm/s^2
    assert law.accel == 20.0 and type(law.length) is float and law.length == 100.0
    # a cruise of 0.25 s (shorter than a second): ramps of 0.5 s, so 0.5 + 0.25 + 0.5 s in all
    short = SpeedProfile(10.0 * 0.5 + 10.0 * 0.25, 10.0, "trapezoid", accel=20.0)
    assert short.duration == pytest.approx(1.25, rel=1e-15)
    assert float(short.law(np.array([1.25]))[0, 0]) == pytest.approx(7.5, rel=1e-15)


def test_keyframe_joints_take_the_elbow_asked_for():
    down = keyframe_joints(ARM, TABLE2, elbow="down", limits=False)
    for k, pose in enumerate(TABLE2):
        np.testing.assert_allclose(down[k], ARM.ik(pose, elbow="down", limits=False), rtol=0, atol=1e-12)
    assert not np.allclose(down, keyframe_joints(ARM, TABLE2, limits=False))


def test_shapes_are_refused_where_they_enter():
    import dataclasses

    line = straight_line(ARM, TABLE2, 50.0)
    with pytest.raises(ValueError, match=r"pd must have 3 entries along its last axis, got shape \(\d+, 2\)"):
        dataclasses.replace(line, pd=line.pd[:, :2])
    with pytest.raises(ValueError, match=r"pd must have 2 dimension\(s\), got shape \(1, \d+, 3\)"):
        dataclasses.replace(line, pd=line.pd[None])
    with pytest.raises(ValueError, match=r"q must have 2 dimension\(s\), got shape \(1, \d+, 5\)"):
        dataclasses.replace(line, q=line.q[None])
    with pytest.raises(ValueError, match=r"keyframes must have 2 dimension\(s\), got shape \(2, 2, 5\)"):
        straight_line(ARM, np.zeros((2, 2, 5)), 50.0)


def test_the_task_spline_of_a_line_starts_at_t0():
    # the exact spline of the positions is placed in time: started at t0 = 5 s it gives the samples' p and pd
    line = straight_line(ARM, TABLE2, Timing(50.0, "trapezoid", t0=5.0))
    spline = line.motion.task_spline
    assert spline.breaks[0] == 5.0
    np.testing.assert_allclose(spline(line.t), line.p, rtol=0, atol=1e-9)
    np.testing.assert_allclose(spline(line.t, 1), line.pd, rtol=0, atol=1e-9)


@pytest.mark.parametrize("offset, through", [(6e-10, True), (9e-10, False)])
def test_a_line_within_the_reach_tolerance_of_the_axis_goes_through_it(offset, through):
    # the chord's distance from the axis is compared with REACH_RTOL (1e-12) of d1 + L1 + L2 + L3 = 850 mm,
    # 8.5e-10 mm: a line 6e-10 mm off counts as through the axis, one 9e-10 mm off does not
    keys = [[-311, offset, 300, 0, 0], [300, offset, 300, 0, 0]]
    if through:
        assert len(straight_line(Lynxmotion(), keys, 50.0).t) == 246
    else:
        with pytest.raises(Unreachable, match=r"passes 9e-10 mm from the base axis, not through it"):
            straight_line(Lynxmotion(), keys, 50.0)


def test_keyframe_joints_bound_the_reach_by_the_position_alone():
    # the bound |x|, |y|, |z| <= d1 + L1 + L2 + L3 reads the position, never the angles, and is inclusive
    arm = Lynxmotion(L3=0.0)  # reach 700 mm
    q = keyframe_joints(arm, [[500.0, 250.0, 100.0, 800.0, 0.0], [0.0, 0.0, 700.0, math.pi / 2, 0.0]])
    np.testing.assert_allclose(q[1], [0.0, math.pi / 2, 0.0, 0.0, 0.0], atol=1e-12)
    assert q[0, 0] == pytest.approx(math.atan2(250.0, 500.0), abs=1e-12)
    with pytest.raises(Unreachable, match=r"the point \(2000, 0, 0\) mm is beyond the arm's reach of 850 mm"):
        keyframe_joints(Lynxmotion(), [[2000.0, 0.0, 0.0, 0.0, 0.0]])  # 100 + 300 + 300 + 150


def test_keyframe_joints_keep_to_the_joint_ranges_by_default():
    narrow = Lynxmotion(L3=0.0, limits=((-0.2, 0.3),) + ((-math.pi, math.pi),) * 4)  # theta1 of K0 is 0.46 rad
    with pytest.raises(Unreachable, match="keyframe K0 cannot be reached: pose .* no solution lies within"):
        keyframe_joints(narrow, [[500.0, 250.0, 100.0, 0.0, 0.0]])
    assert keyframe_joints(narrow, [[500.0, 250.0, 100.0, 0.0, 0.0]], limits=False).shape == (1, 5)


@pytest.mark.parametrize("breaks", [[0.0, 1.0, 1.0], [0.0, 2.0, 1.0]])
def test_sample_times_refuse_breaks_that_do_not_increase(breaks):
    with pytest.raises(ValueError, match=rf"breaks must hold at least 2 increasing times, got \[{breaks[0]}, "):
        sample_times(breaks, 0.1)


def test_sample_times_name_the_first_six_breaks():
    with pytest.raises(ValueError, match=r"got \[0\.0, 1\.0, 2\.0, 3\.0, 4\.0, 5\.0\]$"):
        sample_times([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 5.0], 0.1)


def test_a_reversal_along_x_alone_is_a_turn_of_the_velocity():
    # only x's velocity jumps (+50 to -50 mm/s); y, z and the wrist angles are constant: continuity 0
    keys = [[300.0, 0.0, 200.0, 0.0, 0.0], [400.0, 0.0, 200.0, 0.0, 0.0], [300.0, 0.0, 200.0, 0.0, 0.0]]
    assert straight_line(ARM, keys, 50.0).continuity == 0


def test_a_turn_of_the_wrist_alone_however_small_is_a_turn():
    # collinear keyframes at constant speed (the position's velocity is the same either side) while psi turns
    # by 1e-9 rad on the first leg and stops: the wrist angles' velocity jumps, against their own scale, not mm/s
    keys = [[300.0, 0.0, 200.0, 0.0, 0.0], [350.0, 0.0, 200.0, 1e-9, 0.0], [400.0, 0.0, 200.0, 1e-9, 0.0]]
    assert straight_line(ARM, keys, 50.0).continuity == 0


def test_the_task_spline_of_a_line_shorter_than_its_speed_in_a_second():
    # 10 mm at 50 mm/s: the speed, in mm/s, is longer than the line; the spline still gives the samples
    line = straight_line(ARM, [[300.0, 0.0, 200.0, 0.0, 0.0], [300.0, 10.0, 200.0, 0.0, 0.0]], 50.0, dt=0.01)
    np.testing.assert_allclose(line.motion.task_spline(line.t), line.p, rtol=0, atol=1e-9)


@pytest.mark.parametrize(
    "end, gap, joined",
    [
        # the join tolerance is JOIN_RTOL = 1e-9 of the largest |entry| of the pose, and at least of 1 mm
        (500.0, 0.5e-9 * 500, True),
        (500.0, 1.5e-9 * 500, False),
        (1.5, 1.2e-9, True),  # of 1.5 mm
        (0.5, 1.2e-9, False),  # of 1 mm, not of 2
    ],
)
def test_geometries_are_joined_to_a_billionth_of_their_size(end, gap, joined):
    first = Line([end, 0.0, 0.0, 0.0, 0.0], [end, end, 0.0, 0.0, 0.0])
    second = Line([end, end + gap, 0.0, 0.0, 0.0], [end, 2 * end, 0.0, 0.0, 0.0])
    try:  # the join is checked first; a joined path may then be out of reach, which is not the point here
        follow_path(ARM, [first, second], 50.0, limits=False)
    except ValueError as exc:
        refused = "geometries[1] must start where geometries[0] ends" in str(exc)
    else:
        refused = False
    assert refused is not joined


def test_follow_path_keeps_to_the_joint_ranges_by_default():
    arm = Lynxmotion(
        L3=0.0, limits=((0.0, 1.0), (0.0, math.pi), (0.0, 2 * math.pi), (0.0, 2 * math.pi), (-math.inf, math.inf))
    )
    line = Line([300.0, -100.0, 200.0, 0.0, 0.0], [300.0, -50.0, 200.0, 0.0, 0.0])  # theta1 < 0 (or > pi - 0.4)
    assert len(follow_path(arm, [line], 50.0, limits=False).t) > 1
    with pytest.raises(Unreachable):
        follow_path(arm, [line], 50.0)


def test_a_speed_profile_keeps_its_speed_as_a_float():
    law = SpeedProfile(100, np.int64(50))  # given as integers, kept as the floats the profile was computed from
    assert type(law.speed) is float and type(law.length) is float and law.speed == 50.0


def test_sample_times_allow_exactly_max_samples():
    # 999999 steps of 1 s and the end: 1e6 samples, the limit, allowed; one step more is refused
    assert len(sample_times([0.0, 999999.0], 1.0)) == trajectory.MAX_SAMPLES
    with pytest.raises(ValueError, match=r"this call would need 1e\+06 samples"):
        sample_times([0.0, 1e6], 1.0)
