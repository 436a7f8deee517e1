"""Two elementary functions kept whole in sympy expressions that kin runs its numeric formulas on.

The numeric IKs (:func:`kin.lynx.ik._plane_ik`, :func:`kin.parallel.model._leg`) take their elementary functions
as an argument; run on sympy symbols with these two, they give expressions that print back as the same operations
(``Math.hypot`` and ``c ? a : b`` in the page's JavaScript, :mod:`kin.widgets.fk_js`), not as a rewritten formula.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["hypot", "select"]


class hypot(sp.Function):
    """``sqrt(a**2 + b**2)`` kept whole: ``Math.hypot`` in the page and ``math.hypot`` lambdified (no overflow)."""

    def _eval_is_extended_real(self) -> bool:
        return True

    def _eval_is_extended_nonnegative(self) -> bool:
        return True


class select(sp.Function):
    """``a if c else b``, kept whole (a Piecewise would be folded into its neighbours): printed as ``c ? a : b``."""

    nargs = 3

    def _eval_is_extended_real(self) -> bool:
        return True
