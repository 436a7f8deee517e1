r"""The planar 3-RRR parallel robot of Part II: IK, DK, exact workspace, singularities.

Geometry (as in the report's code, Appendix F; its Eq. 35, Eq. 36, Eq. 39 and Eq. 40 differ: :mod:`kin.report`)
---------------------------------------------------------------------------------------------------------------
* Base frame {B} at the centre of the base triangle; base joints
  ``B_i = R (cos phi_i, sin phi_i)`` with ``phi_i = 90, 210, 330 deg`` (:data:`PHI`).
* Platform frame {C} at ``(X_c, Y_c)``, turned by ``alpha`` (Eq. 33); platform joints
  ``P_i = C + r (cos(alpha + phi_i), sin(alpha + phi_i))``.
* Leg i: the actuated link ``S_A`` from ``B_i`` at the angle ``theta_i`` (measured from the x
  axis of {B}) to the elbow ``E_i``, then the passive link ``L`` from ``E_i`` to ``P_i``, at the
  angle ``psi_i`` (Eq. 41).

Lengths in mm, angles in rad. Each leg has two elbow positions, so a pose has up to 2**3 = 8
*working modes* (:data:`MODES`), named by one sign per leg: ``"+"`` puts the elbow
counter-clockwise of the line from ``B_i`` to ``P_i``, ``"-"`` clockwise.

Tolerances
----------
Every tolerance is a named constant below, relative to a length of the robot (so that a robot
scaled by any factor in the supported range behaves the same): :data:`REACH_TOL`,
:data:`FK_RESIDUAL_TOL`, :data:`FK_UNIT_CIRCLE_TOL`, :data:`FK_ZERO_TOL`, :data:`FK_RANK_TOL`,
:data:`FK_SAME_POSE_TOL`, :data:`CONSISTENCY_TOL`. The supported dimensions are
:data:`LENGTH_RANGE` with a spread of at most :data:`MAX_ASPECT`.

Modules
-------
``model`` (modes, tolerances, one leg), ``robot`` (:class:`Planar3RRR` and its geometry), ``ik``, ``fk`` (direct
kinematics), ``workspace`` and ``velocity`` (the Jacobians and singularities).
"""

from .model import (
    CONSISTENCY_TOL,
    FK_NEWTON_STEPS,
    FK_RANK_TOL,
    FK_RESIDUAL_TOL,
    FK_SAME_POSE_TOL,
    FK_UNIT_CIRCLE_TOL,
    FK_ZERO_TOL,
    LENGTH_RANGE,
    MAX_ASPECT,
    MODES,
    PHI,
    REACH_TOL,
    Float,
    Mode,
)
from .robot import Planar3RRR

__all__ = [
    "CONSISTENCY_TOL",
    "FK_NEWTON_STEPS",
    "FK_RANK_TOL",
    "FK_RESIDUAL_TOL",
    "FK_SAME_POSE_TOL",
    "FK_UNIT_CIRCLE_TOL",
    "FK_ZERO_TOL",
    "LENGTH_RANGE",
    "MAX_ASPECT",
    "MODES",
    "PHI",
    "REACH_TOL",
    "Mode",
    "Planar3RRR",
]
