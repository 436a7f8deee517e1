"""Input checks of the arm: the fast path for one configuration, dimensions and joint ranges, message numbers."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_scalar
from ..angles import wrap_unchecked
from .model import _INT_LIMIT, _TWO_PI, MAX_LENGTH, MIN_LENGTH, Float


def _five(value: object) -> list[float] | None:
    """Five finite floats from a list, tuple or float64 array of shape (5,), quickly; None for anything else.

    The fast path of the single-configuration calls; whatever it declines goes through the full
    check (:func:`kin._check.finite_array`), which accepts or refuses it with a message.
    """
    kind = type(value)
    if kind is np.ndarray:
        arr: NDArray[Any] = value  # type: ignore[assignment]
        if arr.shape != (5,) or arr.dtype != np.float64:
            return None
        values = arr.tolist()
    elif kind is list or kind is tuple:
        values = value  # type: ignore[assignment]
        if len(values) != 5:  # type: ignore[arg-type]
            return None
        for v in values:  # type: ignore[attr-defined]
            k = type(v)
            if not (k is float or k is np.float64 or (k is int and -_INT_LIMIT <= v <= _INT_LIMIT)):
                return None
    else:
        return None
    a, b, c, d, e = values  # type: ignore[misc]
    if not math.isfinite(a + b + c + d + e):  # inf or NaN anywhere (or an overflowing sum: the full check decides)
        return None
    return values  # type: ignore[return-value]


def _wrapped(rows: list[list[float]]) -> Float:
    """Rows of angles as an array, wrapped to (-pi, pi].

    Already there, they are left as they are (as wrap leaves them, bit for bit), which spares a single
    call the numpy work of wrapping five numbers.
    """
    if all(-math.pi < v <= math.pi for row in rows for v in row):
        return np.array(rows, dtype=float).reshape(len(rows), 5)
    return wrap_unchecked(np.array(rows, dtype=float).reshape(len(rows), 5))


def _length(value: Any, name: str, *, positive: bool) -> float:
    """A dimension (mm), finite and within MIN_LENGTH .. MAX_LENGTH (``positive``: > 0, else >= 0)."""
    out = finite_scalar(value, name, unit="mm")
    if out < 0 or (positive and out == 0):
        raise ValueError(f"{name} must be {'> 0' if positive else '>= 0'} mm, got {out:g}")
    if out > MAX_LENGTH:
        raise ValueError(
            f"{name} = {out:g} mm is beyond the largest supported length {MAX_LENGTH:g} mm: "
            f"the workspace volume (mm^3) of a larger arm overflows double precision"
        )
    if positive and out < MIN_LENGTH:
        raise ValueError(
            f"{name} = {out:g} mm is below the smallest supported link length {MIN_LENGTH:g} mm: "
            f"the workspace volume (mm^3) of a smaller arm underflows double precision"
        )
    return out


def _limits(value: Any) -> tuple[tuple[float, float], ...]:
    """Joint ranges as 5 ``(low, high)`` float pairs (rad), low <= high, finite ends where bounded."""
    what = "limits must be 5 (low, high) pairs of joint angles in rad"
    if value is None or isinstance(value, (str, bytes)):
        raise ValueError(f"{what}, got {value!r}")
    try:
        raw = np.asarray(value)
        if raw.dtype.kind not in "iuf":
            raise TypeError(raw.dtype)
        lim = raw.astype(float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}, got {value!r:.80}") from exc
    if lim.shape != (5, 2):
        raise ValueError(f"{what}, got shape {lim.shape}")
    if np.isnan(lim).any():
        raise ValueError(f"{what}, not NaN: got {lim.tolist()}")
    bad = np.flatnonzero((lim[:, 0] > lim[:, 1]) | (lim[:, 0] == np.inf) | (lim[:, 1] == -np.inf))
    if len(bad):
        k = int(bad[0])
        raise ValueError(
            f"{what} with low <= high and finite ends where bounded: theta{k + 1} has ({lim[k, 0]:g}, {lim[k, 1]:g})"
        )
    return tuple((float(lo), float(hi)) for lo, hi in lim)


def _fmt(values: ArrayLike) -> str:
    """A short, readable rendering of a vector for error messages."""
    return "[" + ", ".join(f"{v:.6g}" for v in np.asarray(values, dtype=float).ravel()) + "]"


_DEFAULT_LIMITS = ((0.0, _TWO_PI), (0.0, math.pi), (0.0, _TWO_PI), (0.0, _TWO_PI), (-math.inf, math.inf))
