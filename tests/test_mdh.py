"""The MDH link transform (Eq. 2) and the chain product (Eq. 3)."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from kin.mdh import chain, cumulative, mdh_transform

angles = st.floats(-10, 10, allow_nan=False)
lengths = st.floats(-1e3, 1e3, allow_nan=False)


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def trans(x=0.0, z=0.0):
    T = np.eye(4)
    T[0, 3], T[2, 3] = x, z
    return T


@given(angles, lengths, angles, lengths)
def test_matches_screw_product(alpha, a, theta, d):
    # Craig: T = RotX(alpha) TransX(a) RotZ(theta) TransZ(d), built from elementary matrices
    expected = rot_x(alpha) @ trans(x=a) @ rot_z(theta) @ trans(z=d)
    np.testing.assert_allclose(mdh_transform(alpha, a, theta, d), expected, atol=1e-9)


def test_hand_derived_right_angle_twist():
    # alpha = 90 deg, theta = 30 deg, a = 2, d = 5, written out by hand
    c, s = np.sqrt(3) / 2, 0.5
    expected = np.array([[c, -s, 0, 2], [0, 0, -1, -5], [s, c, 0, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(mdh_transform(np.pi / 2, 2.0, np.pi / 6, 5.0), expected, atol=1e-15)


@given(st.lists(st.tuples(angles, lengths, angles, lengths), min_size=1, max_size=6))
def test_rotation_orthonormal_and_chain_consistent(params):
    alpha, a, theta, d = (np.array(p) for p in zip(*params))
    links = mdh_transform(alpha, a, theta, d)
    frames = cumulative(links)
    R = frames[..., :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
    np.testing.assert_allclose(frames[..., 3, :], np.broadcast_to([0, 0, 0, 1.0], frames[..., 3, :].shape))
    expected = np.eye(4)
    for T in links:
        expected = expected @ T
    np.testing.assert_allclose(chain(links), expected, atol=1e-9)


def test_broadcast_shape():
    T = mdh_transform(np.zeros(5), np.ones(5), np.zeros((7, 5)), np.zeros(5))
    assert T.shape == (7, 5, 4, 4)


def test_symbolic_equals_numeric():
    al, a, th, d = sp.symbols("alpha a theta d", real=True)
    Ts = mdh_transform(al, a, th, d)
    values = {al: 0.3, a: 12.0, th: -1.1, d: 4.5}
    np.testing.assert_allclose(np.array(Ts.subs(values), dtype=float), mdh_transform(0.3, 12.0, -1.1, 4.5), atol=1e-14)


def test_symbolic_right_angle_is_exact():
    th = sp.Symbol("theta")
    T = mdh_transform(sp.pi / 2, 0, th, 7)
    assert T[1, 2] == -1 and T[1, 3] == -7 and T[2, 2] == 0


def test_symbolic_chain_product():
    t1, t2 = sp.symbols("t1 t2")
    links = [mdh_transform(0, 0, t1, 0), mdh_transform(0, 3, t2, 0)]
    T = chain(links)
    assert sp.simplify(T[0, 3] - 3 * sp.cos(t1)) == 0
    assert sp.simplify(T[0, 0] - sp.cos(t1 + t2)) == 0


@pytest.mark.parametrize("bad", [[np.nan], "abc"])
def test_bad_numeric_input_is_an_error(bad):
    with pytest.raises((ValueError, TypeError)):
        mdh_transform(bad, 0.0, 0.0, 0.0)
