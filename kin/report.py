r"""The coursework report's data and formulas *as printed*: one source for notebooks and tests.

Everything here is transcribed from the report (kept at ``../shared/seed/``), with its table,
equation or appendix number, so that a notebook or a test can show exactly where the printed
version goes wrong next to what :mod:`kin` computes. Nothing in the rest of :mod:`kin` imports
this module: it is evidence, not machinery.

Units as in the report: millimetres and radians (degrees only where a table prints them).

Sections
--------
* Part I, forward kinematics (Table 1, Eq. 6, Appendix A)
* Part I, inverse kinematics (Tables 2-4, Eqs. 9-19)
* Part I, trajectories (Eqs. 22-32, Appendices B-D)
* Part II, the planar 3-RRR robot (Table 5, Eqs. 33-47, Appendices F-G)
* Part III, minimum snap (Eqs. 48-55, Tables 6-7, Appendix H)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "APPENDIX_B",
    "APPENDIX_C",
    "APPENDIX_D",
    "FIGURE_CAPTIONS",
    "SECTION_1_3",
    "TABLE2",
    "TABLE3",
    "TABLE4",
    "TABLE5",
    "TABLE7",
    "appendix_b_velocity",
    "appendix_c_path",
    "appendix_c_ticks",
    "eq32_segment_time",
    "get_coeff",
    "look_ahead_point",
]

# ----------------------------------------------------------------------------- Part I, forward kinematics

from typing import NamedTuple

import sympy as sp

__all__ += [
    "APPENDIX_A_ROWS",
    "APPENDIX_A_T",
    "TABLE1",
    "Section13",
    "T45_printed",
    "Table1Row",
    "appendix_a_ef_pitch",
    "appendix_a_links",
    "appendix_a_workspace",
    "distal_val",
    "eq6",
]

_t1, _t2, _t3, _t4, _t5 = sp.symbols("theta1:6", real=True)
_d1, _L1, _L2, _L3 = sp.symbols("d1 L1 L2 L3", positive=True)


class Section13(NamedTuple):
    """Section 1.3: the link lengths (mm) and joint ranges (deg) as listed there."""

    d1: float
    L1: float
    L2: float
    L3: float
    theta1_deg: tuple[float, float]
    theta2_deg: tuple[float, float]
    theta3_deg: tuple[float, float]
    theta4_deg: tuple[float, float]


#: Section 1.3 as printed. Note L2 = 400 mm, where Eq. 6, Table 1 and the IK code use 300 mm.
SECTION_1_3 = Section13(100.0, 300.0, 400.0, 150.0, (0.0, 360.0), (0.0, 180.0), (0.0, 360.0), (0.0, 360.0))


class Table1Row(NamedTuple):
    """One row of Table 1 as printed: ``a_{n-1}``, ``alpha_{n-1}`` (degrees), ``d_n``, ``theta_n``."""

    joint: int
    a: sp.Expr
    alpha_deg: int
    d: sp.Expr
    theta: sp.Symbol


#: Table 1 (modified DH, "proximal"), in the symbols d1, L1, L2, L3 and theta1..theta5 (the same symbols as
#: :data:`kin.lynx.DIMENSIONS` and :data:`kin.lynx.THETA`). It is right: joint 4 has a_3 = L2.
TABLE1 = (
    Table1Row(1, sp.Integer(0), 0, _d1, _t1),
    Table1Row(2, sp.Integer(0), 90, sp.Integer(0), _t2),
    Table1Row(3, _L1, 0, sp.Integer(0), _t3),
    Table1Row(4, _L2, 0, sp.Integer(0), _t4),
    Table1Row(5, sp.Integer(0), 90, _L3, _t5),
)


def T45_printed() -> sp.Matrix:
    r"""The link transform :math:`{}^4_5T` as printed after Eq. 3.

    Where it goes wrong: row 2, column 4 reads :math:`+L_3`; Eq. 2 with :math:`\alpha_4 = 90°` and
    :math:`d_5 = L_3` gives :math:`-\sin(90°)\,L_3 = -L_3`. Only :math:`-L_3` reproduces Eq. 6.
    """
    c5, s5 = sp.cos(_t5), sp.sin(_t5)
    return sp.Matrix([[c5, -s5, 0, 0], [0, 0, -1, _L3], [s5, c5, 0, 0], [0, 0, 0, 1]])


def eq6() -> sp.Matrix:
    r"""Eq. 6 as printed: :math:`[P_x, P_y, P_z, O_\psi, O_\phi]` for d1 = 100, L1 = L2 = 300, L3 = 150 mm.

    It is right (the end of the chain of Table 1, see :meth:`kin.lynx.Lynxmotion.symbolic_position`);
    the roll is called :math:`O_\phi` here and :math:`O_\mu` in the text around it (kin says mu).
    """
    bracket = sp.sin(_t2 + _t3 + _t4) + 2 * sp.cos(_t2 + _t3) + 2 * sp.cos(_t2)
    return sp.Matrix(
        [
            150 * sp.cos(_t1) * bracket,
            150 * sp.sin(_t1) * bracket,
            300 * sp.sin(_t2 + _t3) - 150 * sp.cos(_t2 + _t3 + _t4) + 300 * sp.sin(_t2) + 100,
            _t2 + _t3 + _t4,
            _t5,
        ]
    )


#: The symbols ``t_1 .. t_5`` of Appendix A: joint angles in **degrees** (its ``Distal_val`` uses sind/cosd).
APPENDIX_A_T = sp.symbols("t_1:6", real=True)

#: Appendix A's chain: ``Distal_val(a, alpha, d, t)`` for T_01 .. T_45, as printed (mm, deg). These are
#: standard (distal) DH parameters, not those of Table 1.
APPENDIX_A_ROWS = (
    (sp.Integer(0), 90, _d1, APPENDIX_A_T[0]),
    (_L1, 0, sp.Integer(0), APPENDIX_A_T[1]),
    (_L2, 0, sp.Integer(0), APPENDIX_A_T[2]),
    (sp.Integer(0), 90, sp.Integer(0), APPENDIX_A_T[3]),
    (sp.Integer(0), 0, _L3, APPENDIX_A_T[4]),
)


def distal_val(a: sp.Expr | float, alpha: float, d: sp.Expr | float, t: sp.Expr | float) -> sp.Matrix:
    r"""Appendix A's ``Distal_val(a, alpha, d, t)`` as printed: the **standard** DH link transform, angles in degrees.

    :math:`R_Z(t)\,D_Z(d)\,D_X(a)\,R_X(\alpha)` with ``sind``/``cosd``: the same matrix as
    :func:`kin.mdh.dh_transform` (radians, arguments ``alpha, a, theta, d``). Where the report goes
    wrong: it labels Eq. 2, the *modified* (proximal) matrix, "for Distal", and lists Table 1 as
    proximal while its Appendix A computes with this distal matrix and other parameters.
    """
    deg = sp.pi / 180
    ca, sa, ct, st = sp.cos(alpha * deg), sp.sin(alpha * deg), sp.cos(t * deg), sp.sin(t * deg)
    return sp.Matrix([[ct, -ca * st, sa * st, a * ct], [st, ca * ct, -sa * ct, a * st], [0, sa, ca, d], [0, 0, 0, 1]])


def appendix_a_links() -> list[sp.Matrix]:
    """Appendix A's five link transforms T_01 .. T_45, built with :func:`distal_val` from :data:`APPENDIX_A_ROWS`."""
    return [distal_val(*row) for row in APPENDIX_A_ROWS]


def appendix_a_ef_pitch() -> sp.Expr:
    """Appendix A's ``ef_pitch = t_3 + t_4 + t_5`` as printed (degrees).

    Where it goes wrong: the pitch is theta2 + theta3 + theta4 (Eq. 6's :math:`O_\\psi`); ``t_5`` is the roll.
    """
    return APPENDIX_A_T[2] + APPENDIX_A_T[3] + APPENDIX_A_T[4]


def appendix_a_workspace(L: Section13 = SECTION_1_3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """What Appendix A's workspace loops leave in ``x_work, y_work, z_work`` (360 x 360 each, mm).

    The four nested loops over theta1..theta4 store every result in ``x_work(i, j)``, indexed by theta1
    and theta2 only, so each cell is overwritten by every pass of the two inner loops and keeps the
    last one: theta3 = theta4 = 359 deg. Its grids as printed: theta1 = 0:1:359, theta2 = 0:0.5:179.5 deg;
    its lengths those of section 1.3 (L2 = 400 mm). Computed here without the loops (same result).
    """
    t1, t2 = np.meshgrid(np.radians(np.arange(0, 360, 1.0)), np.radians(np.arange(0, 180, 0.5)), indexing="ij")
    t3 = t4 = np.radians(359.0)
    radial = L.L2 * np.cos(t2 + t3) + L.L1 * np.cos(t2) + L.L3 * np.sin(t2 + t3 + t4)
    z = L.d1 + L.L2 * np.sin(t2 + t3) + L.L1 * np.sin(t2) - L.L3 * np.cos(t2 + t3 + t4)
    return np.cos(t1) * radial, np.sin(t1) * radial, z


# ----------------------------------------------------------------------------- Part I, inverse kinematics

__all__ += [
    "eq9_wrist",
    "eq10_cos_theta_c",
    "eq12_theta3",
    "eq14_theta2",
    "eq15_theta4",
    "eq17_theta1",
    "eq18",
    "eq19",
    "get_ik",
]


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

# ----------------------------------------------------------------------------- Part I, trajectories

#: Appendix B (free motion): sample step ``tstep`` (s) and the equal time allocation ``ts`` (s) per segment.
APPENDIX_B = {"tstep": 0.01, "ts": (2.0, 2.0, 2.0, 2.0)}

#: Appendix C (straight line): speed ``v`` (mm/s) and loop step ``tstep`` (s).
APPENDIX_C = {"v": 5.0, "tstep": 1.0}

#: Appendix D (obstacle avoidance): the sphere's centre and radius R, the safe distance D (mm), the move, v, tstep.
APPENDIX_D = {
    "obstacle": (500.0, 125.0, 100.0),
    "R": 50.0,
    "D": 100.0,
    "start": (500.0, 250.0, 100.0),
    "goal": (500.0, 0.0, 100.0),
    "v": 1.0,
    "tstep": 1.0,
}

#: The captions of Figs. 8-10 as printed. Fig. 10 (the obstacle avoidance) repeats Fig. 9's caption.
FIGURE_CAPTIONS = {
    8: "Free motion trajectory. One timestamp represents 0.01 second.",
    9: "Straight line trajectory.",
    10: "Straight line trajectory.",
}


def get_coeff(theta_prev, theta_i):
    r"""Appendix E's ``getCoeff`` as printed: the cubic ``[p3, p2, p1, p0]`` from one keyframe angle to the next.

    ``p3 = (theta_prev - theta_i) / 4``, ``p2 = 3 (theta_i - theta_prev) / 4``, ``p1 = 0``,
    ``p0 = theta_prev``: Eqs. 24-26 solved with the duration :math:`T = 2` s written into the numbers
    (:math:`-2\Delta/T^3 = -\Delta/4`, :math:`3\Delta/T^2 = 3\Delta/4`). It takes no duration, so with any
    other ``ts`` the cubic misses the keyframe: at :math:`T = 1` it is half way, at :math:`T = 3` back at
    the start, with a velocity of :math:`-9\Delta/4` rad/s instead of 0. :func:`kin.trajectory.free_motion`
    takes the duration.

    Parameters
    ----------
    theta_prev, theta_i : float or array_like
        The joint angle at the start and at the end of the segment (rad).

    Returns
    -------
    ndarray, shape (4,) or (4, ...)
        Highest power first, as MATLAB's ``polyval`` takes it.

    Examples
    --------
    >>> p = get_coeff(-0.3717, -0.3155)             # theta_2 from K0 to K1 (Eq. 27-30)
    >>> p.round(5).tolist()
    [-0.01405, 0.04215, 0.0, -0.3717]
    >>> round(float(np.polyval(p, 3.0)), 4)         # with ts = 3 s it returns to theta_prev, not -0.3155
    -0.3717
    """
    a, b = np.asarray(theta_prev, dtype=float), np.asarray(theta_i, dtype=float)
    return np.array([(a - b) / 4, 3 * (b - a) / 4, np.zeros_like(a), a])


def eq32_segment_time(d_i, v):
    r"""Eq. 32 as printed: :math:`t_i = \lVert \mathbf{d}_i \rVert / v` (s).

    :math:`\mathbf{d}_i` is the *unit* direction of Eq. 31, so this is :math:`1/v` for every segment,
    whatever its length; the intended (and Appendix C's) time is :math:`\lVert K_{i+1} - K_i \rVert / v`.

    Examples
    --------
    >>> d = np.array([-150.0, 50.0, 150.0]) / np.linalg.norm([-150.0, 50.0, 150.0])   # Eq. 31, K0 -> K1
    >>> float(eq32_segment_time(d, 5.0)), round(float(np.linalg.norm([-150.0, 50.0, 150.0]) / 5.0), 3)
    (0.2, 43.589)
    """
    return np.linalg.norm(np.asarray(d_i, dtype=float), axis=-1) / float(v)


def appendix_b_velocity(arm, theta_dot):
    r"""Appendix B's end-effector "velocity" as printed: the FK evaluated at the joint *velocities* (mm).

    Appendix B (free-motion trajectory) computes ``[vel_x, vel_y, vel_z] = getFK(theta_dot_1, ...,
    theta_dot_5)``: a position of the arm at angles equal to the rates, not a velocity. It does not
    depend on where the arm is, and it is not linear in the rates. At rest (every rate zero) it gives
    the stretched arm's position, ``(L1 + L2, 0, d1 - L3)``, where the velocity is zero. The velocity
    is :math:`J(q)\,\dot q` (:meth:`kin.lynx.Lynxmotion.jacobian`, issue 12), which
    :attr:`kin.trajectory.Trajectory.pd` holds.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    theta_dot : array_like, shape (5,) or (N, 5)
        Joint velocities (rad/s).

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        What Appendix B prints as the velocity (its unit is really mm).

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> arm = Lynxmotion(L3=0.0)
    >>> appendix_b_velocity(arm, np.zeros(5)).tolist()    # at a keyframe, at rest
    [600.0, 0.0, 100.0]
    >>> q, qd = np.array([0.4636, -0.3717, 0.7435, -0.3717, 0.0]), np.array([0.1, 0.0, 0.0, 0.0, 0.0])
    >>> appendix_b_velocity(arm, qd).round(2).tolist(), (arm.jacobian(q) @ qd)[:3].round(2).tolist()  # vs J qd
    ([597.0, 59.9, 100.0], [-25.0, 50.0, 0.0])
    """
    return arm.fk(theta_dot)[..., :3]


def appendix_c_ticks(t_i, tstep):
    """How many times Appendix C's loop ``for t = 0:tstep:ts(i)`` runs: ``floor(ts(i) / tstep) + 1``.

    With ``tstep = 1`` s and a duration that is not a whole number of seconds that is ``ceil(t_i)``;
    each run adds ``direction * v`` (the distance of one second, whatever ``tstep`` is), so a segment
    of length ``v t_i`` is travelled as ``v ceil(t_i)``: it overshoots by ``v (ceil(t_i) - t_i)``, up to one
    ``v``, and a whole ``v`` when ``t_i`` is a whole number (``t_i + 1`` runs). MATLAB's colon operator
    includes the end point up to rounding: the small slack below stands for its tolerance.

    Examples
    --------
    >>> appendix_c_ticks(43.589, 1.0), appendix_c_ticks(3.0, 1.0), appendix_c_ticks(2.0, 0.01)
    (44, 4, 201)
    """
    return int(np.floor(float(t_i) / float(tstep) + 1e-10)) + 1


def appendix_c_path(keyframes, v, tstep=1.0):
    """The positions Appendix C's loop visits: from K0, ``ticks`` steps of ``direction * v`` per segment.

    ``ts(i) = norm(diffVec) / v`` (the corrected Eq. 32), the ``direction`` of Eq. 31, and for every
    ``t = 0:tstep:ts(i)`` one step ``last_pos = last_pos + direction(i, :) * v``; each segment starts
    where the previous one ended, so the overshoots add up.

    Parameters
    ----------
    keyframes : array_like, shape (K, 3) or (K, 5)
        Keyframes (mm); only the positions are used.
    v : float
        Speed (mm/s).
    tstep : float
        The loop's step (s).

    Returns
    -------
    positions : ndarray, shape (N, 3)
        ``pos_traj``: K0 and the position after every step (mm).
    ends : ndarray, shape (K - 1, 3)
        Where each segment's loop ends (mm), to compare with the keyframe it should reach.

    Examples
    --------
    >>> positions, ends = appendix_c_path(TABLE2, 5.0)
    >>> len(positions), np.linalg.norm(ends - TABLE2[1:, :3], axis=1).round(3).tolist()
    (199, [2.055, 4.798, 4.777, 3.891])
    """
    P = np.asarray(keyframes, dtype=float)[:, :3]
    step = np.diff(P, axis=0)
    distance = np.linalg.norm(step, axis=1)
    direction = step / distance[:, None]
    ticks = [appendix_c_ticks(d / v, tstep) for d in distance]
    increments = np.repeat(direction * v, ticks, axis=0)
    positions = np.vstack([P[:1], P[0] + np.cumsum(increments, axis=0)])
    return positions, positions[np.cumsum(ticks)]


def look_ahead_point(obstacle, R, D):
    """Appendix D's look-ahead waypoint as printed: ``[500 - R - D, 125, 100]``, the obstacle moved by -(R + D) in x.

    The plan goes start -> this point -> goal in two straight segments. The point itself is R + D from
    the centre, but the segments cut the corner: for the report's numbers they pass 96 mm from the
    centre, 46 mm from the surface, inside the safe distance D = 100 mm (and closer than the start and
    goal's own 75 mm).

    Examples
    --------
    >>> look_ahead_point(APPENDIX_D["obstacle"], APPENDIX_D["R"], APPENDIX_D["D"]).tolist()
    [350.0, 125.0, 100.0]
    """
    return np.asarray(obstacle, dtype=float) - np.array([float(R) + float(D), 0.0, 0.0])


# ----------------------------------------------------------------------------- Part II, the 3-RRR robot

#: Table 5: the parallel robot's dimensions (mm).
TABLE5 = {"SA": 170.0, "L": 130.0, "R": 290.0, "r": 130.0}


# The printed formulas take numbers (numpy, elementwise) or sympy expressions alike, so that a notebook can show
# an erratum both symbolically and with the Table 5 values. Angles in rad (the report's MATLAB works in degrees).


def _maths(*values: object) -> Any:
    """Sympy if any value is a sympy expression, else numpy (the printed formulas serve both)."""
    if any(type(v).__module__.startswith("sympy") for v in values):
        import sympy

        return sympy
    return np


def eq36_platform_directions(alpha: Any) -> tuple[Any, Any, Any]:
    r"""Eqs. 35-36 as printed: the direction of :math:`\overrightarrow{CPP_i}` in {B} (rad).

    Eq. 35 turns :math:`Trans(X, r)` by :math:`Rot(Z, \phi_i) Rot(Z, \pi/2 + (i-1) 2\pi/3)` with Eq. 36's
    :math:`\phi_1 = \alpha + 3\pi/2`, :math:`\phi_2 = \alpha + \pi/6`, :math:`\phi_3 = \alpha + 5\pi/6`, so the
    platform joints lie at the angles :math:`\alpha + 2\pi, \alpha + 4\pi/3, \alpha + 8\pi/3`: :math:`P_1` at
    :math:`\alpha` where the report's code (Appendix F) and :mod:`kin` put it at :math:`\alpha + \pi/2`.

    Examples
    --------
    >>> [round(float(np.degrees(a)) % 360, 6) for a in eq36_platform_directions(0.0)]
    [0.0, 240.0, 120.0]
    """
    m = _maths(alpha)
    pi = m.pi
    phi = (alpha + 3 * pi / 2, alpha + pi / 6, alpha + 5 * pi / 6)
    return tuple(p + pi / 2 + i * 2 * pi / 3 for i, p in enumerate(phi))  # type: ignore[return-value]


def leg_vectors_as_printed(Xc: Any, Yc: Any, alpha: Any, R: Any, r: Any) -> tuple[tuple[Any, Any], ...]:
    r"""The leg vectors :math:`\overrightarrow{PB_iPP_i}` as printed after Eq. 39 (symbolic), ``(x, y)`` per leg (mm).

    They are wrong: at the home pose with Table 5's values they give (130, 290), (186.2, -32.4) and
    (-316.2, -32.4), so :math:`|d_1| = 318` mm exceeds :math:`S_A + L = 300` mm and the home pose would be
    out of reach; the report's own code (Appendices F and G, :func:`appendix_f_leg_vectors`) gives
    (0, -160), (138.6, 80), (-138.6, 80).

    Examples
    --------
    >>> [tuple(round(float(v), 1) for v in d) for d in leg_vectors_as_printed(0.0, 0.0, 0.0, 290.0, 130.0)]
    [(130.0, 290.0), (186.2, -32.4), (-316.2, -32.4)]
    """
    m = _maths(Xc, Yc, alpha, R, r)
    pi, c, s, s3 = m.pi, m.cos, m.sin, m.sqrt(3)
    return (
        (Xc + r * c(alpha), Yc + R - r * s(alpha)),
        (Xc + s3 / 2 * R - r * c(alpha + pi / 3), Yc - R / 2 + r * s(alpha + pi / 3)),
        (Xc - s3 / 2 * R - r * c(alpha - pi / 3), Yc - R / 2 + r * c(alpha + pi / 6)),
    )


def leg_vectors_substituted(Xc: Any, Yc: Any, alpha: Any) -> tuple[tuple[Any, Any], ...]:
    r"""The leg vectors as printed with the Table 5 values substituted, ``(x, y)`` per leg (mm).

    The third leg's y component changes sign against :func:`leg_vectors_as_printed`
    (:math:`- 130\,c(\alpha + \pi/6)` here, :math:`+ r\,c(\alpha + \pi/6)` there).

    Examples
    --------
    >>> [round(float(v), 1) for v in leg_vectors_substituted(0.0, 0.0, 0.0)[2]]
    [-316.2, -257.6]
    """
    m = _maths(Xc, Yc, alpha)
    pi, c, s, s3 = m.pi, m.cos, m.sin, m.sqrt(3)
    return (
        (Xc + 130 * c(alpha), Yc - 130 * s(alpha) + 290),
        (Xc - 130 * c(alpha + pi / 3) + 145 * s3, Yc + 130 * s(alpha + pi / 3) - 145),
        (Xc - 130 * c(alpha - pi / 3) - 145 * s3, Yc - 130 * c(alpha + pi / 6) - 145),
    )


def eq40_theta(Xc: Any, Yc: Any, alpha: Any) -> tuple[Any, Any, Any]:
    r"""Eq. 40 as printed: :math:`\theta_i` as the direction of the (substituted) leg vector (rad).

    Two errors. The direction of :math:`B_i \to P_i` is not the angle of the actuated link (it misses the
    angle at :math:`B_i` of the triangle :math:`B_i E_i P_i`); and :math:`\theta_2`'s denominator has
    :math:`c(\alpha + \pi/6)` where the vector above it has :math:`c(\alpha + \pi/3)`. The printed cases
    use a one-argument arctan of a quotient; the two-argument form stated above them is used here (the
    one-argument form would also lose the quadrant).

    Examples
    --------
    >>> [round(float(np.degrees(t)), 2) for t in eq40_theta(0.0, 0.0, 0.0)]
    [65.85, -13.17, -140.83]
    """
    m = _maths(Xc, Yc, alpha)
    pi, c, s, s3 = m.pi, m.cos, m.sin, m.sqrt(3)
    atan2 = m.atan2 if m is not np else np.arctan2
    return (
        atan2(Yc - 130 * s(alpha) + 290, Xc + 130 * c(alpha)),
        atan2(Yc + 130 * s(alpha + pi / 3) - 145, Xc - 130 * c(alpha + pi / 6) + 145 * s3),
        atan2(Yc - 130 * c(alpha + pi / 6) - 145, Xc - 130 * c(alpha - pi / 3) - 145 * s3),
    )


def eq43_coefficients(PPx: Any, PPy: Any, SA: Any, L: Any) -> tuple[Any, Any, Any]:
    r"""Eq. 43: :math:`e_1 = -2 PP_{iy} S_A`, :math:`e_2 = -2 PP_{ix} S_A`, :math:`e_3 = |PP_i|^2 + S_A^2 - L^2`.

    (Correct as printed, with :math:`PP_i` measured from :math:`B_i`.)

    Examples
    --------
    >>> eq43_coefficients(0.0, -160.0, 170.0, 130.0)
    (54400.0, -0.0, 37600.0)
    """
    return -2 * PPy * SA, -2 * PPx * SA, PPx * PPx + PPy * PPy + SA * SA - L * L


def eq47_as_printed(e1: Any, e2: Any, e3: Any) -> tuple[Any, Any]:
    r"""Eq. 47 as printed: :math:`\theta = 2\arctan t`, :math:`t = (-e_1 \pm \sqrt{e_1^2 + e_2^2 + e_3^2})/(e_3 - e_2)`.

    The sign under the root is wrong: the quadratic of Eq. 46 has discriminant :math:`4(e_1^2 + e_2^2 - e_3^2)`
    (the report's MATLAB code has the minus). With the plus, the roots are real for every pose, so the reality
    test of Appendix G would accept every pose, and the angles do not close the legs.

    Returns
    -------
    (theta_plus, theta_minus)
        For the ``+`` and ``-`` root (rad).

    Examples
    --------
    >>> [round(float(np.degrees(t)), 2) for t in eq47_as_printed(*eq43_coefficients(0.0, -160.0, 170.0, 130.0))]
    [34.65, -145.35]
    """
    m = _maths(e1, e2, e3)
    root = m.sqrt(e1**2 + e2**2 + e3**2)
    return 2 * m.atan((-e1 + root) / (e3 - e2)), 2 * m.atan((-e1 - root) / (e3 - e2))


def appendix_f_leg_vectors(
    x_c: ArrayLike, y_c: ArrayLike, alpha: ArrayLike, R: float = 290.0, r: float = 130.0
) -> NDArray[np.float64]:
    """Appendix F's ``PBPP = Base + Platform``: the leg vectors :math:`P_i - B_i` of the report's code (mm).

    ``Base(:, i) = -R (cos, sin)(90 + 120 (i - 1) deg)`` and ``Platform(:, i) = C - r (cos, sin)(alpha + 270 +
    120 (i - 1) deg)``: the platform joints at ``alpha + 90, 210, 330 deg``, the geometry :mod:`kin` follows.

    Returns
    -------
    ndarray, shape (..., 3, 2)

    Examples
    --------
    >>> appendix_f_leg_vectors(0.0, 0.0, 0.0).round(1).tolist()
    [[0.0, -160.0], [138.6, 80.0], [-138.6, 80.0]]
    """
    x, y, a = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (x_c, y_c, alpha)))
    i = np.arange(3)
    base = -R * np.stack([np.cos(np.radians(90 + 120 * i)), np.sin(np.radians(90 + 120 * i))], axis=-1)
    ang = a[..., None] + np.radians(270 + 120 * i)
    platform = np.stack([x[..., None] - r * np.cos(ang), y[..., None] - r * np.sin(ang)], axis=-1)
    return base + platform


def _appendix_e(
    x_c: ArrayLike, y_c: ArrayLike, alpha: ArrayLike, SA: float, L: float, R: float, r: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    d = appendix_f_leg_vectors(x_c, y_c, alpha, R, r)
    return eq43_coefficients(d[..., 0], d[..., 1], SA, L)


def appendix_f_theta(
    x_c: ArrayLike,
    y_c: ArrayLike,
    alpha: ArrayLike,
    SA: float = 170.0,
    L: float = 130.0,
    R: float = 290.0,
    r: float = 130.0,
) -> NDArray[np.float64]:
    """Appendix F's IK: ``theta = 2 atan2(-e1 + sqrt(e1^2 + e2^2 - e3^2), e3 - e2)``, the ``+`` root (rad).

    It is working mode ``"+++"`` of :meth:`kin.parallel.Planar3RRR.ik` (NaN where a leg cannot reach).

    Examples
    --------
    >>> np.degrees(appendix_f_theta(50.0, 50.0, np.radians(30))).round(2).tolist()
    [-47.44, 47.99, 148.73]
    """
    e1, e2, e3 = _appendix_e(x_c, y_c, alpha, SA, L, R, r)
    disc = e1 * e1 + e2 * e2 - e3 * e3
    theta = 2 * np.arctan2(-e1 + np.sqrt(np.where(disc >= 0, disc, np.nan)), e3 - e2)
    return np.pi - np.mod(np.pi - theta, 2 * np.pi)  # as (-pi, pi], like kin


def appendix_g_theta(
    x_c: ArrayLike,
    y_c: ArrayLike,
    alpha: ArrayLike,
    SA: float = 170.0,
    L: float = 130.0,
    R: float = 290.0,
    r: float = 130.0,
) -> NDArray[np.complex128]:
    """Appendix G's IK: ``t = (-e1 - sqrt(e1^2 + e2^2 - e3^2)) / (e3 - e2)``, ``theta = 2 atan(t)``: the ``-`` root.

    In rad; complex where a leg cannot reach, as MATLAB's ``sqrt`` makes it (Appendix G keeps a point when every
    ``imag(theta)`` is 0). Where it is real it is working mode ``"---"``: not the mode of Appendix F.

    Examples
    --------
    >>> np.degrees(appendix_g_theta(50.0, 50.0, np.radians(30)).real).round(2).tolist()
    [-145.99, -9.51, 71.36]
    """
    e1, e2, e3 = _appendix_e(x_c, y_c, alpha, SA, L, R, r)
    with np.errstate(divide="ignore", invalid="ignore"):  # e3 = e2: t = inf, theta = 180 deg, as in MATLAB
        t = (-e1 - np.emath.sqrt(e1 * e1 + e2 * e2 - e3 * e3)) / (e3 - e2)
        return 2 * np.arctan(t.astype(complex))


def appendix_g_points(
    alpha: float, grid: ArrayLike | None = None, SA: float = 170.0, L: float = 130.0, R: float = 290.0, r: float = 130.0
) -> NDArray[np.float64]:
    """Appendix G's ``points`` array as its MATLAB code leaves it: ``zeros(2, 2*180)``, then one column per kept pose.

    The grid is ``x_c = y_c = -150:6:150`` (mm), ``x_c`` in the outer loop. MATLAB grows the array past 360
    columns if more poses are kept; if fewer, the unused columns stay ``(0, 0)`` and are plotted there.

    Returns
    -------
    ndarray, shape (2, max(360, kept))

    Examples
    --------
    At 60 deg, 298 grid points are kept (the origin among them), so 62 unused columns also plot at (0, 0):

    >>> pts = appendix_g_points(np.radians(60))
    >>> pts.shape, int(np.all(pts == 0, axis=0).sum())
    ((2, 360), 63)
    """
    g = np.arange(-150.0, 151.0, 6.0) if grid is None else np.asarray(grid, dtype=float)
    X, Y = np.meshgrid(g, g, indexing="ij")  # j (x) outer, k (y) inner, as the loops run
    theta = appendix_g_theta(X, Y, alpha, SA, L, R, r)
    kept = np.all(np.abs(theta.imag) == 0, axis=-1).ravel()
    points = np.zeros((2, max(360, int(kept.sum()))))
    points[:, : kept.sum()] = np.stack([X.ravel()[kept], Y.ravel()[kept]])
    return points


__all__ += [
    "appendix_f_leg_vectors",
    "appendix_f_theta",
    "appendix_g_points",
    "appendix_g_theta",
    "eq36_platform_directions",
    "eq40_theta",
    "eq43_coefficients",
    "eq47_as_printed",
    "leg_vectors_as_printed",
    "leg_vectors_substituted",
]

# ----------------------------------------------------------------------------- Part III, minimum snap

#: Table 7: the 1-D minimum-snap example, ``(position, velocity, acceleration)`` at t = 0 and t = T = 1 s.
TABLE7 = {"start": (0.0, 1.0, 0.0), "end": (1.0, 0.0, 0.0), "T": 1.0}


# Table 6 / Appendix H: the constraint rows as printed, ``A_eq a = d_eq`` with ``a = [p5, p4, p3, p2, p1, p0]``
# (highest power first) and rows ``x(0), x(T), v(0), v(T), a(0), a(T)``; Appendix H's ``A`` is this at T = 1.
def table6_a_eq(T):
    r"""Table 6's :math:`\mathbf{A}_{eq}` as printed, for a number or a sympy symbol ``T`` (s).

    The printed matrix itself is right (it is :func:`kin.minsnap.qp_matrices`' ``A_eq`` with the
    columns reversed). The text around it calls it "the Hessian matrix": it is the constraint matrix;
    the Hessian of the cost :math:`\mathbf{a}^T\mathbf{Q}\mathbf{a}` is :math:`2\mathbf{Q}`.

    Returns
    -------
    list of 6 lists of 6 entries
        Rows of the matrix (numbers, or sympy expressions for a symbolic ``T``).

    Examples
    --------
    >>> table6_a_eq(2.0)[1]
    [32.0, 16.0, 8.0, 4.0, 2.0, 1]
    """
    return [
        [0, 0, 0, 0, 0, 1],
        [T**5, T**4, T**3, T**2, T, 1],
        [0, 0, 0, 0, 1, 0],
        [5 * T**4, 4 * T**3, 3 * T**2, 2 * T, 1, 0],
        [0, 0, 0, 2, 0, 0],
        [20 * T**3, 12 * T**2, 6 * T, 2, 0, 0],
    ]


#: Appendix H: the ``H`` passed to ``quadprog`` as printed (columns ``p5..p0``). The cross term 720 should be
#: 1440 for ``J = a^T Q a`` (and quadprog, minimising ``a^T H a / 2``, wants ``H = 2 Q``: 9600, 2880, 1152).
APPENDIX_H_H = np.zeros((6, 6))
APPENDIX_H_H[:2, :2] = [[4800.0, 720.0], [720.0, 576.0]]
APPENDIX_H_H.flags.writeable = False

#: Appendix H: ``A`` and ``d`` as printed, Table 6 at T = 1 with Table 7's values.
APPENDIX_H_A = np.array(table6_a_eq(1.0), dtype=float)
APPENDIX_H_A.flags.writeable = False
APPENDIX_H_D = np.array([0.0, 1.0, 1.0, 0.0, 0.0, 0.0])
APPENDIX_H_D.flags.writeable = False

#: Appendix H's call as printed. MATLAB's signature is ``quadprog(H, f, A, b, Aeq, beq)``: this passes the
#: equality matrix as ``b`` and ``d`` as ``Aeq`` (no ``beq``); it should read ``quadprog(H, [], [], [], A, d)``.
APPENDIX_H_CALL = "p_star = quadprog(H, [], [], A, d);"


def snap_squared_as_printed(p4, p5, t):
    r"""The printed expansion of :math:`(120 p_5 t + 24 p_4)^2` (second line of the J derivation).

    As printed: :math:`14400 p_5^2 t^2 + 2880 p_4 p_5 t + 576 p_4^2`. The cross term is
    :math:`2 \cdot 120 \cdot 24 = 5760`, not 2880.

    Examples
    --------
    >>> snap_squared_as_printed(1.0, 1.0, 1.0), (120.0 + 24.0) ** 2
    (17856.0, 20736.0)
    """
    return 14400 * p5**2 * t**2 + 2880 * p4 * p5 * t + 576 * p4**2


def snap_cost_as_printed(p4, p5, T):
    r"""The printed result of the J derivation, :math:`4800 p_5^2 T^3 + 1440 p_4 p_5 T^2 + 576 p_4^2 T`.

    The true :math:`\int_0^T (120 p_5 t + 24 p_4)^2 dt` has :math:`2880 p_4 p_5 T^2`: the cross term
    halved twice over (2880 for 5760, then integrated), hence Appendix H's 720 where ``Q`` has 1440.

    Examples
    --------
    >>> snap_cost_as_printed(1.0, 1.0, 1.0)
    6816.0
    """
    return 4800 * p5**2 * T**3 + 1440 * p4 * p5 * T**2 + 576 * p4**2 * T


def snap_integral_as_printed(p4, p5, T):
    r"""The first line of the J derivation as printed, :math:`\int_0^T \lVert x^{(4)}(t) \rVert_2 dt`: no square.

    For the snap :math:`x^{(4)} = 120 p_5 t + 24 p_4` of Eq. 55 this is the integral of its absolute
    value (exact, for numbers); Eq. 48 and the next line square it.

    Examples
    --------
    >>> snap_integral_as_printed(1.0, 0.0, 1.0)        # |24| over [0, 1]; the squared integral is 576
    24.0
    """
    a, b = 120.0 * p5, 24.0 * p4

    def prim(t):  # an antiderivative of |a t + b| on a piece where it keeps its sign
        return abs(a * t**2 / 2 + b * t)

    root = -b / a if a else None
    if root is not None and 0 < root < T:
        return abs(a * root**2 / 2 + b * root) + abs((a * T**2 / 2 + b * T) - (a * root**2 / 2 + b * root))
    return prim(T)


#: Eq. 48's constraints as labelled in the equation, and as the sentence below it describes them.
EQ48_LABELS = ("initial state", "final state", "continuity")
EQ48_DESCRIBED_AS = ("initial state", "initial state", "continuity")


def eq49_snap_matrix_as_printed(order, t_start, t_end):
    r"""The snap cost matrix that Eq. 48 with Eq. 49's segments gives, read literally.

    Eq. 49 writes segment ``k`` in global time, :math:`p_k(t) = \sum_i a_{k,i} t^i` for
    :math:`T_{k-1} \le t \le T_k`, while Eq. 48 integrates each segment over
    :math:`[0, \Delta T_k]`, a local time. Together they integrate the global polynomial over the wrong
    interval, :math:`[0, T_k - T_{k-1}]` instead of :math:`[T_{k-1}, T_k]`. (In global time the
    matrix is also badly conditioned: its entries grow as :math:`T_k^{2n-7}`.)

    Returns
    -------
    ndarray, shape (order + 1, order + 1)
        ``Q`` with :math:`a^T Q a = \int_0^{t_{end} - t_{start}} (p^{(4)}(t))^2 dt`, ``a`` ascending.

    Examples
    --------
    >>> eq49_snap_matrix_as_printed(5, 7.0, 8.0)[4:, 4:].tolist()     # the same numbers whatever t_start
    [[576.0, 1440.0], [1440.0, 4800.0]]
    """
    i = np.arange(order + 1)
    f = np.where(i >= 4, i * (i - 1) * (i - 2) * (i - 3), 0).astype(float)
    p = i[:, None] + i[None, :] - 7
    dt = float(t_end - t_start)
    return np.where(p > 0, np.outer(f, f) * dt ** np.maximum(p, 0) / np.maximum(p, 1), 0.0)


__all__ += [
    "APPENDIX_H_A",
    "APPENDIX_H_CALL",
    "APPENDIX_H_D",
    "APPENDIX_H_H",
    "EQ48_DESCRIBED_AS",
    "EQ48_LABELS",
    "eq49_snap_matrix_as_printed",
    "snap_cost_as_printed",
    "snap_integral_as_printed",
    "snap_squared_as_printed",
    "table6_a_eq",
]
