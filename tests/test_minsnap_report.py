"""The report's Part III formulas as printed (kin.report): where each one is right and where it goes wrong."""

import numpy as np
import pytest
import sympy as sp

from kin.minsnap import min_snap, qp_matrices, snap_matrix
from kin.report import (
    APPENDIX_H_A,
    APPENDIX_H_CALL,
    APPENDIX_H_D,
    APPENDIX_H_H,
    EQ48_DESCRIBED_AS,
    EQ48_LABELS,
    TABLE7,
    eq49_snap_matrix_as_printed,
    snap_cost_as_printed,
    snap_integral_as_printed,
    snap_squared_as_printed,
    table6_a_eq,
)

T, t, p4, p5 = sp.symbols("T t p4 p5", positive=True)


def test_table6_a_eq_is_right_and_is_not_the_hessian():
    x = sum(sp.Symbol(f"p{i}") * t**i for i in range(6))
    rows = [
        x.subs(t, 0),
        x.subs(t, T),
        sp.diff(x, t).subs(t, 0),
        sp.diff(x, t).subs(t, T),
        sp.diff(x, t, 2).subs(t, 0),
        sp.diff(x, t, 2).subs(t, T),
    ]
    derived = sp.Matrix([[sp.expand(r).coeff(sp.Symbol(f"p{i}")) for i in range(5, -1, -1)] for r in rows])
    assert sp.Matrix(table6_a_eq(T)) == derived
    qp = qp_matrices([0.0, 1.0], [2.0], order=5, start=[1.0, 0.0], end=[0.0, 0.0])
    np.testing.assert_array_equal(qp.A_eq.toarray()[:, ::-1][[0, 1, 2, 4, 3, 5]], np.array(table6_a_eq(2.0)))
    # "A_eq is the Hessian matrix": the Hessian of a^T Q a is 2 Q, symmetric; A_eq is neither
    A = np.array(table6_a_eq(1.0), dtype=float)
    hessian = 2 * snap_matrix(5)[::-1, ::-1]
    assert not np.allclose(A, A.T) and not np.allclose(A, hessian)


def test_appendix_h_matrices():
    np.testing.assert_array_equal(APPENDIX_H_A, np.array(table6_a_eq(1.0), dtype=float))
    x0, v0, a0 = TABLE7["start"]
    x1, v1, a1 = TABLE7["end"]
    np.testing.assert_array_equal(APPENDIX_H_D, [x0, x1, v0, v1, a0, a1])
    # six conditions fix the six coefficients: whatever H is, a* = [3, -7, 4, 0, 1, 0]
    np.testing.assert_allclose(np.linalg.solve(APPENDIX_H_A, APPENDIX_H_D), [3, -7, 4, 0, 1, 0], atol=1e-12)
    Q = snap_matrix(5)[::-1, ::-1]  # highest power first, as printed
    assert APPENDIX_H_H[0, 0] == Q[0, 0] == 4800 and APPENDIX_H_H[1, 1] == Q[1, 1] == 576
    assert APPENDIX_H_H[0, 1] == 720 and Q[0, 1] == 1440  # half the right cross term
    a = np.array([3.0, -7.0, 4.0, 0.0, 1.0, 0.0])
    assert a @ Q @ a == pytest.approx(
        min_snap([0.0, 1.0], [1.0], order=5, start=[1.0, 0.0], end=[0.0, 0.0]).cost(), rel=1e-12
    )
    assert a @ APPENDIX_H_H @ a != pytest.approx(a @ Q @ a, rel=1e-3)


def test_appendix_h_quadprog_call_has_its_arguments_in_the_wrong_places():
    signature = ("H", "f", "A", "b", "Aeq", "beq")  # MATLAB: quadprog(H, f, A, b, Aeq, beq)
    args = [a.strip() for a in APPENDIX_H_CALL.split("quadprog(")[1].split(")")[0].split(",")]
    passed = dict(zip(signature, args))
    assert passed["b"] == "A" and passed["Aeq"] == "d" and "beq" not in passed  # equalities land as b and Aeq


def test_the_printed_expansion_drops_half_the_cross_term():
    true = sp.expand((120 * p5 * t + 24 * p4) ** 2)
    printed = snap_squared_as_printed(p4, p5, t)
    assert sp.expand(true - printed) == 2880 * p4 * p5 * t
    assert true.coeff(p4 * p5) == 5760 * t


def test_the_printed_cost_and_q():
    J = sp.integrate((120 * p5 * t + 24 * p4) ** 2, (t, 0, T))
    assert sp.expand(J - snap_cost_as_printed(p4, p5, T)) == 1440 * p4 * p5 * T**2
    a = sp.Matrix([0, 0, 0, 0, p4, p5])
    assert sp.expand((a.T * snap_matrix(5, T) * a)[0] - J) == 0
    assert snap_cost_as_printed(1.0, 1.0, 1.0) == 6816.0 and float(J.subs({p4: 1, p5: 1, T: 1})) == 8256.0


def test_the_first_line_of_j_lacks_its_square():
    for q4, q5, dur in [(1.0, 0.0, 1.0), (1.0, -1.0, 1.0), (-2.0, 0.5, 3.0), (0.5, 0.5, 2.0)]:

        def f(s, q4=q4, q5=q5):
            return abs(120 * q5 * s + 24 * q4)

        grid = np.linspace(0.0, dur, 200_001)
        assert snap_integral_as_printed(q4, q5, dur) == pytest.approx(np.trapezoid(f(grid), grid), rel=1e-8)
        squared = float(sp.integrate((120 * q5 * t + 24 * q4) ** 2, (t, 0, dur)))
        assert snap_integral_as_printed(q4, q5, dur) != pytest.approx(squared, rel=1e-3)
    assert snap_integral_as_printed(1.0, 0.0, 1.0) == 24.0 and float(snap_matrix(5)[4, 4]) == 576.0


def test_eq48_describes_its_second_constraint_as_initial():
    assert EQ48_LABELS[1] == "final state" and EQ48_DESCRIBED_AS[1] == "initial state"
    assert EQ48_LABELS[0] == EQ48_DESCRIBED_AS[0] and EQ48_LABELS[2] == EQ48_DESCRIBED_AS[2]


def test_eq49_global_time_contradicts_eq48_local_integral():
    # a segment on [7, 8] s written in global time, p(t) = sum a_i t^i; its true cost integrates over [7, 8]
    rng = np.random.default_rng(0)
    a = rng.normal(size=6)
    x = sum(float(c) * t**i for i, c in enumerate(a))
    true = float(sp.integrate(sp.diff(x, t, 4) ** 2, (t, 7, 8)))
    printed = a @ eq49_snap_matrix_as_printed(5, 7.0, 8.0) @ a  # Eq. 48's [0, Delta T] on Eq. 49's polynomial
    assert printed != pytest.approx(true, rel=1e-3)
    assert printed == pytest.approx(float(sp.integrate(sp.diff(x, t, 4) ** 2, (t, 0, 1))), rel=1e-12)
    # in local time tau = t - 7 the two agree: the defect is the mixing of the two times
    local = sp.Poly(sp.expand(x.subs(t, t + 7)), t).all_coeffs()[::-1]
    b = np.array([float(c) for c in local] + [0.0] * (6 - len(local)))
    assert b @ snap_matrix(5) @ b == pytest.approx(true, rel=1e-9)
    # and global time is badly conditioned: the Gram matrix over [7, 8] against the local one over [0, 1]
    i = np.arange(4, 8)
    glob = np.array([[float(sp.integrate(sp.diff(t**m, t, 4) * sp.diff(t**n, t, 4), (t, 7, 8))) for n in i] for m in i])
    assert np.linalg.cond(glob) > 1e6 * np.linalg.cond(snap_matrix(7)[4:, 4:])
