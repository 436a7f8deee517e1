"""Part II of the report as printed (kin.report): where each formula goes wrong, and that kin follows Appendix F."""

import math

import numpy as np
import pytest
import sympy as sp

from kin import report
from kin.parallel import MODES, Planar3RRR

ROBOT = Planar3RRR(**report.TABLE5)
X, Y, A = sp.symbols("X_c Y_c alpha", real=True)
R_, r_ = sp.symbols("R r", positive=True)


def correct_leg_vectors():
    """P_i - B_i of Appendix F's code, symbolically: Base + Platform with the angles in rad."""
    out = []
    for i in range(3):
        b = sp.pi / 2 + i * 2 * sp.pi / 3
        base = (-R_ * sp.cos(b), -R_ * sp.sin(b))
        platform = (
            X - r_ * sp.cos(A + 3 * sp.pi / 2 + i * 2 * sp.pi / 3),
            Y - r_ * sp.sin(A + 3 * sp.pi / 2 + i * 2 * sp.pi / 3),
        )
        out.append((base[0] + platform[0], base[1] + platform[1]))
    return out


def test_table5_is_the_default_robot():
    assert report.TABLE5 == {"SA": 170.0, "L": 130.0, "R": 290.0, "r": 130.0}
    assert ROBOT == Planar3RRR()


def test_printed_leg_vectors_at_home_make_the_home_pose_unreachable():
    printed = np.array(report.leg_vectors_as_printed(0.0, 0.0, 0.0, 290.0, 130.0), dtype=float)
    np.testing.assert_allclose(printed, [[130.0, 290.0], [186.15, -32.42], [-316.15, -32.42]], atol=0.01)
    assert math.hypot(*printed[0]) == pytest.approx(317.8, abs=0.05)
    assert math.hypot(*printed[0]) > ROBOT.SA + ROBOT.L
    code = report.appendix_f_leg_vectors(0.0, 0.0, 0.0)
    np.testing.assert_allclose(code, [[0.0, -160.0], [138.564, 80.0], [-138.564, 80.0]], atol=1e-3)
    np.testing.assert_allclose(code, ROBOT.platform_joints(0.0, 0.0, 0.0) - ROBOT.base_joints, atol=1e-12)
    ROBOT.ik(0.0, 0.0, 0.0)  # kin: the home pose is reachable


def test_printed_leg_vectors_are_wrong_symbolically():
    printed = report.leg_vectors_as_printed(X, Y, A, R_, r_)
    for leg, (p, c) in enumerate(zip(printed, correct_leg_vectors()), start=1):
        gaps = [sp.simplify(sp.expand_trig(p[k] - c[k])) for k in (0, 1)]
        assert any(g != 0 for g in gaps), f"leg {leg}"
    # every leg, at some pose, with numbers
    rng = np.random.default_rng(0)
    x, y, a = rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-1, 1)
    printed = np.array(report.leg_vectors_as_printed(x, y, a, 290.0, 130.0), dtype=float)
    assert np.all(np.abs(printed - report.appendix_f_leg_vectors(x, y, a)).max(axis=1) > 10.0)


def test_kin_follows_appendix_f():
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(-100, 100, 200), rng.uniform(-100, 100, 200), rng.uniform(-0.8, 0.8, 200)])
    code = report.appendix_f_leg_vectors(pts[:, 0], pts[:, 1], pts[:, 2])
    np.testing.assert_allclose(
        code, ROBOT.platform_joints(pts[:, 0], pts[:, 1], pts[:, 2]) - ROBOT.base_joints, atol=1e-11
    )
    theta_f = report.appendix_f_theta(pts[:, 0], pts[:, 1], pts[:, 2])
    theta_g = report.appendix_g_theta(pts[:, 0], pts[:, 1], pts[:, 2])
    ok = ROBOT.reachable(pts[:, 0], pts[:, 1], pts[:, 2])
    assert 50 < ok.sum() < 200
    assert np.array_equal(np.isfinite(theta_f).all(axis=1), ok)
    assert np.array_equal((theta_g.imag == 0).all(axis=1), ok)  # Appendix G's reality test is reach
    diff = lambda a, b: np.abs(np.angle(np.exp(1j * (a - b))))  # noqa: E731
    assert diff(theta_f[ok], ROBOT.ik(*pts[ok].T, "+++")).max() < 1e-9  # Appendix F: mode +++
    assert diff(theta_g[ok].real, ROBOT.ik(*pts[ok].T, "---")).max() < 1e-9  # Appendix G: mode ---
    assert diff(theta_f[ok], theta_g[ok].real).min() > 1e-3  # two different working modes


def test_eq36_puts_p1_at_alpha_not_alpha_plus_90_degrees():
    for alpha in (0.0, 0.4, -1.1):
        printed = report.eq36_platform_directions(alpha)
        assert math.remainder(printed[0] - alpha, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        P1 = ROBOT.platform_joints(0.0, 0.0, alpha)[0]
        assert math.atan2(P1[1], P1[0]) == pytest.approx(math.remainder(alpha + math.pi / 2, 2 * math.pi), abs=1e-12)
    assert [sp.simplify(d - A) for d in report.eq36_platform_directions(A)] == [2 * sp.pi, 4 * sp.pi / 3, 8 * sp.pi / 3]


def test_third_leg_y_flips_sign_when_the_values_are_substituted():
    symbolic = report.leg_vectors_as_printed(X, Y, A, 290, 130)
    substituted = report.leg_vectors_substituted(X, Y, A)
    assert sp.simplify(symbolic[2][1] - substituted[2][1] - 260 * sp.cos(A + sp.pi / 6)) == 0
    for k in (0, 1):  # the other components agree
        assert sp.simplify(sp.expand_trig(symbolic[k][0] - substituted[k][0])) == 0
        assert sp.simplify(sp.expand_trig(symbolic[k][1] - substituted[k][1])) == 0
    assert float(substituted[2][1].subs({X: 0, Y: 0, A: 0})) == pytest.approx(-257.58, abs=0.01)
    assert float(symbolic[2][1].subs({X: 0, Y: 0, A: 0})) == pytest.approx(-32.42, abs=0.01)


def test_eq40_theta2_uses_another_angle_than_its_vector():
    theta = report.eq40_theta(X, Y, A)
    vector = report.leg_vectors_substituted(X, Y, A)
    assert sp.simplify(theta[0] - sp.atan2(vector[0][1], vector[0][0])) == 0
    assert sp.simplify(theta[2] - sp.atan2(vector[2][1], vector[2][0])) == 0
    numbers = {X: 10, Y: -20, A: sp.pi / 6}
    assert abs(float((theta[1] - sp.atan2(vector[1][1], vector[1][0])).subs(numbers))) > 0.04  # 2.5 deg
    # and Eq. 40 is not an actuated angle at all: the legs do not close
    t = np.array([float(v) for v in report.eq40_theta(50.0, 50.0, np.radians(30))])
    assert np.abs(ROBOT.leg_lengths(50.0, 50.0, np.radians(30), t) - ROBOT.L).min() > 10.0


def test_eq47_with_plus_e3_squared_does_not_close_the_legs():
    e1, e2, e3, t = sp.symbols("e1 e2 e3 t", real=True)
    quadratic = (e3 - e2) * t**2 + 2 * e1 * t + (e2 + e3)  # Eq. 46, correct as printed
    assert sp.expand(sp.discriminant(quadratic, t) / 4 - (e1**2 + e2**2 - e3**2)) == 0
    d = ROBOT.platform_joints(50.0, 50.0, np.radians(30)) - ROBOT.base_joints
    e = report.eq43_coefficients(d[:, 0], d[:, 1], ROBOT.SA, ROBOT.L)
    for theta in report.eq47_as_printed(*e):
        assert np.abs(ROBOT.leg_lengths(50.0, 50.0, np.radians(30), theta) - ROBOT.L).min() > 1.0
    # the printed root is real everywhere, even far out of reach
    far = ROBOT.platform_joints(400.0, 0.0, 0.0) - ROBOT.base_joints
    assert np.isfinite(report.eq47_as_printed(*report.eq43_coefficients(far[:, 0], far[:, 1], 170.0, 130.0))).all()
    # with the minus, the same formula is kin's IK
    root = np.sqrt(e[0] ** 2 + e[1] ** 2 - e[2] ** 2)
    for sign, mode in ((1, "+++"), (-1, "---")):
        theta = 2 * np.arctan((-e[0] + sign * root) / (e[2] - e[1]))
        assert np.abs(np.angle(np.exp(1j * (theta - ROBOT.ik(50.0, 50.0, np.radians(30), mode))))).max() < 1e-9
    assert set(MODES) >= {"+++", "---"}


@pytest.mark.parametrize("alpha_deg, kept", [(15, 1699), (30, 1380), (45, 787), (60, 298), (75, 31)])
def test_appendix_g_points_leaves_unused_columns_at_the_origin(alpha_deg, kept):
    pts = report.appendix_g_points(np.radians(alpha_deg))
    assert pts.shape == (2, max(360, kept))
    assert int((~np.all(pts == 0, axis=0)).sum()) == kept - 1  # the grid's own (0, 0) is one kept point
    assert int(np.all(pts[:, kept:] == 0)) == 1  # the rest: zeros, plotted at the origin
    g = np.arange(-150.0, 151.0, 6.0)
    GX, GY = np.meshgrid(g, g, indexing="ij")
    assert ROBOT.reachable(GX, GY, np.radians(alpha_deg)).sum() == kept
    np.testing.assert_array_equal(
        pts[:, :kept], np.stack([GX, GY]).reshape(2, -1)[:, ROBOT.reachable(GX, GY, np.radians(alpha_deg)).ravel()]
    )
