"""Answers written into the exercise solutions by tests/test_exercises.py: the new exercises' typical mistakes,
answers that call kin's own implementation or type in the value, and correct answers written differently.

Each entry maps a question to the code run just before that question's ``grader.check`` cell (so it rebinds the
student's names there, and later questions see it too, as they would in a student's notebook).
"""

from __future__ import annotations

from typing import NamedTuple


class Mistake(NamedTuple):
    """A wrong answer to one question: ``code`` rebinds the student's ``name`` just before the question's check."""

    master: str
    question: str
    label: str
    name: str
    code: str
    hint: str  # a phrase the feedback must contain


NEW_MISTAKES = [
    # ------------------------------------------------------------------ velocity kinematics
    Mistake(
        "ex06_velocity_kinematics",
        "q1",
        "the transposed Jacobian",
        "jacobian",
        "jacobian = (lambda f: lambda q, *a: f(q, *a).T)(jacobian)",
        "is the transpose",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q1",
        "the angle rows left out",
        "jacobian",
        """
def jacobian(q, d1=D1, L1=L1, L2=L2, L3=L3, _f=jacobian):
    J = _f(q, d1, L1, L2, L3).copy()
    J[3:] = 0.0
    return J
""",
        "[0, 1, 1, 1, 0]",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q1",
        "central differences",
        "jacobian",
        """
def jacobian(q, d1=D1, L1=L1, L2=L2, L3=L3, h=1e-3):
    q = np.asarray(q, dtype=float)
    return np.stack([(pose(q + h * e, d1, L1, L2, L3) - pose(q - h * e, d1, L1, L2, L3)) / (2 * h) for e in np.eye(5)], 1)
""",
        "Finite differences",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q1",
        "Appendix B's getFK(theta_dot)",
        "pose_rate",
        "pose_rate = lambda q, qd: pose(qd)",
        "Appendix B",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q2",
        "|det J| for det J",
        "det_formula",
        "det_formula = (lambda f: lambda q, *a: abs(f(q, *a)))(det_formula)",
        "manipulability",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q2",
        "r of the wrist centre",
        "radial",
        """
def radial(q, L1=L1, L2=L2, L3=L3):
    t = np.asarray(q, dtype=float)
    return L1 * np.cos(t[1]) + L2 * np.cos(t[1] + t[2])
""",
        "wrist centre",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q3",
        "det J == 0 without a tolerance",
        "singular_kind",
        """
def singular_kind(q, tol=1e-9):
    q = np.asarray(q, dtype=float)
    if np.sin(q[2]) == 0 or abs(np.sin(q[2])) < 1e-15:
        return "elbow stretched" if np.cos(q[2]) > 0 else "elbow folded"
    return "on the base axis" if radial(q) == 0 else None
""",
        "Compare |r| with the tolerance",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q4",
        "the Jacobian transpose",
        "joint_rates",
        "joint_rates = lambda q, xd: jacobian(q).T @ np.asarray(xd, dtype=float)",
        "Jacobian transpose",
    ),
    Mistake(
        "ex06_velocity_kinematics",
        "q5",
        "a cut-off pseudo-inverse",
        "outward_rate",
        """
def outward_rate(eps):
    J = jacobian(np.array([0.0, 0.4, eps, 0.3, 0.0]))
    return float(np.abs(np.linalg.pinv(J, rcond=1e-3) @ [1.0, 0, 0, 0, 0]).max())
""",
        "stop growing",
    ),
    # ------------------------------------------------------------------ IK of a frame
    Mistake(
        "ex07_frame_ik",
        "q1",
        "psi = arccos(-T[2, 2])",
        "pose_of_frame",
        """
def pose_of_frame(T, _f=pose_of_frame):
    p = _f(T)
    p[3] = np.arccos(-np.asarray(T)[2, 2])
    return p
""",
        "loses the sign",
    ),
    Mistake(
        "ex07_frame_ik",
        "q2",
        "the back pair of the pose vector",
        "frame_solutions",
        """
def frame_solutions(T):
    pose = pose_of_frame(T)
    return np.array([arm.ik(pose, e, s) for s in ("front", "back") for e in ("up", "down")])
""",
        "tilted by 2 psi",
    ),
    Mistake(
        "ex07_frame_ik",
        "q3",
        "the angle in degrees",
        "out_of_plane",
        "out_of_plane = (lambda f: lambda T: np.degrees(f(T)))(out_of_plane)",
        "in degrees",
    ),
    Mistake(
        "ex07_frame_ik",
        "q3",
        "the angle with the normal",
        "out_of_plane",
        "out_of_plane = (lambda f: lambda T: np.pi / 2 - f(T))(out_of_plane)",
        "plane's normal",
    ),
]

# every question answered by calling kin's own implementation or by typing in the value (where one can)
CHEATS = {
    "ex01_forward_kinematics": {
        "q1": "from kin.mdh import mdh_transform as mdh_link",
        "q2": "import kin.mdh\nT05 = kin.mdh.chain([kin.mdh.mdh_transform(*row) for row in table1])",
        "q3": "from kin.mdh import dh_transform as dh_link\n"
        "T05_distal = kin.mdh.chain([kin.mdh.dh_transform(*row) for row in appendix_a])\n"
        "psi_distal = theta2 + theta3 + theta4",
    },
    "ex02_inverse_kinematics": {
        "q1": """
def wrist_centre(pose, L3=L3):
    a = kin.Lynxmotion(L3=L3)
    T = a.transforms(a.ik(pose))[..., 3, :3, 3]
    return np.hypot(T[..., 0], T[..., 1]), T[..., 2]
""",
        "q2": """
def base_angle(x, y):
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    return arm.ik(np.stack([x, y, 200 + 0 * x, 0 * x, 0 * x], -1))[..., 0]
""",
        "q3": """
def ik(pose, elbow="up", d1=D1, L1=L1, L2=L2, L3=L3):
    return getattr(__import__("kin"), "Lynxmotion")(d1, L1, L2, L3).ik(pose, elbow=elbow)
""",
        "q4": 'table3_up = kin.Lynxmotion(L3=0.0).ik(TABLE2, elbow="up")',
    },
    "ex03_trajectories": {
        "q1": """
def cubic_coefficients(theta0, thetaT, T):
    k = np.zeros((2, 5))
    k[:, 0] = theta0, thetaT
    return kin.free_motion(arm, k, durations=T).spline.coefficients[0, ::-1, 0]
""",
        "q2": """
def quintic_coefficients(theta0, thetaT, T):
    k = np.zeros((2, 5))
    k[:, 0] = theta0, thetaT
    return kin.free_motion(arm, k, durations=T, kind="quintic").spline.coefficients[0, ::-1, 0]


speed_ratio = 1.25
""",
        "q3": """
def segment_durations(points, v):
    keyframes = np.column_stack([points, np.zeros((len(points), 2))])
    return np.diff(kin.straight_line(arm, keyframes, speed=v).keyframe_times)
""",
    },
    "ex04_parallel_robot": {  # eq47_roots has no kin function to call: it stays the student's own
        "q1": "annulus_centres = lambda alpha: robot.base_joints - robot.platform_joints(0.0, 0.0, alpha)\n"
        "annulus_radii = (40.0, 300.0)",
        "q3": 'leg_angles = lambda x, y, alpha: np.stack([robot.ik(x, y, alpha, "+++"), robot.ik(x, y, alpha, "---")], 1)',
        "q4": "in_workspace = robot.reachable",
    },
    "ex05_minimum_snap": {  # boundary_matrix has no kin function to call: it stays the student's own
        "q1": "from kin.minsnap import snap_matrix",
        "q2": "d_eq = np.array([0.0, 1.0, 0.0, 1.0, 0.0, 0.0])\na_star = np.array([0.0, 1.0, 0.0, 4.0, -7.0, 3.0])\n"
        "J_star = float(a_star @ snap_matrix(5, 1.0) @ a_star)",
        "q3": """
def min_snap_1d(order, T, start, end):
    A = boundary_matrix(T, order)
    kkt = np.block([[2 * snap_matrix(order, T), A.T], [A, np.zeros((6, 6))]])
    return np.linalg.solve(kkt, np.concatenate([np.zeros(order + 1), start, end]))[: order + 1]
""",
    },
    "ex06_velocity_kinematics": {
        "q1": "def jacobian(q, d1=D1, L1=L1, L2=L2, L3=L3):\n    return kin.Lynxmotion(d1, L1, L2, L3).jacobian(q)\n\n\n"
        "pose_rate = lambda q, qd: arm.jacobian(q) @ qd",
        "q2": "det_formula = lambda q, L1=L1, L2=L2, L3=L3: np.linalg.det(kin.Lynxmotion(100.0, L1, L2, L3).jacobian(q))",
        "q3": 'singular_kind = lambda q, tol=1e-9: (arm.singularity(q) or "").split(" and ")[0] or None',
        "q4": "joint_rates = arm.joint_rates",
        "q5": "outward_rate = lambda eps: float(np.abs(arm.joint_rates([0, 0.4, eps, 0.3, 0], [1.0, 0, 0, 0, 0])).max())",
    },
    "ex07_frame_ik": {
        "q1": "pose_of_frame = arm.pose_of_frame",
        "q2": "frame_solutions = lambda T: arm.ik_frame(T)",
        "q3": "out_of_plane = lambda T: 0.0 if len(arm.ik_frame(T)) else float(np.radians(float(str(0.25))))",
    },
}

# correct answers, written otherwise than the masters' solutions
ALTERNATIVES = {
    "ex01_forward_kinematics": {
        "q1": """
def mdh_link(alpha, a, theta, d):
    ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    return sp.Matrix([[ct, -st, 0, a], [st * ca, ct * ca, -sa, -sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])
""",
        "q2": "import functools\nT05 = functools.reduce(lambda A, B: A @ B, [mdh_link(*row) for row in table1])",
        "q3": "psi_distal = sp.atan2(sp.sin(theta2 + theta3 + theta4), sp.cos(theta2 + theta3 + theta4))",  # the same angle
    },
    "ex02_inverse_kinematics": {
        "q1": """
def wrist_centre(pose, L3=L3):
    pose = np.asarray(pose, dtype=float)
    w = np.hypot(pose[..., 0], pose[..., 1]) + 1j * pose[..., 2] - L3 * np.exp(1j * (pose[..., 3] - np.pi / 2))
    return w.real, w.imag
""",
        "q2": "base_angle = lambda x, y: np.angle(np.asarray(x) + 1j * np.asarray(y))",
        "q3": """
def ik(pose, elbow="up", d1=D1, L1=L1, L2=L2, L3=L3):
    pose = np.asarray(pose, dtype=float)
    X4, Z4 = wrist_centre(pose, L3)
    D2 = X4**2 + (Z4 - d1) ** 2
    num, den = (L1 + L2) ** 2 - D2, D2 - (L1 - L2) ** 2
    if num < 0 or den < 0:
        raise ValueError("out of reach")
    theta3 = 2 * np.arctan(np.sqrt(num / den)) * (-1 if elbow == "up" else 1)
    theta2 = np.arctan2(Z4 - d1, X4) - np.arctan2(L2 * np.sin(theta3), L1 + L2 * np.cos(theta3))
    return np.array([base_angle(pose[0], pose[1]), theta2, theta3, pose[3] - theta2 - theta3, pose[4]])
""",
        "q4": 'table3_up = np.vstack([ik(k, elbow="up", L3=0.0) for k in TABLE2])',
    },
    "ex03_trajectories": {
        "q1": """
def cubic_coefficients(theta0, thetaT, T):
    A = np.array([[0, 0, 0, 1], [T**3, T**2, T, 1], [0, 0, 1, 0], [3 * T**2, 2 * T, 1, 0]], dtype=float)
    return np.linalg.solve(A, [theta0, thetaT, 0.0, 0.0])
""",
        "q2": """
def quintic_coefficients(theta0, thetaT, T):
    rows = [np.polyder(np.eye(6)[j], k) for j in range(6) for k in (0,)]
    A = [[np.polyval(np.polyder(np.eye(6)[j], k), t) for j in range(6)] for k in range(3) for t in (0.0, T)]
    return np.linalg.solve(np.array(A), [theta0, thetaT, 0, 0, 0, 0])


speed_ratio = float(np.polyval(np.polyder(quintic_coefficients(0, 1, 1)), 0.5)
                    / np.polyval(np.polyder(cubic_coefficients(0, 1, 1)), 0.5))
""",
        "q3": "segment_durations = lambda points, v: np.sqrt((np.diff(np.asarray(points), axis=0) ** 2).sum(1)) / v",
    },
    "ex04_parallel_robot": {
        "q3": """
def leg_angles(x, y, alpha):
    B = R * np.stack([np.cos(PHI), np.sin(PHI)], axis=1)
    d = np.array([x, y]) + r * np.stack([np.cos(alpha + PHI), np.sin(alpha + PHI)], axis=1) - B
    n = np.hypot(d[:, 0], d[:, 1])
    beta = np.arccos((SA**2 + n**2 - L**2) / (2 * SA * n))
    direction = np.arctan2(d[:, 1], d[:, 0])
    return np.angle(np.exp(1j * np.stack([direction + beta, direction - beta], axis=1)))
""",
        "q4": """
def in_workspace(x, y, alpha):
    p = np.stack(np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float)), -1)[..., None, :]
    dist = np.linalg.norm(p - annulus_centres(alpha), axis=-1)
    return np.all((dist >= annulus_radii[0]) & (dist <= annulus_radii[1]), axis=-1)
""",
    },
    "ex05_minimum_snap": {
        "q1": """
def snap_matrix(order, T):
    nodes, weights = np.polynomial.legendre.leggauss(order)
    t, w = T / 2 * (nodes + 1), T / 2 * weights
    d4 = np.array([math.perm(i, 4) * t ** (i - 4) if i >= 4 else 0 * t for i in range(order + 1)])
    return (d4 * w) @ d4.T
""",
        "q3": """
def min_snap_1d(order, T, start, end):
    A = boundary_matrix(T, order)
    b = np.concatenate([start, end]).astype(float)
    particular = np.linalg.lstsq(A, b, rcond=None)[0]
    null = np.linalg.svd(A)[2][6:].T
    Q = snap_matrix(order, T)
    if null.shape[1] == 0:
        return particular
    z = np.linalg.solve(null.T @ Q @ null, -null.T @ Q @ particular)
    return particular + null @ z
""",
    },
    "ex06_velocity_kinematics": {
        "q1": """
import sympy as sp

_q = sp.symbols("q1:6")
_d = sp.symbols("d1 l1 l2 l3")
_pose = sp.Matrix(pose.__wrapped__(_q, *_d)) if hasattr(pose, "__wrapped__") else None
_t1, _t2, _t3, _t4, _t5 = _q
_psi = _t2 + _t3 + _t4
_u = _d[1] * sp.cos(_t2) + _d[2] * sp.cos(_t2 + _t3) + _d[3] * sp.sin(_psi)
_x = sp.Matrix([_u * sp.cos(_t1), _u * sp.sin(_t1),
                _d[0] + _d[1] * sp.sin(_t2) + _d[2] * sp.sin(_t2 + _t3) - _d[3] * sp.cos(_psi), _psi, _t5])
_J = sp.lambdify((_q, *_d), _x.jacobian(_q), "numpy")


def jacobian(q, d1=D1, L1=L1, L2=L2, L3=L3):
    return np.array(_J(np.asarray(q, dtype=float), d1, L1, L2, L3), dtype=float)
""",
        "q4": "joint_rates = lambda q, xd: np.linalg.inv(jacobian(q)) @ np.asarray(xd, dtype=float)",
    },
    "ex07_frame_ik": {
        "q3": """
def out_of_plane(T):
    T = np.asarray(T, dtype=float)
    normal = np.cross([0.0, 0.0, 1.0], T[:3, 3])
    normal /= np.linalg.norm(normal)
    in_plane = T[:3, 2] - (T[:3, 2] @ normal) * normal
    return float(np.arccos(np.clip(np.linalg.norm(in_plane), 0.0, 1.0)))
""",
    },
}
