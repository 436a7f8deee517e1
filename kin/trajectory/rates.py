"""Trajectories: velocities through the arm's Jacobians (the task velocity, the resolved joint rates)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..lynx import Lynxmotion


def _joint_rates(
    arm: Lynxmotion, q: NDArray[np.float64], rates: NDArray[np.float64], accels: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Joint velocities, accelerations (rad/s, rad/s^2) and ``Jdot qd`` at the samples, exact to rounding.

    Resolved rate on the exact pose rates and accelerations of the path: ``qd = J^-1 xd`` and
    ``qdd = J^-1 (xdd - Jdot qd)`` (:meth:`kin.lynx.Lynxmotion.joint_rates`, damped only where a singular value
    of the normalised Jacobian is below :data:`kin.lynx.DAMPING`). Rates that overflow come back as inf, for
    the caller's message.
    """
    try:
        qd = arm.joint_rates(q, rates)
        bias = np.einsum("nij,nj->ni", arm.jacobian_dot(q, qd), qd)
        qdd = arm.joint_rates(q, accels - bias)
    except ValueError:
        inf = np.full_like(q, np.inf)
        return inf, inf, inf
    return qd, qdd, bias


def _task_velocity(arm: Lynxmotion, q: NDArray[np.float64], qd: NDArray[np.float64]) -> NDArray[np.float64]:
    """The end-effector velocity ``J(q) qd``, position rows (mm/s), shape (N, 3)."""
    return np.einsum("nij,nj->ni", arm.jacobian(q)[:, :3], qd)
