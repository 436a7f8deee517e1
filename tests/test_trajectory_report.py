"""The report's trajectory formulas as printed (kin.report, Part I trajectories), and where each goes wrong."""

import numpy as np
import pytest

from kin.lynx import Lynxmotion
from kin.obstacles import Sphere
from kin.report import (
    APPENDIX_B,
    APPENDIX_C,
    APPENDIX_D,
    FIGURE_CAPTIONS,
    TABLE2,
    TABLE3,
    appendix_b_velocity,
    appendix_c_path,
    appendix_c_ticks,
    eq32_segment_time,
    get_coeff,
    look_ahead_point,
)
from kin.trajectory import free_motion


def test_get_coeff_is_the_cubic_for_two_seconds_only():
    arm = Lynxmotion(L3=0.0)
    traj = free_motion(arm, TABLE3, APPENDIX_B["ts"][0])
    for k in range(4):  # every joint and segment: the same cubic as kin's at T = 2 s
        np.testing.assert_allclose(
            get_coeff(TABLE3[k], TABLE3[k + 1]).T, traj.spline.coefficients[k, ::-1].T, atol=1e-15
        )
    np.testing.assert_allclose(get_coeff(-0.3717, -0.3155), [-0.01405, 0.04215, 0.0, -0.3717])  # Eq. 27-30
    a, b = 0.2, 1.0
    p = get_coeff(a, b)
    assert np.polyval(p, 2.0) == pytest.approx(b) and np.polyval(np.polyder(p), 2.0) == pytest.approx(0.0)
    assert np.polyval(p, 1.0) == pytest.approx(a + (b - a) / 2)  # with ts = 1 s: half way
    assert np.polyval(p, 3.0) == pytest.approx(a)  # with ts = 3 s: back at the start
    assert np.polyval(np.polyder(p), 3.0) == pytest.approx(-9 * (b - a) / 4)  # and moving, not at rest
    kin3 = free_motion(arm, np.array([[a] * 5, [b] * 5]), 3.0)
    assert kin3.spline([3.0])[0, 0] == pytest.approx(b) and kin3.spline([3.0], 1)[0, 0] == pytest.approx(0.0, abs=1e-15)


def test_eq32_gives_one_over_v_for_every_segment():
    step = np.diff(TABLE2[:, :3], axis=0)
    d = step / np.linalg.norm(step, axis=1, keepdims=True)  # Eq. 31
    np.testing.assert_allclose(eq32_segment_time(d, APPENDIX_C["v"]), 0.2)
    intended = np.linalg.norm(step, axis=1) / APPENDIX_C["v"]
    np.testing.assert_allclose(intended, [43.589, 37.417, 50.990, 64.807], atol=1e-3)


def test_appendix_c_runs_ceil_t_steps_and_overshoots():
    v = APPENDIX_C["v"]
    lengths = np.linalg.norm(np.diff(TABLE2[:, :3], axis=0), axis=1)
    ticks = [appendix_c_ticks(ell / v, APPENDIX_C["tstep"]) for ell in lengths]
    assert ticks == [int(np.ceil(ell / v)) for ell in lengths] == [44, 38, 51, 65]
    assert appendix_c_ticks(4.0, 1.0) == 5  # a whole number of seconds: one more
    assert appendix_c_ticks(2.0, APPENDIX_B["tstep"]) == 201  # 0:0.01:2 holds both ends
    positions, ends = appendix_c_path(TABLE2, v)
    assert len(positions) == 1 + sum(ticks)
    np.testing.assert_allclose(np.linalg.norm(np.diff(positions, axis=0), axis=1), v)  # v mm per tick
    misses = np.linalg.norm(ends - TABLE2[1:, :3], axis=1)
    np.testing.assert_allclose(misses, [2.055, 4.798, 4.777, 3.891], atol=1e-3)  # they carry on and add up
    # the first segment, alone: overshoot v (ceil(t) - t) along the line
    assert misses[0] == pytest.approx(v * (np.ceil(lengths[0] / v) - lengths[0] / v), rel=1e-12)


def test_look_ahead_point_cuts_into_the_safe_distance():
    ball = Sphere(APPENDIX_D["obstacle"], APPENDIX_D["R"])
    waypoint = look_ahead_point(APPENDIX_D["obstacle"], APPENDIX_D["R"], APPENDIX_D["D"])
    assert waypoint.tolist() == [350.0, 125.0, 100.0]
    assert float(ball.clearance(waypoint)) == pytest.approx(APPENDIX_D["D"])  # the point itself keeps D
    s = np.linspace(0, 1, 20001)[:, None]
    start, goal = np.array(APPENDIX_D["start"]), np.array(APPENDIX_D["goal"])
    path = np.vstack([start + s * (waypoint - start), waypoint + s * (goal - waypoint)])
    closest = ball.clearance(path).min()
    assert 45.9 < closest < 46.1 < APPENDIX_D["D"]  # but the segments do not


def test_appendix_b_velocity_is_a_position():
    arm = Lynxmotion(L3=0.0)
    np.testing.assert_allclose(appendix_b_velocity(arm, np.zeros(5)), [600.0, 0.0, 100.0])  # at rest: not zero
    traj = free_motion(arm, TABLE3, 2.0)
    printed = appendix_b_velocity(arm, traj.qd)
    assert np.linalg.norm(printed - traj.pd, axis=1).min() > 100.0  # never near the velocity


def test_figure_captions():
    assert FIGURE_CAPTIONS[10] == FIGURE_CAPTIONS[9] == "Straight line trajectory."
    assert FIGURE_CAPTIONS[8].startswith("Free motion")
