"""The MDH link transform (Eq. 2) and the chain product (Eq. 3)."""

import warnings

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from kin.mdh import chain, cumulative, dh_transform, mdh_transform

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


@given(angles, lengths, angles, lengths)
def test_standard_dh_matches_screw_product(alpha, a, theta, d):
    # Denavit-Hartenberg: T = RotZ(theta) TransZ(d) TransX(a) RotX(alpha)
    expected = rot_z(theta) @ trans(z=d) @ trans(x=a) @ rot_x(alpha)
    np.testing.assert_allclose(dh_transform(alpha, a, theta, d), expected, atol=1e-9)


def test_standard_dh_hand_derived():
    c, s = np.sqrt(3) / 2, 0.5  # theta = 30 deg, alpha = 90 deg, a = 2, d = 5
    expected = np.array([[c, 0, s, 2 * c], [s, 0, -c, 2 * s], [0, 1, 0, 5], [0, 0, 0, 1]])
    np.testing.assert_allclose(dh_transform(np.pi / 2, 2.0, np.pi / 6, 5.0), expected, atol=1e-15)


def test_the_conventions_differ_but_agree_without_twist_and_offset():
    # with alpha = d = 0 both are a rotation about z then a shift along the rotated (DH) or unrotated (MDH) x
    T_dh, T_mdh = dh_transform(0.0, 3.0, 0.4, 0.0), mdh_transform(0.0, 3.0, 0.4, 0.0)
    np.testing.assert_allclose(T_dh[:3, :3], T_mdh[:3, :3], atol=1e-15)
    np.testing.assert_allclose(T_dh[:3, 3], [3 * np.cos(0.4), 3 * np.sin(0.4), 0], atol=1e-15)
    np.testing.assert_allclose(T_mdh[:3, 3], [3, 0, 0], atol=1e-15)


def test_standard_dh_symbolic_equals_numeric():
    al, a, th, d = sp.symbols("alpha a theta d", real=True)
    Ts = dh_transform(al, a, th, d)
    values = {al: 0.3, a: 12.0, th: -1.1, d: 4.5}
    np.testing.assert_allclose(np.array(Ts.subs(values), dtype=float), dh_transform(0.3, 12.0, -1.1, 4.5), atol=1e-14)
    assert dh_transform(sp.pi / 2, 0, th, 7)[2, 3] == 7 and dh_transform(sp.pi / 2, 0, th, 7)[2, 1] == 1
    assert dh_transform(sp.pi / 2, 2, th, 0.5)[2, 3] == sp.Float(0.5)  # a plain number beside symbols
    assert dh_transform(sp.pi / 2, 2, th, 3.0)[0, 3] == 2 * sp.cos(th)  # integral floats stay exact


@pytest.mark.parametrize("transform", [mdh_transform, dh_transform])
@pytest.mark.parametrize("k", range(4))
def test_one_symbolic_argument_gives_a_sympy_matrix(transform, k):
    args = [0.5, 2.0, 0.25, 3.0]
    x = sp.Symbol("x")
    args[k] = x
    T = transform(*args)
    assert isinstance(T, sp.MatrixBase) and x in T.free_symbols
    numeric = transform(*[0.7 if i == k else v for i, v in enumerate(args)])
    np.testing.assert_allclose(np.array(T.subs(x, 0.7), dtype=float), numeric, atol=1e-14)


def test_numbers_beside_symbols_stay_exact():
    t = sp.Symbol("t")
    assert mdh_transform(t, 2.0**60, 0, 0)[0, 3] == sp.Integer(2**60)  # a whole float: an exact integer
    assert dh_transform(0, 1e300, t, 0)[0, 3] == sp.Integer(int(1e300)) * sp.cos(t)
    assert mdh_transform(t, 0.5, 0, 0)[0, 3] == sp.Float(0.5)


def test_broadcast_shapes_of_both():
    assert dh_transform(np.zeros((3, 1)), 1.0, np.zeros(4), 0.0).shape == (3, 4, 4, 4)
    assert mdh_transform([], 1.0, 0.0, 0.0).shape == (0, 4, 4)


@pytest.mark.parametrize("transform", [mdh_transform, dh_transform])
@pytest.mark.parametrize(
    "args, match",
    [
        (([np.nan], 0.0, 0.0, 0.0), "alpha must be finite"),
        ((0.0, "abc", 0.0, 0.0), "a must be numeric"),
        ((0.0, 0.0, None, 0.0), "theta must be numeric"),
        ((0.0, 0.0, 0.0, [np.inf]), "d must be finite"),
        ((np.zeros(2), np.zeros(3), 0.0, 0.0), r"parameters do not broadcast together: alpha\(2,\), a\(3,\)"),
        ((sp.Symbol("x"), "abc", 0.0, 0.0), r"a must be a finite number \(mm\), got 'abc'"),
        ((sp.Symbol("x"), 0.0, float("nan"), 0.0), r"theta must be a finite number \(rad\)"),
        ((sp.oo, 0.0, sp.Symbol("t"), 0.0), "alpha of the .* transform must be a finite real expression"),
        ((-sp.oo, 0.0, sp.Symbol("t"), 0.0), "alpha of the .* transform must be a finite real expression"),
        ((sp.Symbol("t"), sp.zoo, 0.0, 0.0), "a of the .* transform must be a finite real expression"),
        ((sp.Symbol("t"), 0.0, 1 + sp.zoo, 0.0), "theta of the .* transform must be a finite real expression"),
        ((np.nan, 0.0, sp.Symbol("t"), 0.0), r"alpha must be a finite number \(rad\), got nan"),
        ((sp.Symbol("t"), 0.0, 0.0, "1"), r"d must be a finite number \(mm\), got '1'"),
        ((sp.Symbol("x"), 0.0, 0.0, sp.nan), "d of the .* transform must be a finite real expression"),
        ((sp.Symbol("x"), sp.Matrix([1]), 0.0, 0.0), r"a must be a finite number \(mm\), got Matrix"),
        (
            (sp.Symbol("x"), sp.Eq(sp.Symbol("y"), 1), 0.0, 0.0),
            "a of the .* transform must be a finite real expression",
        ),
        ((sp.Symbol("x"), True, 0.0, 0.0), "a must be a finite number"),
    ],
)
def test_bad_input_is_named(transform, args, match):
    with pytest.raises(ValueError, match=match):
        transform(*args)


def test_symbolic_message_names_the_convention():
    with pytest.raises(ValueError, match="of the standard DH transform"):
        dh_transform(sp.oo, 0, sp.Symbol("t"), 0)
    with pytest.raises(ValueError, match="of the modified DH transform"):
        mdh_transform(sp.oo, 0, sp.Symbol("t"), 0)
    with pytest.raises(ValueError, match="the standard DH parameters do not broadcast"):
        dh_transform(np.zeros(2), np.zeros(3), 0.0, 0.0)
    with pytest.raises(ValueError, match="the modified DH parameters do not broadcast"):
        mdh_transform(np.zeros(2), np.zeros(3), 0.0, 0.0)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros((0, 4, 4)), r"n >= 1 link transforms, got shape \(0, 4, 4\)"),
        (np.zeros((4, 4)), r"shape \(..., n, 4, 4\) .*got shape \(4, 4\)"),
        (np.zeros((2, 3, 4)), r"got shape \(2, 3, 4\)"),
        (np.full((1, 4, 4), np.nan), "transforms must be finite"),
        ("abc", "transforms must be numeric"),
        ([sp.eye(4), np.eye(4)], "transforms must all be 4 x 4 sympy matrices when one is; link 1 is ndarray"),
        ([sp.eye(4), sp.eye(3)], r"link 1 is \(3, 3\)"),
    ],
)
def test_chain_bad_input(bad, match):
    for f in (chain, cumulative):
        with pytest.raises(ValueError, match=match):
            f(bad)


def test_chain_of_one_link_and_batches():
    T = mdh_transform(0.1, 2.0, 0.3, 4.0)
    np.testing.assert_array_equal(chain(T[None]), T)
    np.testing.assert_array_equal(cumulative(T[None])[0], T)
    links = mdh_transform(np.zeros((5, 3)), 1.0, np.linspace(0, 1, 15).reshape(5, 3), 0.0)  # 5 chains of 3 links
    frames = cumulative(links)
    assert frames.shape == (5, 3, 4, 4) and chain(links).shape == (5, 4, 4)
    np.testing.assert_allclose(chain(links)[2], links[2, 0] @ links[2, 1] @ links[2, 2], atol=1e-14)
    assert not np.shares_memory(frames, links)  # the input is not overwritten
    assert chain([sp.eye(4)]) == sp.eye(4) and cumulative((sp.eye(4), sp.eye(4))) == [sp.eye(4), sp.eye(4)]


def test_a_chain_whose_overflow_meets_a_zero_is_refused_without_a_warning():
    # the second product multiplies the first one's inf by the third link's zeros: NaN, numpy's "invalid"
    links = np.tile(np.eye(4), (3, 1, 1))
    links[:, 0, 0] = 1e200
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for product in (chain, cumulative):
            with pytest.raises(ValueError, match="make the chain product overflow"):
                product(links)
