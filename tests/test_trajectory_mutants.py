"""Checks of kin.trajectory that mutation testing showed were missing (see tests/MUTANTS.md)."""

import math
import re
import warnings

import numpy as np
import pytest
from numpy.polynomial import Polynomial

import kin.trajectory.keyframes as traj_keyframes
import kin.trajectory.options as traj_options
import kin.trajectory.paths as traj_paths
import kin.trajectory.task_space as task_space
from kin import trajectory
from kin.errors import Unreachable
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
    keyframe_joints,
    straight_line,
)

ARM = Lynxmotion(L3=0.0)


# ------------------------------------------------------------------ Faa di Bruno at a break (_one_sided)


class _PowerCurve:
    """A test geometry g(s) = [s, s^2/2, s^3/6, s^4/24, s^5/120]: every derivative 1..4 is non-zero somewhere."""

    polynomial = True
    length = 100.0
    joints = np.empty(0)
    coefficients = ((0, 1), (0, 0, 1 / 2), (0, 0, 0, 1 / 6), (0, 0, 0, 0, 1 / 24), (0, 0, 0, 0, 0, 1 / 120))

    def pose(self, s):
        return np.stack([Polynomial(c)(s) for c in self.coefficients], axis=-1)

    def derivatives(self, s, piece):
        return np.stack(
            [np.stack([Polynomial(c).deriv(k)(s) for c in self.coefficients], axis=-1) for k in range(1, 5)], axis=1
        )


@pytest.mark.parametrize(
    "tau, law_piece, s_local",
    [
        (0.3, 0, Polynomial([0.0, 0.0, 50.0])),  # ramp up: s = a u^2 / 2, a = 100 mm/s^2
        (1.2, 1, Polynomial([12.5, 50.0])),  # cruise at 50 mm/s from s = 12.5 mm
        (2.2, 2, Polynomial([87.5, 50.0, -50.0])),  # ramp down from s = 87.5 mm
    ],
)
def test_one_sided_derivatives_are_those_of_the_composed_polynomial(tau, law_piece, s_local):
    """p(t) = g(s(t)) with g and s polynomials: its time derivatives by composing and differentiating."""
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)  # breaks 0, 0.5, 2.0, 2.5 s
    leg = traj_paths._Leg(_PowerCurve(), law, 0.0)
    u = tau - law.law.breaks[law_piece]
    expected = np.array([[Polynomial(c)(s_local).deriv(k)(u) for c in _PowerCurve.coefficients] for k in range(1, 5)])
    got = traj_paths._one_sided(leg, tau, law_piece, 0)
    assert got.shape == (4, 5)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


# ------------------------------------------------------------------ comparison_table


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


# ------------------------------------------------------------------ Line


def test_line_length_is_the_distance_in_position_only():
    line = Line([0, 0, 0, 0, 0], [30, 40, 0, 1, 2])  # the wrist angles do not count
    assert line.length == 50.0
    assert line.direction.tolist() == [0.6, 0.8, 0.0, 0.02, 0.04]


def test_line_pose_is_clamped_to_its_ends_exactly():
    a, b = [7.1, 270.3, -213.5, 269.2, -112.9], [-46.0, 196.6, -54.5, 29.8, -283.5]
    line = Line(a, b)  # start + length * direction misses b's psi by 1e-14 in floating point
    assert line.pose(np.array([line.length])).tolist() == [b]
    assert line.pose(np.array([line.length + 5.0, -5.0])).tolist() == [b, a]


@pytest.mark.parametrize("which", ["start", "end"])
def test_line_refuses_a_matrix_of_poses(which):
    poses = {"start": [0, 0, 0, 0, 0], "end": [10, 0, 0, 0, 0]}
    poses[which] = [poses[which]]
    with pytest.raises(ValueError, match=rf"^{which} must have 1 dimension\(s\), got shape \(1, 5\)"):
        Line(poses["start"], poses["end"])


def test_line_refuses_wrist_angles_too_far_apart():
    with pytest.raises(
        ValueError, match=r"too far apart for floating point: \[0\. 0\. 0\.\] and \[10\.  0\.  0\.\] mm"
    ):
        Line([0, 0, 0, 1e308, 0], [10, 0, 0, -1e308, 0])


def test_line_refuses_positions_too_far_apart_naming_the_positions():
    start, end = np.array([1e308, 0, 0, 7, 0]), np.array([-1e308, 0, 0, 9, 0])
    message = f"start and end are too far apart for floating point: {start[:3]} and {end[:3]} mm"
    with pytest.raises(ValueError, match=f"^{re.escape(message)}$"):
        Line(start, end)


def test_line_of_exactly_the_minimum_length_is_refused():
    with pytest.raises(ValueError, match=r"at the same position \(1e-09 mm apart\)"):
        Line([0, 0, 0, 0, 0], [trajectory.MIN_LENGTH, 0, 0, 0, 0])


def test_line_derivatives_take_a_scalar_and_refuse_a_matrix():
    line = Line([0, 0, 0, 0, 0], [3, 4, 0, 0, 0])
    d = line.derivatives(2.0, 0)
    assert d.shape == (1, 4, 5) and d[0, 0].tolist() == [0.6, 0.8, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"^s must have 0 or 1 dimension\(s\), got shape \(1, 1\)"):
        line.derivatives(np.array([[2.0]]), 0)


# ------------------------------------------------------------------ sample times given (free_motion's times)

Q3 = keyframe_joints(ARM, TABLE2[:3])


def test_times_may_be_one_number():
    traj = free_motion(ARM, Q3, 2.0, times=1.0)
    assert traj.t.tolist() == [1.0] and traj.q.shape == (1, 5)


def test_times_reach_the_end_of_the_last_segment():
    traj = free_motion(ARM, Q3, 2.0, times=[0.0, 3.0, 4.0])
    np.testing.assert_allclose(traj.q[[0, 2]], Q3[[0, 2]], atol=1e-15)


def test_times_refuse_a_matrix():
    with pytest.raises(ValueError, match=r"^times must have 0 or 1 dimension\(s\), got shape \(1, 2\)"):
        free_motion(ARM, Q3, 2.0, times=[[0.0, 1.0]])


@pytest.mark.parametrize(
    "times, shown",
    [
        ([1.0, 0.5], "[1.0, 0.5]"),
        ([1.0, 1.0], "[1.0, 1.0]"),  # strictly
        ([4.0, 3.5, 3.0, 2.5, 2.0, 1.5, 1.0, 0.5], "[4.0, 3.5, 3.0, 2.5, 2.0, 1.5]"),  # the first six
    ],
)
def test_times_must_increase_strictly(times, shown):
    with pytest.raises(ValueError, match=f"at least one time, strictly increasing, got {re.escape(shown)}$"):
        free_motion(ARM, Q3, 2.0, times=times)


def test_times_up_to_the_sample_limit_are_allowed(monkeypatch):
    monkeypatch.setattr(traj_keyframes, "MAX_SAMPLES", 3)
    assert len(free_motion(ARM, Q3, 2.0, times=[0.0, 1.0, 2.0]).t) == 3
    with pytest.raises(ValueError, match=r"^times holds 4 samples, above the limit of 3e\+00 per trajectory"):
        free_motion(ARM, Q3, 2.0, times=[0.0, 1.0, 2.0, 3.0])


# ------------------------------------------------------------------ free_motion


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


# ------------------------------------------------------------------ Trajectory and its summary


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


def test_to_csv_refuses_an_empty_name():
    with pytest.raises(ValueError, match=r"^path must be a file name or path, got ''"):
        _samples([0.0, 1.0]).to_csv("")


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


# ------------------------------------------------------------------ straight_line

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


def test_straight_line_refuses_keyframes_exactly_the_minimum_length_apart():
    with pytest.raises(ValueError, match=r"^keyframes K0 and K1 are at the same position"):
        straight_line(ARM, [[0, 0, 0, 0, 0], [0, 0, trajectory.MIN_LENGTH, 0, 0]], 50.0)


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


# ------------------------------------------------------------------ a path just off the base axis


def _axis_message(t0, t1, swing_rad, start, end, miss=0.5):
    return (
        f"straight line (constant, 50 mm/s): between t = {t0:.6g} s and {t1:.6g} s the end of the chain passes "
        f"{miss:.3g} mm from the base axis, not through it, and theta1 swings by {math.degrees(swing_rad):.4g} deg "
        f"there, faster than the samples show (they change from the {start} to the {end} shoulder): sample "
        f"finer, or pass through the axis or further from it"
    )


@pytest.mark.parametrize("shoulder, start, end", [("front", "front", "back"), ("back", "back", "front")])
def test_a_line_half_a_millimetre_off_the_axis_names_the_samples_and_the_swing(shoulder, start, end):
    """611 mm at 50 mm/s in 245 steps of 12.22/245 s: the axis (x = 0) lies between samples 124 and 125."""
    arm = Lynxmotion()
    keys = [[-311, 0.5, 300, 0, 0], [300, 0.5, 300, 0, 0]]
    q0 = keyframe_joints(arm, keys[:1], shoulder=shoulder, limits=False)[0]
    t0, t1 = 12.22 * 124 / 245, 12.22 * 125 / 245
    x0, x1 = -311 + 50 * t0, -311 + 50 * t1
    swing = math.atan2(0.5, x0) - math.atan2(0.5, x1)
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(t0, t1, swing, start, end))}$"):
        straight_line(arm, keys, 50.0, q0=q0, limits=False)


def test_a_line_off_the_axis_between_its_only_two_samples_is_refused():
    swing = math.atan2(0.5, -2) - math.atan2(0.5, 1)
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(0, 0.06, swing, 'front', 'back'))}$"):
        straight_line(Lynxmotion(), [[-2, 0.5, 300, 0, 0], [1, 0.5, 300, 0, 0]], 50.0, dt=1.0)


# ------------------------------------------------------------------ a curved path's exact accelerations


class _Arc:
    """A test geometry: the arc of radius R round the base axis at height z from angle phi0 to phi1."""

    polynomial = False
    joints = np.empty(0)

    def __init__(self, radius, z, phi0, phi1):
        self.radius, self.z, self.phi0 = radius, z, phi0
        self.length = radius * (phi1 - phi0)

    def pose(self, s):
        phi = self.phi0 + np.asarray(s) / self.radius
        zero = np.zeros_like(phi)
        return np.stack([self.radius * np.cos(phi), self.radius * np.sin(phi), zero + self.z, zero, zero], axis=-1)

    def derivatives(self, s, piece):
        phi = self.phi0 + np.asarray(s) / self.radius
        out = np.zeros((len(phi), 4, 5))
        for k in range(1, 5):  # d^k/ds^k of R (cos, sin)(phi0 + s/R) = R^(1-k) (cos, sin)(phi + k pi/2)
            out[:, k - 1, 0] = self.radius ** (1 - k) * np.cos(phi + k * np.pi / 2)
            out[:, k - 1, 1] = self.radius ** (1 - k) * np.sin(phi + k * np.pi / 2)
        return out


def test_pose_accelerations_on_arcs_are_tangential_plus_centripetal():
    """Trapezoid at 50 mm/s, accel 100 mm/s^2 on two arcs of R = 400 mm: a = sdd t + sd^2 / R n."""
    radius, a = 400.0, 100.0
    arcs = [_Arc(radius, 100.0, 0.2, 0.5), _Arc(radius, 100.0, 0.5, 0.8)]  # each 120 mm: 2.9 s with ramps
    traj = follow_path(Lynxmotion(), arcs, Timing(50.0, "trapezoid", accel=a, t0=1.0))
    start2 = 1.0 + 120.0 / 50.0 + 50.0 / a  # the second leg starts after the first one's 2.9 s
    t = np.array([1.2, 2.0, start2 + 0.3])  # ramp, cruise (first leg), ramp (second leg)
    sd = np.array([a * 0.2, 50.0, a * 0.3])
    sdd = np.array([a, 0.0, a])
    s = np.array([0.5 * a * 0.2**2, 12.5 + 50.0 * 0.5, 0.5 * a * 0.3**2])
    phi = np.array([0.2, 0.2, 0.5]) + s / radius
    tangent = np.stack([-np.sin(phi), np.cos(phi)], axis=1)
    inward = -np.stack([np.cos(phi), np.sin(phi)], axis=1)
    expected = sdd[:, None] * tangent + (sd**2 / radius)[:, None] * inward
    got = traj.motion.pose_accelerations(t)
    np.testing.assert_allclose(got[:, :2], expected, rtol=1e-12, atol=1e-12)
    assert np.all(got[:, 2:] == 0)
    rates = traj.motion.pose_rates(t)
    np.testing.assert_allclose(rates[:, :2], sd[:, None] * tangent, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize(
    "a, b, k",
    [
        ([-311, -0.5, 300], [300, -0.5, 300], 124),  # on the other side of the x axis
        ([-0.5, 300, 300], [-0.5, -311, 300], 120),  # across the negative x axis: atan2 wraps by 2 pi
    ],
)
def test_lines_off_the_axis_elsewhere_name_the_swing(a, b, k):
    """611 mm at 50 mm/s in 245 steps; theta1 turns by the angle between the two samples' directions (mod 2 pi)."""
    t0, t1 = 12.22 * k / 245, 12.22 * (k + 1) / 245
    p0, p1 = (np.array(a) + (np.array(b) - a) * t / 12.22 for t in (t0, t1))
    swing = abs(math.remainder(math.atan2(p1[1], p1[0]) - math.atan2(p0[1], p0[0]), 2 * math.pi))
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(t0, t1, swing, 'front', 'back'))}$"):
        straight_line(Lynxmotion(), [[*a, 0, 0], [*b, 0, 0]], 50.0)


def test_a_corner_before_the_line_off_the_axis_does_not_change_the_chord():
    """The chord between the two samples either side of the axis is measured, not one from the start."""
    t0, t1 = (99.5 / 50 + 12.22 * k / 245 for k in (124, 125))
    x0, x1 = (-311 + 50 * (t - 99.5 / 50) for t in (t0, t1))
    swing = math.atan2(0.5, x0) - math.atan2(0.5, x1)
    keys = [[-311, 100, 300, 0, 0], [-311, 0.5, 300, 0, 0], [300, 0.5, 300, 0, 0]]
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(t0, t1, swing, 'front', 'back'))}$"):
        straight_line(Lynxmotion(), keys, 50.0)


def test_a_sample_on_the_x_axis_still_counts_as_off_the_base_axis():
    """Two samples, (-2, 0) and (1, 0.75): the chord passes 1.5 / |(3, 0.75)| mm from the axis."""
    miss = 1.5 / math.hypot(3, 0.75)
    swing = math.atan2(0, -2) - math.atan2(0.75, 1)
    message = _axis_message(0, math.hypot(3, 0.75) / 50, swing, "front", "back", miss)
    with pytest.raises(Unreachable, match=f"^{re.escape(message)}$"):
        straight_line(Lynxmotion(), [[-2, 0, 300, 0, 0], [1, 0.75, 300, 0, 0]], 50.0, dt=1.0)


def test_the_stretched_elbow_refusal_names_the_wanted_velocity():
    arm = Lynxmotion(L3=0.0)
    keys = np.array([[300.0, 0.0, arm.d1, 0.0, 0.0], [600.0, 0.0, arm.d1, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"J qd misses the wanted velocity \[50, 0, 0\] mm/s by 50 mm/s"):
        straight_line(arm, keys, 50.0, dt=0.01, limits=False)


def test_q0_is_one_joint_vector_with_angles_up_to_the_largest_size():
    with pytest.raises(ValueError, match=r"^q0 must have 1 dimension\(s\), got shape \(1, 5\)"):
        straight_line(ARM, TABLE2[:2], 50.0, q0=[keyframe_joints(ARM, TABLE2[:1])[0]])
    edge = [trajectory.MAX_JOINT_ANGLE, 0, 0, 0, -trajectory.MAX_JOINT_ANGLE]
    assert traj_options._joint_vector(edge, "q0").tolist() == edge


def test_joint_path_names_a_first_point_out_of_reach():
    with pytest.raises(
        Unreachable, match=r"^path: the point \(900\.0, 0\.0, 200\.0\) mm at t = 0\.000 s cannot be reached$"
    ):
        trajectory.joint_path(Lynxmotion(), [[900, 0, 200, 0, 0]], [0.0])


def test_joint_path_writes_a_coordinate_of_a_million_mm_in_short():
    with pytest.raises(Unreachable, match=r"^path: the point \(1e\+06, -999999\.9, 0\.0\) mm at t = 2\.000 s cannot"):
        trajectory.joint_path(Lynxmotion(), [[400, 0, 200, 0, 0], [1e6, -999999.9, 0, 0, 0]], [1.0, 2.0])


# ------------------------------------------------------------------ SpeedProfile.time_at, the inverse of s


def test_time_at_takes_a_number_and_the_ends_within_their_slack():
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)  # corners at 0.5 s (12.5 mm) and 2 s (87.5 mm)
    assert law.time_at(12.5).tolist() == [0.5]
    assert law.time_at([-trajectory.MIN_LENGTH]).tolist() == [0.0]  # just before the start: the start
    big = SpeedProfile(1e6, 50.0)
    assert big.time_at([1e6 + 5e-7]).tolist() == [big.duration]  # within BREAK_RTOL of the length


@pytest.mark.parametrize("s", [[-1.0], [101.0], [101.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]])
def test_time_at_refuses_arc_lengths_off_the_leg_showing_five(s):
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)
    with pytest.raises(ValueError, match=rf"^s must lie within the leg \[0, 100\] mm, got {re.escape(str(s[:5]))}$"):
        law.time_at(s)


def test_time_at_slow_speeds_and_accelerations_below_one():
    """Speeds and accelerations below 1 (mm/s, mm/s^2) are as good as any: tau = s / v, and sqrt(2 s / a)."""
    assert SpeedProfile(10.0, 0.5).time_at([5.0]).tolist() == [10.0]
    slow = SpeedProfile(10.0, 1.0, "trapezoid", accel=0.5)  # 2 s ramps to 1 mm/s, 1 mm each
    np.testing.assert_allclose(slow.time_at([0.25, 1.0, 5.5]), [1.0, 2.0, 6.5], rtol=1e-15)
    slower = SpeedProfile(10.0, 0.5, "trapezoid", accel=0.25)  # ramps of 2 s (0.5 mm), 18 s of cruise
    np.testing.assert_allclose(slower.time_at([9.875]), [21.0], rtol=1e-15)  # 1 s into the last ramp


# ------------------------------------------- the refusal of motions J cannot give, on synthetic samples

_N = 100
_Q = np.tile([0.3, 0.8, -0.7, 0.2, 0.1], (_N, 1))  # away from every singularity
_T = np.linspace(0.0, 1.0, _N)


def _followed(velocity, acceleration, rates, accels, arm=None):
    task_space._motion_followed_or_refuse(arm or Lynxmotion(), _Q, _T, velocity, acceleration, rates, accels, "path")


@pytest.mark.parametrize("miss, refused", [(5e-6, False), (2e-5, True), (1e-6, False)])
def test_a_velocity_miss_is_measured_against_the_fastest_sample(miss, refused):
    # the bound is RATE_RTOL = 1e-6 of the largest speed (10 mm/s at every sample but the last, which is at
    # rest): 1e-5 mm/s, not 1e-6 / 10 nor 1e-6 of the norm of all samples together (1e-4); the last case
    # misses by the bound exactly (at rest there: 1e-6 mm/s against speed 1) and passes
    rates = np.tile([10.0, 0.0, 0.0], (_N, 1))
    rates[-1] = 0.0
    velocity = rates.copy()
    if miss == 1e-6:
        rates[:-1] = [1.0, 0.0, 0.0]
        velocity[:-1] = rates[:-1]
    velocity[-1] = [miss, 0.0, 0.0]
    zeros = np.zeros((_N, 3))
    if refused:
        with pytest.raises(
            Unreachable,
            match=r"at t = 1 s the end effector cannot move at the path's rate: the arm "
            r"is near a singularity, and J qd misses",
        ):
            _followed(velocity, zeros, rates, zeros)
    else:
        _followed(velocity, zeros, rates, zeros)


@pytest.mark.parametrize("miss, refused", [(8.4e-4, False), (8.55e-4, True)])
def test_an_acceleration_miss_is_measured_against_its_scale(miss, refused):
    # scale = largest |acceleration| (1 mm/s^2 at every sample) + largest speed^2 / (d1 + L1 + L2 + L3)
    # = 850^2 / 850 mm/s^2, so the bound is 1e-6 * 851 = 8.51e-4 mm/s^2
    arm = Lynxmotion()  # d1 + L1 + L2 + L3 = 100 + 300 + 300 + 150 = 850 mm
    rates = np.tile([850.0, 0.0, 0.0], (_N, 1))
    accels = np.tile([0.0, 1.0, 0.0], (_N, 1))
    acceleration = accels.copy()
    acceleration[-1, 2] += miss
    if refused:
        with pytest.raises(
            Unreachable,
            match=r"at t = 1 s the arm is near a singularity, where the joint rates are "
            r"not fixed by the end effector's motion: J qdd \+ Jdot qd misses the path's acceleration "
            r"by 0.000855 mm/s\^2",
        ):
            _followed(rates, acceleration, rates, accels, arm)
    else:
        _followed(rates, acceleration, rates, accels, arm)


# ----------------------------------------------------- the step check, the profile's fields, shapes refused


def _steps(step, qd=0.0, qdd=0.0, q1=0.0, n=3, dt=0.1):
    t = np.arange(n) * dt
    q = np.zeros((n, 5))
    q[:, 0] = q1
    q[-1, 0] += step
    rates = np.full((n, 5), qd)
    accels = np.full((n, 5), qdd) if np.ndim(qdd) == 0 else np.repeat(np.asarray(qdd, float)[:, None], 5, axis=1)
    task_space._steps_explained_or_refuse(q, rates, accels, t, "path")


@pytest.mark.parametrize(
    "kwargs, refused",
    [
        # allowed = dt (|qd_k| + |qd_k+1|) + dt^2 (|qdd_k| + |qdd_k+1|) + 1e-9 (1 + |q_k+1|)
        (dict(step=0.019, qdd=1.0), False),  # 0.1^2 * 2 = 0.02 rad, not 0.1^3 * 2
        (dict(step=0.03, qdd=1.0), True),  # nor 0.1 * 2 * 2 = 0.4 rad
        (dict(step=0.015, qdd=[0.0, 1.0, 1.0]), False),  # the step from sample 1 to 2 uses qdd_1 + qdd_2
        (dict(step=1.9e-9, q1=1.0), False),  # the floor: 1e-9 (1 + 1) rad
        (dict(step=2.5e-9, q1=1.0), True),
        (dict(step=0.5, n=2), True),  # two samples are checked too
    ],
)
def test_a_step_is_explained_by_the_rates_either_side(kwargs, refused):
    if refused:
        with pytest.raises(Unreachable, match=r"path: theta1 must turn by"):
            _steps(**kwargs)
    else:
        _steps(**kwargs)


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
