"""Input checks shared by the maths modules (private).

The public functions call these first, so a bad argument fails at the door
with a message naming it and the limit it broke, never as NaN, a broadcasting
error or a runaway allocation further in.
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Largest number of samples, grid points or configurations one call may allocate.
#: Above it a call refuses with the size it would need (10^8 float64 rows of 5 are 4 GB).
MAX_SAMPLES = 10**8


def finite_array(
    value: Any, name: str, *, last: int | None = None, ndim: Sequence[int] | None = None, allow_nan: bool = False
) -> NDArray[np.float64]:
    """Return ``value`` as a float array after checking it.

    Parameters
    ----------
    value : array_like
        The user's input. ``None``, booleans, strings and objects that are
        not numbers are refused.
    name : str
        Its name, used in the error message.
    last : int, optional
        Required length of the last axis.
    ndim : sequence of int, optional
        Allowed numbers of dimensions.
    allow_nan : bool
        Let NaN entries through (infinities are still refused).

    Returns
    -------
    ndarray of float64
        A new array or the input itself when it already is one.

    Raises
    ------
    ValueError
        If the array is not numeric, has the wrong shape, or holds NaN or inf.

    Examples
    --------
    >>> finite_array([1, 2], "x").tolist()
    [1.0, 2.0]
    >>> finite_array([1.0, float("nan")], "x")
    Traceback (most recent call last):
    ...
    ValueError: x must be finite, got nan at index (1,)
    """
    if value is None or isinstance(value, (str, bytes)):
        raise ValueError(f"{name} must be numeric, got {value!r}")
    try:
        raw = np.asarray(value) if not isinstance(value, np.ndarray) else value
    except ValueError as exc:  # numpy refuses nested sequences of different lengths
        raise ValueError(f"{name} must be a rectangular array (rows of equal length), got {_short(value)}") from exc
    if raw.dtype == bool or raw.dtype.kind in "cUSOVMm":
        if raw.dtype.kind == "O":
            arr = _object_floats(raw, value, name)
            if any(isinstance(v, (bool, np.bool_)) for v in raw.ravel()):
                raise ValueError(f"{name} must be numeric, not boolean, got {_short(value)}")
            raw = arr
        else:
            kind = {"b": "boolean", "c": "complex"}.get(raw.dtype.kind, str(raw.dtype))
            raise ValueError(f"{name} must be numeric, got {kind} values {_short(value)}")
    if raw.dtype.kind in "iuf" and isinstance(value, (list, tuple)) and _has_bool(value):
        # numpy turns [True, 0] into integers: a flag among numbers is a mistake, not the number 1
        raise ValueError(f"{name} must be numeric, not boolean, got {_short(value)}")
    try:
        arr = np.asarray(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {_short(value)}") from exc
    if ndim is not None and arr.ndim not in ndim:
        allowed = " or ".join(str(n) for n in ndim)
        raise ValueError(f"{name} must have {allowed} dimension(s), got shape {arr.shape}")
    if last is not None and (arr.ndim == 0 or arr.shape[-1] != last):
        raise ValueError(f"{name} must have {last} entries along its last axis, got shape {arr.shape}")
    bad_entries = ~np.isfinite(arr) & ~(np.isnan(arr) & allow_nan)  # with allow_nan NaN passes, inf does not
    if np.any(bad_entries):
        bad = np.argwhere(np.atleast_1d(bad_entries))[0]
        raise ValueError(f"{name} must be finite, got {np.atleast_1d(arr)[tuple(bad)]} at index {tuple(bad.tolist())}")
    return arr


def _object_floats(raw: NDArray[Any], value: Any, name: str) -> NDArray[np.float64]:
    """An object array as floats, or the ValueError that says why it is none."""
    try:
        return raw.astype(float)
    except OverflowError as exc:  # a Python int beyond the float range, e.g. 10**400
        raise ValueError(f"{name} must be finite, got an integer beyond +-1.8e308 in {_short(value)}") from exc
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {_short(value)}") from exc


def _has_bool(value: Any, depth: int = 0) -> bool:
    """Whether a nested list or tuple holds a bool anywhere (numpy would have made it an integer)."""
    if isinstance(value, (bool, np.bool_)):
        return True
    if isinstance(value, (list, tuple)) and depth < 32:
        return any(_has_bool(v, depth + 1) for v in value)
    return False


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def finite_scalar(value: Any, name: str, *, unit: str = "") -> float:
    """One finite real number (not a bool, a string, None or an array of several).

    Examples
    --------
    >>> finite_scalar(2, "speed")
    2.0
    >>> finite_scalar(None, "speed", unit="mm/s")
    Traceback (most recent call last):
    ...
    ValueError: speed must be a finite number (mm/s), got None
    """
    what = f"{name} must be a finite number" + (f" ({unit})" if unit else "")
    if isinstance(value, (bool, np.bool_)) or value is None or isinstance(value, (str, bytes)):
        raise ValueError(f"{what}, got {value!r}")
    if isinstance(value, numbers.Real):
        out = float(value)
    else:
        try:
            arr = np.asarray(value)
        except Exception as exc:
            raise ValueError(f"{what}, got {_short(value)}") from exc
        if arr.size != 1 or arr.dtype.kind not in "iuf":  # complex, bool, str, object: not a real number
            raise ValueError(f"{what}, got {_short(value)}")
        out = float(arr.reshape(()))
    if not np.isfinite(out):
        raise ValueError(f"{what}, got {out!r}")
    return out


def positive_scalar(value: Any, name: str, *, unit: str = "", allow_zero: bool = False) -> float:
    """A finite number > 0 (or >= 0 with ``allow_zero``).

    Examples
    --------
    >>> positive_scalar(0.0, "dt", unit="s")
    Traceback (most recent call last):
    ...
    ValueError: dt must be positive, got 0 s
    """
    out = finite_scalar(value, name, unit=unit)
    if out < 0 or (out == 0 and not allow_zero):
        bound = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} must be {bound}, got {out:g}" + (f" {unit}" if unit else ""))
    return out


def integer(value: Any, name: str, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """A Python or numpy integer (not a bool or a float) within ``[minimum, maximum]``.

    Examples
    --------
    >>> integer(3, "n", minimum=1)
    3
    >>> integer(2.0, "n")
    Traceback (most recent call last):
    ...
    ValueError: n must be an integer, got 2.0
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer, got {_short(value)}")
    out = int(value)
    if minimum is not None and out < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {out}")
    if maximum is not None and out > maximum:
        raise ValueError(f"{name} must be <= {maximum}, got {out}")
    return out


def sample_budget(n: float, what: str, *, limit: int = MAX_SAMPLES) -> int:
    """Refuse a request for more than ``limit`` samples before any memory is touched.

    Parameters
    ----------
    n : number
        The count the call would allocate (may be a float estimate, e.g. ``duration / dt``).
    what : str
        What is being counted, for the message, e.g. ``"samples (duration / dt)"``.

    Returns
    -------
    int
        ``n`` rounded up.

    Examples
    --------
    >>> sample_budget(10.0, "samples")
    10
    >>> sample_budget(1e12, "workspace samples")
    Traceback (most recent call last):
    ...
    ValueError: this call would need 1e+12 workspace samples, above the limit of 1e+08 (kin._check.MAX_SAMPLES)
    """
    if not np.isfinite(n) or n > limit:
        raise ValueError(
            f"this call would need {float(n):.3g} {what}, above the limit of {float(limit):.0e} "
            f"(kin._check.MAX_SAMPLES)"
        )
    return int(np.ceil(n))


def choice(value: Any, name: str, options: Sequence[Any]) -> Any:
    """Check that ``value`` is one of ``options``; return it.

    Examples
    --------
    >>> choice("up", "elbow", ("up", "down"))
    'up'
    """
    try:
        ok = bool(value in options)
    except (TypeError, ValueError):  # unhashable, incomparable or array values are simply not among the options
        ok = False
    if not ok or isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {_short(value)}")
    return value


def rng(seed: Any) -> np.random.Generator:
    """A numpy Generator from ``None``, an integer seed or a Generator.

    Examples
    --------
    >>> rng("abc")
    Traceback (most recent call last):
    ...
    ValueError: rng must be None, an integer seed or a numpy.random.Generator, got 'abc'
    """
    if seed is None or isinstance(seed, np.random.Generator):
        return np.random.default_rng(seed)
    if isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_)) and seed >= 0:
        return np.random.default_rng(int(seed))
    raise ValueError(f"rng must be None, an integer seed or a numpy.random.Generator, got {_short(seed)}")


def durations(value: Any, m: int, *, name: str = "durations") -> NDArray[np.float64]:
    """Segment durations (s): a scalar for every segment or shape ``(m,)``, each finite and > 0.

    Examples
    --------
    >>> durations(2.0, 3).tolist()
    [2.0, 2.0, 2.0]
    >>> durations([1.0, 0.0], 2)
    Traceback (most recent call last):
    ...
    ValueError: durations must be positive: segment 1 has duration 0 s
    """
    T = finite_array(value, name, ndim=(0, 1))
    T = np.full(m, float(T)) if T.ndim == 0 else T
    if T.shape != (m,):
        raise ValueError(f"{name} must be a scalar or have shape ({m},) for {m} segments, got {T.shape}")
    if np.any(T <= 0):
        k = int(np.argmax(T <= 0))
        raise ValueError(f"{name} must be positive: segment {k} has duration {T[k]:g} s")
    return T


def flag(value: Any, name: str) -> bool:
    """A yes/no option: ``True`` or ``False`` (a numpy bool too), nothing else.

    Examples
    --------
    >>> flag(False, "strict")
    False
    >>> flag("yes", "strict")
    Traceback (most recent call last):
    ...
    ValueError: strict must be True or False, got 'yes'
    """
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"{name} must be True or False, got {_short(value)}")


def option(value: Any, name: str, options: Sequence[str]) -> str:
    """A string option: ``value`` must be one of the strings ``options`` (anything else is refused the same way).

    Unlike :func:`choice`, an array or another non-string value is refused with the sentence, not compared.

    Examples
    --------
    >>> option("cubic", "kind", ("cubic", "quintic"))
    'cubic'
    >>> option(np.zeros(3), "kind", ("cubic", "quintic"))
    Traceback (most recent call last):
    ...
    ValueError: kind must be one of 'cubic', 'quintic'; got array([0., 0., 0.])
    """
    if not isinstance(value, str) or value not in options:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}; got {_short(value)}")
    return value
