"""Velocity kinematics of the 3-RRR robot: the Jacobians A and B (Eq. 41 differentiated) and its singularities."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .._check import finite_array
from .model import CONSISTENCY_TOL, PHI, Float, Mode

if TYPE_CHECKING:
    from .robot import Planar3RRR


def _jacobians(robot: Planar3RRR, x: Float, y: Float, alpha: Float, theta: Float) -> tuple[Float, Float, Float]:
    """A, B and the passive links n_i (unchecked)."""
    ang = alpha[..., None] + PHI
    p = robot.r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)  # P_i - C
    s = robot.SA * np.stack([np.cos(theta), np.sin(theta)], axis=-1)  # E_i - B_i
    n = np.stack([x, y], axis=-1)[..., None, :] + p - robot._base - s  # P_i - E_i
    A = np.concatenate([n, (p[..., 0] * n[..., 1] - p[..., 1] * n[..., 0])[..., None]], axis=-1)
    B = (s[..., 0] * n[..., 1] - s[..., 1] * n[..., 0])[..., None] * np.eye(3)
    return A, B, n


def jacobians(robot: Planar3RRR, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, theta: ArrayLike) -> tuple[Float, Float]:
    """The velocity Jacobians ``A`` and ``B`` of ``A [xd, yd, alphad] = B thetad``.

    Differentiating each loop equation ``|P_i - E_i|^2 = L^2`` gives, with the passive link
    ``n_i = P_i - E_i``, the platform arm ``p_i = P_i - C`` and the actuated link
    ``s_i = E_i - B_i`` (all in mm),

    ``n_i . Cdot + (p_i x n_i)_z alphadot = (s_i x n_i)_z thetadot_i``.

    Parameters
    ----------
    x, y, alpha : array_like
        Pose (mm, mm, rad), broadcast together, shape (...).
    theta : array_like, shape (..., 3)
        Actuated angles of a working mode of that pose (rad): every leg must close to
        :data:`CONSISTENCY_TOL` (relative to ``S_A + L``).

    Returns
    -------
    A : ndarray, shape (..., 3, 3)
        Rows ``[n_ix, n_iy, (p_i x n_i)_z]`` (mm, mm, mm^2).
    B : ndarray, shape (..., 3, 3)
        ``diag((s_i x n_i)_z)`` (mm^2).

    Raises
    ------
    ValueError
        If ``theta`` does not close the legs at the pose (not a configuration of the robot).

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> A, B = robot.jacobians(0.0, 0.0, 0.0, robot.ik(0.0, 0.0, 0.0))
    >>> A.shape, np.diag(B).round(1).tolist()
    ((3, 3), [-19657.1, -19657.1, -19657.1])
    """
    x, y, alpha = robot._pose(x, y, alpha)
    theta = finite_array(theta, "theta", last=3)
    try:
        shape = np.broadcast_shapes(x.shape, theta.shape[:-1])
    except ValueError as exc:
        raise ValueError(f"theta of shape {theta.shape} does not match poses (x, y, alpha) of shape {x.shape}") from exc
    x, y, alpha = (np.broadcast_to(v, shape) for v in (x, y, alpha))
    A, B, n = _jacobians(robot, x, y, alpha, theta)
    gap = np.abs(np.hypot(n[..., 0], n[..., 1]) - robot.L)
    limit = CONSISTENCY_TOL * (robot.SA + robot.L)
    if np.any(gap > limit):
        where = np.unravel_index(int(np.argmax(gap)), gap.shape)
        leg = where[-1] + 1
        raise ValueError(
            f"theta does not close the legs at the pose (x, y, alpha): leg {leg} has "
            f"|P{leg} - E{leg}| = {np.hypot(*n[where]):.6g} mm where L = {robot.L:g} mm "
            f"(tolerance {limit:.3g} mm); use theta from ik"
        )
    return A, B


def singularity(
    robot: Planar3RRR, x: ArrayLike, y: ArrayLike, alpha: ArrayLike, mode: Mode = "+++"
) -> tuple[Float, Float]:
    """Dimensionless distances from the two kinds of singularity, vectorised over poses.

    Parameters
    ----------
    x, y, alpha : array_like
        Pose (mm, mm, rad).
    mode : str
        Working mode (:data:`MODES`).

    Returns
    -------
    type1 : ndarray
        ``min_i |sin|`` of the angle between actuated and passive link: 0 when a leg is fully
        stretched or folded (``B`` singular: the platform loses a freedom). NaN where
        unreachable (for arrays; a single unreachable pose raises :class:`kin.Unreachable`).
    type2 : ndarray
        ``det A`` with each row scaled by ``L`` and the moment column by ``r`` (signed, so that
        its zero contour over a grid is the locus): 0 when the three passive links meet in one
        point or are parallel (``A`` singular: the platform gains a freedom).

    Examples
    --------
    >>> robot = Planar3RRR()
    >>> [round(float(v), 4) for v in robot.singularity(0.0, 0.0, 0.0, "+++")]
    [0.8895, 2.4553]
    """
    theta = robot.ik(x, y, alpha, mode)
    x, y, alpha = robot._pose(x, y, alpha)
    bad = np.isnan(theta).any(axis=-1)  # out of reach: NaN, and no NaN through det
    A, B, _ = _jacobians(robot, x, y, alpha, np.nan_to_num(theta))
    type1 = np.min(np.abs(np.diagonal(B, axis1=-2, axis2=-1)), axis=-1) / (robot.SA * robot.L)
    A = A / robot.L
    A[..., 2] /= robot.r
    return np.where(bad, np.nan, type1), np.where(bad, np.nan, np.linalg.det(A))
