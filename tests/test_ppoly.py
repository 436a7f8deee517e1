"""The piecewise polynomial (against scipy's PPoly and closed forms) and the piecewise Chebyshev fit."""

import math
import time
from math import factorial

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import quad

import kin.ppoly as ppoly
from kin.ppoly import PiecewiseChebyshev, PiecewisePolynomial, falling_factorial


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
