"""The arm's model: Table 1 (the MDH rows), the joint and dimension symbols, the branches and the tolerances.

Every other module of :mod:`kin.lynx` takes its constants and shared types from here.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, Generic, Literal, NamedTuple, TypeVar

import numpy as np
import sympy as sp
from numpy.typing import NDArray

from .._norm import norm_array, norm_one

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
#: ``3 eps / 1e-9 = 6.7e-7`` (the condition number times rounding; the largest singular value is at most the
#: Frobenius norm: each joint's column moves the end by at most the reach, and psi and mu add 4, so below 3).
SINGULAR_TOL = 1e-9
#: Default damping of :meth:`Lynxmotion.joint_rates`: the singularity threshold itself, and its smallest value (a
#: smaller one would invert exactly what :meth:`Lynxmotion.singularity` calls singular).
DAMPING = SINGULAR_TOL
#: The names :meth:`Lynxmotion.singularity` gives, in the order it joins them.
SINGULARITIES = ("elbow stretched", "elbow folded", "on the base axis")

#: The residual check of ik_frame accepts a solution whose end frame is within this many times the reach
#: tolerance (position) and PLANE_TOL + RIGID_TOL (rotation entries) of the requested frame.
RESIDUAL_FACTOR = 4.0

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


def _table1(dims: Sequence[Any], right_angle: Any, joints: Sequence[Any]) -> tuple[MDHRow[Any], ...]:
    """Rows of Table 1 for the given dimension values (symbols or numbers) and joint entries."""
    d1, L1, L2, L3 = dims
    zero = joints[0] * 0  # 0 of the same kind: sympy Integer or float
    rows = [(zero, zero, d1), (right_angle, zero, zero), (zero, L1, zero), (zero, L2, zero), (right_angle, zero, L3)]
    return tuple(MDHRow(n, alpha, a, d, theta) for n, ((alpha, a, d), theta) in enumerate(zip(rows, joints), 1))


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


_NUMPY = _Ops(norm_array, np.sin, np.cos, np.sqrt, np.arctan2, np.where, np.maximum, np.minimum, np.abs)
_MATH = _Ops(norm_one, math.sin, math.cos, math.sqrt, math.atan2, _pick, max, min, abs)
