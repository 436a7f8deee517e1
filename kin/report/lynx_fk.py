"""As printed: Part I's forward kinematics (section 1.3, Table 1, Eq. 6, Appendix A)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import sympy as sp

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
