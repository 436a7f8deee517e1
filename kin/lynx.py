r"""The 5-DOF Lynxmotion-style arm of Part I: forward kinematics, workspace, inverse kinematics.

Conventions (stated once, kept everywhere)
------------------------------------------
* Lengths in millimetres, angles in radians.
* Joint vector ``q = [theta1, theta2, theta3, theta4, theta5]``: base yaw, shoulder, elbow,
  wrist pitch, wrist roll (report section 1.1). Shapes ``(5,)`` for one configuration,
  ``(N, 5)`` for a batch.
* Frames follow Craig's modified DH convention with the parameters of Table 1; the *end of
  the chain* is the origin of frame {5}, and its z axis is the *tool axis*.
* Pose ``[x, y, z, psi, mu]``: the position of the end of the chain in frame {0} (Eqs. 4-5),
  the pitch ``psi = theta2 + theta3 + theta4`` and the roll ``mu = theta5`` (Eq. 6). The pose
  vector is **joint-defined**: the same ``psi`` with the back shoulder (theta1 + pi) points
  the tool another way. The back shoulder reaches the frame of the front-shoulder pose
  ``[x, y, z, psi, mu]`` with the pose ``[x, y, z, -psi, mu + pi]``. To ask for a physical
  end frame use :meth:`Lynxmotion.ik_frame`.
* IK branches (:data:`BRANCHES`): shoulder ``"front"`` (theta1 = atan2(y, x)) or ``"back"``
  (theta1 + pi); elbow ``"up"`` (theta3 <= 0 with the front shoulder, >= 0 with the back one)
  or ``"down"`` (the report's Table 3 is front/down). Solutions are wrapped to (-pi, pi].

Derive once, compute from the derivation: the chain product of Table 1 is formed with sympy
(:func:`kin.mdh.mdh_transform`, Eqs. 2-3), simplified with the sum-of-angles identities, and
every numeric FK (batch and single configuration, position and all five frames) is
:func:`sympy.lambdify`-generated from it. The closed-form IK is one kernel written once for
numpy arrays and for Python floats (the single-pose fast path).

Tolerances (module constants)
-----------------------------
:data:`REACH_RTOL` (reach limits, relative to the arm's size), :data:`ANGLE_TOL` (joint-range
boundaries), :data:`RIGID_TOL` (a frame's rotation and last row), :data:`PLANE_TOL` (how far a
tool axis may leave the arm's plane), :data:`MAX_LENGTH`, :data:`MIN_LENGTH` and
:data:`MIN_LINK_RATIO` (the dimensions the arithmetic is accurate for).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache, cached_property
from typing import Any, Generic, Literal, NamedTuple, TypeVar, overload

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray
from sympy.simplify.fu import TR10, TR10i

from . import _rates
from ._annulus import chain_loops
from ._check import finite_array, finite_scalar, flag, integer, option, positive_scalar, sample_budget
from ._check import rng as make_rng
from ._section import section
from .angles import wrap_unchecked
from .errors import DampedWarning, Unreachable
from .mdh import cumulative, mdh_transform

__all__ = [
    "ANGLE_TOL",
    "BRANCHES",
    "DAMPING",
    "DIMENSIONS",
    "MAX_LENGTH",
    "MAX_NEAR_ANGLE",
    "MAX_NEAR_ROLL",
    "MIN_LENGTH",
    "MIN_LINK_RATIO",
    "PLANE_TOL",
    "REACH_RTOL",
    "RESIDUAL_FACTOR",
    "RIGID_TOL",
    "SINGULARITIES",
    "SINGULAR_TOL",
    "THETA",
    "THETA_DOT",
    "AxisSegment",
    "BoundaryArc",
    "Elbow",
    "Lynxmotion",
    "MDHRow",
    "Shoulder",
    "WorkspaceSamples",
    "WorkspaceSection",
]

Float = NDArray[np.float64]
Elbow = Literal["up", "down"]
Shoulder = Literal["front", "back"]

#: Joint symbols theta1..theta5.
THETA: tuple[sp.Symbol, ...] = sp.symbols("theta1:6", real=True)
#: Joint-rate symbols (rad/s), printed as theta-dot.
THETA_DOT: tuple[sp.Symbol, ...] = sp.symbols("thetadot1:6", real=True)
#: Dimension symbols d1, L1, L2, L3 (mm).
DIMENSIONS: tuple[sp.Symbol, ...] = sp.symbols("d1 L1 L2 L3", positive=True)
#: Order of the inverse-kinematics branches (shoulder, elbow) in :meth:`Lynxmotion.ik_all` and ``ik_frame``.
BRANCHES: tuple[tuple[Shoulder, Elbow], ...] = (("front", "up"), ("front", "down"), ("back", "up"), ("back", "down"))

#: Slack on the reach limits |L1 - L2| <= D <= L1 + L2 of the wrist centre, relative to the arm's
#: size d1 + L1 + L2 + L3: a pose computed by :meth:`Lynxmotion.fk` with the elbow stretched can land
#: a rounding error past the limit and must still be solved (8.5e-10 mm for the report's arm).
REACH_RTOL = 1e-12
#: Slack on the joint-range boundaries (rad).
ANGLE_TOL = 1e-9
#: A frame passed to ``ik_frame`` or ``pose_of_frame`` is rigid if ``R^T R`` is the identity, ``det R``
#: is 1 and its last row is ``[0, 0, 0, 1]``, each to this absolute tolerance.
RIGID_TOL = 1e-9
#: A frame whose tool axis leaves the arm's vertical plane by at most this angle (rad) is taken as
#: lying in it; its solutions then reproduce its rotation to within that angle.
PLANE_TOL = 1e-9
#: Largest dimension accepted (mm): the workspace volume of a larger arm (mm^3) overflows double precision.
MAX_LENGTH = 1e100
#: Smallest upper-arm and forearm length accepted (mm): the volume of a smaller one underflows.
MIN_LENGTH = 1e-100
#: L1 and L2 must each be at least this fraction of d1 + L1 + L2 + L3, or the elbow angle is lost to rounding.
MIN_LINK_RATIO = 1e-9
#: Largest theta1..theta4 (rad, in size) of ``near`` in :meth:`Lynxmotion.ik` and ``q0`` in ``ik_path``: a
#: solution is ``near`` plus a wrapped difference, rounded to ``|q| 2^-53`` per joint, and four joints move the
#: end of the chain by up to the arm's size each, so beyond 1e3 rad the rounding (``4e3 x 2^-53 = 4.4e-13`` of
#: the size) would approach :data:`REACH_RTOL`.
MAX_NEAR_ANGLE = 1e3
#: Largest theta5 of ``near`` and ``q0`` (rad, in size): the roll moves only ``mu``, whose rounding
#: (``1e6 x 2^-53 = 1.1e-10`` rad) stays within :data:`ANGLE_TOL`.
MAX_NEAR_ROLL = 1e6
#: The one singularity threshold, on the singular values of the Jacobian whose position rows are divided by the
#: reach L1 + L2 + L3 (``kin._rates``): the distance of the end of the chain from the base axis over the reach,
#: and the smallest singular value of the arm-plane block, ``L1 L2 |sin theta3| / (L1 + L2 + L3)^2`` over the
#: product of the other two. At or below it :meth:`Lynxmotion.singularity` names a singularity and
#: :meth:`Lynxmotion.joint_rates` damps; above it the rates are exact, with a relative error of at most about
#: ``2.5 eps / 1e-9 = 5.5e-7`` (the condition number, the largest singular value being below 2.5, times rounding).
SINGULAR_TOL = 1e-9
#: Default damping of :meth:`Lynxmotion.joint_rates`: the singularity threshold itself, and its smallest value (a
#: smaller one would invert exactly what :meth:`Lynxmotion.singularity` calls singular).
DAMPING = SINGULAR_TOL
#: The names :meth:`Lynxmotion.singularity` gives, in the order it joins them.
SINGULARITIES = ("elbow stretched", "elbow folded", "on the base axis")
_SINGULARITY_NAMES = np.array(
    [" and ".join(n for b, n in enumerate(SINGULARITIES) if code >> b & 1) or None for code in range(8)], dtype=object
)

#: The residual check of ik_frame accepts a solution whose end frame is within this many times the reach
#: tolerance (position) and PLANE_TOL + RIGID_TOL (rotation entries) of the requested frame.
RESIDUAL_FACTOR = 4.0
_SECTION_JOIN = 1e-6  # loop ends closer than this (x the arm's size) are joined

_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_INT_LIMIT = 2**53  # Python ints up to this size convert to float exactly (the single-call fast path)
_BLOCK = 2048  # configurations per block in transforms: one block's output (1.3 MB) stays in the L2 cache

T = TypeVar("T")


class MDHRow(NamedTuple, Generic[T]):
    """One row of Table 1 (Craig's modified DH): ``T = R_X(alpha) D_X(a) R_Z(theta) D_Z(d)`` (Eq. 2).

    Attributes
    ----------
    n : int
        Joint number, 1..5.
    alpha : float or sympy expression
        Twist :math:`\\alpha_{n-1}` (rad).
    a : float or sympy expression
        Length :math:`a_{n-1}` (mm).
    d : float or sympy expression
        Offset :math:`d_n` (mm).
    theta : float or sympy expression
        The joint variable :math:`\\theta_n` (a symbol) in a symbolic table; its constant offset
        (rad, 0 for every joint of Table 1) in a numeric one.
    """

    n: int
    alpha: T
    a: T
    d: T
    theta: T


class WorkspaceSamples(NamedTuple):
    """Random configurations within the joint ranges and the positions they reach."""

    points: Float  #: (n, 3) positions of the end of the chain in frame {0} (mm)
    q: Float  #: (n, 5) the joint samples (rad)


class BoundaryArc(NamedTuple):
    """A circular arc of the workspace boundary in the arm's vertical half-plane ``(r, z)``.

    Traversed from ``start`` to ``stop`` (rad, measured from the +r direction, counter-clockwise
    positive), the reachable region lies on the left.
    """

    centre: tuple[float, float]  #: (r, z) of the circle's centre (mm)
    radius: float  #: mm
    start: float  #: rad
    stop: float  #: rad

    def points(self, max_step: float = 0.01) -> Float:
        """Points along the arc, shape (k, 2) as ``(r, z)`` (mm), at most ``max_step`` rad apart.

        Examples
        --------
        >>> BoundaryArc((0.0, 100.0), 750.0, np.pi / 2, 0.0).points(np.pi / 4).round(1)
        array([[  0. , 850. ],
               [530.3, 630.3],
               [750. , 100. ]])
        """
        step = positive_scalar(max_step, "max_step", unit="rad")
        count = sample_budget(abs(self.stop - self.start) / step, "points along one arc (sweep / max_step)")
        t = np.linspace(self.start, self.stop, max(count, 1) + 1)
        return np.column_stack([self.centre[0] + self.radius * np.cos(t), self.centre[1] + self.radius * np.sin(t)])


class AxisSegment(NamedTuple):
    """A piece of the base axis ``r = 0`` on the boundary, from ``start`` down to ``stop`` (z, mm)."""

    start: float  #: z (mm)
    stop: float  #: z (mm), below start: the region (r > 0) lies on the left


@dataclass(frozen=True, eq=False)
class WorkspaceSection:
    """The exact boundary of the reachable region in the arm's vertical half-plane ``(r >= 0, z)``.

    Revolved about the base axis it is the workspace of the end of the chain (report section 1.3).

    Attributes
    ----------
    arcs : tuple of BoundaryArc
        The circular pieces of the boundary.
    axis : tuple of AxisSegment
        The pieces on the base axis (where the region touches ``r = 0``).
    loops : tuple of ndarray, each shape (k, 2)
        The boundary as closed polylines of ``(r, z)`` points (mm), ready to draw.
    area : float
        Area of the section (mm^2), exact (Green's theorem over the arcs).
    volume : float
        Volume of the workspace (mm^3), exact: Pappus' theorem, ``2 pi`` times the first moment of
        the section about the base axis.
    """

    arcs: tuple[BoundaryArc, ...]
    axis: tuple[AxisSegment, ...]
    loops: tuple[Float, ...]
    area: float
    volume: float

    def polyline(self) -> Float:
        """All loops in one array of shape (M, 2) as ``(r, z)`` (mm), separated by NaN rows (one ``plot`` draws them).

        Examples
        --------
        >>> line = Lynxmotion().workspace_section(max_step=0.1).polyline()
        >>> line.shape, bool(np.isnan(line).any())        # one loop: no separators
        ((42, 2), False)
        """
        gap = np.full((1, 2), np.nan)
        return np.vstack([np.vstack([loop, gap]) for loop in self.loops])[:-1]


class _Geometry(NamedTuple):
    d1: float
    L1: float
    L2: float
    L3: float
    outer: float  # L1 + L2
    inner: float  # |L1 - L2|
    tol: float  # REACH_RTOL * (d1 + L1 + L2 + L3)


class _Ops(NamedTuple):
    """The elementary operations of the IK kernel, for numpy arrays or for Python floats."""

    hypot: Callable[..., Any]
    sin: Callable[..., Any]
    cos: Callable[..., Any]
    sqrt: Callable[..., Any]
    atan2: Callable[..., Any]
    where: Callable[..., Any]
    maximum: Callable[..., Any]
    minimum: Callable[..., Any]
    abs: Callable[..., Any]


def _pick(condition: Any, a: Any, b: Any) -> Any:
    return a if condition else b


_NUMPY = _Ops(np.hypot, np.sin, np.cos, np.sqrt, np.arctan2, np.where, np.maximum, np.minimum, np.abs)
_MATH = _Ops(math.hypot, math.sin, math.cos, math.sqrt, math.atan2, _pick, max, min, abs)


# ------------------------------------------------------------------------------ the derivation (sympy)


def _table1(dims: Sequence[Any], right_angle: Any, joints: Sequence[Any]) -> tuple[MDHRow[Any], ...]:
    """Rows of Table 1 for the given dimension values (symbols or numbers) and joint entries."""
    d1, L1, L2, L3 = dims
    zero = joints[0] * 0  # 0 of the same kind: sympy Integer or float
    rows = [(zero, zero, d1), (right_angle, zero, zero), (zero, L1, zero), (zero, L2, zero), (right_angle, zero, L3)]
    return tuple(MDHRow(n, alpha, a, d, theta) for n, ((alpha, a, d), theta) in enumerate(zip(rows, joints), 1))


@cache
def _symbolic_rows() -> tuple[MDHRow[sp.Expr], ...]:
    return _table1(DIMENSIONS, sp.pi / 2, THETA)


@cache
def _symbolic_frames() -> tuple[sp.Matrix, ...]:
    """Frame-0 transforms of frames {1}..{5} (Eq. 3), simplified with the sum-of-angles identities."""
    links = [mdh_transform(r.alpha, r.a, r.theta, r.d) for r in _symbolic_rows()]
    # joints 2, 3, 4 are parallel: TR10i folds c2 c3 - s2 s3 into cos(theta2 + theta3) (trigsimp is 60x slower)
    return tuple(T.applyfunc(lambda e: TR10i(sp.factor_terms(e))) for T in cumulative(links))


def _entries(frames: Sequence[sp.Matrix], rows: int = 4, column: int | None = None) -> list[Any]:
    """Entries of matrices, row-major (or one column of their first ``rows`` rows)."""
    cols = range(4) if column is None else [column]
    return [T[i, j] for T in frames for i in range(rows) for j in cols]


@cache
def _fk_position(module: str) -> Callable[..., list[Any]]:
    """Position of the end of the chain (Eqs. 5-6), lambdified from the symbolic T05."""
    return sp.lambdify((*THETA, *DIMENSIONS), _entries(_symbolic_frames()[-1:], 3, 3), modules=module, cse=True)


@cache
def _fk_pose(module: str) -> Callable[..., list[Any]]:
    """The pose [x, y, z, psi, mu] (Eq. 6), lambdified from the symbolic T05 (the single-call fast path)."""
    return sp.lambdify((*THETA, *DIMENSIONS), list(_symbolic_pose()), modules=module, cse=True)


@cache
def _fk_frames(module: str) -> Callable[..., list[Any]]:
    """All 80 entries of the five frames, row-major per frame, lambdified from the symbolic chain."""
    return sp.lambdify((*THETA, *DIMENSIONS), _entries(_symbolic_frames()), modules=module, cse=True)


@cache
def _fk_end_frame(module: str) -> Callable[..., list[Any]]:
    """The 16 entries of T05, lambdified (the residual check of ik_frame)."""
    return sp.lambdify((*THETA, *DIMENSIONS), _entries(_symbolic_frames()[-1:]), modules=module, cse=True)


# ------------------------------------------------------------------------------ velocity kinematics (sympy)
# Differentiated from the same symbolic chain as the FK above, so the Jacobians cannot drift from Eq. 6.


def _tidy(e: sp.Expr) -> sp.Expr:
    return TR10i(sp.factor_terms(e))


@cache
def _symbolic_pose() -> sp.Matrix:
    """The pose ``[x, y, z, psi, mu]`` of Eq. 6 in the symbols (position from T05)."""
    t = THETA
    return sp.Matrix([*_entries(_symbolic_frames()[-1:], 3, 3), t[1] + t[2] + t[3], t[4]])


@cache
def _symbolic_jacobian() -> sp.Matrix:
    """D pose / d q, 5 x 5 (mm/rad in the position rows, 1 in the angle rows)."""
    return _symbolic_pose().jacobian(THETA).applyfunc(_tidy)


@cache
def _symbolic_jacobian_dot() -> sp.Matrix:
    """dJ/dt = sum_k (dJ / d theta_k) thetadot_k, 5 x 5 (mm/(rad s) in the position rows, 0 in the angle rows)."""
    J: Any = _symbolic_jacobian()
    Jd: Any = sp.zeros(5, 5)
    for t, td in zip(THETA, THETA_DOT):
        Jd += J.diff(t) * td
    return Jd.applyfunc(_tidy)


@cache
def _symbolic_geometric_jacobian() -> sp.Matrix:
    """Rows [v; omega] of the origin of {5} in {0}.

    Column i is (z_i x (p - o_i), z_i) (modified DH: the axis of joint i is z of frame {i}, through its
    origin).
    """
    frames: Any = _symbolic_frames()
    p = frames[-1][:3, 3]
    columns = []
    for T in frames:
        z, o = T[:3, 2], T[:3, 3]
        columns.append(sp.Matrix([*z.cross(p - o), *z]))
    return sp.Matrix.hstack(*columns).applyfunc(lambda e: _tidy(sp.expand(e)))


@cache
def _radial() -> sp.Expr:
    """The signed radial distance of the end of the chain from the base axis: x of the arm turned to theta1 = 0."""
    x: Any = _symbolic_pose()[0]
    return x.subs(THETA[0], 0)


@cache
def _det_closed_form() -> sp.Expr:
    """Det J = -L1 L2 sin(theta3) r (the factorisation :meth:`Lynxmotion.symbolic_jacobian_det` derives)."""
    _, L1, L2, _ = DIMENSIONS
    return -L1 * L2 * sp.sin(THETA[2]) * _radial()


@cache
def _det_factored() -> sp.Expr:
    """Det J computed and factored by sympy.

    The determinant of the sum-of-angles-expanded Jacobian as a polynomial in c_i = cos(theta_i),
    s_i = sin(theta_i); its factors c_i^2 + s_i^2 (= 1) dropped; folded back into angles.
    """
    c, s = sp.symbols("c1:6"), sp.symbols("s1:6")
    to_poly = {**{sp.cos(t): ci for t, ci in zip(THETA, c)}, **{sp.sin(t): si for t, si in zip(THETA, s)}}
    back = {v: k for k, v in to_poly.items()}
    J = _symbolic_pose().jacobian(THETA).applyfunc(lambda e: sp.expand(TR10(e)).xreplace(to_poly))
    det: Any = sp.factor(J.det(method="berkowitz"))
    factors: Any = sp.Mul.make_args(det)
    unit = {si**2 + ci**2 for ci, si in zip(c, s)}
    return sp.Mul(*[_tidy(f.xreplace(back)) for f in factors if f not in unit])


def _lambdified(expr: sp.Matrix, module: str, rates: bool = False) -> Callable[..., list[Any]]:
    args = (*THETA, *THETA_DOT, *DIMENSIONS) if rates else (*THETA, *DIMENSIONS)
    entries: Any = expr
    return sp.lambdify(args, list(entries), modules=module, cse=True)


@cache
def _jacobian_fn(module: str) -> Callable[..., list[Any]]:
    return _lambdified(_symbolic_jacobian(), module)


@cache
def _jacobian_dot_fn(module: str) -> Callable[..., list[Any]]:
    return _lambdified(_symbolic_jacobian_dot(), module, rates=True)


@cache
def _geometric_fn(module: str) -> Callable[..., list[Any]]:
    return _lambdified(_symbolic_geometric_jacobian(), module)


@cache
def _det_fn(module: str) -> Callable[..., list[Any]]:
    # det J, the signed radial distance and the elbow's factor det J / r = -L1 L2 sin(theta3)
    return _lambdified(sp.Matrix([_det_closed_form(), _radial(), sp.cancel(_det_closed_form() / _radial())]), module)


def _fill(
    fn: Callable[..., list[Any]], columns: Sequence[Float], dims: tuple[float, ...], shape: tuple[int, ...]
) -> Float:
    """Entries of a lambdified matrix for a batch (columns of n values each), as one ``(n, *shape)`` array.

    Written block by block (a block's temporaries stay in cache; constant entries broadcast).
    """
    n = len(columns[0])
    out = np.empty((n, *shape))
    flat = out.reshape(n, math.prod(shape))  # not -1: an empty batch has no size to infer
    for start in range(0, n, _BLOCK):
        block = flat[start : start + _BLOCK]
        for k, entry in enumerate(fn(*(c[start : start + _BLOCK] for c in columns), *dims)):
            block[:, k] = entry
    return out


# ------------------------------------------------------------------------------ input checks


def _five(value: object) -> list[float] | None:
    """Five finite floats from a list, tuple or float64 array of shape (5,), quickly; None for anything else.

    The fast path of the single-configuration calls; whatever it declines goes through the full
    check (:func:`kin._check.finite_array`), which accepts or refuses it with a message.
    """
    kind = type(value)
    if kind is list and len(value) == 5:  # type: ignore[arg-type]
        a, b, c, d, e = value  # type: ignore[misc]
        if type(a) is float and type(b) is float and type(c) is float and type(d) is float and type(e) is float:
            return value if math.isfinite(a + b + c + d + e) else None  # type: ignore[return-value]
    if kind is np.ndarray:
        arr: NDArray[Any] = value  # type: ignore[assignment]
        if arr.shape != (5,) or arr.dtype != np.float64:
            return None
        values = arr.tolist()
    elif kind is list or kind is tuple:
        values = value  # type: ignore[assignment]
        if len(values) != 5:  # type: ignore[arg-type]
            return None
        for v in values:  # type: ignore[attr-defined]
            k = type(v)
            if not (k is float or k is np.float64 or (k is int and -_INT_LIMIT <= v <= _INT_LIMIT)):
                return None
    else:
        return None
    a, b, c, d, e = values  # type: ignore[misc]
    if not math.isfinite(a + b + c + d + e):  # inf or NaN anywhere (or an overflowing sum: the full check decides)
        return None
    return values  # type: ignore[return-value]


def _joint_array(value: Any, name: str) -> Float:
    """Checked joint vectors (5,) or (N, 5): finite, and so is the pitch theta2 + theta3 + theta4 and its parts."""
    Q = finite_array(value, name, last=5, ndim=(1, 2))
    with np.errstate(over="ignore"):
        pitch = np.abs(Q[..., 1:4]).sum(axis=-1)
    if not np.all(np.isfinite(pitch)):
        raise ValueError(
            f"{name} must keep |theta2| + |theta3| + |theta4| finite (the pitch psi is their sum), got "
            f"{_fmt(Q.reshape(-1, 5)[int(np.argmax(~np.isfinite(pitch.reshape(-1))))])} rad"
        )
    return Q


def _wrap_one(a: float) -> float:
    """:func:`kin.angles.wrap_unchecked` of one Python float, bit for bit (Python's % is numpy's mod for floats)."""
    if -math.pi < a <= math.pi:
        return a
    out = math.pi - (math.pi - a) % _TWO_PI
    return out + _TWO_PI if out <= -math.pi else out


def _rigid_one(rows: list[list[float]]) -> bool:
    """Whether one 4 x 4 frame (nested lists of floats) is finite and rigid to RIGID_TOL, on Python floats."""
    (a, b, c, _), (d, e, f, _), (g, h, i, _), last = rows
    if not math.isfinite(sum(rows[0]) + sum(rows[1]) + sum(rows[2]) + sum(last)):
        return False
    gram = (a * a + b * b + c * c - 1.0, d * d + e * e + f * f - 1.0, g * g + h * h + i * i - 1.0)
    cross = (a * d + b * e + c * f, a * g + b * h + c * i, d * g + e * h + f * i)
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return (
        max(map(abs, gram + cross)) <= RIGID_TOL
        and abs(det - 1.0) <= RIGID_TOL
        and max(abs(last[0]), abs(last[1]), abs(last[2]), abs(last[3] - 1.0)) <= RIGID_TOL
    )


def _wrapped(rows: list[list[float]]) -> Float:
    """Rows of angles as an array, wrapped to (-pi, pi].

    Already there, they are left as they are (as wrap leaves them, bit for bit), which spares a single
    call the numpy work of wrapping five numbers.
    """
    if all(-math.pi < v <= math.pi for row in rows for v in row):
        return np.array(rows, dtype=float).reshape(len(rows), 5)
    return wrap_unchecked(np.array(rows, dtype=float).reshape(len(rows), 5))


def _length(value: Any, name: str, *, positive: bool) -> float:
    out = finite_scalar(value, name, unit="mm")
    if out < 0 or (positive and out == 0):
        raise ValueError(f"{name} must be {'> 0' if positive else '>= 0'} mm, got {out:g}")
    if out > MAX_LENGTH:
        raise ValueError(
            f"{name} = {out:g} mm is beyond the largest supported length {MAX_LENGTH:g} mm: "
            f"the workspace volume (mm^3) of a larger arm overflows double precision"
        )
    if positive and out < MIN_LENGTH:
        raise ValueError(
            f"{name} = {out:g} mm is below the smallest supported link length {MIN_LENGTH:g} mm: "
            f"the workspace volume (mm^3) of a smaller arm underflows double precision"
        )
    return out


def _limits(value: Any) -> tuple[tuple[float, float], ...]:
    what = "limits must be 5 (low, high) pairs of joint angles in rad"
    if value is None or isinstance(value, (str, bytes)):
        raise ValueError(f"{what}, got {value!r}")
    try:
        raw = np.asarray(value)
        if raw.dtype.kind not in "iuf":
            raise TypeError(raw.dtype)
        lim = raw.astype(float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}, got {value!r:.80}") from exc
    if lim.shape != (5, 2):
        raise ValueError(f"{what}, got shape {lim.shape}")
    if np.isnan(lim).any():
        raise ValueError(f"{what}, not NaN: got {lim.tolist()}")
    bad = np.flatnonzero((lim[:, 0] > lim[:, 1]) | (lim[:, 0] == np.inf) | (lim[:, 1] == -np.inf))
    if len(bad):
        k = int(bad[0])
        raise ValueError(
            f"{what} with low <= high and finite ends where bounded: theta{k + 1} has ({lim[k, 0]:g}, {lim[k, 1]:g})"
        )
    return tuple((float(lo), float(hi)) for lo, hi in lim)


def _near(value: Any, name: str, ndim: tuple[int, ...]) -> Float:
    """A checked starting joint vector, shape (5,) (or (N, 5)): finite, within MAX_NEAR_ANGLE and MAX_NEAR_ROLL."""
    q = finite_array(value, name, last=5, ndim=ndim)
    for joints, limit, what in ((slice(0, 4), MAX_NEAR_ANGLE, "theta1..theta4"), (4, MAX_NEAR_ROLL, "theta5")):
        big = float(np.abs(q[..., joints]).max(initial=0.0))
        if big > limit:
            raise ValueError(
                f"{name} must hold {what} of at most {limit:g} rad in size, got {big:g} rad: the solution is "
                f"{name} plus a difference, and beyond that its rounding misses the pose by more than the tolerance"
            )
    return q


def _fmt(values: ArrayLike) -> str:
    """A short, readable rendering of a vector for error messages."""
    return "[" + ", ".join(f"{v:.6g}" for v in np.asarray(values, dtype=float).ravel()) + "]"


_DEFAULT_LIMITS = ((0.0, _TWO_PI), (0.0, math.pi), (0.0, _TWO_PI), (0.0, _TWO_PI), (-math.inf, math.inf))


# ------------------------------------------------------------------------------ the IK kernel (one copy)


def _plane_ik(ops: _Ops, g: _Geometry, u_end: Any, z: Any, psi: Any, sign: float) -> tuple[Any, Any, Any, Any, Any]:
    """Shoulder, elbow and wrist angles in the arm's plane (corrected Eqs. 9-15), arrays or floats.

    ``u_end`` is the end of the chain along the plane direction theta1 (mm), ``z`` its height,
    ``psi`` the pitch; ``sign`` is the sign of sin(theta3). Returns ``ok`` (within reach),
    theta2, theta3, theta4, and ``single`` (elbow stretched or folded: both elbows coincide).
    """
    # wrist centre (joint 4): the last link points along (sin psi, -cos psi) in the plane (Eq. 6), not
    # along (cos psi, sin psi) as Eq. 9 has it
    u = u_end - g.L3 * ops.sin(psi)
    v = z - g.d1 + g.L3 * ops.cos(psi)
    D = ops.hypot(u, v)
    Dc = ops.minimum(ops.maximum(D, g.inner), g.outer)  # a rounding past a reach limit is on the limit
    # tan^2(theta3 / 2) = ((L1+L2)^2 - D^2) / (D^2 - (L1-L2)^2), each factored as a difference times a sum, so a
    # stretched or folded elbow keeps its digits (the arccosine of the law of cosines, Eq. 11, loses half of them)
    num = ops.where(g.outer - D <= g.tol, 0.0, (g.outer - Dc) * (g.outer + Dc))
    den = ops.where(D - g.inner <= g.tol, 0.0, (Dc - g.inner) * (Dc + g.inner))
    total = num + den  # 4 L1 L2 away from the clamps; > 0 always, as MIN_LINK_RATIO keeps both links long
    c3 = (den - num) / total
    s3 = sign * 2.0 * ops.sqrt(num) * ops.sqrt(den) / total
    t3 = ops.atan2(s3, c3)
    k1, k2 = g.L1 + g.L2 * c3, g.L2 * s3
    # atan2(v, u) - atan2(k2, k1) as one atan2; a wrist centre on the shoulder (L1 = L2) leaves theta2 free: pi/2
    t2 = ops.where(D <= g.tol, _HALF_PI, ops.atan2(k1 * v - k2 * u, k1 * u + k2 * v))
    ok = (D <= g.outer + g.tol) & (D >= g.inner - g.tol)
    return ok, t2, t3, psi - t2 - t3, (num == 0.0) | (den == 0.0)


#: The sign of sin(theta3) on each branch: "up" puts the elbow above the line from the shoulder to the wrist
#: centre, which the back shoulder (its arm plane turned round) reaches with the opposite sign.
_ELBOW_SIGN = {("front", "up"): -1.0, ("front", "down"): 1.0, ("back", "up"): 1.0, ("back", "down"): -1.0}


def _elbow_sign(shoulder: str, elbow: str) -> float:
    return _ELBOW_SIGN[shoulder, elbow]


_PLANE_SINE = math.sin(PLANE_TOL)
_POSITION = [3, 7, 11]  # entries of a flattened 4 x 4 frame
_ROTATION = [0, 1, 2, 4, 5, 6, 8, 9, 10]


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
    """One branch for end frames: whether it reaches (and is not a repeat of "up"), and the joint angles."""
    front = shoulder == "front"
    # the back shoulder turns the plane round: the same frame has the pose [x, y, z, -psi, mu + pi]
    p_b, m_b, u_b = (psi, mu, u_end) if front else (-psi, mu + math.pi, -u_end)
    ok, t2, t3, t4, single = _plane_ik(ops, g, u_b, z, p_b, _elbow_sign(shoulder, elbow))
    if elbow == "down":
        ok = ok & ~single if ops is _NUMPY else ok and not single
    return ok, (phi + (0.0 if front else math.pi), t2, t3, t4, m_b)


# ------------------------------------------------------------------------------ the workspace section


def _workspace_section(g: _Geometry, theta2: tuple[float, float], max_step: float) -> WorkspaceSection:
    s = section(g.L1, g.L2, g.L3, theta2)
    arcs = [BoundaryArc((a.cu, a.cv + g.d1), a.radius, a.start, a.stop) for a in s.arcs]
    axis = [AxisSegment(top + g.d1, bottom + g.d1) for top, bottom in s.axis]
    pieces = [a.points(max_step) for a in arcs] + [np.array([[0.0, a.start], [0.0, a.stop]]) for a in axis]
    return WorkspaceSection(
        arcs=tuple(arcs),
        axis=tuple(axis),
        loops=tuple(chain_loops(pieces, _SECTION_JOIN * (g.L1 + g.L2 + g.L3))),
        area=s.area,
        volume=_TWO_PI * s.moment,
    )


# ------------------------------------------------------------------------------ the arm


@dataclass(frozen=True)
class Lynxmotion:
    r"""The 5-DOF arm of Part I in Craig's modified DH convention (Table 1).

    ==========  =================  ====================  ===========  ================
    joint n     :math:`a_{n-1}`    :math:`\alpha_{n-1}`  :math:`d_n`  :math:`\theta_n`
    ==========  =================  ====================  ===========  ================
    1           0                  0                     d1           theta1
    2           0                  90 deg                0            theta2
    3           L1                 0                     0            theta3
    4           L2                 0                     0            theta4
    5           0                  90 deg                L3           theta5
    ==========  =================  ====================  ===========  ================

    :math:`{}^0_5T = {}^0_1T\,{}^1_2T\,{}^2_3T\,{}^3_4T\,{}^4_5T` (Eq. 3), each factor from
    :func:`kin.mdh.mdh_transform` (Eq. 2).

    Parameters
    ----------
    d1, L1, L2, L3 : float
        Base height, upper arm, forearm and wrist offset (mm). The defaults are the values of
        Eq. 6 and Table 1. ``L1`` and ``L2`` must be positive (at least :data:`MIN_LENGTH` and
        :data:`MIN_LINK_RATIO` of the arm's size), ``d1`` and ``L3`` non-negative, all at most
        :data:`MAX_LENGTH`.
    limits : 5 (low, high) pairs, optional
        Joint ranges (rad), from section 1.3: theta1, theta3, theta4 in [0, 2 pi], theta2 in
        [0, pi], theta5 unlimited (``-inf, inf``). Stored as a tuple of float pairs. Angles are
        compared modulo 2 pi (see :meth:`within_limits`).

    Raises
    ------
    ValueError
        For a dimension or limit that is not a finite number (inf is allowed as a limit), out of
        its range, or limits that are not 5 pairs with low <= high.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.fk([0, 0, 0, 0, 0])            # arm stretched along x, wrist offset down
    array([600.,   0., -50.,   0.,   0.])
    >>> Lynxmotion(L1=True)
    Traceback (most recent call last):
    ...
    ValueError: L1 must be a finite number (mm), got True
    """

    d1: float = 100.0
    L1: float = 300.0
    L2: float = 300.0
    L3: float = 150.0
    limits: tuple[tuple[float, float], ...] = field(default=_DEFAULT_LIMITS)

    def __post_init__(self) -> None:
        d1 = _length(self.d1, "d1", positive=False)
        L1 = _length(self.L1, "L1", positive=True)
        L2 = _length(self.L2, "L2", positive=True)
        L3 = _length(self.L3, "L3", positive=False)
        size = d1 + L1 + L2 + L3
        for name, value in (("L1", L1), ("L2", L2)):
            if value < MIN_LINK_RATIO * size:
                raise ValueError(
                    f"{name} = {value:g} mm is too short beside the arm's size d1 + L1 + L2 + L3 = "
                    f"{size:g} mm: L1 and L2 must each be at least {MIN_LINK_RATIO:g} of it, "
                    f"or the elbow angle is lost to rounding"
                )
        limits = _limits(self.limits)
        for name, value in (("d1", d1), ("L1", L1), ("L2", L2), ("L3", L3), ("limits", limits)):
            object.__setattr__(self, name, value)
        lim = np.array(limits)
        full = (lim[:, 1] - lim[:, 0]) >= _TWO_PI - ANGLE_TOL
        object.__setattr__(self, "_g", _Geometry(d1, L1, L2, L3, L1 + L2, abs(L1 - L2), REACH_RTOL * size))
        object.__setattr__(self, "_dims", (d1, L1, L2, L3))
        object.__setattr__(self, "_full", full)
        object.__setattr__(self, "_lo", np.where(full, 0.0, lim[:, 0]))
        object.__setattr__(self, "_hi", np.where(full, np.inf, lim[:, 1]))

    # private caches set in __post_init__ (not dataclass fields: equality and hashing use the fields)
    _g: _Geometry = field(init=False, repr=False, compare=False)
    _dims: tuple[float, float, float, float] = field(init=False, repr=False, compare=False)
    _full: NDArray[np.bool_] = field(init=False, repr=False, compare=False)
    _lo: Float = field(init=False, repr=False, compare=False)
    _hi: Float = field(init=False, repr=False, compare=False)

    # ------------------------------------------------------------------ description
    @property
    def dimensions(self) -> tuple[float, float, float, float]:
        """``(d1, L1, L2, L3)`` in mm.

        Examples
        --------
        >>> Lynxmotion(L3=0).dimensions
        (100.0, 300.0, 300.0, 0.0)
        """
        return (self.d1, self.L1, self.L2, self.L3)

    @overload
    def dh_table(self, symbolic: Literal[False] = ...) -> tuple[MDHRow[float], ...]: ...
    @overload
    def dh_table(self, symbolic: Literal[True]) -> tuple[MDHRow[sp.Expr], ...]: ...
    def dh_table(self, symbolic: bool = False) -> tuple[MDHRow[float], ...] | tuple[MDHRow[sp.Expr], ...]:
        r"""The rows of Table 1 (modified DH), the source of the symbolic chain.

        Parameters
        ----------
        symbolic : bool
            Rows in the symbols :data:`DIMENSIONS` and :data:`THETA` (exact, e.g. ``a = L2`` for
            joint 4), or this arm's numbers (mm, rad).

        Returns
        -------
        tuple of MDHRow
            Five rows ``(n, alpha, a, d, theta)``: ``alpha`` is :math:`\alpha_{n-1}`, ``a`` is
            :math:`a_{n-1}`, ``d`` is :math:`d_n`; ``theta`` is the joint variable
            :math:`\theta_n` (symbolic) or its constant offset, 0 rad (numeric).

        Examples
        --------
        >>> Lynxmotion().dh_table(symbolic=True)[3]
        MDHRow(n=4, alpha=0, a=L2, d=0, theta=theta4)
        >>> Lynxmotion().dh_table()[4]
        MDHRow(n=5, alpha=1.5707963267948966, a=0.0, d=150.0, theta=0.0)
        """
        if flag(symbolic, "symbolic"):
            return _symbolic_rows()
        return _table1(self.dimensions, _HALF_PI, (0.0,) * 5)

    # ------------------------------------------------------------------ forward
    def fk(self, q: ArrayLike) -> Float:
        r"""Forward kinematics: pose of the end of the chain (Eqs. 4-6).

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles theta1..theta5 (rad).

        Returns
        -------
        pose : ndarray, shape (5,) or (N, 5)
            ``[x, y, z, psi, mu]``: position of the origin of frame {5} in frame {0} (mm),
            ``psi = theta2 + theta3 + theta4`` and ``mu = theta5`` (rad, not wrapped, as Eq. 6).

        Raises
        ------
        ValueError
            If ``q`` does not have 5 entries along its last axis or is not finite.

        Notes
        -----
        The position is lambdified from the symbolic chain product, with ``modules="math"`` for
        one configuration (a few microseconds) and ``"numpy"`` for a batch.

        Examples
        --------
        >>> arm = Lynxmotion(L3=0.0)
        >>> arm.fk([0.4636, -0.3717, 0.7435, -0.3717, 0.0]).round(4).tolist()   # Table 3 -> Table 4, K0
        [500.0109, 249.9757, 100.028, 0.0001, 0.0]
        """
        one = _five(q)
        if one is not None:
            return np.array(_fk_pose("math")(*one, *self._dims))  # five floats: a float64 array
        Q = _joint_array(q, "q")
        t = Q.T
        out = np.empty(Q.shape)
        x, y, z = _fk_position("numpy")(*t, *self.dimensions)
        out[..., 0], out[..., 1], out[..., 2] = x, y, z
        out[..., 3] = t[1] + t[2] + t[3]
        out[..., 4] = t[4]
        return out

    def transforms(self, q: ArrayLike) -> Float:
        """Frame-0 transforms of the joint frames {1}..{5} (Eq. 3), for drawing and for frames.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        T : ndarray, shape (5, 4, 4) or (N, 5, 4, 4)
            ``T[..., i, :, :]`` is the pose of frame {i+1} in frame {0} (mm); ``T[..., -1, :, :]``
            is the end frame {5}.

        Raises
        ------
        ValueError
            If ``q`` does not have 5 entries along its last axis or is not finite.

        Notes
        -----
        Every entry is lambdified from the symbolic chain and written straight into one
        preallocated array, block by block (2048 configurations at a time, so that a block's
        output stays in cache): no chain of (N, 4, 4) temporaries.

        Examples
        --------
        >>> T = Lynxmotion().transforms([0, 0, 0, 0, 0])
        >>> T[:, :3, 3].round(9) + 0.0         # origins of frames 1..5
        array([[  0.,   0., 100.],
               [  0.,   0., 100.],
               [300.,   0., 100.],
               [600.,   0., 100.],
               [600.,   0., -50.]])
        """
        one = _five(q)
        if one is not None:
            return np.array(_fk_frames("math")(*one, *self.dimensions), dtype=float).reshape(5, 4, 4)
        Q = _joint_array(q, "q")
        if Q.ndim == 1:
            return self.transforms(Q[None])[0]
        frames = _fk_frames("numpy")
        n = len(Q)
        out = np.empty((n, 5, 4, 4))
        flat = out.reshape(n, 80)
        for start in range(0, n, _BLOCK):  # blocks of configurations, each vectorised
            block = flat[start : start + _BLOCK]
            for k, entry in enumerate(frames(*Q[start : start + _BLOCK].T, *self.dimensions)):
                block[:, k] = entry
        return out

    def tool_frame(self, q: ArrayLike) -> Float:
        """The end frame {5} alone, :math:`{}^0_5T` (Eq. 3): ``transforms(q)[..., -1, :, :]`` without the other four.

        Lambdified from the same symbolic chain as :meth:`transforms` (only its 16 entries of T05),
        written block by block into one preallocated array.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        T : ndarray, shape (4, 4) or (N, 4, 4)
            The pose of frame {5} in frame {0} (mm).

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> arm.tool_frame([0, 0, 0, 0, 0]).round(9) + 0.0
        array([[  1.,   0.,   0., 600.],
               [  0.,  -1.,   0.,   0.],
               [  0.,   0.,  -1., -50.],
               [  0.,   0.,   0.,   1.]])
        >>> Q = np.random.default_rng(0).uniform(-3, 3, (4, 5))
        >>> float(np.abs(arm.tool_frame(Q) - arm.transforms(Q)[:, -1]).max()) < 1e-12   # the same entries
        True
        """
        one = _five(q)
        if one is not None:
            return np.array(_fk_end_frame("math")(*one, *self.dimensions), dtype=float).reshape(4, 4)
        Q = _joint_array(q, "q")
        if Q.ndim == 1:
            return self.tool_frame(Q[None])[0]
        return _fill(_fk_end_frame("numpy"), list(Q.T), self.dimensions, (4, 4))

    def symbolic_fk(self, symbolic_dimensions: bool = False) -> sp.Matrix:
        r"""The symbolic end transform :math:`{}^0_5T` (Eq. 3) as a sympy matrix.

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols; otherwise substitute this arm's dimensions as
            exact numbers.

        Returns
        -------
        sympy.Matrix, shape (4, 4)
            In the symbols :data:`THETA` (and :data:`DIMENSIONS`), simplified with the
            sum-of-angles identities.

        Examples
        --------
        >>> T = Lynxmotion().symbolic_fk()
        >>> t1, t2, t3, t4, t5 = THETA
        >>> x_eq6 = 150 * sp.cos(t1) * (sp.sin(t2 + t3 + t4) + 2 * sp.cos(t2 + t3) + 2 * sp.cos(t2))
        >>> sp.simplify(T[0, 3] - x_eq6)
        0
        """
        return self._numbers(_symbolic_frames()[-1], flag(symbolic_dimensions, "symbolic_dimensions"))

    def symbolic_position(self, symbolic_dimensions: bool = False) -> sp.Matrix:
        r"""The position of the end of the chain: Eq. 6 for general dimensions.

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols.

        Returns
        -------
        sympy.Matrix, shape (3, 1)

        Examples
        --------
        >>> Lynxmotion().symbolic_position(symbolic_dimensions=True)[2]
        L1*sin(theta2) + L2*sin(theta2 + theta3) - L3*cos(theta2 + theta3 + theta4) + d1
        """
        position = sp.Matrix(_entries(_symbolic_frames()[-1:], 3, 3))
        return self._numbers(position, flag(symbolic_dimensions, "symbolic_dimensions"))

    def symbolic_transforms(self, symbolic_dimensions: bool = False) -> list[sp.Matrix]:
        """Symbolic frame-0 transforms of frames {1}..{5} (Eq. 3).

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols.

        Returns
        -------
        list of 5 sympy.Matrix, shape (4, 4)

        Examples
        --------
        >>> Lynxmotion().symbolic_transforms(symbolic_dimensions=True)[2][:3, 3].T
        Matrix([[L1*cos(theta1)*cos(theta2), L1*sin(theta1)*cos(theta2), L1*sin(theta2) + d1]])
        """
        keep = flag(symbolic_dimensions, "symbolic_dimensions")
        return [self._numbers(T, keep) for T in _symbolic_frames()]

    def _numbers(self, M: sp.Matrix, symbolic_dimensions: bool) -> sp.Matrix:
        if symbolic_dimensions:
            return M
        return M.subs({s: sp.nsimplify(v) for s, v in zip(DIMENSIONS, self.dimensions)})

    # ------------------------------------------------------------------ velocity kinematics
    def _batch(self, q: ArrayLike, name: str = "q") -> tuple[Float, bool]:
        Q = _joint_array(q, name)
        return (Q[None], True) if Q.ndim == 1 else (Q, False)

    def jacobian(self, q: ArrayLike) -> Float:
        r"""The analytic Jacobian :math:`J = \partial [x, y, z, \psi, \mu] / \partial q` of the pose of Eq. 6.

        Differentiated with sympy from the symbolic chain that gives :meth:`fk` (Eq. 3) and lambdified
        (cse), so the two cannot drift. :math:`J\dot q` is the rate of the pose: the velocity of the end
        of the chain (mm/s) and the rates of the pitch and roll (rad/s).

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        J : ndarray, shape (5, 5) or (N, 5, 5)
            Rows x, y, z (mm/rad), psi, mu (1); columns theta1..theta5.

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> arm.jacobian([0, 0, 0, 0, 0]) + 0.0       # stretched along x: the elbow is singular
        array([[  0., 150., 150., 150.,   0.],
               [600.,   0.,   0.,   0.,   0.],
               [  0., 600., 300.,   0.,   0.],
               [  0.,   1.,   1.,   1.,   0.],
               [  0.,   0.,   0.,   0.,   1.]])
        """
        one = _five(q)
        if one is not None:
            return np.array(_jacobian_fn("math")(*one, *self.dimensions), dtype=float).reshape(5, 5)
        Q, single = self._batch(q)
        J = _fill(_jacobian_fn("numpy"), list(Q.T), self.dimensions, (5, 5))
        return J[0] if single else J

    def jacobian_dot(self, q: ArrayLike, qd: ArrayLike) -> Float:
        r"""The time derivative :math:`\dot J = \sum_k (\partial J / \partial\theta_k)\,\dot\theta_k` along a motion.

        With it the pose acceleration is :math:`\ddot x = J\ddot q + \dot J\dot q`.

        Parameters
        ----------
        q, qd : array_like, shape (5,) or (N, 5)
            Joint angles (rad) and velocities (rad/s), the same shape.

        Returns
        -------
        Jdot : ndarray, shape (5, 5) or (N, 5, 5)
            mm/(rad s) in the position rows, 0 in the angle rows.

        Examples
        --------
        >>> arm, q, qd = Lynxmotion(), np.array([0.3, 0.8, -0.7, 0.2, 0.1]), np.array([0.2, -0.1, 0.3, 0.05, 0.4])
        >>> h = 1e-6                                   # against a central difference of J along the motion
        >>> fd = (arm.jacobian(q + h * qd) - arm.jacobian(q - h * qd)) / (2 * h)
        >>> bool(np.allclose(arm.jacobian_dot(q, qd), fd, atol=1e-6))
        True
        """
        Q, single = self._batch(q)
        V = finite_array(qd, "qd", last=5, ndim=(1, 2))
        if (V.ndim == 1) != single or (V[None] if V.ndim == 1 else V).shape != Q.shape:
            raise ValueError(f"qd must have the shape of q, {Q[0].shape if single else Q.shape}, got {V.shape}")
        V = V[None] if V.ndim == 1 else V
        with np.errstate(over="ignore", invalid="ignore"):
            Jd = _fill(_jacobian_dot_fn("numpy"), [*Q.T, *V.T], self.dimensions, (5, 5))
        if not np.isfinite(Jd).all():
            raise ValueError(
                f"qd up to {np.abs(V).max():g} rad/s makes Jdot overflow double precision "
                f"(its entries are products of mm and rad/s)"
            )
        return Jd[0] if single else Jd

    def geometric_jacobian(self, q: ArrayLike) -> Float:
        r"""The geometric Jacobian of the origin of frame {5} in frame {0} (Robotics Toolbox's ``jacob0``).

        Column :math:`i` is :math:`[z_i \times (p - o_i);\ z_i]`: ``z_i`` and ``o_i`` are the axis and
        origin of joint frame {i} (modified DH: joint i turns about z of frame {i}), ``p`` the end of
        the chain. The rows ``[v; omega]`` give the linear velocity (mm/s) and the angular velocity
        (rad/s) of frame {5}. The ``v`` rows equal the position rows of :meth:`jacobian`; the
        ``omega`` rows are not the rates of ``psi`` and ``mu`` (those are joint-defined angles).

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        J0 : ndarray, shape (6, 5) or (N, 6, 5)
            mm/rad in the ``v`` rows, 1 in the ``omega`` rows.

        Examples
        --------
        >>> Lynxmotion().geometric_jacobian([0, 0, 0, 0, 0])[3:] + 0.0      # the joint axes at home
        array([[ 0.,  0.,  0.,  0.,  1.],
               [ 0., -1., -1., -1.,  0.],
               [ 1.,  0.,  0.,  0.,  0.]])
        """
        one = _five(q)
        if one is not None:
            return np.array(_geometric_fn("math")(*one, *self.dimensions), dtype=float).reshape(6, 5)
        Q, single = self._batch(q)
        J = _fill(_geometric_fn("numpy"), list(Q.T), self.dimensions, (6, 5))
        return J[0] if single else J

    def _det_and_radial(self, q: ArrayLike) -> tuple[Float, Float, Float, bool]:
        Q, single = self._batch(q)
        det, r, _ = _fill(_det_fn("numpy"), list(Q.T), self.dimensions, (3,)).T
        return det, r, Q, single

    def _blocks(self, Q: Float) -> _rates.Blocks:
        """The scaled Jacobian of a checked batch (N, 5), split in the arm's plane (``kin._rates``)."""
        elbow = _fill(_det_fn("numpy"), list(Q.T), self.dimensions, (3,))[:, 2]
        return _rates.blocks(self.jacobian(Q), Q[:, 0], elbow, self.L1 + self.L2 + self.L3)

    def manipulability(self, q: ArrayLike) -> float | Float:
        r"""Manipulability :math:`|\det J| = L_1 L_2\,|\sin\theta_3|\,|r|` of the analytic Jacobian (mm^3).

        For a square Jacobian Yoshikawa's measure :math:`\sqrt{\det(J J^T)}` is :math:`|\det J|`, so
        the two usual definitions agree here; it is evaluated from the closed form (see
        :meth:`symbolic_jacobian_det`), which is zero exactly at the singularities and positive
        elsewhere. ``r`` is the radial distance of the end of the chain from the base axis.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        float or ndarray, shape (N,)
            mm^3 (position rows in mm/rad, angle rows dimensionless).

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> round(arm.manipulability([0.3, 0.8, -0.7, 0.2, 0.1]), 3)
        31995532.957
        >>> arm.manipulability([[0, 0, 0, 0, 0], [0, 0.9, 0.5, 0.8, 0]]).round(3)    # stretched elbow; generic
        array([       0.  , 15479348.26])
        """
        det, _, _, single = self._det_and_radial(q)
        out = np.abs(det)
        return float(out[0]) if single else out

    def singularity(self, q: ArrayLike, tol: float = SINGULAR_TOL) -> str | NDArray[np.object_] | None:
        r"""Name the singularity of a configuration, or None: where :math:`\det J = 0` (Eq. 6 differentiated).

        :math:`\det J = -L_1 L_2 \sin\theta_3\, r` (:meth:`symbolic_jacobian_det`), so the arm is singular
        exactly when the elbow is stretched (theta3 = 0), folded (theta3 = pi) or the end of the chain is
        on the base axis (r = 0; theta1 then moves nothing). These are also where IK branches merge:
        elbow up and down coincide at a stretched or folded elbow, and theta1 is free on the axis.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).
        tol : float
            The end is on the axis when :math:`|r| \le` ``tol`` (L1 + L2 + L3), the elbow is singular when
            the smallest singular value of the arm-plane block of the scaled Jacobian,
            :math:`L_1 L_2 |\sin\theta_3| / ((L_1 + L_2 + L_3)^2 \sigma_1 \sigma_2)`, is at most ``tol``
            (``kin._rates``): the two numbers :meth:`joint_rates` damps below its ``damping``. Default
            :data:`SINGULAR_TOL`.

        Returns
        -------
        str or None, or ndarray of object, shape (N,)
            One of :data:`SINGULARITIES`, two of them joined by " and " when both hold (e.g. a folded
            elbow with the end on the axis), or None.

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> arm.singularity([0.3, 0.8, -0.7, 0.2, 0.1]) is None
        True
        >>> arm.singularity([[0, 0, 0, 0, 0], [0, 0.5, np.pi, 0, 0], [1, np.pi / 2, 0, -np.pi / 2, 0]])
        array(['elbow stretched', 'elbow folded', 'elbow stretched and on the base axis'], dtype=object)
        """
        tol = positive_scalar(tol, "tol", allow_zero=True)
        Q, single = self._batch(q)
        b = self._blocks(Q)
        elbow, c3 = b.s[:, 2] <= tol, np.cos(Q[:, 2])
        flags = [elbow & (c3 > 0), elbow & (c3 <= 0), np.abs(b.radial) <= tol]
        code = flags[0] * 1 + flags[1] * 2 + flags[2] * 4  # bits of SINGULARITIES: one table lookup, no loop
        names = _SINGULARITY_NAMES[code]
        return names[0] if single else names

    def joint_rates(self, q: ArrayLike, xd: ArrayLike, damping: float = DAMPING) -> Float:
        r"""Resolved-rate motion: the joint velocities that give the pose rate ``xd``, :math:`J\dot q = \dot x`.

        Solved by the singular value decomposition of the Jacobian with its position rows divided by
        the reach :math:`\ell = L_1 + L_2 + L_3` (so every entry is dimensionless):
        :math:`\dot q = \sum_i g(\sigma_i)\,(u_i^T S\dot x)\,v_i`, with :math:`g = 1/\sigma` for
        :math:`\sigma \ge \lambda` (exact) and :math:`g = \sigma / \lambda^2` below (damped least
        squares with :math:`\lambda_i^2 = \lambda^2 - \sigma_i^2`: continuous at :math:`\lambda`, bounded
        by :math:`1/\lambda`, zero at a singularity). A rate the arm can produce at a singularity
        (``xd`` in the range of J) is still met exactly, with the least joint motion. The singular
        values are those :meth:`singularity` reads (``kin._rates``): with the default damping a
        configuration is damped exactly where :meth:`singularity` names one, and a
        :class:`kin.DampedWarning` says so whenever damping acted.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).
        xd : array_like, shape (5,) or (N, 5)
            Pose rate ``[xdot, ydot, zdot, psidot, mudot]`` (mm/s, rad/s); broadcast against ``q``.
        damping : float
            :math:`\lambda` above (dimensionless), at least :data:`SINGULAR_TOL`. Default
            :data:`DAMPING` (= :data:`SINGULAR_TOL`).

        Returns
        -------
        qd : ndarray, shape (5,) or (N, 5)
            Joint velocities (rad/s).

        Raises
        ------
        ValueError
            For shapes that do not broadcast, a damping below :data:`SINGULAR_TOL`, or rates so large
            that the joint rates overflow.

        Warns
        -----
        kin.DampedWarning
            Where a scaled singular value is below the damping: those rates are damped, not exact.

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> q = np.array([0.3, 0.8, -0.7, 0.2, 0.1])
        >>> qd = arm.joint_rates(q, [10.0, 0, 0, 0, 0])         # 10 mm/s along x, pitch and roll held
        >>> (arm.jacobian(q) @ qd).round(12) + 0.0
        array([10.,  0.,  0.,  0.,  0.])
        >>> import warnings
        >>> with warnings.catch_warnings(record=True) as caught:   # no rate moves the stretched arm along x
        ...     stretched = Lynxmotion(L3=0.0).joint_rates([0, 0, 0, 0, 0], [10.0, 0, 0, 0, 0])
        >>> stretched.round(4) + 0.0                   # damped: bounded, not 10 / 0
        array([0., 0., 0., 0., 0.])
        >>> print(caught[0].message)  # doctest: +ELLIPSIS
        joint_rates damped 1 of 1 configuration(s): ... at row 0, where the arm is elbow stretched); ...
        """
        Q = _joint_array(q, "q")
        X = finite_array(xd, "xd", last=5, ndim=(1, 2))
        lam = positive_scalar(damping, "damping")
        if lam < SINGULAR_TOL:
            raise ValueError(
                f"damping must be at least SINGULAR_TOL = {SINGULAR_TOL:g} (below it joint_rates would invert "
                f"exactly what singularity() calls singular), got {lam:g}"
            )
        try:
            shape = np.broadcast_shapes(Q.shape, X.shape)
        except ValueError:
            raise ValueError(f"q and xd must have shapes that broadcast, got {Q.shape} and {X.shape}") from None
        Q2, X2 = np.broadcast_to(Q, shape).reshape(-1, 5), np.broadcast_to(X, shape).reshape(-1, 5)
        b = self._blocks(Q2)
        with np.errstate(over="ignore", invalid="ignore"):
            qd = _rates.resolve(b, X2, self.L1 + self.L2 + self.L3, lam)
        if not np.all(np.isfinite(qd)):
            raise ValueError(
                f"xd up to {np.abs(X).max():g} (mm/s, rad/s) makes the joint rates overflow with damping {lam:g}"
            )
        sigma = _rates.smallest(b)
        damped = sigma < lam
        if damped.any():
            k = int(np.argmax(damped))
            where = self.singularity(Q2[k], tol=lam) or "below the damping in every direction"
            warnings.warn(
                f"joint_rates damped {int(damped.sum())} of {len(damped)} configuration(s): a scaled singular value "
                f"below the damping {lam:g} (the smallest, {sigma[k]:.3g}, at row {k}, where the arm is {where}); "
                f"those rates do not meet xd exactly",
                DampedWarning,
                stacklevel=2,
            )
        return qd.reshape(shape)

    def symbolic_jacobian(self, symbolic_dimensions: bool = False) -> sp.Matrix:
        r"""The analytic Jacobian of the pose of Eq. 6, :math:`\partial[x, y, z, \psi, \mu]/\partial q`, in sympy.

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols.

        Returns
        -------
        sympy.Matrix, shape (5, 5)

        Examples
        --------
        >>> J = Lynxmotion().symbolic_jacobian(symbolic_dimensions=True)
        >>> J[2, 3], J[3, :]                          # dz / d theta4; the pitch row
        (L3*sin(theta2 + theta3 + theta4), Matrix([[0, 1, 1, 1, 0]]))
        """
        return self._numbers(_symbolic_jacobian(), flag(symbolic_dimensions, "symbolic_dimensions"))

    def symbolic_jacobian_det(self, symbolic_dimensions: bool = False) -> sp.Expr:
        r"""Det J derived with sympy and factored: :math:`-L_1 L_2 \sin\theta_3\, r` (a few seconds, once).

        The Jacobian's entries are expanded with the sum-of-angles identities into polynomials in
        :math:`c_i = \cos\theta_i`, :math:`s_i = \sin\theta_i`, the determinant is factored, the
        factors :math:`c_1^2 + s_1^2` and :math:`c_2^2 + s_2^2` (both 1) dropped and the rest folded
        back into angles. The factor
        :math:`r = L_1\cos\theta_2 + L_2\cos(\theta_2+\theta_3) + L_3\sin(\theta_2+\theta_3+\theta_4)`
        is the signed radial distance of the end of the chain from the base axis; :meth:`manipulability`
        and :meth:`singularity` evaluate this closed form.

        Parameters
        ----------
        symbolic_dimensions : bool
            Keep ``d1, L1, L2, L3`` as symbols.

        Returns
        -------
        sympy.Expr

        Examples
        --------
        >>> Lynxmotion().symbolic_jacobian_det(symbolic_dimensions=True)
        L1*L2*(-L1*cos(theta2) - L2*cos(theta2 + theta3) - L3*sin(theta2 + theta3 + theta4))*sin(theta3)
        """
        det: Any = self._numbers(sp.Matrix([_det_factored()]), flag(symbolic_dimensions, "symbolic_dimensions"))
        return det[0]

    # ------------------------------------------------------------------ workspace
    @overload
    def sample_workspace(self, n: int, rng: Any = ..., return_q: Literal[False] = ...) -> Float: ...
    @overload
    def sample_workspace(self, n: int, rng: Any = ..., *, return_q: Literal[True]) -> WorkspaceSamples: ...
    def sample_workspace(self, n: int, rng: Any = None, return_q: bool = False) -> Float | WorkspaceSamples:
        """Positions of the end of the chain for ``n`` random joint vectors within the ranges.

        Parameters
        ----------
        n : int
            Number of samples, 0 <= n <= ``kin._check.MAX_SAMPLES`` (refused before any memory is
            touched above it).
        rng : int or numpy.random.Generator, optional
            Seed or generator, for reproducible clouds.
        return_q : bool
            Also return the joint samples.

        Returns
        -------
        points : ndarray, shape (n, 3)
            Positions (mm) in frame {0}.
        WorkspaceSamples
            ``(points, q)`` if ``return_q``: ``q`` of shape (n, 5) uniform in each range
            (theta5 in [-pi, pi] when unlimited).

        Examples
        --------
        >>> pts = Lynxmotion().sample_workspace(1000, rng=0)
        >>> pts.shape, bool(np.all(np.linalg.norm(pts - [0, 0, 100], axis=1) <= 750 + 1e-9))
        ((1000, 3), True)
        >>> Lynxmotion().sample_workspace(10**12)
        Traceback (most recent call last):
        ...
        ValueError: this call would need 1e+12 joint samples (n), above the limit of 1e+08 (kin._check.MAX_SAMPLES)
        """
        count = sample_budget(integer(n, "n", minimum=0), "joint samples (n)")
        generator = make_rng(rng)
        want_q = flag(return_q, "return_q")
        lim = np.array(self.limits)
        lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], -np.pi)
        hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.pi)
        q = lo + (hi - lo) * generator.random((count, 5))
        pts = self.fk(q)[:, :3]
        return WorkspaceSamples(pts, q) if want_q else pts

    def workspace_section(self, max_step: float = 0.01) -> WorkspaceSection:
        r"""The exact boundary of the workspace in the arm's vertical half-plane ``(r >= 0, z)``.

        With theta1, theta3 and theta4 turning fully, the end of the chain sweeps, for each
        shoulder angle, the annulus of radii :math:`|L_2 - L_3|` and :math:`L_2 + L_3` about the
        elbow; the elbow runs along an arc of radius :math:`L_1` about the shoulder as theta2
        runs over its range, and a point at ``-r`` is the point at ``+r`` with theta1 + pi. The
        boundary is therefore made of circular arcs: the envelopes (radii
        :math:`L_1 \pm (L_2 \pm L_3)` about the shoulder) and the annuli at the ends of the
        theta2 range. Only theta2 may be limited, to any interval. Each circle is cut where another
        crosses it and where an envelope touches an end annulus, and a piece is kept where the
        points either side of it differ in reach (``kin._section``); area and volume are exact to
        rounding, or to a relative 1e-8 of ``(L1 + L2 + L3)^2`` and ``^3`` for a section with a
        feature thinner than 1e-9 of that size.

        Parameters
        ----------
        max_step : float
            Largest angle between the points drawn along an arc (rad).

        Returns
        -------
        WorkspaceSection
            Arcs, axis segments, closed loops of points, the exact area (mm^2) and volume (mm^3).

        Raises
        ------
        ValueError
            If theta1, theta3 or theta4 is limited to less than a full turn.

        Examples
        --------
        >>> s = Lynxmotion().workspace_section()
        >>> [(a.centre, a.radius) for a in s.arcs]   # 750 mm about the shoulder, L2 + L3 about the elbow at theta2 = 0
        [((0.0, 100.0), 750.0), ((300.0, 100.0), 450.0)]
        >>> s.axis                                   # the base axis, from the top of the ball down
        (AxisSegment(start=850.0, stop=-235.41019662496848),)
        >>> round(s.volume / (4 / 3 * np.pi * 750**3), 4)   # fraction of the ball of radius L1 + L2 + L3
        0.8468
        """
        step = positive_scalar(max_step, "max_step", unit="rad")
        restricted = [k for k in (0, 2, 3) if not self._full[k]]
        if restricted:
            k = restricted[0]
            lo, hi = np.degrees(self.limits[k])
            raise ValueError(
                f"workspace_section needs full turns of theta1, theta3 and theta4 (only theta2 may be "
                f"limited); theta{k + 1} is limited to [{lo:g}, {hi:g}] deg"
            )
        if step < 1e-6:
            raise ValueError(f"max_step must be at least 1e-06 rad (a million points per radian), got {step:g}")
        return _workspace_section(self._g, self.limits[1], step)

    def workspace_volume(self) -> float:
        """The exact volume of the workspace of the end of the chain (mm^3).

        Pappus' theorem over :meth:`workspace_section`: :math:`2\\pi` times the first moment of
        the section about the base axis, integrated in closed form along its arcs.

        Returns
        -------
        float
            mm^3.

        Examples
        --------
        >>> f"{Lynxmotion().workspace_volume():.9e}"
        '1.496496135e+09'
        >>> a = Lynxmotion(L3=0.0)       # L1 = L2 = L: a quarter ball of radius 2L and half a torus-like cap
        >>> bool(np.isclose(a.workspace_volume(), 2 * np.pi * (8 / 3 + np.pi / 2) * 300.0**3, rtol=1e-14))
        True
        """
        return self._section.volume

    @cached_property
    def _section(self) -> WorkspaceSection:
        return self.workspace_section()

    def within_limits(self, q: ArrayLike) -> bool | NDArray[np.bool_]:
        """Whether joint vectors lie within the joint ranges.

        Angles are compared modulo 2 pi with a slack of :data:`ANGLE_TOL`: a servo angle of
        -30 deg is the same as 330 deg, so a range of 360 deg admits every angle and only
        theta2 in [0, pi] actually restricts the arm.

        Parameters
        ----------
        q : array_like, shape (5,) or (N, 5)
            Joint angles (rad).

        Returns
        -------
        bool or ndarray of bool, shape (N,)

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> arm.within_limits([[0, 0.5, -1, 2, 0], [0, -0.3717, 0.7435, -0.3717, 0]])
        array([ True, False])
        """
        inside = self._in_limits(_joint_array(q, "q"))
        return bool(inside) if inside.ndim == 0 else inside

    def _in_limits(self, q: Float) -> NDArray[np.bool_]:
        """:meth:`within_limits` for a checked array of shape (..., 5)."""
        lo = self._lo
        a = lo + np.mod(q - lo, _TWO_PI)  # representative in [lo, lo + 2 pi)
        ok = (a <= self._hi + ANGLE_TOL) | (a >= lo + _TWO_PI - ANGLE_TOL) | self._full
        return np.all(ok, axis=-1)

    # ------------------------------------------------------------------ inverse (poses)
    def _solve(self, P: Float, shoulder: str, elbow: str) -> tuple[Float, NDArray[np.bool_]]:
        """One branch for poses ``P`` of shape (N, 5).

        Joint angles wrapped to (-pi, pi] (NaN rows where out of reach), and whether the elbow is
        stretched or folded (both elbows coincide).
        """
        front = shoulder == "front"
        x, y, z, psi, mu = P.T
        rho = np.hypot(x, y)
        with np.errstate(over="ignore", invalid="ignore"):  # a pose far out of reach overflows, and is NaN below
            ok, t2, t3, t4, single = _plane_ik(
                _NUMPY, self._g, rho if front else -rho, z, psi, _elbow_sign(shoulder, elbow)
            )
        # on the base axis atan2(0, 0) = 0: theta1 := 0 with the front shoulder, pi with the back one
        t1 = np.arctan2(y, x) + (0.0 if front else np.pi)
        q = wrap_unchecked(np.stack([t1, t2, t3, t4, mu], axis=-1))
        return np.where(ok[:, None], q, np.nan), ok & single

    def _solve_one(self, p: Sequence[float], shoulder: str, elbow: str) -> tuple[list[float], bool] | None:
        """One branch for one pose of Python floats (the fast path); None if out of reach."""
        front = shoulder == "front"
        x, y, z, psi, mu = p
        rho = math.hypot(x, y)
        ok, t2, t3, t4, single = _plane_ik(_MATH, self._g, rho if front else -rho, z, psi, _elbow_sign(shoulder, elbow))
        if not ok:
            return None
        return [math.atan2(y, x) + (0.0 if front else math.pi), t2, t3, t4, mu], single

    def _branches(self, P: Float) -> tuple[Float, NDArray[np.bool_]]:
        """All four branches for poses ``P`` of shape (N, 5).

        Solutions (N, 4, 5) in the order of :data:`BRANCHES` (NaN rows where a branch cannot reach), and
        (N, 4) True where a branch repeats the one before it (elbow stretched or folded: "down" repeats "up").
        """
        solved = [self._solve(P, s, e) for s, e in BRANCHES]  # four branches, not a loop over poses
        S = np.stack([q for q, _ in solved], axis=1)
        dup = np.stack([single & (b % 2 == 1) for b, (_, single) in enumerate(solved)], axis=1)
        return S, dup

    def _reach_message(self, pose: ArrayLike, shoulder: str) -> str:
        """Why ``pose`` cannot be reached with the given shoulder (for Unreachable)."""
        d1, _, _, L3 = self.dimensions
        x, y, z, psi, _ = np.asarray(pose, dtype=float)
        rho = math.hypot(x, y) * (1.0 if shoulder == "front" else -1.0)
        D = math.hypot(rho - L3 * math.sin(psi), z - d1 + L3 * math.cos(psi))
        return f"pose {_fmt(pose)}: {self._reach_words(D)} ({shoulder} shoulder)"

    def _reach_words(self, D: float) -> str:
        L1, L2 = self.L1, self.L2
        if D > L1 + L2:
            return (
                f"wrist centre is {D - (L1 + L2):.6g} mm beyond the reach L1 + L2 = {L1 + L2:g} mm "
                f"of the shoulder (distance {D:.6g} mm)"
            )
        return (
            f"wrist centre is {abs(L1 - L2) - D:.6g} mm closer than |L1 - L2| = {abs(L1 - L2):g} mm "
            f"to the shoulder (distance {D:.6g} mm)"
        )

    def _one_pose(self, pose: ArrayLike, name: str = "pose") -> list[float]:
        one = _five(pose)
        if one is None:
            P = finite_array(pose, name, last=5)
            if P.ndim != 1:
                raise ValueError(f"{name} must be one pose of shape (5,), got shape {P.shape}")
            one = P.tolist()
        return one

    def ik_all(self, pose: ArrayLike) -> Float:
        """Every inverse-kinematics solution of one pose (corrected Eqs. 8-18).

        Parameters
        ----------
        pose : array_like, shape (5,)
            ``[x, y, z, psi, mu]`` (mm, rad).

        Returns
        -------
        q : ndarray, shape (k, 5), 0 <= k <= 4
            The distinct solutions in the order front/up, front/down, back/up, back/down
            (:data:`BRANCHES`), angles wrapped to (-pi, pi]. A stretched or folded elbow gives one
            solution per shoulder, not two copies. An unreachable pose gives shape (0, 5). Two
            degenerate cases have a continuum of solutions, of which one representative is
            returned: when the end of the chain is on the base axis theta1 is free (the front
            solution takes theta1 = 0, the back one theta1 = pi); when L1 = L2 and the wrist
            centre sits on the shoulder theta2 is free (theta2 = pi/2, upper arm up).

        Notes
        -----
        The two shoulders give two different *tool orientations* for the same ``psi`` (the pose
        vector is joint-defined); the four physical ways to reach one end frame come from
        :meth:`ik_frame`.

        Examples
        --------
        >>> arm = Lynxmotion(L3=0.0)
        >>> np.round(arm.ik_all([500, 250, 100, 0, 0]), 4)      # K0 of Table 2
        array([[ 0.4636,  0.3717, -0.7435,  0.3717,  0.    ],
               [ 0.4636, -0.3717,  0.7435, -0.3717,  0.    ],
               [-2.6779,  2.7698,  0.7435,  2.7698,  0.    ],
               [-2.6779, -2.7698, -0.7435, -2.7698,  0.    ]])
        """
        p = self._one_pose(pose)
        rows: list[list[float]] = []
        for shoulder in ("front", "back"):
            up = self._solve_one(p, shoulder, "up")
            if up is None:
                continue
            rows.append(up[0])
            if not up[1]:  # elbow neither stretched nor folded: the other elbow is a second solution
                down = self._solve_one(p, shoulder, "down")
                if down is not None:
                    rows.append(down[0])
        return _wrapped(rows)

    def ik(
        self,
        pose: ArrayLike,
        elbow: Elbow = "up",
        shoulder: Shoulder = "front",
        *,
        near: ArrayLike | None = None,
        limits: bool = False,
    ) -> Float:
        """One inverse-kinematics solution per pose, vectorised over a batch (corrected Eqs. 8-18).

        Parameters
        ----------
        pose : array_like, shape (5,) or (N, 5)
            ``[x, y, z, psi, mu]`` (mm, rad).
        elbow : {"up", "down"}
            "up": the elbow above the line from shoulder to wrist centre (theta3 <= 0 with the
            front shoulder); "down": below it, the branch of the report's Eq. 19 and Table 3.
        shoulder : {"front", "back"}
            "front": theta1 = atan2(y, x); "back": theta1 + pi, reaching over the back.
        near : array_like, shape (5,) or (N, 5), optional
            Previous joint vector(s). If given, the solution nearest to it (sum of squared
            wrapped angle differences) is returned instead of the named branch, with each angle
            the representative nearest to ``near`` so that a path has no 2 pi jumps. Angles up to
            :data:`MAX_NEAR_ANGLE` in size (theta5: :data:`MAX_NEAR_ROLL`).
        limits : bool
            Only accept solutions within the joint ranges: the named branch if it is within
            them, otherwise the first of :data:`BRANCHES` that is (with ``near``: the nearest
            one within them).

        Returns
        -------
        q : ndarray, shape (5,) or (N, 5)
            Joint angles (rad), wrapped to (-pi, pi] unless ``near`` is given. For a batch, rows
            that cannot be solved are NaN.

        Raises
        ------
        kin.Unreachable
            For a single pose that cannot be reached (the message says by how many mm), or has no
            solution within the joint ranges.
        ValueError
            For NaN, inf, a wrong shape, an unknown branch name or a ``near`` beyond
            :data:`MAX_NEAR_ANGLE` (theta5: :data:`MAX_NEAR_ROLL`).

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> q = arm.ik([400, 100, 250, 0.3, 0.1])
        >>> bool(np.allclose(arm.fk(q), [400, 100, 250, 0.3, 0.1], atol=1e-9))
        True
        >>> arm.ik([900, 0, 100, 0, 0])
        Traceback (most recent call last):
        ...
        kin.errors.Unreachable: pose [900, 0, 100, 0, 0]: wrist centre is 312.414 mm beyond the reach ... 600 mm ...
        """
        elbow_ = option(elbow, "elbow", ("up", "down"))
        shoulder_ = option(shoulder, "shoulder", ("front", "back"))
        with_limits = flag(limits, "limits")
        if near is None and not with_limits:
            one = _five(pose)
            if one is not None:  # one pose, one named branch: the scalar kernel
                solved = self._solve_one(one, shoulder_, elbow_)
                if solved is None:
                    raise Unreachable(self._reach_message(one, shoulder_))
                return _wrapped([solved[0]])[0]
        P = finite_array(pose, "pose", last=5, ndim=(1, 2))
        single = P.ndim == 1
        P2 = P[None] if single else P
        if near is None and not with_limits:  # one named branch: solve only that one
            q, _ = self._solve(P2, shoulder_, elbow_)
            if single and np.isnan(q[0, 0]):
                raise Unreachable(self._reach_message(P, shoulder_))
            return q[0] if single else q
        S, _ = self._branches(P2)
        valid = ~np.isnan(S[..., 0])
        if with_limits:
            valid &= self._in_limits(np.nan_to_num(S))
        first = BRANCHES.index((shoulder_, elbow_))
        if near is not None:
            q0 = _near(near, "near", (1, 2))
            q0 = np.broadcast_to(q0, P2.shape) if q0.ndim == 1 else q0
            if q0.shape != P2.shape:
                raise ValueError(f"near must have shape (5,) or {P2.shape}, got {q0.shape}")
            diff = wrap_unchecked(S - q0[:, None, :])
            pick = np.argmin(np.where(valid, np.sum(diff**2, axis=-1), np.inf), axis=1)
            q = q0 + np.take_along_axis(diff, pick[:, None, None], axis=1)[:, 0]
        else:
            order = np.array([first] + [b for b in range(4) if b != first])  # named branch first
            pick = order[np.argmax(valid[:, order], axis=1)]
            q = np.take_along_axis(S, pick[:, None, None], axis=1)[:, 0]
        found = valid[np.arange(len(P2)), pick]
        q = np.where(found[:, None], q, np.nan)
        if single:
            if not found[0]:
                raise Unreachable(self._why_not(P, shoulder_, with_limits, S[0]))
            return q[0]
        return q

    def _why_not(self, pose: Float, shoulder: str, limits: bool, solutions: Float) -> str:
        reachable = ~np.isnan(solutions[:, 0])
        if limits and reachable.any():
            deg = np.degrees(self.limits[1])
            t2 = ", ".join(f"{a:.4f}" for a in solutions[reachable, 1])
            return (
                f"pose {_fmt(pose)} is reachable but no solution lies within the joint ranges "
                f"(theta2 in [{deg[0]:g}, {deg[1]:g}] deg; the solutions have theta2 = {t2} rad)"
            )
        return self._reach_message(pose, shoulder)

    def ik_path(
        self, poses: ArrayLike, q0: ArrayLike | None = None, *, elbow: Elbow = "up", shoulder: Shoulder = "front"
    ) -> Float:
        """Inverse kinematics along a path, keeping one branch without jumps.

        Each reachable sample takes the solution nearest to the one chosen at the reachable
        sample before it (the rule of ``ik(..., near=...)``), starting from the solution nearest
        to ``q0`` or, without ``q0``, from the named branch (or, if it does not reach the first
        reachable sample, the first of :data:`BRANCHES` that does). Samples that no branch
        reaches are NaN rows and are stepped over: the branch is carried across the gap. The
        sequential choice is computed without a loop over the samples: the per-step "nearest
        successor" maps on the four branches are composed with a parallel prefix scan
        (Hillis-Steele, log2 N numpy steps).

        Parameters
        ----------
        poses : array_like, shape (N, 5)
            Poses along the path (mm, rad).
        q0 : array_like, shape (5,), optional
            Joint vector the path starts from, angles up to :data:`MAX_NEAR_ANGLE` in size (theta5:
            :data:`MAX_NEAR_ROLL`).
        elbow, shoulder : str
            Starting branch when ``q0`` is not given.

        Returns
        -------
        q : ndarray, shape (N, 5)
            Joint angles (rad), continuous along the path: between reachable neighbours every
            joint moves by its wrapped difference (at most pi), never by a 2 pi jump. With
            ``q0`` the first reachable row is the representative nearest to ``q0``.

        Examples
        --------
        >>> arm = Lynxmotion()
        >>> line = np.linspace([-300, 0, 300, 0, 0], [300, 0, 300, 0, 0], 7)   # over the base axis
        >>> q = arm.ik_path(line)
        >>> bool(np.allclose(arm.fk(q)[:, :3], line[:, :3], atol=1e-9)), float(np.ptp(q[:, 0]))   # theta1 stays
        (True, 0.0)
        >>> arm.ik(line)[:, 0].round(4)          # sample by sample, the front shoulder swings round by pi
        array([3.1416, 3.1416, 3.1416, 0.    , 0.    , 0.    , 0.    ])
        """
        elbow_ = option(elbow, "elbow", ("up", "down"))
        shoulder_ = option(shoulder, "shoulder", ("front", "back"))
        P = finite_array(poses, "poses", last=5, ndim=(2,))
        start_q = None if q0 is None else _near(q0, "q0", (1,))
        out = np.full(P.shape, np.nan)
        S, _ = self._branches(P)
        valid = ~np.isnan(S[..., 0])
        reach = np.flatnonzero(valid.any(axis=1))  # samples that some branch reaches
        if len(reach) == 0:
            return out
        S, valid = S[reach], valid[reach]
        S = self._carry_theta1_on_axis(P[reach], S, valid, None if start_q is None else float(start_q[0]))
        if start_q is None:
            named = BRANCHES.index((shoulder_, elbow_))
            start = named if valid[0, named] else int(np.argmax(valid[0]))
        else:
            start = int(np.argmin(np.where(valid[0], np.sum(wrap_unchecked(S[0] - start_q) ** 2, axis=-1), np.inf)))
        # maps[i, a]: the branch at reachable sample i+1 nearest to branch a at sample i (only valid branches;
        # from an invalid a the entry is never used, as the scan only ever visits valid branches)
        step = np.empty((len(S) - 1, 4, 4))
        for a in range(4):  # the 16 pairs of branches, each over all samples: (M, 5) temporaries, not (M, 4, 4, 5)
            for b in range(4):
                cost = np.sum(wrap_unchecked(S[:-1, a] - S[1:, b]) ** 2, axis=-1)
                step[:, a, b] = np.where(valid[1:, b], np.nan_to_num(cost, nan=np.inf), np.inf)
        maps = np.argmin(step, axis=2)
        offset = 1
        while offset < len(maps):  # Hillis-Steele scan: maps[i] <- maps[i] o maps[i - offset]
            maps = np.concatenate([maps[:offset], np.take_along_axis(maps[offset:], maps[:-offset], axis=1)])
            offset *= 2
        branch = np.concatenate([[start], maps[:, start]])
        Q = S[np.arange(len(reach)), branch]
        # unwrap: each joint moves by its wrapped difference (the rule of ik(near=...), -pi counted as +pi), from
        # the representative nearest to q0; then each row is its own solution plus whole turns (no drift)
        first = Q[0] if start_q is None else start_q + wrap_unchecked(Q[0] - start_q)
        moved = first + np.concatenate([np.zeros((1, 5)), np.cumsum(wrap_unchecked(np.diff(Q, axis=0)), axis=0)])
        out[reach] = Q + _TWO_PI * np.round((moved - Q) / _TWO_PI)
        return out

    def _carry_theta1_on_axis(self, P: Float, S: Float, valid: NDArray[np.bool_], theta1_0: float | None) -> Float:
        """Branches ``S`` (M, 4, 5) of the reachable samples ``P`` (M, 5), with theta1 carried over the base axis.

        Where the end of the chain is on the base axis (within the reach tolerance) theta1 moves nothing, and
        ``atan2(0, 0) = 0`` would swing the arm round there by up to pi/2 in one sample. Such a sample takes
        the theta1 of the sample before it (after it, at the start of a path; a path all on the axis keeps that
        of its first sample), front and back shoulder alike:
        the other joints do not depend on theta1 there, so every sample is still solved exactly. With a
        starting joint vector, the samples on the axis at the start keep its theta1 (``theta1_0``).
        """
        free = np.hypot(P[:, 0], P[:, 1]) <= self._g.tol
        if not free.any():
            return S
        k = np.arange(len(P))
        before = np.maximum.accumulate(np.where(free, -1, k))
        after = np.minimum.accumulate(np.where(free, len(P), k)[::-1])[::-1]
        # a path all on the axis keeps the theta1 of its first sample
        src = np.where(before >= 0, before, np.where(after < len(P), after, 0))[free]
        front = np.arctan2(P[src, 1], P[src, 0])
        theta1 = wrap_unchecked(np.stack([front, front, front + np.pi, front + np.pi], axis=1))
        if theta1_0 is not None:  # on the axis any theta1 reaches the pose, with either shoulder's other joints
            theta1 = np.where((before[free] < 0)[:, None], wrap_unchecked(np.array(theta1_0)), theta1)
        S = S.copy()
        S[free, :, 0] = np.where(valid[free], theta1, np.nan)
        return S

    # ------------------------------------------------------------------ inverse (frames)
    def _frames_in(self, T: ArrayLike) -> Float:
        """``T`` as an array (4, 4) or (N, 4, 4) of checked rigid transforms (RIGID_TOL)."""
        if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64 and _rigid_one(T.tolist()):
            return T  # one frame that passes: checked on Python floats (a frame that fails gets the full message)
        F = finite_array(T, "T", ndim=(2, 3))
        if F.shape[-2:] != (4, 4):
            raise ValueError(
                f"T must be a 4 x 4 homogeneous transform or a stack of them (N, 4, 4), got shape {F.shape}"
            )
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

    def _frame_solutions(self, F: Float) -> tuple[Float, Float, Float]:
        """Solutions of checked frames, their out-of-plane angle and wrist-centre distance.

        Solutions (N, 4, 5) in :data:`BRANCHES` order (NaN where a branch does not reach the frame or
        repeats the one before it), the out-of-plane angle (N,) (rad) and the wrist-centre distance (N,).
        """
        g = self._g
        phi, psi, mu, u_end, out = _frame_plane(
            _NUMPY,
            g.tol,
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
        in_plane = out <= _PLANE_SINE
        S = np.full((len(F), 4, 5), np.nan)
        for b, (shoulder, elbow) in enumerate(BRANCHES):
            with np.errstate(over="ignore", invalid="ignore"):  # a frame far out of reach overflows: NaN below
                ok, q = _frame_branch(_NUMPY, g, phi, psi, mu, u_end, F[:, 2, 3], shoulder, elbow)
            S[:, b] = np.where((in_plane & ok)[:, None], wrap_unchecked(np.stack(q, axis=-1)), np.nan)
        # residual check before returning: every solution must reproduce its frame
        flat = S.reshape(-1, 5)
        has = np.flatnonzero(~np.isnan(flat[:, 0]))
        if len(has):
            end = np.stack(np.broadcast_arrays(*_fk_end_frame("numpy")(*flat[has].T, *self.dimensions)), axis=-1)
            flat[has[self._misses(end, np.repeat(F.reshape(-1, 16), 4, axis=0)[has])]] = np.nan
        wrist = F[:, :3, 3] - g.L3 * F[:, :3, 2] - [0.0, 0.0, g.d1]
        return S, np.arcsin(np.minimum(out, 1.0)), np.hypot(np.hypot(wrist[:, 0], wrist[:, 1]), wrist[:, 2])

    def _frame_solutions_one(self, F: Float) -> tuple[Float, float, float]:
        """:meth:`_frame_solutions` for one checked frame (4, 4), on Python floats: solutions (k, 5)."""
        g = self._g
        (r00, r01, r02, px), (r10, r11, r12, py), (r20, r21, r22, pz), _ = F.tolist()
        phi, psi, mu, u_end, out = _frame_plane(_MATH, g.tol, px, py, r02, r12, r22, r00, r01, r10, r11)
        rows: list[list[float]] = []
        if out <= _PLANE_SINE:
            fk, dims = _fk_end_frame("math"), self.dimensions
            position, rotation = RESIDUAL_FACTOR * g.tol, RESIDUAL_FACTOR * (PLANE_TOL + RIGID_TOL)
            for shoulder, elbow in BRANCHES:
                ok, q = _frame_branch(_MATH, g, phi, psi, mu, u_end, pz, shoulder, elbow)
                if not ok:
                    continue
                q = [_wrap_one(v) for v in q]
                # the residual check of _misses, on Python floats: the solution must reproduce the frame
                e00, e01, e02, e03, e10, e11, e12, e13, e20, e21, e22, e23, *_ = fk(*q, *dims)
                if (
                    max(abs(e03 - px), abs(e13 - py), abs(e23 - pz)) <= position
                    and max(
                        abs(e00 - r00),
                        abs(e01 - r01),
                        abs(e02 - r02),
                        abs(e10 - r10),
                        abs(e11 - r11),
                        abs(e12 - r12),
                        abs(e20 - r20),
                        abs(e21 - r21),
                        abs(e22 - r22),
                    )
                    <= rotation
                ):
                    rows.append(q)
        S = np.array(rows, dtype=float).reshape(len(rows), 5)
        wrist = math.dist((px - g.L3 * r02, py - g.L3 * r12, pz - g.L3 * r22), (0.0, 0.0, g.d1))
        return S, math.asin(min(out, 1.0)), wrist

    def _misses(self, end: Float, target: Float) -> NDArray[np.bool_]:
        """Rows of end frames (m, 16) that do not reproduce their target frames (see RESIDUAL_FACTOR)."""
        err = np.abs(end - target)
        return (err[:, _POSITION].max(axis=1) > RESIDUAL_FACTOR * self._g.tol) | (
            err[:, _ROTATION].max(axis=1) > RESIDUAL_FACTOR * (PLANE_TOL + RIGID_TOL)
        )

    def ik_frame(self, T: ArrayLike, *, strict: bool = False) -> Float:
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
        F = self._frames_in(T)
        want_strict = flag(strict, "strict")
        if F.ndim == 2:
            S1, angle1, D1 = self._frame_solutions_one(F)
            if want_strict and len(S1) == 0:
                raise Unreachable(self._frame_message("frame T", angle1, D1))
            return S1
        S, angle, D = self._frame_solutions(F)
        found = (~np.isnan(S[..., 0])).any(axis=1)
        if want_strict and not found.all():
            k = int(np.argmin(found))
            raise Unreachable(self._frame_message(f"frame T[{k}]", float(angle[k]), float(D[k])))
        return S

    def _frame_message(self, where: str, angle: float, D: float) -> str:
        if angle > PLANE_TOL:
            return (
                f"{where}: its tool axis (z of frame {{5}}) leaves the arm's vertical plane by "
                f"{math.degrees(angle):.6g} deg; a 5-DOF arm keeps the tool axis in the plane through the base "
                f"axis and the end of the chain (tolerance {PLANE_TOL:g} rad), so no joint vector takes this "
                f"orientation"
            )
        return f"{where}: its {self._reach_words(D)}"

    def pose_of_frame(self, T: ArrayLike) -> Float:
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
        F = self._frames_in(T)
        tol = self._g.tol
        if F.ndim == 2:
            (r00, r01, r02, px), (r10, r11, r12, py), (_, _, r22, pz), _ = F.tolist()
            _, psi1, mu1, _, out1 = _frame_plane(_MATH, tol, px, py, r02, r12, r22, r00, r01, r10, r11)
            if out1 > _PLANE_SINE:
                raise Unreachable(
                    self._frame_message("frame T", math.asin(min(out1, 1.0)), 0.0) + "; no pose vector describes it"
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
