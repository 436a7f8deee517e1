"""kin: robot kinematics for the robotics-fundamentals coursework, in Python.

Modules
-------
kin.mdh         Craig's modified DH link transform and chain product (Eq. 2, Eq. 3), and standard DH.
kin.lynx        The 5-DOF Lynxmotion arm: FK, workspace, closed-form IK (Part I).
kin.ppoly       Piecewise polynomials in local time (the common currency of the trajectories).
kin.trajectory  Free motion and straight lines between keyframes (Part I).
kin.sphere      The sphere obstacle and the clearance report (Part I).
kin.obstacles   Clearance from a sphere and paths that keep it (Part I).
kin.parallel    The planar 3-RRR parallel robot (Part II).
kin.minsnap     Minimum-snap trajectories (Part III).
kin.urdf        The arm as a URDF (metres, radians), for other robotics tools.
kin.ssc32       Trajectories as Lynxmotion SSC-32 servo commands, and the serial line to the arm.
kin.report      The report's tables and formulas as printed, for comparison.
kin.angles      Angle conventions (``wrap``).
kin.plotting, kin.widgets  Drawings and slider panels for the notebooks (need matplotlib, ipywidgets).

Units: millimetres and radians everywhere.
"""

from importlib.metadata import PackageNotFoundError, version

from .angles import wrap
from .errors import SelfMotion, Unreachable
from .lynx import Lynxmotion
from .minsnap import MinSnapTrajectory, allocate_times, min_snap
from .obstacles import ClearanceReport, Sphere, avoid_sphere
from .parallel import Planar3RRR
from .ppoly import PiecewisePolynomial
from .trajectory import Trajectory, free_motion, keyframe_joints, straight_line

__all__ = [
    "ClearanceReport",
    "Lynxmotion",
    "MinSnapTrajectory",
    "PiecewisePolynomial",
    "Planar3RRR",
    "SelfMotion",
    "Sphere",
    "Trajectory",
    "Unreachable",
    "allocate_times",
    "avoid_sphere",
    "free_motion",
    "keyframe_joints",
    "min_snap",
    "straight_line",
    "wrap",
]

try:
    __version__ = version("kin")
except PackageNotFoundError:  # pragma: no cover - running from a source tree without installing
    __version__ = "0.0.0+unknown"
