"""Checks of kin.obstacles that mutation testing showed were missing (see tests/MUTANTS.md)."""

import os
import warnings

import numpy as np
import pytest

from kin.obstacles import ClearanceReport, Sphere, required_clearance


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


BALL = Sphere([0.0, 0.0, 0.0], 10.0)


def _at(clearance):
    """A point on the x axis this far from BALL's surface (mm)."""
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
        assert required_clearance(_at(start), [-(10.0 + goal), 0, 0], BALL, 30.0) == expected


def test_required_clearance_does_not_warn_at_exactly_d():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert required_clearance(_at(100.0), [-110.0, 0, 0], BALL, 100.0) == 100.0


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


# ------------------------------------------------------------------- found by the sampled run of 2026-12-14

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
