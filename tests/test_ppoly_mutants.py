"""Checks of kin.ppoly that mutation testing showed were missing (see tests/MUTANTS.md)."""

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest

from kin import ppoly
from kin.ppoly import NORM_RTOL, PiecewiseChebyshev, PiecewisePolynomial, falling_factorial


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
