"""The derivation, done once with sympy: the chain product of Table 1 (Eq. 2, Eq. 3), its Jacobians and det J.

Every numeric FK and Jacobian of :mod:`kin.lynx` is :func:`sympy.lambdify`-generated from these expressions.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import cache
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import sympy as sp
from sympy.simplify.fu import TR10, TR10i

from ..mdh import cumulative, mdh_transform
from .model import _BLOCK, DIMENSIONS, THETA, THETA_DOT, Float, MDHRow, _table1

if TYPE_CHECKING:
    from .arm import Lynxmotion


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


def _printed(entries: Sequence[Any], module: str, rates: bool = False) -> Callable[..., list[Any]]:
    """Entries as a function of the angles (and rates) and the dimensions, printed once by lambdify (cse).

    ``module="numpy"``: ``f(theta1, .., theta5, [thetadot1, ..,] d1, L1, L2, L3)`` on columns of a batch.
    ``module="math"``, the single-call kernel: ``f(q, [qd,] dims)`` with the sequences unpacked inside,
    constants printed as floats (``0.0``, not ``0``), so that the call returns floats only, which numpy
    turns into an array fastest.
    """
    if module == "math":
        args: tuple[Any, ...] = (THETA, THETA_DOT, DIMENSIONS) if rates else (THETA, DIMENSIONS)
        entries = [sp.Float(e) if e.is_number else e for e in entries]
    else:
        args = (*THETA, *THETA_DOT, *DIMENSIONS) if rates else (*THETA, *DIMENSIONS)
    return sp.lambdify(args, list(entries), modules=module, cse=True)


@cache
def _fk_position(module: str) -> Callable[..., list[Any]]:
    """Position of the end of the chain, lambdified from the symbolic T05: Eq. 5, column 3 of T05 (Eq. 4's P_ORG)."""
    return _printed(_entries(_symbolic_frames()[-1:], 3, 3), module)


@cache
def _fk_pose(module: str) -> Callable[..., list[Any]]:
    """The pose [x, y, z, psi, mu] (Eq. 6), lambdified from the symbolic T05 (the single-call fast path)."""
    pose: Any = _symbolic_pose()
    return _printed(list(pose), module)


@cache
def _fk_frames(module: str) -> Callable[..., list[Any]]:
    """All 80 entries of the five frames, row-major per frame, lambdified from the symbolic chain."""
    return _printed(_entries(_symbolic_frames()), module)


@cache
def _fk_end_frame(module: str) -> Callable[..., list[Any]]:
    """The 16 entries of T05, lambdified (the residual check of ik_frame)."""
    return _printed(_entries(_symbolic_frames()[-1:]), module)


#: The first three rows of a target frame, row-major (the residual check of ik_frame).
_TARGET = sp.symbols("t00 t01 t02 t03 t10 t11 t12 t13 t20 t21 t22 t23", real=True)


def _residual_of(T: Any, largest: Callable[..., Any], absolute: Callable[..., Any]) -> list[Any]:
    """``[max_i |T[i, 3] - t_i3|, max_ij |T[i, j] - t_ij|]``: position and rotation-entry errors against ``_TARGET``."""
    t = sp.Matrix(3, 4, _TARGET)
    return [
        largest(*[absolute(T[i, 3] - t[i, 3]) for i in range(3)]),
        largest(*[absolute(T[i, j] - t[i, j]) for i in range(3) for j in range(3)]),
    ]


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
    c1, s1 = sp.cos(THETA[0]), sp.sin(THETA[0])
    # the cross products leave cos^2 theta1 + sin^2 theta1 in the z row: folded to 1 before printing
    return sp.Matrix.hstack(*columns).applyfunc(lambda e: _tidy(sp.expand(sp.expand(e).subs(c1**2, 1 - s1**2))))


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
    entries: Any = expr
    return _printed(list(entries), module, rates)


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


class _SingleKernels:
    """The single-call (``module="math"``) kernels as plain attributes, each lambdified on first use.

    A single fk is a few hundred nanoseconds of arithmetic; the functools.cache call that finds its
    kernel would add 5% to it. ``cache_clear`` forgets them, as the caches of the derivation forget theirs.
    """

    pose: Callable[..., list[float]]
    jacobian: Callable[..., list[float]]
    geometric: Callable[..., list[float]]

    def __getattr__(self, name: str) -> Callable[..., list[float]]:
        sources = {"pose": _fk_pose, "jacobian": _jacobian_fn, "geometric": _geometric_fn}
        if name not in sources:
            raise AttributeError(name)
        kernel = sources[name]("math")
        setattr(self, name, kernel)
        return kernel

    @classmethod
    def cache_clear(cls) -> None:
        vars(_SINGLE).clear()


_SINGLE = _SingleKernels()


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


def _numbers(arm: Lynxmotion, M: sp.Matrix, symbolic_dimensions: bool) -> sp.Matrix:
    if symbolic_dimensions:
        return M
    return M.subs({s: sp.nsimplify(v) for s, v in zip(DIMENSIONS, arm.dimensions)})


class IKChainExpressions(NamedTuple):
    """One IK branch composed with the FK, as sympy expressions: what the page's IK preview evaluates.

    Attributes
    ----------
    arguments : tuple of symbols
        ``x, y, z, psi, mu, front, sign, d1, L1, L2, L3, outer, inner, tol``: the pose (mm, rad), ``front`` +1 for
        the front shoulder and -1 for the back one, ``sign`` the branch's sign of sin(theta3), the dimensions (mm)
        with ``L1 + L2``, ``|L1 - L2|`` and the reach tolerance (mm).
    entries : list of 66 expressions
        1 or 0 (the wrist centre within reach or not), theta1..theta5 (rad, before :meth:`Lynxmotion.ik`'s wrap),
        then for each frame {1}..{5} its origin (mm) and its rotation column by column.
    """

    arguments: tuple[Any, ...]
    entries: list[Any]


@cache
def ik_chain_expressions() -> IKChainExpressions:
    """Kin's own plane IK (``kin.lynx.ik._plane_ik``) run on sympy symbols and composed with the symbolic frames.

    Eq. 9, Eq. 10, Eq. 11, Eq. 12, Eq. 13, Eq. 14 and Eq. 15 give theta2..theta4 in the arm's plane, Eq. 17
    theta1 (+ pi with the back shoulder); the frames are those of Eq. 3, with the dimensions as symbols.

    Examples
    --------
    >>> chain = ik_chain_expressions()
    >>> len(chain.arguments), len(chain.entries)
    (14, 66)
    """
    from ..sympy_ops import hypot, select
    from .ik import _plane_ik
    from .model import _Geometry, _Ops

    x, y, z, psi, mu = sp.symbols("x y z psi mu", real=True)
    front, sign = sp.symbols("front sign", real=True)
    outer, inner, tol = sp.symbols("outer inner tol", nonnegative=True)
    d1, L1, L2, L3 = DIMENSIONS
    ops = _Ops(hypot, sp.sin, sp.cos, sp.sqrt, sp.atan2, select, sp.Max, sp.Min, sp.Abs)
    g = _Geometry(d1, L1, L2, L3, outer, inner, tol)  # type: ignore[arg-type]
    ok, t2, t3, t4, _ = _plane_ik(ops, g, front * hypot(x, y), z, psi, sign)  # type: ignore[arg-type]
    t1 = sp.atan2(y, x) + sp.pi * (1 - front) / 2  # Eq. 17: + pi with the back shoulder
    q = {THETA[0]: t1, THETA[1]: t2, THETA[2]: t3, THETA[3]: t4, THETA[4]: mu}
    entries = []
    for T in _symbolic_frames():
        entries += [T[i, 3] for i in range(3)] + [T[i, k] for k in range(3) for i in range(3)]
    chain = [e.xreplace(q) for e in entries]
    arguments = (x, y, z, psi, mu, front, sign, *DIMENSIONS, outer, inner, tol)
    return IKChainExpressions(arguments, [select(ok, 1, 0), *q.values(), *chain])
