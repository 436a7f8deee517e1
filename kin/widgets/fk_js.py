"""The arm's forward kinematics printed as JavaScript from the same sympy chain as :meth:`kin.lynx.Lynxmotion.fk`.

The page of an arm panel draws the chain at once while a slider moves (the
kernel's answer then replaces it). Its formula is not a second copy written by
hand: sympy prints it from the symbolic frames {1}..{5} of Eq. 3 (the chain
whose last frame gives Eq. 6), with the dimensions ``d1, L1, L2, L3`` kept as
arguments, after common subexpressions are taken out. The browser tests check
that the page's chain equals the kernel's to 1e-9 mm.
"""

from __future__ import annotations

from functools import cache

import sympy as sp
from sympy.printing.jscode import jscode

__all__ = ["fk_javascript"]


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
    shared, (reduced,) = sp.cse(sp.Matrix(entries), symbols=sp.numbered_symbols("c"))
    args = ", ".join(str(s) for s in (*THETA, *DIMENSIONS))
    lines = [f"  const {name} = {jscode(expr)!s};" for name, expr in shared]
    values = ", ".join(str(jscode(e)) for e in reduced)
    return f"({args}) => {{\n" + "\n".join(lines) + f"\n  return [{values}];\n}}"
