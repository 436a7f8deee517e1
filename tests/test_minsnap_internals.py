"""White-box tests of kin.minsnap's private steps: the exact tables, the scaling, the KKT solves, the checks switched off one by one."""

from math import factorial

import numpy as np
import pytest
import sympy as sp

import kin.minsnap as ms
import kin.minsnap.allocation as ms_allocation
import kin.minsnap.cost as ms_cost
import kin.minsnap.fast as ms_fast
import kin.minsnap.options as ms_options
import kin.minsnap.problem as ms_problem
import kin.minsnap.qp as ms_qp
import kin.minsnap.verify as ms_verify
from kin.minsnap import (
    min_snap,
    snap_matrix,
)
from kin.report import TABLE2

from .minsnap_reference import ACCURACY, errors


def test_bubbles_are_orthonormal_in_the_cost_and_orthogonal_to_the_hermite_part():
    r, n = 4, 11
    tab = ms_cost._tables(r, n)
    gram = snap_matrix(n)  # int_0^1 of squared snap
    np.testing.assert_allclose(tab.Bb0.T @ gram @ tab.Bb0, np.eye(n + 1 - 2 * r), atol=1e-7)
    np.testing.assert_allclose(tab.B0.T @ gram @ tab.Bb0, 0.0, atol=1e-7)
    np.testing.assert_allclose(tab.F.T @ tab.F, tab.B0.T @ gram @ tab.B0, rtol=1e-12, atol=1e-9)
    for j in range(r):  # bubbles vanish with derivatives 0..r-1 at both ends
        assert np.abs(tab.Bb0[j]).max() < 1e-12 and np.abs(tab.Bb1[j]).max() < 1e-9


def test_keep_out_normals():
    offset = np.array([[2.0, 0.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 0.0]])
    velocity = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    n = ms_qp._keep_out_normals(offset, velocity, 1.0)
    np.testing.assert_allclose(n, [[1, 0, 0], [0, 0, 1], [0, 0, 1]])  # outside: radial; on the path: over


def test_cost_gradient_is_exact():
    W = TABLE2[:, :3]
    T = np.array([1.5, 2.0, 2.5, 2.0])
    for r in (3, 4, 5):
        S = ms_problem._scale(ms_problem._inputs(W, T, None, None, None, r))
        J, dJ = ms_allocation._cost_and_gradient(S)
        unit = S.L**2 * S.Tref ** (1 - 2 * r)
        assert J * unit == pytest.approx(min_snap(W, T, derivative=r).cost(), rel=1e-13)
        h = 1e-6
        fd = [
            (min_snap(W, T + h * e, derivative=r).cost() - min_snap(W, T - h * e, derivative=r).cost()) / (2 * h)
            for e in np.eye(4)
        ]
        np.testing.assert_allclose(dJ * unit / S.Tref, fd, rtol=1e-6)


def test_falling_factorial_comes_from_ppoly():
    from kin import ppoly

    assert ms_cost.falling_factorial is ms_qp.falling_factorial is ppoly.falling_factorial
    assert "jumps" not in vars(ms.MinSnapTrajectory) or ms.MinSnapTrajectory.jumps.__doc__.startswith("Jump")
    assert factorial(7) == ms_cost._ff(7, 7)


@pytest.mark.parametrize("r, n", [(2, 3), (3, 5), (4, 7), (4, 10), (5, 9), (3, 7)])
def test_hermite_tables_against_sympy(r, n):
    # built afresh (not from the cache) and checked against sympy's own Hermite interpolation and integrals
    tab = ms_cost._tables.__wrapped__(r, n)
    s = sp.Symbol("s")
    top = max(n, 2 * r - 1) + 1
    coeffs = sp.symbols(f"c0:{2 * r}")
    poly = sum(c * s**j for j, c in enumerate(coeffs))
    data = [sp.diff(poly, s, i).subs(s, 0) for i in range(r)] + [sp.diff(poly, s, i).subs(s, 1) for i in range(r)]
    V = sp.Matrix([[sp.expand(d).coeff(c) for c in coeffs] for d in data])
    B0 = V.inv()  # Hermite data -> monomials
    np.testing.assert_allclose(tab.B0[: 2 * r], np.array(B0, dtype=float), rtol=0, atol=1e-12)
    assert not np.any(tab.B0[2 * r :])
    shift = sp.Matrix(top, top, lambda j, i: sp.binomial(i, j))  # Taylor about 0 -> Taylor about 1
    B0top = B0.col_join(sp.zeros(top - 2 * r, 2 * r))
    B1 = np.array(shift * B0top, dtype=float)
    np.testing.assert_allclose(tab.B1, B1, rtol=0, atol=1e-9 * np.abs(B1).max())
    gram = sp.Matrix(
        top,
        top,
        lambda i, j: sp.Rational(ms_cost._ff(i, r) * ms_cost._ff(j, r), i + j - 2 * r + 1) if i >= r and j >= r else 0,
    )  # int_0^1 of s^i s^j differentiated r times
    H = np.array(B0top.T * gram * B0top, dtype=float)
    np.testing.assert_allclose(tab.H, H, rtol=1e-14, atol=1e-12)
    np.testing.assert_allclose(tab.F.T @ tab.F, H, rtol=1e-12, atol=1e-10 * np.abs(H).max())
    assert tab.F.shape == (r, 2 * r) and tab.Bb0.shape == tab.Bb1.shape == (top, top - 2 * r)
    G = np.array(gram, dtype=float)
    np.testing.assert_allclose(tab.Bb0.T @ G @ tab.Bb0, np.eye(top - 2 * r), atol=1e-7)
    np.testing.assert_allclose(
        tab.Bb1, np.array(shift, dtype=float) @ tab.Bb0, atol=1e-9 * max([1.0, *np.abs(tab.Bb1).ravel()])
    )


def test_exact_helpers():
    from fractions import Fraction as Fr

    A = [[Fr(2), Fr(1)], [Fr(1), Fr(3)]]
    assert ms_cost._inverse(A) == [[Fr(3, 5), Fr(-1, 5)], [Fr(-1, 5), Fr(2, 5)]]
    assert ms_cost._inverse([[Fr(0), Fr(1)], [Fr(1), Fr(0)]]) == [[0, 1], [1, 0]]  # needs the pivot swap
    L, d = ms_cost._ldl([[Fr(4), Fr(2)], [Fr(2), Fr(3)]])
    assert L == [[1, 0], [Fr(1, 2), 1]] and d == [4, 2]
    assert ms_cost._inner([Fr(0), Fr(0), Fr(1)], [Fr(0), Fr(0), Fr(1)], 2) == 4  # int_0^1 2 * 2 ds
    assert ms_cost._inner([Fr(0), Fr(0), Fr(0), Fr(1)], [Fr(0), Fr(0), Fr(1), Fr(0)], 2) == 6  # int 6s * 2 ds
    assert ms_cost._shift([[Fr(0)], [Fr(0)], [Fr(1)]]) == [[1], [2], [1]]  # s^2 = 1 + 2(s-1) + (s-1)^2
    assert ms_cost._floats([[Fr(1, 4), Fr(3)]]).tolist() == [[0.25, 3.0]] and ms_cost._floats([[]]).shape == (1, 0)
    assert [ms_cost._ff(j, 3) for j in range(6)] == [0, 0, 0, 6, 24, 60]


def test_keep_out_rows_are_the_tangent_half_spaces():
    # (A vec(z) - b) / scale of each row is 1 - n . (p - c) / R at its sample, n the normal of _keep_out_normals
    W = np.array([[0.0, 0.0, 0.0], [60.0, 20.0, 0.0], [200.0, 0.0, 10.0]])
    T = np.array([1.0, 3.0])
    centre, R = np.array([100.0, 15.0, 5.0]), 30.0
    S = ms_problem._scale(ms_problem._inputs(W, T, None, None, None, 4))
    qp = ms_qp._qp_structure(S)
    s = ms_qp._samples(7)
    vec = ms_qp._kkt_solve(qp, ms_qp.sps.csr_matrix((0, qp.size * 3)), np.zeros(0))[0]
    z = vec.reshape(3, -1).T
    rows = ms_qp._keep_out_rows(qp, (centre, R), s, z)
    traj = min_snap(W, T)
    times = np.concatenate([b + s * d for b, d in zip(traj.breaks[:-1], T)])
    p, v = traj(times), traj(times, 1)
    n = ms_qp._keep_out_normals(p - centre, v, R)
    np.testing.assert_allclose(
        (rows.A @ vec - rows.b) / rows.scale, 1 - np.sum(n * (p - centre), axis=1) / R, atol=1e-9
    )
    assert rows.names == ("keep-out sphere",) and rows.A.shape == (len(times), qp.size * 3)


def test_keep_out_normals_in_every_case():
    offsets = np.array(
        [
            [20.0, 0.0, 0.0],  # outside: radial
            [10.0, 0.0, 0.0],  # on the surface: radial
            [2.0, 3.0, 0.0],  # inside, off the path: sideways, perpendicular to the path
            [1e-6, 0.0, 0.0],  # inside, on the path's line: over the top
            [0.0, 0.0, 0.0],  # at the centre, path along +z: along x
            [1.0, 0.0, 1.0],
        ]
    )  # inside, path tilted up: over the top, perpendicular to it
    velocity = np.array([[0, 3.0, 0], [0, 3.0, 0], [3.0, 0, 0], [1e-3, 0, 0], [0, 0, 2.0], [3.0, 0, 3.0]])
    n = ms_qp._keep_out_normals(offsets, velocity, 10.0)
    up = np.array([-1.0, 0.0, 1.0]) / np.sqrt(2)
    np.testing.assert_allclose(n, [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0], up], atol=1e-12)
    off_axis = np.array([[0.0, 5e-5, 0.0]])  # 5e-5 from the line through the centre
    np.testing.assert_allclose(
        ms_qp._keep_out_normals(off_axis, np.array([[1.0, 0, 0]]), 100.0), [[0, 0, 1]], atol=1e-12
    )  # below 1e-6 R = 1e-4: on the axis
    np.testing.assert_allclose(
        ms_qp._keep_out_normals(off_axis, np.array([[1.0, 0, 0]]), 10.0), [[0, 1, 0]], atol=1e-12
    )  # above 1e-6 R = 1e-5: sideways


def test_values_in_messages_are_cut_after_60_characters():
    # repr of 58 x's is 60 characters with its quotes: kept; of 59, 61: cut to 57 and "..."
    assert ms_options._short("x" * 58) == "'" + "x" * 58 + "'"
    assert ms_options._short("x" * 59) == "'" + "x" * 56 + "..."


#: The accuracy promised for durations spread up to MAX_SPREAD (measured: about 1e-12).


STIFF = (np.array([[0.0, 10.0], [80.0, -40.0], [120.0, 30.0], [60.0, 90.0]]), np.array([1e4, 1.0, 1e4]))


def test_backward_error_check_catches_a_broken_solve(monkeypatch):
    W, T = STIFF
    for name in ("_GBTRS", "_PBTRS"):  # both factors: the normal equations' and the pivoted LU's
        real = getattr(ms_fast, name)

        def sloppy(*args, real=real, **kwargs):  # every solve off by 1e-9 of its largest entry: no convergence
            x, info = real(*args, **kwargs)
            return x + 1e-9 * np.abs(x).max(), info

        monkeypatch.setattr(ms_fast, name, sloppy)
    with pytest.raises(ValueError, match="optimality system was solved only to a backward error"):
        min_snap(W, T)


def test_optimality_check_refuses_a_wrong_answer(monkeypatch):
    W, T = STIFF
    real = ms_fast._solve_blocks

    def wrong(B):
        x, lam, steps, berr, kl = real(B)
        return x * (1 + 1e-6), lam, steps, berr, kl  # reports a good backward error regardless

    monkeypatch.setattr(ms_fast, "_solve_blocks", wrong)
    with pytest.raises(ValueError, match=r"optimality conditions \(continuity of derivatives 4\.\.6\) are violated"):
        min_snap(W, T)
    monkeypatch.setattr(ms_verify, "OPTIMALITY_TOL", np.inf)  # without the check the wrong answer comes out
    zero = np.zeros((3, 2))
    assert errors(min_snap(W, T), W, T, 4, zero, zero)[1] > ACCURACY


def test_constraint_check_refuses_broken_tables(monkeypatch):
    tables = ms_cost._tables(4, 7)
    broken = tables._replace(B1=tables.B1 * (1 + 1e-8))
    for module in (ms_allocation, ms_fast, ms_problem, ms_qp):  # every module that reads the tables
        monkeypatch.setattr(module, "_tables", lambda r, n: broken if (r, n) == (4, 7) else tables)
    with pytest.raises(ValueError, match=r"continuity, end or degree conditions are violated by .* above 1e-10"):
        min_snap(*STIFF)
