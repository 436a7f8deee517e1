"""Input checks of the arm: the fast path for one configuration, dimensions and joint ranges, message numbers."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, finite_scalar
from ..angles import wrap_unchecked
from .model import _INT_LIMIT, _TWO_PI, MAX_LENGTH, MAX_NEAR_ANGLE, MAX_NEAR_ROLL, MIN_LENGTH, RIGID_TOL, Float


def _five(value: object) -> list[float] | None:
    """Five finite floats from a list, tuple or float64 array of shape (5,), quickly; None for anything else.

    The fast path of the single-configuration calls; whatever it declines goes through the full
    check (:func:`kin._check.finite_array`), which accepts or refuses it with a message.
    """
    kind = type(value)
    if kind is list and len(value) == 5:  # type: ignore[arg-type]
        a, b, c, d, e = value  # type: ignore[misc]
        if type(a) is float and type(b) is float and type(c) is float and type(d) is float and type(e) is float:
            return value if math.isfinite(a + b + c + d + e) else None  # type: ignore[return-value]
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


def _joint_array(value: Any, name: str) -> Float:
    """Checked joint vectors (5,) or (N, 5): finite, and so is the pitch theta2 + theta3 + theta4 and its parts."""
    Q = finite_array(value, name, last=5, ndim=(1, 2))
    with np.errstate(over="ignore"):
        pitch = np.abs(Q[..., 1:4]).sum(axis=-1)
    if not np.all(np.isfinite(pitch)):
        raise ValueError(
            f"{name} must keep |theta2| + |theta3| + |theta4| finite (the pitch psi is their sum), got "
            f"{_fmt(Q.reshape(-1, 5)[int(np.argmax(~np.isfinite(pitch.reshape(-1))))])} rad"
        )
    return Q


def _wrap_one(a: float) -> float:
    """:func:`kin.angles.wrap_unchecked` of one Python float, bit for bit (Python's % is numpy's mod for floats)."""
    if -math.pi < a <= math.pi:
        return a
    out = math.pi - (math.pi - a) % _TWO_PI
    return out + _TWO_PI if out <= -math.pi else out


def _rigid_one(rows: list[list[float]]) -> bool:
    """Whether one 4 x 4 frame (nested lists of floats) is finite and rigid to RIGID_TOL, on Python floats."""
    (a, b, c, _), (d, e, f, _), (g, h, i, _), last = rows
    if not math.isfinite(sum(rows[0]) + sum(rows[1]) + sum(rows[2]) + sum(last)):
        return False
    gram = (a * a + b * b + c * c - 1.0, d * d + e * e + f * f - 1.0, g * g + h * h + i * i - 1.0)
    cross = (a * d + b * e + c * f, a * g + b * h + c * i, d * g + e * h + f * i)
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    return (
        max(map(abs, gram + cross)) <= RIGID_TOL
        and abs(det - 1.0) <= RIGID_TOL
        and max(abs(last[0]), abs(last[1]), abs(last[2]), abs(last[3] - 1.0)) <= RIGID_TOL
    )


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


def _near(value: Any, name: str, ndim: tuple[int, ...]) -> Float:
    """A checked starting joint vector, shape (5,) (or (N, 5)): finite, within MAX_NEAR_ANGLE and MAX_NEAR_ROLL."""
    q = finite_array(value, name, last=5, ndim=ndim)
    for joints, limit, what in ((slice(0, 4), MAX_NEAR_ANGLE, "theta1..theta4"), (4, MAX_NEAR_ROLL, "theta5")):
        big = float(np.abs(q[..., joints]).max(initial=0.0))
        if big > limit:
            raise ValueError(
                f"{name} must hold {what} of at most {limit:g} rad in size, got {big:g} rad: the solution is "
                f"{name} plus a difference, and beyond that its rounding misses the pose by more than the tolerance"
            )
    return q


def _fmt(values: ArrayLike) -> str:
    """A short, readable rendering of a vector for error messages."""
    return "[" + ", ".join(f"{v:.6g}" for v in np.asarray(values, dtype=float).ravel()) + "]"


_DEFAULT_LIMITS = ((0.0, _TWO_PI), (0.0, math.pi), (0.0, _TWO_PI), (0.0, _TWO_PI), (-math.inf, math.inf))
