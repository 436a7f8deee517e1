"""The piecewise polynomial (against scipy's PPoly and closed forms) and the piecewise Chebyshev fit."""

import math
import time
import warnings
from fractions import Fraction
from math import factorial

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

from kin import ppoly
from kin.ppoly import NORM_RTOL, PiecewiseChebyshev, PiecewisePolynomial, falling_factorial


@pytest.fixture
def curve(rng):
    return PiecewisePolynomial(rng.normal(size=(4, 6, 2)), rng.uniform(0.2, 3.0, 4), t0=-1.5)


def cubic_rest_to_rest(Q, T):
    """The free-motion cubic through keyframes Q (K, D) with durations T (K - 1,), built independently."""
    delta = np.diff(Q, axis=0)
    c = np.zeros((len(T), 4, Q.shape[1]))
    c[:, 0], c[:, 2], c[:, 3] = Q[:-1], 3 * delta / T[:, None] ** 2, -2 * delta / T[:, None] ** 3
    return PiecewisePolynomial(c, T)


# ----------------------------------------------------------------------------------- falling factorial


def test_falling_factorial_against_factorials():
    j = np.arange(10)
    for r in range(6):
        expected = [factorial(k) / factorial(k - r) if k >= r else 0.0 for k in j]
        np.testing.assert_array_equal(falling_factorial(j, r), expected)


def test_falling_factorial_huge_order_is_zero_and_quick():
    start = time.perf_counter()
    np.testing.assert_array_equal(falling_factorial(np.arange(8), 10**9), np.zeros(8))
    assert time.perf_counter() - start < 1.0  # r factors would take minutes; beyond max(j) all are 0


@pytest.mark.parametrize(
    "j, r, match",
    [
        ([1.5], 2, "non-negative integer powers"),
        ([-1], 2, "non-negative integer powers"),
        ([1e300], 3, "overflows floating point"),
        ([3], -1, "r must be >= 0"),
        ([3], 2.0, "r must be an integer"),
    ],
)
def test_falling_factorial_refuses(j, r, match):
    with pytest.raises(ValueError, match=match):
        falling_factorial(j, r)


# ----------------------------------------------------------------------------------- evaluation


def test_values_and_derivatives_agree_with_scipy(curve, rng):
    ref = curve.to_ppoly()
    t = np.concatenate([rng.uniform(curve.breaks[0], curve.breaks[-1], 500), curve.breaks])
    for nu in range(7):
        expected = ref.derivative(nu)(t) if nu else ref(t)
        np.testing.assert_allclose(curve(t, nu), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_properties_and_repr(curve):
    assert (curve.order, curve.dimensions) == (5, 2)
    assert curve.duration == pytest.approx(curve.durations.sum(), rel=1e-15)
    np.testing.assert_allclose(curve.breaks, -1.5 + np.concatenate([[0], np.cumsum(curve.durations)]))
    assert repr(curve).startswith("PiecewisePolynomial(4 segments of order 5, 2 dimension(s), t in [-1.5,")


def test_segment_of_boundaries():
    pp = PiecewisePolynomial([[[0.0]], [[1.0]], [[2.0]]], [1.0, 2.0, 3.0])
    k, tau = pp.segment_of([0.0, 1.0, 2.999, 3.0, 6.0, 6.0 + 1e-10])
    assert k.tolist() == [0, 1, 1, 2, 2, 2]  # a boundary belongs to the later segment
    np.testing.assert_allclose(tau, [0.0, 0.0, 1.999, 0.0, 3.0, 3.0])


def test_segment_values_are_one_sided():
    pp = cubic_rest_to_rest(np.array([[0.0], [1.0], [3.0]]), np.array([1.0, 2.0]))
    left, right = pp.segment_values([0], [1.0], 2), pp.segment_values([1], [0.0], 2)
    np.testing.assert_allclose(left, [[-6.0]])  # -6 delta / T^2 at the end of segment 0
    np.testing.assert_allclose(right, [[6 * 2.0 / 4.0]])  # +6 delta / T^2 at the start of segment 1
    np.testing.assert_allclose(pp([1.0], 2), right)  # the call takes the later segment
    np.testing.assert_allclose(pp.jumps(2), right - left)


@pytest.mark.parametrize(
    "k, tau, match",
    [
        ([0, 1], [0.5], "same shape"),
        ([2], [0.5], "segment indices 0..1"),
        ([0.5], [0.5], "segment indices"),
        ([-1], [0.5], "segment indices"),
        ([0], [1.5], "within each segment"),
        ([1], [-0.1], "within each segment"),
    ],
)
def test_segment_values_refuses(k, tau, match):
    with pytest.raises(ValueError, match=match):
        PiecewisePolynomial([[[0.0]], [[1.0]]], [1.0, 2.0]).segment_values(k, tau)


def test_derivatives_above_the_order_are_zero(curve):
    assert curve.derivative_coefficients(6).shape == (4, 0, 2)
    np.testing.assert_array_equal(curve([0.0, 1.0], 9), np.zeros((2, 2)))
    assert curve.integral_of_squared(6) == 0.0
    np.testing.assert_array_equal(curve.max_abs(7), [0.0, 0.0])
    np.testing.assert_array_equal(curve.jumps(8), np.zeros((3, 2)))


def test_evaluation_overflow_is_refused():
    pp = PiecewisePolynomial([[[0.0], [0.0], [1e300]]], [1e10])
    with pytest.raises(ValueError, match="values overflow floating point"):
        pp([1e10])
    with pytest.raises(ValueError, match="derivative nu = 2 overflow"):
        PiecewisePolynomial([[[0.0], [0.0], [1.7e308]]], [1.0]).derivative_coefficients(2)


# ----------------------------------------------------------------------------------- integrals


def test_integral_of_squared_against_quadrature(curve):
    for nu in range(4):
        ref = curve.to_ppoly().derivative(nu) if nu else curve.to_ppoly()
        total = sum(
            quad(lambda t, d=d, f=ref: f(t)[d] ** 2, a, b, epsabs=0, epsrel=1e-13)[0]
            for a, b in zip(curve.breaks[:-1], curve.breaks[1:])
            for d in range(2)
        )
        assert curve.integral_of_squared(nu) == pytest.approx(total, rel=1e-10)


def test_integral_of_squared_closed_forms():
    pp = PiecewisePolynomial([[[1.0], [2.0], [3.0]]], [2.0])  # 1 + 2 t + 3 t^2 on [0, 2]
    assert pp.integral_of_squared(1) == 152.0  # int_0^2 (2 + 6t)^2 dt, exactly
    assert pp.integral_of_squared(2) == 72.0  # int_0^2 36 dt
    # the rest-to-rest cubic: jerk -12 delta / T^3, so int jerk^2 = 144 delta^2 / T^5 per segment
    cubic = cubic_rest_to_rest(np.array([[0.0, 1.0], [2.0, -1.0]]), np.array([3.0]))
    assert cubic.integral_of_squared(3) == pytest.approx(144 * (4 + 4) / 3**5, rel=1e-14)
    assert cubic.integral_of_squared(2) == pytest.approx(12 * (4 + 4) / 3**3, rel=1e-14)  # 12 delta^2 / T^3


@pytest.mark.parametrize("T", [1e40, 1e-40])
def test_integral_of_squared_extreme_durations(T):
    # (t / T)^7 on [0, T]: int_0^T (t/T)^14 dt = T / 15; its derivative 7 t^6 / T^7 gives 49 / (13 T)
    c = np.zeros((1, 8, 1))
    c[0, 7, 0] = T**-7.0
    pp = PiecewisePolynomial(c, [T])
    assert pp.integral_of_squared(0) == pytest.approx(T / 15, rel=1e-12)
    assert pp.integral_of_squared(1) == pytest.approx(49 / (13 * T), rel=1e-12)


def test_integral_beyond_floating_point_is_refused():
    with pytest.raises(ValueError, match="exceeds the floating-point range"):
        PiecewisePolynomial([[[1e200], [1e200]]], [1e10]).integral_of_squared(0)


def test_scipy_integral_of_the_curve(curve):
    ref = curve.to_ppoly()
    segment = [
        quad(lambda t, d=d: curve([t])[0, d], a, b)[0]
        for a, b in zip(curve.breaks[:-1], curve.breaks[1:])
        for d in range(2)
    ]
    np.testing.assert_allclose(
        ref.integrate(curve.breaks[0], curve.breaks[-1]), np.array(segment).reshape(-1, 2).sum(axis=0), rtol=1e-10
    )


# ----------------------------------------------------------------------------------- jumps and continuity


def test_jumps_at_the_boundaries(curve):
    eps = 1e-7
    for nu in range(3):
        left = curve(curve.breaks[1:-1] - eps, nu)
        right = curve(curve.breaks[1:-1], nu)
        np.testing.assert_allclose(curve.jumps(nu), right - left, atol=1e-4)
    smooth = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [1.0]]], [1.0, 1.0])  # t, then 1 + t: C^1
    np.testing.assert_array_equal(smooth.jumps(0), [[0.0]])
    np.testing.assert_array_equal(smooth.jumps(1), [[0.0]])
    assert smooth.measured_continuity() == math.inf
    assert PiecewisePolynomial([[[0.0]]], [1.0]).jumps(0).shape == (0, 1)


def test_continuity_classes(rng):
    Q = rng.uniform(-2, 2, (5, 3))
    T = rng.uniform(0.5, 3.0, 4)
    assert cubic_rest_to_rest(Q, T).measured_continuity() == 1  # the acceleration jumps at the keyframes
    assert cubic_rest_to_rest(Q[:2], T[:1]).measured_continuity() == math.inf
    there_and_back = cubic_rest_to_rest(np.array([[0.0], [1.0], [0.0]]), np.array([2.0, 2.0]))
    assert there_and_back.measured_continuity() == 2  # -6D/T^2 on both sides; the jerk flips
    corner = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0])
    assert corner.measured_continuity() == 0
    gap = PiecewisePolynomial([[[0.0], [1.0]], [[1.5], [1.0]]], [1.0, 1.0])
    assert gap.measured_continuity() == -1


def test_continuity_tolerance():
    # a jump of 1e-12 in the slope of a curve whose slope is about 1
    pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [1.0 + 1e-12]]], [1.0, 1.0])
    assert pp.measured_continuity() == math.inf  # below JUMP_RTOL = 1e-10: rounding
    assert pp.measured_continuity(rtol=1e-14) == 0
    with pytest.raises(ValueError, match="rtol must be positive"):
        pp.measured_continuity(0.0)


# ----------------------------------------------------------------------------------- largest derivative


def test_max_abs_exact(rng):
    Q = rng.uniform(-2, 2, (4, 2))
    T = rng.uniform(0.5, 3.0, 3)
    pp = cubic_rest_to_rest(Q, T)
    # the cubic's speed 6 delta (s - s^2) / T peaks at s = 1/2: 1.5 |delta| / T
    np.testing.assert_allclose(pp.max_abs(1), (1.5 * np.abs(np.diff(Q, axis=0)) / T[:, None]).max(axis=0), rtol=1e-14)
    np.testing.assert_allclose(pp.max_abs(0), np.abs(Q).max(axis=0), rtol=1e-14)


def test_max_abs_against_dense_sampling(curve):
    # each segment sampled up to its own end (the sup may be a one-sided value at a boundary)
    k = np.repeat(np.arange(4), 50001)
    tau = np.tile(np.linspace(0, 1, 50001), 4) * curve.durations[k]
    for nu in range(3):
        dense = np.abs(curve.segment_values(k, tau, nu)).max(axis=0)
        exact = curve.max_abs(nu)
        assert np.all(exact >= dense - 1e-12 * dense) and np.all(exact <= dense * (1 + 1e-6))


def test_to_ppoly_round_trip(curve):
    ref = curve.to_ppoly()
    np.testing.assert_array_equal(ref.x, curve.breaks)
    assert ref.c.shape == (6, 4, 2)


@pytest.mark.parametrize(
    "args, match",
    [
        (([[[1.0]]], [0.0]), "segment 0 has duration 0"),
        (([[[1.0]]], [1.0, 2.0]), "shape"),
        (([1.0], [1.0]), "dimension"),
        (([[[np.nan]]], [1.0]), "finite"),
        ((np.zeros((0, 2, 1)), []), "at least one segment"),
        (([[[1.0]], [[1.0]]], [1.0, 1e-300], 1e10), "not increasing in floating point"),
        (([[[1.0]]], [1.0], None), "t0 must be a finite number"),
    ],
)
def test_bad_construction(args, match):
    with pytest.raises(ValueError, match=match):
        PiecewisePolynomial(*args)


def test_times_outside_are_refused(curve):
    with pytest.raises(ValueError, match=r"t must lie within the curve's time range \[-1.5, "):
        curve([curve.breaks[-1] + 1.0])
    curve([curve.breaks[-1] + 0.5 * ppoly.TIME_SLACK])  # within the slack: clamped
    with pytest.raises(ValueError, match="nu must be"):
        curve([0.0], nu=-1)


# ----------------------------------------------------------------------------------- Chebyshev pieces


def test_chebyshev_fit_of_analytic_functions():
    fit = PiecewiseChebyshev.fit(lambda t, i: np.column_stack([np.sin(t), np.exp(t)]), [0.0, 1.0, 2.0])
    t = np.linspace(0.0, 2.0, 1001)
    np.testing.assert_allclose(fit(t), np.column_stack([np.sin(t), np.exp(t)]), rtol=0, atol=1e-14 * np.e**2)
    np.testing.assert_allclose(fit(t, 1), np.column_stack([np.cos(t), np.exp(t)]), rtol=0, atol=1e-11)
    np.testing.assert_allclose(fit(t, 2), np.column_stack([-np.sin(t), np.exp(t)]), rtol=0, atol=1e-9)
    # int_0^2 cos^2 + e^(2t) = 1 + sin(4)/4 + (e^4 - 1)/2
    assert fit.integral_of_squared(1) == pytest.approx(1 + np.sin(4) / 4 + (np.e**4 - 1) / 2, rel=1e-12)
    np.testing.assert_allclose(fit.max_abs(0), [1.0, np.e**2], rtol=1e-13)  # sin peaks inside, at pi/2
    np.testing.assert_allclose(fit.max_abs(1), [1.0, np.e**2], rtol=1e-12)  # cos at t = 0
    assert fit.check is not None and len(fit.check.coefficients) == len(fit.coefficients)
    assert all(len(c) < 16 for c in fit.coefficients)  # chopped below the first 16 nodes


def test_chebyshev_fit_halves_long_pieces():
    fit = PiecewiseChebyshev.fit(lambda t, i: np.sin(t)[:, None], [0.0, 60.0])
    assert len(fit.breaks) > 2 and all(len(c) <= ppoly.SPLIT_TERMS for c in fit.coefficients)
    # int_0^60 sin^2(t)'' ^2 = int sin^2 = 30 - sin(120)/4, with the jerk (third derivative) to 1e-8
    assert fit.integral_of_squared(2) == pytest.approx(30 - np.sin(120) / 4, rel=1e-10)
    assert fit.integral_of_squared(3) == pytest.approx(30 + np.sin(120) / 4, rel=1e-8)


def test_chebyshev_fit_passes_the_piece_index():
    seen = []
    fit = PiecewiseChebyshev.fit(lambda t, i: (seen.append(i), np.full((len(t), 1), float(i)))[1], [0.0, 1.0, 3.0])
    assert set(seen) == {0, 1}
    np.testing.assert_array_equal(fit([0.5, 2.0])[:, 0], [0.0, 1.0])


def test_chebyshev_integral_of_norm():
    circle = PiecewiseChebyshev.fit(lambda t, i: 3 * np.column_stack([np.cos(t), np.sin(t)]), [0.0, np.pi])
    assert circle.integral_of_norm(1) == pytest.approx(3 * np.pi, rel=1e-12)
    # a rest-to-rest motion: the speed vanishes at both ends
    cubic = PiecewiseChebyshev.fit(lambda t, i: np.column_stack([3 * t**2 - 2 * t**3, 0 * t]), [0.0, 1.0])
    assert cubic.integral_of_norm(1) == pytest.approx(1.0, rel=1e-12)
    # there and back in one piece: the speed |2t| vanishes inside, where the norm has a corner
    parabola = PiecewiseChebyshev.fit(lambda t, i: (t**2)[:, None], [-1.0, 1.0])
    assert parabola.integral_of_norm(1) == pytest.approx(2.0, rel=1e-9)


def test_chebyshev_check_refuses_a_disagreement():
    fit = PiecewiseChebyshev.fit(lambda t, i: np.exp(t)[:, None], [0.0, 1.0])
    fit.check = PiecewiseChebyshev([fit.coefficients[0] * (1 + 1e-3)], fit.breaks)
    with pytest.raises(ValueError, match="did not reach the tolerance"):
        fit.integral_of_squared(1)
    with pytest.raises(ValueError, match="largest derivative nu = 1 did not reach the tolerance"):
        fit.max_abs(1)
    fit.check = PiecewiseChebyshev([fit.coefficients[0] * (1 + 1e-9)], fit.breaks)  # within QUAD_RTOL
    assert fit.integral_of_squared(1) == pytest.approx((np.e**2 - 1) / 2, rel=1e-12)


def test_chebyshev_refuses_what_it_cannot_resolve():
    with pytest.raises(ValueError, match="not resolved on the piece"):
        PiecewiseChebyshev.fit(lambda t, i: np.abs(t - 0.3)[:, None], [0.0, 1.0])
    with pytest.raises(ValueError, match="non-finite values"):
        PiecewiseChebyshev.fit(lambda t, i: np.full((len(t), 1), np.nan), [0.0, 1.0])
    with pytest.raises(ValueError, match="shape"):
        PiecewiseChebyshev.fit(lambda t, i: np.zeros(len(t)), [0.0, 1.0])
    with pytest.raises(ValueError, match="must be a function"):
        PiecewiseChebyshev.fit(3.0, [0.0, 1.0])


@pytest.mark.parametrize(
    "args, match",
    [
        (([[[1.0]]], [0.0]), "at least 2 increasing"),
        (([[[1.0]]], [1.0, 0.0]), "at least 2 increasing"),
        (([[[1.0]], [[1.0]]], [0.0, 1.0]), "one array per piece"),
        ((3.0, [0.0, 1.0]), "sequence"),
        (([np.zeros((0, 1))], [0.0, 1.0]), "non-empty"),
        (([[[1.0]], [[1.0, 2.0]]], [0, 1, 2]), "same number"),
    ],
)
def test_chebyshev_bad_construction(args, match):
    with pytest.raises(ValueError, match=match):
        PiecewiseChebyshev(*args)


def test_chebyshev_from_an_array_and_outside_times():
    fit = PiecewiseChebyshev(np.array([[[0.5], [0.5]]]), [0.0, 2.0])
    np.testing.assert_allclose(fit([0.0, 1.0, 2.0])[:, 0], [0.0, 0.5, 1.0])
    with pytest.raises(ValueError, match=r"t must lie within \[0, 2\] s"):
        fit([2.5])
    assert repr(fit) == "PiecewiseChebyshev(1 pieces of 2..2 terms, 1 dimension(s), t in [0, 2] s)"


@given(st.lists(st.floats(0.1, 5.0), min_size=1, max_size=4), st.integers(0, 3))
def test_chebyshev_of_a_polynomial_is_the_polynomial(durations, nu):
    rng = np.random.default_rng(len(durations) + nu)
    pp = PiecewisePolynomial(rng.normal(size=(len(durations), 6, 2)), durations)
    fit = PiecewiseChebyshev.fit(lambda t, i: pp(t), pp.breaks)
    assert fit.integral_of_squared(nu) == pytest.approx(pp.integral_of_squared(nu), rel=1e-9, abs=1e-12)


def test_scaled_coefficients_without_overflow():
    # c t^10 with c = 1e-160 on [0, 1e31]: T^10 = 1e310 overflows, c T^10 = 1e150 does not
    c = np.zeros((1, 11, 1))
    c[0, 10, 0] = 1e-160
    pp = PiecewisePolynomial(c, [1e31])
    assert pp.max_abs(0)[0] == pytest.approx(1e150, rel=1e-12)
    assert pp.measured_continuity() == math.inf


def test_jump_tolerance_sees_a_small_real_jump():
    pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [1.0 + 1e-6]]], [1.0, 1.0])
    assert pp.measured_continuity() == 0  # 1e-6 of the slope is a jump, not rounding


def test_chebyshev_derivatives_above_the_degree():
    line = PiecewiseChebyshev.fit(lambda t, i: np.column_stack([2 * t, 1 - t]), [0.0, 1.0, 3.0])
    assert line.integral_of_squared(2) == 0.0
    np.testing.assert_array_equal(line.max_abs(2), [0.0, 0.0])
    assert line.integral_of_norm(2) == 0.0
    assert line.integral_of_squared(1) == pytest.approx(3 * 5.0, rel=1e-13)  # |(2, -1)|^2 over 3 s
    np.testing.assert_allclose(line.max_abs(1), [2.0, 1.0], rtol=1e-13)
    assert line.integral_of_norm(1) == pytest.approx(3 * np.sqrt(5.0), rel=1e-13)


def test_max_abs_default_order_and_an_extreme_at_the_start():
    falling = PiecewisePolynomial([[[1.0], [-1.0]], [[0.0], [0.5]]], [1.0, 1.0])  # 1 - t, then t/2 - 1/2... at 0
    np.testing.assert_allclose(falling.max_abs(0), [1.0])  # at t = 0, the start of the first segment
    np.testing.assert_allclose(falling.max_abs(), [1.0])  # the default: the first derivative
    hill = PiecewisePolynomial([[[0.0], [4.0], [-4.0]]], [1.0])  # 4 t (1 - t): 1 at t = 1/2, slope 4 at t = 0
    np.testing.assert_allclose(hill.max_abs(0), [1.0])
    np.testing.assert_allclose(hill.max_abs(), [4.0])


def test_to_ppoly_does_not_extrapolate(curve):
    assert np.all(np.isnan(curve.to_ppoly()([curve.breaks[0] - 1.0, curve.breaks[-1] + 1.0])))


def test_max_abs_ignores_extremes_outside_the_segment():
    # 10 - (t - 1.5)^2 on [0, 1]: its top (10, at t = 1.5) lies beyond the segment; the largest value is 9.75
    pp = PiecewisePolynomial([[[7.75], [3.0], [-1.0]]], [1.0])
    np.testing.assert_allclose(pp.max_abs(0), [9.75], rtol=1e-15)
    fit = PiecewiseChebyshev.fit(lambda t, i: pp(t), pp.breaks)
    np.testing.assert_allclose(fit.max_abs(0), [9.75], rtol=1e-13)


def test_reprs_name_the_whole_range():
    pp = PiecewisePolynomial(np.zeros((3, 2, 1)), [1.0, 2.0, 3.0], t0=-1.0)
    assert repr(pp) == "PiecewisePolynomial(3 segments of order 1, 1 dimension(s), t in [-1, 5] s)"
    pc = PiecewiseChebyshev([np.zeros((2, 3)), np.zeros((5, 3))], [0.0, 1.0, 4.0])
    assert repr(pc) == "PiecewiseChebyshev(2 pieces of 2..5 terms, 3 dimension(s), t in [0, 4] s)"


def test_chebyshev_pieces_without_a_derivative_do_not_stop_the_sum():
    # piece 0 constant (no first derivative at all), piece 1 moving: both integrals count piece 1
    fit = PiecewiseChebyshev.fit(lambda t, i: (np.sin(t) if i else np.ones_like(t))[:, None], [0.0, 1.0, 2.0])
    assert fit.integral_of_squared(1) == pytest.approx(0.5 + (np.sin(4) - np.sin(2)) / 4, rel=1e-12)  # cos^2 on [1, 2]
    assert fit.integral_of_norm(1) == pytest.approx(2 - np.sin(1) - np.sin(2), rel=1e-9)  # |cos| turns at pi/2
    assert fit.integral_of_norm() == fit.integral_of_norm(1) and fit.integral_of_norm(0) == pytest.approx(
        1.0 + np.cos(1) - np.cos(2), rel=1e-12
    )
    np.testing.assert_allclose(fit.max_abs(), [np.cos(1.0)], rtol=1e-12)  # the default: nu = 1
    for method in (fit.integral_of_squared, fit.max_abs, fit.integral_of_norm):
        with pytest.raises(ValueError, match="nu must be >= 0"):
            method(-1)


def test_chebyshev_check_has_an_absolute_floor():
    # a slope of 1 and a tiny T_4 term: the check (without it) disagrees about the jerk, far beyond 1e-6
    # relatively, but within 1e-6 of the natural scale h (S (2/h)^3)^2 = 64 of a series of size S = 1
    def pair(eps):
        main = PiecewiseChebyshev([[[0.0], [1.0], [0.0], [0.0], [eps]]], [0.0, 1.0])
        main.check = PiecewiseChebyshev([[[0.0], [1.0], [0.0], [0.0], [0.0]]], [0.0, 1.0])
        return main

    floor = ppoly.QUAD_RTOL * 64.0
    per_eps2 = 64 * 0.5 * 192**2 * 2 / 3  # int of (eps T4''' (2/h)^3)^2 over [0, 1]
    inside = pair(np.sqrt(0.8 * floor / per_eps2))
    assert inside.integral_of_squared(3) == pytest.approx(0.8 * floor, rel=1e-9)
    with pytest.raises(ValueError, match="nu = 3 did not reach the tolerance"):
        pair(np.sqrt(1.2 * floor / per_eps2)).integral_of_squared(3)


def test_chebyshev_max_abs_at_the_start_of_a_piece():
    fit = PiecewiseChebyshev.fit(lambda t, i: (3.0 - t)[:, None], [0.0, 1.0, 2.0])  # largest at t = 0
    np.testing.assert_allclose(fit.max_abs(0), [3.0], rtol=1e-14)


def _chebyshev_T(n):
    """The Chebyshev polynomial T_n as a one-dimensional series (coefficients (n + 1, 1))."""
    c = np.zeros((n + 1, 1))
    c[n, 0] = 1.0
    return c


@pytest.mark.parametrize("n", [5, 9, 12])
def test_integral_of_norm_with_kinks_reaches_its_tolerance(n):
    # T_n swings n times between -1 and 1: its total variation int |f'| is exactly 2 n. Its derivative
    # vanishes n - 1 times, so the norm has n - 1 kinks that quad must isolate (to NORM_RTOL, within
    # QUAD_LIMIT subintervals: with scipy's default tolerance or limit the error estimate is refused)
    f = PiecewiseChebyshev([_chebyshev_T(n)], [0.0, 2.5])
    assert f.integral_of_norm(1) == pytest.approx(2 * n, rel=NORM_RTOL)


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
def test_integral_of_norm_refuses_what_quad_cannot_resolve():
    # T_20's 19 kinks are more than quad resolves to 1e-9 in 200 subintervals: refused, naming the piece
    f = PiecewiseChebyshev([_chebyshev_T(20), [[0.0], [1.0]]], [0.0, 1.0, 3.0])
    with pytest.raises(ValueError, match=r"the integral of the norm did not reach the tolerance 1e-09 on \[0, 1\] s$"):
        f.integral_of_norm(1)


def _with_check(main, check, breaks):
    f = PiecewiseChebyshev(main, breaks)
    f.check = PiecewiseChebyshev(check, breaks)
    return f


def test_chebyshev_max_abs_check_has_an_absolute_floor():
    # S x + eps T_3(x) on a piece of h = 0.5 s; its check drops the T_3 term. The second derivative is
    # 24 eps x (2/h)^2 = 384 eps x (largest at the ends), the check's is 0. The disagreement counts
    # against QUAD_RTOL times the natural scale S (2/h)^nu = 0.16 (S = 0.01, nu = 2), not against the
    # (tiny) largest value itself: 0.8 of that floor passes, 1.2 of it is refused
    S, h = 0.01, 0.5
    floor = ppoly.QUAD_RTOL * S * (2 / h) ** 2
    for fraction, ok in ((0.8, True), (1.2, False)):
        eps = fraction * floor / 384
        f = _with_check([[[0.0], [S], [0.0], [eps]]], [[[0.0], [S], [0.0], [0.0]]], [1.0, 1.0 + h])
        if ok:
            assert f.max_abs(2)[0] == pytest.approx(384 * eps, rel=1e-12)
        else:
            with pytest.raises(ValueError, match="largest derivative nu = 2 did not reach the tolerance 1e-06"):
                f.max_abs(2)


def test_chebyshev_max_abs_of_a_parabola_is_at_its_vertex():
    # 1 - x^2 = T_0 / 2 - T_2 / 2 on [0, 2] s: zero at both ends, 1 at the vertex t = 1 s
    f = PiecewiseChebyshev([[[0.5], [0.0], [-0.5]]], [0.0, 2.0])
    assert f.max_abs(0).tolist() == [1.0]
    assert f.max_abs(1).tolist() == [2.0]  # the slope -2 x (2/h) = -2 x at the ends


def test_integral_beyond_floating_point_with_mixed_signs_is_refused():
    # scaled to the unit time the two coefficients overflow to +inf and -inf: the sum inf - inf is NaN,
    # refused with the message (not a floating-point warning)
    pp = PiecewisePolynomial([[[0.0], [1e300], [-1e300]]], [1e10])
    with pytest.raises(ValueError, match="integral of the squared derivative nu = 0 exceeds the floating-point range"):
        pp.integral_of_squared(0)


def test_a_derivative_zero_on_both_sides_does_not_jump():
    # constant values written with a (zero) slope term: the slope is 0 on both sides of t = 1 s
    pp = PiecewisePolynomial([[[1.0], [0.0]], [[1.0], [0.0]]], [1.0, 1.0])
    assert pp.measured_continuity() == math.inf


@pytest.mark.parametrize("jump, expected", [(3.5e-6, math.inf), (4.5e-6, -1), (6e-6, -1)])
def test_a_jump_counts_against_the_largest_size_on_the_curve(jump, expected):
    # the ramp p = t on [0, 4] s in 4 segments (slope 1 throughout), its value lifted by `jump` after t = 1 s.
    # The ramp's largest size is 4 (bounded per segment by |k| + 1 in the unit time): with rtol = 1e-6 a jump
    # counts above 4e-6, not against the largest single coefficient (3) nor the sum over all segments (10)
    c = np.array([[[k], [1.0]] for k in range(4)], dtype=float)
    c[1:, 0, 0] += jump
    assert PiecewisePolynomial(c, [1.0] * 4).measured_continuity(rtol=1e-6) == expected


def test_integer_coefficients_on_a_power_of_two_duration_are_exact():
    # p = 1 + 3 t + 5 t^2 + 7 t^3 on [0, 2] s rises throughout: the largest value is p(2) = 83 and the
    # largest slope p'(2) = 3 + 20 + 84 = 107, exactly (the powers 2^j are exact; logarithms would round)
    pp = PiecewisePolynomial([[[1.0], [3.0], [5.0], [7.0]]], [2.0])
    assert pp.max_abs(0).tolist() == [83.0]
    assert pp.max_abs(1).tolist() == [107.0]


def test_zero_coefficients_of_powers_that_overflow_stay_zero():
    # p = tau on T = 1e50 s, written with degree 7: T^7 overflows, but its coefficient is 0, so the
    # integral of p^2 is T^3 / 3 (no 0 * inf = NaN on the way)
    c = np.zeros((1, 8, 1))
    c[0, 1, 0] = 1.0
    assert PiecewisePolynomial(c, [1e50]).integral_of_squared(0) == pytest.approx(1e150 / 3, rel=1e-12)


@pytest.mark.parametrize("nu", [0, 1])
def test_an_integral_that_overflows_even_through_logarithms_is_refused(nu):
    # t^2 on T = 1e200 s: T^2 overflows, and so does exp(2 log T); the integral (T^5 / 5 or 4 T^3 / 3) is
    # beyond floating point: refused with the message, not a floating-point warning
    pp = PiecewisePolynomial([[[0.0], [0.0], [1.0]]], [1e200])
    with pytest.raises(
        ValueError,
        match=rf"squared derivative nu = {nu} exceeds the floating-point range "
        r"\(durations up to 1e\+200 s\)",
    ):
        pp.integral_of_squared(nu)


def test_chebyshev_integral_that_overflows_is_refused():
    # T_3 + T_4 on a piece of 1e-150 s: the third derivative scales as (2/h)^3, beyond floating point
    f = PiecewiseChebyshev([[[0.0], [0.0], [0.0], [1.0], [1.0]]], [0.0, 1e-150])
    with pytest.raises(
        ValueError, match="the integral of the squared derivative nu = 3 exceeds the floating-point range"
    ):
        f.integral_of_squared(3)


def test_chebyshev_integral_check_floor_for_a_small_curve():
    # as test_ppoly's absolute-floor test, with a series 100 times smaller (S = 0.01): the natural scale
    # h (S (2/h)^3)^2 = 0.0064 is far below 1, and it alone sets the floor
    S = 0.01
    floor = ppoly.QUAD_RTOL * (S * 8) ** 2
    per_eps2 = 64 * 0.5 * 192**2 * 2 / 3  # int of (eps T4''' (2/h)^3)^2 over [0, 1]
    for fraction, ok in ((0.8, True), (1.2, False)):
        eps = np.sqrt(fraction * floor / per_eps2)
        f = _with_check([[[0.0], [S], [0.0], [0.0], [eps]]], [[[0.0], [S], [0.0], [0.0], [0.0]]], [0.0, 1.0])
        if ok:
            assert f.integral_of_squared(3) == pytest.approx(fraction * floor, rel=1e-9)
        else:
            with pytest.raises(ValueError, match="nu = 3 did not reach the tolerance"):
                f.integral_of_squared(3)


def test_chebyshev_integral_check_floor_sums_the_pieces():
    # two pieces of h = 0.5 s: a line of slope 1 per unit x (scale h (S (2/h)^3)^2 = 2048, no jerk), then
    # a small series whose check disagrees about the jerk. The floor is QUAD_RTOL times the sum of the
    # pieces' scales, so a disagreement of half of it passes though the jerk itself is tiny
    h, S = 0.5, 0.01
    scale = h * (1.0 * (2 / h) ** 3) ** 2 + h * (S * (2 / h) ** 3) ** 2
    per_eps2 = h / 2 * 192**2 * (2 / h) ** 6 * 2 / 3  # int of (eps T4''' (2/h)^3)^2 over the piece
    target = 0.5 * ppoly.QUAD_RTOL * scale
    eps = np.sqrt(target / per_eps2)
    line = [[0.0], [1.0], [0.0], [0.0], [0.0]]
    f = _with_check(
        [line, [[0.0], [S], [0.0], [0.0], [eps]]], [line, [[0.0], [S], [0.0], [0.0], [0.0]]], [0.0, h, 2 * h]
    )
    assert f.integral_of_squared(3) == pytest.approx(target, rel=1e-9)


def test_chebyshev_figures_of_a_constant_are_zero():
    # a constant: every derivative is 0 in the fit and in its check, with a natural scale of 0 as well
    fit = PiecewiseChebyshev.fit(lambda t, i: np.full((len(t), 1), 2.0), [0.0, 1.0])
    assert fit.integral_of_squared(1) == 0.0
    assert fit.max_abs(1).tolist() == [0.0]
    assert fit.max_abs(0).tolist() == [2.0]


def test_segment_values_default_to_the_values():
    pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0])  # up, then down
    assert pp.segment_values([0, 1], [1.0, 0.5]).tolist() == [[1.0], [0.5]]


def test_segment_values_take_scalars_and_refuse_matrices():
    pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0])
    assert pp.segment_values(1, 0.25, nu=1).tolist() == [[-1.0]]
    with pytest.raises(ValueError, match=r"k must have 0 or 1 dimension\(s\), got shape \(1, 1\)"):
        pp.segment_values([[0]], [[0.5]])
    with pytest.raises(ValueError, match=r"tau must have 0 or 1 dimension\(s\), got shape \(1, 1\)"):
        pp.segment_values([0], [[0.5]])


def test_segment_values_messages_show_the_first_five():
    pp = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-1.0]]], [1.0, 1.0])
    with pytest.raises(ValueError, match=r"k must hold segment indices 0\.\.1, got \[0\.0, 0\.0, 0\.0, 0\.0, 2\.0\]$"):
        pp.segment_values([0, 0, 0, 0, 2, 0], [0.5] * 6)
    with pytest.raises(
        ValueError,
        match=r"tau must lie within each segment's duration, "
        r"got \[0\.5, 0\.5, 0\.5, 0\.5, 1\.5\] s$",
    ):
        pp.segment_values([0] * 6, [0.5, 0.5, 0.5, 0.5, 1.5, 0.5])


def test_segment_values_clamp_tau_within_the_slack():
    # a slope of 1e9 per s makes the TIME_SLACK (1e-9 s) visible: tau just outside is read at the end
    pp = PiecewisePolynomial([[[0.0], [1e9]]], [1.0])
    assert pp.segment_values(0, -0.5e-9).tolist() == [[0.0]]
    assert pp.segment_values(0, 1.0 + 0.5e-9).tolist() == [[1e9]]


def test_chebyshev_times_on_breaks_and_within_the_slack():
    # piece 0 is x (from -1 to 1) on [0, 1e-8] s, piece 1 the constant 5 on [1e-8, 1] s
    f = PiecewiseChebyshev([[[0.0], [1.0]], [[5.0]]], [0.0, 1e-8, 1.0])
    assert f(0.5).tolist() == [[5.0]]  # a scalar time
    assert f(1e-8).tolist() == [[5.0]]  # a break belongs to the later piece
    assert f(-0.9e-9).tolist() == [[-1.0]]  # within the slack before the start: the start
    g = PiecewiseChebyshev([[[5.0]], [[0.0], [1.0]]], [0.0, 1.0 - 1e-8, 1.0])
    assert g(1.0 + 0.9e-9).tolist() == [[1.0]]  # within the slack after the end: the end
    with pytest.raises(ValueError, match="nu must be >= 0"):
        f(0.5, nu=-1)


def test_chebyshev_fit_of_zero_keeps_one_term():
    fit = PiecewiseChebyshev.fit(lambda t, i: np.zeros((len(t), 2)), [0.0, 1.0])
    assert [c.shape for c in fit.coefficients] == [(1, 2)]
    assert fit(0.5).tolist() == [[0.0, 0.0]]


def test_chebyshev_construction_messages():
    one = [[1.0]]
    with pytest.raises(ValueError, match=r"breaks must hold at least 2 increasing times, got \[0\.0, 1\.0, 1\.0\]"):
        PiecewiseChebyshev([one, one], [0.0, 1.0, 1.0])
    with pytest.raises(ValueError, match=r"increasing times, got \[0\.0, 1\.0, 2\.0, 3\.0, 4\.0, 5\.0\]$"):
        PiecewiseChebyshev([one] * 6, [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 5.0])
    with pytest.raises(ValueError, match=r"coefficients\[1\] must have 2 dimension\(s\), got shape \(1,\)"):
        PiecewiseChebyshev([one, [1.0]], [0.0, 1.0, 2.0])


def test_chebyshev_fit_of_an_even_function_that_needs_many_terms():
    # cos(30 t) on [-1, 1] is even: its odd coefficients vanish, so a tail test that looked only at the
    # last one would stop at the first 16 nodes. It needs about 45 terms; the fit must be accurate anyway
    fit = PiecewiseChebyshev.fit(lambda t, i: np.cos(30 * t)[:, None], [-1.0, 1.0])
    t = np.linspace(-1.0, 1.0, 1001)
    np.testing.assert_allclose(fit(t)[:, 0], np.cos(30 * t), rtol=0, atol=1e-12)
    np.testing.assert_allclose(fit(t, nu=1)[:, 0], -30 * np.sin(30 * t), rtol=0, atol=1e-9)


def test_chebyshev_shape_message_names_the_first_six():
    shapes = [[[1.0]]] * 6 + [[[1.0, 2.0]]]
    with pytest.raises(ValueError, match=r"got shapes \[\(1, 1\), \(1, 1\), \(1, 1\), \(1, 1\), \(1, 1\), \(1, 1\)\]$"):
        PiecewiseChebyshev(shapes, np.arange(8.0))


def test_chebyshev_fit_accepts_any_real_number_type():
    # f may return Python objects that are real numbers (fractions, sympy or mpmath floats): converted
    fit = PiecewiseChebyshev.fit(lambda t, i: np.array([[Fraction(1, 2)] for _ in t], dtype=object), [0.0, 1.0])
    assert fit(0.25).tolist() == [[0.5]]
    assert PiecewiseChebyshev([[[1.0]]], [0.0, 1.0]).check is None


def test_chebyshev_fit_of_a_small_function_is_accurate_relative_to_its_size():
    # values of size 1e-8 (metres written in thousands of km, say): the fit is to 1e-12 of that size,
    # so its rounding floor must scale with the values, not with 1
    def f(t, i):
        return 1e-8 * np.exp(np.sin(5 * t))[:, None]

    fit = PiecewiseChebyshev.fit(f, [0.0, 3.0])
    t = np.linspace(0.0, 3.0, 2001)
    np.testing.assert_allclose(fit(t), f(t, 0), rtol=0, atol=1e-20)


@pytest.mark.parametrize("breaks", [[0.0, 1.0, 1.0], [0.0, 2.0, 1.0], [1.0]])
def test_chebyshev_fit_refuses_breaks_that_do_not_increase(breaks):
    with pytest.raises(ValueError, match=r"breaks must hold at least 2 increasing times"):
        PiecewiseChebyshev.fit(lambda t, i: t[:, None], breaks)


def test_chebyshev_fit_halves_a_piece_up_to_six_times():
    # 1 / (t + a) + 1 / (1 + a - t) on [0, 1] s is steep at both ends: the pieces there are halved the
    # full MAX_SPLITS = 6 times (down to 1/64 s), and then kept although they still need more terms
    a = 0.006
    fit = PiecewiseChebyshev.fit(lambda t, i: (1 / (t + a) + 1 / (1 + a - t))[:, None], [0.0, 1.0])
    inner = [2.0**-k for k in range(ppoly.MAX_SPLITS, 0, -1)]
    assert fit.breaks.tolist() == [0.0] + inner + [1.0 - b for b in reversed(inner[:-1])] + [1.0]
    terms = [len(c) for c in fit.coefficients]
    assert terms[0] > ppoly.SPLIT_TERMS and terms[-1] > ppoly.SPLIT_TERMS
    assert max(terms[1:-1]) <= ppoly.SPLIT_TERMS


def test_chebyshev_fit_keeps_a_piece_of_exactly_split_terms():
    # sin(19.5 t) on [0, 1] s: halved once into two pieces that need exactly SPLIT_TERMS = 24 terms,
    # which is not more than the limit, so they are not halved again
    fit = PiecewiseChebyshev.fit(lambda t, i: np.sin(19.5 * t)[:, None], [0.0, 1.0])
    assert fit.breaks.tolist() == [0.0, 0.5, 1.0]
    assert [len(c) for c in fit.coefficients] == [ppoly.SPLIT_TERMS] * 2


def test_chebyshev_fit_argument_messages():
    with pytest.raises(ValueError, match=r"max_nodes must be <= 1024"):
        PiecewiseChebyshev.fit(lambda t, i: t[:, None], [0.0, 1.0], max_nodes=2048)
    with pytest.raises(ValueError, match=r"increasing times, got \[0\.0, 1\.0, 2\.0, 3\.0, 4\.0, 5\.0\]$"):
        PiecewiseChebyshev.fit(lambda t, i: t[:, None], [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 5.0])


def test_derivative_coefficients_refuse_a_negative_order():
    pp = PiecewisePolynomial([[[1.0], [2.0], [3.0]]], [1.0])
    with pytest.raises(ValueError, match=r"nu must be >= 0, got -1"):
        pp.derivative_coefficients(-1)


def test_times_within_the_slack_are_clamped_to_the_curve():
    # a slope of 1e9 per s in two segments: a time within TIME_SLACK outside the range reads the end
    pp = PiecewisePolynomial([[[0.0], [1e9]], [[1e9], [1e9]]], [1.0, 1.0])
    assert pp(-0.5e-9).tolist() == [[0.0]]  # a scalar time, before the start
    assert pp(2.0 + 0.5e-9).tolist() == [[2e9]]  # after the end
    k, tau = pp.segment_of([-0.5e-9, 2.0 + 0.5e-9])
    assert k.tolist() == [0, 1] and tau.tolist() == [0.0, 1.0]


def test_boundaries_that_overflow_are_refused():
    # each duration is finite, their sum is not
    with pytest.raises(
        ValueError,
        match=r"not increasing in floating point \(t0 = 0 s, durations from 1e\+308 "
        r"to 1e\+308 s\): shift t0 or rescale time",
    ):
        PiecewisePolynomial([[[0.0]], [[0.0]]], [1e308, 1e308])


def test_falling_factorial_message_shows_the_first_five():
    with pytest.raises(ValueError, match=r"non-negative integer powers, got \[0\.0, 1\.0, 2\.0, 3\.0, 4\.0\]$"):
        falling_factorial([0, 1, 2, 3, 4, -5], 2)


def _t23(t, i):
    c = np.zeros(24)
    c[23] = 1.0
    return np.polynomial.chebyshev.chebval(t, c)[:, None]


def test_chebyshev_fit_of_a_polynomial_beyond_the_first_nodes():
    # at the first 16 nodes T_23 equals -T_9, whose tail is small: only a second set of nodes tells them apart
    # (the fit used to stop there, off by 2.0)
    fit = PiecewiseChebyshev.fit(_t23, [-1.0, 1.0])
    t = np.linspace(-1.0, 1.0, 101)
    np.testing.assert_allclose(fit(t), _t23(t, 0), rtol=0, atol=1e-12)
    assert len(fit.coefficients[0]) == 24


def test_chebyshev_fit_refuses_what_its_nodes_cannot_tell_apart():
    with pytest.raises(
        ValueError,
        match=r"not resolved on the piece \[-1, 1\] s with 16 Chebyshev nodes \(fits on "
        r"two sets of nodes differ by 1\.0e\+00 for a variation of 1\.0e\+00\)",
    ):
        PiecewiseChebyshev.fit(_t23, [-1.0, 1.0], max_nodes=16)


def test_zero_coefficients_stay_zero_when_the_scaling_goes_through_logarithms():
    # p = 1e-50 tau on T = 1e50 s, written with degree 7 (T^7 overflows): in the unit time p = s, and the
    # integral of p^2 is 1e-100 T^3 / 3; the zero coefficients must stay 0, not become 1
    c = np.zeros((1, 8, 1))
    c[0, 1, 0] = 1e-50
    assert PiecewisePolynomial(c, [1e50]).integral_of_squared(0) == pytest.approx(1e50 / 3, rel=1e-12)


def test_overflows_are_refused_without_a_floating_point_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # numpy's warnings from its own code too
        with pytest.raises(ValueError, match="not increasing in floating point"):
            PiecewisePolynomial([[[0.0]], [[0.0]]], [1e308, 1e308])
        f = PiecewiseChebyshev([[[0.0], [0.0], [0.0], [1.0], [1.0]]], [0.0, 1e-150])
        with pytest.raises(ValueError, match="nu = 3 exceeds the floating-point range"):
            f.integral_of_squared(3)


def test_a_constant_piece_however_short_adds_nothing():
    # a constant on 1e-200 s, then x on [1e-200, 1] s (values -1 to 1): its (2/h)^nu scale is 0 * inf, which
    # used to make every integral from nu = 2 on "exceed the floating-point range"
    f = PiecewiseChebyshev([[[1.0]], [[0.0], [1.0]]], [0.0, 1e-200, 1.0])
    assert f.integral_of_squared(0) == pytest.approx(1 / 3 + 1e-200, rel=1e-14)
    assert f.integral_of_squared(1) == pytest.approx(4.0, rel=1e-14)  # (2/h)^2 h with h = 1 - 1e-200
    assert f.integral_of_squared(2) == 0.0
    assert f.max_abs(1).tolist() == pytest.approx([2.0], rel=1e-14)
    assert f.max_abs(2).tolist() == [0.0]


def test_chebyshev_fit_of_a_small_aliased_polynomial():
    # the agreement of the two fits is relative to the function's size: 1e-6 T_23 must be refitted too
    fit = PiecewiseChebyshev.fit(lambda t, i: 1e-6 * _t23(t, i), [-1.0, 1.0])
    t = np.linspace(-1.0, 1.0, 101)
    np.testing.assert_allclose(fit(t), 1e-6 * _t23(t, 0), rtol=0, atol=1e-18)


def test_chebyshev_fit_keeps_the_pieces_in_order_when_one_is_refitted():
    # the first of two pieces is refitted (T_23 aliases at 16 nodes), the second is not: breaks stay sorted
    def f(t, i):
        return _t23(2 * t + 1, 0) if i == 0 else np.sin(t)[:, None]

    fit = PiecewiseChebyshev.fit(f, [-1.0, 0.0, 1.0])
    assert fit.breaks.tolist() == [-1.0, 0.0, 1.0]
    t = np.linspace(-1.0, -1e-9, 50)
    np.testing.assert_allclose(fit(t), _t23(2 * t + 1, 0), rtol=0, atol=1e-11)
    np.testing.assert_allclose(fit(-t[::-1])[:, 0], np.sin(-t[::-1]), rtol=0, atol=1e-14)


def test_chebyshev_fit_refits_on_twice_the_nodes_up_to_max_nodes():
    # the aliased first fit (16 nodes) is refitted on 32: allowed when max_nodes is 32, refused below
    fit = PiecewiseChebyshev.fit(_t23, [-1.0, 1.0], max_nodes=32)
    assert len(fit.coefficients[0]) == 24
    np.testing.assert_allclose(fit(np.linspace(-1.0, 1.0, 101)), _t23(np.linspace(-1.0, 1.0, 101), 0), atol=1e-12)
    with pytest.raises(ValueError, match=r"not resolved on the piece \[-1, 1\] s with 16 Chebyshev nodes"):
        PiecewiseChebyshev.fit(_t23, [-1.0, 1.0], max_nodes=31)
