"""Every refusal of kin.trajectory, kin.obstacles and kin.ppoly, with its whole message.

Each message is compared in full (not a fragment), so that a change to any word of it, or to the name
and unit it reports, is seen; the fragments matched in the topic tests say *why* a call is refused.
"""

import math
import re
import warnings

import numpy as np
import pytest

import kin.obstacles as obstacles
import kin.ppoly as ppoly
import kin.trajectory.keyframes as traj_keyframes
from kin import Unreachable, trajectory
from kin.lynx import Lynxmotion
from kin.obstacles import (
    ClearanceReport,
    Sphere,
    avoid_sphere,
    detour_paths,
    link_clearance,
    required_clearance,
    sphere_clearance,
)
from kin.ppoly import PiecewiseChebyshev, PiecewisePolynomial, falling_factorial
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
    straight_line,
)

arm = Lynxmotion(L3=0.0)
q = keyframe_joints(arm, TABLE2)
free = free_motion(arm, q, dt=0.5)
law = SpeedProfile(100.0, 50.0, "trapezoid", 100.0)
pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [1.0]]], [1.0, 1.0])
ball = Sphere([500.0, 125.0, 100.0], 50.0)
A, B = TABLE2[0], TABLE2[1]

CASES = [
    ("Timing speed", lambda: Timing(-1.0), ValueError, "speed must be positive, got -1 mm/s"),
    (
        "Timing profile",
        lambda: Timing(1.0, "ramp"),
        ValueError,
        "profile must be one of 'constant', 'trapezoid'; got 'ramp'",
    ),
    ("Timing accel", lambda: Timing(1.0, accel=-2.0), ValueError, "accel must be positive, got -2 mm/s^2"),
    ("Timing dt", lambda: Timing(1.0, dt=0.0), ValueError, "dt must be positive, got 0 s"),
    ("Timing t0", lambda: Timing(1.0, t0=None), ValueError, "t0 must be a finite number (s), got None"),
    ("SP length", lambda: SpeedProfile(-1.0, 1.0), ValueError, "length must be positive, got -1 mm"),
    ("SP speed", lambda: SpeedProfile(1.0, 0.0), ValueError, "speed must be positive, got 0 mm/s"),
    (
        "SP accel",
        lambda: SpeedProfile(1.0, 1.0, "trapezoid", math.inf),
        ValueError,
        "accel must be a finite number (mm/s^2), got inf",
    ),
    (
        "SP range",
        lambda: SpeedProfile(1e-300, 1e300),
        ValueError,
        "the speed profile is out of floating-point range: length 1e-300 mm at speed 1e+300 mm/s with accel 2e+300 mm/s^2 gives durations [0.0]",
    ),
    (
        "SP repr",
        lambda: SpeedProfile(100.0, 1.0, "trapezoid", 1e300),
        ValueError,
        "the speed profile cannot be represented in floating point: length 100 mm at speed 1 mm/s with accel 1e+300 mm/s^2 gives pieces of [1e-300, 100.0, 1e-300] s",
    ),
    ("tau", lambda: law.s([3.0]), ValueError, "tau must lie within the leg's duration [0, 2.5] s, got [3.0]"),
    ("time_at", lambda: law.time_at([101.0]), ValueError, "s must lie within the leg [0, 100] mm, got [101.0]"),
    (
        "Line start",
        lambda: Line([0, 0, 0], B),
        ValueError,
        "start must have 5 entries along its last axis, got shape (3,)",
    ),
    ("Line end", lambda: Line(A, [0, 0, 0, 0, np.nan]), ValueError, "end must be finite, got nan at index (4,)"),
    (
        "Line same",
        lambda: Line(A, A),
        ValueError,
        "start and end are at the same position (0 mm apart): a straight segment of zero length has no direction or duration",
    ),
    ("Line pose", lambda: Line(A, B).pose([[1.0]]), ValueError, "s must have 0 or 1 dimension(s), got shape (1, 1)"),
    (
        "Line piece",
        lambda: Line(A, B).derivatives([1.0], [1]),
        ValueError,
        "piece must be 0 (a line has one piece) for each s, got [1]",
    ),
    (
        "traj t",
        lambda: Trajectory([], free.q, free.qd, free.qdd, free.p, free.keyframe_times),
        ValueError,
        "t must hold at least one time, strictly increasing, got 0 times",
    ),
    (
        "traj q",
        lambda: Trajectory(free.t, free.q[:2], free.qd, free.qdd, free.p, free.keyframe_times),
        ValueError,
        "q must have one row per time: 2 rows for 17 times",
    ),
    (
        "traj pd",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times, pd=free.pd[:2]),
        ValueError,
        "pd must have one row per time: 2 rows for 17 times",
    ),
    (
        "traj kt",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, [1.0, 0.0]),
        ValueError,
        "keyframe_times must be non-decreasing, got [1.0, 0.0]",
    ),
    (
        "traj name",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times, name=None),
        ValueError,
        "name must be a string, got NoneType None",
    ),
    (
        "traj spline",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times, spline=1),
        ValueError,
        "spline must be a kin.ppoly.PiecewisePolynomial or None, got 1",
    ),
    (
        "traj clearance",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times, clearance=1),
        ValueError,
        "clearance must be a kin.obstacles.ClearanceReport or None, got 1",
    ),
    (
        "traj motion",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times, motion=1),
        ValueError,
        "motion must be a kin.trajectory.Motion or None, got 1",
    ),
    (
        "traj continuity",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times, continuity=1.5),
        ValueError,
        "continuity must be an integer >= -1 or math.inf, got 1.5",
    ),
    ("ios nu", lambda: free.integral_of_squared(-1), ValueError, "nu must be >= 0, got -1"),
    (
        "ios space",
        lambda: free.integral_of_squared(1, "cartesian"),
        ValueError,
        "space must be one of 'joint', 'task'; got 'cartesian'",
    ),
    (
        "bare ios",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times).squared_jerk(),
        ValueError,
        "this Trajectory was built from samples only (motion is None): its integrals need the exact motion its generator records",
    ),
    (
        "bare summary",
        lambda: Trajectory(free.t, free.q, free.qd, free.qdd, free.p, free.keyframe_times).summary(),
        ValueError,
        "this Trajectory has no continuity class (built from samples only): no summary",
    ),
    ("at", lambda: free.at(None), ValueError, "time must be a finite number (s), got None"),
    ("csv", lambda: free.to_csv(3), ValueError, "path must be a file name or path, got 3"),
    (
        "table",
        lambda: comparison_table([]),
        ValueError,
        "trajectories must be a non-empty mapping of names to Trajectory, got []",
    ),
    ("table item", lambda: comparison_table({"a": 3}), ValueError, "trajectories['a'] must be a Trajectory, got 3"),
    (
        "kj keyframes",
        lambda: keyframe_joints(arm, np.zeros((0, 5))),
        ValueError,
        "keyframes must hold at least 1 pose(s) (rows of 5), got 0",
    ),
    ("kj limits", lambda: keyframe_joints(arm, TABLE2, limits=1), ValueError, "limits must be True or False, got 1"),
    (
        "kj elbow",
        lambda: keyframe_joints(arm, TABLE2, elbow="left"),
        ValueError,
        "elbow must be one of 'up', 'down'; got 'left'",
    ),
    (
        "kj shoulder",
        lambda: keyframe_joints(arm, TABLE2, shoulder="side"),
        ValueError,
        "shoulder must be one of 'front', 'back'; got 'side'",
    ),
    (
        "kj far",
        lambda: keyframe_joints(arm, [[800.0, 0, 0, 0, 0]]),
        Unreachable,
        "keyframe K0 cannot be reached: the point (800, 0, 0) mm is beyond the arm's reach of 700 mm from its base",
    ),
    (
        "kj ik",
        lambda: keyframe_joints(arm, [[650.0, 0, 100, 0, 0]]),
        Unreachable,
        "keyframe K0 cannot be reached: ...",
    ),  # then the IK's own words
    (
        "st breaks",
        lambda: sample_times([1.0], 0.1),
        ValueError,
        "breaks must hold at least 2 increasing times, got [1.0]",
    ),
    ("st dt", lambda: sample_times([0.0, 1.0], -0.1), ValueError, "dt must be positive, got -0.1 s"),
    (
        "st budget",
        lambda: sample_times([0.0, 1.0], 1e-7),
        ValueError,
        "this call would need 1e+07 samples (duration 1 s / dt 1e-07 s), above the limit of 1e+06 samples per trajectory (kin.trajectory.MAX_SAMPLES)",
    ),
    (
        "times",
        lambda: free_motion(arm, q, times=[9.0]),
        ValueError,
        "times must lie within the trajectory [0, 8] s, got [9, 9] s",
    ),
    (
        "times n",
        lambda: free_motion(arm, q, times=np.linspace(0, 8, 10**6 + 1)),
        ValueError,
        "times holds 1000001 samples, above the limit of 1e+06 per trajectory",
    ),
    (
        "fm kind",
        lambda: free_motion(arm, q, kind="linear"),
        ValueError,
        "kind must be one of 'cubic', 'quintic'; got 'linear'",
    ),
    (
        "fm q",
        lambda: free_motion(arm, q[:1]),
        ValueError,
        "q_keyframes must hold at least 2 pose(s) (rows of 5), got 1",
    ),
    (
        "fm angle",
        lambda: free_motion(arm, np.full((2, 5), 2e6)),
        ValueError,
        "q_keyframes must hold angles below 1e+06 rad in size, got 2e+06 rad",
    ),
    ("fm dt", lambda: free_motion(arm, q, dt=-1.0), ValueError, "dt must be positive, got -1 s"),
    ("fm t0", lambda: free_motion(arm, q, t0="abc"), ValueError, "t0 must be a finite number (s), got 'abc'"),
    (
        "fm fast",
        lambda: free_motion(arm, q, 1e-300),
        ValueError,
        "durations down to 1e-300 s are too short for floating point: the joint accelerations overflow (use longer durations)",
    ),
    (
        "fm fast2",
        lambda: free_motion(arm, [[0.0] * 5, [1.0, 0, 0, 0, 0]], (6 / 1e307) ** 0.2, kind="quintic"),
        ValueError,
        "durations down to 5.69679e-62 s are too short for floating point: the joint accelerations overflow (use longer durations)",
    ),
    ("jp t", lambda: joint_path(arm, TABLE2, [0.0]), ValueError, "t must have one time per pose: 1 times for 5 poses"),
    (
        "jp q0",
        lambda: joint_path(arm, TABLE2, np.arange(5.0), q0=[1e7, 0, 0, 0, 0]),
        ValueError,
        "q0 must hold angles below 1e+06 rad in size, got 1e+07 rad",
    ),
    (
        "jp limits",
        lambda: joint_path(arm, TABLE2, np.arange(5.0), limits=None),
        ValueError,
        "limits must be True or False, got None",
    ),
    (
        "jp name",
        lambda: joint_path(arm, TABLE2, np.arange(5.0), name=b"x"),
        ValueError,
        "name must be a string, got bytes b'x'",
    ),
    (
        "jp reach",
        lambda: joint_path(arm, [[650.0, 0, 100, 0, 0]], [0.5], name="probe"),
        Unreachable,
        "probe: the point (650.0, 0.0, 100.0) mm at t = 0.500 s cannot be reached",
    ),
    (
        "fp geometries",
        lambda: follow_path(arm, "line", 50.0),
        ValueError,
        "geometries must be a non-empty sequence of path geometries, got 'line'",
    ),
    (
        "fp item",
        lambda: follow_path(arm, [1.0], 50.0),
        ValueError,
        "geometries[0] must be a PathGeometry (e.g. a Line), got 1.0",
    ),
    (
        "fp join",
        lambda: follow_path(arm, [Line(A, B), Line(A, B)], 50.0),
        ValueError,
        "geometries[1] must start where geometries[0] ends: [500. 250. 100.   0.   0.] != [350. 300. 250.   0.   0.]",
    ),
    ("fp name", lambda: follow_path(arm, [Line(A, B)], 50.0, name=1), ValueError, "name must be a string, got int 1"),
    (
        "fp clock",
        lambda: follow_path(arm, [Line(A, B)], Timing(1e300, t0=5.0)),
        ValueError,
        "at speed 1e+300 mm/s a leg of 217.945 mm lasts 2.18e-298 s, which does not advance the clock from t0 = 5 s in floating point",
    ),
    (
        "fp lasts",
        lambda: follow_path(arm, [Line(A, B)], Timing(1e-3)),
        ValueError,
        "at speed 0.001 mm/s (accel 0.002 mm/s^2) the motion lasts 2.18e+05 s: this call would need 4.36e+06 samples (duration 217945 s / dt 0.05 s), above the limit of 1e+06 samples per trajectory (kin.trajectory.MAX_SAMPLES)",
    ),
    (
        "fp fast",
        lambda: follow_path(arm, [Line(A, B)], Timing(1e300)),
        ValueError,
        "the motion is too fast for floating point: speed 1e+300 mm/s and accel 2e+300 mm/s^2 make the joint accelerations overflow",
    ),
    (
        "sl timing",
        lambda: straight_line(arm, TABLE2, Timing(5.0), profile="trapezoid"),
        ValueError,
        "speed is a Timing: give profile, accel, dt and t0 in it, not as keywords as well",
    ),
    (
        "sl same",
        lambda: straight_line(arm, np.vstack([TABLE2[:1], TABLE2[:1]]), 5.0),
        ValueError,
        "keyframes K0 and K1 are at the same position: a straight segment of zero length has no direction or duration (remove the repeat, or use free_motion to dwell)",
    ),
    (
        "sl q0",
        lambda: straight_line(arm, TABLE2, 5.0, q0=[0, 0]),
        ValueError,
        "q0 must have 5 entries along its last axis, got shape (2,)",
    ),
    (
        "summary name",
        lambda: TrajectorySummary(1, 1.0, 1.0, 1.0, 1.0, 0),
        ValueError,
        "name must be a string, got int 1",
    ),
    (
        "summary duration",
        lambda: TrajectorySummary("a", -1.0, 1.0, 1.0, 1.0, 0),
        ValueError,
        "duration must be non-negative, got -1",
    ),
    (
        "summary jerk",
        lambda: TrajectorySummary("a", 1.0, 1.0, 1.0, -math.inf, 0),
        ValueError,
        "squared_jerk must be a finite number, got -inf",
    ),
    (
        "summary cont",
        lambda: TrajectorySummary("a", 1.0, 1.0, 1.0, 1.0, -3),
        ValueError,
        "continuity must be an integer >= -1 or math.inf, got -3",
    ),
    (
        "sphere centre",
        lambda: Sphere([0, 0], 1.0),
        ValueError,
        "centre must have 3 entries along its last axis, got shape (2,)",
    ),
    ("sphere radius", lambda: Sphere([0, 0, 0], -1.0), ValueError, "radius must be positive, got -1 mm"),
    (
        "report sphere",
        lambda: ClearanceReport(None, 1, 1, 1, [1], [[1, 1, 1, 1]], [[0, 0, 0]], 1, 1),
        ValueError,
        "sphere must be a kin.obstacles.Sphere, got None",
    ),
    (
        "report required",
        lambda: ClearanceReport(ball, None, 1, 1, [1], [[1, 1, 1, 1]], [[0, 0, 0]], 1, 1),
        ValueError,
        "required must be a finite number (mm), got None",
    ),
    (
        "report end",
        lambda: ClearanceReport(ball, 1, 1, 1, [1, 2], [[1, 1, 1, 1]], [[0, 0, 0]], 1, 1),
        ValueError,
        "end and links must have the same number of samples (>= 1), got 2 and 1",
    ),
    (
        "report links",
        lambda: ClearanceReport(ball, 1, 1, 1, [1], [[1, 1, 1]], [[0, 0, 0]], 1, 1),
        ValueError,
        "links must have 4 entries along its last axis, got shape (1, 3)",
    ),
    (
        "report wp",
        lambda: ClearanceReport(ball, 1, 1, 1, [1], [[1, 1, 1, 1]], [[0, 0]], 1, 1),
        ValueError,
        "waypoints must have 3 entries along its last axis, got shape (1, 2)",
    ),
    (
        "sc points",
        lambda: sphere_clearance([0, 0], [0, 0, 0], 1.0),
        ValueError,
        "points must have 3 entries along its last axis, got shape (2,)",
    ),
    (
        "sc centre",
        lambda: sphere_clearance([0, 0, 0], [0, 0], 1.0),
        ValueError,
        "centre must have 3 entries along its last axis, got shape (2,)",
    ),
    ("sc radius", lambda: sphere_clearance([0, 0, 0], [0, 0, 0], 0.0), ValueError, "radius must be positive, got 0 mm"),
    (
        "sc far",
        lambda: sphere_clearance([1e308, 0, 0], [-1e308, 0, 0], 1.0),
        ValueError,
        "the points and the centre are too far apart for floating point",
    ),
    (
        "lc arm",
        lambda: link_clearance(None, q[0], [0, 0, 0], 1.0),
        ValueError,
        "arm must be a kin.lynx.Lynxmotion, got None",
    ),
    (
        "lc q",
        lambda: link_clearance(arm, [0, 0], [0, 0, 0], 1.0),
        ValueError,
        "q must have 5 entries along its last axis, got shape (2,)",
    ),
    (
        "lc centre",
        lambda: link_clearance(arm, q[0], [0, 0], 1.0),
        ValueError,
        "centre must have 3 entries along its last axis, got shape (2,)",
    ),
    ("lc radius", lambda: link_clearance(arm, q[0], [0, 0, 0], -1.0), ValueError, "radius must be positive, got -1 mm"),
    (
        "rc start",
        lambda: required_clearance([1, 2], B, ball, 1.0),
        ValueError,
        "start must be a position (3,) or a pose (5,), got shape (2,)",
    ),
    (
        "rc goal",
        lambda: required_clearance(A, [1, 2, 3, 4], ball, 1.0),
        ValueError,
        "goal must be a position (3,) or a pose (5,), got shape (4,)",
    ),
    (
        "rc sphere",
        lambda: required_clearance(A, B, (1, 2, 3), 1.0),
        ValueError,
        "sphere must be a kin.obstacles.Sphere (or a (centre, radius) pair), got (1, 2, 3)",
    ),
    ("rc D", lambda: required_clearance(A, B, ball, -1.0), ValueError, "safe_distance must be non-negative, got -1 mm"),
    (
        "rc inside",
        lambda: required_clearance([500.0, 130, 100], B, ball, 1.0),
        ValueError,
        "no plan: the start is inside the obstacle (45.000 mm below its surface)",
    ),
    (
        "dp start",
        lambda: detour_paths([1, 2, 3], B, ball, 1.0),
        ValueError,
        "start must have 5 entries along its last axis, got shape (3,)",
    ),
    ("dp clearance", lambda: detour_paths(A, B, ball, -1.0), ValueError, "clearance must be non-negative, got -1 mm"),
    (
        "dp directions",
        lambda: detour_paths(A, B, ball, 1.0, directions=361),
        ValueError,
        "directions must be <= 360, got 361",
    ),
    (
        "dp same",
        lambda: detour_paths(A, A, ball, 1.0),
        ValueError,
        "start and goal are at the same position: there is nothing to plan",
    ),
    (
        "dp more",
        lambda: detour_paths([500.0, 250, 100, 0, 0], [500.0, 0, 100, 0, 0], ball, 76.0),
        ValueError,
        "clearance 76 mm is more than the start keeps (75 mm from the sphere): no path from it can keep it (see required_clearance)",
    ),
    (
        "as arm",
        lambda: avoid_sphere(None, A, B, ball, 1.0, 20.0),
        ValueError,
        "arm must be a kin.lynx.Lynxmotion, got None",
    ),
    (
        "as start",
        lambda: avoid_sphere(arm, [1, 2, 3], B, ball, 1.0, 20.0),
        ValueError,
        "start must have 5 entries along its last axis, got shape (3,)",
    ),
    (
        "as limits",
        lambda: avoid_sphere(arm, A, B, ball, 1.0, 20.0, limits="no"),
        ValueError,
        "limits must be True or False, got 'no'",
    ),
    (
        "as directions",
        lambda: avoid_sphere(arm, A, B, ball, 1.0, 20.0, directions=0),
        ValueError,
        "directions must be >= 1, got 0",
    ),
    (
        "as same",
        lambda: avoid_sphere(arm, A, A, ball, 1.0, 20.0),
        ValueError,
        "start and goal are at the same position: there is nothing to plan",
    ),
    (
        "as keywords",
        lambda: avoid_sphere(arm, A, B, ball, 1.0, 20.0, dt=0.1),
        ValueError,
        "timing keywords ['dt'] are only for the earlier form; give them in a Timing",
    ),
    (
        "as timing",
        lambda: avoid_sphere(arm, A, B, ball, 1.0),
        ValueError,
        "timing must be a kin.trajectory.Timing or a speed in mm/s, got None",
    ),
    (
        "as extra",
        lambda: avoid_sphere(arm, A, B, [500, 125, 100], 50.0, 1.0, 20.0, 1.0),
        ValueError,
        "avoid_sphere takes (arm, start, goal, sphere, safe_distance, timing); got extra arguments (1.0,)",
    ),
    (
        "as unknown",
        lambda: avoid_sphere(arm, A, B, [500, 125, 100], 50.0, 1.0, 20.0, colour=1),
        ValueError,
        "avoid_sphere takes (arm, start, goal, sphere, safe_distance, timing); got extra arguments ['colour']",
    ),
    (
        "as legacy D",
        lambda: avoid_sphere(arm, A, B, [500, 125, 100], 50.0, -1.0, 20.0),
        ValueError,
        "safe_distance must be non-negative, got -1 mm",
    ),
    (
        "as reach",
        lambda: avoid_sphere(arm, [650.0, 0, 100, 0, 0], B, ball, 1.0, 20.0),
        Unreachable,
        "keyframe K0 cannot be reached: ...",
    ),  # then the IK's own words
    ("ff j", lambda: falling_factorial([0.5], 1), ValueError, "j must hold non-negative integer powers, got [0.5]"),
    ("ff r", lambda: falling_factorial([1], -1), ValueError, "r must be >= 0, got -1"),
    (
        "ff over",
        lambda: falling_factorial([1e200], 2),
        ValueError,
        "the falling factorial of j up to 1e+200 over r = 2 factors overflows floating point",
    ),
    (
        "pp coef",
        lambda: PiecewisePolynomial(np.zeros((1, 0, 1)), [1.0]),
        ValueError,
        "coefficients need at least one segment, one power and one dimension, got shape (1, 0, 1)",
    ),
    (
        "pp t0",
        lambda: PiecewisePolynomial([[[1.0]]], [1.0], "a"),
        ValueError,
        "t0 must be a finite number (s), got 'a'",
    ),
    (
        "pp breaks",
        lambda: PiecewisePolynomial([[[1.0]], [[1.0]]], [1e-20, 1.0], 1e10),
        ValueError,
        "the segment boundaries t0 + cumulative durations are not increasing in floating point (t0 = 1e+10 s, durations from 1e-20 to 1 s): shift t0 or rescale time",
    ),
    (
        "pp dc",
        lambda: PiecewisePolynomial([[[0.0], [0.0], [1e308]]], [1.0]).derivative_coefficients(2),
        ValueError,
        "the coefficients of derivative nu = 2 overflow floating point (largest coefficient 1e+308): rescale time or values",
    ),
    ("pp t", lambda: pp([3.0]), ValueError, "t must lie within the curve's time range [0, 2] s, got 3 s"),
    (
        "pp shape",
        lambda: pp.segment_values([0, 1], [0.5]),
        ValueError,
        "k and tau must have the same shape, got (2,) and (1,)",
    ),
    ("pp k", lambda: pp.segment_values([2], [0.5]), ValueError, "k must hold segment indices 0..1, got [2.0]"),
    (
        "pp tau",
        lambda: pp.segment_values([0], [2.0]),
        ValueError,
        "tau must lie within each segment's duration, got [2.0] s",
    ),
    (
        "pp over",
        lambda: PiecewisePolynomial([[[0.0], [0.0], [1e300]]], [1e10])([1e10]),
        ValueError,
        "the polynomial's values overflow floating point at these times: rescale time or values",
    ),
    (
        "pp ios",
        lambda: PiecewisePolynomial([[[1e200], [1e200]]], [1e10]).integral_of_squared(0),
        ValueError,
        "the integral of the squared derivative nu = 0 exceeds the floating-point range (durations up to 1e+10 s): rescale time or values",
    ),
    ("pp rtol", lambda: pp.measured_continuity(-1.0), ValueError, "rtol must be positive, got -1"),
    (
        "pc breaks",
        lambda: PiecewiseChebyshev([[[1.0]]], [0.0]),
        ValueError,
        "breaks must hold at least 2 increasing times, got [0.0]",
    ),
    (
        "pc seq",
        lambda: PiecewiseChebyshev(3.0, [0.0, 1.0]),
        ValueError,
        "coefficients must be a sequence of (n, D) arrays, one per piece, got float",
    ),
    (
        "pc one",
        lambda: PiecewiseChebyshev([[[1.0]], [[1.0]]], [0.0, 1.0]),
        ValueError,
        "coefficients must hold one array per piece: 2 for 1 pieces",
    ),
    (
        "pc empty",
        lambda: PiecewiseChebyshev([np.zeros((0, 1))], [0.0, 1.0]),
        ValueError,
        "coefficients must be non-empty arrays with the same number of dimensions, got shapes [(0, 1)]",
    ),
    (
        "pc fit f",
        lambda: PiecewiseChebyshev.fit(None, [0.0, 1.0]),
        ValueError,
        "f must be a function f(t, piece) -> values of shape (N, D), got None",
    ),
    (
        "pc fit breaks",
        lambda: PiecewiseChebyshev.fit(lambda t, i: t[:, None], [1.0, 0.0]),
        ValueError,
        "breaks must hold at least 2 increasing times, got [1.0, 0.0]",
    ),
    (
        "pc fit nodes",
        lambda: PiecewiseChebyshev.fit(lambda t, i: t[:, None], [0.0, 1.0], max_nodes=8),
        ValueError,
        "max_nodes must be >= 16, got 8",
    ),
    (
        "pc shape",
        lambda: PiecewiseChebyshev.fit(lambda t, i: t, [0.0, 1.0]),
        ValueError,
        "f must return an array of shape (N, D) for N times, got shape (16,)",
    ),
    (
        "pc nan",
        lambda: PiecewiseChebyshev.fit(lambda t, i: t[:, None] * np.nan, [0.0, 1.0]),
        ValueError,
        "f returned non-finite values on the piece [0, 1] s",
    ),
    (
        "pc resolve",
        lambda: PiecewiseChebyshev.fit(lambda t, i: np.abs(t - 0.3)[:, None], [0.0, 1.0], max_nodes=64),
        ValueError,
        "the function is not resolved on the piece [0, 1] s with 64 Chebyshev nodes (last coefficients 2.5e-04 of a variation of 2.5e-01): it is not smooth there, e.g. it passes close to a singularity",
    ),
    (
        "pc t",
        lambda: PiecewiseChebyshev([[[1.0]]], [0.0, 1.0])([2.0]),
        ValueError,
        "t must lie within [0, 1] s, got 2 s",
    ),
    (
        "pc ios",
        lambda: PiecewiseChebyshev([[[1e200]]], [0.0, 1.0]).integral_of_squared(0),
        ValueError,
        "the integral of the squared derivative nu = 0 exceeds the floating-point range",
    ),
]


@pytest.mark.parametrize("name, call, exc, message", CASES, ids=[c[0] for c in CASES])
def test_refusal_message(name, call, exc, message):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        # a message ending in "..." continues with another module's words (the IK's reason): its start is checked
        pattern = f"^{re.escape(message[:-3])}" if message.endswith("...") else f"^{re.escape(message)}$"
        with pytest.raises(exc, match=pattern):
            call()


@pytest.mark.parametrize("module", [trajectory, obstacles, ppoly])
def test_public_names_exist(module):
    assert module.__all__ and all(hasattr(module, name) for name in module.__all__)


ARM = Lynxmotion(L3=0.0)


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


def _samples(t, q=None, p=None):
    n = len(t)
    q = np.zeros((n, 5)) if q is None else q
    p = np.zeros((n, 3)) if p is None else p
    return Trajectory(t=t, q=q, qd=np.zeros((n, 5)), qdd=np.zeros((n, 5)), p=p, keyframe_times=[t[0], t[-1]])


def test_to_csv_refuses_an_empty_name():
    with pytest.raises(ValueError, match=r"^path must be a file name or path, got ''"):
        _samples([0.0, 1.0]).to_csv("")


def test_straight_line_refuses_keyframes_exactly_the_minimum_length_apart():
    with pytest.raises(ValueError, match=r"^keyframes K0 and K1 are at the same position"):
        straight_line(ARM, [[0, 0, 0, 0, 0], [0, 0, trajectory.MIN_LENGTH, 0, 0]], 50.0)


def test_joint_path_names_a_first_point_out_of_reach():
    with pytest.raises(
        Unreachable, match=r"^path: the point \(900\.0, 0\.0, 200\.0\) mm at t = 0\.000 s cannot be reached$"
    ):
        trajectory.joint_path(Lynxmotion(), [[900, 0, 200, 0, 0]], [0.0])


def test_joint_path_writes_a_coordinate_of_a_million_mm_in_short():
    with pytest.raises(Unreachable, match=r"^path: the point \(1e\+06, -999999\.9, 0\.0\) mm at t = 2\.000 s cannot"):
        trajectory.joint_path(Lynxmotion(), [[400, 0, 200, 0, 0], [1e6, -999999.9, 0, 0, 0]], [1.0, 2.0])


@pytest.mark.parametrize("s", [[-1.0], [101.0], [101.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]])
def test_time_at_refuses_arc_lengths_off_the_leg_showing_five(s):
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)
    with pytest.raises(ValueError, match=rf"^s must lie within the leg \[0, 100\] mm, got {re.escape(str(s[:5]))}$"):
        law.time_at(s)


def test_a_line_back_past_the_axis_is_refused_at_its_own_change_of_shoulder():
    # the first line goes through the base axis (the shoulder changes legitimately, front to back); the second
    # comes back 1.47e-9 mm off it and changes back: the refusal names that change, which is 611 mm at 50 mm/s
    # and then 300 mm more into the path (18.22 s), not the first one's
    keys = [[-311, 0, 300, 0, 0], [300, 0, 300, 0, 0], [-311, 3e-9, 300, 0, 0]]
    with pytest.raises(Unreachable) as refused:
        straight_line(Lynxmotion(), keys, 50.0)
    found = re.search(
        r"between t = (\S+) s and (\S+) s .* passes 1\.47e-09 mm .* from the back to the front shoulder",
        str(refused.value),
    )
    assert found is not None, str(refused.value)
    assert float(found[1]) < 611 / 50 + 300 / 50 < float(found[2])


def test_a_fit_between_samples_names_where_the_path_leaves_the_workspace():
    # a vertical line 100 mm from the shoulder of an arm with L1 = 250, L2 = 400 crosses the ball of radius 150 mm
    # that the wrist cannot reach, between its two samples (dt = 10 s): the refusal comes from the fit, and the
    # time it names is at or before the line's entry into the ball, (200 - sqrt(150^2 - 100^2)) / 600 s
    arm = Lynxmotion(L1=250.0, L2=400.0, L3=0.0)
    line = straight_line(arm, [[100, 0, arm.d1 - 200, 0, 0], [100, 0, arm.d1 + 200, 0, 0]], 600.0, dt=10.0)
    assert len(line.t) == 2
    with pytest.raises(
        ValueError, match=r"^the path cannot be followed between the samples near t = (\S+) s \(piece 0\)$"
    ) as refused:
        line.peak_joint_speed()
    named = float(re.search(r"t = (\S+) s", str(refused.value))[1])
    assert 0 <= named <= (200 - math.sqrt(150**2 - 100**2)) / 600


def test_a_line_into_the_stretched_elbow_is_refused_in_the_lines_name():
    arm = Lynxmotion(L3=0.0)
    keys = [[300.0, 0.0, arm.d1, 0.0, 0.0], [600.0, 0.0, arm.d1, 0.0, 0.0]]  # full reach at t = 300 / 50 = 6 s
    with pytest.raises(
        Unreachable,
        match=r"^straight line \(constant, 50 mm/s\): at t = 6 s the end effector cannot move at the path's "
        r"rate: the arm is elbow stretched, and J qd misses the wanted velocity \[50, 0, 0\] mm/s by 50 mm/s "
        r"\(more than kin\.trajectory\.RATE_RTOL = 1e-06 of the path's speed\)$",
    ):
        straight_line(arm, keys, 50.0, dt=0.01, limits=False)


def test_a_motion_that_starts_at_minus_1e308_s_is_refused_for_its_samples_with_its_own_duration():
    # t0 = -1e308 s and a leg of 1e308 s: the clock advances (to 0 s, finite), so the refusal is the samples',
    # and the duration it names is t_end - t0 = 1e308 s
    keys = [[300.0, 0.0, 200.0, 0.0, 0.0], [300.0, 100.0, 200.0, 0.0, 0.0]]
    with pytest.raises(
        ValueError,
        match=r"^at speed 1e-306 mm/s \(accel 2e-306 mm/s\^2\) the motion lasts 1e\+308 s: this call would need "
        r"inf samples",
    ):
        straight_line(ARM, keys, 1e-306, t0=-1e308)


def test_a_trajectory_of_one_sample_has_its_keyframe_times_equal():
    assert _samples([0.0]).keyframe_times.tolist() == [0.0, 0.0]  # non-decreasing: equal times are allowed


def test_keyframe_times_that_go_back_are_refused_showing_six():
    times = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 4.5]
    with pytest.raises(
        ValueError, match=r"^keyframe_times must be non-decreasing, got \[0\.0, 1\.0, 2\.0, 3\.0, 4\.0, 5\.0\]$"
    ):
        Trajectory(
            t=np.arange(7.0),
            q=np.zeros((7, 5)),
            qd=np.zeros((7, 5)),
            qdd=np.zeros((7, 5)),
            p=np.zeros((7, 3)),
            keyframe_times=times,
        )


def test_keyframe_joints_names_the_shoulder_asked_for_in_its_refusal():
    with pytest.raises(
        Unreachable,
        match=r"^keyframe K1 cannot be reached: pose \[650, 0, 100, 0, 0\]: wrist centre is 50 mm beyond the reach "
        r"L1 \+ L2 = 600 mm of the shoulder \(distance 650 mm\) \(back shoulder\)$",
    ):
        keyframe_joints(Lynxmotion(L3=0.0), [[300, 0, 200, 0, 0], [650, 0, 100, 0, 0]], shoulder="back")


def test_a_speed_law_takes_one_time_or_a_list_and_shows_five_it_refuses():
    law = SpeedProfile(100.0, 50.0)
    assert law.s(0.5).tolist() == [25.0]
    with pytest.raises(
        ValueError, match=r"^tau must lie within the leg's duration \[0, 2\] s, got \[-1\.0, 1\.0, 1\.5, 2\.0, 0\.0\]$"
    ):
        law.s([-1.0, 1.0, 1.5, 2.0, 0.0, 0.5])


@pytest.mark.parametrize(
    "breaks, dt, span",
    [([0.0, 1e300], 1e-10, "1e\\+300"), ([-1e308, 1e308], 1.0, "inf")],  # T / dt overflows; the span itself does
)
def test_sample_times_refuses_a_span_beyond_floating_point_without_a_warning(breaks, dt, span):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=rf"^this call would need inf samples \(duration {span} s / dt {dt:g} s\)"):
            trajectory.sample_times(breaks, dt)


def test_a_trajectory_of_something_not_an_arm_names_its_type():
    with pytest.raises(ValueError, match=r"^arm must be a kin\.lynx\.Lynxmotion, got str 'arm'$"):
        straight_line("arm", TABLE2, 50.0)
