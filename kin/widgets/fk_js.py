"""What the page computes itself, printed as JavaScript by sympy from kin's own derivations.

The arm's forward kinematics, from the same sympy chain as :meth:`kin.lynx.Lynxmotion.fk`, alone and after its IK;
the 3-RRR legs of a pose, from the numeric IK's own formulas run on symbols
(:mod:`kin.parallel.symbolic`).

The page of an arm panel draws the chain at once while a slider moves (the
kernel's answer then replaces it). Its formula is not a second copy written by
hand: sympy prints it from the symbolic frames {1}..{5} of Eq. 3 (the chain
whose last frame gives Eq. 6), with the dimensions ``d1, L1, L2, L3`` kept as
arguments, after common subexpressions are taken out. The browser tests check
that the page's chain equals the kernel's to 1e-9 mm.
"""

from __future__ import annotations

from functools import cache
from typing import Any

import sympy as sp
from sympy.printing.jscode import JavascriptCodePrinter

__all__ = ["fk_javascript", "ik_javascript", "legs_javascript"]


class _Printer(JavascriptCodePrinter):
    """sympy's JavaScript printer, with every float printed to the last bit and kin's two helper functions."""

    def _print_Float(self, expr: sp.Float) -> str:
        return repr(float(expr))

    def _print_hypot(self, expr: sp.Expr) -> str:
        return f"Math.hypot({', '.join(self._print(a) for a in expr.args)})"

    def _print_select(self, expr: sp.Expr) -> str:
        c, a, b = (self._print(e) for e in expr.args)
        return f"(({c}) ? ({a}) : ({b}))"


def _function(args: tuple[sp.Symbol, ...], entries: list[Any]) -> str:
    """``(args) => [entries]`` in JavaScript, common subexpressions taken out first."""
    printer = _Printer()
    shared, (reduced,) = sp.cse(sp.Matrix(entries), symbols=sp.numbered_symbols("c"))
    lines = [f"  const {name} = {printer.doprint(expr)!s};" for name, expr in shared]
    values = ", ".join(str(printer.doprint(e)) for e in reduced)
    return f"({', '.join(str(a) for a in args)}) => {{\n" + "\n".join(lines) + f"\n  return [{values}];\n}}"


@cache
def fk_javascript() -> str:
    """JavaScript source of ``(theta1, ..., theta5, d1, L1, L2, L3) => [60 numbers]`` (rad, mm).

    For each frame {1}..{5} in turn: its origin (x, y, z, mm), then its x, y and z axes (unit vectors) in
    frame {0}: the same numbers as ``arm.transforms(q)[f][:3, 3]`` and ``[:3, k]``.

    Examples
    --------
    >>> src = fk_javascript()
    >>> src.startswith("(theta1, theta2, theta3, theta4, theta5, d1, L1, L2, L3) => {")
    True
    >>> "Math.cos(theta1)" in src
    True
    """
    from ..lynx import DIMENSIONS, THETA, Lynxmotion

    frames = Lynxmotion().symbolic_transforms(symbolic_dimensions=True)
    entries = []
    for T in frames:
        entries += [T[i, 3] for i in range(3)]
        entries += [T[i, k] for k in range(3) for i in range(3)]
    return _function((*THETA, *DIMENSIONS), entries)


@cache
def legs_javascript() -> str:
    """JavaScript source of ``(x, y, alpha, s1, s2, s3, S_A, L, r, bx1..3, by1..3, phi1..3, reach, fold, tol) => [18]``.

    The pose (mm, mm, rad), the elbow sign of each leg (+1 or -1), then the numbers of
    :func:`kin.parallel.symbolic.geometry_values`. It returns theta_1..3 (rad, as
    :meth:`kin.parallel.Planar3RRR.ik`), 1 or 0 for each leg that reaches or not, then the platform joints
    P_1..3 and the elbows E_1..3 (mm) as x, y pairs (:class:`kin.parallel.symbolic.LegsExpressions`).

    Examples
    --------
    >>> src = legs_javascript()
    >>> src.startswith("(x, y, alpha, s1, s2, s3, S_A, L, r, bx1, bx2, bx3, by1, by2, by3, phi1, phi2, phi3, reach,")
    True
    >>> "Math.hypot(" in src and "Math.atan2(" in src
    True
    """
    from ..parallel.symbolic import GEOMETRY, POSE, SIGNS, legs_expressions

    return _function((*POSE, *SIGNS, *GEOMETRY), legs_expressions().flat())


@cache
def ik_javascript() -> str:
    """JavaScript source of the arm's IK of one branch composed with its FK: a pose in, the chain drawn out.

    ``(x, y, z, psi, mu, front, sign, d1, L1, L2, L3, outer, inner, tol) => [66 numbers]``: the pose (mm, rad),
    ``front`` +1 for the front shoulder and -1 for the back one, ``sign`` the branch's sign of sin(theta3)
    (``kin.lynx.ik._ELBOW_SIGN``), the arm's dimensions with ``L1 + L2``, ``|L1 - L2|`` and the reach tolerance
    (mm). It returns 1 or 0 (the wrist centre within reach or not), theta1..theta5 (rad, as
    :meth:`kin.lynx.Lynxmotion.ik` before its wrap), then the 60 numbers of :func:`fk_javascript` at them. The
    IK is kin's own run on sympy symbols (:func:`kin.lynx.symbolic.ik_chain_expressions`).

    Examples
    --------
    >>> src = ik_javascript()
    >>> src.startswith("(x, y, z, psi, mu, front, sign, d1, L1, L2, L3, outer, inner, tol) => {")
    True
    """
    from ..lynx.symbolic import ik_chain_expressions

    chain = ik_chain_expressions()
    return _function(chain.arguments, chain.entries)
