"""The planar 3-RRR robot: construction, IK (8 modes), exact workspace, singularities (Part II).

Direct kinematics is in test_parallel_fk.py, the report's printed formulas in test_parallel_report.py.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from kin import Unreachable
from kin.parallel import CONSISTENCY_TOL, LENGTH_RANGE, MAX_ASPECT, MODES, PHI, REACH_TOL, Planar3RRR


def random_reachable(robot, rng, n):
    """Reachable poses drawn around the centre, shape (n, 3)."""
    pts = np.column_stack(
        [rng.uniform(-160, 160, 4 * n), rng.uniform(-160, 160, 4 * n), rng.uniform(-np.pi / 3, np.pi / 3, 4 * n)]
    )
    pts = pts[robot.reachable(pts[:, 0], pts[:, 1], pts[:, 2])]
    assert len(pts) >= n
    return pts[:n]


def leg_vector(robot, pose, i):
    """P_i - B_i written out (Appendix F's PBPP), for checks independent of kin's formulas."""
    x, y, a = pose
    phi = math.radians(90 + 120 * i)
    return (
        x + robot.r * math.cos(a + phi) - robot.R * math.cos(phi),
        y + robot.r * math.sin(a + phi) - robot.R * math.sin(phi),
    )


# ------------------------------------------------------------------------------------------ construction
def test_table5_defaults_and_joints():
    robot = Planar3RRR()
    assert (robot.SA, robot.L, robot.R, robot.r) == (170.0, 130.0, 290.0, 130.0)
    np.testing.assert_allclose(robot.base_joints, [[0, 290], [-251.14736907, -145], [251.14736907, -145]], atol=1e-8)
    np.testing.assert_allclose(
        robot.platform_joints(0.0, 0.0, 0.0), [[0, 130], [-112.58330249, -65], [112.58330249, -65]], atol=1e-8
    )
    np.testing.assert_allclose(robot.platform_joints(10.0, -5.0, np.pi / 2)[0], [10 - 130, -5], atol=1e-12)
    np.testing.assert_allclose(
        robot.elbows([np.pi, 0.0, np.pi / 2]), [[-170, 290], [-81.14736907, -145], [251.14736907, 25]], atol=1e-8
    )
    b = robot.base_joints
    b[0] = 0.0  # a copy: the robot's own joints do not change
    assert robot.base_joints[0, 1] == 290.0
    assert robot == Planar3RRR(170, 130, 290, 130) and isinstance(Planar3RRR(170, 130, 290, 130).SA, float)
    assert hash(robot) == hash(Planar3RRR()) and "SA=170.0" in repr(robot)
    assert np.array_equal(PHI, np.radians([90.0, 210.0, 330.0])) and MODES[0] == "+++" and MODES[-1] == "---"


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"SA": -1.0}, "SA must be positive, got -1 mm"),
        ({"L": 0.0}, "L must be positive, got 0 mm"),
        ({"R": True}, "R must be a finite number"),
        ({"r": "130"}, "r must be a finite number"),
        (
            {"SA": 1e150, "L": 1e150, "R": 1e150, "r": 1e150},
            r"SA = 1e\+150 mm is outside the supported range 1e-100 \.\. "
            r"1e\+100 mm \(areas in mm\^2 must stay representable\)",
        ),
        ({"L": 1e-120}, "L = 1e-120 mm is outside the supported range"),
        (
            {"r": 1e-5},
            r"the dimensions SA = 170, L = 130, R = 290, r = 1e-05 mm differ by a factor of 2\.9e\+07, above "
            r"the supported 1e\+06: the smaller ones would be lost in the rounding of the larger",
        ),
    ],
)
def test_constructor_refuses(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Planar3RRR(**kwargs)


def test_extreme_but_supported_dimensions_work():
    lo, hi = LENGTH_RANGE
    for s in (hi / 300.0, lo * 2.0):
        robot = Planar3RRR(170 * s, 130 * s, 290 * s, 130 * s)
        theta = robot.ik(50 * s, 50 * s, 0.5, "+-+")
        np.testing.assert_allclose(theta, Planar3RRR().ik(50.0, 50.0, 0.5, "+-+"), rtol=1e-13)
        assert np.isfinite(robot.workspace_area(0.5)) and robot.workspace_area(0.5) > 0
        assert len(robot.fk(theta)) >= 1
        (loop,) = robot.workspace_boundary(0.5)
        assert np.isfinite(loop).all()
    Planar3RRR(1.0, 1.0, MAX_ASPECT, 1.0)  # the largest spread accepted
    with pytest.raises(ValueError, match="differ by a factor of 1e\\+06"):
        Planar3RRR(1.0, 1.0, MAX_ASPECT * (1 + 1e-12), 1.0)
    assert Planar3RRR(lo, lo, lo, lo).workspace_area(0.0) > 0 and Planar3RRR(hi, hi, hi, hi).SA == hi


# ------------------------------------------------------------------------------------------ inverse kinematics
def test_every_mode_closes_every_leg(rng):
    robot = Planar3RRR()
    poses = random_reachable(robot, rng, 2000)
    for mode in MODES:
        theta = robot.ik(poses[:, 0], poses[:, 1], poses[:, 2], mode)
        assert theta.shape == (2000, 3) and np.all((theta > -np.pi) & (theta <= np.pi))
        lengths = robot.leg_lengths(poses[:, 0], poses[:, 1], poses[:, 2], theta)
        assert np.abs(lengths - robot.L).max() <= 1e-9


def test_scalar_path_agrees_with_the_vector_path(rng):
    robot = Planar3RRR()
    poses = random_reachable(robot, rng, 200)
    for mode in MODES:
        batch = robot.ik(poses[:, 0], poses[:, 1], poses[:, 2], mode)
        one = np.array([robot.ik(float(x), float(y), float(a), mode) for x, y, a in poses])
        np.testing.assert_allclose(one, batch, rtol=0, atol=1e-14)
        zero_d = robot.ik(np.float64(poses[0, 0]), np.array(poses[0, 1]), 0, mode)  # other scalar types
        np.testing.assert_allclose(zero_d, robot.ik(float(poses[0, 0]), float(poses[0, 1]), 0.0, mode), atol=1e-14)


def test_ik_all_rows_are_the_modes():
    robot = Planar3RRR()
    allm = robot.ik_all(50.0, 50.0, np.radians(30))
    assert allm.shape == (8, 3)
    for k, mode in enumerate(MODES):
        np.testing.assert_array_equal(allm[k], robot.ik(50.0, 50.0, np.radians(30), mode))
    # "+" puts the elbow counter-clockwise of B_i -> P_i
    d = robot.platform_joints(50.0, 50.0, np.radians(30)) - robot.base_joints
    e = robot.elbows(allm[0]) - robot.base_joints
    assert np.all(d[:, 0] * e[:, 1] - d[:, 1] * e[:, 0] > 0)
    e = robot.elbows(allm[-1]) - robot.base_joints
    assert np.all(d[:, 0] * e[:, 1] - d[:, 1] * e[:, 0] < 0)
    np.testing.assert_array_equal(robot.ik_all(np.array(50.0), 50, np.radians(30)), allm)


def test_ik_against_the_law_of_cosines(rng):
    """theta_i = direction of P_i - B_i +- the angle at B_i of the triangle (S_A, L, |P_i - B_i|)."""
    robot = Planar3RRR()
    for pose in random_reachable(robot, rng, 50):
        for i in range(3):
            dx, dy = leg_vector(robot, pose, i)
            n = math.hypot(dx, dy)
            beta = math.acos((robot.SA**2 + n * n - robot.L**2) / (2 * robot.SA * n))
            for sign, mode in ((1, "+++"), (-1, "---")):
                want = math.remainder(math.atan2(dy, dx) + sign * beta, 2 * math.pi)
                got = robot.ik(*pose, mode)[i]
                assert abs(math.remainder(got - want, 2 * math.pi)) < 1e-12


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


def test_unreachable_says_which_leg_and_by_how_much():
    robot = Planar3RRR()
    with pytest.raises(
        Unreachable,
        match=r"pose \(x, y, alpha\) = \(300 mm, 0 mm, 0 rad\) is out of reach: leg 1: "
        r"\|P1 - B1\| = 340 mm exceeds S_A \+ L = 300 mm by 40 mm; leg 2: \|P2 - B2\| = 445\.801 mm "
        r"exceeds S_A \+ L = 300 mm by 145\.801 mm$",
    ):
        robot.ik(300.0, 0.0, 0.0)
    folded = Planar3RRR(SA=170.0, L=100.0, R=290.0, r=290.0)  # |S_A - L| = 70 mm: a hole at the centre
    with pytest.raises(Unreachable, match=r"leg 1: \|P1 - B1\| = 10 mm is 60 mm short of \|S_A - L\| = 70 mm"):
        folded.ik(0.0, -10.0, 0.0)
    with pytest.raises(Unreachable, match=r"leg 1: .* by 68\.9173 mm; leg 3: .* by 45\.7248 mm$"):
        robot.ik(np.array(-200.0), np.array(-150.0), np.array(0.0))  # 0-d arrays are one pose too
    with pytest.raises(Unreachable, match="out of reach"):
        robot.ik_all(np.array(400.0), 0.0, 0.0)
    batch = robot.ik([0.0, 300.0, 1e307, -1e307], 0.0, 0.0)  # arrays: NaN rows, no error, no overflow
    assert np.isfinite(batch[0]).all() and np.isnan(batch[1:]).all()
    assert not robot.reachable(1e300, -1e300, 0.0)


def test_tolerance_at_full_stretch_and_fold():
    robot = Planar3RRR()
    B1 = robot.base_joints[0]
    # P1 exactly S_A + L below B1 (alpha = 0 puts P1 straight above C)
    C = B1 + (robot.SA + robot.L) * np.array([0.0, -1.0]) - [0.0, robot.r]
    allm = robot.ik_all(C[0], C[1], 0.0)
    np.testing.assert_allclose(allm[0, 0], allm[4, 0], atol=1e-7)  # "+" and "-" coincide on leg 1
    assert abs(allm[0, 0] + np.pi / 2) < 1e-7
    t1, _ = robot.singularity(C[0], C[1], 0.0, "+++")
    assert t1 < 1e-6  # a type I singularity
    tol = REACH_TOL * (robot.SA + robot.L)
    robot.ik(C[0], C[1] - 0.5 * tol, 0.0)  # within the tolerance: reaches
    with pytest.raises(Unreachable, match="leg 1"):
        robot.ik(C[0], C[1] - 3 * tol - 1e-9, 0.0)


def test_leg_on_its_base_joint_when_SA_equals_L():
    robot = Planar3RRR(SA=150.0, L=150.0, R=290.0, r=290.0)
    theta = robot.ik(0.0, 0.0, 0.0)  # every P_i on its B_i: any theta closes
    np.testing.assert_array_equal(theta, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(robot.leg_lengths(0.0, 0.0, 0.0, theta), 150.0, rtol=1e-15)


def test_alpha_is_periodic():
    robot = Planar3RRR()
    np.testing.assert_allclose(robot.ik(20.0, -10.0, 0.3 + 2 * np.pi), robot.ik(20.0, -10.0, 0.3), atol=1e-12)
    assert np.isclose(robot.workspace_area(0.3 + 2 * np.pi), robot.workspace_area(0.3), rtol=1e-12)


def test_passive_angles_close_eq41(rng):
    robot = Planar3RRR()
    for pose in random_reachable(robot, rng, 20):
        theta = robot.ik(*pose, "+-+")
        psi = robot.passive_angles(*pose, theta)
        assert np.all((psi > -np.pi) & (psi <= np.pi))
        P_ = (
            robot.base_joints
            + robot.SA * np.column_stack([np.cos(theta), np.sin(theta)])
            + robot.L * np.column_stack([np.cos(psi), np.sin(psi)])
        )
        np.testing.assert_allclose(P_, robot.platform_joints(*pose), atol=1e-9)
    assert robot.passive_angles(np.zeros(4), 0.0, 0.0, np.tile(robot.ik(0.0, 0.0, 0.0), (4, 1))).shape == (4, 3)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda r: r.ik(np.nan, 0.0, 0.0), "x must be finite"),
        (lambda r: r.ik(0.0, float("inf"), 0.0), "y must be finite"),
        (lambda r: r.ik(0.0, 0.0, 0.0, mode="++"), r"mode must be one of '\+\+\+', '\+\+-', .* '---'; got '\+\+'"),
        (lambda r: r.ik(0.0, 0.0, 0.0, mode=np.zeros(3)), "mode must be one of"),
        (lambda r: r.ik(0.0, 0.0, 0.0, mode="x" * 100), r"got 'xxxxxxxx.*\.\.\.$"),
        (lambda r: r.ik_all(np.zeros(2), 0.0, 0.0), "ik_all takes one pose: x, y, alpha must be numbers, got shape"),
        (
            lambda r: r.reachable(np.zeros(2), np.zeros(3), 0.0),
            r"x, y, alpha must broadcast together, got shapes \(2,\)",
        ),
        (lambda r: r.ik(np.zeros(2), 0.0, np.zeros(3)), r"got shapes \(2,\), \(\), \(3,\)"),
        (
            lambda r: r.ik(np.zeros((20000, 1)), np.zeros((1, 20000)), 0.0),
            r"4e\+08 poses \(x, y, alpha broadcast to shape \(20000, 20000\)\)",
        ),
        (lambda r: r.fk([0.0, 1.0]), "3 entries"),
        (lambda r: r.workspace_area(np.inf), "alpha must be finite"),
        (lambda r: r.workspace_boundary(np.zeros(2)), "alpha must be a finite number"),
        (
            lambda r: r.workspace_boundary(0.0, 1e12),
            r"1\.2e\+13 boundary points \(points_per_radian = 1e\+12 over 12 rad of arcs\)",
        ),
        (lambda r: r.workspace_boundary(0.0, -1.0), "points_per_radian must be positive"),
        (lambda r: r.elbows([1.0, 2.0]), "theta must have 3 entries"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call(Planar3RRR())


# ------------------------------------------------------------------------------------------ workspace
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


def test_area_values_of_the_report_orientations():
    # regression figures (checked against Monte Carlo above and the boundary's shoelace below)
    areas = Planar3RRR().workspace_area(np.radians([0.0, 15.0, 30.0, 45.0, 60.0]))
    np.testing.assert_allclose(
        areas, [64785.9907583, 61149.1731395, 49662.2932271, 28413.0104580, 10690.5404034], rtol=1e-10
    )


def test_area_vectorised_and_exact_for_concentric_annuli():
    robot = Planar3RRR(r=290.0)  # platform joints on the base circle: three identical annuli at alpha = 0
    assert robot.workspace_area(0.0) == pytest.approx(np.pi * (300.0**2 - 40.0**2), rel=1e-15)
    areas = Planar3RRR().workspace_area(np.radians([[15.0, 30.0]]))
    assert areas.shape == (1, 2)
    np.testing.assert_allclose(areas[0], [Planar3RRR().workspace_area(np.radians(a)) for a in (15.0, 30.0)], rtol=1e-15)
    assert Planar3RRR().workspace_area([]).shape == (0,)
    assert isinstance(Planar3RRR().workspace_area(0.1), float)


def test_area_in_blocks_equals_one_by_one():
    robot = Planar3RRR()
    alphas = np.linspace(-1.5, 1.5, 4096 + 37)  # more than one block of orientations
    areas = robot.workspace_area(alphas)
    np.testing.assert_allclose(
        areas[[0, 4095, 4096, -1]], [robot.workspace_area(a) for a in alphas[[0, 4095, 4096, -1]]], rtol=1e-15
    )
    np.testing.assert_allclose(areas, areas[::-1], rtol=1e-10)  # the robot is mirror-symmetric: A(alpha) = A(-alpha)


@pytest.mark.parametrize("alpha", [1e-15, 1e-12, 1e-10, 3e-10, 5e-10, 1e-9, 2e-9, 3e-9, 1e-8, 1e-6])
def test_area_near_alpha_zero_when_R_equals_r_is_not_doubled(alpha):
    """Issue 10: the first landing doubled this area for |alpha| near 1e-9 (two nearly coinciding circles
    judged distinct for the cuts but coincident for the inside test). The three annuli's centres move by
    R alpha, so the area can only shrink, by at most its perimeter times that."""
    robot = Planar3RRR(r=290.0)
    exact = np.pi * (300.0**2 - 40.0**2)
    for a in (alpha, -alpha):
        area = robot.workspace_area(a)
        assert exact - 2 * np.pi * 340.0 * 2 * 290.0 * alpha - 1e-9 * exact <= area <= exact * (1 + 1e-14)
    assert robot.workspace_area(alpha) == pytest.approx(robot.workspace_area(-alpha), rel=1e-12)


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
    # every boundary point is reachable, and a leg there is at full stretch or fold (a type I singularity)
    t1, _ = robot.singularity(loop[:, 0], loop[:, 1], alpha)
    assert np.nanmax(t1) < 1e-5 and not np.isnan(t1).any()
    coarse = robot.workspace_boundary(alpha, points_per_radian=1e-9)[0]
    assert 4 <= len(coarse) <= 20  # at least the ends of every arc


def test_boundary_with_a_hole_runs_clockwise_around_it():
    robot = Planar3RRR(SA=170.0, L=100.0, R=290.0, r=290.0)  # three equal annuli: a ring
    loops = robot.workspace_boundary(0.0, points_per_radian=500)
    areas = sorted(0.5 * np.sum(lp[:-1, 0] * lp[1:, 1] - lp[1:, 0] * lp[:-1, 1]) for lp in loops)
    assert len(loops) == 2 and areas[0] < 0 < areas[1]
    assert sum(areas) == pytest.approx(np.pi * (270.0**2 - 70.0**2), rel=1e-4)


# ------------------------------------------------------------------------------------------ singularities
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
        assert np.count_nonzero(B - np.diag(np.diag(B))) == 0


def test_jacobians_refuse_angles_of_another_pose():
    robot = Planar3RRR()
    theta = robot.ik(0.0, 0.0, 0.0)
    with pytest.raises(
        ValueError,
        match=r"theta does not close the legs at the pose \(x, y, alpha\): leg 1 has "
        r"\|P1 - E1\| = .* mm where L = 130 mm \(tolerance 0\.0003 mm\)",
    ):
        robot.jacobians(1.0, 0.0, 0.0, theta)
    limit = CONSISTENCY_TOL * (robot.SA + robot.L)
    robot.jacobians(0.0, 0.5 * limit, 0.0, theta)  # within the stated tolerance
    with pytest.raises(ValueError, match=r"theta of shape \(2, 3\) does not match poses"):
        robot.jacobians(np.zeros(3), 0.0, 0.0, np.tile(theta, (2, 1)))
    A, B = robot.jacobians(np.zeros(2), 0.0, 0.0, theta)  # one theta for several equal poses broadcasts
    assert A.shape == B.shape == (2, 3, 3)


def test_type2_changes_sign_across_its_locus():
    robot = Planar3RRR()
    x = np.linspace(-150, 150, 301)
    t1, t2 = robot.singularity(x, 0.0, np.radians(30), "+-+")
    finite = t2[np.isfinite(t2)]
    assert finite.min() < 0 < finite.max()
    assert np.array_equal(np.isnan(t1), np.isnan(t2)) and np.isnan(t1[0])  # x = -150 is out of reach


def test_singularity_values_at_home():
    robot = Planar3RRR()
    t1, t2 = robot.singularity(0.0, 0.0, 0.0, "+++")
    # at the home pose every leg has |P_i - B_i| = 160 mm: sin of the angle between S_A and L from the triangle
    n, a, c = 160.0, 170.0, 130.0
    cos_elbow = (a * a + c * c - n * n) / (2 * a * c)
    assert float(t1) == pytest.approx(math.sqrt(1 - cos_elbow**2), rel=1e-12)
    assert float(t2) == pytest.approx(2.4553, abs=1e-4)
    with pytest.raises(Unreachable):
        robot.singularity(300.0, 0.0, 0.0)


def test_type1_poses_are_the_circles_only_inside_the_workspace():
    """Notebook 04's correction: every circle bounding an annulus is a type I locus only where it lies in the
    workspace (there it is the boundary); elsewhere on the circle another leg cannot reach."""
    robot = Planar3RRR()
    alpha = np.radians(30)
    t = np.linspace(0, 2 * np.pi, 3601)
    inside, total = 0, 0
    for i in range(3):
        phi = PHI[i]
        centre = robot.base_joints[i] - robot.r * np.array([np.cos(alpha + phi), np.sin(alpha + phi)])
        for rho in (robot.SA + robot.L, abs(robot.SA - robot.L)):
            pts = centre + rho * np.column_stack([np.cos(t), np.sin(t)])
            t1, _ = robot.singularity(pts[:, 0], pts[:, 1], alpha)
            ok = np.isfinite(t1)
            assert np.all(t1[ok] < 1e-6)  # where reachable, leg i is stretched or folded
            inside, total = inside + ok.sum(), total + len(t)
    assert 0 < inside < 0.25 * total  # most of the circles is not a pose at all


def test_passive_angle_of_minus_pi_is_pi():
    """A passive link pointing along -x with a y component of minus one ulp: atan2 rounds to -pi."""
    robot = Planar3RRR()
    theta = np.array([-1.0, 0.4, 2.5])
    E1 = robot.elbows(theta)[0]
    found = False
    for k in range(1, 40):  # nudge P1 below E1 by k ulps until P1_y - E1_y is a tiny negative
        y1 = E1[1] - k * np.spacing(E1[1])
        C = np.array([E1[0] - robot.L, y1]) - [0.0, robot.r]  # alpha = 0 puts P1 straight above C
        w = robot.platform_joints(C[0], C[1], 0.0)[0] - E1
        if w[1] < 0 and np.arctan2(w[1], w[0]) == -np.pi:
            found = True
            break
    assert found
    assert robot.passive_angles(C[0], C[1], 0.0, theta)[0] == np.pi


def test_jacobians_name_the_worst_leg():
    robot = Planar3RRR()
    theta = robot.ik(0.0, 0.0, 0.0)
    # moving C up by 1 mm: leg 3 opens most (from the geometry: |P_i - E_i| for each leg, written out)
    gaps = []
    for i in range(3):
        phi = math.radians(90 + 120 * i)
        px, py = robot.r * math.cos(phi), 1.0 + robot.r * math.sin(phi)
        ex = robot.R * math.cos(phi) + robot.SA * math.cos(theta[i])
        ey = robot.R * math.sin(phi) + robot.SA * math.sin(theta[i])
        gaps.append(math.hypot(px - ex, py - ey))
    worst = int(np.argmax(np.abs(np.array(gaps) - robot.L)))
    assert worst == 2
    with pytest.raises(ValueError, match=rf"leg 3 has \|P3 - E3\| = {gaps[2]:.6g} mm where L = 130 mm"):
        robot.jacobians(0.0, 1.0, 0.0, theta)


def test_workspace_area_refuses_too_many_orientations():
    huge = np.broadcast_to(0.0, (10001, 10001))  # 1.0002e8 orientations, no memory behind them
    with pytest.raises(ValueError, match=r"1e\+08 orientations \(the size of alpha\), above the limit of 1e\+08"):
        Planar3RRR().workspace_area(huge)


def test_unreachable_names_only_the_legs_that_fail():
    """A leg exactly at full stretch (or fold) reaches: the message names only the other legs."""
    for robot, rho in ((Planar3RRR(), 300.0), (Planar3RRR(SA=170.0, L=100.0, R=290.0, r=130.0), 70.0)):
        checked = 0
        for alpha in np.linspace(-1.0, 1.0, 9):
            centre1 = robot.base_joints[0] - robot.r * np.array([np.cos(alpha + PHI[0]), np.sin(alpha + PHI[0])])
            for psi in np.linspace(0, 2 * np.pi, 24, endpoint=False):
                C = centre1 + rho * np.array([np.cos(psi), np.sin(psi)])  # leg 1 at full stretch or fold
                try:
                    robot.ik(C[0], C[1], alpha)
                except Unreachable as exc:
                    assert "leg 1" not in str(exc) and ("leg 2" in str(exc) or "leg 3" in str(exc))
                    checked += 1
        assert checked >= 5


def test_reachable_at_the_tolerance_edges():
    robot = Planar3RRR()
    tol = REACH_TOL * (robot.SA + robot.L)
    centre1 = robot.base_joints[0] - robot.r * np.array([0.0, 1.0])
    down = np.array([0.0, -1.0])
    just_in = centre1 + (robot.SA + robot.L + 0.5 * tol) * down
    just_out = centre1 + (robot.SA + robot.L + 3 * tol + 1e-9) * down
    assert robot.reachable(*just_in, 0.0) and not robot.reachable(*just_out, 0.0)
    thin = Planar3RRR(SA=150.0, L=150.0, R=290.0, r=290.0)  # |S_A - L| = 0: every leg reaches its own base
    assert thin.reachable(0.0, 0.5, 0.0) and thin.reachable(0.0, 0.0, 0.0)
    folded = Planar3RRR(SA=170.0, L=100.0, R=290.0, r=290.0)  # fold at 70 mm
    ftol = REACH_TOL * 270.0
    assert folded.reachable(0.0, -70.0 + 0.5 * ftol, 0.0) and not folded.reachable(0.0, -70.0 + 3 * ftol + 1e-9, 0.0)


def test_singularity_of_a_batch_with_unreachable_rows_raises_no_warning():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        t1, t2 = Planar3RRR().singularity(np.array([0.0, 300.0]), 0.0, 0.0)
    assert np.isfinite([t1[0], t2[0]]).all() and np.isnan([t1[1], t2[1]]).all()


def test_messages_state_units_and_truncate_long_values():
    robot = Planar3RRR()
    with pytest.raises(ValueError, match=r"^alpha must be a finite number \(rad\), got array"):
        robot.workspace_boundary(np.zeros(2))
    with pytest.raises(ValueError, match=r"^points_per_radian must be positive, got -1 points per rad$"):
        robot.workspace_boundary(0.0, -1.0)
    sixty = "x" * 58  # its repr has 60 characters: shown whole
    with pytest.raises(ValueError, match=rf"; got '{sixty}'$"):
        robot.ik(0.0, 0.0, 0.0, sixty)
    with pytest.raises(ValueError, match=rf"; got '{'x' * 56}\.\.\.$"):
        robot.ik(0.0, 0.0, 0.0, "x" * 59)


def test_batch_ik_marks_each_leg_that_fails():
    """A batch where exactly one leg fails per row, for each leg in turn: only those rows are NaN."""
    robot = Planar3RRR()
    alpha = 0.2
    rows, fails = [], []
    rng = np.random.default_rng(5)
    pts = rng.uniform(-250, 250, (4000, 2))
    for x, y in pts:
        n = [
            math.hypot(
                *(
                    (np.array([x, y]) + robot.r * np.array([np.cos(alpha + PHI[i]), np.sin(alpha + PHI[i])]))
                    - robot.base_joints[i]
                )
            )
            for i in range(3)
        ]
        bad = [not (abs(robot.SA - robot.L) <= v <= robot.SA + robot.L) for v in n]
        if sum(bad) == 1:
            rows.append((x, y))
            fails.append(bad.index(True))
    rows = np.array(rows)
    assert set(fails) == {0, 1, 2}
    theta = robot.ik(rows[:, 0], rows[:, 1], alpha, "+-+")
    assert np.isnan(theta).all()
    ok = robot.ik(np.array([0.0, 10.0]), np.array([0.0, -10.0]), alpha)
    assert np.isfinite(ok).all()
