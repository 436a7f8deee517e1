r"""The coursework report's data and formulas *as printed*: one source for notebooks and tests.

Everything here is transcribed from the report (kept at ``../shared/seed/``), with its table,
equation or appendix number, so that a notebook or a test can show exactly where the printed
version goes wrong next to what :mod:`kin` computes. Nothing in the rest of :mod:`kin` imports
this module: it is evidence, not machinery.

Units as in the report: millimetres and radians (degrees only where a table prints them).

Sections
--------
* Part I, forward kinematics (Table 1, Eq. 6, Appendix A)
* Part I, inverse kinematics (Tables 2-4, Eqs. 9-19)
* Part I, trajectories (Eqs. 22-32, Appendices B-D)
* Part II, the planar 3-RRR robot (Table 5, Eqs. 33-47, Appendices F-G)
* Part III, minimum snap (Eqs. 48-55, Tables 6-7, Appendix H)
"""

from __future__ import annotations

import numpy as np

__all__ = ["TABLE2", "TABLE3", "TABLE4", "TABLE5", "TABLE7", "SECTION_1_3"]

# ----------------------------------------------------------------------------- Part I, forward kinematics

#: Section 1.3: the link lengths (mm) and joint ranges (deg) as listed there. Note L2 = 400 mm, where
#: Eq. 6, Table 1 and the IK code use 300 mm.
SECTION_1_3 = {
    "d1": 100.0, "L1": 300.0, "L2": 400.0, "L3": 150.0,
    "theta1_deg": (0.0, 360.0), "theta2_deg": (0.0, 180.0), "theta3_deg": (0.0, 360.0), "theta4_deg": (0.0, 360.0),
}

# ----------------------------------------------------------------------------- Part I, inverse kinematics

#: Table 2 / Eq. 21: the keyframes, rows ``[x, y, z, psi, mu]`` (mm, rad).
TABLE2 = np.array([[500.0, 250.0, 100.0, 0.0, 0.0],
                   [350.0, 300.0, 250.0, 0.0, 0.0],
                   [200.0, 400.0, 300.0, 0.0, 0.0],
                   [150.0, 200.0, 150.0, 0.0, 0.0],
                   [400.0, 0.0, 100.0, 0.0, 0.0]])
TABLE2.flags.writeable = False

#: Table 3: the report's IK of Table 2 with L3 = 0 (rad, printed to 4 decimals): the elbow-down branch.
TABLE3 = np.array([[0.4636, -0.3717, 0.7435, -0.3717, 0.0],
                   [0.7086, -0.3155, 1.2603, -0.9447, 0.0],
                   [1.1071, -0.1949, 1.2310, -1.0360, 0.0],
                   [0.9273, -0.9345, 2.2638, -1.3293, 0.0],
                   [0.0000, -0.8411, 1.6821, -0.8411, 0.0]])
TABLE3.flags.writeable = False

#: Table 4: the report's FK of Table 3, rows ``[x, y, z, psi, mu]`` (mm, rad, 4 decimals).
TABLE4 = np.array([[500.0109, 249.9757, 100.0280, 0.0001, 0.0],
                   [349.9978, 299.9821, 250.0264, 0.0001, 0.0],
                   [200.0107, 399.9728, 300.0265, 0.0001, 0.0],
                   [150.0068, 200.0111, 150.0037, 0.0000, 0.0],
                   [400.0083, -0.0000, 99.9800, -0.0001, 0.0]])
TABLE4.flags.writeable = False

# ----------------------------------------------------------------------------- Part I, trajectories

# ----------------------------------------------------------------------------- Part II, the 3-RRR robot

#: Table 5: the parallel robot's dimensions (mm).
TABLE5 = {"SA": 170.0, "L": 130.0, "R": 290.0, "r": 130.0}

# ----------------------------------------------------------------------------- Part III, minimum snap

#: Table 7: the 1-D minimum-snap example, ``(position, velocity, acceleration)`` at t = 0 and t = T = 1 s.
TABLE7 = {"start": (0.0, 1.0, 0.0), "end": (1.0, 0.0, 0.0), "T": 1.0}
