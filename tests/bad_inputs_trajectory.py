"""Bad-input entries for the trajectories: kin.trajectory, kin.obstacles and kin.ppoly (see tests/badinput.py).

Every public function, method and constructor of the three modules, with every argument.
"""

import math
import tempfile
import warnings
from pathlib import Path

import numpy as np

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
    speed_profile,
    straight_line,
)

from .badinput import Entry, finite_everywhere

ARM = Lynxmotion(L3=0.0)
Q = keyframe_joints(ARM, TABLE2)
FREE = free_motion(ARM, Q[:3], 1.0, dt=0.1)
LINE = straight_line(ARM, TABLE2[:2], 100.0, dt=0.2)
START, GOAL = np.array([500.0, 250.0, 100.0, 0, 0]), np.array([500.0, 0.0, 100.0, 0, 0])
BALL = Sphere([500.0, 125.0, 100.0], 50.0)
with warnings.catch_warnings():
    warnings.simplefilter("ignore", UserWarning)
    AVOID = avoid_sphere(ARM, START, GOAL, BALL, 100.0, Timing(40.0, dt=0.2))
PP = PiecewisePolynomial([[[0.0], [1.0], [0.5]], [[1.5], [2.0], [-1.0]]], [1.0, 2.0])
CHEB = PiecewiseChebyshev.fit(lambda t, i: np.column_stack([np.sin(t), np.cos(t)]), [0.0, 1.0, 2.5])
LAW = SpeedProfile(100.0, 50.0, "trapezoid", 100.0)
TMP = Path(tempfile.mkdtemp(prefix="kin-bad-inputs-"))


def trajectory_ok(result):
    """A Trajectory whose samples are all finite (its continuity may be math.inf)."""
    return isinstance(result, Trajectory) and all(
        bool(np.all(np.isfinite(getattr(result, f)))) for f in ("t", "q", "qd", "qdd", "p", "keyframe_times")
    )


def finite_or_inf(result):
    """A float that is finite or +inf (a squared-derivative integral), or an array of finite values."""
    return (isinstance(result, float) and (math.isfinite(result) or result == math.inf)) or finite_everywhere(result)


def _csv(path):
    return FREE.to_csv(TMP / path if isinstance(path, str) else path)


TRAJECTORY_FIELDS = dict(
    t=FREE.t,
    q=FREE.q,
    qd=FREE.qd,
    qdd=FREE.qdd,
    p=FREE.p,
    keyframe_times=FREE.keyframe_times,
    name="free",
    pd=FREE.pd,
    spline=FREE.spline,
    clearance=None,
    continuity=1,
    motion=FREE.motion,
)

ENTRIES = [
    # ---------------------------------------------------------------------------- kin.ppoly
    Entry(
        "falling_factorial",
        lambda j, r: falling_factorial(j, r),
        {"j": [0, 1, 2, 5], "r": 2},
        allowed={"j": {"empty", "zero", "huge", "wrong shape", "3-D"}},
    ),  # elementwise
    Entry(
        "PiecewisePolynomial",
        lambda coefficients, durations, t0: PiecewisePolynomial(coefficients, durations, t0),
        {"coefficients": [[[0.0], [1.0]]], "durations": [1.0], "t0": 0.0},
        allowed={"t0": {"negative", "zero", "tiny"}, "durations": {"huge", "tiny"}},
        names={"coefficients": ("durations",)},
    ),
    Entry("PiecewisePolynomial.derivative_coefficients", lambda nu: PP.derivative_coefficients(nu), {"nu": 1}),
    Entry(
        "PiecewisePolynomial.segment_of",
        lambda t: PP.segment_of(t),
        {"t": [0.5, 2.0]},
        allowed={"t": {"empty", "zero", "tiny"}},
    ),
    Entry(
        "PiecewisePolynomial.segment_values",
        lambda k, tau, nu: PP.segment_values(k, tau, nu),
        {"k": [0, 1], "tau": [0.5, 1.0], "nu": 1},
        allowed={"k": {"zero"}, "tau": {"zero", "tiny"}},
        names={"k": ("tau",), "tau": ("k",)},
    ),
    Entry(
        "PiecewisePolynomial.__call__",
        lambda t, nu: PP(t, nu),
        {"t": [0.0, 1.5, 3.0], "nu": 1},
        allowed={"t": {"empty", "zero", "tiny"}},
    ),
    Entry("PiecewisePolynomial.integral_of_squared", lambda nu: PP.integral_of_squared(nu), {"nu": 2}),
    Entry("PiecewisePolynomial.jumps", lambda nu: PP.jumps(nu), {"nu": 1}),
    Entry(
        "PiecewisePolynomial.measured_continuity",
        lambda rtol: PP.measured_continuity(rtol),
        {"rtol": 1e-10},
        allowed={"rtol": {"huge", "tiny"}},
        check=lambda r: r == 1 or r == math.inf,
    ),  # the acceleration jumps
    Entry("PiecewisePolynomial.max_abs", lambda nu: PP.max_abs(nu), {"nu": 1}),
    Entry(
        "PiecewiseChebyshev",
        lambda coefficients, breaks: PiecewiseChebyshev(coefficients, breaks),
        {"coefficients": [[[0.5], [0.5]]], "breaks": [0.0, 2.0]},
        names={"coefficients": ("breaks",)},
    ),
    Entry(
        "PiecewiseChebyshev.fit",
        lambda f, breaks, max_nodes: PiecewiseChebyshev.fit(f, breaks, max_nodes=max_nodes),
        {"f": lambda t, i: np.exp(t)[:, None], "breaks": [0.0, 1.0], "max_nodes": 64},
    ),
    Entry(
        "PiecewiseChebyshev.__call__",
        lambda t, nu: CHEB(t, nu),
        {"t": [0.0, 1.0, 2.5], "nu": 1},
        allowed={"t": {"empty", "zero", "tiny"}},
    ),
    Entry("PiecewiseChebyshev.integral_of_squared", lambda nu: CHEB.integral_of_squared(nu), {"nu": 2}),
    Entry("PiecewiseChebyshev.max_abs", lambda nu: CHEB.max_abs(nu), {"nu": 1}),
    Entry("PiecewiseChebyshev.integral_of_norm", lambda nu: CHEB.integral_of_norm(nu), {"nu": 1}),
    # ---------------------------------------------------------------------------- kin.trajectory: timing
    Entry(
        "Timing",
        lambda speed, profile, accel, dt, t0: Timing(speed, profile, accel, dt, t0),
        {"speed": 50.0, "profile": "trapezoid", "accel": 80.0, "dt": 0.05, "t0": 0.0},
        allowed={
            "accel": {"None", "huge", "tiny"},
            "t0": {"negative", "zero", "tiny", "huge"},
            "speed": {"huge", "tiny"},
            "dt": {"huge", "tiny"},
        },
    ),
    Entry(
        "Timing.law", lambda length: Timing(50.0).law(length), {"length": 100.0}, allowed={"length": {"tiny", "huge"}}
    ),
    Entry(
        "SpeedProfile",
        lambda length, speed, profile, accel: SpeedProfile(length, speed, profile, accel),
        {"length": 100.0, "speed": 50.0, "profile": "trapezoid", "accel": 80.0},
        allowed={"accel": {"None", "huge", "tiny"}, "speed": {"huge", "tiny"}, "length": {"huge", "tiny"}},
        names={"length": ("speed", "accel"), "speed": ("accel",), "accel": ("speed",)},
    ),
    Entry(
        "speed_profile",
        lambda length, speed, profile, accel: speed_profile(length, speed, profile, accel),
        {"length": 10.0, "speed": 50.0, "profile": "trapezoid", "accel": 80.0},
        allowed={"accel": {"None", "huge", "tiny"}, "speed": {"huge", "tiny"}, "length": {"huge", "tiny"}},
        names={"length": ("speed", "accel"), "speed": ("accel",), "accel": ("speed",)},
    ),
    Entry("SpeedProfile.s", lambda tau: LAW.s(tau), {"tau": [0.0, 1.0]}, allowed={"tau": {"empty", "zero", "tiny"}}),
    Entry("SpeedProfile.sd", lambda tau: LAW.sd(tau), {"tau": [0.0, 1.0]}, allowed={"tau": {"empty", "zero", "tiny"}}),
    Entry(
        "SpeedProfile.sdd", lambda tau: LAW.sdd(tau), {"tau": [0.0, 1.0]}, allowed={"tau": {"empty", "zero", "tiny"}}
    ),
    Entry(
        "SpeedProfile.time_at", lambda s: LAW.time_at(s), {"s": [0.0, 50.0]}, allowed={"s": {"empty", "zero", "tiny"}}
    ),
    Entry(
        "sample_times",
        lambda breaks, dt: sample_times(breaks, dt),
        {"breaks": [0.0, 1.0, 2.5], "dt": 0.1},
        allowed={"dt": {"huge"}},
        names={"dt": ("samples",)},
    ),
    # ---------------------------------------------------------------------------- kin.trajectory: paths
    Entry("Line", lambda start, end: Line(start, end), {"start": TABLE2[0], "end": TABLE2[1]}),
    Entry(
        "Line.pose",
        lambda s: Line(TABLE2[0], TABLE2[1]).pose(s),
        {"s": [0.0, 100.0]},
        allowed={"s": {"empty", "zero", "tiny", "huge", "negative"}},
    ),
    Entry(
        "Line.derivatives",
        lambda s, piece: Line(TABLE2[0], TABLE2[1]).derivatives(s, piece),
        {"s": [0.0, 100.0], "piece": np.array([0, 0])},
        allowed={"s": {"empty", "zero", "tiny", "huge", "negative"}, "piece": {"zero"}},
        names={"s": ("piece",)},
    ),
    Entry(
        "keyframe_joints",
        lambda arm, keyframes, limits, elbow, shoulder: keyframe_joints(
            arm, keyframes, limits=limits, elbow=elbow, shoulder=shoulder
        ),
        {"arm": ARM, "keyframes": TABLE2, "limits": True, "elbow": "up", "shoulder": "front"},
        allowed={"limits": {"True"}},
    ),
    Entry(
        "joint_path",
        lambda arm, poses, t, q0, limits, name: joint_path(arm, poses, t, q0=q0, limits=limits, name=name),
        {"arm": ARM, "poses": LINE.motion.poses(LINE.t), "t": LINE.t, "q0": Q[0], "limits": True, "name": "line"},
        allowed={"q0": {"None"}, "limits": {"True"}, "name": {"string"}},
        names={"poses": ("t",), "t": ("poses",)},
    ),
    Entry(
        "free_motion",
        lambda arm, q_keyframes, durations, kind, dt, t0, times: free_motion(
            arm, q_keyframes, durations, kind=kind, dt=dt, t0=t0, times=times
        ),
        {
            "arm": ARM,
            "q_keyframes": Q[:3],
            "durations": [1.0, 1.5],
            "kind": "quintic",
            "dt": 0.1,
            "t0": 0.0,
            "times": None,
        },
        allowed={
            "times": {"None", "zero", "tiny"},
            "t0": {"negative", "zero", "tiny"},
            "dt": {"huge"},
            "durations": {"tiny"},
        },
        names={"durations": ("duration",), "dt": ("samples",), "times": ("t",)},
        check=trajectory_ok,
    ),
    Entry(
        "straight_line",
        lambda arm, keyframes, speed, profile, accel, dt, t0, q0, limits: straight_line(
            arm, keyframes, speed, profile=profile, accel=accel, dt=dt, t0=t0, q0=q0, limits=limits
        ),
        {
            "arm": ARM,
            "keyframes": TABLE2[:3],
            "speed": 100.0,
            "profile": "trapezoid",
            "accel": 200.0,
            "dt": 0.2,
            "t0": 0.0,
            "q0": None,
            "limits": True,
        },
        allowed={
            "accel": {"None", "huge"},
            "q0": {"None"},
            "limits": {"True"},
            "t0": {"negative", "zero", "tiny"},
            "dt": {"huge"},
            "speed": {"huge"},
        },
        names={"keyframes": ("K0", "K1", "K2"), "dt": ("samples",), "speed": ("Timing",)},
        check=trajectory_ok,
    ),
    Entry(
        "follow_path",
        lambda arm, geometries, timing, q0, limits, name: follow_path(
            arm, geometries, timing, q0=q0, limits=limits, name=name
        ),
        {
            "arm": ARM,
            "geometries": [Line(TABLE2[0], TABLE2[1])],
            "timing": Timing(100.0, dt=0.2),
            "q0": None,
            "limits": True,
            "name": "line",
        },
        allowed={"q0": {"None"}, "limits": {"True"}, "name": {"string"}, "timing": {"huge"}},
        names={"timing": ("speed",)},
        check=trajectory_ok,
    ),
    # ---------------------------------------------------------------------------- kin.trajectory: the container
    Entry(
        "Trajectory",
        lambda **fields: Trajectory(**fields),
        TRAJECTORY_FIELDS,
        allowed={
            "pd": {"None"},
            "spline": {"None"},
            "clearance": {"None"},
            "motion": {"None"},
            "continuity": {"None", "inf", "huge", "negative", "zero"},
            "name": {"string"},
            "keyframe_times": {"empty"},
        },
        names={f: ("t",) for f in ("q", "qd", "qdd", "p", "pd", "keyframe_times")},
        check=trajectory_ok,
    ),
    Entry(
        "Trajectory.integral_of_squared",
        lambda nu, space: AVOID.integral_of_squared(nu, space),
        {"nu": 2, "space": "task"},
        check=finite_or_inf,
    ),
    Entry(
        "Trajectory.at",
        lambda time: FREE.at(time),
        {"time": 1.0},
        allowed={"time": {"huge", "tiny", "negative", "zero"}},
        check=lambda r: isinstance(r, int),
    ),
    Entry(
        "Trajectory.to_csv",
        lambda path: _csv(path),
        {"path": "free.csv"},
        allowed={"path": {"string"}},
        check=lambda r: r is None,
    ),
    Entry(
        "TrajectorySummary",
        lambda name, duration, path_length, peak_joint_speed, squared_jerk, continuity: TrajectorySummary(
            name, duration, path_length, peak_joint_speed, squared_jerk, continuity
        ),
        {
            "name": "line",
            "duration": 2.0,
            "path_length": 100.0,
            "peak_joint_speed": 0.3,
            "squared_jerk": math.inf,
            "continuity": 0,
        },
        allowed={
            "name": {"string"},
            "squared_jerk": {"inf", "huge", "tiny", "zero"},
            "continuity": {"inf", "huge", "negative", "zero"},
            **{f: {"huge", "tiny", "zero"} for f in ("duration", "path_length", "peak_joint_speed")},
        },
        check=lambda r: isinstance(r, TrajectorySummary),
    ),
    Entry(
        "comparison_table",
        lambda trajectories: comparison_table(trajectories),
        {"trajectories": {"free": FREE}},
        check=lambda r: isinstance(r, str),
    ),
    # ---------------------------------------------------------------------------- kin.obstacles
    Entry(
        "Sphere",
        lambda centre, radius: Sphere(centre, radius),
        {"centre": [500.0, 125.0, 100.0], "radius": 50.0},
        allowed={"radius": {"huge", "tiny"}},
    ),
    Entry(
        "Sphere.clearance",
        lambda points: BALL.clearance(points),
        {"points": [[500.0, 250.0, 100.0]]},
        allowed={"points": {"empty"}},
    ),
    Entry(
        "ClearanceReport",
        lambda **f: ClearanceReport(**f),
        {
            "sphere": BALL,
            "required": 75.0,
            "min_end": 75.0,
            "min_link": 60.0,
            "end": [75.0, 80.0],
            "links": [[70.0, 65.0, 60.0, 61.0]] * 2,
            "waypoints": [[500.0, 250.0, 100.0], [500.0, 0.0, 100.0]],
            "start": 75.0,
            "goal": 75.0,
        },
        allowed={f: {"huge", "tiny", "negative", "zero"} for f in ("required", "min_end", "min_link", "start", "goal")}
        | {"waypoints": set()},
        names={"end": ("links",), "links": ("end",)},
    ),
    Entry(
        "sphere_clearance",
        lambda points, centre, radius: sphere_clearance(points, centre, radius),
        {"points": [[500.0, 250.0, 100.0], [0.0, 0.0, 0.0]], "centre": [500.0, 125.0, 100.0], "radius": 50.0},
        allowed={"points": {"empty"}, "radius": {"huge", "tiny"}},
    ),
    Entry(
        "link_clearance",
        lambda arm, q, centre, radius: link_clearance(arm, q, centre, radius),
        {"arm": ARM, "q": Q[:2], "centre": [500.0, 125.0, 100.0], "radius": 50.0},
        allowed={"radius": {"huge", "tiny"}},
    ),
    Entry(
        "required_clearance",
        lambda start, goal, sphere, safe_distance: required_clearance(start, goal, sphere, safe_distance),
        {"start": START, "goal": GOAL, "sphere": BALL, "safe_distance": 100.0},
        allowed={"safe_distance": {"huge", "tiny", "zero"}},
        check=lambda r: math.isfinite(r),
    ),
    Entry(
        "detour_paths",
        lambda start, goal, sphere, clearance, directions: detour_paths(
            start, goal, sphere, clearance, directions=directions
        ),
        {"start": START, "goal": GOAL, "sphere": BALL, "clearance": 75.0, "directions": 8},
        allowed={"clearance": {"tiny", "zero"}},
        check=lambda r: isinstance(r, list) and len(r) > 0,
        names={"sphere": ("centre", "radius")},
    ),
    Entry(
        "avoid_sphere",
        lambda arm, start, goal, sphere, safe_distance, timing, q0, limits, directions: avoid_sphere(
            arm, start, goal, sphere, safe_distance, timing, q0=q0, limits=limits, directions=directions
        ),
        {
            "arm": ARM,
            "start": START,
            "goal": GOAL,
            "sphere": BALL,
            "safe_distance": 100.0,
            "timing": Timing(40.0, dt=0.2),
            "q0": None,
            "limits": True,
            "directions": 8,
        },
        allowed={"q0": {"None"}, "limits": {"True"}, "safe_distance": {"huge", "tiny", "zero"}, "timing": {"huge"}},
        names={
            "sphere": ("centre",),
            "timing": ("speed", "Timing"),
            "start": ("sphere", "obstacle"),
            "goal": ("sphere", "obstacle"),
        },
        check=trajectory_ok,
    ),
    # the earlier form, still accepted: centre, radius, safe distance, speed and timing keywords
    Entry(
        "avoid_sphere (earlier form)",
        lambda centre, radius, safe_distance, speed, dt: avoid_sphere(
            ARM, START, GOAL, centre, radius, safe_distance, speed, dt=dt
        ),
        {"centre": [500.0, 125.0, 100.0], "radius": 50.0, "safe_distance": 100.0, "speed": 40.0, "dt": 0.2},
        allowed={"safe_distance": {"huge", "tiny", "zero"}, "radius": {"tiny"}, "speed": {"huge"}, "dt": {"huge"}},
        names={"radius": ("start", "goal", "obstacle"), "dt": ("samples",)},
        check=trajectory_ok,
    ),
]
