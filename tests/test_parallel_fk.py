"""Direct kinematics of the planar 3-RRR robot: every assembly mode, the degenerate cases, the clever pieces.

The reference here is independent of kin's univariate: for each orientation alpha on a fine grid,
the platform centre is put on the two intersections of the circles of legs 1 and 2, and the sign
changes of leg 3's length error along alpha are refined with brentq.
"""

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq, fsolve

import kin.parallel as P
import kin.parallel.fk as P_fk
import kin.parallel.ik as P_ik
import kin.parallel.model as P_model
import kin.parallel.robot as P_robot
from kin.errors import SelfMotion
from kin.parallel import FK_RESIDUAL_TOL, MODES, Planar3RRR

PHI_DEG = (90.0, 210.0, 330.0)


# ------------------------------------------------------------------------------------------ an independent reference
def elbows(robot, theta):
    """E_i = B_i + S_A (cos theta_i, sin theta_i), written out here (not kin's code)."""
    return [
        (
            robot.R * math.cos(math.radians(p)) + robot.SA * math.cos(t),
            robot.R * math.sin(math.radians(p)) + robot.SA * math.sin(t),
        )
        for p, t in zip(PHI_DEG, theta)
    ]


def leg_residuals(robot, theta, pose):
    """|P_i - E_i| - L for a pose (x, y, alpha), written out here."""
    x, y, a = pose
    out = []
    for (ex, ey), p in zip(elbows(robot, theta), PHI_DEG):
        px, py = x + robot.r * math.cos(a + math.radians(p)), y + robot.r * math.sin(a + math.radians(p))
        out.append(math.hypot(px - ex, py - ey) - robot.L)
    return out


def leg_errors(robot, theta, pose):
    """| |P_i - E_i| - L |."""
    return [abs(v) for v in leg_residuals(robot, theta, pose)]


def scan_solutions(robot, theta, n=40000):
    """Assembly modes by a scan over alpha (the transversal ones: where leg 3's error changes sign)."""
    E = np.array(elbows(robot, theta))
    phi = np.radians(PHI_DEG)

    def branch(alpha, sign):
        c = E - robot.r * np.stack([np.cos(alpha[..., None] + phi), np.sin(alpha[..., None] + phi)], axis=-1)
        d = c[..., 1, :] - c[..., 0, :]
        dist = np.hypot(d[..., 0], d[..., 1])
        h2 = robot.L**2 - (dist / 2) ** 2
        h = np.sqrt(np.where(h2 >= 0, h2, np.nan))
        centre = (c[..., 0, :] + c[..., 1, :]) / 2 + sign * h[..., None] * np.stack([-d[..., 1], d[..., 0]], -1) / dist[
            ..., None
        ]
        return centre, np.hypot(*(centre - c[..., 2, :]).T) - robot.L if centre.ndim == 1 else np.hypot(
            centre[..., 0] - c[..., 2, 0], centre[..., 1] - c[..., 2, 1]
        ) - robot.L

    alpha = np.linspace(-np.pi, np.pi, n)
    found = []
    for sign in (1.0, -1.0):
        _, f = branch(alpha, sign)
        for k in np.nonzero((np.sign(f[:-1]) * np.sign(f[1:])) < 0)[0]:
            a = brentq(lambda t, s=sign: float(branch(np.array(t), s)[1]), alpha[k], alpha[k + 1], xtol=1e-15)
            centre, _ = branch(np.array(a), sign)
            if max(leg_errors(robot, theta, (centre[0], centre[1], a))) < 1e-7:  # not a jump between branches
                found.append([centre[0], centre[1], a])
    return np.array(found).reshape(-1, 3)


def same_pose(a, b):
    """Distance between poses: position (mm) and angle (rad, wrapped)."""
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]), abs(math.remainder(a[2] - b[2], 2 * math.pi)))


def random_reachable(robot, rng, n):
    pts = np.column_stack(
        [rng.uniform(-160, 160, 4 * n), rng.uniform(-160, 160, 4 * n), rng.uniform(-np.pi / 3, np.pi / 3, 4 * n)]
    )
    pts = pts[robot.reachable(pts[:, 0], pts[:, 1], pts[:, 2])]
    assert len(pts) >= n
    return pts[:n]


# ------------------------------------------------------------------------------------------ the generic case
def test_true_pose_among_direct_kinematics(rng):
    robot = Planar3RRR()
    for pose in random_reachable(robot, rng, 30):
        for mode in MODES:
            theta = robot.ik(*pose, mode)
            sols = robot.fk(theta)
            assert 1 <= len(sols) <= 6
            assert min(same_pose(s, pose) for s in sols) < 1e-9
            for s in sols:
                assert max(leg_errors(robot, theta, s)) <= FK_RESIDUAL_TOL * (robot.SA + robot.L) + 1e-12
                assert -np.pi < s[2] <= np.pi
            assert np.all(np.diff(sols[:, 2]) > 0)  # sorted by alpha, no repeats


@settings(max_examples=60)
@given(theta=st.lists(st.floats(-np.pi, np.pi), min_size=3, max_size=3))
def test_every_transversal_assembly_mode_is_found(theta):
    robot = Planar3RRR()
    sols = robot.fk(theta)
    for ref in scan_solutions(robot, theta, n=4000):
        assert min((same_pose(s, ref) for s in sols), default=np.inf) < 1e-7, (theta, ref, sols)
    for s in sols:
        assert max(leg_errors(robot, theta, s)) < 1e-9


def test_six_assembly_modes_of_fig12a_in_mode_ppp():
    # the notebook's example: the six real solutions of the degree-6 univariate
    robot = Planar3RRR()
    theta = robot.ik(50.0, 50.0, np.radians(30), "+++")
    sols = robot.fk(theta)
    ref = scan_solutions(robot, theta)
    assert len(sols) == len(ref) == 6
    for r in ref:
        assert min(same_pose(s, r) for s in sols) < 1e-9


def test_fk_of_unassemblable_angles_is_empty():
    robot = Planar3RRR()
    theta = np.radians([90.0, 210.0, 330.0])  # every elbow pointing away from the centre
    assert robot.fk(theta).shape == (0, 3)
    assert len(scan_solutions(robot, theta)) == 0


def test_solutions_near_alpha_pi_are_wrapped_and_not_repeated():
    robot = Planar3RRR(SA=170.0, L=130.0, R=150.0, r=130.0)
    pose = (10.0, -5.0, np.pi - 1e-13)
    for mode in MODES:
        try:
            theta = robot.ik(*pose, mode)
        except ValueError:
            continue
        sols = robot.fk(theta)
        near = [s for s in sols if same_pose(s, pose) < 1e-8]
        assert len(near) == 1 and -np.pi < near[0][2] <= np.pi


@pytest.mark.parametrize("k", [-320, -101, 0, 97, 320])
def test_scale_invariance(k, rng):
    """A robot scaled by 2^k has the same angles, poses scaled by 2^k, areas by 4^k."""
    base, scaled, f = Planar3RRR(), Planar3RRR(*(v * 2.0**k for v in (170.0, 130.0, 290.0, 130.0))), 2.0**k
    pose = np.array([40.0, -30.0, 0.4])
    theta = base.ik(*pose, "+-+")
    np.testing.assert_allclose(scaled.ik(pose[0] * f, pose[1] * f, pose[2], "+-+"), theta, rtol=1e-13, atol=1e-13)
    a, b = base.fk(theta), scaled.fk(theta)
    assert a.shape == b.shape
    np.testing.assert_allclose(b[:, :2] / f, a[:, :2], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(b[:, 2], a[:, 2], atol=1e-9)
    np.testing.assert_allclose(scaled.workspace_area(0.3) / f**2, base.workspace_area(0.3), rtol=1e-12)
    np.testing.assert_allclose(
        np.array(scaled.singularity(pose[0] * f, pose[1] * f, pose[2])), np.array(base.singularity(*pose)), rtol=1e-10
    )


# ------------------------------------------------------------------------------------------ degenerate cases
def test_self_motion_translation_when_R_equals_r_and_angles_equal():
    """R = r and theta_1 = theta_2 = theta_3: the elbows are a translated base, the platform slides on a circle."""
    robot = Planar3RRR(r=290.0)
    with pytest.raises(
        SelfMotion,
        match=r"continuum of platform poses, not a finite list: the elbows E_1, E_2, E_3 "
        r"form a copy of the platform triangle, so at alpha = 0 rad the platform "
        r"translates on a circle of radius L = 130 mm about \(149\.189, 81\.5023\) "
        r"mm .*besides it, 2 isolated pose",
    ) as info:
        robot.fk([0.5, 0.5, 0.5])
    poses = info.value.poses
    assert poses.shape == (8, 3) and np.ptp(poses[:, :2], axis=0).min() > 100  # really a circle of poses
    np.testing.assert_allclose(np.hypot(poses[:, 0] - 149.18903552, poses[:, 1] - 81.50234156), 130.0, atol=1e-6)
    for pose in np.vstack([poses, info.value.isolated]):
        assert max(leg_errors(robot, [0.5, 0.5, 0.5], pose)) < 1e-9
    isolated = info.value.isolated
    assert isolated.shape == (2, 3) and np.all(np.abs(isolated[:, 2]) > 0.4)
    for ref in scan_solutions(robot, [0.5, 0.5, 0.5]):
        if abs(ref[2]) > 1e-3:  # the isolated modes, away from the continuum at alpha = 0
            assert min(same_pose(s, ref) for s in isolated) < 1e-8


def test_self_motion_rotation_about_coinciding_elbows():
    """S_A = R and L = r with every elbow at the centre: the platform turns freely about it."""
    robot = Planar3RRR(SA=290.0, L=130.0, R=290.0, r=130.0)
    theta = np.radians([270.0, 30.0, 150.0])
    with pytest.raises(
        SelfMotion,
        match="for every orientation alpha there is a pose: the platform moves with the "
        r"actuators locked \(a self-motion, a type II singularity; SelfMotion",
    ) as info:
        robot.fk(theta)
    poses = info.value.poses
    assert len(poses) >= 6 and np.ptp(poses[:, 2]) > 4.0
    np.testing.assert_allclose(poses[:, :2], 0.0, atol=1e-9)
    assert len(info.value.isolated) == 0


def test_nearly_a_self_motion_is_a_finite_list():
    robot = Planar3RRR(r=290.0)
    theta = [0.5, 0.5 + 1e-4, 0.5]
    sols = robot.fk(theta)
    assert 1 <= len(sols) <= 6
    for s in sols:
        assert max(leg_errors(robot, theta, s)) < 1e-9


def reflected_configuration(robot, seed=3):
    """Actuated angles whose elbows form a mirror image of the platform triangle (found by fsolve)."""
    u = np.stack([np.cos(P.PHI), np.sin(P.PHI)], -1)

    def equations(p):
        E = robot.elbows(p[:3])
        M = np.array([[np.cos(2 * p[3]), np.sin(2 * p[3])], [np.sin(2 * p[3]), -np.cos(2 * p[3])]])
        return np.concatenate(
            [(E[1] - E[0]) - robot.r * M @ (u[1] - u[0]), (E[2] - E[0]) - robot.r * M @ (u[2] - u[0])]
        )

    rng = np.random.default_rng(seed)
    for _ in range(200):
        p, _, ier, _ = fsolve(equations, rng.uniform(-np.pi, np.pi, 4), full_output=True, xtol=1e-15)
        if ier == 1 and np.abs(equations(p)).max() < 1e-12:
            return p[:3]
    raise AssertionError("no reflected configuration found")


def test_reflected_elbow_triangle_has_six_assembly_modes():
    """The elbows form the platform triangle mirrored: the linear step of the elimination is singular for every
    alpha (the univariate vanishes identically), yet the robot has six isolated assembly modes, one pair at each
    orientation where two leg circles coincide. The first landing returned none and called it degenerate."""
    robot = Planar3RRR(250.0, 220.0, 140.0, 140.0)
    theta = reflected_configuration(robot)
    sols = robot.fk(theta)
    assert len(sols) == 6
    for s in sols:
        assert max(leg_errors(robot, theta, s)) < 1e-9
    # each solution is confirmed from an independent start
    for s in sols:
        p = fsolve(lambda v: leg_residuals(robot, theta, v), s + [0.5, -0.5, 1e-3])
        assert same_pose(p, s) < 1e-7


def pair_configuration(robot, alpha, psi, mode3):
    """A pose whose passive links 1 and 2 are parallel: then E_1 - E_2 = P_1 - P_2, one side of the elbow
    triangle equals the platform's, and at this alpha the circles of legs 1 and 2 coincide (built here by hand)."""
    phi = np.radians(PHI_DEG)
    off = robot.r * np.stack([np.cos(alpha + phi), np.sin(alpha + phi)], -1) + robot.L * np.array(
        [np.cos(psi), np.sin(psi)]
    )
    B = robot.R * np.stack([np.cos(phi), np.sin(phi)], -1)
    c1, c2 = B[0] - off[0], B[1] - off[1]  # C lies S_A from both: intersect two circles
    d = c2 - c1
    dist = np.hypot(*d)
    h = math.sqrt(robot.SA**2 - (dist / 2) ** 2)
    C = (c1 + c2) / 2 + h * np.array([-d[1], d[0]]) / dist
    E = C + off
    theta = [math.atan2(*(E[i] - B[i])[::-1]) for i in (0, 1)]
    theta.append(robot.ik(C[0], C[1], alpha, "++" + mode3)[2])
    return np.array([C[0], C[1], alpha]), np.array(theta)


@pytest.mark.parametrize(
    "alpha, psi, mode3", [(0.25, -1.3, "+"), (0.25, -1.3, "-"), (-0.4, -2.0, "+"), (0.1, -0.9, "-")]
)
def test_one_side_of_the_elbow_triangle_equal_to_the_platform_side(alpha, psi, mode3):
    """|E_1 - E_2| = r sqrt(3): at the pose's own orientation the circles of legs 1 and 2 coincide and the linear
    step of the elimination is singular; the pose comes from intersecting circles instead (the first landing lost it)."""
    robot = Planar3RRR()
    pose, theta = pair_configuration(robot, alpha, psi, mode3)
    E = robot.elbows(theta)
    assert abs(np.hypot(*(E[0] - E[1])) - robot.r * math.sqrt(3)) < 1e-9
    assert max(leg_errors(robot, theta, pose)) < 1e-9
    sols = robot.fk(theta)
    assert min(same_pose(s, pose) for s in sols) < 1e-9
    for s in sols:
        assert max(leg_errors(robot, theta, s)) < 1e-9
    for ref in scan_solutions(robot, theta):
        assert min(same_pose(s, ref) for s in sols) < 1e-7


# ------------------------------------------------------------------------------------------ the clever pieces


def near_type2_singularity(robot, alpha=0.5235987755982988, mode="+-+"):  # 30 deg
    """A pose 0.01 mm from the type II locus: two assembly modes nearly merge there (a near-double root)."""
    f = lambda x: float(robot.singularity(x, 0.0, alpha, mode)[1])  # noqa: E731
    x0 = brentq(f, 111.5, 112.0, xtol=1e-14)
    return np.array([x0 + 0.01, 0.0, alpha])


def test_polishing_recovers_the_modes_near_a_type2_singularity():
    robot = Planar3RRR()
    pose = near_type2_singularity(robot)
    theta = robot.ik(*pose, "+-+")
    sols = robot.fk(theta)
    assert len(sols) == 4
    assert min(same_pose(s, pose) for s in sols) < 1e-9
    for ref in scan_solutions(robot, theta):
        assert min(same_pose(s, ref) for s in sols) < 1e-7


def test_fk_rejects_bad_theta():
    robot = Planar3RRR()
    with pytest.raises(ValueError, match="theta must have 3 entries"):
        robot.fk([0.0, 1.0])
    with pytest.raises(ValueError, match="theta must have 1 dimension"):
        robot.fk(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="theta must be finite"):
        robot.fk(np.array([0.0, np.nan, 1.0]))


# ------------------------------------------------------------------------------------------ self-motions in detail
def table5_self_motion(sign=1.0):
    """Table 5's own robot has a translational self-motion: elbows on the circle of radius r about the origin,
    turned by beta with cos(beta) = (R^2 + r^2 - S_A^2) / (2 R r), so that every |E_i - B_i| = S_A."""
    robot = Planar3RRR()
    beta = sign * math.acos((robot.R**2 + robot.r**2 - robot.SA**2) / (2 * robot.R * robot.r))
    E = robot.r * np.stack([np.cos(beta + P.PHI), np.sin(beta + P.PHI)], -1)
    d = E - robot.base_joints
    np.testing.assert_allclose(np.hypot(d[:, 0], d[:, 1]), robot.SA, rtol=1e-14)
    return robot, beta, np.arctan2(d[:, 1], d[:, 0])


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_table5_robot_has_a_self_motion(sign):
    robot, beta, theta = table5_self_motion(sign)
    with pytest.raises(
        SelfMotion,
        match=rf"^theta = \[{theta[0]:.6g}, {theta[1]:.6g}, {theta[2]:.6g}\] rad gives a "
        rf"continuum .* so at alpha = {beta:.6g} rad the platform translates on a "
        r"circle of radius L = 130 mm about \(0, 0\) mm \(a self-motion, a type II "
        r"singularity; besides it, 2 isolated pose\(s\); SelfMotion\.poses holds a "
        r"sample\)$",
    ) as info:
        robot.fk(theta)
    poses = info.value.poses
    # eight poses evenly spaced around the circle |C| = L, starting at psi = 0, all at alpha = beta
    np.testing.assert_allclose(
        poses[:, 0] + 1j * poses[:, 1], robot.L * np.exp(1j * np.linspace(0, 2 * np.pi, 8, endpoint=False)), atol=1e-9
    )
    np.testing.assert_allclose(poses[:, 2], beta, atol=1e-12)
    for pose in np.vstack([poses, info.value.isolated]):
        assert max(leg_errors(robot, theta, pose)) < 1e-9
    isolated = info.value.isolated
    assert np.all(np.abs(isolated[:, 2] - beta) > 0.5) and np.all(np.diff(isolated[:, 2]) > 0)
    for ref in scan_solutions(robot, theta):
        if abs(math.remainder(ref[2] - beta, 2 * math.pi)) > 1e-3:
            assert min(same_pose(s, ref) for s in isolated) < 1e-8


def test_one_pose_of_floats_takes_the_scalar_path(monkeypatch):
    """Issue 15: plain numbers skip the array checks (the same formulas on floats); anything else is checked."""
    robot = Planar3RRR()
    want = robot.ik(50.0, 50.0, 0.5, "+-+"), robot.ik_all(50.0, 50.0, 0.5)

    def no_arrays(*args, **kwargs):
        raise AssertionError("the array path was taken")

    theta = robot.ik(50.0, 50.0, 0.5, "+-+")
    poses = robot.fk(theta)
    for module in (P_fk, P_ik, P_model, P_robot):  # every module that checks arrays
        if hasattr(module, "finite_array"):
            monkeypatch.setattr(module, "finite_array", no_arrays)
    np.testing.assert_array_equal(robot.fk(theta), poses)  # a finite float64 array of 3
    for bad in (list(theta), theta.astype(np.float32), np.append(theta, 0.0), np.array([0.0, np.nan, 1.0])):
        with pytest.raises(AssertionError, match="array path"):
            robot.fk(bad)
    np.testing.assert_array_equal(robot.ik(50.0, 50, np.float64(0.5), "+-+"), want[0])
    np.testing.assert_array_equal(robot.ik_all(50, 50.0, 0.5), want[1])
    for x in (np.array(50.0), [50.0], True, 2**1001):
        with pytest.raises(AssertionError, match="array path"):
            robot.ik(x, 50.0, 0.5)
        with pytest.raises(AssertionError, match="array path"):
            robot.ik_all(50.0, x, 0.5)
        with pytest.raises(AssertionError, match="array path"):
            robot.ik_all(50.0, 50.0, x)
    with pytest.raises(AssertionError, match="array path"):
        robot.ik_all(x, 50.0, 0.5)
    with pytest.raises(AssertionError, match="array path"):
        robot.ik(50.0, float("nan"), 0.5)


# ------------------------------------------------------------------------------------------ near a self-motion
def exact_self_motions():
    """(robot, theta) at self-motions: translations (R = r with equal angles on two robots, and Table 5's own)
    and a rotation (S_A = R, L = r, every elbow at the centre)."""
    cases = []
    for robot in (Planar3RRR(r=290.0), Planar3RRR(SA=200.0, L=150.0, R=250.0, r=250.0)):
        cases += [(robot, np.full(3, t)) for t in (0.5, 1.0, -2.0)]
    cases += [table5_self_motion(sign)[::2] for sign in (1.0, -1.0)]
    return cases + [(Planar3RRR(SA=290.0, L=130.0, R=290.0, r=130.0), np.radians([270.0, 30.0, 150.0]))]


DIRECTIONS = ([0.0, 1.0, 0.0], [1.0, -0.5, 0.3], [-0.2, 0.7, 1.0])


def exact_pose(robot, theta, pose):
    """The exact assembly mode nearest a pose: Newton's method in 50-digit arithmetic (mpmath), written out here."""
    mpmath = pytest.importorskip("mpmath")
    with mpmath.workdps(50):
        phi = [mpmath.radians(p) for p in PHI_DEG]
        E = [
            (robot.R * mpmath.cos(p) + robot.SA * mpmath.cos(t), robot.R * mpmath.sin(p) + robot.SA * mpmath.sin(t))
            for p, t in zip(phi, [mpmath.mpf(float(t)) for t in theta])
        ]

        def legs(x, y, a):
            return [
                (x + robot.r * mpmath.cos(a + p) - ex) ** 2 + (y + robot.r * mpmath.sin(a + p) - ey) ** 2 - robot.L**2
                for (ex, ey), p in zip(E, phi)
            ]

        X = mpmath.findroot(legs, [mpmath.mpf(float(v)) for v in pose], tol=mpmath.mpf(10) ** -40, maxsteps=100)
        return np.array([float(v) for v in X])


def smallest_gap(X):
    """The smallest distance between two rows of X (inf for fewer than two): same_pose over the pairs."""
    return min((same_pose(a, b) for i, a in enumerate(X) for b in X[:i]), default=math.inf)


def near_self_motion_outcome(robot, theta):
    """fk's answer at theta, checked: at most six poses, each closing every leg to the tolerance, none repeated;
    or SelfMotion naming the distances and the limit. Returns the number of poses, or None for SelfMotion."""
    tol = FK_RESIDUAL_TOL * (robot.SA + robot.L) + 1e-12
    try:
        sols = robot.fk(theta)
    except SelfMotion as info:
        message = str(info)
        if "continuum" in message:  # the exact case, within its own tolerance
            return None
        assert re.search(r"is \S+ mm from a self-motion .* within FK_RANK_TOL \* .* no finite list", message), message
        assert len(info.poses) >= 1 and len(info.poses) + len(info.isolated) <= 6
        for s in np.vstack([info.poses, info.isolated]):
            assert max(leg_errors(robot, theta, s)) <= tol
        return None
    assert len(sols) <= 6, (theta, sols)
    for s in sols:
        assert max(leg_errors(robot, theta, s)) <= tol
    assert smallest_gap(sols) > P.FK_RANK_TOL * robot._scale, sols  # no mode twice
    return len(sols)


@pytest.mark.parametrize("case", range(9))
def test_near_a_self_motion_at_most_six_poses_or_self_motion(case):
    """Issue 23: 1e-3 .. 1e-12 rad from a self-motion the residual is nearly flat along a near-continuum of poses;
    fk used to return up to 16 near-copies there, each passing the residual check. Now at most six distinct modes
    come back while the tolerance tells them apart (every offset down to 1e-5 rad), and SelfMotion where it
    cannot (1e-10 rad and closer)."""
    robot, theta0 = exact_self_motions()[case]
    for direction in DIRECTIONS:
        offsets = {k: theta0 + 10.0**-k * np.array(direction) for k in np.arange(3.0, 12.6, 0.5)}
        counts = {k: near_self_motion_outcome(robot, theta) for k, theta in offsets.items()}
        assert all(counts[k] is not None for k in (3, 4, 5)), counts
        assert all(counts[k] is None for k in (10, 11, 12)), counts


def test_the_issue_23_case_is_refused_with_the_distance_and_the_limit():
    robot = Planar3RRR(r=290.0)
    theta = [0.5, 0.5 + 1e-9, 0.5]
    with pytest.raises(
        SelfMotion,
        match=r"^theta = \[0\.5, 0\.5, 0\.5\] rad is 5\.78e-08 mm from a self-motion .* within FK_RANK_TOL \* 290 "
        r"= 0\.00029 mm\) and the residual check fixes 4 of the 6 poses only to \S+ mm, above FK_RANK_TOL",
    ) as info:
        robot.fk(theta)
    assert len(info.value.poses) == 4 and len(info.value.isolated) == 2
    assert np.all(np.abs(info.value.isolated[:, 2]) > 0.4)  # the two modes away from the near-continuum


def test_switching_the_resolution_off_returns_more_than_six_poses(monkeypatch):
    """The check above fails without the conditioning-aware merge and refusal: the raw candidates come back."""
    monkeypatch.setattr(P_fk, "_resolve", lambda robot, theta, rows, *rest: rows)
    robot = Planar3RRR(r=290.0)
    assert len(robot.fk([0.5, 0.5 + 1e-9, 0.5])) > 6
    with pytest.raises(AssertionError):
        near_self_motion_outcome(robot, [0.5, 0.5 + 1e-8, 0.5])


@pytest.mark.parametrize("case, k", [(0, 7), (0, 8), (4, 8), (6, 7), (8, 8)])
def test_modes_resolved_near_a_self_motion_are_distinct_and_within_the_stated_accuracy(case, k):
    """Each pose returned 1e-7 or 1e-8 rad from a self-motion lies within FK_RANK_TOL of an exact mode (50-digit
    Newton from it), and no two of them polish to the same mode."""
    robot, theta0 = exact_self_motions()[case]
    theta = theta0 + 10.0**-k * np.array(DIRECTIONS[1])
    sols = robot.fk(theta)
    assert 2 <= len(sols) <= 6
    exact = np.array([exact_pose(robot, theta, s) for s in sols])
    for s, x in zip(sols, exact):
        assert same_pose(s, x) <= P.FK_RANK_TOL * robot._scale
    assert smallest_gap(exact) > 1e-3
