"""kin.urdf: the arm as a URDF, loaded by a real URDF library (yourdfpy) and compared with kin's own chain."""

import io
import math
import re

import numpy as np
import pytest
import yourdfpy

from kin import wrap
from kin.lynx import Lynxmotion
from kin.urdf import EFFORT, VELOCITY, to_urdf

#: The default arm, the report's arm without wrist offset (notebook 03) and an AL5D-sized arm with its own limits.
ARMS = {
    "default": Lynxmotion(),
    "L3=0": Lynxmotion(L3=0.0),
    "al5d-sized": Lynxmotion(
        d1=67.31,
        L1=146.05,
        L2=187.325,
        L3=86.36,
        limits=((-1.5, 1.5), (0.1, 3.0), (-2.9, -0.05), (-math.pi / 2, math.pi / 2), (-math.inf, math.inf)),
    ),
}


def load(text):
    return yourdfpy.URDF.load(io.StringIO(text), load_meshes=False, build_collision_scene_graph=False)


@pytest.fixture(params=list(ARMS), scope="module")
def arm_and_urdf(request):
    arm = ARMS[request.param]
    return arm, load(to_urdf(arm))


def test_tool_frame_and_every_link_frame_equal_kins(arm_and_urdf):
    arm, robot = arm_and_urdf
    assert robot.actuated_joint_names == ["theta1", "theta2", "theta3", "theta4", "theta5"]
    rng = np.random.default_rng(21)
    Q = rng.uniform(-2 * np.pi, 2 * np.pi, (300, 5))
    Q[:20] = rng.choice([0.0, np.pi / 2, -np.pi, np.pi], (20, 5))  # the exact angles too
    frames = arm.transforms(Q)
    worst_position = worst_rotation = 0.0
    for q, F in zip(Q, frames):
        robot.update_cfg(q)
        for name, T in zip(["link1", "link2", "link3", "link4", "link5", "tool"], [*F, F[-1]]):
            M = robot.get_transform(name, "base_link")
            worst_position = max(worst_position, np.abs(M[:3, 3] - T[:3, 3] / 1000.0).max())
            worst_rotation = max(worst_rotation, np.abs(M[:3, :3] - T[:3, :3]).max())
            assert np.array_equal(M[3], [0.0, 0.0, 0.0, 1.0])
    assert worst_position <= 1e-9, f"{worst_position:.3g} m"
    assert worst_rotation <= 1e-9


def test_the_chain_at_zero_is_the_table_in_metres():
    robot = load(to_urdf(ARMS["default"]))
    robot.update_cfg(np.zeros(5))
    origins = [robot.get_transform(f"link{n}", "base_link")[:3, 3] for n in range(1, 6)]
    # kin's docstring example of transforms: origins (mm) of frames 1..5 of the stretched arm
    assert np.allclose(
        origins, np.array([[0, 0, 100], [0, 0, 100], [300, 0, 100], [600, 0, 100], [600, 0, -50]]) / 1000
    )


def joints(text):
    return {
        m["name"]: m
        for m in re.finditer(
            r'<joint name="(?P<name>\w+)" type="(?P<type>\w+)">(?P<body>.*?)</joint>', text, flags=re.S
        )
    }


def test_joint_types_axes_and_limits():
    j = joints(to_urdf(ARMS["default"]))
    # only theta2 in [0, pi] restricts the default arm: full turns and the unlimited roll are continuous
    assert {n: m["type"] for n, m in j.items()} == {
        "theta1": "continuous",
        "theta2": "revolute",
        "theta3": "continuous",
        "theta4": "continuous",
        "theta5": "continuous",
        "tool_mount": "fixed",
    }
    assert (
        f'<limit lower="0.0" upper="{math.pi!r}" effort="{EFFORT!r}" velocity="{VELOCITY!r}"/>' in j["theta2"]["body"]
    )
    assert all('<axis xyz="0 0 1"/>' in j[f"theta{n}"]["body"] for n in range(1, 6))
    own = joints(to_urdf(ARMS["al5d-sized"]))
    for n, (lo, hi) in enumerate(ARMS["al5d-sized"].limits[:4], 1):
        assert own[f"theta{n}"]["type"] == "revolute"
        assert f'lower="{lo!r}" upper="{hi!r}"' in own[f"theta{n}"]["body"]
    assert own["theta5"]["type"] == "continuous" and "lower=" not in own["theta5"]["body"]


@pytest.mark.parametrize("name", list(ARMS))
def test_urdf_limits_accept_what_kin_accepts(name):
    arm = ARMS[name]
    robot = load(to_urdf(arm))
    q = wrap(np.random.default_rng(5).uniform(-np.pi, np.pi, (2000, 5)))
    accepted = np.ones(len(q), dtype=bool)
    for k, joint in enumerate(robot.actuated_joint_names):
        limit = robot.joint_map[joint].limit
        if robot.joint_map[joint].type == "revolute":
            accepted &= (q[:, k] >= limit.lower - 1e-9) & (q[:, k] <= limit.upper + 1e-9)
    assert 0 < accepted.sum() < len(q)
    assert np.array_equal(accepted, arm.within_limits(q))


def test_a_link_is_drawn_from_its_frame_to_the_next():
    arm = ARMS["al5d-sized"]
    robot = load(to_urdf(arm))
    robot.update_cfg(np.zeros(5))
    frames = arm.transforms(np.zeros(5)) / np.array([1, 1, 1, 1000.0])  # positions in m
    for n in (2, 3, 4):  # upper arm, forearm, wrist offset
        link = robot.link_map[f"link{n}"]
        (segment,) = [v for v in link.visuals if v.geometry.cylinder and v.material.name == "link"]
        ends = segment.origin @ np.array([[0, 0, s * segment.geometry.cylinder.length / 2, 1] for s in (-1, 1)]).T
        world = robot.get_transform(f"link{n}", "base_link") @ ends
        assert np.allclose(world[:3].T, [frames[n - 1][:3, 3], frames[n][:3, 3]], atol=1e-6)


def test_L3_zero_has_no_wrist_cylinder_and_still_loads():
    text = to_urdf(ARMS["L3=0"])
    link4 = re.search(r'<link name="link4">(.*?)</link>', text, flags=re.S)[1]
    assert link4.count("<visual>") == 1  # the servo only: a cylinder of length 0 is not valid URDF
    assert not re.search(r'length="0(\.0)?"', text)


def test_method_and_file(tmp_path):
    arm = ARMS["L3=0"]
    path = tmp_path / "arm.urdf"
    text = arm.to_urdf(path)
    assert text == to_urdf(arm) == path.read_text(encoding="utf-8")
    assert text.startswith('<?xml version="1.0"?>') and "L3 = 0.0 mm" in text
    assert to_urdf(arm, str(tmp_path / "b.urdf")) == text


@pytest.mark.parametrize("bad", ["", 3.0, None, object()])
def test_bad_path_is_refused(bad):
    if bad is None:
        assert to_urdf(ARMS["default"], bad)  # no file: the text only
        return
    with pytest.raises(ValueError, match="path must be a file name"):
        to_urdf(ARMS["default"], bad)


def test_bad_arm_is_refused():
    with pytest.raises(ValueError, match="arm must be a kin.lynx.Lynxmotion"):
        to_urdf("lynx")


def test_rpy_of_any_rotation_and_at_gimbal_lock():
    from scipy.spatial.transform import Rotation

    from kin.urdf import _rpy

    rotations = [
        *Rotation.random(200, rng=3).as_matrix(),
        *Rotation.from_euler("ZYX", [[0.3, 90, 0.7], [-2, -90, 1]], degrees=True).as_matrix(),
    ]
    for R in rotations:
        roll, pitch, yaw = _rpy(R.tolist())
        back = Rotation.from_euler("ZYX", [yaw, pitch, roll]).as_matrix()  # R_z(yaw) R_y(pitch) R_x(roll)
        assert np.allclose(back, R, atol=1e-12)
