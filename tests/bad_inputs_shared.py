"""Bad-input entries for the shared pieces: the angle wrap and the piecewise polynomial."""

import numpy as np

from kin import wrap
from kin.ppoly import PiecewisePolynomial

from .badinput import Entry

ENTRIES = [
    # elementwise on any shape; NaN (an unreachable row of a batch IK) stays NaN
    Entry("wrap", lambda angle: wrap(angle), {"angle": [0.1, 4.0]},
          allowed={"angle": {"wrong shape", "3-D", "nan", "nan array"}},
          check=lambda r: bool(np.all(np.isnan(r) | ((r > -np.pi) & (r <= np.pi))))),
    Entry("PiecewisePolynomial", lambda coefficients, durations, t0: PiecewisePolynomial(coefficients, durations, t0),
          {"coefficients": [[[0.0], [1.0]]], "durations": [1.0], "t0": 0.0},
          names={"coefficients": ("durations",)}),
]
