"""Inverse kinematics of end frames (4 x 4 transforms): every way to reach a frame, and its pose vector."""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cache, lru_cache, reduce
from types import FunctionType
from typing import TYPE_CHECKING, Any, cast

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike
from sympy.printing.pycode import PythonCodePrinter

from .._check import finite_array, flag
from ..angles import wrap_unchecked
from ..errors import Unreachable
from .checks import _fmt, _rigid_one, _wrap_one
from .ik import _elbow_sign, _plane_ik, _reach_words
from .model import (
    _MATH,
    _NUMPY,
    BRANCHES,
    DIMENSIONS,
    PLANE_TOL,
    RESIDUAL_FACTOR,
    RIGID_TOL,
    THETA,
    Float,
    _Geometry,
    _Ops,
    _pick,
)
from .symbolic import _TARGET, _residual_of, _symbolic_frames

if TYPE_CHECKING:
    from .arm import Lynxmotion

_PLANE_SINE = math.sin(PLANE_TOL)


def _frame_plane(
    ops: _Ops, tol: float, px: Any, py: Any, zx: Any, zy: Any, zz: Any, r00: Any, r01: Any, r10: Any, r11: Any
) -> tuple[Any, Any, Any, Any, Any]:
    """The arm's plane for end frames (origin ``p``, tool axis ``z``, rotation entries ``r``), arrays or floats.

    Returns, for the front shoulder, theta1, psi, mu and the end of the chain along the plane, and
    the sine of the angle by which the tool axis leaves the plane.
    """
    on_axis = ops.hypot(px, py) <= tol
    # off the base axis the frame's origin fixes the plane; on it the tool axis does (and a vertical one: theta1 = 0)
    phi = ops.where(on_axis, ops.where(ops.hypot(zx, zy) > PLANE_TOL, ops.atan2(zy, zx), 0.0), ops.atan2(py, px))
    c, s = ops.cos(phi), ops.sin(phi)
    # Rz(-theta1) R = R05(0, psi, mu): its column 2 is (sin psi, 0, -cos psi), its row 1 is (-sin mu, -cos mu, 0)
    psi = ops.atan2(c * zx + s * zy, -zz)
    mu = ops.atan2(s * r00 - c * r10, s * r01 - c * r11)
    return phi, psi, mu, c * px + s * py, ops.abs(c * zy - s * zx)


def _frame_branch(
    ops: _Ops, g: _Geometry, phi: Any, psi: Any, mu: Any, u_end: Any, z: Any, shoulder: str, elbow: str
) -> tuple[Any, tuple[Any, Any, Any, Any, Any]]:
    """One branch for end frames: whether it reaches (and is not a repeat of "up"), and the joint angles.

    Run on sympy symbols (``_SYMBOLIC``) to print the kernel that one frame and a stack both run.
    """
    front = shoulder == "front"
    # the back shoulder turns the plane round: the same frame has the pose [x, y, z, -psi, mu + pi]
    p_b, m_b, u_b = (psi, mu, u_end) if front else (-psi, mu + math.pi, -u_end)
    ok, t2, t3, t4, single = _plane_ik(ops, g, u_b, z, p_b, _elbow_sign(shoulder, elbow))
    if elbow == "down":
        ok = ok & ~single  # sympy's And and Not, printed as & and ^ True
    return ok, (phi + (0.0 if front else math.pi), t2, t3, t4, m_b)


def _frames_in(T: ArrayLike) -> Float:
    """``T`` as an array (4, 4) or (N, 4, 4) of checked rigid transforms (RIGID_TOL)."""
    if _one_frame(T) is not None:
        return T  # type: ignore[return-value]  # a float64 array, as _one_frame checked
    F = finite_array(T, "T", ndim=(2, 3))
    if F.shape[-2:] != (4, 4):
        raise ValueError(f"T must be a 4 x 4 homogeneous transform or a stack of them (N, 4, 4), got shape {F.shape}")
    F3 = F[None] if F.ndim == 2 else F
    if len(F3) == 0:
        return F
    R = F3[:, :3, :3]

    def where(k: int) -> str:
        return "T" if F.ndim == 2 else f"T[{k}]"

    with np.errstate(over="ignore", invalid="ignore"):  # huge entries: inf or NaN, refused below
        orth = np.abs(R @ np.swapaxes(R, 1, 2) - np.eye(3)).max(axis=(1, 2))
        det = np.linalg.det(R)
    row = np.abs(F3[:, 3] - [0.0, 0.0, 0.0, 1.0]).max(axis=1)
    for bad, say in (
        (
            ~(orth <= RIGID_TOL),  # NaN is not orthonormal either
            lambda k: f"its rotation is not orthonormal: R R^T differs from the identity by {orth[k]:.3g}",
        ),
        (det < 0, lambda k: f"its rotation is a reflection (det R = {det[k]:.6g})"),
        (~(np.abs(det - 1.0) <= RIGID_TOL), lambda k: f"det R = {det[k]:.12g}, not 1"),
        (row > RIGID_TOL, lambda k: f"its last row is {_fmt(F3[k, 3])}, not [0, 0, 0, 1]"),
    ):
        if bad.any():
            k = int(np.argmax(bad))
            raise ValueError(
                f"{where(k)} is not a rigid transform: {say(k)} (tolerance kin.lynx.RIGID_TOL = {RIGID_TOL:g})"
            )
    return F


def _one_frame(T: ArrayLike) -> list[list[float]] | None:
    """The rows of one float64 frame (4, 4) that is rigid, checked on Python floats; None for anything else."""
    if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64:
        rows: list[list[float]] = T.tolist()
        if _rigid_one(rows):
            return rows
    return None  # a frame that fails gets the full check and its message


def _frame_solutions(arm: Lynxmotion, F: Float) -> tuple[Float, Float, Float]:
    """Solutions of checked frames, their out-of-plane angle and wrist-centre distance.

    Solutions (N, 4, 5) in :data:`BRANCHES` order (NaN where a branch does not reach the frame or
    repeats the one before it), the out-of-plane angle (N,) (rad) and the wrist-centre distance (N,).
    The one-frame kernel's code on columns: the decisions of :func:`_frame_solutions_one`, on the same bits.
    """
    g = arm._g
    with np.errstate(over="ignore", invalid="ignore"):  # a frame far out of reach overflows: NaN, refused below
        out, *branches = _frame_kernel_numpy()([F[:, i, j] for i in range(3) for j in range(4)], g)
    in_plane = out <= _PLANE_SINE
    position = _position_tol(arm)
    S = np.empty((len(F), 4, 5))
    for b in range(4):  # the four branches, 8 outputs each: reaches, theta1..theta5 (wrapped), position, rotation
        reaches, *q, miss, turn = branches[8 * b : 8 * b + 8]
        keep = in_plane & reaches & (miss <= position) & (turn <= _ROTATION_TOL)
        S[:, b] = np.where(keep[:, None], np.stack(q, axis=-1), np.nan)
    wrist = F[:, :3, 3] - g.L3 * F[:, :3, 2] - [0.0, 0.0, g.d1]
    return S, np.arcsin(np.minimum(out, 1.0)), np.hypot(np.hypot(wrist[:, 0], wrist[:, 1]), wrist[:, 2])


def _frame_solutions_one(arm: Lynxmotion, rows: list[list[float]]) -> tuple[Float, float, float]:
    """:meth:`_frame_solutions` for one checked frame (its rows as lists), on Python floats: solutions (k, 5).

    One call of the printed kernel gives the plane, all four branches and their residuals.
    """
    g = arm._g
    (_, _, r02, px), (_, _, r12, py), (_, _, r22, pz), _ = rows
    out, *branches = _frame_kernel()(rows[0] + rows[1] + rows[2], g)
    found: list[list[float]] = []
    if out <= _PLANE_SINE:
        position = _position_tol(arm)
        for k in range(0, 32, 8):  # per branch: reaches, theta1..theta5 (wrapped), position and rotation errors
            if branches[k] and branches[k + 6] <= position and branches[k + 7] <= _ROTATION_TOL:
                found.append(branches[k + 1 : k + 6])
    S = np.array(found).reshape(len(found), 5)
    wrist = math.dist((px - g.L3 * r02, py - g.L3 * r12, pz - g.L3 * r22), (0.0, 0.0, g.d1))
    return S, math.asin(min(out, 1.0)), wrist


def _real(name: str) -> Any:
    return sp.Function(name, real=True)


#: The IK steps on sympy expressions: the same _frame_plane, _frame_branch and _plane_ik lines build the kernel of
#: frames. Each operation stays an unevaluated function, printed by name as the float operation it stands for.
_SYMBOLIC = _Ops(
    _real("norm"),
    sp.sin,
    sp.cos,
    sp.sqrt,
    _real("arctan2"),
    _real("where"),
    _real("maximum"),
    _real("minimum"),
    _real("absolute"),
)
#: What the printed names stand for on one frame (Python floats) and on a batch (numpy columns): the one code,
#: run on either, takes every step in the same order with correctly rounded or identical operations (the two
#: ``_Ops``' ``hypot`` are ``sqrt(x x + y y)``; sin, cos, atan2 and sqrt are libm's in both, as numpy's x86-64
#: loops up to AVX2 are; its AVX-512 loops may differ by an ulp), so one frame and a stack decide every threshold
#: (reach, base axis, plane, residuals) on the same bits and return the same angles.
_PRINTED = {
    "norm": _MATH.hypot,
    "arctan2": math.atan2,
    "where": _pick,
    "maximum": max,
    "minimum": min,
    "absolute": abs,
    "wrapped": _wrap_one,
    "math": math,
}
_PRINTED_NUMPY = {
    "norm": _NUMPY.hypot,
    "arctan2": np.arctan2,
    "where": np.where,
    "minimum": np.minimum,
    "maximum": lambda *a: reduce(np.maximum, a),  # the residuals' largest of 3 and of 9 entries
    "absolute": np.abs,
    "wrapped": wrap_unchecked,
    "sin": np.sin,
    "cos": np.cos,
    "sqrt": np.sqrt,
}


class _ExactPrinter(PythonCodePrinter):
    """Python code with every float printed exactly (``repr``: pi is 3.141592653589793, not 3.14159265358979).

    The logic is printed as ``&``, ``|`` and ``^ True``, which mean the same on Python bools and numpy's bool arrays.
    """

    def _print_Float(self, expr: sp.Float) -> str:
        return repr(float(expr))

    def _print_And(self, expr: Any) -> str:
        return "(" + " & ".join(self._print(a) for a in expr.args) + ")"

    def _print_Or(self, expr: Any) -> str:
        return "(" + " | ".join(self._print(a) for a in expr.args) + ")"

    def _print_Not(self, expr: Any) -> str:
        return f"({self._print(expr.args[0])} ^ True)"


@cache
def _frame_kernel() -> Callable[..., list[Any]]:
    """One frame's plane, four branches and residual checks as one printed function ``f(target, g)``.

    ``target`` are the first three rows of the frame (12 floats), ``g`` the arm's :class:`_Geometry`. It
    returns the out-of-plane sine, then per branch (BRANCHES order): whether it reaches (and is not a
    repeat), theta1..theta5 wrapped, and the largest position and rotation-entry errors of T05 at them
    against the frame. Built by running the IK steps on symbols (the lines the batch runs on arrays) and
    the symbolic T05 (the chain of fk); common subexpressions are shared in two stages (the angles, then
    the residuals in terms of them), which keeps the printing under a second.
    """
    G: Any = _Geometry(*cast(Any, (*DIMENSIONS, *sp.symbols("outer inner tol", positive=True))))
    r00, r01, r02, px, r10, r11, r12, py, _, _, r22, pz = _TARGET
    phi, psi, mu, u_end, out = _frame_plane(_SYMBOLIC, G.tol, px, py, r02, r12, r22, r00, r01, r10, r11)
    T: Any = _symbolic_frames()[-1]
    reach, angles, errors, joints = [], [], [], []
    for b, (shoulder, elbow) in enumerate(BRANCHES):
        ok, q = _frame_branch(_SYMBOLIC, G, phi, psi, mu, u_end, pz, shoulder, elbow)
        Q = sp.symbols(f"q{b}_1:6", real=True)
        reach.append(ok)
        angles += [_real("wrapped")(v) for v in q]
        joints.append(Q)
        errors += _residual_of(T.xreplace(dict(zip(THETA, Q))), _real("maximum"), _real("absolute"))

    def staged(_: Any) -> tuple[list[tuple[Any, Any]], list[Any]]:
        shared, (o, *rest) = sp.cse([out, *reach, *angles])
        defs = [(s, e) for Q, k in zip(joints, range(4)) for s, e in zip(Q, rest[4 + 5 * k : 9 + 5 * k])]
        # both elbows of a shoulder have the same theta1 and theta5: their residuals share those sines and cosines
        first: dict[Any, Any] = {}
        for s, e in defs:
            first.setdefault(e, s)
        same = {s: first[e] for s, e in defs if first[e] is not s}
        shared2, err = cast(Any, sp.cse([e.xreplace(same) for e in errors], symbols=sp.numbered_symbols("y")))
        result = [o]
        for k, Q in enumerate(joints):
            result += [rest[k], *Q, err[2 * k], err[2 * k + 1]]
        return [*shared, *defs, *shared2], result

    outputs = [out, *[x for k, Q in enumerate(joints) for x in (reach[k], *Q, *errors[2 * k : 2 * k + 2])]]
    printer = _ExactPrinter({"fully_qualified_modules": False, "inline": True, "allow_unknown_functions": True})
    lambdify: Any = sp.lambdify  # cse may be a function (its stubs say bool)
    return lambdify((_TARGET, G), outputs, modules=[_PRINTED, "math"], cse=staged, printer=printer)


def _frame_kernel_numpy() -> Callable[..., list[Any]]:
    """:func:`_frame_kernel`'s code on numpy columns: ``f(target, g)`` with ``target`` 12 arrays (N,)."""
    return _on_columns(_frame_kernel())


@lru_cache(maxsize=2)  # keyed by the kernel: a kernel printed again gets its own twin
def _on_columns(kernel: Callable[..., list[Any]]) -> Callable[..., list[Any]]:
    return cast(Any, FunctionType(kernel.__code__, {**kernel.__globals__, **_PRINTED_NUMPY}, "_frame_kernel_numpy"))


#: A solution reproduces its frame to these (RESIDUAL_FACTOR): rotation entries, and position (times the arm's size).
_ROTATION_TOL = RESIDUAL_FACTOR * (PLANE_TOL + RIGID_TOL)


def _position_tol(arm: Lynxmotion) -> float:
    return RESIDUAL_FACTOR * arm._g.tol


def ik_frame(arm: Lynxmotion, T: ArrayLike, *, strict: bool = False) -> Float:
    """Every joint solution that puts frame {5} at the homogeneous transform ``T``.

    A 5-DOF arm keeps its tool axis (z of frame {5}) in the vertical plane through the base
    axis and the end of the chain; within it a generic frame is reached four ways (shoulder
    front/back x elbow up/down). With the back shoulder the same frame has the pose vector
    ``[x, y, z, -psi, mu + pi]``, which is why :meth:`ik_all` of one pose vector finds only
    two of them.

    Parameters
    ----------
    T : array_like, shape (4, 4) or (N, 4, 4)
        Pose of frame {5} in frame {0} (mm). It must be a rigid transform: orthonormal
        rotation, det +1, last row ``[0, 0, 0, 1]``, each to :data:`RIGID_TOL`.
    strict : bool
        Raise :class:`kin.Unreachable` instead of returning no solution.

    Returns
    -------
    q : ndarray, shape (k, 5) with 0 <= k <= 4, or (N, 4, 5)
        For one frame: the distinct solutions in :data:`BRANCHES` order, wrapped to
        (-pi, pi]; shape (0, 5) if the orientation or the position is out of reach. For a
        stack: every branch of every frame, NaN rows where a branch does not reach or repeats
        the one before it (a stretched or folded elbow). Each solution reproduces ``T`` to
        4 x :data:`REACH_RTOL` of the arm's size in position (3.4e-9 mm for the report's arm;
        about 1e-13 mm in practice) and to the tool axis' out-of-plane angle (at most
        :data:`PLANE_TOL`) in rotation: both are checked before returning. Degenerate
        frames, as in :meth:`ik_all`: on the base axis with a vertical tool axis theta1 is
        free (theta1 = 0 front, pi back).

    Raises
    ------
    ValueError
        If ``T`` is not a rigid transform (the message says how far off it is).
    kin.Unreachable
        With ``strict``, for a frame no solution reaches: by how many degrees its tool axis
        leaves the arm's plane, or by how many mm its wrist centre is out of reach.

    Notes
    -----
    One frame and a stack run the same printed code (Python floats, numpy columns) and
    return the same bits, thresholds included. Near the shoulder theta2 is ill-conditioned:
    the wrist centre is computed to about ``eps L`` mm (``L`` the arm's size, eps = 2.2e-16),
    so at a distance ``r`` from the shoulder (``L1 = L2``, elbow nearly folded) theta2 is
    known to about ``eps L / r`` rad only (3e-5 rad at r = 4e-9 mm for the report's arm);
    every solution still reproduces ``T`` to the tolerances above.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> T = arm.transforms([0.3, 0.8, -0.7, 0.2, 0.1])[-1]
    >>> arm.ik_frame(T).round(4)          # front up, front down, back up, back down
    array([[ 0.3   ,  0.8   , -0.7   ,  0.2   ,  0.1   ],
           [ 0.3   ,  0.1   ,  0.7   , -0.5   ,  0.1   ],
           [-2.8416,  2.3416,  0.7   ,  2.9416, -3.0416],
           [-2.8416,  3.0416, -0.7   , -2.6416, -3.0416]])
    >>> tilted = T @ np.array([[1, 0, 0, 0], [0, 0.6, -0.8, 0], [0, 0.8, 0.6, 0], [0, 0, 0, 1]])
    >>> arm.ik_frame(tilted).shape
    (0, 5)
    >>> arm.ik_frame(tilted, strict=True)
    Traceback (most recent call last):
    ...
    kin.errors.Unreachable: frame T: its tool axis (z of frame {5}) leaves the arm's vertical plane by 52.7501...
    """
    rows = _one_frame(T)  # one rigid float64 frame: checked on Python floats, no array work
    F = _frames_in(T) if rows is None else np.empty((0, 4, 4))
    if F.ndim == 2:
        rows = cast("list[list[float]]", F.tolist())
    want_strict = flag(strict, "strict")
    if rows is not None:
        S1, angle1, D1 = _frame_solutions_one(arm, rows)
        if want_strict and len(S1) == 0:
            raise Unreachable(_frame_message(arm, "frame T", angle1, D1))
        return S1
    S, angle, D = _frame_solutions(arm, F)
    found = (~np.isnan(S[..., 0])).any(axis=1)
    if want_strict and not found.all():
        k = int(np.argmin(found))
        raise Unreachable(_frame_message(arm, f"frame T[{k}]", float(angle[k]), float(D[k])))
    return S


def _frame_message(arm: Lynxmotion, where: str, angle: float, D: float) -> str:
    """Why no joint vector reaches a frame: its tool axis leaves the arm's plane, or its wrist centre is too far."""
    if angle > PLANE_TOL:
        return (
            f"{where}: its tool axis (z of frame {{5}}) leaves the arm's vertical plane by "
            f"{math.degrees(angle):.6g} deg; a 5-DOF arm keeps the tool axis in the plane through the base "
            f"axis and the end of the chain (tolerance {PLANE_TOL:g} rad), so no joint vector takes this "
            f"orientation"
        )
    return f"{where}: its {_reach_words(arm, D)}"


def pose_of_frame(arm: Lynxmotion, T: ArrayLike) -> Float:
    """The report's pose vector ``[x, y, z, psi, mu]`` of an end frame, with the front shoulder.

    With the back shoulder (theta1 + pi) the same frame has the pose
    ``[x, y, z, -psi, mu + pi]`` (wrapped): the pose vector is joint-defined, so the two
    shoulders need two pose vectors for one frame. ``ik(pose_of_frame(T))`` and
    ``ik(pose_back, shoulder="back")`` both reach ``T`` (where it is within reach).

    Parameters
    ----------
    T : array_like, shape (4, 4) or (N, 4, 4)
        Pose of frame {5} in frame {0} (mm), a rigid transform to :data:`RIGID_TOL`.

    Returns
    -------
    pose : ndarray, shape (5,) or (N, 5)
        ``[x, y, z, psi, mu]`` (mm, rad; psi and mu wrapped to (-pi, pi]). For a stack, NaN
        rows where the tool axis leaves the arm's plane. On the base axis the plane is the
        one of the tool axis (theta1 = 0 if that is vertical too).

    Raises
    ------
    ValueError
        If ``T`` is not a rigid transform.
    kin.Unreachable
        For one frame whose tool axis leaves the arm's plane by more than :data:`PLANE_TOL`
        (the message gives the angle in degrees): no pose vector describes it.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> q_back = [0.3, 2.4, 0.5, 0.2, 0.1]          # upper arm leaning back: the end is behind the base
    >>> arm.fk(q_back).round(4).tolist()            # its pose vector
    [-483.6567, -149.6126, 524.284, 3.1, 0.1]
    >>> arm.pose_of_frame(arm.transforms(q_back)[-1]).round(4).tolist()   # its frame, as a front-shoulder pose
    [-483.6567, -149.6126, 524.284, -3.1, -3.0416]
    """
    F = _frames_in(T)
    tol = arm._g.tol
    if F.ndim == 2:
        (r00, r01, r02, px), (r10, r11, r12, py), (_, _, r22, pz), _ = F.tolist()
        _, psi1, mu1, _, out1 = _frame_plane(_MATH, tol, px, py, r02, r12, r22, r00, r01, r10, r11)
        if out1 > _PLANE_SINE:
            raise Unreachable(
                _frame_message(arm, "frame T", math.asin(min(out1, 1.0)), 0.0) + "; no pose vector describes it"
            )
        return np.array([px, py, pz, *wrap_unchecked(np.array([psi1, mu1]))])
    _, psi, mu, _, out = _frame_plane(
        _NUMPY,
        tol,
        F[:, 0, 3],
        F[:, 1, 3],
        F[:, 0, 2],
        F[:, 1, 2],
        F[:, 2, 2],
        F[:, 0, 0],
        F[:, 0, 1],
        F[:, 1, 0],
        F[:, 1, 1],
    )
    pose = np.column_stack([F[:, :3, 3], wrap_unchecked(psi), wrap_unchecked(mu)])
    pose[out > _PLANE_SINE] = np.nan
    return pose
