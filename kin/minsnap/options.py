"""Minimum snap: the options, limits and tolerances every part of the solver shares, and the checks of options."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from scipy.linalg import get_lapack_funcs

from .._check import choice

if TYPE_CHECKING:  # pragma: no cover
    pass


Method = Literal["auto", "fast", "cvxpy"]
Derivative = Literal[2, 3, 4, 5, "acceleration", "jerk", "snap", "crackle"]
Allocation = Literal["equal", "distance", "optimal"]

#: The derivatives whose squared integral can be minimised, by name (``derivative=`` of :func:`min_snap`).
DERIVATIVES = {"acceleration": 2, "jerk": 3, "snap": 4, "crackle": 5}
_NAMES = {v: k for k, v in DERIVATIVES.items()}

#: Highest polynomial order accepted (the QP's size and the monomials' conditioning grow with it).
MAX_ORDER = 15

#: Largest ratio longest / shortest duration accepted. Up to it the trajectory, its derivatives and the
#: cost are tested against an exact rational reference to 1e-9 relative (measured about 1e-12).
MAX_SPREAD = 1e6

#: Largest duration ratio for which an answer of the QP solver that cannot be polished is returned
#: (Clarabel alone: ~5e-9 relative at a ratio of 100, 5e-2 at 1000).
MAX_UNPOLISHED_SPREAD = 1e2

#: The relative accuracy promised up to MAX_SPREAD (trajectory, derivatives, cost; tested against exact rationals).
ACCURACY = 1e-9

#: Largest number of segments: the fast solver's band needs about 8 (2r - 1) (6r - 5) bytes per segment.
MAX_SEGMENTS = 10**6

#: Largest number of unknowns (segments x unknowns per segment x dimensions) given to the QP solver.
MAX_QP_UNKNOWNS = 2 * 10**5

#: Largest number of inequality rows (samples x bounds x dimensions) given to the QP solver.
MAX_QP_ROWS = 2 * 10**5

#: Every quantity a trajectory holds must stay within 10^(+-FLOAT_EXPONENT_LIMIT): with S the waypoint
#: scale (mm) and T a duration (s), 2 |log10 S| + (2n - 1) |log10 T| may not exceed it.
FLOAT_EXPONENT_LIMIT = 250.0

#: Waypoints are hit to this fraction of the waypoint scale (by construction: exactly, in practice).
WAYPOINT_TOL = 1e-12

#: Continuity, end conditions and degree constraints: largest violation relative to the natural scale
#: (each segment's own size divided by its duration to the power of the derivative order).
CONSTRAINT_TOL = 1e-10

#: Optimality conditions (jumps of derivatives r..2r-2, natural end conditions), relative as above.
OPTIMALITY_TOL = 1e-9

#: Largest componentwise backward error of the refined linear system that is accepted.
BACKWARD_ERROR_TOL = 1e-13

#: Iterative refinement stops after this many steps (it usually needs one or two) ...
MAX_REFINEMENT_STEPS = 6

#: ... or once the componentwise backward error is at this level (a few units of rounding).
REFINEMENT_TARGET = 8 * float(np.finfo(float).eps)

#: Clarabel's tolerances (gap and feasibility) without and with inequality constraints, and its iteration limit.
QP_TOL = 1e-10
QP_TOL_INEQUALITY = 1e-8
QP_MAX_ITER = 400

#: Rounding slack of the feasibility pre-checks (an average speed equal to the bound is feasible).
FEASIBILITY_SLACK = 1e-12

#: An inequality is satisfied if its violation is at most this, relative to its bound.
INEQUALITY_TOL = 1e-7

#: A speed or acceleration bound row whose right-hand side (nondimensional, the row scaled to a largest entry of
#: 1) is above this is left out of the QP: so loose a row cannot bind a trajectory of the waypoints' scale, and
#: Clarabel's scaling breaks on it (a bound of 1e16 mm/s gave a 30x costlier answer). It is checked afterwards,
#: and the QP solved with it if it binds after all.
LOOSE_BOUND = 1e6

#: An inequality is taken as active for polishing when its slack is below this (relative) ...
ACTIVE_SLACK = 1e-6

#: ... or its multiplier above this fraction of the largest multiplier.
ACTIVE_DUAL = 1e-6

#: Linearisation rounds of the keep-out sphere (sequential convex programming).
SCP_ROUNDS = 3

#: A sample this close (relative to the radius) to the line through the centre along its path is pushed over the
#: top of the sphere rather than sideways; a path this close to vertical is pushed along x.
KEEP_OUT_ON_AXIS = 1e-6
KEEP_OUT_VERTICAL = 1e-9

#: Optimal time allocation: gradient norm of log(cost) over log(durations) at which it has converged, the
#: optimiser's own (tighter) target, and its iteration limit.
ALLOCATION_GTOL = 1e-6
ALLOCATION_TARGET = 1e-7
ALLOCATION_MAX_ITER = 200

#: Optimal time allocation keeps every duration within this factor of the others' geometric mean.
ALLOCATION_SPREAD = 1e3

_EPS = float(np.finfo(float).eps)

#: Floor of denominators that may be zero (a motionless segment, an empty row): far below any real scale.
_TINY = 1e-300

#: Internal sparse matrices (scipy's own annotations are unions of formats that pyright cannot narrow).
_Sparse = Any
_GBTRF, _GBTRS, _PBTRF, _PBTRS = get_lapack_funcs(("gbtrf", "gbtrs", "pbtrf", "pbtrs"), dtype=np.float64)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _option(value: Any, name: str, options: tuple[str, ...]) -> str:
    """``_check.choice`` for string options, refusing arrays first (whose ``in`` test raises numpy's error)."""
    if not isinstance(value, str):
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {_short(value)}")
    return choice(value, name, options)


def _derivative_order(value: Any) -> int:
    """``r`` from a name or a number, refused otherwise."""
    if isinstance(value, str) and value in DERIVATIVES:
        return DERIVATIVES[value]
    if isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and int(value) in _NAMES:
        return int(value)
    options = ", ".join(f"{v} or {k!r}" for k, v in DERIVATIVES.items())
    raise ValueError(f"derivative must be one of {options}; got {_short(value)}")
