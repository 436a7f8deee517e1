"""Minimum snap: the banded "fast" solver against scipy and cvxpy, its scaling in M, accuracy against spread.

Baselines run in the same process: scipy's interpolating B-spline of degree 7 (``make_interp_spline``,
the same optimum by another banded solve) and cvxpy/Clarabel on the same problems. Accuracy is measured
against the exact rational reference of ``tests/test_minsnap_accuracy.py``.
"""

import ctypes
import glob
import os
import time
import warnings
from contextlib import contextmanager

import numpy as np
from scipy.interpolate import make_interp_spline
from scipy.linalg import solve_banded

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


@contextmanager
def one_blas_thread():
    """numpy's and scipy's OpenBLAS on one thread (the issue's protocol: one core), restored afterwards.

    CPU time counts every thread, and OpenBLAS threads that wait for a core on a loaded machine spin.
    """
    import numpy
    import scipy

    libs = []
    for package in (numpy, scipy):
        where = os.path.join(os.path.dirname(os.path.dirname(package.__file__)), f"{package.__name__}.libs")
        for path in glob.glob(os.path.join(where, "libscipy_openblas*.so*")):
            lib = ctypes.CDLL(path)
            for suffix in ("64_", "_64_", ""):
                get = getattr(lib, f"scipy_openblas_get_num_threads{suffix}", None)
                put = getattr(lib, f"scipy_openblas_set_num_threads{suffix}", None)
                if get is not None and put is not None:
                    libs.append((put, get()))
                    put(1)
                    break
    try:
        yield len(libs)
    finally:
        for put, threads in libs:
            put(threads)


def cpu_time(fn, *args, repeats=7, **kwargs):
    """Best CPU time (s) of this process over ``repeats`` calls: a shared machine's waits do not count."""
    best = np.inf
    for _ in range(repeats):
        start = time.process_time()
        fn(*args, **kwargs)
        best = min(best, time.process_time() - start)
    return best


def floor_rows(rng):
    """min_snap (fast) against the physical floor: one banded solve of 4 unknowns per knot and dimension.

    The floor is scipy's ``solve_banded`` (LAPACK gbsv) of a random diagonally dominant matrix with
    half-bandwidth 7 and 12 (M + 1) unknowns for 3-D problems, timed in the same process; both in CPU time.
    """
    with one_blas_thread() as found:
        return _floor_rows(rng, found)


def _floor_rows(rng, found):
    rows = []
    note = "" if found else " (BLAS threads not set)"
    for M, target in ((1000, 5.0), (10_000, 3.0)):
        W, T = rng.normal(0, 100, (M + 1, 3)), rng.uniform(0.5, 2.0, M)
        N = 12 * (M + 1)
        band = rng.uniform(-1.0, 1.0, (15, N))
        band[7] += 16.0
        rhs = rng.normal(size=N)
        t_floor = cpu_time(solve_banded, (7, 7), band, rhs)
        t = cpu_time(min_snap, W, T, method="fast")
        rows.append(
            (
                f"fast, 3-D, M = {M}, CPU time",
                f"{t * 1e3:.2f} ms",
                f"{t / t_floor:.2f}x the banded floor ({t_floor * 1e3:.2f} ms){note}",
                f"<= {target:g}x floor",
            )
        )
    return rows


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
    rows = floor_rows(rng)
    with one_blas_thread():  # the wall times too, on one core as the issue measures them
        return rows + timing_rows(rng) + accuracy_rows()
