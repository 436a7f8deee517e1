"""Speed benchmarks, run by ``make bench`` (not part of ``make test``).

Each benchmark times a ``kin`` function against a baseline computed in the
same process (a hand-written numpy closed form, a Python loop port of the
report's code, ...), so the ratios are meaningful on a shared, noisy machine
where absolute times are not.
"""

import time

import numpy as np


def best_time(fn, *args, repeats=5, **kwargs):
    """Best wall time (s) over ``repeats`` calls of ``fn(*args, **kwargs)``; also the last result."""
    best, out = np.inf, None
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn(*args, **kwargs)
        best = min(best, time.perf_counter() - start)
    return best, out
