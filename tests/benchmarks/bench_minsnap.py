"""Minimum snap: the banded "fast" solver against cvxpy, and their scaling in M (issue: minimum snap)."""

import warnings

import numpy as np

from kin.minsnap import min_snap

from . import best_time


def problem(M, rng, spread=False):
    W = rng.normal(0, 100, (M + 1, 3))
    T = np.exp(rng.uniform(np.log(0.02), np.log(50), M)) if spread else rng.uniform(0.5, 3.0, M)
    return W, T


def run():
    rng = np.random.default_rng(0)
    rows, fast_times = [], {}
    previous = None
    for M in (10, 100, 1000, 10_000, 100_000):
        W, T = problem(M, rng)
        t, traj = best_time(min_snap, W, T, method="fast", repeats=3)
        fast_times[M] = (t, W, T)
        growth = f"{t / previous:.1f}x per 10x M" if previous else ""
        previous = t
        target = {10_000: "< 100 ms", 100_000: "< 1 s"}.get(M, "<= 12x per decade" if growth else "")
        rows.append((f"fast, 3-D, M = {M}", f"{t * 1e3:.2f} ms", f"residual {traj.info['residual']:.1e}; {growth}",
                     target))
    min_snap([0.0, 1.0], [1.0], method="cvxpy")  # warm up: cvxpy's first call compiles and imports
    for M in (10, 100, 1000):
        t_fast, W, T = fast_times[M]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t, traj = best_time(min_snap, W, T, method="cvxpy", repeats=1)
        fast = min_snap(W, T, method="fast")
        agree = np.abs(fast(np.linspace(0, T.sum(), 2000)) - traj(np.linspace(0, T.sum(), 2000))).max() / 100
        rows.append((f"cvxpy (Clarabel), 3-D, M = {M}", f"{t * 1e3:.0f} ms",
                     f"{t / t_fast:.0f}x fast; res {traj.info['residual']:.0e}; diff {agree:.0e}", ""))
    W, T = problem(30, rng, spread=True)
    for method in ("fast", "cvxpy"):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            traj = min_snap(W, T, method=method)
        rows.append((f"durations in [0.02, 50] s, M = 30, {method}", f"res {traj.info['residual']:.1e}",
                     f"status {traj.info['status']}, cost {traj.snap_cost():.6e}", ""))
    return rows
