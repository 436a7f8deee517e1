r"""Denavit-Hartenberg link transforms: Craig's modified ("proximal") convention, and the standard one.

The report lays out its frames with Craig's **modified** DH convention (Table 1, Eq. 2): the
transform of frame :math:`n` in frame :math:`n-1` is

.. math::

    {}^{n-1}_{\;\;n}T = R_X(\alpha_{n-1})\, D_X(a_{n-1})\, R_Z(\theta_n)\, D_Z(d_n)
    = \begin{bmatrix}
      c\theta_n & -s\theta_n & 0 & a_{n-1} \\
      s\theta_n c\alpha_{n-1} & c\theta_n c\alpha_{n-1} & -s\alpha_{n-1} & -s\alpha_{n-1} d_n \\
      s\theta_n s\alpha_{n-1} & c\theta_n s\alpha_{n-1} & c\alpha_{n-1} & c\alpha_{n-1} d_n \\
      0 & 0 & 0 & 1 \end{bmatrix}

and a serial chain is the ordered product of its link transforms (Eq. 3). Its Appendix A instead
builds the chain with the **standard** ("distal") convention of Denavit and Hartenberg,

.. math::

    {}^{n-1}_{\;\;n}T = R_Z(\theta_n)\, D_Z(d_n)\, D_X(a_n)\, R_X(\alpha_n)
    = \begin{bmatrix}
      c\theta_n & -s\theta_n c\alpha_n & s\theta_n s\alpha_n & a_n c\theta_n \\
      s\theta_n & c\theta_n c\alpha_n & -c\theta_n s\alpha_n & a_n s\theta_n \\
      0 & s\alpha_n & c\alpha_n & d_n \\
      0 & 0 & 0 & 1 \end{bmatrix},

with other parameters (:func:`dh_transform`). The two conventions put the intermediate frames in
different places but, with matching tables, give the same end frame.

Lengths are in millimetres and angles in radians throughout. Each transform serves both worlds:
given a sympy expression among its arguments it returns an exact ``sympy.Matrix``; given numbers
or arrays it returns a numpy array of shape ``(..., 4, 4)``, broadcasting over the inputs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, overload

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from ._check import finite_array, finite_scalar

__all__ = ["chain", "cumulative", "dh_transform", "mdh_transform"]

_NAMES = ("alpha", "a", "theta", "d")


def _is_symbolic(*args: object) -> bool:
    return any(isinstance(a, sp.Basic) for a in args)


def _symbolic_args(values: Sequence[object], convention: str) -> list[sp.Expr]:
    """The four parameters as sympy expressions; plain numbers beside symbols must be finite reals."""
    out: list[sp.Expr] = []
    for value, name in zip(values, _NAMES):
        if isinstance(value, sp.Basic):
            if not isinstance(value, sp.Expr) or value.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
                raise ValueError(
                    f"{name} of the {convention} transform must be a finite real expression, got {value!r}"
                )
            out.append(value)
        else:  # a number beside symbols (e.g. alpha = pi/2 as a float): checked, kept exact where it is an int
            number = finite_scalar(value, name, unit="rad" if name in ("alpha", "theta") else "mm")
            out.append(sp.Integer(int(number)) if number.is_integer() else sp.Float(number))  # a whole float is exact
    return out


def _numeric_args(values: Sequence[object], convention: str) -> list[NDArray[np.float64]]:
    """The four parameters as float arrays broadcast to one shape."""
    args = [finite_array(v, name) for v, name in zip(values, _NAMES)]
    try:
        return list(np.broadcast_arrays(*args))
    except ValueError as exc:
        shapes = ", ".join(f"{n}{v.shape}" for n, v in zip(_NAMES, args))
        raise ValueError(f"the {convention} parameters do not broadcast together: {shapes}") from exc


SymbolicLike = sp.Basic | float | int


@overload
def mdh_transform(alpha: ArrayLike, a: ArrayLike, theta: ArrayLike, d: ArrayLike) -> NDArray[np.float64]: ...
@overload
def mdh_transform(alpha: SymbolicLike, a: SymbolicLike, theta: SymbolicLike, d: SymbolicLike) -> sp.Matrix: ...
def mdh_transform(alpha: Any, a: Any, theta: Any, d: Any) -> NDArray[np.float64] | sp.Matrix:
    r"""Link transform :math:`{}^{n-1}_{\;\;n}T` of Craig's modified DH convention (Eq. 2).

    :math:`R_X(\alpha_{n-1})\, D_X(a_{n-1})\, R_Z(\theta_n)\, D_Z(d_n)`: the twist and length of
    the link *before* joint :math:`n`, then the joint's angle and offset.

    Parameters
    ----------
    alpha : float, array_like or sympy expression
        Link twist :math:`\alpha_{n-1}` (rad), about :math:`X_{n-1}`.
    a : float, array_like or sympy expression
        Link length :math:`a_{n-1}` (mm), along :math:`X_{n-1}`.
    theta : float, array_like or sympy expression
        Joint angle :math:`\theta_n` (rad), about :math:`Z_n`.
    d : float, array_like or sympy expression
        Link offset :math:`d_n` (mm), along :math:`Z_n`.

    Returns
    -------
    T : sympy.Matrix, shape (4, 4), or ndarray, shape (..., 4, 4)
        A sympy matrix if any argument is symbolic, otherwise a numpy array whose leading shape
        is the broadcast shape of the inputs.

    Raises
    ------
    ValueError
        For a parameter that is not a finite real number (or expression), or shapes that do not
        broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> T = mdh_transform(np.pi / 2, 0.0, 0.0, 10.0)
    >>> np.round(T, 12) + 0.0
    array([[  1.,   0.,   0.,   0.],
           [  0.,   0.,  -1., -10.],
           [  0.,   1.,   0.,   0.],
           [  0.,   0.,   0.,   1.]])
    >>> import sympy as sp
    >>> t = sp.Symbol("theta_2")
    >>> mdh_transform(sp.pi / 2, 0, t, 0)
    Matrix([
    [cos(theta_2), -sin(theta_2),  0, 0],
    [           0,             0, -1, 0],
    [sin(theta_2),  cos(theta_2),  0, 0],
    [           0,             0,  0, 1]])
    """
    if _is_symbolic(alpha, a, theta, d):
        al, aa, th, dd = _symbolic_args((alpha, a, theta, d), "modified DH")
        ca, sa, ct, st = sp.cos(al), sp.sin(al), sp.cos(th), sp.sin(th)
        return sp.Matrix(
            [[ct, -st, 0, aa], [st * ca, ct * ca, -sa, -sa * dd], [st * sa, ct * sa, ca, ca * dd], [0, 0, 0, 1]]
        )
    al, aa, th, dd = _numeric_args((alpha, a, theta, d), "modified DH")
    ca, sa, ct, st = np.cos(al), np.sin(al), np.cos(th), np.sin(th)
    T = np.zeros(al.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 3] = ct, -st, aa
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st * ca, ct * ca, -sa, -sa * dd
    T[..., 2, 0], T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = st * sa, ct * sa, ca, ca * dd
    T[..., 3, 3] = 1.0
    return T


@overload
def dh_transform(alpha: ArrayLike, a: ArrayLike, theta: ArrayLike, d: ArrayLike) -> NDArray[np.float64]: ...
@overload
def dh_transform(alpha: SymbolicLike, a: SymbolicLike, theta: SymbolicLike, d: SymbolicLike) -> sp.Matrix: ...
def dh_transform(alpha: Any, a: Any, theta: Any, d: Any) -> NDArray[np.float64] | sp.Matrix:
    r"""Link transform of the standard ("distal") DH convention, as Appendix A's ``Distal_val`` uses.

    :math:`R_Z(\theta_n)\, D_Z(d_n)\, D_X(a_n)\, R_X(\alpha_n)`: the joint's angle and offset,
    then the length and twist of the link *after* it. The arguments are in the same order as
    :func:`mdh_transform` (``Distal_val(a, alpha, d, t)`` of the report takes them in another
    order, and in degrees).

    Parameters
    ----------
    alpha : float, array_like or sympy expression
        Link twist :math:`\alpha_n` (rad), about :math:`X_n`.
    a : float, array_like or sympy expression
        Link length :math:`a_n` (mm), along :math:`X_n`.
    theta : float, array_like or sympy expression
        Joint angle :math:`\theta_n` (rad), about :math:`Z_{n-1}`.
    d : float, array_like or sympy expression
        Link offset :math:`d_n` (mm), along :math:`Z_{n-1}`.

    Returns
    -------
    T : sympy.Matrix, shape (4, 4), or ndarray, shape (..., 4, 4)
        A sympy matrix if any argument is symbolic, otherwise a numpy array whose leading shape
        is the broadcast shape of the inputs.

    Raises
    ------
    ValueError
        For a parameter that is not a finite real number (or expression), or shapes that do not
        broadcast.

    Examples
    --------
    >>> import numpy as np
    >>> np.round(dh_transform(np.pi / 2, 300.0, 0.0, 100.0), 12) + 0.0
    array([[  1.,   0.,   0., 300.],
           [  0.,   0.,  -1.,   0.],
           [  0.,   1.,   0., 100.],
           [  0.,   0.,   0.,   1.]])
    >>> import sympy as sp
    >>> t, d1 = sp.symbols("theta_1 d_1")
    >>> dh_transform(sp.pi / 2, 0, t, d1)
    Matrix([
    [cos(theta_1), 0,  sin(theta_1),   0],
    [sin(theta_1), 0, -cos(theta_1),   0],
    [           0, 1,             0, d_1],
    [           0, 0,             0,   1]])
    """
    if _is_symbolic(alpha, a, theta, d):
        al, aa, th, dd = _symbolic_args((alpha, a, theta, d), "standard DH")
        ca, sa, ct, st = sp.cos(al), sp.sin(al), sp.cos(th), sp.sin(th)
        return sp.Matrix(
            [[ct, -st * ca, st * sa, aa * ct], [st, ct * ca, -ct * sa, aa * st], [0, sa, ca, dd], [0, 0, 0, 1]]
        )
    al, aa, th, dd = _numeric_args((alpha, a, theta, d), "standard DH")
    ca, sa, ct, st = np.cos(al), np.sin(al), np.cos(th), np.sin(th)
    T = np.zeros(al.shape + (4, 4))
    T[..., 0, 0], T[..., 0, 1], T[..., 0, 2], T[..., 0, 3] = ct, -st * ca, st * sa, aa * ct
    T[..., 1, 0], T[..., 1, 1], T[..., 1, 2], T[..., 1, 3] = st, ct * ca, -ct * sa, aa * st
    T[..., 2, 1], T[..., 2, 2], T[..., 2, 3] = sa, ca, dd
    T[..., 3, 3] = 1.0
    return T


def _symbolic_links(transforms: Sequence[Any]) -> list[sp.Matrix] | None:
    """The links as sympy matrices if the sequence holds any; None for numeric input."""
    if not isinstance(transforms, (list, tuple)) or not any(isinstance(T, sp.MatrixBase) for T in transforms):
        return None
    links = []
    for k, T in enumerate(transforms):
        if not isinstance(T, sp.MatrixBase) or T.shape != (4, 4):
            shape = T.shape if isinstance(T, sp.MatrixBase) else type(T).__name__
            raise ValueError(f"transforms must all be 4 x 4 sympy matrices when one is; link {k} is {shape}")
        links.append(sp.Matrix(T))
    return links


def _numeric_links(transforms: Any) -> NDArray[np.float64]:
    links = finite_array(transforms, "transforms")
    if links.ndim < 3 or links.shape[-2:] != (4, 4) or links.shape[-3] == 0:
        raise ValueError(
            f"transforms must have shape (..., n, 4, 4) with n >= 1 link transforms, got shape {links.shape}"
        )
    return links


@overload
def cumulative(transforms: Sequence[sp.Matrix]) -> list[sp.Matrix]: ...  # pyright: ignore[reportOverlappingOverload]
@overload
def cumulative(transforms: ArrayLike) -> NDArray[np.float64]: ...
def cumulative(transforms: Any) -> list[sp.Matrix] | NDArray[np.float64]:
    r"""Running products :math:`{}^0_1T, {}^0_2T, \ldots, {}^0_nT` of a chain (Eq. 3).

    Parameters
    ----------
    transforms : sequence of sympy.Matrix, or array_like, shape (..., n, 4, 4)
        The link transforms in order from the base. For numeric input the link index is the
        third-last axis; any leading axes are a batch.

    Returns
    -------
    list of sympy.Matrix, or ndarray, shape (..., n, 4, 4)
        The frame-0 pose of every frame of the chain (mm).

    Raises
    ------
    ValueError
        For an empty chain, a wrong shape, entries that are not finite numbers, or a product that
        overflows.

    Examples
    --------
    >>> import numpy as np
    >>> links = mdh_transform(0.0, [100.0, 200.0], 0.0, 0.0)
    >>> cumulative(links)[:, 0, 3]
    array([100., 300.])
    """
    symbolic = _symbolic_links(transforms)
    if symbolic is not None:
        out = [symbolic[0]]
        for T in symbolic[1:]:
            out.append(out[-1] * T)
        return out
    frames = _numeric_links(transforms).copy()  # finite_array may hand back the caller's array
    with np.errstate(over="ignore", invalid="ignore"):  # huge entries: the product is refused below
        for i in range(1, frames.shape[-3]):  # over the links (a handful), not over the batch
            frames[..., i, :, :] = frames[..., i - 1, :, :] @ frames[..., i, :, :]
    if not np.all(np.isfinite(frames)):
        raise ValueError(
            f"transforms with entries up to {np.abs(transforms).max():g} make the chain product overflow "
            f"the floating-point range"
        )
    return frames


@overload
def chain(transforms: Sequence[sp.Matrix]) -> sp.Matrix: ...  # pyright: ignore[reportOverlappingOverload]
@overload
def chain(transforms: ArrayLike) -> NDArray[np.float64]: ...
def chain(transforms: Any) -> sp.Matrix | NDArray[np.float64]:
    r"""Product of link transforms, :math:`{}^0_nT = {}^0_1T\,{}^1_2T \cdots {}^{n-1}_{\;\;n}T` (Eq. 3).

    Parameters
    ----------
    transforms : sequence of sympy.Matrix, or array_like, shape (..., n, 4, 4)
        The link transforms in order from the base. For numeric input the link index is the
        third-last axis.

    Returns
    -------
    T : sympy.Matrix, shape (4, 4), or ndarray, shape (..., 4, 4)
        The pose of the last frame in frame {0} (mm).

    Raises
    ------
    ValueError
        For an empty chain, a wrong shape, or entries that are not finite numbers.

    Examples
    --------
    >>> import numpy as np
    >>> links = mdh_transform(0.0, [0.0, 300.0], 0.0, 0.0)   # two links, a = 0 and 300
    >>> chain(links)[:3, 3]
    array([300.,   0.,   0.])
    """
    frames = cumulative(transforms)
    if isinstance(frames, list):
        return frames[-1]
    return frames[..., -1, :, :]
