"""Input checks shared by the maths modules (private).

The public functions call these first, so a bad argument fails at the door
with a message naming it, never as NaN or a broadcasting error further in.
"""

import numpy as np


def finite_array(value, name, *, last=None, ndim=None):
    """Return ``value`` as a float array after checking it.

    Parameters
    ----------
    value : array_like
        The user's input.
    name : str
        Its name, used in the error message.
    last : int, optional
        Required length of the last axis.
    ndim : tuple of int, optional
        Allowed numbers of dimensions.

    Raises
    ------
    ValueError
        If the array is not numeric, has the wrong shape, or holds NaN or inf.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc
    if ndim is not None and arr.ndim not in ndim:
        allowed = " or ".join(str(n) for n in ndim)
        raise ValueError(f"{name} must have {allowed} dimension(s), got shape {arr.shape}")
    if last is not None and (arr.ndim == 0 or arr.shape[-1] != last):
        raise ValueError(f"{name} must have {last} entries along its last axis, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(np.atleast_1d(arr)))[0]
        raise ValueError(f"{name} must be finite, got {np.atleast_1d(arr)[tuple(bad)]} at index {tuple(bad.tolist())}")
    return arr


def wrap(angle):
    """Wrap angles to the interval (-pi, pi] (rad), elementwise."""
    angle = np.asarray(angle, dtype=float)
    out = np.pi - np.mod(np.pi - angle, 2 * np.pi)
    # np.mod can round up to exactly 2 pi for a tiny negative argument, giving -pi
    out = np.where(out <= -np.pi, out + 2 * np.pi, out)
    # angles already in range are returned bit for bit (the formula above rounds them to ulp(pi))
    return np.where((angle > -np.pi) & (angle <= np.pi), angle, out)


def choice(value, name, options):
    """Check that ``value`` is one of ``options``; return it."""
    if value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {value!r}")
    return value
