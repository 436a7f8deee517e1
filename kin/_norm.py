"""``hypot`` computed the same way, to the bit, on Python floats and on numpy arrays.

``math.hypot`` and ``np.hypot`` differ in the last bit for about 0.5% of arguments. The IK of the arm and of
the 3-RRR robot decide reach and base-axis thresholds on such a length, on one pose with Python floats and on
a batch with numpy: with two different hypots one pose could be solved alone and refused in a batch. Both
paths take ``sqrt(x x + y y)`` instead, whose steps are correctly rounded in both (within 1 ulp of the exact
value; a square that overflows is a length far beyond any reach, inf).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def norm_one(x: float, y: float) -> float:
    """``hypot(x, y)`` of two Python floats as ``sqrt(x x + y y)`` (the bits of :func:`norm_array`)."""
    return math.sqrt(x * x + y * y)


def norm_array(x: Any, y: Any) -> Any:
    """:func:`norm_one` on arrays, bit for bit (numpy's ufuncs neither fuse nor reorder the operations)."""
    with np.errstate(over="ignore", under="ignore"):
        return np.sqrt(x * x + y * y)
