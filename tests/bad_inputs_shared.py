"""Bad-input entries for the shared pieces: the angle wrap (the piecewise polynomial is in bad_inputs_trajectory)."""

import numpy as np

from kin import wrap

from .badinput import Entry

ENTRIES = [
    # elementwise on any shape; NaN (an unreachable row of a batch IK) stays NaN
    Entry(
        "wrap",
        lambda angle: wrap(angle),
        {"angle": [0.1, 4.0]},
        allowed={"angle": {"wrong shape", "3-D", "nan", "nan array"}},
        check=lambda r: bool(np.all(np.isnan(r) | ((r > -np.pi) & (r <= np.pi)))),
    ),
]
