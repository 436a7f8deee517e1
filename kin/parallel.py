r"""The planar 3-RRR parallel robot of Part II: IK, DK, exact workspace, singularities.

Geometry (as in the report's code, Appendix F; its Eqs. 35-40 differ, see :mod:`kin.report`)
---------------------------------------------------------------------------------------------
* Base frame {B} at the centre of the base triangle; base joints
  ``B_i = R (cos phi_i, sin phi_i)`` with ``phi_i = 90, 210, 330 deg`` (:data:`PHI`).
* Platform frame {C} at ``(X_c, Y_c)``, turned by ``alpha`` (Eq. 33); platform joints
  ``P_i = C + r (cos(alpha + phi_i), sin(alpha + phi_i))``.
* Leg i: the actuated link ``S_A`` from ``B_i`` at the angle ``theta_i`` (measured from the x
  axis of {B}) to the elbow ``E_i``, then the passive link ``L`` from ``E_i`` to ``P_i``, at the
  angle ``psi_i`` (Eq. 41).

Lengths in mm, angles in rad. Each leg has two elbow positions, so a pose has up to 2**3 = 8
*working modes* (:data:`MODES`), named by one sign per leg: ``"+"`` puts the elbow
counter-clockwise of the line from ``B_i`` to ``P_i``, ``"-"`` clockwise.

Tolerances
----------
Every tolerance is a named constant below, relative to a length of the robot (so that a robot
scaled by any factor in the supported range behaves the same): :data:`REACH_TOL`,
:data:`FK_RESIDUAL_TOL`, :data:`FK_UNIT_CIRCLE_TOL`, :data:`FK_ZERO_TOL`, :data:`FK_RANK_TOL`,
:data:`FK_SAME_POSE_TOL`, :data:`CONSISTENCY_TOL`. The supported dimensions are
:data:`LENGTH_RANGE` with a spread of at most :data:`MAX_ASPECT`.
"""

from __future__ import annotations

import cmath
import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from itertools import product
from typing import Any, Literal, NamedTuple, cast, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _annulus
from ._check import finite_array, finite_scalar, positive_scalar, sample_budget
from .angles import wrap_unchecked
from .errors import SelfMotion, Unreachable

__all__ = [
    "CONSISTENCY_TOL",
    "FK_NEWTON_STEPS",
    "FK_RANK_TOL",
    "FK_RESIDUAL_TOL",
    "FK_SAME_POSE_TOL",
    "FK_UNIT_CIRCLE_TOL",
    "FK_ZERO_TOL",
    "LENGTH_RANGE",
    "MAX_ASPECT",
    "MODES",
    "PHI",
    "REACH_TOL",
    "Mode",
    "Planar3RRR",
]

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


_MATH = _Ops(
    math.cos,
    math.sin,
    math.hypot,
    math.atan2,
    math.sqrt,
    lambda v, lo, hi: min(max(v, lo), hi),
    lambda c, a, b: a if c else b,
)
_NUMPY = _Ops(
    np.cos, np.sin, np.hypot, np.arctan2, np.sqrt, lambda v, lo, hi: np.minimum(np.maximum(v, lo), hi), np.where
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
    """``d_i = P_i - B_i`` (mm) for leg i (the corrected Eq. 39)."""
    return x + (g.r * ops.cos(alpha + g.phi[i]) - g.bx[i]), y + (g.r * ops.sin(alpha + g.phi[i]) - g.by[i])


def _leg(ops: _Ops, g: _Geometry, i: int, x: Any, y: Any, alpha: Any) -> _Leg:
    """Both elbow solutions of leg i, shared by the scalar and the vector paths.

    The angle beta at ``B_i`` between the leg vector and ``S_A`` (law of cosines, Eqs. 42-47
    corrected) enters as ``2 S_A m (cos beta, sin beta)`` with the sine in factored form (accurate
    at full stretch and fold); ``m`` is ``|d_i|`` clipped to the reachable range, so that
    unreachable legs (masked by the callers) neither overflow nor take a square root of a negative.
    """
    dx, dy = _leg_vector(ops, g, i, x, y, alpha)
    n = ops.hypot(dx, dy)
    a, c = g.SA, g.L
    m = ops.clip(n, g.fold, g.reach)
    k = (a - c) * (a + c) + m * m
    s = ops.sqrt(ops.clip((c - a + m) * (c + a - m), 0.0, math.inf)) * ops.sqrt(
        ops.clip((a + m - c) * (a + m + c), 0.0, math.inf)
    )
    safe = ops.select(n > 0.0, n, 1.0)  # unit direction (no overflow far out); (0, 0) when P_i = B_i: then
    ux, uy = dx / safe, dy / safe  # every theta_i closes the leg, and 0 is returned
    return _Leg(n, ux * k, uy * k, ux * s, uy * s)


def _theta(ops: _Ops, leg: _Leg, sign: float) -> Any:
    """The actuated angle of one elbow sign, in (-pi, pi]: the leg direction turned by sign * beta."""
    t = ops.atan2(leg.ky + sign * leg.sx, leg.kx - sign * leg.sy)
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


# ------------------------------------------------------------------------------------------ the robot
@dataclass(frozen=True)
class Planar3RRR:
    r"""Planar 3-RRR parallel robot (report Part II, Table 5, geometry of Appendix F).

    Parameters
    ----------
    SA : float
        Length of the actuated (upper) link :math:`S_A` (mm).
    L : float
        Length of the passive (lower) link (mm).
    R : float
        Radius of the base circle through the base joints (mm).
    r : float
        Radius of the platform circle through the platform joints (mm).

    Raises
    ------
    ValueError
        For a length that is not a finite number, not positive, outside :data:`LENGTH_RANGE`, or
        dimensions spread by more than :data:`MAX_ASPECT`.

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> theta = robot.ik(50.0, 50.0, np.radians(30), mode="+++")
    >>> bool(np.allclose(robot.leg_lengths(50.0, 50.0, np.radians(30), theta), robot.L))
    True
    """

    SA: float = 170.0
    L: float = 130.0
    R: float = 290.0
    r: float = 130.0

    def __post_init__(self) -> None:
        lo, hi = LENGTH_RANGE
        values = {}
        for name in ("SA", "L", "R", "r"):
            value = positive_scalar(getattr(self, name), name, unit="mm")
            if not lo <= value <= hi:
                raise ValueError(
                    f"{name} = {value:g} mm is outside the supported range {lo:g} .. {hi:g} mm "
                    f"(areas in mm^2 must stay representable)"
                )
            values[name] = value
            object.__setattr__(self, name, value)
        spread = max(values.values()) / min(values.values())
        if spread > MAX_ASPECT:
            dims = ", ".join(f"{k} = {v:g}" for k, v in values.items())
            raise ValueError(
                f"the dimensions {dims} mm differ by a factor of {spread:.3g}, above the supported "
                f"{MAX_ASPECT:g}: the smaller ones would be lost in the rounding of the larger"
            )

    # derived constants, computed once (cached_property writes to the instance dict: fine when frozen)
    @cached_property
    def _base(self) -> Float:
        base = self.R * np.stack([np.cos(PHI), np.sin(PHI)], axis=-1)
        base.flags.writeable = False
        return base

    @cached_property
    def _base_z(self) -> NDArray[np.complex128]:
        return self._base[:, 0] + 1j * self._base[:, 1]

    @cached_property
    def _scale(self) -> float:
        return max(self.SA, self.L, self.R, self.r)

    @cached_property
    def _geometry(self) -> _Geometry:
        bx, by, phi = (tuple(float(v) for v in col) for col in (self._base[:, 0], self._base[:, 1], PHI))
        return _Geometry(
            self.SA,
            self.L,
            self.r,
            (bx[0], bx[1], bx[2]),
            (by[0], by[1], by[2]),
            (phi[0], phi[1], phi[2]),
            self.SA + self.L,
            abs(self.SA - self.L),
            REACH_TOL * (self.SA + self.L),
        )

    # ------------------------------------------------------------------------------------------ geometry
    @property
    def base_joints(self) -> Float:
        """Base joints :math:`B_i` in {B}, shape (3, 2) (mm).

        Examples
        --------
        >>> Planar3RRR().base_joints.round(3).tolist()
        [[0.0, 290.0], [-251.147, -145.0], [251.147, -145.0]]
        """
        return self._base.copy()

    def platform_joints(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> Float:
        """Platform joints :math:`P_i = C + r(\\cos(\\alpha + \\varphi_i), \\sin(\\alpha + \\varphi_i))` in {B} (mm).

        The geometry of Appendix F (the report's Eqs. 35-36 put :math:`P_1` at ``alpha`` instead
        of ``alpha + 90 deg``).

        Parameters
        ----------
        x, y : array_like
            Centre :math:`(X_c, Y_c)` of the platform (mm).
        alpha : array_like
            Orientation of the platform (rad). The three broadcast together to a shape (...).

        Returns
        -------
        ndarray, shape (..., 3, 2)

        Examples
        --------
        >>> Planar3RRR().platform_joints(0.0, 0.0, 0.0).round(3).tolist()
        [[0.0, 130.0], [-112.583, -65.0], [112.583, -65.0]]
        """
        x, y, alpha = self._pose(x, y, alpha)
        ang = alpha[..., None] + PHI
        return np.stack([x[..., None] + self.r * np.cos(ang), y[..., None] + self.r * np.sin(ang)], axis=-1)

    def elbows(self, theta: ArrayLike) -> Float:
        """Elbow joints :math:`E_i = B_i + S_A (\\cos\\theta_i, \\sin\\theta_i)` (mm).

        Parameters
        ----------
        theta : array_like, shape (..., 3)
            Actuated angles (rad).

        Returns
        -------
        ndarray, shape (..., 3, 2)

        Examples
        --------
        >>> Planar3RRR().elbows([-np.pi / 2, np.pi / 6, 5 * np.pi / 6]).round(3).tolist()
        [[0.0, 120.0], [-103.923, -60.0], [103.923, -60.0]]
        """
        theta = finite_array(theta, "theta", last=3)
        return self._base + self.SA * np.stack([np.cos(theta), np.sin(theta)], axis=-1)

    def leg_lengths(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> Float:
        """Distances :math:`|P_i - E_i|` (mm), shape (..., 3): equal to ``L`` on a consistent pose.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together, shape (...).
        theta : array_like, shape (..., 3)
            Actuated angles (rad).

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.leg_lengths(0.0, 0.0, 0.0, robot.ik(0.0, 0.0, 0.0)).round(9).tolist()
        [130.0, 130.0, 130.0]
        """
        w = self.platform_joints(x, y, alpha) - self.elbows(theta)
        return np.hypot(w[..., 0], w[..., 1])

    def passive_angles(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> Float:
        """Angles :math:`\\psi_i` of the passive links from the x axis (Eq. 41), in (-pi, pi] (rad).

        With them ``P_i - B_i = S_A (cos theta_i, sin theta_i) + L (cos psi_i, sin psi_i)``.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together, shape (...).
        theta : array_like, shape (..., 3)
            Actuated angles of a working mode of that pose (rad).

        Returns
        -------
        ndarray, shape (..., 3)

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> np.degrees(robot.passive_angles(0.0, 0.0, 0.0, robot.ik(0.0, 0.0, 0.0))).round(2).tolist()
        [-160.92, -40.92, 79.08]
        """
        w = self.platform_joints(x, y, alpha) - self.elbows(theta)
        t = np.arctan2(w[..., 1], w[..., 0])
        return np.where(t <= -np.pi, np.pi, t)  # atan2 gives -pi for a tiny negative y: (-pi, pi]

    @staticmethod
    def _checked(x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> tuple[Float, Float, Float]:
        """Checked pose arrays that broadcast together (each keeps its own shape)."""
        x, y, alpha = finite_array(x, "x"), finite_array(y, "y"), finite_array(alpha, "alpha")
        try:
            shape = np.broadcast_shapes(x.shape, y.shape, alpha.shape)
        except ValueError as exc:
            raise ValueError(
                f"x, y, alpha must broadcast together, got shapes {x.shape}, {y.shape}, {alpha.shape}"
            ) from exc
        sample_budget(math.prod(shape), f"poses (x, y, alpha broadcast to shape {shape})")
        return x, y, alpha

    def _pose(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> tuple[Float, Float, Float]:
        """Checked pose arrays broadcast to one shape."""
        bx, by, ba = np.broadcast_arrays(*self._checked(x, y, alpha))
        return bx, by, ba

    # ------------------------------------------------------------------------------------------ inverse
    def reachable(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> NDArray[np.bool_]:
        """Whether every leg reaches its platform joint: ``|S_A - L| <= |P_i - B_i| <= S_A + L``.

        Vectorised over arrays of any broadcastable shape; a leg within :data:`REACH_TOL` (relative
        to ``S_A + L``) of full stretch or fold reaches.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together.

        Returns
        -------
        ndarray of bool, the broadcast shape of the inputs

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.reachable([0.0, 50.0, 400.0], 0.0, 0.0)
        array([ True,  True, False])
        """
        x, y, alpha = self._checked(x, y, alpha)  # a scalar alpha stays scalar: 6 trig calls
        g = self._geometry
        hi2, lo2 = (g.reach + g.tol) ** 2, max(g.fold - g.tol, 0.0) ** 2
        mid, half = 0.5 * (hi2 + lo2), 0.5 * (hi2 - lo2)
        ok = np.ones(np.broadcast_shapes(x.shape, y.shape, alpha.shape), dtype=bool)
        with np.errstate(over="ignore"):  # squared distances; an overflow is inf: out of reach
            for i in range(3):  # three legs: lo2 <= |d_i|^2 <= hi2, in place
                dx, dy = _leg_vector(_NUMPY, g, i, x, y, alpha)
                dx = dx * dx
                dx += dy * dy
                dx -= mid
                ok &= np.abs(dx) <= half
        return ok

    def _unreachable(self, x: Any, y: Any, alpha: Any) -> Unreachable:
        """The Unreachable error for one pose, naming each leg that fails and by how many mm."""
        g = self._geometry
        parts = []
        for i in range(3):
            n = math.hypot(*_leg_vector(_MATH, g, i, float(x), float(y), float(alpha)))
            if n > g.reach + g.tol:
                parts.append(
                    f"leg {i + 1}: |P{i + 1} - B{i + 1}| = {n:.6g} mm exceeds S_A + L = {g.reach:g} mm "
                    f"by {n - g.reach:.6g} mm"
                )
            elif n < g.fold - g.tol:
                parts.append(
                    f"leg {i + 1}: |P{i + 1} - B{i + 1}| = {n:.6g} mm is {g.fold - n:.6g} mm "
                    f"short of |S_A - L| = {g.fold:g} mm"
                )
        return Unreachable(
            f"pose (x, y, alpha) = ({float(x):g} mm, {float(y):g} mm, {float(alpha):g} rad) is out "
            f"of reach: " + "; ".join(parts)
        )

    def ik(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, mode: Mode = "+++") -> Float:
        """Actuated angles of one working mode (corrected Eqs. 41-47), vectorised over arrays of poses.

        ``theta_i`` is the direction of the leg vector ``P_i - B_i`` turned by ``+beta_i``
        (elbow sign ``"+"``) or ``-beta_i`` (``"-"``), with ``beta_i`` the angle at ``B_i`` of
        the triangle ``B_i E_i P_i`` (law of cosines in factored form). One pose given as plain
        numbers takes a scalar path through the same formulas (a few microseconds).

        Parameters
        ----------
        x, y, alpha : array_like
            Platform centre (mm) and orientation (rad), broadcast together, shape (...).
        mode : str
            One of :data:`MODES`, e.g. ``"+-+"`` (one elbow sign per leg).

        Returns
        -------
        theta : ndarray, shape (..., 3)
            Angles (rad) in (-pi, pi]; for arrays, NaN rows where a leg cannot reach.

        Raises
        ------
        kin.Unreachable
            For a single pose that a leg cannot reach, naming the leg and by how many mm.
        ValueError
            For an unknown mode or non-finite input.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> np.degrees(robot.ik(50.0, 50.0, np.radians(30), "+-+")).round(2).tolist()
        [-47.44, -9.51, 148.73]
        >>> robot.ik([0.0, 400.0], 0.0, 0.0).shape
        (2, 3)
        """
        signs = _check_mode(mode)
        fx, fy, fa = _as_float(x), _as_float(y), _as_float(alpha)
        g = self._geometry
        if fx is not None and fy is not None and fa is not None:  # one pose: the same formulas on floats
            out = []
            for i in range(3):
                leg = _leg(_MATH, g, i, fx, fy, fa)
                if not _reaches(g, leg.n):
                    raise self._unreachable(fx, fy, fa)
                out.append(_theta(_MATH, leg, signs[i]))
            return np.array(out)
        x, y, alpha = self._pose(x, y, alpha)
        legs = [_leg(_NUMPY, g, i, x, y, alpha) for i in range(3)]
        theta = np.stack([_theta(_NUMPY, leg, s) for leg, s in zip(legs, signs)], axis=-1)
        ok = _reaches(g, legs[0].n) & _reaches(g, legs[1].n) & _reaches(g, legs[2].n)
        if theta.ndim == 1:
            if not ok:
                raise self._unreachable(x, y, alpha)
            return theta
        return np.where(ok[..., None], theta, np.nan)

    def ik_all(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> Float:
        """Actuated angles of all 8 working modes of one pose (corrected Eqs. 41-47).

        Parameters
        ----------
        x, y : float
            Platform centre (mm).
        alpha : float
            Platform orientation (rad).

        Returns
        -------
        theta : ndarray, shape (8, 3)
            Row k is working mode ``MODES[k]``; angles in (-pi, pi]. A leg at full stretch or
            fold has one elbow position, so some rows repeat.

        Raises
        ------
        kin.Unreachable
            Naming each leg that cannot reach and by how many mm.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> robot.ik_all(50.0, 50.0, np.radians(30)).shape
        (8, 3)
        >>> robot.ik_all(300.0, 0.0, 0.0)
        Traceback (most recent call last):
        ...
        kin.errors.Unreachable: pose (x, y, alpha) = (300 mm, 0 mm, 0 rad) is out of reach: leg 1: ...
        """
        fx, fy, fa = _as_float(x), _as_float(y), _as_float(alpha)
        if fx is None or fy is None or fa is None:
            px, py, pa = self._pose(x, y, alpha)
            if px.ndim:
                raise ValueError(
                    f"ik_all takes one pose: x, y, alpha must be numbers, got shape {px.shape}; "
                    f"use ik for arrays of poses"
                )
            fx, fy, fa = float(px), float(py), float(pa)
        g = self._geometry
        both = []
        for i in range(3):
            leg = _leg(_MATH, g, i, fx, fy, fa)
            if not _reaches(g, leg.n):
                raise self._unreachable(fx, fy, fa)
            both.append((_theta(_MATH, leg, 1.0), _theta(_MATH, leg, -1.0)))
        return np.array(both)[np.arange(3), _MODE_COLUMNS]

    # ------------------------------------------------------------------------------------------ direct
    def fk(self, theta: ArrayLike) -> Float:
        """Direct kinematics: every assembly mode of the platform for given actuated angles.

        Method. With the elbows ``E_i`` known, the platform closes leg i when
        ``|C + a_i(alpha)| = L`` with ``a_i = r Rot(alpha) u_i - E_i``. For a fixed ``alpha`` the
        differences of the three equations are *linear* in ``C``; solving them and substituting
        into the first leaves one equation ``F(alpha) = 0``, a trigonometric polynomial of degree
        3 in ``alpha`` (degree 6 in ``tan(alpha / 2)``). Its coefficients come exactly from 8
        samples by an FFT, and *all* its roots from the eigenvalues of the companion matrix of
        ``z^3 F(z)`` (``z = e^{i alpha}``); roots on the unit circle are the real orientations.
        Where the linear step is rank-deficient (two of the circles ``|C + a_i| = L`` coincide,
        which happens when a side of the elbow triangle equals the platform's), ``C`` comes from
        intersecting the two distinct circles instead. Each candidate is polished by Newton's
        method on the full 3x3 system and kept only if every leg closes to
        :data:`FK_RESIDUAL_TOL`. Lengths are scaled by the largest dimension inside.

        Parameters
        ----------
        theta : array_like, shape (3,)
            Actuated angles (rad).

        Returns
        -------
        poses : ndarray, shape (k, 3), 0 <= k <= 6
            ``(x, y, alpha)`` of each assembly mode (mm, mm, rad in (-pi, pi]), sorted by alpha.

        Raises
        ------
        kin.errors.SelfMotion
            Where the platform has a continuum of poses (it moves with the actuators locked): when
            the elbows form a copy of the platform triangle (it can then translate on a circle of
            radius ``L``), or when they coincide and ``L = r`` (it can turn about them). The
            exception's ``poses`` is a sample of the continuum.

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> theta = robot.ik(50.0, 50.0, np.radians(30), mode="+-+")
        >>> poses = robot.fk(theta)
        >>> bool(np.any(np.all(np.abs(poses - [50, 50, np.radians(30)]) < 1e-9, axis=1)))
        True
        >>> Planar3RRR(r=290.0).fk([0.5, 0.5, 0.5])
        Traceback (most recent call last):
        ...
        kin.errors.SelfMotion: theta = [0.5, 0.5, 0.5] rad gives a continuum of platform poses, not a finite list: ...
        """
        theta = _angles3(theta)
        s = self._scale
        E = (self._base_z + self.SA * np.exp(1j * theta)) / s
        r, L = self.r / s, self.L / s
        start, continuum = _starting_poses(E, r, L)
        X, residual, _ = _polish(start, E, r, L)
        X = X[residual <= FK_RESIDUAL_TOL * (self.SA + self.L) / s]
        if continuum is not None:
            raise self._self_motion(theta, continuum, X[~_on_continuum(continuum, X, E, r, L)])
        return self._to_poses(X)

    def _to_poses(self, X: Float) -> Float:
        """Scaled (x, y, alpha) rows to distinct poses in mm and rad in (-pi, pi], sorted by alpha."""
        X = np.column_stack([X[:, :2], wrap_unchecked(X[:, 2])])
        X = _distinct(X[np.argsort(X[:, 2])])
        X[:, :2] *= self._scale
        return X

    def _self_motion(self, theta: Float, continuum: _Continuum, isolated: Float) -> SelfMotion:
        """The SelfMotion error: what moves, a sample of the continuum and the isolated poses (mm, rad)."""
        poses, isolated = self._to_poses(continuum.poses), self._to_poses(isolated)
        angles = ", ".join(f"{t:.6g}" for t in theta)
        if continuum.translation:
            tidy = lambda v, unit: 0.0 if abs(v) <= 1e-12 * unit else v  # noqa: E731 - no 1e-17 in the message
            centre, beta = continuum.centre * self._scale, tidy(poses[0, 2], 1.0)
            how = (
                f"the elbows E_1, E_2, E_3 form a copy of the platform triangle, so at alpha = {beta:.6g} rad "
                f"the platform translates on a circle of radius L = {self.L:g} mm about "
                f"({tidy(centre.real, self._scale):.6g}, {tidy(centre.imag, self._scale):.6g}) mm"
            )
        else:
            how = "for every orientation alpha there is a pose: the platform moves with the actuators locked"
        extra = f"; besides it, {len(isolated)} isolated pose(s)" if len(isolated) else ""
        return SelfMotion(
            f"theta = [{angles}] rad gives a continuum of platform poses, not a finite list: {how} "
            f"(a self-motion, a type II singularity{extra}; SelfMotion.poses holds a sample)",
            poses,
            isolated,
        )

    # ------------------------------------------------------------------------------------------ workspace
    def _annuli(self, alpha: Float) -> tuple[Float, Float, Float]:
        """Centres (A, 3, 2), inner and outer radii (3,) of the three annuli, in units of S_A + L."""
        unit = self.SA + self.L
        ang = alpha[:, None] + PHI
        centres = (self._base - self.r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)) / unit
        return centres, np.full(3, abs(self.SA - self.L) / unit), np.ones(3)

    @overload
    def workspace_area(self, alpha: float) -> float: ...

    @overload
    def workspace_area(self, alpha: ArrayLike) -> float | Float: ...

    def workspace_area(self, alpha: ArrayLike) -> float | Float:
        """Exact area of the constant-orientation workspace (mm^2), vectorised over ``alpha``.

        For a fixed orientation, leg i confines the centre C to an annulus of radii ``|S_A - L|``
        and ``S_A + L`` about ``B_i - r (cos(alpha + phi_i), sin(alpha + phi_i))``; the workspace
        (the report's Fig. 14) is the intersection of the three. Its boundary is made of circular
        arcs (:func:`kin._annulus.annuli_boundary`) and its area is Green's integral over them in
        closed form: no grid and no polygon, exact to rounding.

        Parameters
        ----------
        alpha : float or array_like, shape (...)
            Platform orientation(s) (rad).

        Returns
        -------
        float or ndarray, shape (...)
            Area in mm^2; 0 where the annuli have no common point.

        Examples
        --------
        >>> robot = Planar3RRR(SA=170.0, L=130.0, R=290.0, r=290.0)  # platform = base: three concentric annuli
        >>> bool(np.isclose(robot.workspace_area(0.0), np.pi * (300.0**2 - 40.0**2)))
        True
        """
        a = finite_array(alpha, "alpha")
        sample_budget(a.size, "orientations (the size of alpha)")
        flat = a.ravel()
        chunk = 4096  # orientations per block: bounded memory for any size
        area = (
            np.concatenate(
                [
                    _annulus.green_area(_annulus.annuli_boundary(*self._annuli(flat[lo : lo + chunk])))
                    for lo in range(0, max(flat.size, 1), chunk)
                ]
            )
            * (self.SA + self.L) ** 2
        )
        return float(area[0]) if a.ndim == 0 else area.reshape(a.shape)

    def workspace_boundary(self, alpha: float, points_per_radian: float = 40.0) -> list[Float]:
        """The boundary of the constant-orientation workspace as closed polygons, for plotting.

        The exact arcs of :meth:`workspace_area`, sampled. Outer boundaries run counter-clockwise,
        holes clockwise (the shoelace sum over all loops is the area).

        Parameters
        ----------
        alpha : float
            Platform orientation (rad).
        points_per_radian : float
            Sampling density of the arcs (every arc keeps its two end points); the total is
            limited to :data:`kin._check.MAX_SAMPLES` points.

        Returns
        -------
        list of ndarray, each shape (n, 2)
            Closed loops (first point repeated at the end), mm. Empty if the workspace is empty.

        Examples
        --------
        >>> (loop,) = Planar3RRR().workspace_boundary(0.0)
        >>> bool(np.all(loop[0] == loop[-1])), round(float(loop[:, 1].max()), 1)
        (True, 161.1)
        """
        a = finite_scalar(alpha, "alpha", unit="rad")
        density = positive_scalar(points_per_radian, "points_per_radian", unit="points per rad")
        arcs = _annulus.annuli_boundary(*self._annuli(np.array([a])))
        span = float(_annulus.total_angle(arcs)[0])
        sample_budget(
            span * density + 2 * int(arcs.keep.sum()),
            f"boundary points (points_per_radian = {density:g} over {span:.3g} rad of arcs)",
        )
        one = _annulus.Arcs(arcs.centres[0], arcs.radii[0], arcs.start[0], arcs.end[0], arcs.sides, arcs.keep[0])
        unit = self.SA + self.L
        pieces = [p * unit for p in _annulus.sample_arcs(one, density)]
        return _annulus.chain_loops(pieces, _annulus.CHAIN_TOL * unit)

    # ------------------------------------------------------------------------------------------ singularities
    def _jacobians(self, x: Float, y: Float, alpha: Float, theta: Float) -> tuple[Float, Float, Float]:
        """A, B and the passive links n_i (unchecked)."""
        ang = alpha[..., None] + PHI
        p = self.r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)  # P_i - C
        s = self.SA * np.stack([np.cos(theta), np.sin(theta)], axis=-1)  # E_i - B_i
        n = np.stack([x, y], axis=-1)[..., None, :] + p - self._base - s  # P_i - E_i
        A = np.concatenate([n, (p[..., 0] * n[..., 1] - p[..., 1] * n[..., 0])[..., None]], axis=-1)
        B = (s[..., 0] * n[..., 1] - s[..., 1] * n[..., 0])[..., None] * np.eye(3)
        return A, B, n

    def jacobians(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> tuple[Float, Float]:
        """The velocity Jacobians ``A`` and ``B`` of ``A [xd, yd, alphad] = B thetad``.

        Differentiating each loop equation ``|P_i - E_i|^2 = L^2`` gives, with the passive link
        ``n_i = P_i - E_i``, the platform arm ``p_i = P_i - C`` and the actuated link
        ``s_i = E_i - B_i`` (all in mm),

        ``n_i . Cdot + (p_i x n_i)_z alphadot = (s_i x n_i)_z thetadot_i``.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad), broadcast together, shape (...).
        theta : array_like, shape (..., 3)
            Actuated angles of a working mode of that pose (rad): every leg must close to
            :data:`CONSISTENCY_TOL` (relative to ``S_A + L``).

        Returns
        -------
        A : ndarray, shape (..., 3, 3)
            Rows ``[n_ix, n_iy, (p_i x n_i)_z]`` (mm, mm, mm^2).
        B : ndarray, shape (..., 3, 3)
            ``diag((s_i x n_i)_z)`` (mm^2).

        Raises
        ------
        ValueError
            If ``theta`` does not close the legs at the pose (not a configuration of the robot).

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> A, B = robot.jacobians(0.0, 0.0, 0.0, robot.ik(0.0, 0.0, 0.0))
        >>> A.shape, np.diag(B).round(1).tolist()
        ((3, 3), [-19657.1, -19657.1, -19657.1])
        """
        x, y, alpha = self._pose(x, y, alpha)
        theta = finite_array(theta, "theta", last=3)
        try:
            shape = np.broadcast_shapes(x.shape, theta.shape[:-1])
        except ValueError as exc:
            raise ValueError(
                f"theta of shape {theta.shape} does not match poses (x, y, alpha) of shape {x.shape}"
            ) from exc
        x, y, alpha = (np.broadcast_to(v, shape) for v in (x, y, alpha))
        with np.errstate(over="ignore", invalid="ignore"):  # a pose far off overflows, and its legs do not close
            A, B, n = self._jacobians(x, y, alpha, theta)
        gap = np.abs(np.hypot(n[..., 0], n[..., 1]) - self.L)
        limit = CONSISTENCY_TOL * (self.SA + self.L)
        if np.any(gap > limit):
            where = np.unravel_index(int(np.argmax(gap)), gap.shape)
            leg = where[-1] + 1
            raise ValueError(
                f"theta does not close the legs at the pose (x, y, alpha): leg {leg} has "
                f"|P{leg} - E{leg}| = {np.hypot(*n[where]):.6g} mm where L = {self.L:g} mm "
                f"(tolerance {limit:.3g} mm); use theta from ik"
            )
        return A, B

    def singularity(self, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, mode: Mode = "+++") -> tuple[Float, Float]:
        """Dimensionless distances from the two kinds of singularity, vectorised over poses.

        Parameters
        ----------
        x, y, alpha : array_like
            Pose (mm, mm, rad).
        mode : str
            Working mode (:data:`MODES`).

        Returns
        -------
        type1 : ndarray
            ``min_i |sin|`` of the angle between actuated and passive link: 0 when a leg is fully
            stretched or folded (``B`` singular: the platform loses a freedom). NaN where
            unreachable (for arrays; a single unreachable pose raises :class:`kin.Unreachable`).
        type2 : ndarray
            ``det A`` with each row scaled by ``L`` and the moment column by ``r`` (signed, so that
            its zero contour over a grid is the locus): 0 when the three passive links meet in one
            point or are parallel (``A`` singular: the platform gains a freedom).

        Examples
        --------
        >>> robot = Planar3RRR()
        >>> [round(float(v), 4) for v in robot.singularity(0.0, 0.0, 0.0, "+++")]
        [0.8895, 2.4553]
        """
        theta = self.ik(x, y, alpha, mode)
        x, y, alpha = self._pose(x, y, alpha)
        bad = np.isnan(theta).any(axis=-1)  # out of reach: NaN, and no NaN through det
        A, B, _ = self._jacobians(x, y, alpha, np.nan_to_num(theta))
        type1 = np.min(np.abs(np.diagonal(B, axis1=-2, axis2=-1)), axis=-1) / (self.SA * self.L)
        A = A / self.L
        A[..., 2] /= self.r
        return np.where(bad, np.nan, type1), np.where(bad, np.nan, np.linalg.det(A))


# ------------------------------------------------------------------------------------------ direct kinematics steps
class _Continuum(NamedTuple):
    """A continuum of direct-kinematics solutions (scaled units).

    ``translation``: all three leg circles coincide at one orientation and the platform slides along
    the circle about ``centre``; otherwise the univariate vanishes identically: a pose for every
    orientation. ``poses`` is a sample of it: eight poses evenly spaced along it.
    """

    translation: bool
    poses: Float
    centre: complex


class _Univariate(NamedTuple):
    """The pieces of F(alpha) at orientations alpha (arrays over alpha; lengths scaled)."""

    D: NDArray[np.complex128]  # (n, 2): rows D_i = 2 (a_i - a_1), i = 2, 3, of the linear step
    det: Float  # (n,): its determinant, Im(conj(D_2) D_3)
    adj: NDArray[np.complex128]  # (n,): det * C
    F: Float  # (n,): |adj + a_1 det|^2 - (L det)^2
    size: Float  # (n,): |adj + a_1 det|^2 + (L det)^2, the size of what cancels in F


def _univariate(z: NDArray[np.complex128], E: NDArray[np.complex128], r: float, L: float) -> _Univariate:
    """F(alpha) = det^2 (|C(alpha) + a_1|^2 - L^2) at ``z = e^{i alpha}``, with C from the two linear equations.

    Points of the plane are complex numbers (scaled units); the leg circles are ``|C + a_i| = L`` with
    ``a_i = r z u_i - E_i``. Subtracting the circle of leg 1 from
    those of legs 2 and 3 gives ``Re(conj(D_i) C) = b_i`` with ``D_i = 2 (a_i - a_1)``; by
    Cramer's rule ``C = i (b_3 D_2 - b_2 D_3) / det`` with ``det = Im(conj(D_2) D_3)``.
    """
    a = z[:, None] * (r * _U) - E
    D = 2.0 * (a[:, 1:] - a[:, :1])
    sq = (a * a.conj()).real
    b = sq[:, :1] - sq[:, 1:]
    det = (D[:, 0].conj() * D[:, 1]).imag
    adj = 1j * (b[:, 1] * D[:, 0] - b[:, 0] * D[:, 1])
    w = adj + a[:, 0] * det
    ww, dd = (w * w.conj()).real, (L * det) ** 2
    return _Univariate(D, det, adj, ww - dd, ww + dd)


def _regular(D: NDArray[np.complex128], det: Float, L: float, tol: float) -> NDArray[np.bool_]:
    """Where the linear step (rows D, (k, 2)) is regular: ``|det|`` above ``tol`` times its largest squared row.

    The rows are measured against at least ``(2 L)^2``: rows much shorter than the circles' radius
    mean two nearly coinciding circles, which the linear step cannot separate either.
    """
    rows = np.maximum(np.max((D * D.conj()).real, axis=1), 4 * L * L)
    return np.abs(det) > tol * rows


def _companion_roots(coefficients: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """All roots of ``sum_k coefficients[k] z^k`` as eigenvalues of its companion matrix.

    Leading (and trailing) coefficients that are zero to rounding are dropped first, so that a
    lower degree does not produce roots at infinity (or at zero).
    """
    size = np.abs(coefficients)
    small = 8 * np.finfo(float).eps * size.max()
    c = coefficients
    if not (size[0] > small and size[-1] > small):
        live = np.nonzero(size > small)[0]
        c = coefficients[live[0] : live[-1] + 1]
    degree = len(c) - 1
    if degree < 1:
        return np.empty(0, dtype=complex)
    M = np.eye(degree, k=-1, dtype=complex)
    M[:, -1] = -c[:-1] / c[-1]
    return cast(NDArray[np.complex128], np.linalg.eigvals(M))


def _starting_poses(E: NDArray[np.complex128], r: float, L: float) -> tuple[Float, _Continuum | None]:
    """Starting poses (x, y, alpha) for Newton (scaled units), and a continuum of solutions if there is one.

    The orientations are the roots of F on the unit circle, from its exact Fourier coefficients (an
    FFT of 8 samples) and the companion matrix of ``z^3 F(z)``, and the orientations where two of
    the leg circles coincide. ``C`` comes from the linear step at those orientations; where that is
    (nearly) rank-deficient, from the intersections of the two leg circles whose centres are
    farthest apart (at a true orientation the pose lies on both).

    Two kinds of continuum: where all three circles coincide at one orientation, the platform
    slides along them (a translation); where F vanishes identically while the linear step is
    regular, every orientation has a pose (a rotation, e.g. about coinciding elbows when L = r).
    """
    uni = _univariate(_SAMPLES, E, r, L)
    c = np.fft.rfft(uni.F) / _FFT_SAMPLES  # F = sum_{|k| <= 3} c_k z^k, c_{-k} = conj(c_k)
    e = E.tolist()
    q = [(e[i] - e[j]) / (r * du) for i, j, du in _PAIRS]  # = e^{i alpha} where circles i and j coincide
    alpha = np.array([cmath.phase(v) for v in q if abs(abs(v) - 1.0) <= FK_RANK_TOL])
    continuum: _Continuum | None = None
    if np.max(np.abs(c)) <= FK_ZERO_TOL * np.max(uni.size):  # F vanishes identically
        if np.any(_regular(uni.D, uni.det, L, FK_ZERO_TOL)):
            continuum = _Continuum(False, _rotation_sample(E, r, L), 0j)
        # else the linear step is singular for every alpha: solutions only where two circles coincide
    else:
        roots = _companion_roots(np.concatenate([c[3:0:-1].conj(), c[:4]]))  # z^3 F(z), lowest power first
        alpha = np.concatenate([np.angle(roots[np.abs(np.abs(roots) - 1.0) < FK_UNIT_CIRCLE_TOL]), alpha])
    z = np.exp(1j * alpha)
    at = _univariate(z, E, r, L)
    regular = _regular(at.D, at.det, L, FK_RANK_TOL)
    if regular.all():
        C = at.adj / at.det
        return np.column_stack([C.real, C.imag, alpha]), continuum
    C = at.adj[regular] / at.det[regular]
    rows = [np.column_stack([C.real, C.imag, alpha[regular]])]
    for k in np.nonzero(~regular)[0]:  # the few rank-deficient candidates
        centres = E - r * z[k] * _U  # the leg circles |C - centre_i| = L
        gaps = np.abs(centres[:, None] - centres[None, :])
        i, j = np.unravel_index(int(np.argmax(gaps)), gaps.shape)
        if gaps[i, j] <= _annulus.COINCIDENT_TOL * L:
            C = centres[0] + L * np.exp(1j * np.linspace(0, 2 * np.pi, 8, endpoint=False))
            continuum = _Continuum(True, np.column_stack([C.real, C.imag, np.full(8, alpha[k])]), complex(centres[0]))
            continue
        hit = _annulus.intersect_circles([centres[i].real, centres[i].imag], L, [centres[j].real, centres[j].imag], L)
        if hit.n_points > 0:
            rows.append(np.column_stack([hit.points, np.full(2, alpha[k])]))
    return np.vstack(rows), continuum


def _rotation_sample(E: NDArray[np.complex128], r: float, L: float) -> Float:
    """Poses (scaled units) along a continuum where F vanishes identically: C(alpha) for eight alpha."""
    alpha = np.linspace(-np.pi, np.pi, 9)[1:]
    uni = _univariate(np.exp(1j * alpha), E, r, L)
    ok = _regular(uni.D, uni.det, L, FK_RANK_TOL)
    C = uni.adj[ok] / uni.det[ok]
    return np.column_stack([C.real, C.imag, alpha[ok]])


def _on_continuum(continuum: _Continuum, X: Float, E: NDArray[np.complex128], r: float, L: float) -> NDArray[np.bool_]:
    """Which poses X (scaled units) belong to the continuum (rather than being isolated assembly modes)."""
    if continuum.translation:
        gap = np.abs(np.angle(np.exp(1j * (X[:, 2] - continuum.poses[0, 2]))))
        return gap <= FK_RANK_TOL
    uni = _univariate(np.exp(1j * X[:, 2]), E, r, L)
    regular = _regular(uni.D, uni.det, L, FK_RANK_TOL)
    C = uni.adj / np.where(regular, uni.det, 1.0)
    return regular & (np.abs(X[:, 0] + 1j * X[:, 1] - C) <= FK_RANK_TOL)


def _polish(
    X: Float, E: NDArray[np.complex128], r: float, L: float, steps: int = FK_NEWTON_STEPS
) -> tuple[Float, Float, int]:
    """Newton's method on ``g_i = |C + r Rot(alpha) u_i - E_i|^2 - L^2 = 0`` for all candidates at once.

    Returns the best iterate of each candidate (scaled units), its largest leg-length error
    ``max_i | |w_i| - L |`` there (``w_i = P_i - E_i``), and the number of steps taken: at most
    ``steps``, fewer once every candidate closes its legs to rounding.
    """
    J = np.empty((len(X), 3, 3))
    rU = r * _U

    def evaluate(X: Float) -> tuple[Any, Any, Float, Float]:  # p, w (complex), |w|, largest error
        p = np.exp(1j * X[:, 2])[:, None] * rU  # P_i - C
        w = (X[:, 0] + 1j * X[:, 1])[:, None] + (p - E)  # P_i - E_i
        m = np.abs(w)
        return p, w, m, np.max(np.abs(m - L), axis=1)

    p, w, m, best_res = evaluate(X)
    best, taken = X, 0
    while taken < steps and not np.all(best_res <= _CONVERGED * (1.0 + L)):
        J[..., 0], J[..., 1], J[..., 2] = w.real, w.imag, -(w.conj() * p).imag  # half of dg_i / d(x, y, alpha)
        half_g = 0.5 * (m - L) * (m + L)
        try:
            X = X - np.linalg.solve(J, half_g[..., None])[..., 0]
        except np.linalg.LinAlgError:  # an exactly singular Jacobian (rare): least squares, candidate by candidate
            X = X - np.stack([np.linalg.lstsq(Jk, gk, rcond=None)[0] for Jk, gk in zip(J, half_g)])
        taken += 1
        p, w, m, res = evaluate(X)
        better = res < best_res  # a step to inf or NaN has a NaN residual, never better: the best iterate stays
        best, best_res = np.where(better[:, None], X, best), np.where(better, res, best_res)
    return best, best_res, taken


def _distinct(X: Float) -> Float:
    """One row per pose (scaled units).

    Rows closer than FK_SAME_POSE_TOL (position, and the chord of the angle) are one assembly mode;
    the first of them is kept.
    """
    if len(X) < 2:
        return X
    position = np.hypot(X[:, None, 0] - X[None, :, 0], X[:, None, 1] - X[None, :, 1])
    chord = 2 * np.abs(np.sin(0.5 * (X[:, None, 2] - X[None, :, 2])))  # |e^{i a} - e^{i b}|
    same = (position <= FK_SAME_POSE_TOL) & (chord <= FK_SAME_POSE_TOL)
    return X[~np.any(np.tril(same, k=-1), axis=1)]
