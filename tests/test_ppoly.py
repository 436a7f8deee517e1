"""The piecewise polynomial: evaluation, derivatives, squared integrals and jumps, against scipy's PPoly."""

import numpy as np
import pytest
from scipy.integrate import quad

from kin.ppoly import PiecewisePolynomial, falling_factorial


@pytest.fixture
def curve(rng):
    return PiecewisePolynomial(rng.normal(size=(4, 6, 2)), rng.uniform(0.2, 3.0, 4), t0=-1.5)


def test_falling_factorial_against_factorials():
    from math import factorial
    j = np.arange(10)
    for r in range(6):
        expected = [factorial(k) / factorial(k - r) if k >= r else 0.0 for k in j]
        np.testing.assert_array_equal(falling_factorial(j, r), expected)


def test_values_and_derivatives_agree_with_scipy(curve, rng):
    ref = curve.to_ppoly()
    t = np.concatenate([rng.uniform(curve.breaks[0], curve.breaks[-1], 500), curve.breaks])
    for nu in range(7):
        expected = ref.derivative(nu)(t) if nu else ref(t)
        np.testing.assert_allclose(curve(t, nu), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


def test_integral_of_squared_against_quadrature(curve):
    for nu in range(4):
        ref = curve.to_ppoly().derivative(nu) if nu else curve.to_ppoly()
        total = sum(quad(lambda t, d=d, f=ref: f(t)[d] ** 2, a, b, epsabs=0, epsrel=1e-13)[0]
                    for a, b in zip(curve.breaks[:-1], curve.breaks[1:]) for d in range(2))
        assert curve.integral_of_squared(nu) == pytest.approx(total, rel=1e-10)
    assert curve.integral_of_squared(6) == 0.0


def test_scipy_integral_of_the_curve(curve):
    ref = curve.to_ppoly()
    segment = [quad(lambda t, d=d: curve([t])[0, d], a, b)[0]
               for a, b in zip(curve.breaks[:-1], curve.breaks[1:]) for d in range(2)]
    np.testing.assert_allclose(ref.integrate(curve.breaks[0], curve.breaks[-1]),
                               np.array(segment).reshape(-1, 2).sum(axis=0), rtol=1e-10)


def test_jumps_at_the_boundaries(curve):
    eps = 1e-7
    for nu in range(3):
        left = curve(curve.breaks[1:-1] - eps, nu)
        right = curve(curve.breaks[1:-1], nu)
        np.testing.assert_allclose(curve.jumps(nu), right - left, atol=1e-4)
    smooth = PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [1.0]]], [1.0, 1.0])   # t, then 1 + t: C^1
    np.testing.assert_array_equal(smooth.jumps(0), [[0.0]])
    np.testing.assert_array_equal(smooth.jumps(1), [[0.0]])


@pytest.mark.parametrize("args, match", [
    (([[[1.0]]], [0.0]), "segment 0 has duration 0"),
    (([[[1.0]]], [1.0, 2.0]), "shape"),
    (([1.0], [1.0]), "dimension"),
    (([[[np.nan]]], [1.0]), "finite"),
    ((np.zeros((0, 2, 1)), []), "at least one segment"),
])
def test_bad_construction(args, match):
    with pytest.raises(ValueError, match=match):
        PiecewisePolynomial(*args)


def test_times_outside_are_refused(curve):
    with pytest.raises(ValueError, match="outside the trajectory"):
        curve([curve.breaks[-1] + 1.0])
    with pytest.raises(ValueError, match="nu must be"):
        curve([0.0], nu=-1)
