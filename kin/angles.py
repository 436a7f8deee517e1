"""Angle conventions: every angle in :mod:`kin` is in radians, and wrapped angles lie in (-pi, pi]."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._check import finite_array

__all__ = ["wrap", "wrap_unchecked"]


def wrap(angle: ArrayLike) -> NDArray[np.float64]:
    """Wrap angles to the interval (-pi, pi] (rad), elementwise.

    Angles already in the interval come back bit for bit; ``-pi`` maps to ``pi``.

    Parameters
    ----------
    angle : array_like
        Angles (rad), any shape. NaN entries stay NaN (batch IK marks unreachable rows with NaN).

    Returns
    -------
    ndarray
        The same shape, each entry in (-pi, pi] and equal to the input modulo 2 pi.

    Raises
    ------
    ValueError
        For an infinite angle (it has no direction) or values that are not real numbers.

    Examples
    --------
    >>> wrap([3 * np.pi / 2, -np.pi, 0.25]).round(6).tolist()
    [-1.570796, 3.141593, 0.25]
    """
    return wrap_unchecked(finite_array(angle, "angle", allow_nan=True))


def wrap_unchecked(angle: ArrayLike) -> NDArray[np.float64]:
    """:func:`wrap` without the input check, for arrays already checked (NaN passes through as NaN)."""
    angle = np.asarray(angle, dtype=float)
    out = np.pi - np.mod(np.pi - angle, 2 * np.pi)
    # np.mod can round up to exactly 2 pi for a tiny negative argument, giving -pi
    out = np.where(out <= -np.pi, out + 2 * np.pi, out)
    # angles already in range are returned bit for bit (the formula above rounds them to ulp(pi))
    return np.where((angle > -np.pi) & (angle <= np.pi), angle, out)
