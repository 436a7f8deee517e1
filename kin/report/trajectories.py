"""As printed: Part I's trajectories (Eq. 32, Appendices B-D, Figs. 8-10)."""

from __future__ import annotations

import numpy as np

# ----------------------------------------------------------------------------- Part I, trajectories
#: Appendix B (free motion): sample step ``tstep`` (s) and the equal time allocation ``ts`` (s) per segment.
APPENDIX_B = {"tstep": 0.01, "ts": (2.0, 2.0, 2.0, 2.0)}

#: Appendix C (straight line): speed ``v`` (mm/s) and loop step ``tstep`` (s).
APPENDIX_C = {"v": 5.0, "tstep": 1.0}

#: Appendix D (obstacle avoidance): the sphere's centre and radius R, the safe distance D (mm), the move, v, tstep.
APPENDIX_D = {
    "obstacle": (500.0, 125.0, 100.0),
    "R": 50.0,
    "D": 100.0,
    "start": (500.0, 250.0, 100.0),
    "goal": (500.0, 0.0, 100.0),
    "v": 1.0,
    "tstep": 1.0,
}

#: The captions of Figs. 8-10 as printed. Fig. 10 (the obstacle avoidance) repeats Fig. 9's caption.
FIGURE_CAPTIONS = {
    8: "Free motion trajectory. One timestamp represents 0.01 second.",
    9: "Straight line trajectory.",
    10: "Straight line trajectory.",
}


def get_coeff(theta_prev, theta_i):
    r"""Appendix E's ``getCoeff`` as printed: the cubic ``[p3, p2, p1, p0]`` from one keyframe angle to the next.

    ``p3 = (theta_prev - theta_i) / 4``, ``p2 = 3 (theta_i - theta_prev) / 4``, ``p1 = 0``,
    ``p0 = theta_prev``: Eqs. 24-26 solved with the duration :math:`T = 2` s written into the numbers
    (:math:`-2\Delta/T^3 = -\Delta/4`, :math:`3\Delta/T^2 = 3\Delta/4`). It takes no duration, so with any
    other ``ts`` the cubic misses the keyframe: at :math:`T = 1` it is half way, at :math:`T = 3` back at
    the start, with a velocity of :math:`-9\Delta/4` rad/s instead of 0. :func:`kin.trajectory.free_motion`
    takes the duration.

    Parameters
    ----------
    theta_prev, theta_i : float or array_like
        The joint angle at the start and at the end of the segment (rad).

    Returns
    -------
    ndarray, shape (4,) or (4, ...)
        Highest power first, as MATLAB's ``polyval`` takes it.

    Examples
    --------
    >>> p = get_coeff(-0.3717, -0.3155)             # theta_2 from K0 to K1 (Eq. 27-30)
    >>> p.round(5).tolist()
    [-0.01405, 0.04215, 0.0, -0.3717]
    >>> round(float(np.polyval(p, 3.0)), 4)         # with ts = 3 s it returns to theta_prev, not -0.3155
    -0.3717
    """
    a, b = np.asarray(theta_prev, dtype=float), np.asarray(theta_i, dtype=float)
    return np.array([(a - b) / 4, 3 * (b - a) / 4, np.zeros_like(a), a])


def eq32_segment_time(d_i, v):
    r"""Eq. 32 as printed: :math:`t_i = \lVert \mathbf{d}_i \rVert / v` (s).

    :math:`\mathbf{d}_i` is the *unit* direction of Eq. 31, so this is :math:`1/v` for every segment,
    whatever its length; the intended (and Appendix C's) time is :math:`\lVert K_{i+1} - K_i \rVert / v`.

    Examples
    --------
    >>> d = np.array([-150.0, 50.0, 150.0]) / np.linalg.norm([-150.0, 50.0, 150.0])   # Eq. 31, K0 -> K1
    >>> float(eq32_segment_time(d, 5.0)), round(float(np.linalg.norm([-150.0, 50.0, 150.0]) / 5.0), 3)
    (0.2, 43.589)
    """
    return np.linalg.norm(np.asarray(d_i, dtype=float), axis=-1) / float(v)


def appendix_b_velocity(arm, theta_dot):
    r"""Appendix B's end-effector "velocity" as printed: the FK evaluated at the joint *velocities* (mm).

    Appendix B (free-motion trajectory) computes ``[vel_x, vel_y, vel_z] = getFK(theta_dot_1, ...,
    theta_dot_5)``: a position of the arm at angles equal to the rates, not a velocity. It does not
    depend on where the arm is, and it is not linear in the rates. At rest (every rate zero) it gives
    the stretched arm's position, ``(L1 + L2, 0, d1 - L3)``, where the velocity is zero. The velocity
    is :math:`J(q)\,\dot q` (:meth:`kin.lynx.Lynxmotion.jacobian`, issue 12), which
    :attr:`kin.trajectory.Trajectory.pd` holds.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    theta_dot : array_like, shape (5,) or (N, 5)
        Joint velocities (rad/s).

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        What Appendix B prints as the velocity (its unit is really mm).

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> arm = Lynxmotion(L3=0.0)
    >>> appendix_b_velocity(arm, np.zeros(5)).tolist()    # at a keyframe, at rest
    [600.0, 0.0, 100.0]
    >>> q, qd = np.array([0.4636, -0.3717, 0.7435, -0.3717, 0.0]), np.array([0.1, 0.0, 0.0, 0.0, 0.0])
    >>> appendix_b_velocity(arm, qd).round(2).tolist(), (arm.jacobian(q) @ qd)[:3].round(2).tolist()  # vs J qd
    ([597.0, 59.9, 100.0], [-25.0, 50.0, 0.0])
    """
    return arm.fk(theta_dot)[..., :3]


def appendix_c_ticks(t_i, tstep):
    """How many times Appendix C's loop ``for t = 0:tstep:ts(i)`` runs: ``floor(ts(i) / tstep) + 1``.

    With ``tstep = 1`` s and a duration that is not a whole number of seconds that is ``ceil(t_i)``;
    each run adds ``direction * v`` (the distance of one second, whatever ``tstep`` is), so a segment
    of length ``v t_i`` is travelled as ``v ceil(t_i)``: it overshoots by ``v (ceil(t_i) - t_i)``, up to one
    ``v``, and a whole ``v`` when ``t_i`` is a whole number (``t_i + 1`` runs). MATLAB's colon operator
    includes the end point up to rounding: the small slack below stands for its tolerance.

    Examples
    --------
    >>> appendix_c_ticks(43.589, 1.0), appendix_c_ticks(3.0, 1.0), appendix_c_ticks(2.0, 0.01)
    (44, 4, 201)
    """
    return int(np.floor(float(t_i) / float(tstep) + 1e-10)) + 1


def appendix_c_path(keyframes, v, tstep=1.0):
    """The positions Appendix C's loop visits: from K0, ``ticks`` steps of ``direction * v`` per segment.

    ``ts(i) = norm(diffVec) / v`` (the corrected Eq. 32), the ``direction`` of Eq. 31, and for every
    ``t = 0:tstep:ts(i)`` one step ``last_pos = last_pos + direction(i, :) * v``; each segment starts
    where the previous one ended, so the overshoots add up.

    Parameters
    ----------
    keyframes : array_like, shape (K, 3) or (K, 5)
        Keyframes (mm); only the positions are used.
    v : float
        Speed (mm/s).
    tstep : float
        The loop's step (s).

    Returns
    -------
    positions : ndarray, shape (N, 3)
        ``pos_traj``: K0 and the position after every step (mm).
    ends : ndarray, shape (K - 1, 3)
        Where each segment's loop ends (mm), to compare with the keyframe it should reach.

    Examples
    --------
    >>> positions, ends = appendix_c_path(TABLE2, 5.0)
    >>> len(positions), np.linalg.norm(ends - TABLE2[1:, :3], axis=1).round(3).tolist()
    (199, [2.055, 4.798, 4.777, 3.891])
    """
    P = np.asarray(keyframes, dtype=float)[:, :3]
    step = np.diff(P, axis=0)
    distance = np.linalg.norm(step, axis=1)
    direction = step / distance[:, None]
    ticks = [appendix_c_ticks(d / v, tstep) for d in distance]
    increments = np.repeat(direction * v, ticks, axis=0)
    positions = np.vstack([P[:1], P[0] + np.cumsum(increments, axis=0)])
    return positions, positions[np.cumsum(ticks)]


def look_ahead_point(obstacle, R, D):
    """Appendix D's look-ahead waypoint as printed: ``[500 - R - D, 125, 100]``, the obstacle moved by -(R + D) in x.

    The plan goes start -> this point -> goal in two straight segments. The point itself is R + D from
    the centre, but the segments cut the corner: for the report's numbers they pass 96 mm from the
    centre, 46 mm from the surface, inside the safe distance D = 100 mm (and closer than the start and
    goal's own 75 mm).

    Examples
    --------
    >>> look_ahead_point(APPENDIX_D["obstacle"], APPENDIX_D["R"], APPENDIX_D["D"]).tolist()
    [350.0, 125.0, 100.0]
    """
    return np.asarray(obstacle, dtype=float) - np.array([float(R) + float(D), 0.0, 0.0])
