"""As printed: Part I's inverse kinematics (Eqs. 9-19, Tables 2-4)."""

from __future__ import annotations

import numpy as np


def _split(pose: np.typing.ArrayLike) -> tuple[np.ndarray, ...]:
    P = np.asarray(pose, dtype=float)
    return tuple(P[..., k] for k in range(5))


def _arccos(c: np.ndarray) -> np.ndarray:
    """Arccos where the printed argument lies in [-1, 1]; NaN where the printed formula has no real answer."""
    c = np.asarray(c, dtype=float)
    return np.where(np.abs(c) <= 1.0, np.arccos(np.clip(c, -1.0, 1.0)), np.nan)


def eq9_wrist(pose: np.typing.ArrayLike, *, L3: float = 150.0) -> tuple[np.ndarray, np.ndarray]:
    r"""Eq. 9 as printed: the wrist centre (mm).

    :math:`X_4 = \sqrt{P_x^2 + P_y^2} - L_3 c O_\psi`, :math:`Z_4 = P_z - L_3 s O_\psi`.

    Where it goes wrong: the FK of Eq. 6 puts the last link along :math:`(\sin\psi, -\cos\psi)` in the
    arm's plane, so the wrist centre is :math:`(X_e - L_3 \sin\psi,\ Z_e + L_3 \cos\psi)`. The two agree
    only for :math:`L_3 = 0`, which the report then assumes.
    """
    x, y, z, psi, _ = _split(pose)
    return np.hypot(x, y) - L3 * np.cos(psi), z - L3 * np.sin(psi)


def eq10_cos_theta_c(
    pose: np.typing.ArrayLike, *, d1: float = 100.0, L1: float = 300.0, L2: float = 300.0, L3: float = 150.0
) -> np.ndarray:
    r"""Eq. 10 (last line) as printed: :math:`c\theta_C = (L_1^2 + L_2^2 - X_4^2 + (Z_4 - d_1)^2) / (2 L_1 L_2)`.

    Where it goes wrong: the bracket closes too early, so :math:`(Z_4 - d_1)^2` is added instead of
    subtracted; the first line of Eq. 10 has it right,
    :math:`(L_1^2 + L_2^2 - (X_4^2 + (Z_4 - d_1)^2)) / (2 L_1 L_2)`. Eqs. 11, 12, 15 and 18 repeat the
    misprint. It also inherits Eq. 9's wrist centre.
    """
    X4, Z4 = eq9_wrist(pose, L3=L3)
    return (L1**2 + L2**2 - X4**2 + (Z4 - d1) ** 2) / (2 * L1 * L2)


def eq12_theta3(
    pose: np.typing.ArrayLike, *, d1: float = 100.0, L1: float = 300.0, L2: float = 300.0, L3: float = 150.0
) -> np.ndarray:
    r"""Eqs. 11-12 as printed: :math:`\theta_3 = \pi - \arccos(c\theta_C)` with the misprinted Eq. 10.

    NaN where the printed argument of the arccosine leaves [-1, 1] (the printed formula has no answer).
    """
    return np.pi - _arccos(eq10_cos_theta_c(pose, d1=d1, L1=L1, L2=L2, L3=L3))


def eq14_theta2(
    pose: np.typing.ArrayLike,
    theta3: np.typing.ArrayLike,
    *,
    d1: float = 100.0,
    L1: float = 300.0,
    L2: float = 300.0,
    L3: float = 150.0,
) -> np.ndarray:
    r"""Eq. 14 as printed (rad).

    :math:`\theta_2 = \arctan\frac{Z_4 - d_1}{X_4} + \arctan\frac{L_2 s\theta_3}{L_1 + L_2 c\theta_3}`.

    Each arctangent evaluated with atan2, as the report says its code does. Where it goes wrong: with
    :math:`\theta_3 > 0` from Eq. 12 (the elbow below the line from shoulder to wrist), the second angle
    must be *subtracted*: Eq. 19 and the MATLAB code have the minus. Eq. 18 repeats the plus.
    """
    X4, Z4 = eq9_wrist(pose, L3=L3)
    t3 = np.asarray(theta3, dtype=float)
    return np.arctan2(Z4 - d1, X4) + np.arctan2(L2 * np.sin(t3), L1 + L2 * np.cos(t3))


def eq15_theta4(
    pose: np.typing.ArrayLike, *, d1: float = 100.0, L1: float = 300.0, L2: float = 300.0, L3: float = 150.0
) -> np.ndarray:
    r"""Eq. 15 as printed: :math:`\theta_4 = O_\psi - \theta_3 - \theta_2`, with theta3 and theta2 written out.

    Where it goes wrong: it writes out Eq. 12 and Eq. 14 in full, so it repeats both the bracket
    misprint of Eq. 10 and the plus sign of Eq. 14 (and Eq. 9's wrist centre).
    """
    t3 = eq12_theta3(pose, d1=d1, L1=L1, L2=L2, L3=L3)
    return _split(pose)[3] - t3 - eq14_theta2(pose, t3, d1=d1, L1=L1, L2=L2, L3=L3)


def eq17_theta1(pose: np.typing.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    r"""Eq. 17 as printed: :math:`\theta_1 = \arctan(P_y / \sqrt{P_x^2 + P_y^2})`, or that plus :math:`\pi`.

    Where it goes wrong: that is the elevation of the target above the x axis in the plane of
    :math:`P_y` and :math:`\rho`, not its direction; the base angle is :math:`\operatorname{atan2}(P_y, P_x)`
    (the MATLAB code of Appendix E does use ``atan2(y, x)``).
    """
    x, y, *_ = _split(pose)
    with np.errstate(divide="ignore", invalid="ignore"):  # on the base axis the printed quotient is 0 / 0
        t1 = np.arctan(y / np.hypot(x, y))
    return t1, t1 + np.pi


def eq18(
    pose: np.typing.ArrayLike, *, d1: float = 100.0, L1: float = 300.0, L2: float = 300.0, L3: float = 150.0
) -> np.ndarray:
    r"""Eq. 18 as printed: the report's IK model, ``[theta1, theta2, theta3, theta4, theta5]`` (rad).

    theta1 from Eq. 17 (its first choice), theta3 from Eq. 12, theta2 from Eq. 14, theta4 = psi - theta3
    - theta2 and theta5 = mu. It carries every misprint above: Eq. 9's wrist centre, Eq. 10's bracket,
    Eq. 14's sign and Eq. 17's base angle.
    """
    t3 = eq12_theta3(pose, d1=d1, L1=L1, L2=L2, L3=L3)
    t2 = eq14_theta2(pose, t3, d1=d1, L1=L1, L2=L2, L3=L3)
    _, _, _, psi, mu = _split(pose)
    return np.stack(np.broadcast_arrays(eq17_theta1(pose)[0], t2, t3, psi - t3 - t2, mu), axis=-1)


def eq19(pose: np.typing.ArrayLike, *, d1: float = 100.0, L1: float = 300.0, L2: float = 300.0) -> np.ndarray:
    r"""Eq. 19 as printed: the IK model for :math:`L_3 = 0` (rad).

    :math:`\theta_1 = \arctan(P_y / P_x)`,
    :math:`\theta_2 = \arctan\frac{P_z - d_1}{\sqrt{P_x^2 + P_y^2}}
    - \arccos\frac{L_1^2 + P_x^2 + P_y^2 + (P_z - d_1)^2 - L_2^2}{2 L_1 \sqrt{P_x^2 + P_y^2 + (P_z - d_1)^2}}`,
    :math:`\theta_3 = \arccos\frac{P_x^2 + P_y^2 + (P_z - d_1)^2 - L_1^2 - L_2^2}{2 L_1 L_2}`,
    :math:`\theta_4 = O_\psi - \theta_2 - \theta_3`, :math:`\theta_5 = O_\mu`.

    This one is right for :math:`L_3 = 0`, but only on one branch and one side: it is the elbow-down
    branch (theta2 < 0 for every keyframe of Table 2, outside the range [0, 180°] of section 1.3), and
    :math:`\arctan(P_y / P_x)` points the arm the wrong way for :math:`P_x < 0` (atan2 does not).
    """
    x, y, z, psi, mu = _split(pose)
    rho2 = x * x + y * y
    s2 = rho2 + (z - d1) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):  # Px = 0: the printed quotient is +-inf (or 0 / 0)
        t1 = np.arctan(y / x)
        t2 = np.arctan((z - d1) / np.sqrt(rho2)) - _arccos((L1**2 + s2 - L2**2) / (2 * L1 * np.sqrt(s2)))
    t3 = _arccos((s2 - L1**2 - L2**2) / (2 * L1 * L2))
    return np.stack([t1, t2, t3, psi - t2 - t3, mu], axis=-1)


def get_ik(x: float, y: float, z: float, psi: float, phi: float) -> np.ndarray:
    """Appendix E's ``getIK`` as printed (L1 = L2 = 300, L3 = 0, d1 = 100 mm): the code behind Table 3.

    Eq. 19 with ``atan2`` for theta1 and theta2's first angle. Right for L3 = 0 on the elbow-down branch.
    """
    L1, L2, d1 = 300.0, 300.0, 100.0
    s = np.sqrt(x**2 + y**2 + (z - d1) ** 2)
    theta2 = np.arctan2(z - d1, np.sqrt(x**2 + y**2)) - _arccos((L1**2 + s**2 - L2**2) / (2 * L1 * s))
    theta3 = _arccos((s**2 - L1**2 - L2**2) / (2 * L1 * L2))
    return np.array([np.arctan2(y, x), theta2, theta3, psi - theta2 - theta3, phi], dtype=float)


#: Table 2 / Eq. 21: the keyframes, rows ``[x, y, z, psi, mu]`` (mm, rad).
TABLE2 = np.array(
    [
        [500.0, 250.0, 100.0, 0.0, 0.0],
        [350.0, 300.0, 250.0, 0.0, 0.0],
        [200.0, 400.0, 300.0, 0.0, 0.0],
        [150.0, 200.0, 150.0, 0.0, 0.0],
        [400.0, 0.0, 100.0, 0.0, 0.0],
    ]
)
TABLE2.flags.writeable = False

#: Table 3: the report's IK of Table 2 with L3 = 0 (rad, printed to 4 decimals): the elbow-down branch.
TABLE3 = np.array(
    [
        [0.4636, -0.3717, 0.7435, -0.3717, 0.0],
        [0.7086, -0.3155, 1.2603, -0.9447, 0.0],
        [1.1071, -0.1949, 1.2310, -1.0360, 0.0],
        [0.9273, -0.9345, 2.2638, -1.3293, 0.0],
        [0.0000, -0.8411, 1.6821, -0.8411, 0.0],
    ]
)
TABLE3.flags.writeable = False

#: Table 4: the report's FK of Table 3, rows ``[x, y, z, psi, mu]`` (mm, rad, 4 decimals).
TABLE4 = np.array(
    [
        [500.0109, 249.9757, 100.0280, 0.0001, 0.0],
        [349.9978, 299.9821, 250.0264, 0.0001, 0.0],
        [200.0107, 399.9728, 300.0265, 0.0001, 0.0],
        [150.0068, 200.0111, 150.0037, 0.0000, 0.0],
        [400.0083, -0.0000, 99.9800, -0.0001, 0.0],
    ]
)
TABLE4.flags.writeable = False
