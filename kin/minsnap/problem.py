"""Minimum snap: the problem as given (waypoints, durations, end derivatives), checked and scaled."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import durations as _positive_durations
from .._check import finite_array, integer
from .cost import _tables
from .options import _NAMES, ACCURACY, FLOAT_EXPONENT_LIMIT, MAX_ORDER, MAX_SEGMENTS, Derivative, _derivative_order

if TYPE_CHECKING:  # pragma: no cover
    pass


# ----------------------------------------------------------------------------- inputs
class _Inputs(NamedTuple):
    W: NDArray[np.float64]  # (M + 1, D)
    T: NDArray[np.float64]  # (M,)
    r: int
    n: int
    v0: NDArray[np.float64]  # (k0, D) start derivatives 1..k0
    v1: NDArray[np.float64]  # (k1, D) end derivatives 1..k1


def _waypoints(waypoints: ArrayLike) -> NDArray[np.float64]:
    """Waypoints as (M + 1, D), at least 2 and at most MAX_SEGMENTS + 1 of them."""
    W = finite_array(waypoints, "waypoints", ndim=(1, 2))
    W = W[:, None] if W.ndim == 1 else W
    if len(W) < 2:
        raise ValueError(f"min_snap needs at least 2 waypoints, got {len(W)}")
    if W.shape[1] == 0:
        raise ValueError("waypoints must have at least one coordinate, got shape (N, 0)")
    if len(W) - 1 > MAX_SEGMENTS:
        raise ValueError(
            f"{len(W)} waypoints make {len(W) - 1} segments, above the limit of {MAX_SEGMENTS} "
            f"(kin.minsnap.MAX_SEGMENTS)"
        )
    return W


def _ends(value: ArrayLike | None, name: str, D: int, r: int) -> NDArray[np.float64]:
    """The given end derivatives 1..k (k <= r - 1) at the first or last waypoint, shape (k, D); rest by default."""
    where = "first" if name == "start" else "last"
    if value is None:
        return np.zeros((r - 1, D))
    v = finite_array(value, name, ndim=(1, 2))
    if v.ndim == 1 and v.size == 0:
        return np.zeros((0, D))
    if v.ndim == 1 and D == 1:
        v = v[:, None]
    if v.ndim != 2 or v.shape[1] != D or v.shape[0] > r - 1:
        raise ValueError(
            f"{name} must have shape (k, {D}): derivatives 1..k at the {where} waypoint with "
            f"k <= {r - 1} for minimum {_NAMES[r]}; got shape {np.shape(value)}"
        )
    return v


def _inputs(
    waypoints: ArrayLike,
    durations: ArrayLike,
    order: int | None,
    start: ArrayLike | None,
    end: ArrayLike | None,
    derivative: Derivative,
    prefix: str = "",
) -> _Inputs:
    """The problem as given, checked: waypoints, durations, derivative r, order n and end derivatives."""
    r = _derivative_order(derivative)
    W = _waypoints(waypoints)
    M, D = len(W) - 1, W.shape[1]
    T = finite_array(durations, "durations", ndim=(0, 1))
    if T.ndim == 1 and T.shape != (M,):
        raise ValueError(f"durations must have shape ({M},) for {M + 1} waypoints, got {T.shape}")
    T = _positive_durations(T, M)
    if order is None:
        n = 2 * r - 1
    else:
        n = integer(order, "order")
        if n < r:
            raise ValueError(
                f"order must be >= {r} for minimum {_NAMES[r]} (the cost is the integral of the "
                f"squared derivative {r}), got {n}"
            )
        if n > MAX_ORDER:
            raise ValueError(
                f"order must be <= {MAX_ORDER} (kin.minsnap.MAX_ORDER): the problem grows with the "
                f"order and monomials above it lose their precision; got {n}"
            )
    v0, v1 = _ends(start, "start", D, r), _ends(end, "end", D, r)
    inp = _Inputs(W, T, r, n, v0, v1)
    _check_range(inp, prefix)
    free = (M + 1) * (r - 1) - len(v0) - len(v1) + M * (n + 1 - 2 * r)
    if free < 0:
        raise ValueError(
            f"order {n} is too low for these constraints: {M} segment(s) of {n + 1} coefficients "
            f"cannot meet {M * (n + 1) - free} conditions (k = {len(v0)} at the start, {len(v1)} at the "
            f"end); raise the order or give fewer end derivatives"
        )
    if M + 1 + len(v0) + len(v1) < r:
        raise ValueError(
            f"the minimum is not unique: {M + 1} waypoints and {len(v0) + len(v1)} end derivatives "
            f"leave polynomials of degree < {r} (zero {_NAMES[r]}) free; give at least "
            f"{r - M - 1} start or end derivatives in total"
        )
    return inp


def _log_scale(inp: _Inputs) -> float:
    """log10 of the largest normalised quantity the data carry (waypoints, end derivatives x T^i)."""
    logs = [float(np.log10(np.abs(inp.W).max())) if np.any(inp.W) else 0.0]
    for v, T in ((inp.v0, inp.T[0]), (inp.v1, inp.T[-1])):
        for i, row in enumerate(v, start=1):
            if np.any(row):
                logs.append(float(np.log10(np.abs(row).max())) + i * float(np.log10(T)))
    return max(logs)


def _check_range(inp: _Inputs, prefix: str = "") -> None:
    """Refuse data whose trajectory could not be held in floating point, in the user's terms."""
    log_s = _log_scale(inp)
    log_t = float(np.max(np.abs(np.log10(inp.T))))
    need = 2 * abs(log_s) + (2 * inp.n - 1) * log_t
    if need > FLOAT_EXPONENT_LIMIT:
        raise ValueError(
            f"{prefix}durations from {inp.T.min():.3g} s to {inp.T.max():.3g} s with waypoints of size "
            f"{10**log_s:.3g} mm are outside the floating-point range of order-{inp.n} polynomials "
            f"in local time (coefficients ~ S / T^j and squared integrals ~ S^2 / T^(2j - 1), "
            f"j <= {inp.n}: 2 |log10 S| + {2 * inp.n - 1} |log10 T| = {need:.0f} > "
            f"{FLOAT_EXPONENT_LIMIT:.0f}); express time or distance in other units (e.g. ms or m)"
        )


def _spread(T: NDArray[np.float64], limit: float, method: str) -> float:
    """The ratio of the longest to the shortest duration, refused above the ratio a solver is verified to."""
    spread = float(T.max() / T.min())
    if spread > limit:
        raise ValueError(
            f"durations spread over a ratio of {spread:.3g} between the longest and the shortest "
            f"segment, above {limit:.0e}, the ratio up to which the {method} solver is verified to a "
            f"relative accuracy of {ACCURACY:.0e} (about 1e-12 measured); the answer cannot be guaranteed "
            f"beyond it: even out the durations or split the motion"
        )
    return spread


# ----------------------------------------------------------------------------- scaling (both methods)
@dataclass(frozen=True)
class _Scaled:
    """The reduced problem in nondimensional units, with its analytic scaling.

    Lengths are in units of ``L`` (largest waypoint step), times in units of the shortest duration.
    The unknowns ``x[j, i]`` are the derivatives ``i + 1`` at knot ``j`` in units of the knot's own
    time scale ``h[j]`` (shorter neighbour), divided by ``beta[j] = h[j]^((2r-1)/2)``; segment ``k``'s
    cost rows are multiplied by ``alpha[k] = Tn[k]^((1-2r)/2)``. Then every entry is at most 1 and
    the short segments' rows are O(1).
    """

    inp: _Inputs
    L: float
    Tref: float
    Tn: NDArray[np.float64]  # (M,) durations / Tref
    h: NDArray[np.float64]  # (M + 1,) knot time scales
    alpha: NDArray[np.float64]  # (M,)
    beta: NDArray[np.float64]  # (M + 1,)
    dP: NDArray[np.float64]  # (M, D) waypoint steps / L
    left: NDArray[np.float64]  # (M, q) (Tn / h[:-1])^i, i = 1..q: knot units -> segment's normalised time
    right: NDArray[np.float64]  # (M, q) (Tn / h[1:])^i
    fixed: NDArray[np.bool_]  # (M + 1, q) given end derivatives
    fixed_x: NDArray[np.float64]  # (M + 1, q, D) their scaled values (0 elsewhere)
    spread: float


def _scale(inp: _Inputs) -> _Scaled:
    """The problem in units of its shortest duration and its largest step, each knot scaled (both methods)."""
    W, T, r = inp.W, inp.T, inp.r
    M, D, q = len(T), W.shape[1], r - 1
    Tref = float(T.min())
    Tn = T / Tref
    dW = np.diff(W, axis=0)
    # the length scale: the largest step, or a given end derivative over its segment (as a length)
    ends = [
        float(np.abs(v[i]).max()) * float(Tk) ** (i + 1)
        for v, Tk in ((inp.v0, T[0]), (inp.v1, T[-1]))
        for i in range(len(v))
    ]
    L = max([float(np.abs(dW).max())] + ends)
    L = L if L > 0 else 1.0
    h = np.empty(M + 1)
    h[0], h[-1] = Tn[0], Tn[-1]
    h[1:-1] = np.minimum(Tn[:-1], Tn[1:])
    i = np.arange(1, r)
    fixed = np.zeros((M + 1, q), dtype=bool)
    fixed_x = np.zeros((M + 1, q, D))
    beta = h ** ((2 * r - 1) / 2)
    for j, v in ((0, inp.v0), (M, inp.v1)):
        k = len(v)
        fixed[j, :k] = True
        # physical derivative v_i -> units L / Tref^i -> knot units h^i -> divided by beta
        fixed_x[j, :k] = v * ((Tref * h[j]) ** i[:k] / L)[:, None] / beta[j]
    return _Scaled(
        inp,
        L,
        Tref,
        Tn,
        h,
        Tn ** ((1 - 2 * r) / 2),
        beta,
        dW / L,
        (Tn / h[:-1])[:, None] ** i,
        (Tn / h[1:])[:, None] ** i,
        fixed,
        fixed_x,
        float(T.max() / Tref),
    )


def _hermite(S: _Scaled, x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Scaled knot unknowns ``x`` (M + 1, q, D) -> every segment's normalised Hermite data (M, 2r, D)."""
    r = S.inp.r
    y = x * S.beta[:, None, None]
    U = np.zeros((len(S.Tn), 2 * r, x.shape[2]))
    U[:, r] = S.dP
    U[:, 1:r] = S.left[:, :, None] * y[:-1]
    U[:, r + 1 :] = S.right[:, :, None] * y[1:]
    return U


def _taylor(
    S: _Scaled, U: NDArray[np.float64], bubbles: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Nondimensional Taylor coefficients about both ends, shape (M, n' + 1, D), from Hermite data and bubbles."""
    tab = _tables(S.inp.r, S.inp.n)
    c, e = tab.B0 @ U, tab.B1 @ U
    if bubbles is not None and bubbles.shape[1]:
        c += tab.Bb0 @ bubbles
        e += tab.Bb1 @ bubbles
    return c, e
