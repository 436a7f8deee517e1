"""Minimum snap: the banded "fast" solver against scipy and cvxpy, its scaling in M, accuracy against spread.

Baselines run in the same process: scipy's interpolating B-spline of degree 7 (``make_interp_spline``,
the same optimum by another banded solve) and cvxpy/Clarabel on the same problems. Accuracy is measured
against the exact rational reference of ``tests/test_minsnap_accuracy.py``.
"""

import warnings

import numpy as np
from scipy.interpolate import make_interp_spline

from kin.minsnap import allocate_times, min_snap
from kin.report import TABLE2

from . import best_time


def problem(M, rng, spread=False):
    W = rng.normal(0, 100, (M + 1, 3))
    T = np.exp(rng.uniform(np.log(0.02), np.log(50), M)) if spread else rng.uniform(0.5, 3.0, M)
    return W, T


def scipy_spline(W, T):
    x = np.concatenate([[0.0], np.cumsum(T)])
    rest = [(i, np.zeros(W.shape[1])) for i in (1, 2, 3)]
    return make_interp_spline(x, W, k=7, bc_type=(rest, rest))


def timing_rows(rng):
    rows, previous, fast_times = [], None, {}
    for M in (10, 100, 1000, 10_000, 100_000):
        W, T = problem(M, rng)
        t, traj = best_time(min_snap, W, T, method="fast", repeats=3)
        t_sp, _ = best_time(scipy_spline, W, T, repeats=3)
        fast_times[M] = (t, W, T)
        growth = f"; {t / previous:.1f}x per 10x M" if previous else ""
        previous = t
        target = {10_000: "< 100 ms", 100_000: "< 1 s"}.get(M, "")
        rows.append((f"fast, 3-D, M = {M}", f"{t * 1e3:.2f} ms", f"{t / t_sp:.2f}x scipy B-spline{growth}", target))
    W = TABLE2[:, :3]
    T = allocate_times(W, 8.0, "equal")
    t, _ = best_time(min_snap, W, T, repeats=20)
    rows.append(
        ("fast, Table 2 (4 segments), one solve", f"{t * 1e3:.2f} ms", "the panel's solve per slider move", "< 5 ms")
    )
    t, _ = best_time(allocate_times, W, 8.0, "optimal", repeats=5)
    t_d, _ = best_time(allocate_times, W, 8.0, "distance", repeats=20)
    rows.append(
        ("allocate_times(Table 2, 8 s, 'optimal')", f"{t * 1e3:.1f} ms", f"{t / t_d:.0f}x 'distance'", "< 30 ms")
    )
    min_snap([0.0, 1.0], [1.0], method="cvxpy")  # warm up: cvxpy's first call compiles and imports
    for M in (10, 100, 1000):
        t_fast, W, T = fast_times[M]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t, traj = best_time(min_snap, W, T, method="cvxpy", repeats=1)
        rows.append(
            (
                f"cvxpy (Clarabel, polished), 3-D, M = {M}",
                f"{t * 1e3:.0f} ms",
                f"{t / t_fast:.0f}x fast; Clarabel alone off by {traj.report.solver_error:.0e}",
                "",
            )
        )
    return rows


def accuracy_rows():
    from tests.test_minsnap_accuracy import errors

    rows = []
    W = np.array([[0, 0, 0], [100, 50, 20], [200, -30, 60], [150, 80, 0]], float)
    zero = np.zeros((3, 3))
    for spread in (1.0, 1e2, 1e4, 1e6):
        T = np.array([spread, 1.0, spread])
        worst = {}
        for method in ("fast", "cvxpy"):
            traj = min_snap(W, T, method=method)
            worst[method] = max(errors(traj, W, T, 4, zero, zero))
            clarabel = traj.report.solver_error if method == "cvxpy" else None
        rows.append(
            (
                f"accuracy, durations [{spread:g}, 1, {spread:g}] s",
                f"{worst['fast']:.1e}",
                f"cvxpy {worst['cvxpy']:.1e}, Clarabel alone {clarabel:.0e}",
                "<= 1e-9",
            )
        )
    T = np.array([1 / 300, 1.0, 300.0])
    traj = min_snap(W, T)
    miss = np.abs(traj(traj.breaks) - W).max()
    rows.append(
        (
            "issue example [1/300, 1, 300] s: waypoint miss",
            f"{miss:.1e} mm",
            f"error {max(errors(traj, W, T, 4, zero, zero)):.1e} (was 16.7 mm)",
            "<= 1e-12 x scale",
        )
    )
    return rows


def run():
    rng = np.random.default_rng(0)
    return timing_rows(rng) + accuracy_rows()
