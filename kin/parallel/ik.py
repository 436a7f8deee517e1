"""Inverse kinematics of the 3-RRR robot: the actuated angles of a platform pose in each working mode."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import Unreachable
from .model import (
    _MATH,
    _MODE_COLUMNS,
    _NUMPY,
    Float,
    Mode,
    _as_float,
    _check_mode,
    _leg,
    _leg_vector,
    _reaches,
    _theta,
)

if TYPE_CHECKING:
    from .robot import Planar3RRR


def reachable(robot: Planar3RRR, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> NDArray[np.bool_]:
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
    x, y, alpha = robot._checked(x, y, alpha)  # a scalar alpha stays scalar: 6 trig calls
    g = robot._geometry
    lo2, hi2 = _squared_limits(g)
    ok = np.ones(np.broadcast_shapes(x.shape, y.shape, alpha.shape), dtype=bool)
    with np.errstate(over="ignore"):  # squared distances; an overflow is inf: out of reach
        for i in range(3):  # three legs: lo2 <= |d_i|^2 <= hi2, in place
            dx, dy = _leg_vector(_NUMPY, g, i, x, y, alpha)
            dx = dx * dx
            dx += dy * dy  # the square ik's hypot takes the root of (sqrt(x x + y y)), to the bit
            ok &= dx <= hi2
            ok &= dx >= lo2
    return ok


def _squared_limits(g: Any) -> tuple[float, float]:
    """The squared leg lengths ``s`` that ik accepts: ``lo2 <= s <= hi2`` exactly where ``_reaches(sqrt(s))``.

    The rounded square root is monotone, so the set of ``s`` it takes within the reach is an interval: its
    ends are found from the squares of the limits by stepping a few ulps. reachable() then tests the squares,
    as fast as before, and says True exactly where ik solves.
    """
    hi, lo = g.reach + g.tol, g.fold - g.tol  # the floats _reaches compares with
    hi2 = hi * hi
    while math.sqrt(hi2) > hi:
        hi2 = math.nextafter(hi2, -math.inf)
    while math.sqrt(math.nextafter(hi2, math.inf)) <= hi:
        hi2 = math.nextafter(hi2, math.inf)
    if lo <= 0.0:
        return -math.inf, hi2
    lo2 = lo * lo
    while math.sqrt(lo2) < lo:
        lo2 = math.nextafter(lo2, math.inf)
    while math.sqrt(math.nextafter(lo2, -math.inf)) >= lo:
        lo2 = math.nextafter(lo2, -math.inf)
    return lo2, hi2


def _unreachable(robot: Planar3RRR, x: Any, y: Any, alpha: Any) -> Unreachable:
    """The Unreachable error for one pose, naming each leg that fails and by how many mm."""
    g = robot._geometry
    parts = []
    for i in range(3):
        n = _MATH.hypot(*_leg_vector(_MATH, g, i, float(x), float(y), float(alpha)))  # the bits ik decided on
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


def ik(robot: Planar3RRR, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, mode: Mode = "+++") -> Float:
    """Actuated angles of one working mode (Eq. 40 and Eq. 47, corrected), vectorised over arrays of poses.

    The leg equations (Eq. 41, Eq. 42, Eq. 43, Eq. 44 and Eq. 47) are solved in :func:`kin.parallel.model._leg`
    and :func:`kin.parallel.model._theta`.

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
    g = robot._geometry
    if fx is not None and fy is not None and fa is not None:  # one pose: the same formulas on floats
        out = []
        for i in range(3):
            leg = _leg(_MATH, g, i, fx, fy, fa)
            if not _reaches(g, leg.n):
                raise _unreachable(robot, fx, fy, fa)
            out.append(_theta(_MATH, leg, signs[i]))
        return np.array(out)
    x, y, alpha = robot._pose(x, y, alpha)
    legs = [_leg(_NUMPY, g, i, x, y, alpha) for i in range(3)]
    theta = np.stack([_theta(_NUMPY, leg, s) for leg, s in zip(legs, signs)], axis=-1)
    ok = _reaches(g, legs[0].n) & _reaches(g, legs[1].n) & _reaches(g, legs[2].n)
    if theta.ndim == 1:
        if not ok:
            raise _unreachable(robot, x, y, alpha)
        return theta
    return np.where(ok[..., None], theta, np.nan)


def ik_all(robot: Planar3RRR, x: ArrayLike, y: ArrayLike, alpha: ArrayLike) -> Float:
    """Actuated angles of all 8 working modes of one pose (Eq. 40 and Eq. 47, corrected).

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
        px, py, pa = robot._pose(x, y, alpha)
        if px.ndim:
            raise ValueError(
                f"ik_all takes one pose: x, y, alpha must be numbers, got shape {px.shape}; use ik for arrays of poses"
            )
        fx, fy, fa = float(px), float(py), float(pa)
    g = robot._geometry
    both = []
    for i in range(3):
        leg = _leg(_MATH, g, i, fx, fy, fa)
        if not _reaches(g, leg.n):
            raise _unreachable(robot, fx, fy, fa)
        both.append((_theta(_MATH, leg, 1.0), _theta(_MATH, leg, -1.0)))
    return np.array(both)[np.arange(3), _MODE_COLUMNS]
