"""kin: robot kinematics for the robotics-fundamentals coursework, in Python.

Modules
-------
kin.mdh        Craig's modified DH link transform and chain product (Eqs. 2-3).
kin.lynx       The 5-DOF Lynxmotion arm: FK, workspace, closed-form IK (Part I).
kin.trajectory Free motion, straight lines and sphere avoidance between keyframes (Part I).
kin.parallel   The planar 3-RRR parallel robot (Part II).
kin.minsnap    Minimum-snap trajectories (Part III).
kin.plotting, kin.widgets  Drawings and slider panels for the notebooks (need matplotlib, ipywidgets).

Units: millimetres and radians everywhere.
"""

from .errors import Unreachable
from .lynx import Lynxmotion

__all__ = ["Unreachable", "Lynxmotion"]
__version__ = "0.1.0"
