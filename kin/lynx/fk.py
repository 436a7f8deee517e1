"""Forward kinematics of the arm: Table 1's rows, the frames (Eq. 3) and the pose of the end of the chain (Eq. 6)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from .._check import flag
from .checks import _five, _joint_array
from .model import _BLOCK, _HALF_PI, Float, MDHRow, _table1
from .symbolic import (
    _SINGLE,
    _entries,
    _fill,
    _fk_end_frame,
    _fk_frames,
    _fk_position,
    _numbers,
    _symbolic_frames,
    _symbolic_rows,
)

# the single call's functions under one name each: the module-attribute lookups are ~5% of a 1.4 us call
_isfinite, _array = math.isfinite, np.array

if TYPE_CHECKING:
    from .arm import Lynxmotion


def dh_table(arm: Lynxmotion, symbolic: bool = False) -> tuple[MDHRow[float], ...] | tuple[MDHRow[sp.Expr], ...]:
    r"""The rows of Table 1 (modified DH), the source of the symbolic chain.

    Parameters
    ----------
    symbolic : bool
        Rows in the symbols :data:`DIMENSIONS` and :data:`THETA` (exact, e.g. ``a = L2`` for
        joint 4), or this arm's numbers (mm, rad).

    Returns
    -------
    tuple of MDHRow
        Five rows ``(n, alpha, a, d, theta)``: ``alpha`` is :math:`\alpha_{n-1}`, ``a`` is
        :math:`a_{n-1}`, ``d`` is :math:`d_n`; ``theta`` is the joint variable
        :math:`\theta_n` (symbolic) or its constant offset, 0 rad (numeric).

    Examples
    --------
    >>> Lynxmotion().dh_table(symbolic=True)[3]
    MDHRow(n=4, alpha=0, a=L2, d=0, theta=theta4)
    >>> Lynxmotion().dh_table()[4]
    MDHRow(n=5, alpha=1.5707963267948966, a=0.0, d=150.0, theta=0.0)
    """
    if flag(symbolic, "symbolic"):
        return _symbolic_rows()
    return _table1(arm.dimensions, _HALF_PI, (0.0,) * 5)


def fk(arm: Lynxmotion, q: ArrayLike) -> Float:
    r"""Forward kinematics: pose of the end of the chain (Eq. 4, Eq. 5 and Eq. 6).

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles theta1..theta5 (rad).

    Returns
    -------
    pose : ndarray, shape (5,) or (N, 5)
        ``[x, y, z, psi, mu]``: position of the origin of frame {5} in frame {0} (mm),
        ``psi = theta2 + theta3 + theta4`` and ``mu = theta5`` (rad, not wrapped, as Eq. 6).

    Raises
    ------
    ValueError
        If ``q`` does not have 5 entries along its last axis or is not finite.

    Notes
    -----
    The position is lambdified from the symbolic chain product, with ``modules="math"`` for
    one configuration (a few microseconds) and ``"numpy"`` for a batch.

    Examples
    --------
    >>> arm = Lynxmotion(L3=0.0)
    >>> arm.fk([0.4636, -0.3717, 0.7435, -0.3717, 0.0]).round(4).tolist()   # Table 3 -> Table 4, K0
    [500.0109, 249.9757, 100.028, 0.0001, 0.0]
    """
    if type(q) is list and len(q) == 5:  # five Python floats, the usual single call: _five's first test, inline
        a, b, c, d, e = q
        if type(a) is type(b) is type(c) is type(d) is type(e) is float and _isfinite(a + b + c + d + e):
            return _array(_SINGLE.pose(q, arm._dims))  # five floats: a float64 array
    one = _five(q)
    if one is not None:
        return np.array(_SINGLE.pose(one, arm._dims))
    Q = _joint_array(q, "q")
    t = Q.T
    out = np.empty(Q.shape)
    x, y, z = _fk_position("numpy")(*t, *arm.dimensions)
    out[..., 0], out[..., 1], out[..., 2] = x, y, z
    out[..., 3] = t[1] + t[2] + t[3]
    out[..., 4] = t[4]
    return out


def transforms(arm: Lynxmotion, q: ArrayLike) -> Float:
    """Frame-0 transforms of the joint frames {1}..{5} (Eq. 3), for drawing and for frames.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).

    Returns
    -------
    T : ndarray, shape (5, 4, 4) or (N, 5, 4, 4)
        ``T[..., i, :, :]`` is the pose of frame {i+1} in frame {0} (mm); ``T[..., -1, :, :]``
        is the end frame {5}.

    Raises
    ------
    ValueError
        If ``q`` does not have 5 entries along its last axis or is not finite.

    Notes
    -----
    Every entry is lambdified from the symbolic chain and written straight into one
    preallocated array, block by block (2048 configurations at a time, so that a block's
    output stays in cache): no chain of (N, 4, 4) temporaries.

    Examples
    --------
    >>> T = Lynxmotion().transforms([0, 0, 0, 0, 0])
    >>> T[:, :3, 3].round(9) + 0.0         # origins of frames 1..5
    array([[  0.,   0., 100.],
           [  0.,   0., 100.],
           [300.,   0., 100.],
           [600.,   0., 100.],
           [600.,   0., -50.]])
    """
    one = _five(q)
    if one is not None:
        return np.fromiter(_fk_frames("math")(one, arm._dims), float, 80).reshape(5, 4, 4)
    Q = _joint_array(q, "q")
    if Q.ndim == 1:
        return arm.transforms(Q[None])[0]
    frames = _fk_frames("numpy")
    n = len(Q)
    out = np.empty((n, 5, 4, 4))
    flat = out.reshape(n, 80)
    for start in range(0, n, _BLOCK):  # blocks of configurations, each vectorised
        block = flat[start : start + _BLOCK]
        for k, entry in enumerate(frames(*Q[start : start + _BLOCK].T, *arm.dimensions)):
            block[:, k] = entry
    return out


def tool_frame(arm: Lynxmotion, q: ArrayLike) -> Float:
    """The end frame {5} alone, :math:`{}^0_5T` (Eq. 3): ``transforms(q)[..., -1, :, :]`` without the other four.

    Lambdified from the same symbolic chain as :meth:`transforms` (only its 16 entries of T05),
    written block by block into one preallocated array.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).

    Returns
    -------
    T : ndarray, shape (4, 4) or (N, 4, 4)
        The pose of frame {5} in frame {0} (mm).

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.tool_frame([0, 0, 0, 0, 0]).round(9) + 0.0
    array([[  1.,   0.,   0., 600.],
           [  0.,  -1.,   0.,   0.],
           [  0.,   0.,  -1., -50.],
           [  0.,   0.,   0.,   1.]])
    >>> Q = np.random.default_rng(0).uniform(-3, 3, (4, 5))
    >>> float(np.abs(arm.tool_frame(Q) - arm.transforms(Q)[:, -1]).max()) < 1e-12   # the same entries
    True
    """
    one = _five(q)
    if one is not None:
        return np.fromiter(_fk_end_frame("math")(one, arm._dims), float, 16).reshape(4, 4)
    Q = _joint_array(q, "q")
    if Q.ndim == 1:
        return arm.tool_frame(Q[None])[0]
    return _fill(_fk_end_frame("numpy"), list(Q.T), arm.dimensions, (4, 4))


def symbolic_fk(arm: Lynxmotion, symbolic_dimensions: bool = False) -> sp.Matrix:
    r"""The symbolic end transform :math:`{}^0_5T` (Eq. 3) as a sympy matrix.

    Parameters
    ----------
    symbolic_dimensions : bool
        Keep ``d1, L1, L2, L3`` as symbols; otherwise substitute this arm's dimensions as
        exact numbers.

    Returns
    -------
    sympy.Matrix, shape (4, 4)
        In the symbols :data:`THETA` (and :data:`DIMENSIONS`), simplified with the
        sum-of-angles identities.

    Examples
    --------
    >>> T = Lynxmotion().symbolic_fk()
    >>> t1, t2, t3, t4, t5 = THETA
    >>> x_eq6 = 150 * sp.cos(t1) * (sp.sin(t2 + t3 + t4) + 2 * sp.cos(t2 + t3) + 2 * sp.cos(t2))
    >>> sp.simplify(T[0, 3] - x_eq6)
    0
    """
    return _numbers(arm, _symbolic_frames()[-1], flag(symbolic_dimensions, "symbolic_dimensions"))


def symbolic_position(arm: Lynxmotion, symbolic_dimensions: bool = False) -> sp.Matrix:
    r"""The position of the end of the chain: Eq. 6 for general dimensions.

    Parameters
    ----------
    symbolic_dimensions : bool
        Keep ``d1, L1, L2, L3`` as symbols.

    Returns
    -------
    sympy.Matrix, shape (3, 1)

    Examples
    --------
    >>> Lynxmotion().symbolic_position(symbolic_dimensions=True)[2]
    L1*sin(theta2) + L2*sin(theta2 + theta3) - L3*cos(theta2 + theta3 + theta4) + d1
    """
    position = sp.Matrix(_entries(_symbolic_frames()[-1:], 3, 3))
    return _numbers(arm, position, flag(symbolic_dimensions, "symbolic_dimensions"))


def symbolic_transforms(arm: Lynxmotion, symbolic_dimensions: bool = False) -> list[sp.Matrix]:
    """Symbolic frame-0 transforms of frames {1}..{5} (Eq. 3).

    Parameters
    ----------
    symbolic_dimensions : bool
        Keep ``d1, L1, L2, L3`` as symbols.

    Returns
    -------
    list of 5 sympy.Matrix, shape (4, 4)

    Examples
    --------
    >>> Lynxmotion().symbolic_transforms(symbolic_dimensions=True)[2][:3, 3].T
    Matrix([[L1*cos(theta1)*cos(theta2), L1*sin(theta1)*cos(theta2), L1*sin(theta2) + d1]])
    """
    keep = flag(symbolic_dimensions, "symbolic_dimensions")
    return [_numbers(arm, T, keep) for T in _symbolic_frames()]
