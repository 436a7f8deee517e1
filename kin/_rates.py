r"""Resolved rates of the Lynxmotion arm from the structure of its scaled Jacobian (private).

With the position rows divided by the reach :math:`\ell = L_1 + L_2 + L_3`, the analytic Jacobian
:math:`J_s` of the pose ``[x, y, z, psi, mu]`` splits, once its x and y rows are turned by
``-theta1``, into three blocks: the tangential row, moved by theta1 alone with the entry ``u / l``
(``u`` the signed radial distance of the end of the chain); the 3 x 3 block ``P`` of the radial, z
and psi rows on theta2..theta4 (the arm in its plane); and the roll ``mu = theta5``, entry 1. Its
singular values are therefore ``|u| / l``, 1 and those of ``P``, whose product is
:math:`|\det P| = L_1 L_2 |\sin\theta_3| / \ell^2` (:math:`\det J = -L_1 L_2 \sin\theta_3\, u`).

So each singularity has its own singular value: ``|u| / l`` is the distance from the base axis, and
the smallest of ``P``, computed as :math:`|\det P| / (\sigma_1 \sigma_2)` from the closed-form
determinant (exactly 0 at a stretched or folded elbow, accurate to rounding near one, where an SVD
would leave it at the noise of ``1e-16``), measures the elbow. :meth:`kin.lynx.Lynxmotion.singularity`
and :meth:`kin.lynx.Lynxmotion.joint_rates` read the same numbers against the same threshold.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

Float = NDArray[np.float64]


class Blocks(NamedTuple):
    """The scaled Jacobian of a batch of N configurations, in the arm's plane."""

    cos1: Float  #: (N,) cos(theta1)
    sin1: Float  #: (N,) sin(theta1)
    radial: Float  #: (N,) u / l, the tangential block (signed)
    U: Float  #: (N, 3, 3) left singular vectors of P
    s: Float  #: (N, 3) singular values of P, descending; the last from the closed-form determinant
    Vt: Float  #: (N, 3, 3) right singular vectors of P (rows)


def blocks(J: Float, theta1: Float, elbow: Float, reach: float) -> Blocks:
    """Split the analytic Jacobians ``J`` (N, 5, 5) given theta1 (N,) and ``-L1 L2 sin(theta3)`` (N,) (mm^2).

    Examples
    --------
    >>> from kin import Lynxmotion
    >>> arm, q = Lynxmotion(), np.array([[0.3, 0.8, -0.7, 0.2, 0.1]])
    >>> b = blocks(arm.jacobian(q), q[:, 0], -300 * 300 * np.sin(q[:, 2]), 750.0)
    >>> scaled = arm.jacobian(q)[0] / [[750], [750], [750], [1], [1]]
    >>> bool(np.allclose(sorted([*b.s[0], abs(b.radial[0]), 1.0]), np.linalg.svd(scaled)[1][::-1]))
    True
    """
    c, s = np.cos(theta1), np.sin(theta1)
    radial = (c[:, None] * J[:, 0, 1:4] + s[:, None] * J[:, 1, 1:4]) / reach
    P = np.stack([radial, J[:, 2, 1:4] / reach, J[:, 3, 1:4]], axis=1)
    U, sv, Vt = np.linalg.svd(P)
    top = sv[:, 0] * sv[:, 1]
    # |det P| / (s1 s2): exact at the elbow singularities, where P's SVD leaves rounding noise
    with np.errstate(divide="ignore", invalid="ignore"):
        sv[:, 2] = np.where(top > 0, np.abs(elbow) / reach**2 / np.where(top > 0, top, 1.0), 0.0)
    u = (c * J[:, 1, 0] - s * J[:, 0, 0]) / reach  # the theta1 column is u (-sin, cos) / l
    return Blocks(c, s, u, U, sv, Vt)


def gain(sigma: Float, lam: float) -> Float:
    """Damped inverse of singular values: ``1 / sigma`` at or above ``lam``, ``sigma / lam^2`` below."""
    big = np.maximum(np.abs(sigma), lam)
    return sigma / big / big


def resolve(b: Blocks, xd: Float, reach: float, lam: float) -> Float:
    """Joint rates (N, 5) for scaled pose rates: the damped pseudo-inverse block by block (rad/s)."""
    vx, vy = xd[:, 0] / reach, xd[:, 1] / reach
    qd = np.empty_like(xd)
    qd[:, 0] = gain(b.radial, lam) * (b.cos1 * vy - b.sin1 * vx)
    plane = np.stack([b.cos1 * vx + b.sin1 * vy, xd[:, 2] / reach, xd[:, 3]], axis=1)
    coeff = gain(b.s, lam) * np.einsum("nji,nj->ni", b.U, plane)
    qd[:, 1:4] = np.einsum("nij,ni->nj", b.Vt, coeff)
    qd[:, 4] = gain(np.ones(1), lam)[0] * xd[:, 4]
    return qd


def smallest(b: Blocks) -> Float:
    """The smallest scaled singular value of each configuration, (N,)."""
    return np.minimum(np.minimum(np.abs(b.radial), b.s[:, 2]), 1.0)
