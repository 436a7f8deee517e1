"""White-box tests of kin.trajectory's private steps: one-sided derivatives at a break, the checks of a followed path."""

import numpy as np
import pytest
from numpy.polynomial import Polynomial

import kin.trajectory.options as traj_options
import kin.trajectory.paths as traj_paths
import kin.trajectory.task_space as task_space
from kin import Unreachable, trajectory
from kin.lynx import Lynxmotion
from kin.report import TABLE2
from kin.trajectory import (
    SpeedProfile,
    keyframe_joints,
    straight_line,
)


class _PowerCurve:
    """A test geometry g(s) = [s, s^2/2, s^3/6, s^4/24, s^5/120]: every derivative 1..4 is non-zero somewhere."""

    polynomial = True
    length = 100.0
    joints = np.empty(0)
    coefficients = ((0, 1), (0, 0, 1 / 2), (0, 0, 0, 1 / 6), (0, 0, 0, 0, 1 / 24), (0, 0, 0, 0, 0, 1 / 120))

    def pose(self, s):
        return np.stack([Polynomial(c)(s) for c in self.coefficients], axis=-1)

    def derivatives(self, s, piece):
        return np.stack(
            [np.stack([Polynomial(c).deriv(k)(s) for c in self.coefficients], axis=-1) for k in range(1, 5)], axis=1
        )


@pytest.mark.parametrize(
    "tau, law_piece, s_local",
    [
        (0.3, 0, Polynomial([0.0, 0.0, 50.0])),  # ramp up: s = a u^2 / 2, a = 100 mm/s^2
        (1.2, 1, Polynomial([12.5, 50.0])),  # cruise at 50 mm/s from s = 12.5 mm
        (2.2, 2, Polynomial([87.5, 50.0, -50.0])),  # ramp down from s = 87.5 mm
    ],
)
def test_one_sided_derivatives_are_those_of_the_composed_polynomial(tau, law_piece, s_local):
    """p(t) = g(s(t)) with g and s polynomials: its time derivatives by composing and differentiating."""
    law = SpeedProfile(100.0, 50.0, "trapezoid", accel=100.0)  # breaks 0, 0.5, 2.0, 2.5 s
    leg = traj_paths._Leg(_PowerCurve(), law, 0.0)
    u = tau - law.law.breaks[law_piece]
    expected = np.array([[Polynomial(c)(s_local).deriv(k)(u) for c in _PowerCurve.coefficients] for k in range(1, 5)])
    got = traj_paths._one_sided(leg, tau, law_piece, 0)
    assert got.shape == (4, 5)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max())


_N = 100


_Q = np.tile([0.3, 0.8, -0.7, 0.2, 0.1], (_N, 1))  # away from every singularity


_T = np.linspace(0.0, 1.0, _N)


def _followed(velocity, acceleration, rates, accels, arm=None):
    task_space._motion_followed_or_refuse(arm or Lynxmotion(), _Q, _T, velocity, acceleration, rates, accels, "path")


@pytest.mark.parametrize("miss, refused", [(5e-6, False), (2e-5, True), (1e-6, False)])
def test_a_velocity_miss_is_measured_against_the_fastest_sample(miss, refused):
    # the bound is RATE_RTOL = 1e-6 of the largest speed (10 mm/s at every sample but the last, which is at
    # rest): 1e-5 mm/s, not 1e-6 / 10 nor 1e-6 of the norm of all samples together (1e-4); the last case
    # misses by the bound exactly (at rest there: 1e-6 mm/s against speed 1) and passes
    rates = np.tile([10.0, 0.0, 0.0], (_N, 1))
    rates[-1] = 0.0
    velocity = rates.copy()
    if miss == 1e-6:
        rates[:-1] = [1.0, 0.0, 0.0]
        velocity[:-1] = rates[:-1]
    velocity[-1] = [miss, 0.0, 0.0]
    zeros = np.zeros((_N, 3))
    if refused:
        with pytest.raises(
            Unreachable,
            match=r"at t = 1 s the end effector cannot move at the path's rate: the arm "
            r"is near a singularity, and J qd misses",
        ):
            _followed(velocity, zeros, rates, zeros)
    else:
        _followed(velocity, zeros, rates, zeros)


@pytest.mark.parametrize("miss, refused", [(8.4e-4, False), (8.55e-4, True)])
def test_an_acceleration_miss_is_measured_against_its_scale(miss, refused):
    # scale = largest |acceleration| (1 mm/s^2 at every sample) + largest speed^2 / (d1 + L1 + L2 + L3)
    # = 850^2 / 850 mm/s^2, so the bound is 1e-6 * 851 = 8.51e-4 mm/s^2
    arm = Lynxmotion()  # d1 + L1 + L2 + L3 = 100 + 300 + 300 + 150 = 850 mm
    rates = np.tile([850.0, 0.0, 0.0], (_N, 1))
    accels = np.tile([0.0, 1.0, 0.0], (_N, 1))
    acceleration = accels.copy()
    acceleration[-1, 2] += miss
    if refused:
        with pytest.raises(
            Unreachable,
            match=r"at t = 1 s the arm is near a singularity, where the joint rates are "
            r"not fixed by the end effector's motion: J qdd \+ Jdot qd misses the path's acceleration "
            r"by 0.000855 mm/s\^2",
        ):
            _followed(rates, acceleration, rates, accels, arm)
    else:
        _followed(rates, acceleration, rates, accels, arm)


def _steps(step, qd=0.0, qdd=0.0, q1=0.0, n=3, dt=0.1):
    t = np.arange(n) * dt
    q = np.zeros((n, 5))
    q[:, 0] = q1
    q[-1, 0] += step
    rates = np.full((n, 5), qd)
    accels = np.full((n, 5), qdd) if np.ndim(qdd) == 0 else np.repeat(np.asarray(qdd, float)[:, None], 5, axis=1)
    task_space._steps_explained_or_refuse(q, rates, accels, t, "path")


@pytest.mark.parametrize(
    "kwargs, refused",
    [
        # allowed = dt (|qd_k| + |qd_k+1|) + dt^2 (|qdd_k| + |qdd_k+1|) + 1e-9 (1 + |q_k+1|)
        (dict(step=0.019, qdd=1.0), False),  # 0.1^2 * 2 = 0.02 rad, not 0.1^3 * 2
        (dict(step=0.03, qdd=1.0), True),  # nor 0.1 * 2 * 2 = 0.4 rad
        (dict(step=0.015, qdd=[0.0, 1.0, 1.0]), False),  # the step from sample 1 to 2 uses qdd_1 + qdd_2
        (dict(step=1.9e-9, q1=1.0), False),  # the floor: 1e-9 (1 + 1) rad
        (dict(step=2.5e-9, q1=1.0), True),
        (dict(step=0.5, n=2), True),  # two samples are checked too
    ],
)
def test_a_step_is_explained_by_the_rates_either_side(kwargs, refused):
    if refused:
        with pytest.raises(Unreachable, match=r"path: theta1 must turn by"):
            _steps(**kwargs)
    else:
        _steps(**kwargs)


ARM = Lynxmotion(L3=0.0)


def test_q0_is_one_joint_vector_with_angles_up_to_the_largest_size():
    with pytest.raises(ValueError, match=r"^q0 must have 1 dimension\(s\), got shape \(1, 5\)"):
        straight_line(ARM, TABLE2[:2], 50.0, q0=[keyframe_joints(ARM, TABLE2[:1])[0]])
    edge = [trajectory.MAX_JOINT_ANGLE, 0, 0, 0, -trajectory.MAX_JOINT_ANGLE]
    assert traj_options._joint_vector(edge, "q0").tolist() == edge


def test_a_step_the_rates_cannot_explain_is_refused():
    from kin.trajectory.task_space import _steps_explained_or_refuse

    t = np.array([0.0, 0.1, 0.2])
    q = np.zeros((3, 5))
    q[2, 0] = 1.0  # a turn of 57 deg in 0.1 s at zero rate
    with pytest.raises(ValueError, match=r"theta1 must turn by 57.3 deg between t = 0.1 s and 0.2 s"):
        _steps_explained_or_refuse(q, np.zeros((3, 5)), np.zeros((3, 5)), t, "path")
    q[2, 0] = 0.09  # 0.9 rad/s on average: the rates explain it
    _steps_explained_or_refuse(q, np.full((3, 5), 0.9), np.zeros((3, 5)), t, "path")


def test_a_path_motion_ends_each_leg_at_its_keyframe_exactly():
    # at 29.85... mm/s the speed law's s(duration) rounds to 1 ulp below the leg's length (62.785... mm): the
    # pose at the end of the leg is still the keyframe, bit for bit
    A, B = [300.0, 0.0, 200.0, 0.0, 0.0], [300.0, 62.7850884381992, 200.0, 0.0, 0.0]
    line = straight_line(ARM, [A, B], 29.85315275368506)
    leg = line.motion.legs[0]
    assert leg.law.s(np.array([leg.law.duration]))[0] < leg.law.length
    assert line.motion.poses(line.t[-1:])[0].tolist() == B
