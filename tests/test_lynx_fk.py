"""Forward kinematics of the Lynxmotion arm (Eqs. 2-6, Table 1), its fast paths and its checks."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from kin.lynx import DIMENSIONS, THETA, Lynxmotion, MDHRow
from kin.mdh import cumulative, mdh_transform
from kin.report import TABLE3, TABLE4

from .conftest import ARMS


def closed_form(q, d1, L1, L2, L3):
    """Independent planar derivation: radial reach and height in the arm plane."""
    t1, t2, t3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    radial = L1 * np.cos(t2) + L2 * np.cos(t2 + t3) + L3 * np.sin(t2 + t3 + t4)
    height = d1 + L1 * np.sin(t2) + L2 * np.sin(t2 + t3) - L3 * np.cos(t2 + t3 + t4)
    return np.stack([np.cos(t1) * radial, np.sin(t1) * radial, height], axis=-1)


def link_product(arm, q):
    """Independent frames: the five MDH link matrices (Eq. 2) multiplied out (Eq. 3), one configuration."""
    rows = [(0, 0, arm.d1), (np.pi / 2, 0, 0), (0, arm.L1, 0), (0, arm.L2, 0), (np.pi / 2, 0, arm.L3)]
    T, out = np.eye(4), []
    for (alpha, a, d), theta in zip(rows, q):
        T = T @ mdh_transform(alpha, a, theta, d)
        out.append(T)
    return np.array(out)


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
def test_fk_matches_closed_form(dims, rng):
    arm = Lynxmotion(**dims)
    q = rng.uniform(-2 * np.pi, 2 * np.pi, (5000, 5))
    pose = arm.fk(q)
    np.testing.assert_allclose(pose[:, :3], closed_form(q, *arm.dimensions), atol=1e-9)
    np.testing.assert_allclose(pose[:, 3], q[:, 1] + q[:, 2] + q[:, 3], atol=0)
    np.testing.assert_array_equal(pose[:, 4], q[:, 4])


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
def test_single_configuration_path_agrees_with_batch(dims, rng):
    arm = Lynxmotion(**dims)
    Q = rng.uniform(-4, 4, (20, 5))
    batch, frames = arm.fk(Q), arm.transforms(Q)
    for k, q in enumerate(Q):
        for form in (q, q.tolist(), tuple(q.tolist())):  # the fast path: float64 array, list, tuple
            np.testing.assert_allclose(arm.fk(form), batch[k], rtol=1e-13, atol=1e-12)
            np.testing.assert_allclose(arm.transforms(form), frames[k], rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(arm.fk(q.astype(np.float32)), batch[k], atol=1e-3)  # declined: general path
    assert arm.fk([0, 0, 0, 0, 0]).dtype == np.float64 and arm.fk([0, 0, 0, 0, 0]).shape == (5,)
    np.testing.assert_array_equal(arm.fk([1, 0, 0, 0, 2]), arm.fk([1.0, 0.0, 0.0, 0.0, 2.0]))


def test_a_list_of_five_floats_is_checked_inline(monkeypatch, rng):
    """The usual single call (a list of five Python floats) skips even _five; every other form goes through it,
    and a list that is not five finite floats falls back to it (and to the full check)."""
    import kin.lynx.fk as lynx_fk
    import kin.lynx.velocity as lynx_velocity

    arm = Lynxmotion()
    Q = rng.uniform(-4, 4, (10, 5))
    want = {"fk": arm.fk(Q), "jacobian": arm.jacobian(Q), "geometric_jacobian": arm.geometric_jacobian(Q)}

    def declined(value):
        raise AssertionError("_five was called")

    for module in (lynx_fk, lynx_velocity):
        monkeypatch.setattr(module, "_five", declined)
    for name, batch in want.items():
        f = getattr(arm, name)
        for q, b in zip(Q, batch):
            np.testing.assert_array_equal(f(q.tolist()), b)
        for form in (Q[0], tuple(Q[0].tolist()), [0, 0.0, 0.0, 0.0, 0.0], [0.0, math.nan, 0.0, 0.0, 0.0], [0.0] * 4):
            with pytest.raises(AssertionError, match="_five was called"):
                f(form)


def test_fk_shapes(rng):
    arm = Lynxmotion()
    q = rng.uniform(-3, 3, (10, 5))
    assert arm.fk(q).shape == (10, 5) and arm.fk(q[3]).shape == (5,)
    assert arm.fk(np.zeros((0, 5))).shape == (0, 5)
    assert arm.transforms(q).shape == (10, 5, 4, 4) and arm.transforms(q[3]).shape == (5, 4, 4)
    assert arm.transforms(np.zeros((0, 5))).shape == (0, 5, 4, 4)


def test_table4_reproduced_from_table3():
    arm = Lynxmotion(L3=0.0)
    np.testing.assert_allclose(arm.fk(TABLE3).round(4), TABLE4, atol=1e-12)


def test_symbolic_position_is_eq6():
    t1, t2, t3, t4, t5 = THETA
    common = sp.sin(t2 + t3 + t4) + 2 * sp.cos(t2 + t3) + 2 * sp.cos(t2)
    eq6 = [
        150 * sp.cos(t1) * common,
        150 * sp.sin(t1) * common,
        300 * sp.sin(t2 + t3) - 150 * sp.cos(t2 + t3 + t4) + 300 * sp.sin(t2) + 100,
    ]
    T05 = Lynxmotion().symbolic_fk()
    P = Lynxmotion().symbolic_position()
    for i in range(3):
        assert sp.simplify(T05[i, 3] - eq6[i]) == 0
        assert sp.simplify(P[i] - eq6[i]) == 0


def test_symbolic_forms_keep_or_substitute_dimensions():
    arm = Lynxmotion(d1=90.0, L1=310.0, L2=280.0, L3=120.5)
    d1, L1, L2, L3 = DIMENSIONS
    z = arm.symbolic_position(symbolic_dimensions=True)[2]
    assert z.free_symbols == {d1, L1, L2, L3, *THETA[1:4]}
    numeric = arm.symbolic_position()[2]
    assert numeric.free_symbols == set(THETA[1:4])
    assert sp.simplify(numeric - z.subs({d1: 90, L1: 310, L2: 280, L3: sp.Rational(241, 2)})) == 0
    frames = arm.symbolic_transforms()
    assert len(frames) == 5 and frames[2][2, 3] == 310 * sp.sin(THETA[1]) + 90
    assert arm.symbolic_transforms(symbolic_dimensions=True)[2][2, 3] == L1 * sp.sin(THETA[1]) + d1
    assert (
        sp.simplify(
            arm.symbolic_fk(symbolic_dimensions=True)[0, 2] - sp.sin(THETA[1] + THETA[2] + THETA[3]) * sp.cos(THETA[0])
        )
        == 0
    )


def test_symbolic_and_numeric_transforms_agree(rng):
    arm = Lynxmotion(d1=90.0, L1=310.0, L2=280.0, L3=120.0)
    q = rng.uniform(-3, 3, 5)
    subs = dict(zip(THETA, q)) | dict(zip(DIMENSIONS, arm.dimensions))
    for k, T in enumerate(arm.symbolic_transforms(symbolic_dimensions=True)):
        np.testing.assert_allclose(np.array(T.subs(subs), dtype=float), arm.transforms(q)[k], atol=1e-9)


def test_dh_table_symbolic_rows_are_table1():
    d1, L1, L2, L3 = DIMENSIONS
    rows = Lynxmotion().dh_table(symbolic=True)
    assert [r.n for r in rows] == [1, 2, 3, 4, 5]
    assert [r.a for r in rows] == [0, 0, L1, L2, 0]  # a_3 = L2 for joint 4 (symbols, not numbers)
    assert [r.alpha for r in rows] == [0, sp.pi / 2, 0, 0, sp.pi / 2]
    assert [r.d for r in rows] == [d1, 0, 0, 0, L3]
    assert [r.theta for r in rows] == list(THETA)
    assert isinstance(rows[0], MDHRow)


def test_dh_table_numeric_rows():
    rows = Lynxmotion(d1=90.0, L1=310.0, L2=280.0, L3=120.0).dh_table()
    assert [r.a for r in rows] == [0.0, 0.0, 310.0, 280.0, 0.0]
    assert [r.d for r in rows] == [90.0, 0.0, 0.0, 0.0, 120.0]
    assert [r.alpha for r in rows] == [0.0, np.pi / 2, 0.0, 0.0, np.pi / 2]
    assert [r.theta for r in rows] == [0.0] * 5
    assert all(type(v) is float for r in rows for v in r[1:])


def test_dh_table_builds_the_chain(rng):
    arm = Lynxmotion(d1=90.0, L1=310.0, L2=280.0, L3=120.0)
    q = rng.uniform(-3, 3, 5)
    links = [mdh_transform(r.alpha, r.a, qi + r.theta, r.d) for r, qi in zip(arm.dh_table(), q)]
    np.testing.assert_allclose(cumulative(np.array(links)), arm.transforms(q), atol=1e-10)


@given(arrays(float, 5, elements=st.floats(-20, 20)))
def test_every_frame_is_a_rigid_transform(q):
    T = Lynxmotion().transforms(q)
    R = T[:, :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)


def test_within_limits():
    arm = Lynxmotion()
    q = np.array(
        [
            [0, 0, 0, 0, 0],
            [0, np.pi, 0, 0, 0],
            [0, -0.1, 0, 0, 0],
            [0, 2 * np.pi + 0.1, 0, 0, 0],
            [-3, 1, -3, -3, 100.0],
            [0, np.pi + 2e-9, 0, 0, 0],
            [0, np.pi + 5e-10, 0, 0, 0],
            [0, -5e-10, 0, 0, 0],
            [0, -2e-9, 0, 0, 0],
        ]
    )
    np.testing.assert_array_equal(arm.within_limits(q), [True, True, False, True, True, False, True, True, False])
    assert arm.within_limits(q[0]) is True and arm.within_limits(q[2]) is False
    narrow = Lynxmotion(limits=[[0.5, 1.0], [0, np.pi], [0, 2 * np.pi], [0, 2 * np.pi], [-1, 1]])
    np.testing.assert_array_equal(
        narrow.within_limits(
            [
                [0.7, 1, 0, 0, 0],
                [0.7 + 2 * np.pi, 1, 0, 0, 0],
                [0.2, 1, 0, 0, 0],
                [1.2, 1, 0, 0, 0],
                [0.7, 1, 0, 0, 1.5],
                [0.7, 1, 0, 0, -1.0],
            ]
        ),
        [True, True, False, False, False, True],
    )


# ----------------------------------------------------------------------------------------------- constructor


def test_dimensions_and_limits_are_normalised():
    arm = Lynxmotion(
        d1=np.float32(100),
        L1=np.int64(300),
        L2=300,
        L3=150,
        limits=[[0, 2 * np.pi], [0, np.pi], [0, 2 * np.pi], [0, 2 * np.pi], [-np.inf, np.inf]],
    )
    assert arm.dimensions == (100.0, 300.0, 300.0, 150.0) and all(type(v) is float for v in arm.dimensions)
    assert isinstance(arm.limits, tuple) and all(isinstance(p, tuple) and len(p) == 2 for p in arm.limits)
    assert all(type(v) is float for p in arm.limits for v in p)
    assert arm == Lynxmotion() and hash(arm) == hash(Lynxmotion())  # hashable: a frozen value
    assert Lynxmotion(L3=0.0) != Lynxmotion() and len({Lynxmotion(), Lynxmotion(), Lynxmotion(L3=0)}) == 2
    assert "limits=((0.0, 6.28" in repr(arm)


@pytest.mark.parametrize(
    "dims, match",
    [
        (dict(L1=-1.0), "L1 must be > 0 mm, got -1"),
        (dict(L2=0.0), "L2 must be > 0 mm, got 0"),
        (dict(L3=-5.0), "L3 must be >= 0 mm, got -5"),
        (dict(d1=-0.5), "d1 must be >= 0 mm"),
        (dict(d1=float("nan")), r"d1 must be a finite number \(mm\)"),
        (dict(L1=True), r"L1 must be a finite number \(mm\), got True"),
        (dict(L2="300"), "L2 must be a finite number"),
        (dict(L3=None), "L3 must be a finite number"),
        (dict(L1=1e150), r"L1 = 1e\+150 mm is beyond the largest supported length 1e\+100 mm"),
        (dict(d1=2e100), r"d1 = 2e\+100 mm is beyond the largest supported length"),
        (dict(L2=1e-300), r"L2 = 1e-300 mm is below the smallest supported link length 1e-100 mm"),
        (dict(L1=1e-7), r"L1 = 1e-07 mm is too short beside the arm's size d1 \+ L1 \+ L2 \+ L3 = 550 mm"),
        (dict(limits=((0, 1),)), r"limits must be 5 \(low, high\) pairs .*got shape \(1, 2\)"),
        (dict(limits=[[0, 1]] * 4 + [[2, 1]]), r"low <= high .*theta5 has \(2, 1\)"),
        (dict(limits=[[0, 1]] * 4 + [[np.inf, np.inf]]), r"theta5 has \(inf, inf\)"),
        (dict(limits=[[0, 1]] * 4 + [[-np.inf, -np.inf]]), r"theta5 has \(-inf, -inf\)"),
        (dict(limits=[[0, 1]] * 4 + [[0, np.nan]]), "not NaN"),
        (dict(limits=[[0, 1]] * 4 + [[0]]), "limits must be 5"),
        (dict(limits="abc"), "limits must be 5 .*'abc'"),
        (dict(limits=None), "limits must be 5 .*None"),
        (dict(limits=[[True, False]] * 5), "limits must be 5"),
    ],
)
def test_bad_dimensions(dims, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion(**dims)


def test_extreme_but_supported_dimensions_work(rng):
    for scale in (1e-95, 1e95):
        arm = Lynxmotion(d1=scale, L1=3 * scale, L2=2 * scale, L3=scale)
        q = rng.uniform(-3, 3, (50, 5))
        pose = arm.fk(q)
        np.testing.assert_allclose(pose[:, :3] / scale, Lynxmotion(1.0, 3.0, 2.0, 1.0).fk(q)[:, :3], atol=1e-12)
        sols = arm.ik(pose, near=q)  # the branch of q, among all four
        np.testing.assert_allclose(sols, q, atol=1e-6)
        np.testing.assert_allclose(arm.fk(sols)[:, :3] / scale, pose[:, :3] / scale, atol=1e-11)
        assert np.isfinite(arm.workspace_volume()) and arm.workspace_volume() > 0
        assert math.isclose(
            arm.workspace_volume() / scale**3, Lynxmotion(1.0, 3.0, 2.0, 1.0).workspace_volume(), rel_tol=1e-12
        )


# ----------------------------------------------------------------------------------------------- workspace


def test_workspace_samples_within_reach_and_ranges():
    arm = Lynxmotion()
    pts, q = arm.sample_workspace(20000, rng=1, return_q=True)
    assert pts.shape == (20000, 3) and q.shape == (20000, 5)
    assert np.all((q[:, 1] >= 0) & (q[:, 1] <= np.pi))
    assert np.all((q[:, 0] >= 0) & (q[:, 0] <= 2 * np.pi)) and np.all(np.abs(q[:, 4]) <= np.pi)
    assert q[:, 4].min() < -3 and q[:, 4].max() > 3  # theta5 unlimited: [-pi, pi]
    np.testing.assert_allclose(pts, arm.fk(q)[:, :3])
    reach = np.linalg.norm(pts - [0, 0, arm.d1], axis=1)
    assert reach.max() <= arm.L1 + arm.L2 + arm.L3 + 1e-9
    assert reach.max() > 0.98 * (arm.L1 + arm.L2 + arm.L3)  # the cloud fills out to the rim
    assert pts[:, 2].min() >= arm.d1 - arm.L2 - arm.L3 - 1e-9  # nothing below d1 - L2 - L3
    np.testing.assert_array_equal(arm.sample_workspace(10, rng=5), arm.sample_workspace(10, rng=5))
    generator = np.random.default_rng(5)
    np.testing.assert_array_equal(arm.sample_workspace(10, rng=generator), arm.sample_workspace(10, rng=5))
    assert not np.array_equal(arm.sample_workspace(10, rng=5), arm.sample_workspace(10, rng=6))
    narrow = Lynxmotion(limits=[[0.5, 1.0], [0, 0.1], [0, 0.1], [0, 0.1], [-1, 1]])
    q = narrow.sample_workspace(1000, rng=2, return_q=True).q
    assert np.all((q[:, 0] >= 0.5) & (q[:, 0] <= 1.0) & (q[:, 4] >= -1) & (q[:, 4] <= 1))


def test_workspace_empty_sample():
    assert Lynxmotion().sample_workspace(0).shape == (0, 3)


@pytest.mark.parametrize(
    "n, match",
    [
        (-1, "n must be >= 0, got -1"),
        (2.5, "n must be an integer, got 2.5"),
        (True, "n must be an integer, got True"),
        ("10", "n must be an integer"),
        (10**12, r"would need 1e\+12 joint samples \(n\), above the limit of 1e\+08"),
    ],
)
def test_bad_sample_count(n, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion().sample_workspace(n)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(rng="abc"), "rng must be None, an integer seed"),
        (dict(rng=-1), "rng must be"),
        (dict(return_q="yes"), "return_q must be"),
    ],
)
def test_bad_sample_options(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion().sample_workspace(10, **kwargs)


@pytest.mark.parametrize(
    "bad, match",
    [
        (np.zeros(4), "5 entries"),
        (np.zeros((3, 6)), "5 entries"),
        (np.zeros((2, 2, 5)), "dimension"),
        ([0, 0, np.nan, 0, 0], "finite"),
        ([0, 0, 0, np.inf, 0], "finite"),
        ([0.0, 0.0, 0.0, 1e308, 1e308], None),  # finite, the fast path's sum overflows: the full check accepts
        ("hello", "numeric"),
        (None, "numeric"),
    ],
)
def test_fk_bad_input(bad, match):
    arm = Lynxmotion()
    if match is None:
        assert arm.fk(bad).shape == (5,)
        return
    for call in (arm.fk, arm.transforms, arm.within_limits):
        with pytest.raises(ValueError, match=match):
            call(bad)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda a: a.symbolic_fk("yes"), "symbolic_dimensions must be True or False"),
        (lambda a: a.symbolic_position(1), "symbolic_dimensions must be True or False"),
        (lambda a: a.symbolic_transforms(None), "symbolic_dimensions must be True or False"),
        (lambda a: a.dh_table(symbolic="no"), "symbolic must be True or False"),
    ],
)
def test_bad_flags(call, match):
    with pytest.raises(ValueError, match=match):
        call(Lynxmotion())


def test_transforms_of_one_configuration_given_in_another_dtype(rng):
    arm = Lynxmotion()
    q = rng.uniform(-1, 1, 5).astype(np.float32)
    T = arm.transforms(q)
    assert T.shape == (5, 4, 4)
    np.testing.assert_allclose(T, link_product(arm, q.astype(float)), rtol=0, atol=1e-9)


@pytest.mark.parametrize("method", ["fk", "transforms", "jacobian", "geometric_jacobian"])
def test_a_bool_in_one_configuration_is_refused_by_the_fast_path_too(method):
    with pytest.raises(ValueError, match="q must be numeric, not boolean"):
        getattr(Lynxmotion(), method)([True, 0.0, 0.0, 0.0, 0.0])


def test_tool_frame_is_the_last_of_the_transforms(rng):
    from .conftest import ARMS

    for dims in ARMS.values():
        arm = Lynxmotion(**dims)
        Q = rng.uniform(-np.pi, np.pi, (5000, 5))
        T = arm.tool_frame(Q)
        assert T.shape == (5000, 4, 4)
        np.testing.assert_allclose(T, arm.transforms(Q)[:, -1], rtol=0, atol=1e-12)
        np.testing.assert_allclose(T[:, :3, 3], arm.fk(Q)[:, :3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(arm.tool_frame(Q[7]), T[7], rtol=0, atol=1e-12)
        np.testing.assert_allclose(arm.tool_frame(Q[7].tolist()), T[7], rtol=0, atol=1e-12)
        assert arm.tool_frame(Q[:0]).shape == (0, 4, 4)
    with pytest.raises(ValueError, match="q must have 5 entries"):
        Lynxmotion().tool_frame([0.0, 0.0])
