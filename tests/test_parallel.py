"""The planar 3-RRR robot: IK (8 modes), DK, exact workspace area, singularities (Part II)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kin import Unreachable
from kin.parallel import MODES, Planar3RRR


def random_reachable(robot, rng, n):
    """Reachable poses drawn around the centre, shape (n, 3)."""
    pts = np.column_stack([rng.uniform(-160, 160, 4 * n), rng.uniform(-160, 160, 4 * n),
                           rng.uniform(-np.pi / 3, np.pi / 3, 4 * n)])
    pts = pts[robot.reachable(pts[:, 0], pts[:, 1], pts[:, 2])]
    assert len(pts) >= n
    return pts[:n]


def test_every_mode_closes_every_leg(rng):
    robot = Planar3RRR()
    poses = random_reachable(robot, rng, 2000)
    for mode in MODES:
        theta = robot.ik(poses[:, 0], poses[:, 1], poses[:, 2], mode)
        assert theta.shape == (2000, 3) and np.all((theta > -np.pi) & (theta <= np.pi))
        lengths = robot.leg_lengths(poses[:, 0], poses[:, 1], poses[:, 2], theta)
        assert np.abs(lengths - robot.L).max() <= 1e-9


def test_ik_all_rows_are_the_modes():
    robot = Planar3RRR()
    allm = robot.ik_all(50.0, 50.0, np.radians(30))
    for k, mode in enumerate(MODES):
        np.testing.assert_allclose(allm[k], robot.ik(50.0, 50.0, np.radians(30), mode))
    # "+" puts the elbow counter-clockwise of B_i -> P_i
    d = robot.platform_joints(50.0, 50.0, np.radians(30)) - robot.base_joints
    e = robot.elbows(allm[0]) - robot.base_joints
    assert np.all(d[:, 0] * e[:, 1] - d[:, 1] * e[:, 0] > 0)


@given(x=st.floats(-400, 400), y=st.floats(-400, 400), alpha=st.floats(-4, 4))
def test_reachable_agrees_with_ik_all(x, y, alpha):
    robot = Planar3RRR()
    ok = bool(robot.reachable(x, y, alpha))
    try:
        robot.ik_all(x, y, alpha)
        assert ok
    except Unreachable as exc:
        assert not ok
        assert "leg" in str(exc) and "mm" in str(exc)


def test_true_pose_among_direct_kinematics(rng):
    robot = Planar3RRR()
    for pose in random_reachable(robot, rng, 40):
        for mode in MODES:
            theta = robot.ik(*pose, mode)
            sols = robot.fk(theta)
            assert 1 <= len(sols) <= 6
            gap = np.abs(sols - pose)
            gap[:, 2] = np.abs(np.angle(np.exp(1j * (sols[:, 2] - pose[2]))))
            assert gap.max(axis=1).min() < 1e-7
            lengths = robot.leg_lengths(sols[:, 0], sols[:, 1], sols[:, 2], np.broadcast_to(theta, (len(sols), 3)))
            assert np.abs(lengths - robot.L).max() <= 1e-9


def test_fk_of_unassemblable_angles_is_empty():
    robot = Planar3RRR()
    # every elbow pointing away from the centre: the elbows are too far apart for any platform
    theta = np.radians([90.0, 210.0, 330.0])
    assert robot.fk(theta).shape == (0, 3)


@pytest.mark.parametrize("alpha_deg", [0, 15, 30, 45, 60, -20])
def test_area_matches_monte_carlo(alpha_deg):
    robot = Planar3RRR()
    alpha = np.radians(alpha_deg)
    rng = np.random.default_rng(alpha_deg + 100)
    n, half = 1_000_000, 320.0
    xy = rng.uniform(-half, half, (n, 2))
    p = robot.reachable(xy[:, 0], xy[:, 1], alpha).mean()
    estimate, sigma = p * (2 * half) ** 2, np.sqrt(p * (1 - p) / n) * (2 * half) ** 2
    assert abs(robot.workspace_area(alpha) - estimate) < 4 * sigma


def test_area_vectorised_and_exact_for_concentric_annuli():
    robot = Planar3RRR(r=290.0)   # platform joints on the base circle: three identical annuli at alpha = 0
    assert np.isclose(robot.workspace_area(0.0), np.pi * (300.0**2 - 40.0**2), rtol=1e-12)
    areas = Planar3RRR().workspace_area(np.radians([15.0, 30.0]))
    assert areas.shape == (2,)
    np.testing.assert_allclose(areas, [Planar3RRR().workspace_area(np.radians(a)) for a in (15.0, 30.0)], rtol=1e-15)


def test_area_zero_when_annuli_do_not_meet():
    robot = Planar3RRR(SA=60.0, L=40.0, R=290.0, r=20.0)
    assert robot.workspace_area(0.0) == 0.0
    assert robot.workspace_boundary(0.0) == []


def test_boundary_encloses_the_area():
    robot = Planar3RRR()
    alpha = np.radians(15)
    (loop,) = robot.workspace_boundary(alpha, points_per_radian=2000)
    shoelace = 0.5 * np.sum(loop[:-1, 0] * loop[1:, 1] - loop[1:, 0] * loop[:-1, 1])
    assert np.isclose(shoelace, robot.workspace_area(alpha), rtol=1e-5)
    # the exact boundary reaches past the report's +-150 mm grid
    assert loop[:, 0].min() < -150 and loop[:, 1].max() > 150


def test_alpha_is_wrapped():
    robot = Planar3RRR()
    np.testing.assert_allclose(robot.ik(20.0, -10.0, 0.3 + 2 * np.pi), robot.ik(20.0, -10.0, 0.3), atol=1e-12)
    assert np.isclose(robot.workspace_area(0.3 + 2 * np.pi), robot.workspace_area(0.3), rtol=1e-12)


def test_leg_at_full_stretch_has_one_elbow():
    robot = Planar3RRR()
    B1 = robot.base_joints[0]
    # put P1 exactly SA + L from B1, straight down towards the centre, alpha = 0
    P1_offset = robot.r * np.array([0.0, 1.0])
    C = B1 + (robot.SA + robot.L) * np.array([0.0, -1.0]) - P1_offset
    allm = robot.ik_all(C[0], C[1], 0.0)
    np.testing.assert_array_equal(allm[0, 0], allm[4, 0])     # "+" and "-" coincide on leg 1
    t1, _ = robot.singularity(C[0], C[1], 0.0, "+++")
    assert t1 < 1e-6                                          # a type I singularity


def test_jacobians_match_finite_differences(rng):
    robot = Planar3RRR()
    pose = np.array([30.0, -20.0, 0.2])
    v = rng.normal(size=3) * [1.0, 1.0, 0.01]
    h = 1e-6
    for mode in MODES:
        theta = robot.ik(*pose, mode)
        thetad = (robot.ik(*(pose + h * v), mode) - robot.ik(*(pose - h * v), mode)) / (2 * h)
        A, B = robot.jacobians(*pose, theta)
        np.testing.assert_allclose(A @ v, B @ thetad, rtol=1e-6, atol=1e-6)


def test_type2_changes_sign_across_its_locus():
    robot = Planar3RRR()
    x = np.linspace(-150, 150, 301)
    _, t2 = robot.singularity(x, 0.0, np.radians(30), "+-+")
    finite = t2[np.isfinite(t2)]
    assert finite.min() < 0 < finite.max()


@pytest.mark.parametrize("call, match", [
    (lambda r: r.ik(np.nan, 0.0, 0.0), "x must be finite"),
    (lambda r: r.ik(0.0, 0.0, 0.0, mode="++"), "mode must be one of"),
    (lambda r: r.ik_all(np.zeros(2), 0.0, 0.0), "one pose"),
    (lambda r: r.reachable(np.zeros(2), np.zeros(3), 0.0), "must broadcast together"),
    (lambda r: r.fk([0.0, 1.0]), "3 entries"),
    (lambda r: r.workspace_area(np.inf), "alpha must be finite"),
    (lambda r: Planar3RRR(SA=-1.0), "SA must be positive"),
])
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call(Planar3RRR())
