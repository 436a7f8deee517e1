"""Cases the other arm tests leave open, found by mutation testing (``make mutants MODULE=kin.lynx``).

Each test names what it pins down; the expected values come from outside the code under test (the
closed forms of ``test_lynx_fk`` and ``test_lynx_velocity``, central differences, exact floating-point
cases).
"""

import math
import warnings

import numpy as np
import pytest

import kin
import kin.lynx as lynx
from kin import DampedWarning
from kin.lynx import Lynxmotion

from .conftest import ARMS
from .test_lynx_fk import closed_form, link_product
from .test_lynx_velocity import central_jacobian, det_by_hand


def test_the_symbolic_derivation_from_scratch(rng):
    # the chain, its Jacobians and det J are derived once per process (functools.cache) and then reused;
    # derived again here, with the caches emptied, they must give the same numbers
    cached = [f for f in vars(lynx).values() if callable(getattr(f, "cache_clear", None))]
    assert len(cached) >= 10
    for f in cached:
        f.cache_clear()
    arm = Lynxmotion(**ARMS["L1!=L2"])
    q, qd = rng.uniform(-np.pi, np.pi, (40, 5)), rng.normal(size=(40, 5))
    np.testing.assert_allclose(arm.fk(q)[:, :3], closed_form(q, *arm.dimensions), rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.fk(q[0])[:3], closed_form(q[0], *arm.dimensions), rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.transforms(q[0]), link_product(arm, q[0]), rtol=0, atol=1e-9)
    J = arm.jacobian(q)
    np.testing.assert_allclose(J, central_jacobian(arm, q), rtol=0, atol=1e-5)
    np.testing.assert_allclose(arm.jacobian(q[0]), J[0], rtol=0, atol=1e-12)
    h = 1e-6
    fd = (arm.jacobian(q + h * qd) - arm.jacobian(q - h * qd)) / (2 * h)
    np.testing.assert_allclose(arm.jacobian_dot(q, qd), fd, rtol=0, atol=1e-6 * np.abs(fd).max())
    np.testing.assert_allclose(arm.geometric_jacobian(q)[:, :3], J[:, :3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.geometric_jacobian(q[0])[:3], J[0, :3], rtol=0, atol=1e-9)
    np.testing.assert_allclose(arm.manipulability(q), np.abs(det_by_hand(arm, q)), rtol=1e-9, atol=1e-6)
    pose = arm.fk(q[1])
    assert np.abs(arm.fk(arm.ik(pose)) - pose).max() <= 1e-9


def test_geometric_jacobian_of_one_configuration_given_in_another_dtype(rng):
    # a float32 or integer vector skips the fast path of one configuration: the batch path must still
    # return one (6, 5) matrix
    arm = Lynxmotion()
    q = rng.uniform(-1, 1, 5).astype(np.float32)
    J = arm.geometric_jacobian(q)
    assert J.shape == (6, 5)
    np.testing.assert_allclose(J, arm.geometric_jacobian(q.astype(float)), rtol=0, atol=1e-12)
    assert arm.geometric_jacobian(np.zeros(5, dtype=int)).shape == (6, 5)


def _on_axis_by(arm, t2, t3, r):
    """theta4 that puts the end of the chain at radial distance r (mm), the elbow bent by t3."""
    return math.asin((r - arm.L1 * math.cos(t2) - arm.L2 * math.cos(t2 + t3)) / arm.L3) - t2 - t3


def test_singularity_tolerances_are_inclusive_and_scaled_by_the_reach():
    arm = Lynxmotion()  # reach L1 + L2 + L3 = 750 mm
    # exactly singular in floating point, tol = 0: |sin theta3| <= 0 and |r| <= 0 hold, < would not
    assert arm.singularity([0.3, 0.8, 0.0, 0.2, 0.1], tol=0.0) == "elbow stretched"
    assert Lynxmotion(L1=300.0, L2=300.0).singularity([0.0, 0.0, math.pi, -math.pi, 0.0], tol=0.0) == (
        "on the base axis"
    )  # r = L1 - L2 + L3 sin(0) = 0 exactly
    # r = 0.5 um from the axis: within tol (750 mm) = 0.75 um at tol = 1e-6; not within tol (450 mm)
    # = 0.45 um, nor tol / (750 mm)
    q = [0.0, 1.2, 0.9, _on_axis_by(arm, 1.2, 0.9, 5e-4), 0.0]
    assert det_by_hand(arm, np.array(q)) == pytest.approx(-300 * 300 * math.sin(0.9) * 5e-4, rel=1e-6)
    assert arm.singularity(q, tol=1e-6) == "on the base axis"
    assert arm.singularity(q, tol=6e-7) is None


def test_transforms_of_one_configuration_given_in_another_dtype(rng):
    arm = Lynxmotion()
    q = rng.uniform(-1, 1, 5).astype(np.float32)
    T = arm.transforms(q)
    assert T.shape == (5, 4, 4)
    np.testing.assert_allclose(T, link_product(arm, q.astype(float)), rtol=0, atol=1e-9)


def test_jacobian_dot_overflow_is_refused_without_a_floating_point_warning():
    arm = Lynxmotion()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="qd up to 1e.306 rad/s makes Jdot overflow"):
            arm.jacobian_dot([0.3, 0.8, -0.7, 0.2, 0.1], [1e306, -1e306, 1e306, 1e306, 0])


def test_ik_refuses_a_pose_stack_of_three_dimensions():
    with pytest.raises(ValueError, match=r"pose must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"):
        Lynxmotion().ik(np.zeros((2, 2, 5)))


def _far(arm, q, scale):
    """The end frame of q with its position scaled (same vertical plane, tool axis still in it)."""
    T = arm.transforms(q)[-1].copy()
    T[:3, 3] *= scale
    return T


def test_strict_ik_frame_of_a_stack_names_the_frame_and_its_wrist_distance():
    arm = Lynxmotion()
    good, far = arm.transforms([0.4, 0.9, -0.8, 0.3, 0.2])[-1], _far(arm, [0.4, 0.9, -0.8, 0.3, 0.2], 3.0)
    wrist = far[:3, 3] - arm.L3 * far[:3, 2] - [0.0, 0.0, arm.d1]  # the wrist centre, by hand
    beyond = float(np.linalg.norm(wrist)) - (arm.L1 + arm.L2)
    with pytest.raises(kin.Unreachable, match=rf"frame T\[1\]: its wrist centre is {beyond:.6g} mm beyond"):
        arm.ik_frame(np.stack([good, far]), strict=True)
    with pytest.raises(kin.Unreachable, match=rf"frame T: its wrist centre is {beyond:.6g} mm beyond"):
        arm.ik_frame(far, strict=True)


def test_a_tool_axis_normal_to_the_plane_up_to_rounding_is_90_degrees_out():
    # z of the frame is the plane's normal (0, 1, 0) lengthened by 3e-10 (within RIGID_TOL): the sine
    # of its angle to the plane is 1 + 3e-10, which must read as 90 deg, not arcsin's NaN
    T = np.array([[1.0, 0.0, 0.0, 200.0], [0.0, 0.0, 1.0 + 3e-10, 0.0], [0.0, -1.0, 0.0, 100.0], [0, 0, 0, 1]])
    arm = Lynxmotion()
    message = r"leaves the arm's vertical plane by 90 deg"
    with pytest.raises(kin.Unreachable, match=rf"frame T: its tool axis \(z of frame \{{5\}}\) {message}"):
        arm.ik_frame(T, strict=True)
    with pytest.raises(kin.Unreachable, match=rf"frame T\[0\]: its tool axis \(z of frame \{{5\}}\) {message}"):
        arm.ik_frame(T[None], strict=True)
    with pytest.raises(ValueError, match=message):
        arm.pose_of_frame(T)


def test_the_stack_check_names_the_frame_that_is_not_rigid():
    T = np.stack([np.eye(4), np.eye(4)])
    T[1, 3, 2] = 1e-3
    with pytest.raises(ValueError, match=r"T\[1\] is not a rigid transform: its last row is \[0, 0, 0\.001, 1\]"):
        Lynxmotion().ik_frame(T)


@pytest.mark.parametrize("lam, damped", [(1e-3, 1), (10.0, 5)])
def test_damped_joint_rates_follow_the_stated_formula(lam, damped):
    # near the stretched elbow one normalised singular value is below a damping of 1e-3 (all five below 10):
    # the damped least-squares formula of the docstring, written out here with the position rows divided by
    # the reach
    arm = Lynxmotion(**ARMS["L1!=L2"])
    q = np.array([0.2, 0.3, 1e-7, -0.3, 0.4])
    xd = np.array([10.0, -4.0, 7.0, 0.3, -0.2])
    S = np.diag([1 / 730.0] * 3 + [1.0, 1.0])  # reach L1 + L2 + L3 = 250 + 400 + 80 mm
    U, s, Vt = np.linalg.svd(S @ arm.jacobian(q))
    assert np.sum(s < lam) == damped
    expected = Vt.T @ (s / np.maximum(s, lam) ** 2 * (U.T @ (S @ xd)))
    with pytest.warns(DampedWarning, match=f"below the damping {lam:g}"):
        np.testing.assert_allclose(arm.joint_rates(q, xd, damping=lam), expected, rtol=1e-9, atol=0)


@pytest.mark.parametrize(
    "q, xd, match",
    [
        (np.zeros(4), np.zeros(4), r"q must have 5 entries along its last axis, got shape \(4,\)"),
        (np.zeros((2, 2, 5)), np.zeros(5), r"q must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"),
        (np.zeros(5), np.zeros(4), r"xd must have 5 entries along its last axis, got shape \(4,\)"),
        (np.zeros(5), np.zeros((2, 2, 5)), r"xd must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"),
    ],
)
def test_joint_rates_check_each_argument(q, xd, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion().joint_rates(q, xd)


@pytest.mark.parametrize("method", ["jacobian", "geometric_jacobian", "manipulability", "singularity"])
def test_a_stack_of_three_dimensions_is_refused(method):
    with pytest.raises(ValueError, match=r"q must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"):
        getattr(Lynxmotion(), method)(np.zeros((2, 2, 5)))


def test_joint_rates_overflow_is_refused_without_a_floating_point_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match="makes the joint rates overflow with damping"):
            Lynxmotion().joint_rates([0.0, 0.3, 1e-6, -0.3, 0.0], [1e305, 0, 0, 0, 0])


@pytest.mark.parametrize("method", ["fk", "transforms", "jacobian", "geometric_jacobian"])
def test_a_bool_in_one_configuration_is_refused_by_the_fast_path_too(method):
    with pytest.raises(ValueError, match="q must be numeric, not boolean"):
        getattr(Lynxmotion(), method)([True, 0.0, 0.0, 0.0, 0.0])


def test_ik_of_one_pose_in_another_dtype_names_the_reach():
    # a float32 pose skips the fast path; out of reach it must say by how much, as the fast path does
    pose = np.array([900.0, 0.0, 100.0, 0.0, 0.0], dtype=np.float32)
    with pytest.raises(kin.Unreachable, match=r"pose \[900, 0, 100, 0, 0\]: wrist centre is 312.414 mm beyond"):
        Lynxmotion().ik(pose)


def test_ik_near_of_three_dimensions_is_refused():
    with pytest.raises(ValueError, match=r"near must have 1 or 2 dimension\(s\), got shape \(2, 2, 5\)"):
        Lynxmotion().ik([400.0, 0.0, 100.0, 0.0, 0.0], near=np.zeros((2, 2, 5)))


@pytest.mark.parametrize("name", ["L1", "L2"])
def test_a_link_too_short_for_the_arm_is_named_with_the_arm_size(name):
    # d1 + L1 + L2 + L3 = 100 + 300 + 1e-9 + 150 mm; the message names the link and that sum
    with pytest.raises(
        ValueError,
        match=rf"^{name} = 1e-09 mm is too short beside the arm's size d1 \+ L1 \+ L2 "
        r"\+ L3 = 550 mm: L1 and L2 must each be at least 1e-09 of it",
    ):
        Lynxmotion(**{name: 1e-9})


def test_a_path_that_starts_on_the_base_axis_takes_theta1_from_its_first_sample_off_it():
    # without q0 the samples on the axis (theta1 free) take the theta1 of the first sample after them
    # (atan2(10, 0) = pi/2), not of a later one; the path then turns towards +x
    arm = Lynxmotion()
    xy = [(0, 0)] * 3 + [(0, 10), (10, 10), (30, 10)]
    P = np.array([[x, y, 400.0, 0.0, 0.0] for x, y in xy], dtype=float)
    q = arm.ik_path(P)
    expected = [math.pi / 2] * 4 + [math.atan2(10, 10), math.atan2(10, 30)]
    np.testing.assert_allclose(q[:, 0], expected, rtol=0, atol=1e-12)


def test_boundary_arc_points_name_the_unit_of_max_step():
    arc = Lynxmotion().workspace_section().arcs[0]
    with pytest.raises(ValueError, match=r"max_step must be positive, got -1 rad"):
        arc.points(max_step=-1.0)
