"""Trajectories: the kinds, profiles and limits, and the checks of the arguments every generator shares."""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .._check import finite_array
from ..lynx import Lynxmotion

Kind = Literal["cubic", "quintic"]
Profile = Literal["constant", "trapezoid"]
Space = Literal["joint", "task"]

#: Most samples one trajectory may hold. The IK along a path needs about 3 kB per sample on the way
#: (four branches, their distances), so 10^6 samples are about 3 GB and 10 s; above it a call refuses,
#: naming the number of samples it would need.
MAX_SAMPLES = 10**6

#: The trapezoid's default ramp: it reaches ``speed`` in this time (s), i.e. ``accel = speed / 0.5 s``.
DEFAULT_RAMP_TIME = 0.5

#: Shortest straight segment (mm): keyframes closer than this are "at the same position".
MIN_LENGTH = 1e-9

#: Largest joint angle a keyframe may hold (rad): beyond, the angle itself has lost its precision.
MAX_JOINT_ANGLE = 1e6

#: Sample times: a segment of ``T`` s gets ``ceil(T / dt - DT_SLACK)`` intervals, so that a duration that
#: is a whole number of steps up to rounding does not get one interval more.
DT_SLACK = 1e-9

#: Breaks of a motion closer than this fraction of its duration are one break; arc lengths this fraction
#: beyond a leg's length still count as on it.
BREAK_RTOL = 1e-12

#: Consecutive path geometries join when the end of one and the start of the next differ by less than this
#: fraction of their size (poses in mm and rad, at least 1).
JOIN_RTOL = 1e-9

#: The end effector's velocity ``J(q) qd`` along a path must match the path's own rate to this fraction of
#: the largest rate (a path through a singularity that needs unbounded joint rates is refused, not damped).
RATE_RTOL = 1e-6


# ------------------------------------------------------------------------------------------ checks
def _arm(arm: object) -> Lynxmotion:
    if not isinstance(arm, Lynxmotion):
        raise ValueError(f"arm must be a kin.lynx.Lynxmotion, got {type(arm).__name__} {arm!r:.40}")
    return arm


def _flag(value: object, name: str) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r:.40}")
    return bool(value)


def _text(value: object, name: str) -> str:
    if not isinstance(value, str):
        raise ValueError(f"{name} must be a string, got {type(value).__name__} {value!r:.40}")
    return value


def _joint_vector(value: object, name: str) -> NDArray[np.float64]:
    q = finite_array(value, name, last=5, ndim=(1,))
    if np.abs(q).max() > MAX_JOINT_ANGLE:
        raise ValueError(f"{name} must hold angles below {MAX_JOINT_ANGLE:g} rad in size, got {np.abs(q).max():g} rad")
    return q


def _keyframe_array(value: object, name: str, *, at_least: int = 1) -> NDArray[np.float64]:
    P = finite_array(value, name, last=5, ndim=(2,))
    if len(P) < at_least:
        raise ValueError(f"{name} must hold at least {at_least} pose(s) (rows of 5), got {len(P)}")
    return P


def _norms(v: NDArray[np.float64]) -> NDArray[np.float64]:
    """Euclidean norms along the last axis of (..., 3) vectors, without overflow (hypot)."""
    return np.hypot(np.hypot(v[..., 0], v[..., 1]), v[..., 2])
