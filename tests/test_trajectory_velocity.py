"""Velocities of trajectories from the arm's Jacobian (issue 12): resolved-rate straight lines, pd = J(q) qd."""

import math
import re

import numpy as np
import pytest

from kin.errors import Unreachable
from kin.lynx import Lynxmotion
from kin.obstacles import Sphere, avoid_sphere
from kin.report import TABLE2
from kin.trajectory import (
    Timing,
    follow_path,
    free_motion,
    keyframe_joints,
    straight_line,
)

ARM = Lynxmotion(L3=0.0)


def distance_to_segments(p, keyframes, t, keyframe_times):
    """Distance of each sample to the segment it should be on (mm)."""
    seg = np.clip(np.searchsorted(keyframe_times, t, side="right") - 1, 0, len(keyframes) - 2)
    a, b = keyframes[seg, :3], keyframes[seg + 1, :3]
    u = np.clip(np.sum((p - a) * (b - a), axis=1) / np.sum((b - a) ** 2, axis=1), 0, 1)
    return np.linalg.norm(p - (a + u[:, None] * (b - a)), axis=1)


@pytest.mark.parametrize("profile", ["constant", "trapezoid"])
def test_resolved_rate_line_follows_the_line_and_arrives_on_time(profile):
    traj = straight_line(ARM, TABLE2, Timing(50.0, profile, dt=0.05))
    assert distance_to_segments(traj.p, TABLE2, traj.t, traj.keyframe_times).max() <= 1e-9
    lengths = np.linalg.norm(np.diff(TABLE2[:, :3], axis=0), axis=1)
    if profile == "constant":
        np.testing.assert_allclose(np.diff(traj.keyframe_times), lengths / 50.0, rtol=1e-14)
    for k, time in enumerate(traj.keyframe_times):
        i = traj.at(time)
        assert traj.t[i] == pytest.approx(time, abs=1e-12)
        np.testing.assert_allclose(traj.p[i], TABLE2[k, :3], rtol=0, atol=1e-9)


def exact_rates(traj):
    """The pose rate and acceleration of the straight line, from the keyframes and the speed law alone."""
    motion = traj.motion
    return motion.pose_rates(traj.t), motion.pose_accelerations(traj.t)


@pytest.mark.parametrize("profile", ["constant", "trapezoid"])
def test_joint_rates_are_exact_from_the_jacobian(profile):
    # fails if straight_line goes back to finite differences of q: those are off by O(dt^2) ~ 1e-4 relative here
    traj = straight_line(ARM, TABLE2, Timing(50.0, profile, dt=0.05))
    xd, xdd = exact_rates(traj)
    J = ARM.jacobian(traj.q)
    scale = np.abs(xd).max()
    assert np.abs(np.einsum("nij,nj->ni", J, traj.qd) - xd).max() <= 1e-12 * scale
    Jd_qd = np.einsum("nij,nj->ni", ARM.jacobian_dot(traj.q, traj.qd), traj.qd)
    lhs = np.einsum("nij,nj->ni", J, traj.qdd) + Jd_qd
    assert np.abs(lhs - xdd).max() <= 1e-10 * max(np.abs(xdd).max(), np.abs(Jd_qd).max())
    # the line's own velocity: speed times the unit direction of each segment (mm/s)
    seg = np.clip(np.searchsorted(traj.keyframe_times, traj.t, side="right") - 1, 0, 3)
    d = np.diff(TABLE2[:, :3], axis=0)
    if profile == "constant":
        np.testing.assert_allclose(traj.pd, 50.0 * (d / np.linalg.norm(d, axis=1)[:, None])[seg], rtol=0, atol=1e-10)


def test_qd_agrees_with_finite_differences_of_q_to_order_dt_squared():
    errors = []
    for dt in (0.04, 0.02, 0.01):
        traj = straight_line(ARM, TABLE2[:2], Timing(50.0, "constant", dt=dt))  # one smooth segment
        fd = (traj.q[2:] - traj.q[:-2]) / (traj.t[2:] - traj.t[:-2])[:, None]
        errors.append(np.abs(fd - traj.qd[1:-1]).max())
    assert errors[0] < 1e-4
    assert 3.5 < errors[0] / errors[1] < 4.5 and 3.5 < errors[1] / errors[2] < 4.5  # halving dt quarters it


@pytest.mark.parametrize("which", ["free cubic", "free quintic", "straight", "trapezoid", "sphere"])
def test_pd_is_J_qd_for_every_generator(which):
    q_keys = keyframe_joints(ARM, TABLE2)
    if which.startswith("free"):
        traj = free_motion(ARM, q_keys, kind=which.split()[1])
    elif which == "sphere":
        traj = avoid_sphere(ARM, [500, 250, 100, 0, 0], [350, 300, 250, 0, 0], Sphere([425, 275, 175], 20), 50.0, 50.0)
    else:
        traj = straight_line(ARM, TABLE2, Timing(50.0, "constant" if which == "straight" else "trapezoid"))
    expected = np.einsum("nij,nj->ni", ARM.jacobian(traj.q)[:, :3], traj.qd)
    np.testing.assert_allclose(traj.pd, expected, rtol=0, atol=1e-9)
    if which.startswith("free"):  # at rest at every keyframe: the velocity is zero there
        at_keys = [traj.at(t) for t in traj.keyframe_times]
        np.testing.assert_allclose(traj.pd[at_keys], 0.0, atol=1e-12)
    # and it is the velocity of the positions: central differences of p
    fd = (traj.p[2:] - traj.p[:-2]) / (traj.t[2:] - traj.t[:-2])[:, None]
    smooth = np.ones(len(fd), dtype=bool)
    for tk in traj.keyframe_times:  # not across a break where the velocity turns
        smooth &= ~((traj.t[:-2] < tk) & (traj.t[2:] > tk))
    assert np.abs(fd - traj.pd[1:-1])[smooth].max() <= 0.05 * np.abs(traj.pd).max()


def test_a_line_into_the_stretched_elbow_at_speed_is_refused():
    # at full reach the radial velocity is out of J's range: the joint rates would be unbounded
    arm = Lynxmotion(L3=0.0)
    keys = np.array([[300.0, 0.0, arm.d1, 0.0, 0.0], [600.0, 0.0, arm.d1, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"at t = 6 s .* elbow stretched, and J qd misses .* by 50 mm/s"):
        straight_line(arm, keys, 50.0, dt=0.01, limits=False)
    # arriving at rest, the joints still move (theta3 ~ T - t): J cannot tell qd there, so that is refused too
    with pytest.raises(
        ValueError,
        match=r"elbow stretched, where the joint rates are not fixed .* misses the path's "
        r"acceleration by 100 mm/s\^2",
    ):
        straight_line(arm, keys, 50.0, dt=0.01, limits=False, profile="trapezoid", accel=100.0)


def test_a_corner_on_the_base_axis_is_refused():
    # theta1 would have to turn by 90 deg at once where the end of the chain stops on the axis
    with pytest.raises(ValueError, match=r"at t = 6.5 s the arm is on the base axis, where the joint rates"):
        straight_line(
            Lynxmotion(), [[300, 0, 300, 0, 0], [0, 0, 300, 0, 0], [0, 300, 300, 0, 0]], 50.0, profile="trapezoid"
        )


@pytest.mark.parametrize("offset", [1e-6, 0.5])
def test_a_line_just_off_the_base_axis_is_refused(offset):
    # the samples would change shoulder, hiding a swing of theta1 by about pi between two of them
    with pytest.raises(ValueError, match=rf"passes {offset:.3g} mm from the base axis, not through it"):
        straight_line(Lynxmotion(), [[-311, offset, 300, 0, 0], [300, offset, 300, 0, 0]], 50.0)
    far = straight_line(Lynxmotion(), [[-311, 20, 300, 0, 0], [300, 20, 300, 0, 0]], 50.0)
    np.testing.assert_allclose(far.pd[1:-1], np.tile([50.0, 0.0, 0.0], (len(far.t) - 2, 1)), atol=1e-9)


def _axis_message(t0, t1, swing_rad, start, end, miss=0.5):
    return (
        f"straight line (constant, 50 mm/s): between t = {t0:.6g} s and {t1:.6g} s the end of the chain passes "
        f"{miss:.3g} mm from the base axis, not through it, and theta1 swings by {math.degrees(swing_rad):.4g} deg "
        f"there, faster than the samples show (they change from the {start} to the {end} shoulder): sample "
        f"finer, or pass through the axis or further from it"
    )


@pytest.mark.parametrize("shoulder, start, end", [("front", "front", "back"), ("back", "back", "front")])
def test_a_line_half_a_millimetre_off_the_axis_names_the_samples_and_the_swing(shoulder, start, end):
    """611 mm at 50 mm/s in 245 steps of 12.22/245 s: the axis (x = 0) lies between samples 124 and 125."""
    arm = Lynxmotion()
    keys = [[-311, 0.5, 300, 0, 0], [300, 0.5, 300, 0, 0]]
    q0 = keyframe_joints(arm, keys[:1], shoulder=shoulder, limits=False)[0]
    t0, t1 = 12.22 * 124 / 245, 12.22 * 125 / 245
    x0, x1 = -311 + 50 * t0, -311 + 50 * t1
    swing = math.atan2(0.5, x0) - math.atan2(0.5, x1)
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(t0, t1, swing, start, end))}$"):
        straight_line(arm, keys, 50.0, q0=q0, limits=False)


def test_a_line_off_the_axis_between_its_only_two_samples_is_refused():
    swing = math.atan2(0.5, -2) - math.atan2(0.5, 1)
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(0, 0.06, swing, 'front', 'back'))}$"):
        straight_line(Lynxmotion(), [[-2, 0.5, 300, 0, 0], [1, 0.5, 300, 0, 0]], 50.0, dt=1.0)


class _Arc:
    """A test geometry: the arc of radius R round the base axis at height z from angle phi0 to phi1."""

    polynomial = False
    joints = np.empty(0)

    def __init__(self, radius, z, phi0, phi1):
        self.radius, self.z, self.phi0 = radius, z, phi0
        self.length = radius * (phi1 - phi0)

    def pose(self, s):
        phi = self.phi0 + np.asarray(s) / self.radius
        zero = np.zeros_like(phi)
        return np.stack([self.radius * np.cos(phi), self.radius * np.sin(phi), zero + self.z, zero, zero], axis=-1)

    def derivatives(self, s, piece):
        phi = self.phi0 + np.asarray(s) / self.radius
        out = np.zeros((len(phi), 4, 5))
        for k in range(1, 5):  # d^k/ds^k of R (cos, sin)(phi0 + s/R) = R^(1-k) (cos, sin)(phi + k pi/2)
            out[:, k - 1, 0] = self.radius ** (1 - k) * np.cos(phi + k * np.pi / 2)
            out[:, k - 1, 1] = self.radius ** (1 - k) * np.sin(phi + k * np.pi / 2)
        return out


def test_pose_accelerations_on_arcs_are_tangential_plus_centripetal():
    """Trapezoid at 50 mm/s, accel 100 mm/s^2 on two arcs of R = 400 mm: a = sdd t + sd^2 / R n."""
    radius, a = 400.0, 100.0
    arcs = [_Arc(radius, 100.0, 0.2, 0.5), _Arc(radius, 100.0, 0.5, 0.8)]  # each 120 mm: 2.9 s with ramps
    traj = follow_path(Lynxmotion(), arcs, Timing(50.0, "trapezoid", accel=a, t0=1.0))
    start2 = 1.0 + 120.0 / 50.0 + 50.0 / a  # the second leg starts after the first one's 2.9 s
    t = np.array([1.2, 2.0, start2 + 0.3])  # ramp, cruise (first leg), ramp (second leg)
    sd = np.array([a * 0.2, 50.0, a * 0.3])
    sdd = np.array([a, 0.0, a])
    s = np.array([0.5 * a * 0.2**2, 12.5 + 50.0 * 0.5, 0.5 * a * 0.3**2])
    phi = np.array([0.2, 0.2, 0.5]) + s / radius
    tangent = np.stack([-np.sin(phi), np.cos(phi)], axis=1)
    inward = -np.stack([np.cos(phi), np.sin(phi)], axis=1)
    expected = sdd[:, None] * tangent + (sd**2 / radius)[:, None] * inward
    got = traj.motion.pose_accelerations(t)
    np.testing.assert_allclose(got[:, :2], expected, rtol=1e-12, atol=1e-12)
    assert np.all(got[:, 2:] == 0)
    rates = traj.motion.pose_rates(t)
    np.testing.assert_allclose(rates[:, :2], sd[:, None] * tangent, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize(
    "a, b, k",
    [
        ([-311, -0.5, 300], [300, -0.5, 300], 124),  # on the other side of the x axis
        ([-0.5, 300, 300], [-0.5, -311, 300], 120),  # across the negative x axis: atan2 wraps by 2 pi
    ],
)
def test_lines_off_the_axis_elsewhere_name_the_swing(a, b, k):
    """611 mm at 50 mm/s in 245 steps; theta1 turns by the angle between the two samples' directions (mod 2 pi)."""
    t0, t1 = 12.22 * k / 245, 12.22 * (k + 1) / 245
    p0, p1 = (np.array(a) + (np.array(b) - a) * t / 12.22 for t in (t0, t1))
    swing = abs(math.remainder(math.atan2(p1[1], p1[0]) - math.atan2(p0[1], p0[0]), 2 * math.pi))
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(t0, t1, swing, 'front', 'back'))}$"):
        straight_line(Lynxmotion(), [[*a, 0, 0], [*b, 0, 0]], 50.0)


def test_a_corner_before_the_line_off_the_axis_does_not_change_the_chord():
    """The chord between the two samples either side of the axis is measured, not one from the start."""
    t0, t1 = (99.5 / 50 + 12.22 * k / 245 for k in (124, 125))
    x0, x1 = (-311 + 50 * (t - 99.5 / 50) for t in (t0, t1))
    swing = math.atan2(0.5, x0) - math.atan2(0.5, x1)
    keys = [[-311, 100, 300, 0, 0], [-311, 0.5, 300, 0, 0], [300, 0.5, 300, 0, 0]]
    with pytest.raises(Unreachable, match=f"^{re.escape(_axis_message(t0, t1, swing, 'front', 'back'))}$"):
        straight_line(Lynxmotion(), keys, 50.0)


def test_a_sample_on_the_x_axis_still_counts_as_off_the_base_axis():
    """Two samples, (-2, 0) and (1, 0.75): the chord passes 1.5 / |(3, 0.75)| mm from the axis."""
    miss = 1.5 / math.hypot(3, 0.75)
    swing = math.atan2(0, -2) - math.atan2(0.75, 1)
    message = _axis_message(0, math.hypot(3, 0.75) / 50, swing, "front", "back", miss)
    with pytest.raises(Unreachable, match=f"^{re.escape(message)}$"):
        straight_line(Lynxmotion(), [[-2, 0, 300, 0, 0], [1, 0.75, 300, 0, 0]], 50.0, dt=1.0)


def test_the_stretched_elbow_refusal_names_the_wanted_velocity():
    arm = Lynxmotion(L3=0.0)
    keys = np.array([[300.0, 0.0, arm.d1, 0.0, 0.0], [600.0, 0.0, arm.d1, 0.0, 0.0]])
    with pytest.raises(ValueError, match=r"J qd misses the wanted velocity \[50, 0, 0\] mm/s by 50 mm/s"):
        straight_line(arm, keys, 50.0, dt=0.01, limits=False)
