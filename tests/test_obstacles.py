"""Obstacles: clearances from a sphere, the detour geometry, and plans that keep the required clearance."""

import math
import os
import time
import warnings

import numpy as np
import pytest

from kin.errors import Unreachable
from kin.lynx import Lynxmotion
from kin.obstacles import (
    MAX_DIRECTIONS,
    ClearanceReport,
    Sphere,
    avoid_sphere,
    detour_paths,
    link_clearance,
    required_clearance,
    sphere_clearance,
)
from kin.trajectory import Line, Timing, follow_path

START, GOAL = np.array([500.0, 250.0, 100.0, 0, 0]), np.array([500.0, 0.0, 100.0, 0, 0])
BALL = Sphere([500.0, 125.0, 100.0], 50.0)


@pytest.fixture(scope="module")
def arm():
    return Lynxmotion(L3=0.0)


def quiet(call, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return call(*args, **kwargs)


# ----------------------------------------------------------------------------------- the sphere and clearances


def test_sphere():
    centre, radius = BALL
    assert centre.tolist() == [500.0, 125.0, 100.0] and radius == 50.0
    assert not BALL.centre.flags.writeable
    assert repr(BALL) == "Sphere(centre=[500.0, 125.0, 100.0], radius=50)"
    np.testing.assert_allclose(BALL.clearance([[500, 250, 100], [500, 125, 100]]), [75.0, -50.0])
    for args, match in (
        (([0, 0], 1.0), "centre must have 3 entries"),
        (([0, 0, 0], 0.0), "radius must be positive"),
        (([0, 0, np.nan], 1.0), "centre must be finite"),
    ):
        with pytest.raises(ValueError, match=match):
            Sphere(*args)


def test_sphere_clearance_far_away_does_not_overflow():
    assert float(sphere_clearance([1e200, 1e200, 0.0], [0, 0, 0], 1.0)) == pytest.approx(np.sqrt(2) * 1e200)


def test_link_clearance_against_dense_points(arm, rng):
    q = rng.uniform(-np.pi, np.pi, (50, 5))
    centre, radius = np.array([200.0, -100.0, 250.0]), 40.0
    got = link_clearance(arm, q, centre, radius)
    T = arm.transforms(q)
    joints = np.concatenate([np.zeros((50, 1, 3)), T[:, [0, 2, 3, 4]][..., :3, 3]], axis=1)
    u = np.linspace(0, 1, 20001)[None, None, :, None]
    dense = joints[:, :-1, None] + u * (joints[:, 1:, None] - joints[:, :-1, None])  # (N, 4, 20001, 3)
    expected = np.linalg.norm(dense - centre, axis=-1).min(axis=-1) - radius
    np.testing.assert_allclose(got, expected, atol=1e-3)
    assert np.all(got <= expected + 1e-9)  # the exact minimum
    with pytest.raises(ValueError, match="arm must be a kin.lynx.Lynxmotion"):
        link_clearance(None, q, centre, radius)


def test_required_clearance_warns_and_refuses():
    with pytest.warns(UserWarning) as caught:
        assert required_clearance(START, GOAL, BALL, 100.0) == 75.0
    assert str(caught[0].message) == (
        "the start lies 75.0 mm from the obstacle, inside the safe distance D = 100 mm; the path keeps at least 75.0 mm"
    )
    assert required_clearance(START[:3], GOAL[:3], BALL, 20.0) == 20.0
    with pytest.raises(ValueError, match=r"the goal is inside the obstacle \(30.000 mm below its surface\)"):
        required_clearance(START, GOAL, Sphere([500, 20, 100], 50.0), 10.0)
    with pytest.raises(ValueError, match=r"start must be a position \(3,\) or a pose \(5,\)"):
        required_clearance(START[:2], GOAL, BALL, 10.0)
    with pytest.raises(ValueError, match="safe_distance must be non-negative"):
        required_clearance(START, GOAL, BALL, -1.0)
    with pytest.raises(ValueError, match="sphere must be a kin.obstacles.Sphere"):
        required_clearance(START, GOAL, "ball", 1.0)


# ----------------------------------------------------------------------------------- the detour geometry


def test_report_case_is_a_half_circle():
    (best, *others) = detour_paths(START, GOAL, BALL, 75.0)
    assert best.length == pytest.approx(125 * np.pi, rel=1e-12)  # start and goal on the inflated ball
    assert best.joints.size == 0 and not best.polynomial  # one arc, no tangent lines
    s = np.linspace(0, best.length, 2001)
    np.testing.assert_allclose(BALL.clearance(best.pose(s)[:, :3]), 75.0, atol=1e-9)
    np.testing.assert_array_equal(best.pose(np.array([0.0, best.length])), [START, GOAL])
    assert all(p.length >= best.length for p in others)


def test_detour_is_shortest_and_tangent(rng):
    for _ in range(30):
        A = np.concatenate([rng.uniform(-300, 300, 3), rng.uniform(-1, 1, 2)])
        B = np.concatenate([rng.uniform(-300, 300, 3), rng.uniform(-1, 1, 2)])
        c = A[:3] + rng.uniform(0.3, 0.7) * (B[:3] - A[:3]) + rng.normal(0, 10, 3)
        R = rng.uniform(10, 0.3 * min(np.linalg.norm(c - A[:3]), np.linalg.norm(c - B[:3])))
        need = rng.uniform(0, 0.5) * min(np.linalg.norm(c - A[:3]), np.linalg.norm(c - B[:3])) - 0.5 * R
        need = max(need, 0.0)
        ball = Sphere(c, R)
        paths = detour_paths(A, B, ball, need, directions=36)
        best = paths[0]
        if isinstance(best, Line):
            continue
        rho = R + need
        # in the plane through the centre (the geodesic): tangent, arc, tangent, computed independently
        dA, dB, dAB = np.linalg.norm(c - A[:3]), np.linalg.norm(c - B[:3]), np.linalg.norm(B[:3] - A[:3])
        angle = np.arccos(np.clip((dA**2 + dB**2 - dAB**2) / (2 * dA * dB), -1, 1))
        geodesic = (
            np.sqrt(dA**2 - rho**2)
            + np.sqrt(dB**2 - rho**2)
            + rho * (angle - np.arccos(rho / dA) - np.arccos(rho / dB))
        )
        assert best.length >= geodesic * (1 - 1e-9)
        assert best.length <= geodesic * (1 + 0.02)  # 36 planes: within 2% of the geodesic
        s = np.linspace(0, best.length, 4001)
        pose = best.pose(s)
        assert BALL is not ball and ball.clearance(pose[:, :3]).min() >= need - 1e-9
        np.testing.assert_allclose(pose[[0, -1]], [A, B], atol=1e-9)
        np.testing.assert_allclose(np.linalg.norm(np.diff(pose[:, :3], axis=0), axis=1).sum(), best.length, rtol=1e-6)
        # tangent-continuous: the unit tangent is the same either side of every joint, the curvature is not
        for j, sj in enumerate(best.joints):
            left = best.derivatives(np.array([sj]), np.array([j]))[0]
            right = best.derivatives(np.array([sj]), np.array([j + 1]))[0]
            np.testing.assert_allclose(left[0], right[0], atol=1e-9)
            assert abs(np.linalg.norm(left[1, :3]) - np.linalg.norm(right[1, :3])) == pytest.approx(1 / rho, rel=1e-9)


def test_detour_derivatives_against_finite_differences(rng):
    path = detour_paths([450.0, -150, 150, 0.2, 0], [300.0, 300, 250, -0.1, 0.3], Sphere([380, 70, 210], 40.0), 30.0)[0]
    h, h2 = 1e-4, 1e-3
    for piece, (a, length) in enumerate(zip(np.concatenate([[0.0], path.joints]), path.lengths)):
        s = a + rng.uniform(0.1, 0.9, 5) * length
        on = np.full(5, piece)
        d = path.derivatives(s, on)
        np.testing.assert_allclose(d[:, 0], (path.pose(s + h) - path.pose(s - h)) / (2 * h), atol=1e-7)
        np.testing.assert_allclose(
            d[:, 1], (path.pose(s + h2) - 2 * path.pose(s) + path.pose(s - h2)) / h2**2, atol=1e-4
        )
        for k in (2, 3):  # each derivative the derivative of the one before
            fd = (path.derivatives(s + h, on)[:, k - 1] - path.derivatives(s - h, on)[:, k - 1]) / (2 * h)
            np.testing.assert_allclose(d[:, k], fd, atol=1e-9)


def test_detour_paths_clear_segment_and_errors():
    far = Sphere([0.0, 0.0, 900.0], 10.0)
    (only,) = detour_paths(START, GOAL, far, 5.0)
    assert isinstance(only, Line) and only.length == 250.0
    with pytest.raises(ValueError, match="clearance 80 mm is more than the start keeps"):
        detour_paths(START, GOAL, BALL, 80.0)
    with pytest.raises(ValueError, match="same position"):
        detour_paths(START, START, BALL, 10.0)
    with pytest.raises(ValueError, match=f"directions must be <= {MAX_DIRECTIONS}"):
        detour_paths(START, GOAL, BALL, 10.0, directions=10**7)
    with pytest.raises(ValueError, match="directions must be >= 1"):
        detour_paths(START, GOAL, BALL, 10.0, directions=0)


def test_detour_round_a_centre_on_the_vertical_line():
    A, B = np.array([400.0, 0, -100, 0, 0]), np.array([400.0, 0, 400, 0, 0])
    paths = detour_paths(A, B, Sphere([400.0, 0, 150], 50.0), 20.0, directions=4)
    assert len(paths) == 4
    np.testing.assert_allclose([p.length for p in paths], paths[0].length, rtol=1e-12)  # symmetric


# ----------------------------------------------------------------------------------- avoid_sphere


@pytest.mark.parametrize("seed", range(8))
def test_avoidance_keeps_the_clearance(seed):
    rng = np.random.default_rng(seed)
    arm = Lynxmotion()
    A, B = np.array([450.0, -150, 150, 0, 0]), np.array([300.0, 300, 250, 0, 0])
    c = A[:3] + rng.uniform(0.3, 0.7) * (B[:3] - A[:3]) + rng.normal(0, 15, 3)
    R, D = rng.uniform(20, 60), rng.uniform(10, 80)
    plan = quiet(avoid_sphere, arm, A, B, Sphere(c, R), D, Timing(60.0, dt=0.02))
    need = min(D, sphere_clearance(A[:3], c, R), sphere_clearance(B[:3], c, R))
    assert np.isclose(plan.clearance.required, need)
    assert sphere_clearance(plan.p, c, R).min() >= need - 1e-6
    assert plan.clearance.min_end >= need - 1e-6
    assert link_clearance(arm, plan.q, c, R).min() >= 0
    np.testing.assert_allclose(plan.p[[0, -1]], [A[:3], B[:3]], atol=1e-9)
    # the tangent points are samples, exactly on the inflated ball
    for point in plan.clearance.waypoints[1:-1]:
        i = np.argmin(np.linalg.norm(plan.p - point, axis=1))
        assert np.linalg.norm(plan.p[i] - point) < 1e-9
        assert sphere_clearance(point, c, R) == pytest.approx(need, abs=1e-9)


def test_report_case(arm):
    with pytest.warns(UserWarning) as caught:
        plan = avoid_sphere(arm, START, GOAL, BALL, 100.0, Timing(20.0))
    assert [str(w.message).split(",")[0] for w in caught] == [
        "the start lies 75.0 mm from the obstacle",
        "the goal lies 75.0 mm from the obstacle",
    ]
    report = plan.clearance
    assert isinstance(report, ClearanceReport) and report.sphere is BALL
    assert report.required == 75.0 and report.min_end >= 75.0 - 1e-9 and report.min_link > 60
    assert (report.start, report.goal) == pytest.approx((75.0, 75.0))
    assert plan.path_length() == pytest.approx(125 * np.pi, rel=1e-12)
    assert plan.duration == pytest.approx(125 * np.pi / 20.0, rel=1e-12)
    assert plan.continuity == math.inf  # one arc at constant speed: smooth
    assert plan.squared_jerk() < math.inf
    np.testing.assert_allclose(np.linalg.norm(plan.pd, axis=1), 20.0, rtol=1e-12)


def test_report_case_figures_do_not_depend_on_dt(arm):
    values = []
    for dt in (0.2, 0.05, 0.01):
        plan = quiet(avoid_sphere, arm, START, GOAL, BALL, 100.0, Timing(20.0, dt=dt))
        values.append(
            [
                plan.squared_jerk(),
                plan.integral_of_squared(2),
                plan.integral_of_squared(4, "task"),
                plan.peak_joint_speed(),
            ]
        )
    np.testing.assert_allclose(values[1:], [values[0]] * 2, rtol=1e-7)
    # uniform circular motion of radius 125 mm at 20 mm/s: |p''''|^2 = r^2 (v / r)^8, constant
    assert values[0][2] == pytest.approx(125.0**2 * (20.0 / 125.0) ** 8 * 125 * np.pi / 20.0, rel=1e-7)


def test_detour_with_tangents_is_C1(arm):
    # the start and goal farther out than the required clearance: tangent lines, an arc, tangent lines
    A, B = np.array([500.0, 290.0, 100.0, 0, 0]), np.array([480.0, -60.0, 100.0, 0, 0])
    plan = quiet(avoid_sphere, arm, A, B, BALL, 30.0, Timing(25.0, dt=0.1))
    assert len(plan.clearance.waypoints) == 4
    assert plan.continuity == 1  # the acceleration jumps where a line meets the arc
    assert plan.squared_jerk() == math.inf and plan.integral_of_squared(2) < math.inf
    # the velocity does not jump at the tangent points (the breaks inside the motion); the acceleration does
    inner = plan.motion.breaks[1:-1]
    assert len(inner) == 2
    for tb in inner:
        before, after = plan.motion.pose_rates(np.array([tb - 1e-9, tb]))
        np.testing.assert_allclose(after, before, atol=1e-6)
        i = plan.at(tb)
        assert plan.t[i] == tb and np.linalg.norm(plan.qdd[i] - plan.qdd[i - 1]) > 1e-4
    trap = quiet(avoid_sphere, arm, A, B, BALL, 30.0, Timing(25.0, "trapezoid", dt=0.1))
    assert trap.continuity == 1


def test_clear_path_is_a_straight_line(arm):
    plan = avoid_sphere(arm, START, GOAL, Sphere([0.0, 0.0, 900.0], 10.0), 5.0, 50.0)
    assert plan.continuity == math.inf and plan.path_length() == 250.0
    assert plan.clearance.waypoints.shape == (2, 3)


def test_earlier_form_is_still_accepted(arm):
    new = quiet(avoid_sphere, arm, START, GOAL, BALL, 100.0, Timing(20.0, dt=0.1))
    old = quiet(avoid_sphere, arm, START, GOAL, [500, 125, 100], 50.0, 100.0, 20.0, dt=0.1)
    pair = quiet(avoid_sphere, arm, START, GOAL, ([500, 125, 100], 50.0), 100.0, 20.0)
    np.testing.assert_array_equal(new.q, old.q)
    assert pair.clearance.sphere.radius == 50.0
    with pytest.raises(ValueError, match="only for the earlier form"):
        avoid_sphere(arm, START, GOAL, BALL, 100.0, 20.0, dt=0.1)
    with pytest.raises(ValueError, match="got extra arguments"):
        avoid_sphere(arm, START, GOAL, [500, 125, 100], 50.0, 100.0, 20.0, 3.0)
    with pytest.raises(ValueError, match="got extra arguments"):
        avoid_sphere(arm, START, GOAL, [500, 125, 100], 50.0, 100.0, 20.0, colour="red")
    with pytest.raises(ValueError, match="timing must be a kin.trajectory.Timing"):
        avoid_sphere(arm, START, GOAL, BALL, 100.0)


def test_avoidance_errors(arm):
    with pytest.raises(ValueError, match="goal is inside the obstacle"):
        avoid_sphere(arm, START, GOAL, Sphere([500, 10, 100], 50.0), 10.0, 20.0)
    with (
        pytest.raises(
            ValueError,
            match=r"no plan: none of the detours round the sphere \(R = 50 mm, keeping "
            r"100 mm with safe_distance D = 100 mm\)",
        ),
        warnings.catch_warnings(),
    ):
        warnings.simplefilter("ignore", UserWarning)
        # a sphere round the shoulder: the end effector keeps clear, the upper arm cannot
        avoid_sphere(arm, [300, 300, 100, 0, 0], [300, -300, 100, 0, 0], Sphere([0, 0, 100], 50.0), 100.0, 20.0)
    with pytest.raises(ValueError, match="same position"):
        avoid_sphere(arm, START, START, Sphere([0, 0, 0], 10.0), 5.0, 5.0)
    with pytest.raises(ValueError, match="arm must be a kin.lynx.Lynxmotion"):
        avoid_sphere("arm", START, GOAL, BALL, 5.0, 5.0)
    start = time.perf_counter()
    with pytest.raises(ValueError, match="directions must be <= 360"):
        avoid_sphere(arm, START, GOAL, BALL, 5.0, 5.0, directions=10**7)
    assert time.perf_counter() - start < 1.0


@pytest.mark.parametrize(
    "change, match",
    [
        (dict(sphere=(1, 2)), "sphere must be a kin.obstacles.Sphere"),
        (dict(required=math.nan), "required must be"),
        (dict(end=[]), "same number of samples"),
        (dict(links=[[1, 2, 3]]), "4 entries"),
        (dict(waypoints=[[1, 2]]), "3 entries"),
    ],
)
def test_clearance_report_checks(change, match):
    fields = dict(
        sphere=BALL,
        required=1.0,
        min_end=1.0,
        min_link=1.0,
        end=[1.0],
        links=[[1, 1, 1, 1]],
        waypoints=[[0, 0, 0]],
        start=1.0,
        goal=1.0,
    )
    with pytest.raises(ValueError, match=match):
        ClearanceReport(**(fields | change))


def test_detours_out_of_reach_are_skipped(arm):
    # the shortest detours go round the far side of the sphere, beyond the arm's reach of 600 mm
    A, B, ball = np.array([560.0, -100, 100, 0, 0]), np.array([560.0, 100, 100, 0, 0]), Sphere([545.0, 0, 100], 60.0)
    paths = detour_paths(A, B, ball, 10.0, directions=8)
    far = [p for p in paths if np.hypot(*p.pose(np.array([p.length / 2]))[0, :2]) > 600]
    assert len(far) == 3 and all(p is q for p, q in zip(far, paths))
    plan = quiet(avoid_sphere, arm, A, B, ball, 10.0, Timing(50.0, dt=0.1), directions=8)
    assert plan.path_length() == pytest.approx(paths[3].length, rel=1e-12)
    assert plan.p[:, 2].max() > 160  # over the top instead


def test_default_directions_and_the_largest(arm):
    assert len(detour_paths(START, GOAL, BALL, 75.0)) == 24  # every plane cuts the inflated ball
    assert len(detour_paths(START, GOAL, BALL, 75.0, directions=MAX_DIRECTIONS)) == 360


def test_a_segment_just_inside_the_inflated_ball_is_detoured():
    A, B = np.array([0.0, -100, 0, 0, 0]), np.array([0.0, 100, 0, 0, 0])
    inside = detour_paths(A, B, Sphere([29.5, 0, 0], 20.0), 10.0)  # passes 0.5 mm inside R + 10 mm
    assert not isinstance(inside[0], Line) and inside[0].length > 200.0
    touching = detour_paths(A, B, Sphere([30.0, 0, 0], 20.0), 10.0)  # exactly tangent: clear
    assert isinstance(touching[0], Line)


def _report(**changes):
    fields = dict(
        sphere=Sphere([0, 0, 0], 1.0),
        required=2.0,
        min_end=2.5,
        min_link=3.0,
        end=[2.5, 3.0],
        links=[[3, 3, 3, 3]] * 2,
        waypoints=[[3, 0, 0], [4, 0, 0]],
        start=2.0,
        goal=3.0,
    )
    fields.update(changes)
    return ClearanceReport(**fields)


def test_clearance_report_holds_float_arrays():
    r = _report()
    assert isinstance(r.end, np.ndarray) and r.end.dtype == float and r.end.tolist() == [2.5, 3.0]
    assert isinstance(r.links, np.ndarray) and r.links.shape == (2, 4) and r.links.dtype == float
    assert isinstance(r.waypoints, np.ndarray) and r.waypoints.tolist() == [[3.0, 0.0, 0.0], [4.0, 0.0, 0.0]]
    assert isinstance(r.required, float) and r.required == 2.0


@pytest.mark.parametrize(
    "changes, match",
    [
        (dict(sphere=([0, 0, 0], 1.0)), r"sphere must be a kin\.obstacles\.Sphere, got \("),
        (dict(required=float("nan")), r"required must be a finite number \(mm\), got nan"),
        (dict(min_end=None), r"min_end must be a finite number \(mm\)"),
        (dict(min_link="x"), r"min_link must be a finite number \(mm\)"),
        (dict(start=float("inf")), r"start must be a finite number \(mm\)"),
        (dict(goal=True), r"goal must be a finite number \(mm\)"),
        (dict(end=[[2.5, 3.0]]), r"end must have 1 dimension\(s\)"),
        (dict(end=[np.nan, 3.0]), r"end must be finite"),
        (dict(links=[[[3, 3, 3, 3]] * 2]), r"links must have 2 dimension\(s\), got shape \(1, 2, 4\)"),
        (dict(links=[[3, 3, 3]] * 2), r"links must have 4 entries along its last axis"),
        (
            dict(end=[], links=np.zeros((0, 4))),
            r"end and links must have the same number of samples \(>= 1\), got 0 and 0",
        ),
        (dict(links=[[3, 3, 3, 3]] * 3), r"same number of samples \(>= 1\), got 2 and 3"),
        (dict(waypoints=[[3, 0], [4, 0]]), r"waypoints must have 3 entries along its last axis"),
        (dict(waypoints=[3, 0, 0]), r"waypoints must have 2 dimension\(s\)"),
    ],
)
def test_clearance_report_refuses(changes, match):
    with pytest.raises(ValueError, match=match):
        _report(**changes)


def test_sphere_centre_is_a_read_only_copy():
    given = np.array([1.0, 2.0, 3.0])
    ball = Sphere(given, 2.0)
    given[0] = 99.0  # the caller's array may change: the sphere does not
    assert ball.centre.tolist() == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match="read-only"):
        ball.centre[0] = 5.0


def test_sphere_refuses_a_centre_of_several_points():
    with pytest.raises(ValueError, match=r"centre must have 1 dimension\(s\), got shape \(1, 3\)"):
        Sphere([[0.0, 0.0, 0.0]], 1.0)


BALL_AT_ORIGIN = Sphere([0.0, 0.0, 0.0], 10.0)


def _at(clearance):
    """A point on the x axis this far from BALL_AT_ORIGIN's surface (mm)."""
    return [10.0 + clearance, 0.0, 0.0]


@pytest.mark.parametrize(
    "start, goal, expected", [(20.0, 50.0, 20.0), (50.0, 20.0, 20.0), (0.0, 50.0, 0.0), (0.5, 50.0, 0.5)]
)
def test_required_clearance_is_the_least_of_d_start_and_goal(start, goal, expected):
    with pytest.warns(
        UserWarning,
        match=rf"lies {min(start, goal):.1f} mm from the obstacle, inside the safe "
        rf"distance D = 30 mm; the path keeps at least {expected:.1f} mm",
    ):
        assert required_clearance(_at(start), [-(10.0 + goal), 0, 0], BALL_AT_ORIGIN, 30.0) == expected


def test_required_clearance_does_not_warn_at_exactly_d():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert required_clearance(_at(100.0), [-110.0, 0, 0], BALL_AT_ORIGIN, 100.0) == 100.0


@pytest.mark.skipif("MUTANT_UNDER_TEST" in os.environ, reason="mutmut's trampolines add a frame to every call")
def test_avoid_sphere_warns_at_the_callers_line():
    from kin.lynx import Lynxmotion
    from kin.obstacles import avoid_sphere
    from kin.trajectory import Timing

    with pytest.warns(UserWarning, match="inside the safe distance") as record:
        avoid_sphere(
            Lynxmotion(L3=0.0),
            [500, 250, 100, 0, 0],
            [500, 0, 100, 0, 0],
            Sphere([500, 125, 100], 50.0),
            100.0,
            Timing(20.0),
        )
    assert {w.filename for w in record} == {__file__}


def test_detour_interpolates_the_wrist_angles_along_its_length():
    from kin.obstacles import detour_paths

    start, goal = [500, 250, 100, 0.3, -0.2], [500, 0, 100, 0.1, 0.4]
    path = detour_paths(start, goal, Sphere([500, 125, 100], 50.0), 75.0)[0]
    poses = path.pose(np.array([0.0, path.length / 4, path.length]))
    np.testing.assert_allclose(poses[:, 3:], [[0.3, -0.2], [0.25, -0.05], [0.1, 0.4]], rtol=0, atol=1e-12)
    np.testing.assert_allclose(poses[[0, 2], :3], [[500, 250, 100], [500, 0, 100]], rtol=0, atol=1e-9)


_S, _G = np.array([500.0, 250.0, 100.0, 0, 0]), np.array([500.0, 0.0, 100.0, 0, 0])


_BALL = Sphere([500.0, 125.0, 100.0], 50.0)


def _calls():
    from kin import Lynxmotion
    from kin.obstacles import avoid_sphere, detour_paths, link_clearance, sphere_clearance
    from kin.trajectory import Timing

    arm = Lynxmotion()
    return [
        (
            lambda: sphere_clearance([0, 0, 0], [[0, 0, 0]], 1.0),
            r"centre must have 1 dimension\(s\), got shape \(1, 3\)",
        ),
        (
            lambda: link_clearance(arm, np.zeros((2, 2, 5)), [0, 0, 0], 1.0),
            r"q must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)",
        ),
        (lambda: detour_paths(_S, _G[None], _BALL, 10.0), r"goal must have 1 dimension\(s\), got shape \(1, 5\)"),
        (lambda: detour_paths(_S[None], _G, _BALL, 10.0), r"start must have 1 dimension\(s\), got shape \(1, 5\)"),
        (
            lambda: avoid_sphere(arm, _S, _S, _BALL, 100.0, Timing(40.0)),
            r"start and goal are at the same position: there is nothing to plan",
        ),
        (
            lambda: avoid_sphere(arm, _S, _G[None], _BALL, 100.0, Timing(40.0)),
            r"goal must have 1 dimension\(s\), got shape \(1, 5\)",
        ),
        (
            lambda: avoid_sphere(arm, _S, _G, _BALL, 100.0, Timing(40.0), directions=0),
            r"directions must be >= 1, got 0",
        ),
        (
            lambda: avoid_sphere(arm, _S, _G, _BALL, -1.0, Timing(40.0)),
            r"safe_distance must be non-negative, got -1 mm",
        ),
    ]


@pytest.mark.parametrize("k", range(8))
def test_obstacle_arguments_are_checked_where_they_enter(k):
    call, match = _calls()[k]
    with pytest.raises(ValueError, match=match):
        call()


def test_the_earlier_form_takes_the_timing_keywords():
    # avoid_sphere(arm, start, goal, centre, radius, safe_distance, speed, profile=..., accel=..., dt=...)
    from kin import Lynxmotion
    from kin.obstacles import avoid_sphere
    from kin.trajectory import Timing

    arm = Lynxmotion()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        old = avoid_sphere(
            arm, _S, _G, _BALL.centre, 50.0, 100.0, 40.0, profile="trapezoid", accel=100.0, dt=0.2, t0=5.0
        )
        new = avoid_sphere(arm, _S, _G, _BALL, 100.0, Timing(40.0, "trapezoid", accel=100.0, dt=0.2, t0=5.0))
    assert old.t[0] == 5.0
    assert old.continuity == new.continuity == 1  # the trapezoid's acceleration jumps
    np.testing.assert_allclose(old.p, new.p, rtol=0, atol=1e-12)
    np.testing.assert_allclose(old.t, new.t, rtol=0, atol=1e-12)


def test_a_link_of_zero_length_is_a_point():
    # with L3 = 0 the wrist offset is a point: its clearance is the distance of that point, not 0 / 0
    from kin import Lynxmotion
    from kin.obstacles import link_clearance

    arm = Lynxmotion(L3=0.0)
    q = np.array([0.3, 0.8, -0.7, 0.2, 0.1])
    end = arm.fk(q)[:3]
    centre = end + [30.0, 40.0, 0.0]  # 50 mm from the end of the chain
    clearance = link_clearance(arm, q, centre, 20.0)
    assert clearance.shape == (1, 4)
    assert clearance[0, 3] == pytest.approx(30.0, abs=1e-9)


def test_a_plan_is_named_and_keeps_to_the_joint_ranges_unless_told_not_to():
    # theta1 of the start, atan(250 / 500) = 0.46 rad, is outside (-0.2, 0.3): the start itself is refused
    narrow = Lynxmotion(L3=0.0, limits=((-0.2, 0.3),) + ((-math.pi, math.pi),) * 4)
    with pytest.raises(Unreachable, match=r"keyframe K0 cannot be reached: pose \[500, 250, 100, 0, 0\] is reachable"):
        quiet(avoid_sphere, narrow, START, GOAL, BALL, 100.0, Timing(40.0))
    plan = quiet(avoid_sphere, narrow, START, GOAL, BALL, 100.0, Timing(40.0), limits=False)
    assert plan.name == "sphere avoidance"
    assert plan.q[0, 0] == pytest.approx(math.atan2(250.0, 500.0), abs=1e-9)


def test_no_plan_says_why_each_detour_failed(arm):
    # the one plane tried goes round the far side of the sphere, beyond the arm's reach of 600 mm
    A, B, ball = np.array([560.0, -100, 100, 0, 0]), np.array([560.0, 100, 100, 0, 0]), Sphere([545.0, 0, 100], 60.0)
    with pytest.raises(
        ValueError, match=r"by the arm \(sphere avoidance: the point \([^)]+\) mm at t = [0-9.]+ s cannot be reached\)$"
    ):
        quiet(avoid_sphere, arm, A, B, ball, 10.0, Timing(50.0, dt=0.1), directions=1)
    # a sphere round the shoulder: the upper arm passes through its centre, 50 mm below its surface
    with pytest.raises(ValueError, match=r"by the arm \(a link passes 50\.0 mm inside the sphere\)$"):
        quiet(avoid_sphere, arm, [300, 300, 100, 0, 0], [300, -300, 100, 0, 0], Sphere([0, 0, 100], 50.0), 100.0, 20.0)


def test_a_link_may_come_as_close_as_the_end_effector():
    # with L3 = 0 the wrist link is the end effector's point: on the arc it keeps exactly D = 0.5 mm
    plan = avoid_sphere(Lynxmotion(L3=0.0), START, GOAL, BALL, 0.5, Timing(40.0))
    assert plan.clearance.min_link == pytest.approx(0.5, abs=1e-9)
    assert plan.clearance.min_end == pytest.approx(0.5, abs=1e-9)


@pytest.mark.parametrize(
    "directions, match", [(0, "directions must be >= 1, got 0"), (361, "directions must be <= 360")]
)
def test_directions_are_checked_before_the_keyframes(arm, directions, match):
    far = [900.0, 250.0, 100.0, 0, 0]  # beyond the arm's reach
    with pytest.raises(ValueError, match=match):
        avoid_sphere(arm, far, GOAL, BALL, 100.0, Timing(40.0), directions=directions)


def test_start_and_goal_are_single_poses(arm):
    with pytest.raises(ValueError, match=r"start must have 1 dimension\(s\), got shape \(1, 5\)"):
        avoid_sphere(arm, [START], GOAL, BALL, 100.0, Timing(40.0))


def test_no_plan_names_three_of_the_reasons():
    # theta2 kept within 0.02 rad of the ends' value: every detour leaves that range somewhere else
    arm = Lynxmotion(L3=0.0)
    A, B, ball = np.array([560.0, -100, 100, 0, 0]), np.array([560.0, 100, 100, 0, 0]), Sphere([545.0, 0, 100], 60.0)
    t2 = float(arm.ik(A)[1])
    full = (0.0, 2 * math.pi)
    narrow = Lynxmotion(L3=0.0, limits=(full, (t2 - 0.02, t2 + 0.02), full, full, (-math.inf, math.inf)))
    with pytest.raises(ValueError, match="no plan") as caught:
        quiet(avoid_sphere, narrow, A, B, ball, 10.0, Timing(50.0, dt=0.1))
    reasons = str(caught.value).split("can be followed by the arm (", 1)[1].removesuffix(")").split("; ")
    assert len(reasons) == 3 and len(set(reasons)) == 3
    assert all(r.startswith("sphere avoidance: the point") for r in reasons)
    assert reasons == sorted(reasons)


@pytest.mark.parametrize(
    "start, timing, match",
    [
        ([900.0, 250.0, 100.0, 0, 0], -1.0, "speed must be positive, got -1 mm/s"),  # before the keyframes
        ([500.0, 125.0, 100.0, 0, 0], 40.0, "same position"),  # before the start's clearance: it is inside
    ],
)
def test_the_timing_and_a_start_at_the_goal_are_refused_first(arm, start, timing, match):
    goal = [500.0, 125.0, 100.0, 0, 0] if match == "same position" else GOAL
    with pytest.raises(ValueError, match=match):
        avoid_sphere(arm, start, goal, BALL, 100.0, timing)


def test_the_earlier_form_takes_the_speed_as_a_keyword(arm):
    old = quiet(avoid_sphere, arm, _S, _G, _BALL.centre, 50.0, 100.0, speed=40.0, dt=0.2)
    new = quiet(avoid_sphere, arm, _S, _G, _BALL, 100.0, Timing(40.0, dt=0.2))
    np.testing.assert_allclose(old.p, new.p, rtol=0, atol=1e-12)
    np.testing.assert_allclose(old.t, new.t, rtol=0, atol=1e-12)


def test_every_detour_runs_on_the_inflated_ball_where_its_plane_cuts_it():
    # the segment passes 99.9999 mm from the centre, inside rho = 100 mm: the planes at a quarter turn
    # cut the ball 99.9999 mm off its centre, in a circle of radius 0.14 mm; the arc of each detour lies on
    # the circle its plane cuts from the inflated ball, so it keeps exactly the clearance asked for
    A, B = np.array([300.0, -150, 100, 0, 0]), np.array([300.0, 150, 100, 0, 0])
    ball = Sphere([300.0 + 99.9999, 0, 100], 60.0)
    paths = detour_paths(A, B, ball, 40.0, directions=4)
    assert len(paths) == 4
    for path in paths:
        (j,) = [k for k, kind in enumerate(path.kinds) if kind == "arc"]
        s = path.starts[j] + path.lengths[j] * np.array([0.0, 0.25, 0.5, 0.75, 1.0])
        np.testing.assert_allclose(ball.clearance(path.pose(s)[:, :3]), 40.0, rtol=0, atol=1e-9)
        assert ball.clearance(path.pose(np.linspace(0, path.length, 2001))[:, :3]).min() >= 40.0 - 1e-9


@pytest.mark.parametrize(
    "centre, R, need, on_ball, other",
    [
        (
            [-68.10731340036313, 115.37148137136171, -78.72206828334201],
            41.744852263645605,
            6.702084862358237,
            [-84.3272343746953, 72.00611734150726, -92.98618700955834],
            [-102.16397526623413, 275.2808760562503, 45.680356144214485],
        ),
        (
            [127.8506876477108, 73.31476240130286, 114.83877662192043],
            23.413138131409468,
            40.1182080567265,
            [106.24003827486298, 111.20410342821197, 68.64776430667459],
            [124.34498185752452, -144.88027425785248, 59.99083455507796],
        ),
    ],
)
def test_a_detour_from_or_to_a_point_on_the_inflated_ball(centre, R, need, on_ball, other):
    # required_clearance's min(D, start's, goal's): an end keeps exactly the clearance, so it lies on the
    # inflated ball, and r / dA of its tangent can round to just above 1
    ball = Sphere(centre, R)
    assert ball.clearance(on_ball) == pytest.approx(need, abs=1e-9)
    for A, B in ((on_ball, other), (other, on_ball)):
        A5, B5 = np.r_[A, 0.0, 0.0], np.r_[B, 0.0, 0.0]
        paths = detour_paths(A5, B5, ball, need, directions=12)
        assert len(paths) == 12
        for path in paths:
            assert path.length > np.linalg.norm(B5[:3] - A5[:3])
            pose = path.pose(np.linspace(0, path.length, 2001))
            np.testing.assert_allclose(pose[[0, -1]], [A5, B5], rtol=0, atol=1e-9)
            assert np.all(np.isfinite(pose)) and ball.clearance(pose[:, :3]).min() >= need - 1e-9


def test_detour_paths_names_the_point_too_far_and_the_end_too_close():
    far, origin = 2e100, [0.0, 0.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"^goal must lie within 1e\+100 mm of the origin"):
        detour_paths(origin, [far, 0, 0, 0, 0], BALL, 10.0)
    with pytest.raises(ValueError, match=r"^sphere centre must lie within 1e\+100 mm of the origin"):
        detour_paths(origin, GOAL, Sphere([far, 0, 0], 1.0), 10.0)
    with pytest.raises(ValueError, match=r"clearance 30 mm is more than the goal keeps \(-25 mm from the sphere\)"):
        detour_paths(START, [500.0, 100.0, 100.0, 0, 0], BALL, 30.0)


def test_detour_paths_limits_are_inclusive():
    (line,) = detour_paths([0.0] * 5, [1e100, 0, 0, 0, 0], BALL, 10.0)  # a coordinate of exactly MAX_LENGTH
    assert isinstance(line, Line) and line.length == 1e100
    with pytest.raises(ValueError, match="start and goal are at the same position"):  # exactly MIN_LENGTH apart
        detour_paths([0.0] * 5, [1e-9, 0, 0, 0, 0], BALL, 10.0)


@pytest.mark.parametrize("centre", [[-5.0, 9.0, 0.0], [105.0, 9.0, 0.0]])
def test_a_segment_whose_line_alone_meets_the_inflated_ball_is_kept(centre):
    # the line through start and goal passes 9 mm from the centre, but behind the start or beyond the goal:
    # the segment itself keeps 10.3 mm > rho = 10 mm
    (only,) = detour_paths([0.0] * 5, [100.0, 0, 0, 0, 0], Sphere(centre, 5.0), 5.0)
    assert isinstance(only, Line)


def test_a_segment_that_dips_into_the_ball_just_after_its_start_is_detoured():
    # the start is on the inflated ball (rho = 10 mm), the centre 0.5 mm along the segment from it: the
    # segment passes sqrt(100 - 0.25) mm = 9.987 mm from the centre, inside rho
    ball = Sphere([0.5, math.sqrt(100.0 - 0.25), 0.0], 5.0)
    paths = detour_paths([0.0] * 5, [100.0, 0, 0, 0, 0], ball, 5.0, directions=4)
    assert len(paths) == 4 and not any(isinstance(p, Line) for p in paths)
    for path in paths:
        assert ball.clearance(path.pose(np.linspace(0, path.length, 4001))[:, :3]).min() >= 5.0 - 1e-9


@pytest.mark.parametrize(
    "start, goal, centre, R, need, middle",
    [
        # a line through the centre, not vertical: the first plane is horizontal (u x z), towards the base
        ([500.0, 250, 100], [500.0, 0, 100], [500.0, 125, 100], 50.0, 75.0, [375.0, 125, 100]),
        # the same along x: u x z is -y
        ([400.0, 100, 100], [600.0, 100, 100], [500.0, 100, 100], 30.0, 20.0, [500.0, 50, 100]),
        # a line 20 mm off the centre: the first plane holds the centre, the path on the near side
        ([500.0, 250, 100], [500.0, 0, 100], [520.0, 125, 100], 50.0, 25.0, [445.0, 125, 100]),
        # a vertical line through the centre: the first plane is u x x
        ([400.0, 0, -100], [400.0, 0, 400], [400.0, 0, 150], 50.0, 20.0, [400.0, 70, 150]),
    ],
)
def test_the_first_detour_plane(start, goal, centre, R, need, middle):
    (path,) = detour_paths(np.r_[start, 0, 0], np.r_[goal, 0, 0], Sphere(centre, R), need, directions=1)
    np.testing.assert_allclose(path.pose(np.array([path.length / 2]))[0, :3], middle, rtol=0, atol=1e-9)


def test_link_clearance_takes_one_centre(arm):
    with pytest.raises(ValueError, match=r"centre must have 1 dimension\(s\), got shape \(1, 3\)"):
        link_clearance(arm, [0.0] * 5, [[300.0, 0, 200]], 50.0)


@pytest.mark.parametrize("L3", [150.0, 0.5])
def test_the_wrist_link_runs_from_the_wrist_centre_to_the_end(rng, L3):
    # the wrist centre is where the same arm with L3 = 0 ends: a sphere centred beside the middle of the wrist
    # link, offset d normal to it, is d - R from that link (a link under 1 mm long included)
    arm, wrist_arm = Lynxmotion(L3=L3), Lynxmotion(L3=0.0)
    for q in rng.uniform(-np.pi, np.pi, (10, 5)):
        wrist, end = wrist_arm.fk(q)[:3], arm.fk(q)[:3]
        normal = np.cross(end - wrist, rng.normal(size=3))
        centre = (wrist + end) / 2 + 0.1 * L3 * normal / np.linalg.norm(normal)
        assert link_clearance(arm, q, centre, 0.01)[0, 3] == pytest.approx(0.1 * L3 - 0.01, rel=1e-9, abs=1e-9)


def test_link_clearance_from_a_centre_at_the_edge_of_floating_point(arm):
    # (c - a) . ab overflows, and its terms of opposite sign make it NaN: the segment's end is then nearest
    q = [-math.pi / 4, 1.0, -1.0, 0.5, 0.0]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = link_clearance(arm, q, [1e308, 1e308, 0.0], 1.0)
    assert np.all(np.isfinite(got)) and got.min() == pytest.approx(math.sqrt(2) * 1e308, rel=1e-12)


def test_a_detour_at_constant_speed_does_not_accelerate_on_its_straight_pieces():
    # line, arc, line at 20 mm/s: the end effector's acceleration J qdd + Jdot qd is zero on the lines, up to the
    # first tangent point and after the last, and about v^2 / r on the arc (the qdd of each piece is its own)
    arm = Lynxmotion()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # the start and goal lie 75 mm from the ball
        plan = avoid_sphere(arm, START, GOAL, BALL, 20.0, Timing(20.0))
    J, Jd = arm.jacobian(plan.q)[:, :3], arm.jacobian_dot(plan.q, plan.qd)[:, :3]
    a = np.linalg.norm(np.einsum("nij,nj->ni", J, plan.qdd) + np.einsum("nij,nj->ni", Jd, plan.qd), axis=1)
    _, first, last, _ = plan.clearance.waypoints
    i, j = (int(np.argmin(np.linalg.norm(plan.p - w, axis=1))) for w in (first, last))
    assert a[:i].max() < 1e-9 and a[j + 1 :].max() < 1e-9
    assert a[i + 1 : j].min() == pytest.approx(20.0**2 / 70.0, rel=1e-6)


def test_a_detour_that_meets_the_ball_within_a_millimetre_turns_there_on_the_ball():
    # clearance 74.999 mm: the start, 125 mm from the centre, is 0.5 mm from its tangent point on the inflated
    # ball; that point is a sample, where the velocity is tangent to the ball and the acceleration points at
    # its centre, the arc's own values at 0.5 mm into the leg
    arm = Lynxmotion()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        plan = avoid_sphere(arm, START, GOAL, BALL, 74.999, Timing(20.0))
    k = int(np.argmin(np.linalg.norm(plan.p - plan.clearance.waypoints[1], axis=1)))
    assert 0 < plan.t[k] < 1.0 / 20.0  # within the leg's first millimetre
    radial = (plan.p[k] - BALL.centre) / np.linalg.norm(plan.p[k] - BALL.centre)
    assert abs(plan.pd[k] @ radial) < 1e-9 * np.linalg.norm(plan.pd[k])
    J, Jd = arm.jacobian(plan.q[k])[:3], arm.jacobian_dot(plan.q[k], plan.qd[k])[:3]
    a = J @ plan.qdd[k] + Jd @ plan.qd[k]
    assert np.linalg.norm(np.cross(a, radial)) < 1e-9 * np.linalg.norm(a)


def test_a_line_into_a_detour_along_its_first_tangent_is_c1_by_the_arc():
    # the line runs on into the detour's first tangent at the same speed: nothing jumps at that join up to the
    # 4th derivative; the continuity is that of the arc's ends, where the acceleration jumps (v^2 / r)
    arm = Lynxmotion()
    detour = detour_paths(START, GOAL, BALL, 20.0)[0]
    u = detour.pose(np.array([1.0]))[0, :3] - START[:3]
    before = START.copy()
    before[:3] -= 10.0 * u / np.linalg.norm(u)
    assert follow_path(arm, [Line(before, START), detour], Timing(20.0)).continuity == 1
