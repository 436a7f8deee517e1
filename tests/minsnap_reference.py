"""The exact rational reference of minimum snap (python-flint), shared by the accuracy and white-box tests.

Written independently of kin: the KKT system of Eq. 50 in the local-time monomial coefficients of every
segment, with the float inputs converted exactly to rationals and solved exactly.
"""

from fractions import Fraction
from math import factorial

import flint
import numpy as np

ACCURACY = 1e-9


def q(x):
    return flint.fmpq(*Fraction(float(x)).as_integer_ratio())


def ff(j, r):
    return factorial(j) // factorial(j - r) if j >= r else 0


def exact(W, T, r, v0, v1):
    """Exact minimiser: per segment a list of n + 1 coefficient columns (ascending, local time), fmpq."""
    W, T = np.asarray(W, float), np.asarray(T, float)
    M, D, n = len(T), W.shape[1], 2 * r - 1
    m = n + 1
    Tq = [q(t) for t in T]
    rows = []

    def deriv(k, nu, end):
        return {
            k * m + j: (flint.fmpq(ff(j, nu)) * Tq[k] ** (j - nu) if end else flint.fmpq(ff(j, nu)))
            for j in range(nu, m)
            if end or j == nu
        }

    zero = [flint.fmpq(0)] * D
    for k in range(M):
        rows.append((deriv(k, 0, False), [q(x) for x in W[k]]))
        rows.append((deriv(k, 0, True), [q(x) for x in W[k + 1]]))
    for k in range(M - 1):
        for nu in range(1, r):
            row = deriv(k, nu, True)
            for key, val in deriv(k + 1, nu, False).items():
                row[key] = row.get(key, flint.fmpq(0)) - val
            rows.append((row, zero))
    for nu, v in enumerate(v0, start=1):
        rows.append((deriv(0, nu, False), [q(x) for x in v]))
    for nu, v in enumerate(v1, start=1):
        rows.append((deriv(M - 1, nu, True), [q(x) for x in v]))
    sol = kkt_solution(rows, Tq, r, D)
    coeffs = [[[sol[k * m + j, d] for d in range(D)] for j in range(m)] for k in range(M)]
    return coeffs, Tq


def kkt_solution(rows, Tq, r, D):
    """The exact solution of the KKT system: the cost of every segment in its monomial coefficients (the Hessian
    of Eq. 48 in local time) bordered by the equality ``rows`` (dict column -> value, right-hand side per
    dimension); the coefficients first (segment by segment, ``2 r`` each), then the multipliers."""
    M, m = len(Tq), 2 * r
    N = M * m
    K = flint.fmpq_mat(N + len(rows), N + len(rows))
    rhs = flint.fmpq_mat(N + len(rows), D)
    for k in range(M):
        for i in range(r, m):
            for j in range(r, m):
                p = i + j - 2 * r + 1
                K[k * m + i, k * m + j] = 2 * flint.fmpq(ff(i, r) * ff(j, r), p) * Tq[k] ** p
    for c, (row, b) in enumerate(rows):
        for col, val in row.items():
            K[N + c, col] = K[col, N + c] = val
        for d in range(D):
            rhs[N + c, d] = b[d]
    return K.solve(rhs)


def evaluate(C, k, tau, nu):
    return np.array(
        [
            float(sum((ff(j, nu) * C[k][j][d] * tau ** (j - nu) for j in range(nu, len(C[k]))), flint.fmpq(0)))
            for d in range(len(C[k][0]))
        ]
    )


def cost(C, Tq, r):
    total = flint.fmpq(0)
    for k, ck in enumerate(C):
        for d in range(len(ck[0])):
            for i in range(r, len(ck)):
                for j in range(r, len(ck)):
                    p = i + j - 2 * r + 1
                    total += ck[i][d] * ck[j][d] * flint.fmpq(ff(i, r) * ff(j, r), p) * Tq[k] ** p
    return float(total)


def errors(traj, W, T, r, v0, v1):
    """(trajectory, derivatives, jumps, cost) relative errors against the exact minimiser."""
    C, Tq = exact(W, T, r, v0, v1)
    M = len(T)
    s = np.linspace(0.0, 1.0, 11)
    worst_p = worst_d = worst_j = 0.0
    sizes = []
    for k in range(M):
        near = s <= 0.5
        t = np.where(near, traj.breaks[k] + s * T[k], traj.breaks[k + 1] - (1 - s) * T[k])
        tau = [q(ti) - q(traj.breaks[k]) if nr else Tq[k] + q(ti) - q(traj.breaks[k + 1]) for ti, nr in zip(t, near)]
        ref = np.array([evaluate(C, k, x, 0) for x in tau])
        size = max(np.abs(ref - W[k]).max(), np.abs(W[k + 1] - W[k]).max())
        sizes.append(size)
        worst_p = max(worst_p, np.abs(traj(t) - ref).max() / size)
        for nu in range(1, 2 * r - 1):
            natural = size * factorial(nu) / T[k] ** nu
            start = factorial(nu) * traj.normalised[k, nu] / T[k] ** nu
            end = factorial(nu) * traj.normalised_end[k, nu] / T[k] ** nu
            worst_d = max(
                worst_d,
                np.abs(start - evaluate(C, k, flint.fmpq(0), nu)).max() / natural,
                np.abs(end - evaluate(C, k, Tq[k], nu)).max() / natural,
            )
    for nu in range(1, 2 * r - 1):
        natural = np.maximum(np.array(sizes[:-1]) / T[:-1] ** nu, np.array(sizes[1:]) / T[1:] ** nu) * factorial(nu)
        if M > 1:
            worst_j = max(worst_j, float(np.max(np.abs(traj.jumps(nu)) / natural[:, None])))
    J = cost(C, Tq, r)
    return worst_p, worst_d, worst_j, abs(traj.cost() - J) / J
