"""Hostile fuzzing of the single-call fast paths against the batch paths and independent references.

The one-frame kernel of ``Lynxmotion.ik_frame``, the printed single-call ``fk`` / ``jacobian`` /
``geometric_jacobian``, ``Planar3RRR.fk``'s shortcut in ``_distinct`` and the fast min-snap solver
(banded Cholesky, pivoted LU fallback). Seeded numpy, no RuntimeWarning allowed.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

import kin.minsnap.fast as ms_fast
import kin.parallel.fk as pfk
from kin import Lynxmotion, Unreachable
from kin.errors import SelfMotion
from kin.lynx import BRANCHES
from kin.minsnap import min_snap
from kin.parallel import Planar3RRR
from kin.parallel.model import FK_SAME_POSE_TOL
from tests.minsnap_reference import ACCURACY, errors

pytestmark = pytest.mark.filterwarnings("error::RuntimeWarning")

ARMS = {
    "report": Lynxmotion(),
    "L3=0": Lynxmotion(L3=0.0),
    "d1=0": Lynxmotion(d1=0.0),
    "L1=L2+L3": Lynxmotion(L1=450.0, L2=300.0, L3=150.0),
    "L1<L2": Lynxmotion(L1=200.0, L2=300.0, L3=100.0),
    "long wrist": Lynxmotion(L1=300.0, L2=100.0, L3=400.0),
    "tiny": Lynxmotion(d1=1e-3, L1=1e-3, L2=2e-3, L3=1e-3),
    "huge": Lynxmotion(d1=1e6, L1=3e6, L2=2e6, L3=1e6),
    "limits": Lynxmotion(limits=((0.0, 1.0), (0.0, 1.0), (-1.0, 0.0), (0.0, 0.5), (-1.0, 1.0))),
}


def _numpy_trig_is_libm() -> bool:
    """Whether numpy's float64 sin, cos and arctan2 give libm's bits here (the single calls run math's, the
    batches numpy's). They do with numpy's x86-64 loops up to AVX2; numpy's AVX-512 loops (SVML) may differ by an
    ulp, and there the single and batch paths agree to rounding, not to the last bit."""
    x = np.random.default_rng(0).uniform(-10.0, 10.0, 20_000)
    y = np.random.default_rng(1).uniform(-10.0, 10.0, 20_000)
    return bool(
        np.array_equal(np.sin(x), [math.sin(v) for v in x])
        and np.array_equal(np.cos(x), [math.cos(v) for v in x])
        and np.array_equal(np.arctan2(y, x), [math.atan2(b, a) for a, b in zip(x, y)])
    )


#: the tests that ask the one-frame (one-pose, one-configuration) path for the batch's bits
bitwise = pytest.mark.skipif(
    not _numpy_trig_is_libm(),
    reason="numpy's float64 sin/cos/arctan2 are not libm's on this CPU (AVX-512 loops): bit equality of the "
    "single and batch paths is not promised here",
)


def _angle_gap(a: np.ndarray, b: np.ndarray) -> float:
    """Largest difference of angles modulo 2 pi (pi and -pi + 1 ulp are neighbours, not 2 pi apart)."""
    return float(np.abs(np.angle(np.exp(1j * (a - b)))).max(initial=0.0))


def _batch_rows(arm: Lynxmotion, T: np.ndarray) -> np.ndarray:
    S = arm.ik_frame(T[None])
    assert S.shape == (1, 4, 5)
    return S[0][~np.isnan(S[0, :, 0])]


def _frames(arm: Lynxmotion, rng: np.random.Generator, n: int) -> list[tuple[str, np.ndarray]]:
    """Random and degenerate frames of ``arm``: from random joints, elbows stretched or folded, straight up,
    vertical tool on the base axis, just out of reach, far away."""
    out = []
    for k in range(n):
        q = rng.uniform(-np.pi, np.pi, 5)
        kind = ("random", "stretched", "folded", "up", "axis", "out", "far", "pi")[k % 8]
        if kind in ("stretched", "out"):
            q[2] = 0.0
        elif kind == "folded":
            q[2] = np.pi
        elif kind == "up":
            q[1:3] = np.pi / 2, 0.0
        elif kind == "pi":
            q = rng.choice([0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2], 5)
        T = arm.tool_frame(q).copy()
        if kind == "axis":  # the tool axis vertical, up or down, on the base axis
            c, s = math.cos(q[4]), math.sin(q[4])
            flip = rng.choice([1.0, -1.0])
            T[:3, :3] = [[c, -s * flip, 0.0], [s, c * flip, 0.0], [0.0, 0.0, flip]]
            T[:2, 3] = 0.0
        elif kind == "out":  # the wrist centre moved 1e-6 of the arm's size beyond its reach
            w = T[:3, 3] - arm.L3 * T[:3, 2] - [0.0, 0.0, arm.d1]
            T[:3, 3] += w / np.linalg.norm(w) * 1e-6 * sum(arm.dimensions)
        elif kind == "far":
            T[:3, 3] *= 10.0 ** rng.uniform(1, 150)
        out.append((kind, T))
    return out


# ------------------------------------------------------------------------------------------ 1. ik_frame
@bitwise
@pytest.mark.parametrize("name", list(ARMS))
def test_one_frame_kernel_matches_the_batch_and_reproduces_the_frame(name):
    arm = ARMS[name]
    rng = np.random.default_rng(len(name))
    size = sum(arm.dimensions)
    counts = set()
    for kind, T in _frames(arm, rng, 400):
        one, batch = arm.ik_frame(T), _batch_rows(arm, T)
        assert one.dtype == np.float64 and one.ndim == 2 and one.shape[1] == 5
        # the kernel's code run on Python floats and on numpy columns: the same count, the same bits
        np.testing.assert_array_equal(one, batch, err_msg=f"{kind} {T.tolist()}")
        assert np.isfinite(one).all()
        assert ((one > -np.pi) & (one <= np.pi)).all()
        for q in one:  # an FK round trip of every solution: the frame itself, not only the other path's numbers
            E = arm.tool_frame(q)
            assert np.abs(E[:3, 3] - T[:3, 3]).max() <= 1e-9 * size
            assert np.abs(E[:3, :3] - T[:3, :3]).max() <= 1e-8
        if kind == "out":
            assert len(one) == 0
        counts.add(len(one))
    assert {0, 2, 4} <= counts  # out of reach, stretched / folded, generic: every case was met


@bitwise
def test_one_frame_stack_and_list_agree():
    arm = Lynxmotion()
    rng = np.random.default_rng(3)
    T = arm.tool_frame(rng.uniform(-3, 3, (6, 5)))
    S = arm.ik_frame(T)
    for k in range(6):
        rows = S[k][~np.isnan(S[k, :, 0])]
        one = arm.ik_frame(T[k])
        np.testing.assert_array_equal(one, rows)
        np.testing.assert_array_equal(arm.ik_frame(T[k].tolist()), one)  # a list takes the checked path
        np.testing.assert_array_equal(arm.ik_frame(np.asfortranarray(T[k])), one)


def _strict_error(arm, T):
    with pytest.raises(Unreachable) as one:
        arm.ik_frame(T, strict=True)
    with pytest.raises(Unreachable) as batch:
        arm.ik_frame(T[None], strict=True)
    assert str(batch.value) == str(one.value).replace("frame T:", "frame T[0]:", 1)
    return str(one.value)


def test_strict_messages_of_one_frame_and_of_the_batch_are_the_same():
    arm = Lynxmotion()
    T = arm.tool_frame([0.0, 0.0, 0.0, 0.0, 0.0]).copy()
    T[0, 3] += 1e-6
    assert "1e-06 mm beyond the reach L1 + L2 = 600 mm" in _strict_error(arm, T)
    T = arm.tool_frame([0.3, 0.8, -0.7, 0.2, 0.1]) @ np.array(
        [[1, 0, 0, 0], [0, 0.6, -0.8, 0], [0, 0.8, 0.6, 0], [0, 0, 0, 1.0]]
    )
    assert "leaves the arm's vertical plane by 52.75" in _strict_error(arm, T)
    Lx = Lynxmotion(L1=200.0, L2=300.0, L3=100.0)  # a wrist centre too close to the shoulder
    T = Lx.tool_frame([0.2, 0.5, 0.0, 0.0, 0.0]).copy()
    T[:3, 3] = [0.0, 0.0, Lx.d1] + Lx.L3 * T[:3, 2] + [10.0, 0.0, 0.0]
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])
    T[:3, 3] = [10.0, 0.0, Lx.d1 - Lx.L3]
    assert "closer than |L1 - L2| = 100 mm" in _strict_error(Lx, T)


def _bad_frames():
    T = Lynxmotion().tool_frame([0.1, 0.2, 0.3, 0.4, 0.5])
    out = {}
    for name, (i, j), v in (
        ("nan", (0, 3), np.nan),
        ("inf", (1, 1), np.inf),
        ("-inf", (2, 3), -np.inf),
        ("huge rotation", (0, 0), 1e308),
        ("off the last row", (3, 0), 1e-3),
        ("last entry", (3, 3), 1.0 + 1e-6),
    ):
        B = T.copy()
        B[i, j] = v
        out[name] = B
    B = T.copy()
    B[:3, :3] *= 1 + 1e-8
    out["scaled"] = B
    B = T.copy()
    B[:3, 0] *= -1
    out["reflection"] = B
    B = T.copy()
    B[:3, :3] = B[:3, :3] @ np.array([[1.0, 1e-6, 0], [0, 1.0, 0], [0, 0, 1.0]])
    out["sheared"] = B
    return out


@pytest.mark.parametrize("name", list(_bad_frames()))
def test_bad_frames_get_the_batch_message(name):
    arm = Lynxmotion()
    T = _bad_frames()[name]
    with pytest.raises(ValueError) as one:
        arm.ik_frame(T)
    with pytest.raises(ValueError) as batch:
        arm.ik_frame(T[None])
    assert not isinstance(one.value, Unreachable)
    a, b = str(one.value), str(batch.value)
    assert re.sub(r"\(0, (\d, \d)\)", r"(\1)", b.replace("T[0]", "T")) == a
    assert re.search(r"\d", a), a  # names the value
    if "rigid" in a:
        assert "RIGID_TOL = 1e-09" in a  # and the limit


def test_huge_and_tiny_positions_are_no_solution_not_nan():
    arm = Lynxmotion()
    R = arm.tool_frame([0.0, 0.3, 0.2, 0.1, 0.5])
    for p in ([1e308, 0.0, 0.0], [1e154, 1e154, 1e154], [-1e300, 1e300, -1e300], [1e-310, 0.0, 5e-324]):
        T = R.copy()
        T[:3, 3] = p
        one, batch = arm.ik_frame(T), _batch_rows(arm, T)
        assert one.shape == batch.shape and np.isfinite(one).all()


# Frames where a threshold is met to the last bit. The kernel is printed once and run on Python floats (one frame)
# and on numpy columns (a stack); before that the stack ran the Python lines, whose sums sympy orders otherwise,
# and math.hypot and np.hypot differ by one ulp for 0.5% of arguments: these two frames took different branches.
_ON_AXIS = [  # hypot(px, py) = tol = 8.5e-10 (math.hypot 8.500000000000001e-10): was 0 solutions one, 4 batch
    [0.8008395892334133, -0.5846729271378783, 0.12966696028087912, -8.387054548863241e-10],
    [-0.4066036196540939, -0.6897899784889404, -0.5990519861083977, -1.381056115584164e-10],
    [0.4396924479686304, 0.4270214910847605, -0.7901412515184237, -21.312449392942995],
    [0.0, 0.0, 0.0, 1.0],
]
_AT_REACH = [  # the wrist centre at D = L1 + L2 + tol: was 2 solutions one, 0 batch
    [-0.5425708521077565, -0.7943691759338529, 0.27311990547968934, 259.17741419808095],
    [-0.6303688377846223, 0.599939374789316, 0.4926539098875287, 467.5044326592277],
    [-0.5552044657539487, 0.09513337428881667, -0.8262551919977849, 372.8723682584539],
    [0.0, 0.0, 0.0, 1.0],
]


@bitwise
@pytest.mark.parametrize("frame", [_ON_AXIS, _AT_REACH], ids=["on-axis", "at-reach"])
def test_threshold_frames_get_the_same_solutions(frame):
    arm = Lynxmotion()
    T = np.array(frame)
    np.testing.assert_array_equal(arm.ik_frame(T), _batch_rows(arm, T))  # the same count, the same bits


def _threshold_frames(arm: Lynxmotion, rng: np.random.Generator, n: int) -> np.ndarray:
    """Frames whose wrist centre is within a few ulps of the reach limit L1 + L2 + tol, of the inner limit
    |L1 - L2| - tol, or whose origin is within a few ulps of the base-axis tolerance tol from the base axis."""
    g = arm._g
    out = []
    for k in range(n):
        q = rng.uniform(-np.pi, np.pi, 5)
        T = arm.tool_frame(q).copy()
        kind, j = k % 3, int(rng.integers(-4, 5))
        if kind < 2:  # the wrist centre moved along its direction from the shoulder to the limit, give or take ulps
            shoulder = np.array([0.0, 0.0, g.d1])
            w = T[:3, 3] - g.L3 * T[:3, 2] - shoulder
            limit = g.outer + g.tol if kind == 0 else max(g.inner - g.tol, 0.0)
            T[:3, 3] = shoulder + g.L3 * T[:3, 2] + w / np.linalg.norm(w) * (limit + j * math.ulp(limit))
        else:  # the origin at tol from the base axis, in a random direction
            a = rng.uniform(-np.pi, np.pi)
            T[:2, 3] = np.array([math.cos(a), math.sin(a)]) * (g.tol + j * math.ulp(g.tol))
        out.append(T)
    return np.array(out)


@bitwise
@pytest.mark.parametrize("name", ["report", "L1<L2", "huge"])
def test_frames_at_the_thresholds_get_the_batch_bits(name):
    """Hundreds of frames on the reach, inner-reach and base-axis thresholds to the last bit: one frame and the
    stack take the same branches and return the same bits (each path's own rounding would split about 1 in 100)."""
    arm = ARMS[name]
    F = _threshold_frames(arm, np.random.default_rng(len(name)), 900)
    S, poses = arm.ik_frame(F), arm.pose_of_frame(F)
    counts = set()
    for T, rows, pose in zip(F, S, poses):
        one = arm.ik_frame(T)
        np.testing.assert_array_equal(one, rows[~np.isnan(rows[:, 0])], err_msg=str(T.tolist()))
        try:  # its plane: the same base-axis decision (one frame out of the plane is refused, a stack's is NaN)
            np.testing.assert_array_equal(arm.pose_of_frame(T), pose)
        except Unreachable:
            assert np.isnan(pose).all()
        counts.add(len(one))
    assert len(counts) >= 2  # the thresholds were met from both sides


@bitwise
def test_poses_at_the_thresholds_get_the_batch_bits():
    """ik of one pose (Python floats) and of a batch (numpy) at the reach and base-axis thresholds: the same bits."""
    rng = np.random.default_rng(5)
    for arm in (ARMS["report"], ARMS["L1<L2"], ARMS["huge"]):
        g, P = arm._g, []
        for k in range(600):
            x, y, z, psi, mu = arm.fk(rng.uniform(-np.pi, np.pi, 5))
            j = int(rng.integers(-4, 5))
            if k % 2:  # the end of the chain at tol from the base axis
                a = rng.uniform(-np.pi, np.pi)
                x, y = np.array([math.cos(a), math.sin(a)]) * (g.tol + j * math.ulp(g.tol))
            else:  # the wrist centre at L1 + L2 + tol, give or take ulps
                rho, a = math.hypot(x, y), math.atan2(y, x)
                u, v = rho - g.L3 * math.sin(psi), z - g.d1 + g.L3 * math.cos(psi)
                s = (g.outer + g.tol + j * math.ulp(g.outer)) / math.hypot(u, v)
                rho = u * s + g.L3 * math.sin(psi)
                x, y, z = rho * math.cos(a), rho * math.sin(a), v * s + g.d1 - g.L3 * math.cos(psi)
            P.append([x, y, z, psi, mu])
        P = np.array(P)
        for shoulder, elbow in BRANCHES:
            batch = arm.ik(P, elbow=elbow, shoulder=shoulder)
            for p, b in zip(P.tolist(), batch):
                try:
                    one = arm.ik(p, elbow=elbow, shoulder=shoulder)
                except Unreachable:
                    one = np.full(5, np.nan)
                np.testing.assert_array_equal(one, b, err_msg=str(p))
        assert np.isnan(batch[:, 0]).any() and not np.isnan(batch[:, 0]).all()


@bitwise
def test_nearly_folded_elbow_gives_the_batch_values():
    """L1 = L2, the elbow folded to 1e-11 rad: the wrist centre is 4e-9 mm from the shoulder and theta2 is known to
    about eps L / r = 3e-5 rad only (see ik_frame's Notes), yet one frame and the stack agree to the bit; every
    solution reproduces the frame."""
    arm = Lynxmotion()
    q = [-1.8529268437301454, -0.15723874989468767, 3.1415926535864296, -1.7274695951895418, -1.9123090960012326]
    T = arm.tool_frame(q)
    one = arm.ik_frame(T)
    np.testing.assert_array_equal(one, _batch_rows(arm, T))
    assert len(one) == 4
    for s in one:
        E = arm.tool_frame(s)
        assert np.abs(E[:3, 3] - T[:3, 3]).max() <= 4 * arm._g.tol and np.abs(E[:3, :3] - T[:3, :3]).max() <= 1e-12


# ------------------------------------------------------------------------------------------ 2. fk, Jacobians
_SINGLE = ("fk", "jacobian", "geometric_jacobian", "tool_frame", "transforms")


@bitwise
@pytest.mark.parametrize("name", ["report", "L3=0", "d1=0", "tiny", "huge"])
def test_single_calls_equal_the_batch_bit_for_bit(name):
    arm = ARMS[name]
    rng = np.random.default_rng(7)
    Q = np.concatenate([rng.uniform(-10, 10, (150, 5)), rng.choice([0.0, np.pi, -np.pi, np.pi / 2], (50, 5))])
    Q[::7] *= 100.0
    for fn in _SINGLE:
        f = getattr(arm, fn)
        B = f(Q)
        for q, b in zip(Q, B):
            for form in (q, q.tolist(), tuple(q), list(map(np.float64, q))):
                a = f(form)
                assert a.dtype == np.float64 and a.shape == b.shape
                np.testing.assert_array_equal(a, b)


def _numerical_jacobians(arm, q, h=1e-6):
    E = np.eye(5) * h
    J = np.stack([(arm.fk(q + e) - arm.fk(q - e)) / (2 * h) for e in E], axis=1)
    R = arm.tool_frame(q)[:3, :3]
    cols = []
    for e in E:
        A, B = arm.tool_frame(q + e), arm.tool_frame(q - e)
        W = (A[:3, :3] - B[:3, :3]) / (2 * h) @ R.T  # the angular velocity's skew matrix
        cols.append([*(A[:3, 3] - B[:3, 3]) / (2 * h), W[2, 1], W[0, 2], W[1, 0]])
    return J, np.array(cols).T


@pytest.mark.parametrize("name", ["report", "L3=0", "d1=0", "L1<L2"])
def test_single_jacobians_match_finite_differences(name):
    arm = ARMS[name]
    size = sum(arm.dimensions)
    rng = np.random.default_rng(11)
    for q in np.concatenate(
        [rng.uniform(-np.pi, np.pi, (40, 5)), [[0.0, 0.0, 0.0, 0.0, 0.0], [0, np.pi / 2, 0, 0, 0]]]
    ):
        J, G = _numerical_jacobians(arm, q)
        Ja, Ga = arm.jacobian(q), arm.geometric_jacobian(q)
        assert np.abs(Ja[:3] - J[:3]).max() <= 1e-7 * size and np.abs(Ja[3:] - J[3:]).max() <= 1e-8
        assert np.abs(Ga[:3] - G[:3]).max() <= 1e-7 * size and np.abs(Ga[3:] - G[3:]).max() <= 1e-8


_BAD_Q = {
    "short": [0.1] * 4,
    "long": [0.1] * 6,
    "nan": [0.1, math.nan, 0.0, 0.0, 0.0],
    "inf": [math.inf, 0.0, 0.0, 0.0, 0.0],
    "pitch overflow": [0.0, 1e308, 1e308, 0.0, 0.0],
    "int beyond float": [10**400, 0, 0, 0, 0],
    "negative int beyond float": [0, 0, -(10**400), 0, 0],
    "bool": [True, 0.0, 0.0, 0.0, 0.0],
    "0-d": np.array(0.5),
    "scalar": 0.5,
    "3-d": np.zeros((1, 2, 5)),
    "strings": ["1", "2", "3", "4", "5"],
    "None": None,
    "complex": [1j, 0, 0, 0, 0],
    "empty": [],
}


@pytest.mark.parametrize("fn", _SINGLE)
@pytest.mark.parametrize("bad", list(_BAD_Q))
def test_bad_single_inputs_get_the_batch_message(fn, bad):
    arm = Lynxmotion()
    f = getattr(arm, fn)
    q = _BAD_Q[bad]
    with pytest.raises(ValueError) as one:
        f(q)
    msg = str(one.value)
    assert msg.startswith("q must"), msg
    if isinstance(q, list) and len(q) and bad not in ("strings", "complex"):  # the same row in a batch
        with pytest.raises(ValueError) as batch:
            f([q])
        assert str(batch.value).split(", got")[0] == msg.split(", got")[0]  # the same words, another index


@pytest.mark.parametrize("q", [[1e308, 0.0, 0.0, 0.0, -1e308], [1e300] * 5, [2**60, 0, 0, 0, 0]])
def test_huge_finite_angles_give_finite_results(q):
    arm = Lynxmotion()
    for fn in _SINGLE:
        a = getattr(arm, fn)(q)
        assert np.isfinite(a).all()
        np.testing.assert_array_equal(a, getattr(arm, fn)([q])[0])


# ------------------------------------------------------------------------------------------ 3. Planar3RRR.fk
def _pairwise_distinct(X):
    """The pairwise comparison of every two poses, which the shortcut of ``_distinct`` skips."""
    if len(X) < 2:
        return X
    position = np.hypot(X[:, None, 0] - X[None, :, 0], X[:, None, 1] - X[None, :, 1])
    chord = 2 * np.abs(np.sin(0.5 * (X[:, None, 2] - X[None, :, 2])))
    same = (position <= FK_SAME_POSE_TOL) & (chord <= FK_SAME_POSE_TOL)
    return X[~np.any(np.tril(same, k=-1), axis=1)]


def _both(robot, theta, monkeypatch):
    fast = robot.fk(theta)
    with monkeypatch.context() as m:
        m.setattr(pfk, "_distinct", _pairwise_distinct)
        reference = robot.fk(theta)
    return fast, reference


ROBOTS = {
    "table5": Planar3RRR(),
    "r=100": Planar3RRR(r=100.0),
    "other": Planar3RRR(SA=100.0, L=200.0, R=250.0, r=80.0),
    "tiny": Planar3RRR(SA=1e-3, L=1.3e-3, R=2.9e-3, r=1.3e-3),
}


def _check_poses(robot, theta, P):
    assert ((P[:, 2] > -np.pi) & (P[:, 2] <= np.pi)).all() and (np.diff(P[:, 2]) >= 0).all()
    if len(P):
        legs = robot.leg_lengths(P[:, 0], P[:, 1], P[:, 2], np.broadcast_to(theta, (len(P), 3)))
        assert np.abs(legs - robot.L).max() <= 1e-9 * robot._scale


@pytest.mark.parametrize("name", list(ROBOTS))
def test_parallel_fk_equals_the_pairwise_path_and_round_trips(name, monkeypatch):
    robot = ROBOTS[name]
    rng = np.random.default_rng(len(name))
    counts = set()
    for k in range(150):
        truth = None
        if k % 2:
            theta = rng.uniform(-np.pi, np.pi, 3)
        else:
            x, y = rng.uniform(-0.5, 0.5, 2) * robot.R
            a = rng.choice([rng.uniform(-np.pi, np.pi), np.pi, np.pi - 1e-12, -np.pi + 1e-12, 0.0])
            if not robot.reachable(x, y, a):
                continue
            modes = robot.ik_all(x, y, a)
            modes = modes[~np.isnan(modes[:, 0])]
            theta, truth = modes[rng.integers(len(modes))], (x, y, a)
        try:
            P, R = _both(robot, theta, monkeypatch)
        except SelfMotion:
            continue
        np.testing.assert_array_equal(P, R)
        _check_poses(robot, theta, P)
        counts.add(len(P))
        if truth is not None:  # the IK round trip: the pose the angles came from is among the assembly modes
            gap = np.hypot(P[:, 0] - truth[0], P[:, 1] - truth[1]) / robot._scale
            assert (gap + np.abs(np.angle(np.exp(1j * (P[:, 2] - truth[2]))))).min() <= 1e-7
    assert {0, 2} <= counts


def test_parallel_fk_near_merging_assembly_modes(monkeypatch):
    """Bisect between angles with different numbers of assembly modes: two modes merge, their orientations
    come closer than FK_SAME_POSE_TOL and the pairwise comparison must run."""
    robot = Planar3RRR()
    rng = np.random.default_rng(2)
    closest, done = np.inf, 0
    while done < 12:
        a, b = rng.uniform(-np.pi, np.pi, (2, 3))
        na = len(robot.fk(a))
        if na == len(robot.fk(b)):
            continue
        done += 1
        for _ in range(55):
            m = 0.5 * (a + b)
            P, R = _both(robot, m, monkeypatch)
            np.testing.assert_array_equal(P, R)
            _check_poses(robot, m, P)
            if len(P) > 1:
                closest = min(closest, float(np.diff(P[:, 2]).min()))
            a, b = (m, b) if len(P) == na else (a, m)
    assert closest < 2 * FK_SAME_POSE_TOL  # the shortcut was declined at least once


def _poses_at_full_stretch(robot, rng, n):
    """Poses with one leg (in turn) within a few ulps of full stretch S_A + L + tol and the others reaching."""
    from kin.parallel.model import _MATH, _leg_vector

    g, out = robot._geometry, []
    while len(out) < n:
        i = len(out) % 3
        x, y = rng.uniform(-0.6, 0.6, 2) * robot.R
        a = rng.uniform(-np.pi, np.pi)
        dx, dy = _leg_vector(_MATH, g, i, x, y, a)
        length = math.hypot(dx, dy)
        target = g.reach + g.tol + int(rng.integers(-2, 3)) * math.ulp(g.reach)
        x, y = x + (target - length) * dx / length, y + (target - length) * dy / length
        others = [math.hypot(*_leg_vector(_MATH, g, k, x, y, a)) for k in range(3) if k != i]
        if all(g.fold + g.tol < v < g.reach - g.tol for v in others):
            out.append((float(x), float(y), float(a)))
    return out


def test_parallel_ik_and_reachable_agree_at_full_stretch():
    """reachable(), ik of one pose and ik of a batch decide a leg's reach on the same bits: at full stretch, to the
    last bit, the three agree (reachable() tested squared lengths, ik the hypot: they split about 1 pose in 50)."""
    robot = Planar3RRR()
    P = _poses_at_full_stretch(robot, np.random.default_rng(9), 600)
    X, Y, A = (np.array(v) for v in zip(*P))
    batch, can = robot.ik(X, Y, A, "+-+"), robot.reachable(X, Y, A)
    for (x, y, a), b, c in zip(P, batch, can):
        try:
            one = robot.ik(x, y, a, "+-+")
        except Unreachable:
            one = np.full(3, np.nan)
        np.testing.assert_array_equal(one, b, err_msg=str((x, y, a)))
        assert bool(c) == (not np.isnan(b[0])), (x, y, a)
    assert can.any() and not can.all()  # both sides of the threshold were met


@pytest.mark.parametrize("name", list(ROBOTS))
def test_reachable_squares_are_the_ik_lengths(name):
    """The squared-length interval of reachable() ends exactly where ik's sqrt(s) crosses its limits."""
    from kin.parallel.ik import _squared_limits
    from kin.parallel.model import _reaches

    g = ROBOTS[name]._geometry
    lo2, hi2 = _squared_limits(g)
    for s, inside in ((hi2, True), (math.nextafter(hi2, math.inf), False)) + (
        ((lo2, True), (math.nextafter(lo2, -math.inf), False)) if lo2 > 0 else ()
    ):
        assert bool(_reaches(g, math.sqrt(s))) == inside, (s, inside)


# ------------------------------------------------------------------------------------------ 4. min_snap fast
def _durations(rng, pattern, M, spread):
    if pattern == "random":
        T = np.exp(rng.uniform(0.0, np.log(spread), M))
    elif pattern == "one short":
        T = np.ones(M)
        T[rng.integers(M)] = 1.0 / spread
    elif pattern == "one long":
        T = np.ones(M)
        T[rng.integers(M)] = spread
    elif pattern == "near duplicates":
        T = 1.0 + rng.integers(-3, 4, M) * 2.0**-52
    else:  # two values, each with a relative jitter of 1e-12
        T = np.where(rng.random(M) < 0.5, 1.0, spread) * (1.0 + 1e-12 * rng.standard_normal(M))
    return T * rng.uniform(0.01, 100.0)


def _check_min_snap(rng, r, M, T, D=None):
    D = D or int(rng.integers(1, 3))
    W = rng.normal(0.0, 100.0, (M + 1, D))
    k0, k1 = int(rng.integers(0, r)), int(rng.integers(0, r))
    if M + 1 + k0 + k1 <= r:  # else a polynomial of degree < r fits: zero cost
        k0 = r - 1
    v0, v1 = rng.normal(0.0, 30.0, (k0, D)), rng.normal(0.0, 30.0, (k1, D))
    traj = min_snap(W, T, start=v0, end=v1, derivative=r, method="fast")
    assert np.array_equal(traj(traj.breaks), W)  # the waypoints, exactly
    p, d, j, c = errors(traj, W, T, r, v0, v1)
    assert max(p, d, j, c) <= ACCURACY, (r, M, T.tolist(), (p, d, j, c))
    return traj


PATTERNS = ("random", "one short", "one long", "near duplicates", "two values")


@pytest.mark.parametrize("pattern", PATTERNS)
def test_fast_min_snap_equals_the_exact_reference(pattern):
    rng = np.random.default_rng([len(pattern), 1])
    for k in range(6):
        r = (2, 3, 4)[k % 3]
        M = int(rng.choice([1, 2, 3, 5, 8, 13]))
        spread = 10.0 ** rng.uniform(0.0, 6.0)
        _check_min_snap(rng, r, M, _durations(rng, pattern, M, spread))


@pytest.mark.slow
@pytest.mark.parametrize("pattern", PATTERNS)
def test_fast_min_snap_equals_the_exact_reference_long(pattern):
    rng = np.random.default_rng([len(pattern), 2])
    for k in range(6):
        r = (2, 3, 4, 5)[k % 4]
        M = int(rng.choice([20, 30, 40]))  # the exact reference of 200 segments takes minutes and GBs
        spread = 10.0 ** rng.uniform(0.0, 6.0)
        _check_min_snap(rng, r, M, _durations(rng, pattern, M, spread))


@pytest.mark.parametrize("r", [4, 5])
def test_both_sides_of_the_cholesky_to_lu_switch(r, monkeypatch):
    """Bisect the spread of one short segment to where the normal equations give way to the LU; both sides
    agree with the exact reference, and forcing the LU (or forbidding it) changes nothing beyond ACCURACY."""
    rng = np.random.default_rng(r)
    W = rng.normal(0.0, 100.0, (6, 2))
    z = np.zeros((r - 1, 2))

    def solve(s):
        return min_snap(W, [1.0, 1.0, 1.0 / s, 1.0, 1.0], start=z, end=z, derivative=r, method="fast")

    lo, hi = 1.0, 1e6
    assert solve(lo).report.bandwidth == 2 * r - 3 and solve(hi).report.bandwidth == 2 * r - 2
    for _ in range(60):
        m = math.sqrt(lo * hi)
        lo, hi = (m, hi) if solve(m).report.bandwidth == 2 * r - 3 else (lo, m)
    assert hi / lo < 1 + 1e-12
    for s in (lo, hi):
        T = np.array([1.0, 1.0, 1.0 / s, 1.0, 1.0])
        traj = solve(s)
        assert max(errors(traj, W, T, r, z, z)) <= ACCURACY
        with monkeypatch.context() as m:
            m.setattr(ms_fast, "_normal_solver", lambda B, work: None)  # the LU alone
            lu = solve(s)
        assert lu.report.bandwidth == 2 * r - 2
        assert max(errors(lu, W, T, r, z, z)) <= ACCURACY
        assert np.array_equal(lu(lu.breaks), W)


def test_two_hundred_segments_hit_their_waypoints_and_match_the_lu(monkeypatch):
    rng = np.random.default_rng(200)
    for pattern in PATTERNS:
        T = _durations(rng, pattern, 200, 1e3)
        W = rng.normal(0.0, 100.0, (201, 2))
        z = np.zeros((3, 2))
        traj = min_snap(W, T, start=z, end=z, method="fast")
        with monkeypatch.context() as m:
            m.setattr(ms_fast, "_normal_solver", lambda B, work: None)
            lu = min_snap(W, T, start=z, end=z, method="fast")
        assert np.array_equal(traj(traj.breaks), W) and np.array_equal(lu(lu.breaks), W)
        assert abs(traj.cost() - lu.cost()) <= ACCURACY * lu.cost()


# Derivatives of the crackle (r = 5) with durations of 1 s and 9.6e4 s, jumbled, 30 segments: the LU path refined
# in working precision was 6.6e-9 off the exact optimum in the derivatives (cvxpy 2.0e-9) with a backward error of
# 8.5e-16 and status "optimal"; residuals in twice the precision take it to 5.8e-13 (cvxpy's polish 5.7e-13).
# fmt: off
_CRACKLE_W = [[-68.94974573528611, 133.19413685305602], [-124.9162651675905, -15.059799836040494], [34.69527857023623, -10.444706906656219], [-80.22875453678814, -86.83891967525209], [42.53944258208237, -103.0480450166701], [64.62427057150406, -152.4148363645292], [-55.49830967166842, 3.630602236974604], [-125.21519434446158, 65.20108635265922], [-1.853881330950251, -103.60736815895426], [-151.88882297503955, -156.55893713726405], [5.103394513032868, -115.68301070665343], [-136.4879600732452, -23.12259354922106], [227.75005248530337, 27.75403612334572], [76.29188335006009, 21.271834626863832], [78.29821661085862, -134.3088650464953], [-43.05119701925849, 26.13508456100389], [-1.7916816054972757, -19.199322011209137], [-66.58760797429369, -25.83831027042033], [-77.41978238913315, -242.1833014859781], [-119.45084417055867, 47.56529388744398], [155.70779556716278, 181.3580171323687], [9.675174368870822, 89.33836234441344], [90.79779107107238, -69.22591838680748], [-169.79398304606042, 3.0887319354812974], [-176.22009972405382, -31.99296129548269], [60.81170867893684, -142.00694881000024], [3.229538393163682, 124.00181153090652], [36.15124740209637, 52.23217007496789], [90.6740413816745, 173.29630721311798], [15.14230817231868, 122.95008614331246], [-6.416921633742404, -54.61688154334842]]
_CRACKLE_V0 = [[-18.17438543975013, -17.193876472996966], [-18.232218913267403, -68.862725865995]]
_CRACKLE_V1 = [[3.1649843298178992, -37.91506075786404], [-3.218073620048322, 43.499063414544835]]
_CRACKLE_T = [1.0000000000001161, 1.000000000000804, 0.9999999999994958, 1.000000000000358, 96336.00837769244, 0.9999999999987502, 96336.00837766941, 96336.00837762162, 0.999999999998096, 96336.0083777448, 96336.00837761763, 96336.00837757037, 0.9999999999996226, 1.0000000000001381, 96336.00837779776, 96336.00837763649, 96336.008377698, 1.0000000000013736, 1.0000000000005336, 1.0000000000010685, 0.9999999999995235, 96336.00837772676, 0.999999999999942, 96336.00837775599, 0.9999999999989965, 96336.00837757738, 96336.0083777747, 96336.0083776336, 96336.00837761791, 1.0000000000000775]
# fmt: on


@pytest.mark.slow  # 11 s: the exact reference of 30 crackle segments (once, for both methods), Clarabel 2 s
def test_crackle_with_jumbled_long_and_short_segments_meets_the_accuracy(monkeypatch):
    import tests.minsnap_reference as reference

    W, T = np.array(_CRACKLE_W), np.array(_CRACKLE_T)
    v0, v1 = np.array(_CRACKLE_V0), np.array(_CRACKLE_V1)
    solution = reference.exact(W, T, 5, v0, v1)
    monkeypatch.setattr(reference, "exact", lambda *args: solution)  # errors() compares both against it
    for method in ("fast", "cvxpy"):
        traj = min_snap(W, T, start=v0, end=v1, derivative=5, method=method)
        assert np.array_equal(traj(traj.breaks), W) and traj.report.status == "optimal"
        if method == "fast":
            assert traj.report.bandwidth == 8  # the pivoted LU
        else:
            assert traj.report.polished  # the KKT solve refined in twice the precision
        p, d, j, c = errors(traj, W, T, 5, v0, v1)
        assert max(p, d, j, c) <= ACCURACY, (method, p, d, j, c)
