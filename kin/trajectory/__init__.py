r"""Trajectories between keyframes for the Lynxmotion arm (report section 1.5).

Every generator returns a :class:`Trajectory`: sample times ``t`` in seconds, joint angles ``q``
(rad), velocities ``qd`` (rad/s) and accelerations ``qdd`` (rad/s^2), the end-effector positions
``p`` (mm, the FK of ``q``, so they show what the arm actually does) and velocities ``pd`` (mm/s).
Behind the samples each trajectory keeps its exact :class:`Motion`, so that its figures (path length,
peak joint speed, integrals of squared derivatives) do not depend on the time step ``dt``.

* :func:`free_motion`: a cubic (Eq. 22) or quintic per joint and segment, at rest at every
  keyframe, a :class:`kin.ppoly.PiecewisePolynomial`.
* :func:`straight_line`: the end effector moves along the segments between keyframes (Eq. 31),
  arriving at each keyframe exactly at ``length / speed`` (Eq. 32 as intended) with a constant speed,
  or at rest with a trapezoidal speed profile (:class:`SpeedProfile`).
* :func:`follow_path`: the same for any :class:`PathGeometry` (a :class:`Line`, or the detour round a
  sphere that :func:`kin.obstacles.avoid_sphere` builds), timed by a :class:`Timing`.

Continuity classes (:attr:`Trajectory.continuity`, the highest derivative of ``q(t)`` continuous
everywhere inside the motion): the cubic's acceleration jumps at the interior keyframes (1), the
quintic's jerk (2); the constant-speed line's velocity turns at every interior keyframe (0); the
trapezoid's acceleration jumps at the corners of the profile (1); a single straight segment at constant
speed is smooth (``math.inf``). The integral of the squared ``nu``-th derivative is finite exactly when
the continuity is at least ``nu - 1``, and :meth:`Trajectory.integral_of_squared` returns ``math.inf``
otherwise.

Lengths in mm, angles in rad, times in s.

Modules
-------
``options`` (kinds, limits, argument checks), ``timing`` (:class:`Timing`, :class:`SpeedProfile`), ``paths``
(:class:`PathGeometry`, :class:`Line`, the motions), ``container`` (:class:`Trajectory`), ``keyframes``
(:func:`keyframe_joints`, :func:`sample_times`), ``joint_space`` (:func:`free_motion`, :func:`joint_path`) and
``task_space`` (:func:`straight_line`, :func:`follow_path`).
"""

from .container import Trajectory, TrajectorySummary, comparison_table
from .joint_space import free_motion, joint_path
from .keyframes import keyframe_joints, sample_times
from .options import (
    BREAK_RTOL,
    DEFAULT_RAMP_TIME,
    DT_SLACK,
    JOIN_RTOL,
    MAX_JOINT_ANGLE,
    MAX_SAMPLES,
    MIN_LENGTH,
    RATE_RTOL,
    Kind,
    Profile,
    Space,
)
from .paths import Line, Motion, PathGeometry
from .task_space import follow_path, straight_line
from .timing import SpeedProfile, Timing, speed_profile

__all__ = [
    "BREAK_RTOL",
    "DEFAULT_RAMP_TIME",
    "DT_SLACK",
    "JOIN_RTOL",
    "MAX_JOINT_ANGLE",
    "MAX_SAMPLES",
    "MIN_LENGTH",
    "RATE_RTOL",
    "Line",
    "Motion",
    "PathGeometry",
    "SpeedProfile",
    "Timing",
    "Trajectory",
    "TrajectorySummary",
    "comparison_table",
    "follow_path",
    "free_motion",
    "joint_path",
    "keyframe_joints",
    "sample_times",
    "speed_profile",
    "straight_line",
]
