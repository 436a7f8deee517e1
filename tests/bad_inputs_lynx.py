"""Bad-input entries for the arm (kin.lynx) and the DH transforms (kin.mdh): every entry point, every argument.

Entry points without arguments (``Lynxmotion.dimensions``, ``workspace_volume()``,
``WorkspaceSection.polyline()``) have nothing to fuzz; the result types (``MDHRow``,
``WorkspaceSamples``, ``BoundaryArc``, ``AxisSegment``, ``WorkspaceSection``) are made by kin, not
by users, and are covered through the calls that return them.
"""

import numpy as np
import sympy as sp

from kin.lynx import BoundaryArc, Lynxmotion, WorkspaceSection
from kin.mdh import chain, cumulative, dh_transform, mdh_transform

from .badinput import Entry, finite_everywhere

ARM = Lynxmotion()
Q = [0.3, 0.8, -0.7, 0.2, 0.1]
QD = [0.2, -0.1, 0.3, 0.05, 0.4]
POSE = [350.0, 200.0, 300.0, 0.4, 0.3]
FRAME = ARM.transforms(Q)[-1]
LINKS = mdh_transform(0.3, [0.0, 300.0, 200.0], 0.2, 10.0)
FLAG = {"True"}  # a flag legitimately takes True


def an_arm(result):
    return isinstance(result, Lynxmotion) and all(np.isfinite(result.dimensions)) and result.L1 > 0 < result.L2


def a_section(result):
    return isinstance(result, WorkspaceSection) and finite_everywhere(result.loops) and result.volume > 0


ENTRIES = [
    Entry(
        "Lynxmotion",
        lambda d1, L1, L2, L3, limits: Lynxmotion(d1, L1, L2, L3, limits),
        {"d1": 100.0, "L1": 300.0, "L2": 300.0, "L3": 150.0, "limits": ARM.limits},
        check=an_arm,
    ),
    Entry(
        "Lynxmotion.dh_table", lambda symbolic: ARM.dh_table(symbolic), {"symbolic": False}, allowed={"symbolic": FLAG}
    ),
    Entry("Lynxmotion.fk", lambda q: ARM.fk(q), {"q": Q}),
    Entry("Lynxmotion.fk (batch)", lambda q: ARM.fk(q), {"q": [Q, Q]}),
    Entry("Lynxmotion.transforms", lambda q: ARM.transforms(q), {"q": Q}),
    Entry("Lynxmotion.tool_frame", lambda q: ARM.tool_frame(q), {"q": Q}),
    Entry("Lynxmotion.tool_frame (batch)", lambda q: ARM.tool_frame(q), {"q": [Q, Q]}),
    Entry(
        "Lynxmotion.symbolic_fk",
        lambda symbolic_dimensions: ARM.symbolic_fk(symbolic_dimensions),
        {"symbolic_dimensions": False},
        allowed={"symbolic_dimensions": FLAG},
    ),
    Entry(
        "Lynxmotion.symbolic_position",
        lambda symbolic_dimensions: ARM.symbolic_position(symbolic_dimensions),
        {"symbolic_dimensions": False},
        allowed={"symbolic_dimensions": FLAG},
    ),
    Entry(
        "Lynxmotion.symbolic_transforms",
        lambda symbolic_dimensions: ARM.symbolic_transforms(symbolic_dimensions),
        {"symbolic_dimensions": False},
        allowed={"symbolic_dimensions": FLAG},
    ),
    Entry(
        "Lynxmotion.sample_workspace",
        lambda n, rng, return_q: ARM.sample_workspace(n, rng, return_q),
        {"n": 10, "rng": 0, "return_q": False},
        allowed={"rng": {"None"}, "return_q": FLAG},
    ),
    Entry(
        "Lynxmotion.workspace_section",
        lambda max_step: ARM.workspace_section(max_step),
        {"max_step": 0.05},
        check=a_section,
    ),
    Entry("Lynxmotion.within_limits", lambda q: ARM.within_limits(q), {"q": Q}),
    Entry("Lynxmotion.ik_all", lambda pose: ARM.ik_all(pose), {"pose": POSE}),
    Entry(
        "Lynxmotion.ik",
        lambda pose, elbow, shoulder, near, limits: ARM.ik(pose, elbow, shoulder, near=near, limits=limits),
        {"pose": POSE, "elbow": "up", "shoulder": "front", "near": None, "limits": False},
        allowed={"near": {"None"}, "limits": FLAG},
    ),
    Entry(
        "Lynxmotion.ik (batch, near)",
        lambda pose, near: ARM.ik(pose, near=near),
        {"pose": [POSE, POSE], "near": Q},
        allowed={"near": {"None"}},
    ),
    Entry(
        "Lynxmotion.ik_path",
        lambda poses, q0, elbow, shoulder: ARM.ik_path(poses, q0, elbow=elbow, shoulder=shoulder),
        {"poses": [POSE, [300.0, 250.0, 300.0, 0.4, 0.3]], "q0": None, "elbow": "up", "shoulder": "front"},
        allowed={"q0": {"None"}},
    ),
    Entry(
        "Lynxmotion.ik_frame",
        lambda T, strict: ARM.ik_frame(T, strict=strict),
        {"T": FRAME, "strict": False},
        allowed={"strict": FLAG},
    ),
    Entry("Lynxmotion.ik_frame (batch)", lambda T: ARM.ik_frame(T), {"T": [FRAME, FRAME]}),
    Entry("Lynxmotion.pose_of_frame", lambda T: ARM.pose_of_frame(T), {"T": FRAME}),
    # velocity kinematics (issue 12)
    Entry("Lynxmotion.jacobian", lambda q: ARM.jacobian(q), {"q": Q}),
    Entry("Lynxmotion.jacobian (batch)", lambda q: ARM.jacobian(q), {"q": [Q, Q]}),
    Entry("Lynxmotion.jacobian_dot", lambda q, qd: ARM.jacobian_dot(q, qd), {"q": Q, "qd": QD}),
    Entry("Lynxmotion.geometric_jacobian", lambda q: ARM.geometric_jacobian(q), {"q": Q}),
    Entry("Lynxmotion.geometric_jacobian (batch)", lambda q: ARM.geometric_jacobian(q), {"q": [Q, Q]}),
    Entry("Lynxmotion.manipulability", lambda q: ARM.manipulability(q), {"q": Q}),
    Entry(
        "Lynxmotion.singularity",
        lambda q, tol: ARM.singularity(q, tol),
        {"q": Q, "tol": 1e-9},
        allowed={"tol": {"zero", "huge", "tiny"}},
        check=lambda r: r is None or isinstance(r, str),
    ),
    Entry(
        "Lynxmotion.joint_rates",
        lambda q, xd, damping: ARM.joint_rates(q, xd, damping),
        {"q": Q, "xd": QD, "damping": 1e-6},
        allowed={"damping": {"huge", "tiny"}},
    ),
    Entry(
        "Lynxmotion.symbolic_jacobian",
        lambda symbolic_dimensions: ARM.symbolic_jacobian(symbolic_dimensions),
        {"symbolic_dimensions": False},
        allowed={"symbolic_dimensions": FLAG},
    ),
    Entry(
        "Lynxmotion.symbolic_jacobian_det",
        lambda symbolic_dimensions: ARM.symbolic_jacobian_det(symbolic_dimensions),
        {"symbolic_dimensions": False},
        allowed={"symbolic_dimensions": FLAG},
    ),
    Entry(
        "BoundaryArc.points",
        lambda max_step: BoundaryArc((0.0, 100.0), 750.0, 0.0, 1.5).points(max_step),
        {"max_step": 0.1},
    ),
    # kin.mdh: numbers and arrays broadcast (any shape is a batch of links), sympy beside numbers
    Entry(
        "mdh_transform",
        lambda alpha, a, theta, d: mdh_transform(alpha, a, theta, d),
        {"alpha": 0.3, "a": 10.0, "theta": 0.2, "d": 5.0},
        allowed={k: {"wrong shape", "3-D"} for k in ("alpha", "a", "theta", "d")},
    ),
    Entry(
        "dh_transform",
        lambda alpha, a, theta, d: dh_transform(alpha, a, theta, d),
        {"alpha": 0.3, "a": 10.0, "theta": 0.2, "d": 5.0},
        allowed={k: {"wrong shape", "3-D"} for k in ("alpha", "a", "theta", "d")},
    ),
    Entry(
        "mdh_transform (symbolic)",
        lambda alpha, a, theta, d: mdh_transform(alpha, a, theta, d),
        {"alpha": sp.pi / 2, "a": sp.Symbol("a"), "theta": sp.Symbol("theta"), "d": 5.0},
        fuzz=("alpha", "d"),
    ),
    Entry(
        "dh_transform (symbolic)",
        lambda alpha, a, theta, d: dh_transform(alpha, a, theta, d),
        {"alpha": sp.pi / 2, "a": 2.0, "theta": sp.Symbol("theta"), "d": sp.Symbol("d")},
        fuzz=("alpha", "a"),
    ),
    Entry("chain", lambda transforms: chain(transforms), {"transforms": LINKS}),
    Entry("cumulative", lambda transforms: cumulative(transforms), {"transforms": LINKS}),
]
