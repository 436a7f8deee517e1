"""Inverse kinematics along a path: one branch kept without jumps, theta1 carried over the base axis."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._check import finite_array, option
from ..angles import wrap_unchecked
from .ik import _branches
from .model import _TWO_PI, BRANCHES, Elbow, Float, Shoulder

if TYPE_CHECKING:
    from .arm import Lynxmotion


def ik_path(
    arm: Lynxmotion, poses: ArrayLike, q0: ArrayLike | None = None, *, elbow: Elbow = "up", shoulder: Shoulder = "front"
) -> Float:
    """Inverse kinematics along a path, keeping one branch without jumps.

    Each reachable sample takes the solution nearest to the one chosen at the reachable
    sample before it (the rule of ``ik(..., near=...)``), starting from the solution nearest
    to ``q0`` or, without ``q0``, from the named branch (or, if it does not reach the first
    reachable sample, the first of :data:`BRANCHES` that does). Samples that no branch
    reaches are NaN rows and are stepped over: the branch is carried across the gap. The
    sequential choice is computed without a loop over the samples: the per-step "nearest
    successor" maps on the four branches are composed with a parallel prefix scan
    (Hillis-Steele, log2 N numpy steps).

    Parameters
    ----------
    poses : array_like, shape (N, 5)
        Poses along the path (mm, rad).
    q0 : array_like, shape (5,), optional
        Joint vector the path starts from.
    elbow, shoulder : str
        Starting branch when ``q0`` is not given.

    Returns
    -------
    q : ndarray, shape (N, 5)
        Joint angles (rad), continuous along the path: between reachable neighbours every
        joint moves by its wrapped difference (at most pi), never by a 2 pi jump. With
        ``q0`` the first reachable row is the representative nearest to ``q0``.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> line = np.linspace([-300, 0, 300, 0, 0], [300, 0, 300, 0, 0], 7)   # over the base axis
    >>> q = arm.ik_path(line)
    >>> bool(np.allclose(arm.fk(q)[:, :3], line[:, :3], atol=1e-9)), float(np.ptp(q[:, 0]))   # theta1 stays
    (True, 0.0)
    >>> arm.ik(line)[:, 0].round(4)          # sample by sample, the front shoulder swings round by pi
    array([3.1416, 3.1416, 3.1416, 0.    , 0.    , 0.    , 0.    ])
    """
    elbow_ = option(elbow, "elbow", ("up", "down"))
    shoulder_ = option(shoulder, "shoulder", ("front", "back"))
    P = finite_array(poses, "poses", last=5, ndim=(2,))
    start_q = None if q0 is None else finite_array(q0, "q0", last=5, ndim=(1,))
    out = np.full(P.shape, np.nan)
    S, _ = _branches(arm, P)
    valid = ~np.isnan(S[..., 0])
    reach = np.flatnonzero(valid.any(axis=1))  # samples that some branch reaches
    if len(reach) == 0:
        return out
    S, valid = S[reach], valid[reach]
    S = _carry_theta1_on_axis(arm, P[reach], S, valid, None if start_q is None else float(start_q[0]))
    if start_q is None:
        named = BRANCHES.index((shoulder_, elbow_))
        start = named if valid[0, named] else int(np.argmax(valid[0]))
    else:
        start = int(np.argmin(np.where(valid[0], np.sum(wrap_unchecked(S[0] - start_q) ** 2, axis=-1), np.inf)))
    # maps[i, a]: the branch at reachable sample i+1 nearest to branch a at sample i (only valid branches;
    # from an invalid a the entry is never used, as the scan only ever visits valid branches)
    step = np.empty((len(S) - 1, 4, 4))
    for a in range(4):  # the 16 pairs of branches, each over all samples: (M, 5) temporaries, not (M, 4, 4, 5)
        for b in range(4):
            cost = np.sum(wrap_unchecked(S[:-1, a] - S[1:, b]) ** 2, axis=-1)
            step[:, a, b] = np.where(valid[1:, b], np.nan_to_num(cost, nan=np.inf), np.inf)
    maps = np.argmin(step, axis=2)
    offset = 1
    while offset < len(maps):  # Hillis-Steele scan: maps[i] <- maps[i] o maps[i - offset]
        maps = np.concatenate([maps[:offset], np.take_along_axis(maps[offset:], maps[:-offset], axis=1)])
        offset *= 2
    branch = np.concatenate([[start], maps[:, start]])
    Q = S[np.arange(len(reach)), branch]
    # unwrap: each joint moves by its wrapped difference (the rule of ik(near=...), -pi counted as +pi), from
    # the representative nearest to q0; then each row is its own solution plus whole turns (no drift)
    first = Q[0] if start_q is None else start_q + wrap_unchecked(Q[0] - start_q)
    moved = first + np.concatenate([np.zeros((1, 5)), np.cumsum(wrap_unchecked(np.diff(Q, axis=0)), axis=0)])
    out[reach] = Q + _TWO_PI * np.round((moved - Q) / _TWO_PI)
    return out


def _carry_theta1_on_axis(
    arm: Lynxmotion, P: Float, S: Float, valid: NDArray[np.bool_], theta1_0: float | None
) -> Float:
    """Branches ``S`` (M, 4, 5) of the reachable samples ``P`` (M, 5), with theta1 carried over the base axis.

    Where the end of the chain is on the base axis (within the reach tolerance) theta1 moves nothing, and
    ``atan2(0, 0) = 0`` would swing the arm round there by up to pi/2 in one sample. Such a sample takes
    the theta1 of the sample before it (after it, at the start of a path; a path all on the axis keeps that
    of its first sample), front and back shoulder alike:
    the other joints do not depend on theta1 there, so every sample is still solved exactly. With a
    starting joint vector, the samples on the axis at the start keep its theta1 (``theta1_0``).
    """
    free = np.hypot(P[:, 0], P[:, 1]) <= arm._g.tol
    if not free.any():
        return S
    k = np.arange(len(P))
    before = np.maximum.accumulate(np.where(free, -1, k))
    after = np.minimum.accumulate(np.where(free, len(P), k)[::-1])[::-1]
    # a path all on the axis keeps the theta1 of its first sample
    src = np.where(before >= 0, before, np.where(after < len(P), after, 0))[free]
    front = np.arctan2(P[src, 1], P[src, 0])
    theta1 = wrap_unchecked(np.stack([front, front, front + np.pi, front + np.pi], axis=1))
    if theta1_0 is not None:  # on the axis any theta1 reaches the pose, with either shoulder's other joints
        theta1 = np.where((before[free] < 0)[:, None], wrap_unchecked(np.array(theta1_0)), theta1)
    S = S.copy()
    S[free, :, 0] = np.where(valid[free], theta1, np.nan)
    return S
