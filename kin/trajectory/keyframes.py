"""Trajectories: the keyframes' joint vectors and the sample times every generator uses."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, option, positive_scalar
from ..errors import Unreachable
from ..lynx import Lynxmotion
from .options import DT_SLACK, MAX_SAMPLES, _arm, _flag, _keyframe_array


# ------------------------------------------------------------------------------------------ generators
def keyframe_joints(
    arm: Lynxmotion,
    keyframes: ArrayLike,
    *,
    limits: bool = True,
    elbow: Literal["up", "down"] = "up",
    shoulder: Literal["front", "back"] = "front",
) -> NDArray[np.float64]:
    """Check a task (Eq. 21: every keyframe in the workspace) and return the joint vector of every keyframe.

    Each keyframe is a state vector ``[x, y, z, psi, mu]`` (Eq. 20).

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    keyframes : array_like, shape (K, 5)
        Poses ``[x, y, z, psi, mu]`` (mm, rad), K >= 1.
    limits : bool
        Require every keyframe solution to lie within the joint ranges.
    elbow, shoulder : str
        Preferred branch (see :meth:`kin.lynx.Lynxmotion.ik`).

    Returns
    -------
    q : ndarray, shape (K, 5)

    Raises
    ------
    kin.Unreachable
        Naming the first keyframe that cannot be reached (within the ranges).

    Examples
    --------
    >>> from kin.report import TABLE2
    >>> keyframe_joints(Lynxmotion(L3=0.0), TABLE2).shape
    (5, 5)
    """
    arm = _arm(arm)
    P = _keyframe_array(keyframes, "keyframes")
    limits = _flag(limits, "limits")
    option(elbow, "elbow", ("up", "down"))
    option(shoulder, "shoulder", ("front", "back"))
    far = _beyond_reach(arm, P)
    if far < len(P):
        x, y, z = P[far, :3]
        raise Unreachable(
            f"keyframe K{far} cannot be reached: the point ({x:.4g}, {y:.4g}, {z:.4g}) mm is beyond "
            f"the arm's reach of {_reach(arm):g} mm from its base"
        )
    q = arm.ik(P, elbow=elbow, shoulder=shoulder, limits=limits)
    bad = np.isnan(q[:, 0])
    if bad.any():
        k = int(np.argmax(bad))
        try:
            arm.ik(P[k], elbow=elbow, shoulder=shoulder, limits=limits)
        except Unreachable as exc:
            raise Unreachable(f"keyframe K{k} cannot be reached: {exc}") from None
    return q


def _reach(arm: Lynxmotion) -> float:
    return arm.d1 + arm.L1 + arm.L2 + arm.L3


def _beyond_reach(arm: Lynxmotion, poses: NDArray[np.float64]) -> int:
    """Index of the first pose whose position no configuration can reach (a bound, no IK), or len(poses)."""
    far = np.abs(poses[:, :3]).max(axis=1) > _reach(arm)
    return int(np.argmax(far)) if far.any() else len(poses)


def sample_times(breaks: ArrayLike, dt: float) -> NDArray[np.float64]:
    """Sample times with spacing <= ``dt`` that include every break exactly (vectorised).

    Parameters
    ----------
    breaks : array_like, shape (M + 1,)
        Increasing times (s) that must be samples (keyframes, corners of a speed profile, ...).
    dt : float
        Largest spacing (s), > 0.

    Returns
    -------
    ndarray, shape (N,)

    Raises
    ------
    ValueError
        Above :data:`MAX_SAMPLES` samples, naming how many the call would need.

    Examples
    --------
    >>> sample_times([0.0, 1.0, 1.25], 0.4).tolist()
    [0.0, 0.3333333333333333, 0.6666666666666666, 1.0, 1.25]
    """
    b = finite_array(breaks, "breaks", ndim=(1,))
    with np.errstate(over="ignore"):  # breaks 2e308 apart: a span of inf s, refused below for its samples
        T = np.diff(b)
    if len(b) < 2 or np.any(T <= 0):
        raise ValueError(f"breaks must hold at least 2 increasing times, got {b.tolist()[:6]}")
    dt = positive_scalar(dt, "dt", unit="s")
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        need = float(np.sum(np.ceil(T / dt))) + 1
    if not need <= MAX_SAMPLES:
        raise ValueError(
            f"this call would need {need:.3g} samples (duration {float(b[-1]) - float(b[0]):g} s / dt {dt:g} s), "
            f"above the limit of {MAX_SAMPLES:.0e} samples per trajectory (kin.trajectory.MAX_SAMPLES)"
        )
    n = np.maximum(1, np.ceil(T / dt - DT_SLACK).astype(np.int64))
    seg = np.repeat(np.arange(len(T)), n)
    local = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    t = b[seg] + T[seg] * local / n[seg]
    return np.append(t, b[-1])


def _times(times: object, breaks: NDArray[np.float64]) -> NDArray[np.float64]:
    """Sample times given by the caller: strictly increasing, within the motion's breaks, at most MAX_SAMPLES."""
    t = np.atleast_1d(finite_array(times, "times", ndim=(0, 1)))
    if len(t) == 0 or np.any(np.diff(t) <= 0):
        raise ValueError(f"times must hold at least one time, strictly increasing, got {t.tolist()[:6]}")
    if len(t) > MAX_SAMPLES:
        raise ValueError(f"times holds {len(t)} samples, above the limit of {MAX_SAMPLES:.0e} per trajectory")
    if t[0] < breaks[0] or t[-1] > breaks[-1]:
        raise ValueError(
            f"times must lie within the trajectory [{breaks[0]:g}, {breaks[-1]:g}] s, got [{t[0]:g}, {t[-1]:g}] s"
        )
    return t


#: Largest rate or acceleration entry a motion may have: the checks after it square and sum them (norms, speed^2).
_SQUARE_LIMIT = 1e150


def _finite_or_refuse(arrays: Sequence[NDArray[np.float64]], why: str, limit: float = math.inf) -> None:
    if not all(np.all(np.abs(a) <= limit) for a in arrays):  # NaN fails too
        raise ValueError(why)
