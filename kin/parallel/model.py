"""The 3-RRR robot's model: modes, base angles, limits and tolerances, and one leg in numpy or in floats."""

from __future__ import annotations

import math
from collections.abc import Callable
from itertools import product
from typing import Any, Literal, NamedTuple, cast

import numpy as np
from numpy.typing import NDArray

from .._check import finite_array
from .._norm import norm_array, norm_one

Float = NDArray[np.float64]

#: A working mode: one elbow sign per leg.
Mode = Literal["+++", "++-", "+-+", "+--", "-++", "-+-", "--+", "---"]

#: The eight working modes, one elbow sign per leg, in the row order of :meth:`Planar3RRR.ik_all`.
MODES: tuple[Mode, ...] = cast("tuple[Mode, ...]", tuple("".join(s) for s in product("+-", repeat=3)))

#: Angular positions of the joints on the base and platform circles (rad): 90, 210, 330 deg.
PHI = np.radians([90.0, 210.0, 330.0])
PHI.flags.writeable = False

#: Supported lengths (mm): squared lengths (mm^2, e.g. workspace areas) stay representable.
LENGTH_RANGE = (1e-100, 1e100)

#: Largest ratio between the largest and the smallest of S_A, L, R, r: beyond it rounding in the
#: larger lengths would swamp the smaller ones.
MAX_ASPECT = 1e6

#: A leg reaches a point within this (relative to S_A + L) beyond full stretch or fold.
REACH_TOL = 1e-12

#: Direct kinematics: each returned pose closes every leg to this, relative to S_A + L.
FK_RESIDUAL_TOL = 1e-12

#: Direct kinematics: roots ``z`` of the univariate with ``| |z| - 1 | <`` this are candidate orientations.
FK_UNIT_CIRCLE_TOL = 1e-3

#: Direct kinematics: the univariate vanishes identically when its coefficients are below this,
#: relative to the size of the terms that cancel in it.
FK_ZERO_TOL = 1e-12

#: Direct kinematics: the linear step is rank-deficient when ``|det|`` is below this relative to
#: its largest squared row (at least ``(2 L)^2``), and a side of the elbow triangle matches the
#: platform's when it agrees to this relative to the platform side; circle intersections then give
#: the candidates. Also the tolerance (rad, and relative) for a pose to belong to a self-motion.
FK_RANK_TOL = 1e-6

#: Direct kinematics: poses closer than this (relative to the largest dimension, and in rad) are one.
FK_SAME_POSE_TOL = 1e-9

#: Direct kinematics: at most this many Newton steps polish each candidate.
FK_NEWTON_STEPS = 8

#: :meth:`Planar3RRR.jacobians`: theta must close every leg to this, relative to S_A + L.
CONSISTENCY_TOL = 1e-6

_U = np.exp(1j * PHI)  # directions of the platform joints from {C}, as complex numbers
_SIGNS: dict[str, tuple[float, float, float]] = {
    m: (1.0 if m[0] == "+" else -1.0, 1.0 if m[1] == "+" else -1.0, 1.0 if m[2] == "+" else -1.0) for m in MODES
}
_MODE_COLUMNS = np.array([[0 if c == "+" else 1 for c in m] for m in MODES])
_PAIRS = tuple((i, j, complex(_U[i] - _U[j])) for i, j in ((0, 1), (1, 2), (0, 2)))  # pairs of legs
_FFT_SAMPLES = 8  # > 2 * 3: the univariate is a trigonometric polynomial of degree 3
_SAMPLES = np.exp(2j * np.pi * np.arange(_FFT_SAMPLES) / _FFT_SAMPLES)
_CONVERGED = 4 * np.finfo(float).eps  # Newton stops when every leg closes to this (scaled units)
_INT_LIMIT = 2**1000


# ------------------------------------------------------------------------------------------ one leg, two backends
class _Ops(NamedTuple):
    """The few elementary functions the leg formulas use, for floats (math) or arrays (numpy)."""

    cos: Callable[[Any], Any]
    sin: Callable[[Any], Any]
    hypot: Callable[[Any, Any], Any]
    atan2: Callable[[Any, Any], Any]
    sqrt: Callable[[Any], Any]
    clip: Callable[[Any, float, float], Any]
    select: Callable[[Any, Any, Any], Any]


# hypot as sqrt(x x + y y) on both paths: one pose and a batch decide a leg's reach on the same bits
_MATH = _Ops(
    math.cos,
    math.sin,
    norm_one,
    math.atan2,
    math.sqrt,
    lambda v, lo, hi: min(max(v, lo), hi),
    lambda c, a, b: a if c else b,
)
_NUMPY = _Ops(
    np.cos, np.sin, norm_array, np.arctan2, np.sqrt, lambda v, lo, hi: np.minimum(np.maximum(v, lo), hi), np.where
)


class _Geometry(NamedTuple):
    """The robot's constants as Python floats (the scalar path runs on them)."""

    SA: float
    L: float
    r: float
    bx: tuple[float, float, float]
    by: tuple[float, float, float]
    phi: tuple[float, float, float]
    reach: float  # S_A + L
    fold: float  # |S_A - L|
    tol: float  # REACH_TOL * (S_A + L)


class _Leg(NamedTuple):
    """The length of the leg vector ``d = P_i - B_i`` and the two parts of the elbow direction."""

    n: Any
    kx: Any  # d/|d| scaled by 2 S_A m cos(beta)
    ky: Any
    sx: Any  # d/|d| scaled by 2 S_A m sin(beta)
    sy: Any


def _leg_vector(ops: _Ops, g: _Geometry, i: int, x: Any, y: Any, alpha: Any) -> tuple[Any, Any]:
    """``d_i = P_i - B_i`` (mm) for leg i: Eq. 34 and Eq. 39, corrected (the geometry of Appendix F)."""
    return x + (g.r * ops.cos(alpha + g.phi[i]) - g.bx[i]), y + (g.r * ops.sin(alpha + g.phi[i]) - g.by[i])


def _leg(ops: _Ops, g: _Geometry, i: int, x: Any, y: Any, alpha: Any) -> _Leg:
    r"""Both elbow solutions of leg i, shared by the scalar and the vector paths.

    The leg closes when :math:`|d_i - S_A(\cos\theta, \sin\theta)| = L` (Eq. 41; squared, Eq. 42), that is
    :math:`e_1 \sin\theta + e_2 \cos\theta + e_3 = 0` (Eq. 44) with :math:`e_1 = -2 d_y S_A`,
    :math:`e_2 = -2 d_x S_A`, :math:`e_3 = |d_i|^2 + S_A^2 - L^2` (Eq. 43). Its two roots are the direction
    of ``d_i`` turned by the angle beta at ``B_i`` (the law of cosines, :math:`\cos\beta = e_3 / (2 S_A |d_i|)`),
    which enters as ``2 S_A m (cos beta, sin beta)``: ``k`` is :math:`e_3` and ``s`` is
    :math:`\sqrt{e_1^2 + e_2^2 - e_3^2}`, the root of Eq. 47 corrected (it prints :math:`+ e_3^2`), in factored
    form (accurate at full stretch and fold); ``m`` is ``|d_i|`` clipped to the reachable range, so that
    unreachable legs (masked by the callers) neither overflow nor take a square root of a negative.
    """
    dx, dy = _leg_vector(ops, g, i, x, y, alpha)
    n = ops.hypot(dx, dy)
    a, c = g.SA, g.L
    m = ops.clip(n, g.fold, g.reach)
    k = (a - c) * (a + c) + m * m  # Eq. 43: e3 = |d|^2 + S_A^2 - L^2 (= 2 S_A m cos beta)
    # Eq. 47, corrected: sqrt(e1^2 + e2^2 - e3^2) = 2 S_A m sin beta, as the product of its factors
    s = ops.sqrt(ops.clip((c - a + m) * (c + a - m), 0.0, math.inf)) * ops.sqrt(
        ops.clip((a + m - c) * (a + m + c), 0.0, math.inf)
    )
    safe = ops.select(n > 0.0, n, 1.0)  # unit direction (no overflow far out); (0, 0) when P_i = B_i: then
    ux, uy = dx / safe, dy / safe  # every theta_i closes the leg, and 0 is returned
    return _Leg(n, ux * k, uy * k, ux * s, uy * s)


def _theta(ops: _Ops, leg: _Leg, sign: float) -> Any:
    """The actuated angle of one elbow sign, in (-pi, pi]: the leg direction turned by sign * beta.

    Eq. 40, corrected: theta_i is not the direction of the leg vector but that direction turned by
    ``+-beta_i``, the two roots of Eq. 44. They come out of one ``atan2``: the tangent half-angle of Eq. 45
    and the quadratic of Eq. 46 are not needed (its root, Eq. 47, divides by ``e3 - e2``, zero when
    theta = pi is a root).
    """
    t = ops.atan2(leg.ky + sign * leg.sx, leg.kx - sign * leg.sy)  # Eq. 44: the root of this elbow sign
    return ops.select(t <= -math.pi, t + 2.0 * math.pi, t)  # -pi (from -0.0 or a tiny negative y) is pi


def _reaches(g: _Geometry, n: Any) -> Any:
    """Whether a leg of length ``n`` (mm) can be closed: ``|S_A - L| <= n <= S_A + L`` (within the tolerance)."""
    return (n <= g.reach + g.tol) & (n >= g.fold - g.tol)


def _as_float(value: Any) -> float | None:
    """``value`` as a float if it is a plain finite real number, else None (the full checks then run)."""
    kind = type(value)
    if (kind is float or kind is np.float64) and math.isfinite(value):
        return value
    if kind is int and -_INT_LIMIT < value < _INT_LIMIT:
        return float(value)
    return None


def _check_mode(mode: Any) -> tuple[float, float, float]:
    """The elbow signs of a working mode, or a ValueError naming the modes."""
    signs = _SIGNS.get(mode) if isinstance(mode, str) else None
    if signs is None:
        text = repr(mode)
        text = text if len(text) <= 60 else text[:57] + "..."
        raise ValueError(f"mode must be one of {', '.join(map(repr, MODES))}; got {text}")
    return signs


def _angles3(theta: Any) -> Float:
    """Actuated angles (3,) checked as :func:`kin._check.finite_array` does (fast for a finite float array)."""
    if type(theta) is np.ndarray and theta.shape == (3,) and theta.dtype == np.float64 and np.isfinite(theta).all():
        return theta
    return finite_array(theta, "theta", last=3, ndim=(1,))
