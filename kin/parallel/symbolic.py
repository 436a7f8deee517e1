"""The 3-RRR legs in closed form, in sympy: the same formulas as the numeric IK, run on symbols.

:func:`kin.parallel.model._leg` and :func:`kin.parallel.model._theta` take the
few elementary functions they use as an argument (``math`` for one pose,
``numpy`` for arrays). Given sympy's, with the robot's dimensions as symbols,
they return the derivation itself: the actuated angle of each leg for a pose
and a working mode (Eq. 43, Eq. 44, Eq. 47, corrected), whether the leg
reaches, and the points drawn (the platform joints, Eq. 35 with Eq. 36
corrected; the elbows, the first link of Eq. 41). There is no second copy to
keep in step: the page's preview of a 3-RRR panel is printed from these
expressions (:func:`kin.widgets.fk_js.legs_javascript`), and a test checks
that they agree with :meth:`kin.parallel.Planar3RRR.ik` on random poses.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any, NamedTuple

import sympy as sp

from ..sympy_ops import hypot, select
from .model import _Geometry, _leg, _Ops, _reaches, _theta

__all__ = ["GEOMETRY", "POSE", "SIGNS", "LegsExpressions", "geometry_values", "legs_expressions"]

#: The pose of Eq. 33: platform centre (mm) and orientation (rad).
POSE = sp.symbols("x y alpha", real=True)
#: The elbow sign of each leg (+1 or -1): one working mode.
SIGNS = sp.symbols("s1:4", real=True)
_SA, _L, _r = sp.symbols("S_A L r", positive=True)
_BX, _BY, _PHI = sp.symbols("bx1:4", real=True), sp.symbols("by1:4", real=True), sp.symbols("phi1:4", real=True)
_REACH, _FOLD, _TOL = sp.symbols("reach fold tol", nonnegative=True)
#: The robot's constants, in the order :func:`geometry_values` gives them: S_A, L, r (mm), the base joints'
#: x and y (mm), the platform joints' angles phi_i (rad), S_A + L, |S_A - L| and the reach tolerance (mm).
GEOMETRY = (_SA, _L, _r, *_BX, *_BY, *_PHI, _REACH, _FOLD, _TOL)


_SYMPY = _Ops(
    sp.cos,
    sp.sin,
    hypot,
    sp.atan2,
    sp.sqrt,
    lambda v, lo, hi: sp.Min(sp.Max(v, lo), hi),
    select,
)


class LegsExpressions(NamedTuple):
    """The legs of one pose and working mode, as sympy expressions of :data:`POSE`, :data:`SIGNS`, :data:`GEOMETRY`.

    Attributes
    ----------
    theta : tuple of 3 expressions
        The actuated angles theta_i (rad), in (-pi, pi].
    reaches : tuple of 3 expressions
        1 where leg i reaches its platform joint (``|S_A - L| <= |P_i - B_i| <= S_A + L``, within ``tol``), else 0.
    platform : tuple of 3 pairs
        The platform joints P_i (mm).
    elbows : tuple of 3 pairs
        The elbows E_i = B_i + S_A (cos theta_i, sin theta_i) (mm).
    """

    theta: tuple[Any, Any, Any]
    reaches: tuple[Any, Any, Any]
    platform: tuple[tuple[Any, Any], ...]
    elbows: tuple[tuple[Any, Any], ...]

    def flat(self) -> list[Any]:
        """theta_1..3, reaches_1..3, then P_1..3 and E_1..3 as x, y pairs: 18 expressions."""
        points = [c for p in (*self.platform, *self.elbows) for c in p]
        return [*self.theta, *self.reaches, *points]


@cache
def legs_expressions() -> LegsExpressions:
    """The three legs in closed form, from the numeric IK's own formulas run on sympy symbols.

    Returns
    -------
    LegsExpressions

    Examples
    --------
    >>> legs = legs_expressions()
    >>> sorted(str(s) for s in legs.theta[0].free_symbols)
    ['L', 'S_A', 'alpha', 'bx1', 'by1', 'fold', 'phi1', 'r', 'reach', 's1', 'x', 'y']
    >>> legs.platform[0]
    (r*cos(alpha + phi1) + x, r*sin(alpha + phi1) + y)
    """
    g = _Geometry(_SA, _L, _r, _BX, _BY, _PHI, _REACH, _FOLD, _TOL)  # type: ignore[arg-type]
    x, y, alpha = POSE
    pi = {sp.Float(math.pi): sp.pi, sp.Float(-math.pi): -sp.pi, sp.Float(2 * math.pi): 2 * sp.pi}
    theta, reaches, platform, elbows = [], [], [], []
    for i in range(3):
        leg = _leg(_SYMPY, g, i, x, y, alpha)
        t = _theta(_SYMPY, leg, SIGNS[i]).xreplace(pi)  # the wrap at -pi: exactly pi, as math.pi is in floats
        theta.append(t)
        reaches.append(select(_reaches(g, leg.n), 1, 0))
        platform.append((x + _r * sp.cos(alpha + _PHI[i]), y + _r * sp.sin(alpha + _PHI[i])))
        elbows.append((_BX[i] + _SA * sp.cos(t), _BY[i] + _SA * sp.sin(t)))
    return LegsExpressions(
        (theta[0], theta[1], theta[2]), (reaches[0], reaches[1], reaches[2]), tuple(platform), tuple(elbows)
    )


def geometry_values(robot: Any) -> tuple[float, ...]:
    """The numbers of :data:`GEOMETRY` for a :class:`kin.parallel.Planar3RRR`: the floats its numeric IK runs on.

    Examples
    --------
    >>> from kin.parallel import Planar3RRR
    >>> [round(v, 3) for v in geometry_values(Planar3RRR())[:4]]
    [170.0, 130.0, 130.0, 0.0]
    """
    g: _Geometry = robot._geometry
    return (g.SA, g.L, g.r, *g.bx, *g.by, *g.phi, g.reach, g.fold, g.tol)
