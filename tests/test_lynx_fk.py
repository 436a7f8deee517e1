"""Forward kinematics and workspace of the Lynxmotion arm (Eqs. 2-6, Table 1, section 1.3)."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from kin.lynx import THETA, Lynxmotion
from kin.report import TABLE3, TABLE4

from .conftest import ARMS


def closed_form(q, d1, L1, L2, L3):
    """Independent planar derivation: radial reach and height in the arm plane."""
    t1, t2, t3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    radial = L1 * np.cos(t2) + L2 * np.cos(t2 + t3) + L3 * np.sin(t2 + t3 + t4)
    height = d1 + L1 * np.sin(t2) + L2 * np.sin(t2 + t3) - L3 * np.cos(t2 + t3 + t4)
    return np.stack([np.cos(t1) * radial, np.sin(t1) * radial, height], axis=-1)


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
def test_fk_matches_closed_form(dims, rng):
    arm = Lynxmotion(**dims)
    q = rng.uniform(-2 * np.pi, 2 * np.pi, (5000, 5))
    pose = arm.fk(q)
    np.testing.assert_allclose(pose[:, :3], closed_form(q, *arm.dimensions), atol=1e-9)
    np.testing.assert_allclose(pose[:, 3], q[:, 1] + q[:, 2] + q[:, 3], atol=0)
    np.testing.assert_array_equal(pose[:, 4], q[:, 4])


def test_fk_single_and_batch_agree(rng):
    arm = Lynxmotion()
    q = rng.uniform(-3, 3, (10, 5))
    batch = arm.fk(q)
    assert batch.shape == (10, 5) and arm.fk(q[3]).shape == (5,)
    np.testing.assert_allclose(arm.fk(q[3]), batch[3], atol=1e-12)


def test_fk_equals_last_transform_origin(rng):
    arm = Lynxmotion()
    q = rng.uniform(-3, 3, (50, 5))
    T = arm.transforms(q)
    assert T.shape == (50, 5, 4, 4)
    np.testing.assert_allclose(T[:, -1, :3, 3], arm.fk(q)[:, :3], atol=1e-9)


def test_table4_reproduced_from_table3():
    arm = Lynxmotion(L3=0.0)
    np.testing.assert_allclose(arm.fk(TABLE3).round(4), TABLE4, atol=1e-12)


def test_symbolic_position_is_eq6():
    t1, t2, t3, t4, t5 = THETA
    common = sp.sin(t2 + t3 + t4) + 2 * sp.cos(t2 + t3) + 2 * sp.cos(t2)
    eq6 = [150 * sp.cos(t1) * common, 150 * sp.sin(t1) * common,
           300 * sp.sin(t2 + t3) - 150 * sp.cos(t2 + t3 + t4) + 300 * sp.sin(t2) + 100]
    T05 = Lynxmotion().symbolic_fk()
    for i in range(3):
        assert sp.simplify(T05[i, 3] - eq6[i]) == 0


def test_symbolic_and_numeric_fk_agree(rng):
    arm = Lynxmotion(d1=90.0, L1=310.0, L2=280.0, L3=120.0)
    T = arm.symbolic_fk(symbolic_dimensions=True)
    from kin.lynx import DIMENSIONS
    q = rng.uniform(-3, 3, 5)
    subs = dict(zip(THETA, q)) | dict(zip(DIMENSIONS, arm.dimensions))
    np.testing.assert_allclose(np.array(T.subs(subs), dtype=float), arm.transforms(q)[-1], atol=1e-9)


@given(arrays(float, 5, elements=st.floats(-20, 20)))
def test_every_frame_is_a_rigid_transform(q):
    T = Lynxmotion().transforms(q)
    R = T[:, :3, :3]
    np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), np.broadcast_to(np.eye(3), R.shape), atol=1e-12)
    np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)


def test_workspace_samples_within_reach_and_ranges():
    arm = Lynxmotion()
    pts, q = arm.sample_workspace(20000, rng=1, return_q=True)
    assert pts.shape == (20000, 3) and q.shape == (20000, 5)
    assert np.all((q[:, 1] >= 0) & (q[:, 1] <= np.pi))
    reach = np.linalg.norm(pts - [0, 0, arm.d1], axis=1)
    assert reach.max() <= arm.L1 + arm.L2 + arm.L3 + 1e-9
    assert reach.max() > 0.98 * (arm.L1 + arm.L2 + arm.L3)  # the cloud fills out to the rim
    np.testing.assert_allclose(arm.sample_workspace(10, rng=5), arm.sample_workspace(10, rng=5))


def test_workspace_empty_sample():
    assert Lynxmotion().sample_workspace(0).shape == (0, 3)


@pytest.mark.parametrize("bad, match", [
    (np.zeros(4), "5 entries"),
    (np.zeros((3, 6)), "5 entries"),
    (np.zeros((2, 2, 5)), "dimension"),
    ([0, 0, np.nan, 0, 0], "finite"),
    ([0, 0, 0, np.inf, 0], "finite"),
    ("hello", "numeric"),
])
def test_fk_bad_input(bad, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion().fk(bad)


@pytest.mark.parametrize("dims, match", [
    (dict(L1=-1.0), "L1 must be > 0"),
    (dict(L2=0.0), "L2 must be > 0"),
    (dict(L3=-5.0), "L3 must be >= 0"),
    (dict(d1=float("nan")), "d1 must be a finite"),
    (dict(limits=((0, 1),)), "limits"),
])
def test_bad_dimensions(dims, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion(**dims)


@pytest.mark.parametrize("n", [-1, 2.5, True])
def test_bad_sample_count(n):
    with pytest.raises(ValueError, match="non-negative integer"):
        Lynxmotion().sample_workspace(n)
