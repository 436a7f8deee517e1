"""The arm's machinery: the derivation rebuilt from scratch, the residual check of ik_frame, message details."""

import numpy as np
import pytest
import sympy as sp

import kin.angles as angles
import kin.lynx.frame as frame
import kin.lynx.ik as lynx_ik
import kin.lynx.model as model
import kin.lynx.symbolic as symbolic
from kin import Unreachable, wrap
from kin.lynx import BRANCHES, DIMENSIONS, THETA, Lynxmotion, WorkspaceSection
from kin.mdh import mdh_transform

from .conftest import ARMS
from .test_lynx_fk import link_product
from .test_lynx_velocity import central_jacobian, det_by_hand

CACHES = (
    symbolic._SINGLE,
    symbolic._symbolic_rows,
    symbolic._symbolic_frames,
    symbolic._fk_position,
    symbolic._fk_frames,
    symbolic._fk_end_frame,
    frame._frame_kernel,
)


def closed_form(q, d1, L1, L2, L3):
    t1, t2, t3, t4 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    radial = L1 * np.cos(t2) + L2 * np.cos(t2 + t3) + L3 * np.sin(t2 + t3 + t4)
    height = d1 + L1 * np.sin(t2) + L2 * np.sin(t2 + t3) - L3 * np.cos(t2 + t3 + t4)
    return np.stack([np.cos(t1) * radial, np.sin(t1) * radial, height], axis=-1)


def test_the_derivation_rebuilt_from_scratch(rng):
    """Clear every cached derivation and check what it builds (the caches would hide a broken rebuild)."""
    for c in CACHES:
        c.cache_clear()
    try:
        d1, L1, L2, L3 = DIMENSIONS
        rows = symbolic._symbolic_rows()
        assert [r.n for r in rows] == [1, 2, 3, 4, 5] and [r.theta for r in rows] == list(THETA)
        assert [r.a for r in rows] == [0, 0, L1, L2, 0] and [r.d for r in rows] == [d1, 0, 0, 0, L3]
        assert [r.alpha for r in rows] == [0, sp.pi / 2, 0, 0, sp.pi / 2]
        frames = symbolic._symbolic_frames()
        assert len(frames) == 5 and all(T.shape == (4, 4) for T in frames)
        assert frames[2][2, 3] == L1 * sp.sin(THETA[1]) + d1  # simplified with the sum of angles
        arm = Lynxmotion(d1=90.0, L1=310.0, L2=280.0, L3=120.0)
        Q = rng.uniform(-4, 4, (40, 5))
        expected = closed_form(Q, *arm.dimensions)
        np.testing.assert_allclose(arm.fk(Q)[:, :3], expected, atol=1e-9)
        np.testing.assert_allclose([arm.fk(q.tolist())[:3] for q in Q], expected, atol=1e-9)
        rows_num = [(0, 0, 90.0), (np.pi / 2, 0, 0), (0, 310.0, 0), (0, 280.0, 0), (np.pi / 2, 0, 120.0)]
        for q in Q[:5]:
            T, want = np.eye(4), []
            for (alpha, a, d), theta in zip(rows_num, q):
                T = T @ mdh_transform(alpha, a, theta, d)
                want.append(T)
            np.testing.assert_allclose(arm.transforms(q.tolist()), want, atol=1e-10)
            np.testing.assert_allclose(arm.transforms(q[None])[0], want, atol=1e-10)
            S = arm.ik_frame(want[-1])
            assert len(S) == 4 and np.min(np.abs(angles.wrap_unchecked(S - q)).max(axis=1)) < 1e-6
        P = arm.symbolic_position(symbolic_dimensions=True)
        assert (
            P.shape == (3, 1)
            and P[2]
            == L1 * sp.sin(THETA[1])
            + L2 * sp.sin(THETA[1] + THETA[2])
            - L3 * sp.cos(THETA[1] + THETA[2] + THETA[3])
            + d1
        )
        assert arm.symbolic_fk(symbolic_dimensions=True).shape == (4, 4)
    finally:
        for c in CACHES:
            c.cache_clear()


@pytest.mark.parametrize("error, kept", [(1e-6, 0), (1e-14, 4)])
def test_the_residual_check_drops_solutions_that_miss_the_frame(monkeypatch, error, kept):
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    original = frame._frame_branch

    def off(ops, g, phi, psi, mu, u_end, z, shoulder, elbow):
        ok, (t1, t2, t3, t4, t5) = original(ops, g, phi, psi, mu, u_end, z, shoulder, elbow)
        return ok, (t1, t2 + error, t3, t4, t5)  # a kernel that misses by `error` rad

    monkeypatch.setattr(frame, "_frame_branch", off)
    frame._frame_kernel.cache_clear()  # the one-frame kernel is printed from _frame_branch: print it again
    try:
        assert len(arm.ik_frame(T)) == kept
        S = arm.ik_frame(np.stack([T, T]))
        assert (~np.isnan(S[..., 0])).sum() == 2 * kept
        if kept == 0:
            with pytest.raises(Unreachable):
                arm.ik_frame(T, strict=True)
    finally:
        monkeypatch.undo()
        frame._frame_kernel.cache_clear()


def test_batch_strict_message_names_the_frame_and_the_distance():
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    far = T.copy()
    far[:3, 3] = [900.0, 0.0, 400.0]
    far[:3, :3] = np.diag([1.0, -1.0, -1.0])  # tool axis straight down: wrist centre 150 mm above
    wrist = np.linalg.norm(np.array([900.0, 0.0, 550.0]) - [0.0, 0.0, 100.0])
    with pytest.raises(
        Unreachable,
        match=rf"^frame T\[1\]: its wrist centre is {wrist - 600:.6g} mm beyond the "
        rf"reach L1 \+ L2 = 600 mm of the shoulder \(distance {wrist:.6g} mm\)$",
    ):
        arm.ik_frame(np.stack([T, far]), strict=True)
    with pytest.raises(Unreachable, match=rf"^frame T: its wrist centre is {wrist - 600:.6g} mm beyond"):
        arm.ik_frame(far, strict=True)


def test_messages_carry_the_pose():
    arm = Lynxmotion(L3=0.0)
    pose = arm.fk([0.0, -1.2, 0.3, 0.0, 0.0])
    with pytest.raises(Unreachable, match=r"^pose \[295.19, 0, -414.61, -0.9, 0\] is reachable but no solution"):
        arm.ik(pose, limits=True)
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1] @ np.array(
        [[1, 0, 0, 0], [0, 0.6, -0.8, 0], [0, 0.8, 0.6, 0], [0, 0, 0, 1.0]]
    )
    with pytest.raises(Unreachable, match=r"^frame T: its tool axis .* no pose vector describes it$"):
        arm.pose_of_frame(T)


def test_numeric_table_rows_are_numbered():
    assert [r.n for r in Lynxmotion().dh_table()] == [1, 2, 3, 4, 5]
    assert len(Lynxmotion().dh_table()) == 5


def test_polyline_joins_loops_with_nan_rows():
    a = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    b = a + 5.0
    s = WorkspaceSection(arcs=(), axis=(), loops=(a, b), area=0.0, volume=0.0)
    line = s.polyline()
    assert line.shape == (9, 2)
    np.testing.assert_array_equal(line[:4], a)
    assert np.isnan(line[4]).all()
    np.testing.assert_array_equal(line[5:], b)
    one = WorkspaceSection(arcs=(), axis=(), loops=(a,), area=0.0, volume=0.0).polyline()
    np.testing.assert_array_equal(one, a)


@pytest.mark.parametrize("entry, what", [(3, "position"), (0, "rotation")])
def test_the_residual_check_drops_exactly_the_rows_that_miss(monkeypatch, entry, what):
    """An end frame that is off in one entry (position x, or rotation R00) for the solutions with theta3 < 0 only."""
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    kernel, on_columns = frame._frame_kernel(), frame._frame_kernel_numpy()  # printed before the patches

    def shifted():  # the batch's check: the kernel's code on numpy columns
        f = on_columns

        def g(*args):
            out = list(f(*args))
            for k in range(1, 33, 8):  # per branch: reaches, theta1..theta5, position and rotation errors
                out[k + (6 if what == "position" else 7)] += np.where(out[k + 3] < 0, 1e-6, 0.0)
            return out

        return g

    def shifted_one():  # the one-frame kernel's check
        f = kernel

        def g(*args):
            out = list(f(*args))
            for k in range(1, 33, 8):  # per branch: reaches, theta1..theta5, position and rotation errors
                out[k + (6 if what == "position" else 7)] += 1e-6 if out[k + 3] < 0 else 0.0
            return out

        return g

    monkeypatch.setattr(frame, "_frame_kernel_numpy", shifted)
    monkeypatch.setattr(frame, "_frame_kernel", shifted_one)
    sols = arm.ik_frame(T)
    assert len(sols) == 2 and np.all(sols[:, 2] > 0), what
    S = arm.ik_frame(np.stack([T, T, T]))
    np.testing.assert_array_equal(np.isnan(S[..., 0]), np.broadcast_to([True, False, False, True], (3, 4)))


def test_single_frame_messages_say_T():
    arm = Lynxmotion()
    T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    with pytest.raises(ValueError, match=r"^T is not a rigid transform: its rotation is a reflection"):
        arm.ik_frame(T @ np.diag([1.0, 1.0, -1.0, 1.0]))
    scaled = T.copy()
    scaled[:3, :3] *= 1 + 0.45e-9  # R R^T within 1e-9 of I, but det R = 1 + 1.35e-9
    with pytest.raises(ValueError, match=r"^T is not a rigid transform: det R = 1.0000000013\d*, not 1 \(tolerance"):
        arm.ik_frame(scaled)
    with pytest.raises(ValueError, match=r"^T\[0\] is not a rigid transform: det R"):
        arm.pose_of_frame(scaled[None])
    assert arm.pose_of_frame(np.zeros((0, 4, 4))).shape == (0, 5)


def test_reach_messages_with_numbers():
    arm = Lynxmotion()
    pose = [900.0, 0.0, 100.0, 0.5, 0.0]
    for shoulder, sign in (("front", 1.0), ("back", -1.0)):
        D = np.hypot(sign * 900.0 - 150.0 * np.sin(0.5), 0.0 + 150.0 * np.cos(0.5))
        with pytest.raises(
            Unreachable,
            match=rf"^pose \[900, 0, 100, 0.5, 0\]: wrist centre is {D - 600:.6g} mm "
            rf"beyond the reach L1 \+ L2 = 600 mm of the shoulder "
            rf"\(distance {D:.6g} mm\) \({shoulder} shoulder\)$",
        ):
            arm.ik(pose, shoulder=shoulder)
    short = Lynxmotion(L1=250.0, L2=400.0, L3=0.0)  # the forearm longer than the upper arm
    with pytest.raises(
        Unreachable,
        match=r"wrist centre is 100 mm closer than \|L1 - L2\| = 150 mm to the shoulder "
        r"\(distance 50 mm\)",
    ):
        short.ik([50.0, 0.0, 100.0, 0.0, 0.0])


def test_sampling_a_half_open_range():
    arm = Lynxmotion(limits=((0, 7), (0, np.pi), (0, 7), (0, 7), (-np.inf, 1.0)))
    q = arm.sample_workspace(2000, rng=4, return_q=True).q
    assert np.isfinite(q).all() and q[:, 4].min() >= -np.pi and q[:, 4].max() <= 1.0 and q[:, 4].min() < -3.0
    arm = Lynxmotion(limits=((0, 7), (0, np.pi), (0, 7), (0, 7), (-1.0, np.inf)))
    q = arm.sample_workspace(2000, rng=4, return_q=True).q
    assert q[:, 4].min() >= -1.0 and q[:, 4].max() <= np.pi and q[:, 4].max() > 3.0


def test_inputs_off_the_fast_path_give_the_same_answers():
    arm = Lynxmotion()
    pose = [350, 200, 300, 0, 0]  # ints: a list the fast path takes
    want = arm.ik_all([350.0, 200.0, 300.0, 0.0, 0.0])
    for form in (np.array(pose), np.array(pose, dtype=np.float32), np.array(pose, dtype=np.int64), pose):
        np.testing.assert_allclose(arm.ik_all(form), want, atol=1e-12)
        np.testing.assert_allclose(arm.ik(form), want[0], atol=1e-12)
        np.testing.assert_allclose(arm.fk(arm.ik(form)), arm.fk(want[0]), atol=1e-9)


def test_path_starts_on_the_first_branch_that_reaches_its_first_sample():
    arm = Lynxmotion(L1=400.0, L2=250.0, L3=100.0)
    only_back = [60.0, 0.0, arm.d1, np.pi / 2, 0.0]  # the front shoulder cannot reach it
    everyone = [400.0, 0.0, 300.0, 0.0, 0.0]
    assert len(arm.ik_all(only_back)) == 2 and len(arm.ik_all(everyone)) == 4
    q = arm.ik_path([only_back, everyone])
    np.testing.assert_allclose(q[0], arm.ik(only_back, shoulder="back"), atol=1e-12)  # back / up: the first valid
    assert np.isfinite(q).all()


def test_the_symbolic_derivation_from_scratch(rng):
    # the chain, its Jacobians and det J are derived once per process (functools.cache) and then reused;
    # derived again here, with the caches emptied, they must give the same numbers
    cached = [f for f in vars(symbolic).values() if callable(getattr(f, "cache_clear", None))]
    assert len(cached) >= 10
    for f in cached:
        f.cache_clear()
    arm = Lynxmotion(**ARMS["L1!=L2"])
    q, qd = rng.uniform(-np.pi, np.pi, (40, 5)), rng.normal(size=(40, 5))
    np.testing.assert_allclose(arm.fk(q)[:, :3], closed_form(q, *arm.dimensions), rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.fk(q[0])[:3], closed_form(q[0], *arm.dimensions), rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.transforms(q[0]), link_product(arm, q[0]), rtol=0, atol=1e-9)
    J = arm.jacobian(q)
    np.testing.assert_allclose(J, central_jacobian(arm, q), rtol=0, atol=1e-5)
    np.testing.assert_allclose(arm.jacobian(q[0]), J[0], rtol=0, atol=1e-12)
    h = 1e-6
    fd = (arm.jacobian(q + h * qd) - arm.jacobian(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(arm.jacobian_dot(q, qd), fd, rtol=0, atol=1e-6 * np.abs(fd).max())
    np.testing.assert_allclose(arm.geometric_jacobian(q)[:, :3], J[:, :3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.geometric_jacobian(q[0])[:3], J[0, :3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.manipulability(q), np.abs(det_by_hand(arm, q)), rtol=1e-9, atol=1e-6)
    pose = arm.fk(q[1])
    assert np.abs(arm.fk(arm.ik(pose)) - pose).max() <= 1e-9


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
def test_transforms_equal_the_link_product_across_blocks(dims, rng):
    arm = Lynxmotion(**dims)
    n = 2 * model._BLOCK + 17  # three blocks, the last one partial
    Q = rng.uniform(-4, 4, (n, 5))
    T = arm.transforms(Q)
    for k in (0, 1, model._BLOCK - 1, model._BLOCK, 2 * model._BLOCK, n - 1):
        np.testing.assert_allclose(T[k], link_product(arm, Q[k]), atol=1e-10)
    np.testing.assert_array_equal(T[:, :, 3, :], np.broadcast_to([0.0, 0.0, 0.0, 1.0], (n, 5, 4)))
    np.testing.assert_allclose(T[:, -1, :3, 3], arm.fk(Q)[:, :3], atol=1e-9)


def test_fk_is_generated_from_the_symbolic_chain(monkeypatch):
    """Change one row of the symbolic table: every numeric path must follow (no hand-typed copy anywhere)."""
    caches = (
        symbolic._SINGLE,
        symbolic._symbolic_rows,
        symbolic._symbolic_frames,
        symbolic._symbolic_pose,
        symbolic._fk_position,
        symbolic._fk_pose,
        symbolic._fk_frames,
        symbolic._fk_end_frame,
    )
    original = symbolic._symbolic_rows()
    doubled = tuple(r._replace(a=2 * r.a) if r.n == 4 else r for r in original)  # a_3 = 2 L2
    try:
        for c in caches:
            c.cache_clear()
        monkeypatch.setattr(symbolic, "_symbolic_rows", lambda: doubled)
        arm = Lynxmotion()
        expected = [300 + 600 + 0, 0, 100 - 150]
        np.testing.assert_allclose(arm.fk([0.0, 0.0, 0.0, 0.0, 0.0])[:3], expected, atol=1e-12)  # math path
        np.testing.assert_allclose(arm.fk(np.zeros((2, 5)))[:, :3], [expected] * 2, atol=1e-12)  # numpy path
        np.testing.assert_allclose(arm.transforms([0.0] * 5)[-1][:3, 3], expected, atol=1e-12)
        np.testing.assert_allclose(arm.transforms(np.zeros((2, 5)))[:, -1, :3, 3], [expected] * 2, atol=1e-12)
        np.testing.assert_allclose(arm.tool_frame([0.0] * 5)[:3, 3], expected, atol=1e-12)
        np.testing.assert_allclose(arm.tool_frame(np.zeros((2, 5)))[:, :3, 3], [expected] * 2, atol=1e-12)
    finally:
        monkeypatch.undo()
        for c in caches:
            c.cache_clear()
    np.testing.assert_allclose(Lynxmotion().fk([0.0] * 5)[:3], [600, 0, -50], atol=1e-12)


@pytest.mark.parametrize("dims", ARMS.values(), ids=ARMS.keys())
def test_single_pose_path_agrees_with_batch(dims, rng):
    arm = Lynxmotion(**dims)
    q = wrap(rng.uniform(-np.pi, np.pi, (300, 5)))
    poses = arm.fk(q)
    S, dup = lynx_ik._branches(arm, poses)
    for k, pose in enumerate(poses):
        rows = S[k][~np.isnan(S[k, :, 0]) & ~dup[k]]
        np.testing.assert_allclose(arm.ik_all(pose), rows, atol=1e-12)
        np.testing.assert_allclose(arm.ik_all(pose.tolist()), rows, atol=1e-12)
        for b, (s, e) in enumerate(BRANCHES):
            if np.isnan(S[k, b, 0]):
                with pytest.raises(Unreachable, match=f"{s} shoulder"):
                    arm.ik(pose, elbow=e, shoulder=s)
            else:
                np.testing.assert_allclose(arm.ik(pose, elbow=e, shoulder=s), S[k, b], atol=1e-12)


def test_the_one_frame_kernel_prints_floats_exactly():
    # sympy's own printer gives 15 digits (pi as 3.14159265358979, 3.2e-15 off); the kernel's constants round-trip
    import math

    printer = frame._ExactPrinter({"fully_qualified_modules": False, "inline": True, "allow_unknown_functions": True})
    for x in (math.pi, 0.5 * math.pi, 1e-9, 0.1):
        assert float(printer.doprint(sp.Float(x))) == x
    assert float(sp.pycode(sp.Float(math.pi))) != math.pi  # what the default would print
    import inspect

    source = inspect.getsource(frame._frame_kernel())
    assert repr(math.pi) in source and repr(0.5 * math.pi) in source
