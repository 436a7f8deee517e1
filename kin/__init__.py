"""kin: robot kinematics for the robotics-fundamentals coursework, in Python.

Modules
-------
kin.mdh        Craig's modified DH link transform and chain product (Eqs. 2-3).
kin.lynx       The 5-DOF Lynxmotion arm: FK, workspace, closed-form IK (Part I).

Units: millimetres and radians everywhere.
"""

from .errors import Unreachable
from .lynx import Lynxmotion

__all__ = ["Unreachable", "Lynxmotion"]
__version__ = "0.1.0"
