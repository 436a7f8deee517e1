"""Part I of the report as printed (kin.report): each formula where it is right, and where it goes wrong."""

import numpy as np
import pytest
import sympy as sp

from kin import report as R
from kin.lynx import DIMENSIONS, THETA, Lynxmotion
from kin.mdh import cumulative, dh_transform, mdh_transform

ARM = Lynxmotion()
ARM0 = Lynxmotion(L3=0.0)


def vanishes(M):
    """An identically zero matrix of trigonometric polynomials (sums of angles expanded)."""
    return M.applyfunc(lambda e: sp.expand(sp.expand_trig(e))) == sp.zeros(*M.shape)


def miss(arm, q, pose):
    """Distance (mm) from where q puts the end of the chain to the pose's position."""
    return float(np.linalg.norm(arm.fk(q)[:3] - np.asarray(pose)[:3]))


# ----------------------------------------------------------------------------------------------- forward kinematics


def test_table1_is_the_symbolic_table_of_kin():
    rows = ARM.dh_table(symbolic=True)
    for printed, row in zip(R.TABLE1, rows):
        assert printed.joint == row.n
        assert printed.a == row.a and printed.d == row.d and printed.theta == row.theta
        assert sp.pi * printed.alpha_deg / 180 == row.alpha
    assert R.TABLE1[3].a == DIMENSIONS[2] and R.TABLE1[2].a == DIMENSIONS[1]  # a_3 = L2, a_2 = L1


def test_section_1_3_lists_another_forearm():
    assert R.SECTION_1_3.L2 == 400.0 and ARM.L2 == 300.0
    assert R.SECTION_1_3.theta2_deg == (0.0, 180.0)
    np.testing.assert_allclose(np.degrees(ARM.limits[1]), R.SECTION_1_3.theta2_deg)


def test_printed_t45_has_the_wrong_sign_and_misses_eq6():
    T45 = ARM.symbolic_transforms(symbolic_dimensions=True)
    links = [mdh_transform(r.alpha, r.a, r.theta, r.d) for r in ARM.dh_table(symbolic=True)]
    assert links[4][1, 3] == -DIMENSIONS[3] and R.T45_printed()[1, 3] == DIMENSIONS[3]
    assert sp.simplify(R.T45_printed() - links[4]) == sp.Matrix(
        4, 4, lambda i, j: 2 * DIMENSIONS[3] if (i, j) == (1, 3) else 0
    )
    printed = cumulative(links[:4] + [R.T45_printed()])[-1]
    x_printed = printed[0, 3].subs(dict(zip(DIMENSIONS, ARM.dimensions)))
    assert sp.simplify(x_printed - R.eq6()[0]) != 0
    assert sp.simplify(T45[-1][0, 3].subs(dict(zip(DIMENSIONS, ARM.dimensions))) - R.eq6()[0]) == 0


def test_eq6_is_right():
    P = ARM.symbolic_position()
    for i in range(3):
        assert sp.simplify(P[i] - R.eq6()[i]) == 0
    assert R.eq6()[3] == THETA[1] + THETA[2] + THETA[3] and R.eq6()[4] == THETA[4]


def test_appendix_a_distal_chain_gives_the_same_end_frame_as_table1():
    deg = {t: th * 180 / sp.pi for t, th in zip(R.APPENDIX_A_T, THETA)}  # Appendix A works in degrees
    distal = [L.subs(deg) for L in R.appendix_a_links()]
    assert vanishes(cumulative(distal)[-1] - ARM.symbolic_fk(symbolic_dimensions=True))  # the same T05
    # built with kin.mdh.dh_transform (radians) it is the same chain
    for (a, alpha, d, _), theta, link in zip(R.APPENDIX_A_ROWS, THETA, distal):
        assert vanishes(dh_transform(sp.pi * alpha / 180, a, theta, d) - link)
    # but other intermediate frames: distal {2} is at the elbow, modified {2} at the shoulder
    distal_frames = cumulative(distal)
    modified = ARM.symbolic_transforms(symbolic_dimensions=True)
    assert vanishes(distal_frames[1][:3, 3] - modified[2][:3, 3])
    assert not vanishes(distal_frames[1][:3, 3] - modified[1][:3, 3])


def test_distal_val_is_dh_transform_in_degrees(rng):
    a, alpha, d, t = 120.0, 35.0, -40.0, 210.0
    numeric = np.array(R.distal_val(a, alpha, d, t).evalf(), dtype=float)
    np.testing.assert_allclose(numeric, dh_transform(np.radians(alpha), a, np.radians(t), d), atol=1e-12)


def test_appendix_a_ef_pitch_is_the_wrong_sum():
    t = R.APPENDIX_A_T
    assert R.appendix_a_ef_pitch() == t[2] + t[3] + t[4]
    q = np.radians([10.0, 20.0, 30.0, 40.0, 50.0])
    printed = np.radians(30.0 + 40.0 + 50.0)
    assert ARM.fk(q)[3] == pytest.approx(np.radians(20.0 + 30.0 + 40.0)) and abs(printed - ARM.fk(q)[3]) > 0.5


def test_appendix_a_workspace_is_one_sphere():
    x, y, z = R.appendix_a_workspace()
    assert x.shape == (360, 360)
    r = np.sqrt(x**2 + y**2 + (z - 100.0) ** 2)
    assert np.ptp(r) < 1e-9 * r.mean()  # theta3 = theta4 = 359 deg everywhere: a surface
    arm400 = Lynxmotion(L2=400.0)
    np.testing.assert_allclose(
        arm400.fk([np.radians(7), np.radians(3.5), np.radians(359), np.radians(359), 0])[:3],
        [x[7, 7], y[7, 7], z[7, 7]],
        atol=1e-9,
    )


# ----------------------------------------------------------------------------------------------- inverse kinematics


def test_eq9_wrist_centre_is_right_only_without_offset():
    pose = np.array([350.0, 300.0, 250.0, 0.3, 0.0])
    X4, Z4 = R.eq9_wrist(pose, L3=0.0)
    assert X4 == np.hypot(350, 300) and Z4 == 250.0
    q = ARM.ik(pose)  # kin's wrist centre: joint 4's origin
    wrist = ARM.transforms(q)[3, :3, 3]
    X4, Z4 = R.eq9_wrist(pose, L3=150.0)
    assert abs(np.hypot(*wrist[:2]) - X4) > 40 and abs(wrist[2] - Z4) > 40
    assert miss(ARM, R.eq18(pose, L3=150.0), pose) > 50


def test_eq10_bracket_misprint():
    pose = R.TABLE2[1]
    printed = R.eq10_cos_theta_c(pose, L3=0.0)
    X4, Z4 = np.hypot(*pose[:2]), pose[2]
    repaired = (300**2 + 300**2 - (X4**2 + (Z4 - 100) ** 2)) / (2 * 300 * 300)
    assert printed == pytest.approx((300**2 + 300**2 - X4**2 + (Z4 - 100) ** 2) / (2 * 300 * 300))
    assert abs(printed - repaired) == pytest.approx(2 * 150.0**2 / (2 * 300 * 300))  # 2 (Z4 - d1)^2 / (2 L1 L2)
    assert abs(R.eq12_theta3(pose, L3=0.0) - (np.pi - np.arccos(repaired))) > 0.1
    far = R.eq12_theta3([10.0, 0.0, 700.0, 0.0, 0.0], L3=0.0)  # reachable, but the printed argument is 3
    assert np.isnan(far)


def test_eq14_and_eq15_sign_and_bracket():
    pose = R.TABLE2[1]
    t3_repaired = np.pi - np.arccos((300**2 + 300**2 - (np.hypot(*pose[:2]) ** 2 + 150.0**2)) / (2 * 300 * 300))
    t2_printed = R.eq14_theta2(pose, t3_repaired, L3=0.0)
    t2_minus = np.arctan2(150.0, np.hypot(*pose[:2])) - np.arctan2(
        300 * np.sin(t3_repaired), 300 + 300 * np.cos(t3_repaired)
    )
    q_plus = [np.arctan2(pose[1], pose[0]), t2_printed, t3_repaired, -t2_printed - t3_repaired, 0.0]
    q_minus = [np.arctan2(pose[1], pose[0]), t2_minus, t3_repaired, -t2_minus - t3_repaired, 0.0]
    assert miss(ARM0, q_plus, pose) > 100 and miss(ARM0, q_minus, pose) < 1e-9
    t4 = R.eq15_theta4(pose, L3=0.0)  # Eq. 15 repeats both misprints
    q15 = R.eq18(pose, L3=0.0)
    assert t4 == pytest.approx(q15[3]) and miss(ARM0, q15, pose) > 10
    np.testing.assert_allclose(q15[1] + q15[2] + q15[3], pose[3], atol=1e-12)


def test_eq17_is_not_the_base_angle():
    t1, t1b = R.eq17_theta1(R.TABLE2)
    np.testing.assert_allclose(t1b - t1, np.pi)
    right = np.arctan2(R.TABLE2[:, 1], R.TABLE2[:, 0])
    assert np.abs(t1 - right)[:4].min() > 0.04 and t1[4] == right[4] == 0.0  # only K4 (y = 0) comes out right
    assert np.isnan(R.eq17_theta1([0.0, 0.0, 300.0, 0, 0])[0])  # on the base axis: 0 / 0


def test_eq19_reproduces_table3_and_is_the_elbow_down_branch():
    np.testing.assert_allclose(R.eq19(R.TABLE2).round(4), R.TABLE3, atol=1e-12)
    np.testing.assert_allclose(R.eq19(R.TABLE2), ARM0.ik(R.TABLE2, elbow="down"), atol=1e-12)
    assert not ARM0.within_limits(R.eq19(R.TABLE2)).any()  # theta2 < 0 everywhere
    behind = np.array([-300.0, -200.0, 250.0, 0.0, 0.0])  # Px < 0: arctan(Py / Px) is off by pi
    assert miss(ARM0, R.eq19(behind), behind) > 2 * np.hypot(300, 200) - 1e-6
    assert miss(ARM0, R.get_ik(*behind), behind) < 1e-9  # the code's atan2 is right


def test_get_ik_is_the_code_behind_table3():
    q = np.array([R.get_ik(*k) for k in R.TABLE2])
    np.testing.assert_allclose(q.round(4), R.TABLE3, atol=1e-12)
    np.testing.assert_allclose(ARM0.fk(R.TABLE3).round(4), R.TABLE4, atol=1e-12)
    assert np.isnan(R.get_ik(900.0, 0.0, 100.0, 0.0, 0.0)).any()  # out of reach: no real arccos


def test_tables_are_read_only():
    for table in (R.TABLE2, R.TABLE3, R.TABLE4):
        with pytest.raises(ValueError, match="read-only"):
            table[0, 0] = 1.0
