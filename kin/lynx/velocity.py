"""Velocity kinematics of the arm: the analytic and geometric Jacobians, det J, singularities, resolved rates."""

from __future__ import annotations

import math
import warnings
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike, NDArray

from .. import _rates
from .._check import finite_array, flag, positive_scalar
from ..errors import DampedWarning
from .checks import _five, _joint_array
from .model import DAMPING, SINGULAR_TOL, SINGULARITIES, Float
from .symbolic import (
    _SINGLE,
    _det_factored,
    _det_fn,
    _fill,
    _geometric_fn,
    _jacobian_dot_fn,
    _jacobian_fn,
    _numbers,
    _symbolic_jacobian,
)

# the single call's functions under one name each: the module-attribute lookups are ~5% of a 1.4 us call
_isfinite, _fromiter = math.isfinite, np.fromiter

if TYPE_CHECKING:
    from .arm import Lynxmotion

_SINGULARITY_NAMES = np.array(
    [" and ".join(n for b, n in enumerate(SINGULARITIES) if code >> b & 1) or None for code in range(8)], dtype=object
)


def _batch(q: ArrayLike, name: str = "q") -> tuple[Float, bool]:
    Q = _joint_array(q, name)
    return (Q[None], True) if Q.ndim == 1 else (Q, False)


def jacobian(arm: Lynxmotion, q: ArrayLike) -> Float:
    r"""The analytic Jacobian :math:`J = \partial [x, y, z, \psi, \mu] / \partial q` of the pose of Eq. 6.

    Differentiated with sympy from the symbolic chain that gives :meth:`fk` (Eq. 3) and lambdified
    (cse), so the two cannot drift. :math:`J\dot q` is the rate of the pose: the velocity of the end
    of the chain (mm/s) and the rates of the pitch and roll (rad/s).

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).

    Returns
    -------
    J : ndarray, shape (5, 5) or (N, 5, 5)
        Rows x, y, z (mm/rad), psi, mu (1); columns theta1..theta5.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.jacobian([0, 0, 0, 0, 0]) + 0.0       # stretched along x: the elbow is singular
    array([[  0., 150., 150., 150.,   0.],
           [600.,   0.,   0.,   0.,   0.],
           [  0., 600., 300.,   0.,   0.],
           [  0.,   1.,   1.,   1.,   0.],
           [  0.,   0.,   0.,   0.,   1.]])
    """
    if type(q) is list and len(q) == 5:  # five Python floats, the usual single call: _five's first test, inline
        a, b, c, d, e = q
        if type(a) is type(b) is type(c) is type(d) is type(e) is float and _isfinite(a + b + c + d + e):
            return _fromiter(_SINGLE.jacobian(q, arm._dims), float, 25).reshape(5, 5)  # floats only
    one = _five(q)
    if one is not None:
        return np.fromiter(_SINGLE.jacobian(one, arm._dims), float, 25).reshape(5, 5)
    Q, single = _batch(q)
    J = _fill(_jacobian_fn("numpy"), list(Q.T), arm.dimensions, (5, 5))
    return J[0] if single else J


def jacobian_dot(arm: Lynxmotion, q: ArrayLike, qd: ArrayLike) -> Float:
    r"""The time derivative :math:`\dot J = \sum_k (\partial J / \partial\theta_k)\,\dot\theta_k` along a motion.

    With it the pose acceleration is :math:`\ddot x = J\ddot q + \dot J\dot q`.

    Parameters
    ----------
    q, qd : array_like, shape (5,) or (N, 5)
        Joint angles (rad) and velocities (rad/s), the same shape.

    Returns
    -------
    Jdot : ndarray, shape (5, 5) or (N, 5, 5)
        mm/(rad s) in the position rows, 0 in the angle rows.

    Examples
    --------
    >>> arm, q, qd = Lynxmotion(), np.array([0.3, 0.8, -0.7, 0.2, 0.1]), np.array([0.2, -0.1, 0.3, 0.05, 0.4])
    >>> h = 1e-6                                   # against a central difference of J along the motion
    >>> fd = (arm.jacobian(q + h * qd) - arm.jacobian(q - h * qd)) / (2 * h)
    >>> bool(np.allclose(arm.jacobian_dot(q, qd), fd, atol=1e-6))
    True
    """
    Q, single = _batch(q)
    V = finite_array(qd, "qd", last=5, ndim=(1, 2))
    if (V.ndim == 1) != single or (V[None] if V.ndim == 1 else V).shape != Q.shape:
        raise ValueError(f"qd must have the shape of q, {Q[0].shape if single else Q.shape}, got {V.shape}")
    V = V[None] if V.ndim == 1 else V
    with np.errstate(over="ignore", invalid="ignore"):
        Jd = _fill(_jacobian_dot_fn("numpy"), [*Q.T, *V.T], arm.dimensions, (5, 5))
    if not np.isfinite(Jd).all():
        raise ValueError(
            f"qd up to {np.abs(V).max():g} rad/s makes Jdot overflow double precision "
            f"(its entries are products of mm and rad/s)"
        )
    return Jd[0] if single else Jd


def geometric_jacobian(arm: Lynxmotion, q: ArrayLike) -> Float:
    r"""The geometric Jacobian of the origin of frame {5} in frame {0} (Robotics Toolbox's ``jacob0``).

    Column :math:`i` is :math:`[z_i \times (p - o_i);\ z_i]`: ``z_i`` and ``o_i`` are the axis and
    origin of joint frame {i} (modified DH: joint i turns about z of frame {i}), ``p`` the end of
    the chain. The rows ``[v; omega]`` give the linear velocity (mm/s) and the angular velocity
    (rad/s) of frame {5}. The ``v`` rows equal the position rows of :meth:`jacobian`; the
    ``omega`` rows are not the rates of ``psi`` and ``mu`` (those are joint-defined angles).

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).

    Returns
    -------
    J0 : ndarray, shape (6, 5) or (N, 6, 5)
        mm/rad in the ``v`` rows, 1 in the ``omega`` rows.

    Examples
    --------
    >>> Lynxmotion().geometric_jacobian([0, 0, 0, 0, 0])[3:] + 0.0      # the joint axes at home
    array([[ 0.,  0.,  0.,  0.,  1.],
           [ 0., -1., -1., -1.,  0.],
           [ 1.,  0.,  0.,  0.,  0.]])
    """
    if type(q) is list and len(q) == 5:  # five Python floats, the usual single call: _five's first test, inline
        a, b, c, d, e = q
        if type(a) is type(b) is type(c) is type(d) is type(e) is float and _isfinite(a + b + c + d + e):
            return _fromiter(_SINGLE.geometric(q, arm._dims), float, 30).reshape(6, 5)
    one = _five(q)
    if one is not None:
        return np.fromiter(_SINGLE.geometric(one, arm._dims), float, 30).reshape(6, 5)
    Q, single = _batch(q)
    J = _fill(_geometric_fn("numpy"), list(Q.T), arm.dimensions, (6, 5))
    return J[0] if single else J


def _det_and_radial(arm: Lynxmotion, q: ArrayLike) -> tuple[Float, Float, Float, bool]:
    Q, single = _batch(q)
    det, r, _ = _fill(_det_fn("numpy"), list(Q.T), arm.dimensions, (3,)).T
    return det, r, Q, single


def _blocks(arm: Lynxmotion, Q: Float) -> _rates.Blocks:
    """The scaled Jacobian of a checked batch (N, 5), split in the arm's plane (``kin._rates``)."""
    elbow = _fill(_det_fn("numpy"), list(Q.T), arm.dimensions, (3,))[:, 2]
    return _rates.blocks(jacobian(arm, Q), Q[:, 0], elbow, arm.L1 + arm.L2 + arm.L3)


def manipulability(arm: Lynxmotion, q: ArrayLike) -> float | Float:
    r"""Manipulability :math:`|\det J| = L_1 L_2\,|\sin\theta_3|\,|r|` of the analytic Jacobian (mm^3).

    For a square Jacobian Yoshikawa's measure :math:`\sqrt{\det(J J^T)}` is :math:`|\det J|`, so
    the two usual definitions agree here; it is evaluated from the closed form (see
    :meth:`symbolic_jacobian_det`), which is zero exactly at the singularities and positive
    elsewhere. ``r`` is the radial distance of the end of the chain from the base axis.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).

    Returns
    -------
    float or ndarray, shape (N,)
        mm^3 (position rows in mm/rad, angle rows dimensionless).

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> round(arm.manipulability([0.3, 0.8, -0.7, 0.2, 0.1]), 3)
    31995532.957
    >>> arm.manipulability([[0, 0, 0, 0, 0], [0, 0.9, 0.5, 0.8, 0]]).round(3)    # stretched elbow; generic
    array([       0.  , 15479348.26])
    """
    det, _, _, single = _det_and_radial(arm, q)
    out = np.abs(det)
    return float(out[0]) if single else out


def singularity(arm: Lynxmotion, q: ArrayLike, tol: float = SINGULAR_TOL) -> str | NDArray[np.object_] | None:
    r"""Name the singularity of a configuration, or None: where :math:`\det J = 0` (Eq. 6 differentiated).

    :math:`\det J = -L_1 L_2 \sin\theta_3\, r` (:meth:`symbolic_jacobian_det`), so the arm is singular
    exactly when the elbow is stretched (theta3 = 0), folded (theta3 = pi) or the end of the chain is
    on the base axis (r = 0; theta1 then moves nothing). These are also where IK branches merge:
    elbow up and down coincide at a stretched or folded elbow, and theta1 is free on the axis.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).
    tol : float
        The end is on the axis when :math:`|r| \le` ``tol`` (L1 + L2 + L3), the elbow is singular when
        the smallest singular value of the arm-plane block of the scaled Jacobian,
        :math:`L_1 L_2 |\sin\theta_3| / ((L_1 + L_2 + L_3)^2 \sigma_1 \sigma_2)`, is at most ``tol``
        (``kin._rates``): the two numbers :meth:`joint_rates` damps below its ``damping``. Default
        :data:`SINGULAR_TOL`.

    Returns
    -------
    str or None, or ndarray of object, shape (N,)
        One of :data:`SINGULARITIES`, two of them joined by " and " when both hold (e.g. a folded
        elbow with the end on the axis), or None.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.singularity([0.3, 0.8, -0.7, 0.2, 0.1]) is None
    True
    >>> arm.singularity([[0, 0, 0, 0, 0], [0, 0.5, np.pi, 0, 0], [1, np.pi / 2, 0, -np.pi / 2, 0]])
    array(['elbow stretched', 'elbow folded', 'elbow stretched and on the base axis'], dtype=object)
    """
    tol = positive_scalar(tol, "tol", allow_zero=True)
    Q, single = _batch(q)
    b = _blocks(arm, Q)
    elbow, c3 = b.s[:, 2] <= tol, np.cos(Q[:, 2])
    flags = [elbow & (c3 > 0), elbow & (c3 <= 0), np.abs(b.radial) <= tol]
    code = flags[0] * 1 + flags[1] * 2 + flags[2] * 4  # bits of SINGULARITIES: one table lookup, no loop
    names = _SINGULARITY_NAMES[code]
    return names[0] if single else names


def joint_rates(arm: Lynxmotion, q: ArrayLike, xd: ArrayLike, damping: float = DAMPING) -> Float:
    r"""Resolved-rate motion: the joint velocities that give the pose rate ``xd``, :math:`J\dot q = \dot x`.

    Solved by the singular value decomposition of the Jacobian with its position rows divided by
    the reach :math:`\ell = L_1 + L_2 + L_3` (so every entry is dimensionless):
    :math:`\dot q = \sum_i g(\sigma_i)\,(u_i^T S\dot x)\,v_i`, with :math:`g = 1/\sigma` for
    :math:`\sigma \ge \lambda` (exact) and :math:`g = \sigma / \lambda^2` below (damped least
    squares with :math:`\lambda_i^2 = \lambda^2 - \sigma_i^2`: continuous at :math:`\lambda`, bounded
    by :math:`1/\lambda`, zero at a singularity). A rate the arm can produce at a singularity
    (``xd`` in the range of J) is still met exactly, with the least joint motion. The singular
    values are those :meth:`singularity` reads (``kin._rates``): with the default damping a
    configuration is damped exactly where :meth:`singularity` names one, and a
    :class:`kin.DampedWarning` says so whenever damping acted.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).
    xd : array_like, shape (5,) or (N, 5)
        Pose rate ``[xdot, ydot, zdot, psidot, mudot]`` (mm/s, rad/s); broadcast against ``q``.
    damping : float
        :math:`\lambda` above (dimensionless), at least :data:`SINGULAR_TOL`. Default
        :data:`DAMPING` (= :data:`SINGULAR_TOL`).

    Returns
    -------
    qd : ndarray, shape (5,) or (N, 5)
        Joint velocities (rad/s).

    Raises
    ------
    ValueError
        For shapes that do not broadcast, a damping below :data:`SINGULAR_TOL`, or rates so large
        that the joint rates overflow.

    Warns
    -----
    kin.DampedWarning
        Where a scaled singular value is below the damping: those rates are damped, not exact.

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> q = np.array([0.3, 0.8, -0.7, 0.2, 0.1])
    >>> qd = arm.joint_rates(q, [10.0, 0, 0, 0, 0])         # 10 mm/s along x, pitch and roll held
    >>> (arm.jacobian(q) @ qd).round(12) + 0.0
    array([10.,  0.,  0.,  0.,  0.])
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:   # no rate moves the stretched arm along x
    ...     stretched = Lynxmotion(L3=0.0).joint_rates([0, 0, 0, 0, 0], [10.0, 0, 0, 0, 0])
    >>> stretched.round(4) + 0.0                   # damped: bounded, not 10 / 0
    array([0., 0., 0., 0., 0.])
    >>> print(caught[0].message)  # doctest: +ELLIPSIS
    joint_rates damped 1 of 1 configuration(s): ... at row 0, where the arm is elbow stretched); ...
    """
    Q = _joint_array(q, "q")
    X = finite_array(xd, "xd", last=5, ndim=(1, 2))
    lam = positive_scalar(damping, "damping")
    if lam < SINGULAR_TOL:
        raise ValueError(
            f"damping must be at least SINGULAR_TOL = {SINGULAR_TOL:g} (below it joint_rates would invert "
            f"exactly what singularity() calls singular), got {lam:g}"
        )
    try:
        shape = np.broadcast_shapes(Q.shape, X.shape)
    except ValueError:
        raise ValueError(f"q and xd must have shapes that broadcast, got {Q.shape} and {X.shape}") from None
    Q2, X2 = np.broadcast_to(Q, shape).reshape(-1, 5), np.broadcast_to(X, shape).reshape(-1, 5)
    b = _blocks(arm, Q2)
    with np.errstate(over="ignore", invalid="ignore"):
        qd = _rates.resolve(b, X2, arm.L1 + arm.L2 + arm.L3, lam)
    if not np.all(np.isfinite(qd)):
        raise ValueError(
            f"xd up to {np.abs(X).max():g} (mm/s, rad/s) makes the joint rates overflow with damping {lam:g}"
        )
    sigma = _rates.smallest(b)
    damped = sigma < lam
    if damped.any():
        k = int(np.argmax(damped))
        where = singularity(arm, Q2[k], tol=lam) or "below the damping in every direction"
        warnings.warn(
            f"joint_rates damped {int(damped.sum())} of {len(damped)} configuration(s): a scaled singular value "
            f"below the damping {lam:g} (the smallest, {sigma[k]:.3g}, at row {k}, where the arm is {where}); "
            f"those rates do not meet xd exactly",
            DampedWarning,
            stacklevel=3,  # the caller of Lynxmotion.joint_rates
        )
    return qd.reshape(shape)


def symbolic_jacobian(arm: Lynxmotion, symbolic_dimensions: bool = False) -> sp.Matrix:
    r"""The analytic Jacobian of the pose of Eq. 6, :math:`\partial[x, y, z, \psi, \mu]/\partial q`, in sympy.

    Parameters
    ----------
    symbolic_dimensions : bool
        Keep ``d1, L1, L2, L3`` as symbols.

    Returns
    -------
    sympy.Matrix, shape (5, 5)

    Examples
    --------
    >>> J = Lynxmotion().symbolic_jacobian(symbolic_dimensions=True)
    >>> J[2, 3], J[3, :]                          # dz / d theta4; the pitch row
    (L3*sin(theta2 + theta3 + theta4), Matrix([[0, 1, 1, 1, 0]]))
    """
    return _numbers(arm, _symbolic_jacobian(), flag(symbolic_dimensions, "symbolic_dimensions"))


def symbolic_jacobian_det(arm: Lynxmotion, symbolic_dimensions: bool = False) -> sp.Expr:
    r"""Det J derived with sympy and factored: :math:`-L_1 L_2 \sin\theta_3\, r` (a few seconds, once).

    The Jacobian's entries are expanded with the sum-of-angles identities into polynomials in
    :math:`c_i = \cos\theta_i`, :math:`s_i = \sin\theta_i`, the determinant is factored, the
    factors :math:`c_1^2 + s_1^2` and :math:`c_2^2 + s_2^2` (both 1) dropped and the rest folded
    back into angles. The factor
    :math:`r = L_1\cos\theta_2 + L_2\cos(\theta_2+\theta_3) + L_3\sin(\theta_2+\theta_3+\theta_4)`
    is the signed radial distance of the end of the chain from the base axis; :meth:`manipulability`
    and :meth:`singularity` evaluate this closed form.

    Parameters
    ----------
    symbolic_dimensions : bool
        Keep ``d1, L1, L2, L3`` as symbols.

    Returns
    -------
    sympy.Expr

    Examples
    --------
    >>> Lynxmotion().symbolic_jacobian_det(symbolic_dimensions=True)
    L1*L2*(-L1*cos(theta2) - L2*cos(theta2 + theta3) - L3*sin(theta2 + theta3 + theta4))*sin(theta3)
    """
    det: Any = _numbers(arm, sp.Matrix([_det_factored()]), flag(symbolic_dimensions, "symbolic_dimensions"))
    return det[0]
