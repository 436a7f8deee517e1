"""As printed: Part III, minimum snap (Tables 6-7, Eqs. 48-49, Appendix H)."""

from __future__ import annotations

import numpy as np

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
