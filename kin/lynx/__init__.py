r"""The 5-DOF Lynxmotion-style arm of Part I: forward kinematics, workspace, inverse kinematics.

Conventions (stated once, kept everywhere)
------------------------------------------
* Lengths in millimetres, angles in radians.
* Joint vector ``q = [theta1, theta2, theta3, theta4, theta5]``: base yaw, shoulder, elbow,
  wrist pitch, wrist roll (report section 1.1). Shapes ``(5,)`` for one configuration,
  ``(N, 5)`` for a batch.
* Frames follow Craig's modified DH convention with the parameters of Table 1; the *end of
  the chain* is the origin of frame {5}, and its z axis is the *tool axis*.
* Pose ``[x, y, z, psi, mu]``: the position of the end of the chain in frame {0} (Eq. 4 and Eq. 5),
  the pitch ``psi = theta2 + theta3 + theta4`` and the roll ``mu = theta5`` (Eq. 6). The pose
  vector is **joint-defined**: the same ``psi`` with the back shoulder (theta1 + pi) points
  the tool another way. The back shoulder reaches the frame of the front-shoulder pose
  ``[x, y, z, psi, mu]`` with the pose ``[x, y, z, -psi, mu + pi]``. To ask for a physical
  end frame use :meth:`Lynxmotion.ik_frame`.
* IK branches (:data:`BRANCHES`): shoulder ``"front"`` (theta1 = atan2(y, x)) or ``"back"``
  (theta1 + pi); elbow ``"up"`` (theta3 <= 0 with the front shoulder, >= 0 with the back one)
  or ``"down"`` (the report's Table 3 is front/down). Solutions are wrapped to (-pi, pi].

Modules
-------
``model`` (Table 1, symbols, branches, tolerances), ``symbolic`` (the sympy derivation), ``fk``, ``velocity``,
``workspace``, ``ik`` (poses), ``paths`` (IK along a path), ``frame`` (IK of end frames), ``checks`` (input
checks) and ``arm`` (the :class:`Lynxmotion` facade, whose methods call them).

Derive once, compute from the derivation: the chain product of Table 1 is formed with sympy
(:func:`kin.mdh.mdh_transform`, Eq. 2 and Eq. 3), simplified with the sum-of-angles identities, and
every numeric FK (batch and single configuration, position and all five frames) is
:func:`sympy.lambdify`-generated from it. The closed-form IK is one kernel written once for
numpy arrays and for Python floats (the single-pose fast path).

Tolerances (module constants)
-----------------------------
:data:`REACH_RTOL` (reach limits, relative to the arm's size), :data:`ANGLE_TOL` (joint-range
boundaries), :data:`RIGID_TOL` (a frame's rotation and last row), :data:`PLANE_TOL` (how far a
tool axis may leave the arm's plane), :data:`MAX_LENGTH`, :data:`MIN_LENGTH` and
:data:`MIN_LINK_RATIO` (the dimensions the arithmetic is accurate for).
"""

from .arm import Lynxmotion
from .model import (
    ANGLE_TOL,
    BRANCHES,
    DAMPING,
    DIMENSIONS,
    MAX_LENGTH,
    MIN_LENGTH,
    MIN_LINK_RATIO,
    PLANE_TOL,
    REACH_RTOL,
    RESIDUAL_FACTOR,
    RIGID_TOL,
    SINGULAR_TOL,
    SINGULARITIES,
    THETA,
    THETA_DOT,
    Elbow,
    Float,
    MDHRow,
    Shoulder,
    T,
)
from .workspace import AxisSegment, BoundaryArc, WorkspaceSamples, WorkspaceSection

__all__ = [
    "ANGLE_TOL",
    "BRANCHES",
    "DAMPING",
    "DIMENSIONS",
    "MAX_LENGTH",
    "MIN_LENGTH",
    "MIN_LINK_RATIO",
    "PLANE_TOL",
    "REACH_RTOL",
    "RESIDUAL_FACTOR",
    "RIGID_TOL",
    "SINGULARITIES",
    "SINGULAR_TOL",
    "THETA",
    "THETA_DOT",
    "AxisSegment",
    "BoundaryArc",
    "Elbow",
    "Lynxmotion",
    "MDHRow",
    "Shoulder",
    "WorkspaceSamples",
    "WorkspaceSection",
]
