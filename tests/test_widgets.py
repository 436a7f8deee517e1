"""The panels, headless: what the kernel computes and sends the page, and that no callback raises.

The page side (js/src) is tested where Node.js is on the machine: the FK and the 3-RRR legs it previews and the
sample it scrubs to are run in Node and compared with the kernel's. The browser tests (tests/browser) drive the real page.
"""

import json
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from ipywidgets.widgets.widget import _remove_buffers

from kin.errors import Unreachable
from kin.lynx import Lynxmotion
from kin.lynx.ik import _ELBOW_SIGN
from kin.parallel import MODES, Planar3RRR
from kin.parallel.symbolic import geometry_values
from kin.report import TABLE2
from kin.shapes import sphere_wireframe
from kin.trajectory import free_motion, keyframe_joints, straight_line
from kin.widgets import (
    STATIC_HINT,
    ArmPanel,
    IKPanel,
    MinSnapPanel,
    ObstaclePanel,
    ParallelPanel,
    TrajectoryPanel,
    live_panels,
)
from kin.widgets.fk_js import fk_javascript, ik_javascript, legs_javascript

ROOT = Path(__file__).resolve().parents[1]
NAMES = ["arm", "ik", "parallel", "trajectory", "obstacle", "minsnap"]
NODE = shutil.which("node")
needs_node = pytest.mark.skipif(NODE is None and "CI" not in os.environ, reason="needs Node.js (CI has it)")


def make(name):
    arm0 = Lynxmotion(L3=0.0)
    if name == "arm":
        return ArmPanel(Lynxmotion())
    if name == "ik":
        return IKPanel(Lynxmotion())
    if name == "parallel":
        return ParallelPanel(Planar3RRR())
    if name == "trajectory":
        free = free_motion(arm0, keyframe_joints(arm0, TABLE2))
        line = straight_line(arm0, TABLE2, 50.0)
        return TrajectoryPanel(arm0, {"free": free, "line": line})
    if name == "obstacle":
        return ObstaclePanel(arm0, TABLE2[0], [500, 0, 100, 0, 0])
    return MinSnapPanel(TABLE2[:, :3], arm=arm0)


@pytest.fixture(scope="module")
def panels():
    return {name: make(name) for name in NAMES}


def drawn(panel):
    """Every drawn layer's points and visibility, and the message: what the page would show."""
    return [
        (la.name, la.visible, la.alpha, np.asarray(la.points).tobytes()) for v in panel._views for la in v.layers
    ], (panel.message.value)


def page_move(panel, final=True, **values):
    """What the page sends when a student moves controls (degrees on angle sliders)."""
    seq = panel._seq + 1
    panel._on_msg(panel, {"kind": "set", "seq": seq, "values": {**panel.state(), **values}, "final": final}, [])
    return seq


# ----------------------------------------------------------------------------- sliders and choices
def test_slider_keeps_a_value_set_from_code_exactly_clamps_and_keeps_nan():
    panel = make("obstacle")
    s = panel.sliders["cy"]
    for value in (20.0, 22.918311805232928, -599.999, 125.0):
        s.value = value
        assert s.value == value  # never rounded to the step
    s.value = 1e9
    assert s.value == 600.0
    s.value = -math.inf
    assert s.value == -600.0
    s.value = math.nan
    assert math.isnan(s.value) and "is not a number" in panel.error and "centre y" in panel.error
    assert panel.values["cy"] is None  # JSON has no NaN: the page keeps its last number
    s.value = 125.0
    assert panel.error is None


def test_slider_refuses_what_it_cannot_show():
    panel = make("arm")
    with pytest.raises(ValueError, match="theta2 must be a number in deg"):
        panel.sliders["theta2"].value = True
    with pytest.raises(ValueError, match="theta2 must be a number"):
        panel.sliders["theta2"].value = "45"
    with pytest.raises(ValueError, match="finite range lo < hi and a step > 0"):
        panel._slider("bad", "bad", 0.0, 1.0, 1.0, 0.1, "mm")
    with pytest.raises(ValueError, match="upper end must be finite and above -90"):
        panel.sliders["theta2"].max = -100.0


def test_a_new_range_is_sent_to_the_page_and_clamps():
    panel = make("trajectory")
    t = panel.sliders["t"]
    t.value = t.max
    panel.choice.value = "line"
    assert t.max == pytest.approx(panel.trajectories["line"].t[-1])
    spec = next(c for c in panel.controls if c["name"] == "t")
    assert spec["max"] == t.max and t.value <= t.max


def test_a_choice_from_code_must_be_an_option_and_one_from_the_page_that_is_not_is_ignored():
    panel = make("ik")
    with pytest.raises(ValueError, match="elbow must be one of 'up', 'down'; got 'sideways'"):
        panel.elbow.value = "sideways"
    with pytest.raises(ValueError, match="same_frame must be one of False, True"):
        panel.same_frame.value = 1
    page_move(panel, elbow="sideways", same_frame="yes")
    assert panel.elbow.value == "up" and panel.same_frame.value is False and panel.error is None


# ----------------------------------------------------------------------------- every panel
@pytest.mark.parametrize("name", NAMES)
def test_every_slider_changes_what_is_drawn(panels, name):
    panel = panels[name]
    for key, slider in panel.sliders.items():
        old = slider.value
        before = drawn(panel)
        slider.value = min(slider.max, old + 10 * slider.step) if old < slider.max else old - 10 * slider.step
        # the drawing or the message must follow (a larger safe distance D may leave the path as it is)
        assert drawn(panel) != before, f"{name}: {key} changed nothing"
        slider.value = old


@pytest.mark.parametrize("name", NAMES)
def test_no_value_from_the_page_raises_out_of_a_callback(name):
    """Each slider to its ends, NaN (None), garbage and unknown names, as the page could send them: a message."""
    panel = make(name)
    for key, slider in panel.sliders.items():
        for value in (slider.min, slider.max, None, 1e300, -1e300):
            page_move(panel, **{key: value})
            assert "Traceback" not in panel.message.value
            assert panel.error is None or "could not" not in panel.error, (name, key, value, panel.error)
        page_move(panel, **{key: "abc"})  # not a number: said, not raised
        assert panel.error is not None and "could not take" in panel.error
    for content in (None, "set", {"kind": "set", "seq": "x"}, {"kind": "set", "values": 3}, {"kind": "other"}):
        panel._on_msg(panel, content, [])
    page_move(panel, nonsense=1.0)
    assert panel.error is None or "could not" not in panel.error


def test_an_unexpected_error_is_shown_not_raised(monkeypatch):
    panel = make("ik")

    def broken(final):
        raise RuntimeError("boom")

    monkeypatch.setattr(panel, "_update", broken)
    panel.sliders["x"].value = 100.0
    assert panel.error == "The panel could not update: RuntimeError: boom"
    page_move(panel, x=120.0)
    assert panel.error == "The panel could not update: RuntimeError: boom"


@pytest.mark.parametrize(
    "name, key, value, text",
    [
        ("arm", "theta2", -45.0, "Outside the joint ranges"),
        ("ik", "x", 750.0, "beyond the reach"),
        ("parallel", "x", 200.0, "leg 2"),
        ("obstacle", "cy", 0.0, "goal is inside the obstacle"),
        ("minsnap", "x", 700.0, "leaves the workspace"),
    ],
)
def test_unreachable_values_give_friendly_messages(name, key, value, text):
    panel = make(name)
    assert panel.error is None
    page_move(panel, **{key: value})
    assert panel.error is not None and text in panel.error
    assert panel.scene["error"] is True and text in panel.scene["message"]


@pytest.mark.parametrize("allocation", ["equal", "distance", "optimal"])
def test_minsnap_waypoint_on_its_neighbour_gives_a_message(allocation):
    panel = make("minsnap")
    panel.allocation.value = allocation
    with panel.hold():
        for key, value in zip("xyz", TABLE2[1, :3]):  # K2 onto K1
            panel.sliders[key].value = value
    if allocation == "equal":
        assert panel.error is None or "could not" not in panel.error
    else:
        assert panel.error is not None and panel.error.startswith("No trajectory"), panel.error
        assert panel.trajectory is None  # no stale curve claimed as current
        assert all(la.alpha < 1 for v in panel._views for la in v.layers)
        assert "the arm can follow it" not in panel.message.value


@pytest.mark.parametrize("name", NAMES)
def test_reset_brings_back_every_first_value(name):
    panel = make(name)
    first, message = panel.state(), panel.message.value
    with panel.hold():
        for slider in panel.sliders.values():
            slider.value = slider.min + 0.37 * (slider.max - slider.min)
    for choice in panel.choices.values():
        choice.value = choice.options[-1] if choice.kind != "toggle" else not choice.value
    assert panel.state() != first
    panel._on_msg(panel, {"kind": "reset"}, [])  # the page's reset button
    assert panel.state() == first and panel.message.value == message


# ----------------------------------------------------------------------------- the link to the page
def test_each_move_is_answered_with_its_sequence_number_and_code_sets_come_after():
    panel = make("arm")
    seq = page_move(panel, theta2=60.0)
    assert panel.scene["seq"] == seq and panel.scene["from_code"] is False and panel.values["theta2"] == 60.0
    panel.sliders["theta3"].value = -30.0
    assert panel.scene["seq"] > seq and panel.scene["from_code"] is True
    sent = []
    panel.send = lambda content, buffers=None: sent.append(content)
    panel._on_msg(panel, {"kind": "hello"}, [])
    assert sent == [{"kind": "hello"}]  # the page learns that a kernel answers


@pytest.mark.parametrize("name", NAMES)
def test_the_scene_travels_as_json_with_binary_points(name, panels):
    panel = panels[name]
    state, buffer_paths, buffers = _remove_buffers({"scene": panel.scene, "values": panel.values})
    text = json.dumps(state, allow_nan=False)  # raises on NaN or anything JSON cannot carry
    assert buffers and all(isinstance(b, memoryview) for b in buffers)
    assert len(text) < 20_000, "geometry goes in binary buffers, not in the JSON text"
    for path, buf in zip(buffer_paths, buffers):
        assert (path[-1] in ("pts", "times", "unit") or path[-2] == "rows") and buf.nbytes % 8 == 0


def test_the_page_hears_of_nothing_it_does_not_draw(panels):
    for panel in panels.values():
        for view in panel.scene["views"]:
            assert view["kind"] in ("3d", "2d")
            for layer in view["layers"]:
                assert not isinstance(layer.get("pts"), (bytes, str)) or not layer["pts"], "points as a buffer"


def test_obstacle_plans_only_when_the_hand_lets_go(monkeypatch):
    panel = make("obstacle")
    calls = []
    import kin.widgets.trajectory as module

    real = module.avoid_sphere
    monkeypatch.setattr(module, "avoid_sphere", lambda *a, **k: calls.append(a) or real(*a, **k))
    page_move(panel, final=False, cy=150.0)
    assert calls == [] and "planning again when the slider rests" in panel.message.value
    assert max(la.alpha for la in panel._views[0].layers if la.name == "planned path") <= 0.35
    np.testing.assert_allclose(panel.layer("obstacle"), sphere_wireframe([500, 150, 100], 50.0))
    page_move(panel, final=True, cy=150.0)
    assert len(calls) == 1 and panel.plan is not None and "end effector keeps" in panel.message.value


def test_obstacle_page_sphere_is_the_kernels_sphere():
    panel = make("obstacle")
    page_move(panel, cx=420.0, cy=-35.0, cz=90.0, R=65.0)
    unit = np.frombuffer(panel.scene["preview"]["unit"], float).reshape(-1, 3)
    np.testing.assert_allclose(np.array([420.0, -35.0, 90.0]) + 65.0 * unit, panel.layer("obstacle"), atol=1e-12)


def test_minsnap_optimal_times_are_provisional_while_dragging():
    panel = make("minsnap")
    panel.allocation.value = "optimal"
    optimal = panel.trajectory.durations.copy()
    page_move(panel, final=False, x=260.0)
    assert "(optimal on release)" in panel.message.value and "IK check on release" in panel.message.value
    np.testing.assert_allclose(panel.trajectory.durations / panel.trajectory.durations.sum(), optimal / optimal.sum())
    page_move(panel, final=True, x=260.0)
    assert "(optimal on release)" not in panel.message.value and "the arm can follow it" in panel.message.value
    assert not np.allclose(panel.trajectory.durations, panel.sliders["total"].value * optimal / optimal.sum())


def test_the_minimised_derivative_changes_the_curve_and_its_cost():
    panel = make("minsnap")
    costs, curves = {}, {}
    for derivative in ("jerk", "snap", "crackle"):
        panel.derivative.value = derivative
        costs[derivative] = panel.message.value.split("\n")[1]
        curves[derivative] = panel.layer("position x").copy()
        assert panel.trajectory.derivative == {"jerk": 3, "snap": 4, "crackle": 5}[derivative]
    assert len(set(costs.values())) == 3 and not np.allclose(curves["jerk"], curves["crackle"])
    x = panel.layer("position x")
    np.testing.assert_allclose(x[:, 1], panel.trajectory(x[:, 0])[:, 0], atol=1e-9)


# ----------------------------------------------------------------------------- what the panels draw
def test_arm_panel_draws_the_chain_and_frames_of_the_kernels_fk():
    arm = Lynxmotion()
    panel = ArmPanel(arm)
    q_deg = {"theta1": 30.0, "theta2": 60.0, "theta3": -45.0, "theta4": 20.0, "theta5": 90.0}
    page_move(panel, **q_deg)
    q = np.radians(list(q_deg.values()))
    T = arm.transforms(q)
    np.testing.assert_allclose(panel.layer("arm")[1:], T[:, :3, 3], atol=1e-9)
    np.testing.assert_allclose(panel.layer("arm")[-1], arm.fk(q)[:3], atol=1e-9)
    z_axis = panel.layer("frame z").reshape(5, 3, 3)
    np.testing.assert_allclose(z_axis[:, 1] - z_axis[:, 0], 60.0 * T[:, :3, 2], atol=1e-9)


def test_arm_panel_velocity_ellipse_surrounds_the_end_and_the_boundary_turns_with_theta1():
    panel = make("arm")
    panel.workspace.value = True
    for theta1 in (0.0, 40.0, 200.0):
        panel.sliders["theta1"].value = theta1
        end = panel.layer("arm")[-1]
        ellipse = panel.layer("velocity ellipse")
        np.testing.assert_allclose(ellipse[:-1].mean(axis=0), end, atol=1e-6 * 750)  # closed: last = first
        outline = panel.layer("workspace boundary")
        ok = outline[~np.isnan(outline[:, 0])]
        # every point lies in the vertical plane at azimuth theta1
        normal = np.array([-np.sin(np.radians(theta1)), np.cos(np.radians(theta1)), 0.0])
        assert np.abs(ok @ normal).max() < 1e-9 * 750 and len(ok) > 100
    panel.workspace.value = False
    assert not panel.layer_shown("workspace boundary")


def test_ik_panel_follows_the_target_and_shows_the_other_solutions_of_its_frame():
    panel = IKPanel(Lynxmotion())
    for key, value in {"x": 300.0, "y": -200.0, "z": 350.0, "psi": 20.0, "mu": -40.0}.items():
        panel.sliders[key].value = value
    np.testing.assert_allclose(panel.layer("arm")[-1], [300.0, -200.0, 350.0], atol=1e-9)
    np.testing.assert_allclose(panel.layer("target")[0], [300.0, -200.0, 350.0])
    panel.same_frame.value = True
    assert len(panel.frame_solutions) == 4
    assert [panel.layer_shown(f"ghost {k}") for k in range(3)] == [True, True, True]
    T = Lynxmotion().transforms(panel.frame_solutions)
    ends = [panel.layer(f"ghost {k}")[-1] for k in range(3)]
    for end in ends:  # every ghost's chain ends where the drawn one does (the same frame)
        np.testing.assert_allclose(end, [300.0, -200.0, 350.0], atol=1e-6)
    assert T.shape == (4, 5, 4, 4)
    panel.sliders["x"].value = 750.0
    assert "beyond the reach" in panel.error and not any(panel.layer_shown(f"ghost {k}") for k in range(3))


def test_ik_workspace_boundary_lies_in_the_targets_vertical_plane():
    panel = IKPanel(Lynxmotion())
    panel.workspace.value = True
    x, y = panel.sliders["x"].value, panel.sliders["y"].value
    pts = panel.layer("workspace boundary")
    pts = pts[~np.isnan(pts[:, 0])]
    normal = np.array([-y, x, 0.0]) / math.hypot(x, y)
    assert len(pts) > 100 and np.abs(pts @ normal).max() < 1e-9


def test_parallel_panel_draws_the_pose_the_kernel_solved():
    robot = Planar3RRR()
    panel = ParallelPanel(robot)
    panel.sliders["x"].value = 30.0
    panel.mode.value = "+-+"
    x, y, alpha = panel.pose()
    np.testing.assert_allclose(panel.layer("platform")[:3], robot.platform_joints(x, y, alpha), atol=1e-12)
    theta = robot.ik(x, y, alpha, "+-+")
    np.testing.assert_allclose(panel.layer("S_A").reshape(3, 3, 2)[:, 1], robot.elbows(theta), atol=1e-12)


def test_trajectory_samples_sent_to_the_page_are_the_arm_the_kernel_draws():
    panel = make("trajectory")
    for choice in ("free", "line"):
        panel.choice.value = choice
        traj = panel.trajectories[choice]
        assert panel.samples["key"] == panel.scene["preview"]["key"]
        times = np.frombuffer(panel.samples["times"], float)
        chains = np.frombuffer(panel.samples["layers"]["arm"]["pts"], float).reshape(len(times), -1, 3)
        np.testing.assert_array_equal(times, traj.t)
        for t in np.linspace(0, traj.t[-1], 7):
            panel.sliders["t"].value = t
            np.testing.assert_array_equal(chains[traj.at(t)], panel.layer("arm"))


def test_trajectory_samples_travel_once_per_choice_not_with_every_answer():
    panel = make("trajectory")
    sent = []
    panel.observe(lambda change: sent.append(change["new"]["key"]), names="samples")
    for t in (1.0, 2.0, 3.0):
        page_move(panel, t=t)
    panel.choice.value = "line"
    page_move(panel, t=1.0)
    assert sent == [panel.scene["preview"]["key"]] and sent[0].startswith("line:")
    state, _, buffers = _remove_buffers({"scene": panel.scene})
    assert sum(b.nbytes for b in buffers) < 30_000  # an answer: the arm at one instant, the path and the keyframes


def test_trajectory_panel_shows_the_keyframe_at_its_time():
    panel = make("trajectory")
    panel.choice.value = "line"
    line = panel.trajectories["line"]
    panel.sliders["t"].value = float(line.keyframe_times[2])
    np.testing.assert_allclose(panel.layer("arm")[-1], TABLE2[2, :3], atol=1e-6)


# ----------------------------------------------------------------------------- the page's own computations (Node)
def _node(script: str) -> object:
    if NODE is None:
        pytest.fail("Node.js is needed to run the page's code (it is on CI)")
    done = subprocess.run(
        [NODE, "--input-type=module", "-e", script], capture_output=True, text=True, timeout=60, cwd=ROOT / "js"
    )
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@needs_node
@pytest.mark.parametrize("dims", [(100.0, 300.0, 300.0, 150.0), (80.0, 200.0, 350.0, 0.0), (10.0, 1e3, 1.0, 5e2)])
def test_the_pages_fk_preview_equals_the_kernels_fk_to_1e_9_mm(dims):
    arm = Lynxmotion(*dims)
    Q = np.random.default_rng(7).uniform(-np.pi, np.pi, (50, 5))
    script = (
        "import { fkChain } from './src/panel.js';\n"
        f"const fk = {fk_javascript()};\n"
        f"const Q = {json.dumps(Q.tolist())};\n"
        f"console.log(JSON.stringify(Q.map(q => Array.from(fkChain(fk, q, {list(dims)}, 60).chain))));"
    )
    page = np.array(_node(script)).reshape(50, 6, 3)
    T = arm.transforms(Q)
    np.testing.assert_allclose(page[:, 1:], T[:, :, :3, 3], rtol=0, atol=1e-9)


@needs_node
@pytest.mark.parametrize("dims", [(100.0, 300.0, 300.0, 150.0), (80.0, 200.0, 350.0, 0.0), (50.0, 250.0, 250.0, 100.0)])
def test_the_pages_ik_preview_equals_the_kernels_arm_to_1e_9_mm(dims):
    arm = Lynxmotion(*dims)
    rng = np.random.default_rng(9)
    reach = arm.L1 + arm.L2 + arm.L3
    poses = np.column_stack([rng.uniform(-reach, reach, (80, 3)), rng.uniform(-np.pi, np.pi, (80, 2))])
    poses[:, 2] += arm.d1
    branches = [("front", "up"), ("front", "down"), ("back", "up"), ("back", "down")]
    picks = [branches[k] for k in rng.integers(0, 4, len(poses))]
    g = arm._g
    script = (
        "import { ikChain } from './src/panel.js';\n"
        f"const ik = {ik_javascript()};\n"
        f"const cases = {json.dumps(poses.tolist())};\n"
        f"const branch = {json.dumps([[1 if s == 'front' else -1, _ELBOW_SIGN[s, e]] for s, e in picks])};\n"
        f"const g = {json.dumps([g.d1, g.L1, g.L2, g.L3, g.outer, g.inner, g.tol])};\n"
        "console.log(JSON.stringify(cases.map((p, k) => { const o = ikChain(ik, p, branch[k][0], branch[k][1], g, 60);\n"
        "  return [o.reaches, Array.from(o.chain), Array.from(o.axes[2])]; })));"
    )
    got = _node(script)
    reached = 0
    for (ok, chain, z_axes), pose, (shoulder, elbow) in zip(got, poses, picks):
        try:
            q = arm.ik(pose, elbow=elbow, shoulder=shoulder)
        except Unreachable:
            assert not ok, f"the page reaches {pose} ({shoulder}, {elbow}), the kernel does not"
            continue
        assert ok, f"the kernel reaches {pose} ({shoulder}, {elbow}), the page does not"
        reached += 1
        T = arm.transforms(q)
        np.testing.assert_allclose(np.reshape(chain, (6, 3))[1:], T[:, :3, 3], rtol=0, atol=1e-9)
        z = np.array(z_axes, float).reshape(5, 3, 3)[:, 1]
        np.testing.assert_allclose(z, T[:, :3, 3] + 60 * T[:, :3, 2], rtol=0, atol=1e-9)
    assert 20 < reached < len(poses)


def test_the_ik_panel_sends_the_page_its_preview():
    panel = make("ik")
    preview = panel.scene["preview"]
    assert preview["kind"] == "ik" and panel.fk_js == ik_javascript()
    assert preview["signs"] == {f"{s} {e}": v for (s, e), v in _ELBOW_SIGN.items()}
    assert preview["degrees"] == [False, False, False, True, True] and preview["sliders"] == list("xyz") + ["psi", "mu"]
    assert {preview["shoulder"], preview["elbow"]} <= set(panel.choices)
    for name in (preview["chain"], preview["target"], *preview["frames"]):
        panel.layer(name)


def _legs_cases(robot, n=60, seed=11):
    """Random poses over the robot's reach and beyond (some unreachable), a random working mode each, and poses
    with a leg at full stretch (within the reach tolerance)."""
    rng = np.random.default_rng(seed)
    span = robot.R + robot.SA + robot.L
    poses = np.column_stack([rng.uniform(-span, span, (n, 2)) * 0.6, rng.uniform(-np.pi, np.pi, n)])
    poses[: n // 2, :2] *= 0.3  # half of them near the centre, where the legs reach
    stretched = []
    for alpha in (0.0, 0.4):  # leg 1 straight: P_1 on the circle of radius S_A + L about B_1, a little inside
        B, u = robot.base_joints[0], np.array([np.cos(alpha + np.pi / 2), np.sin(alpha + np.pi / 2)])
        C = B + (robot.SA + robot.L) * (1 - 1e-15) * np.array([0.0, -1.0]) - robot.r * u
        stretched.append([C[0], C[1], alpha])
    poses = np.vstack([poses, stretched])
    modes = [MODES[k] for k in rng.integers(0, 8, len(poses))]
    return poses, modes


@needs_node
@pytest.mark.parametrize(
    "dims", [(170.0, 130.0, 290.0, 130.0), (100.0, 250.0, 300.0, 60.0), (1e3, 999.0, 2e3, 10.0), (0.5, 0.4, 0.8, 0.3)]
)
def test_the_pages_legs_preview_equals_the_kernels_ik_to_1e_9_mm(dims):
    robot = Planar3RRR(*dims)
    poses, modes = _legs_cases(robot)
    signs = [[1 if c == "+" else -1 for c in m] for m in modes]
    script = (
        "import { legsLayers } from './src/panel.js';\n"
        f"const legs = {legs_javascript()};\n"
        f"const cases = {json.dumps(poses.tolist())}, signs = {json.dumps(signs)};\n"
        f"const g = {json.dumps(list(geometry_values(robot)))};\n"
        "console.log(JSON.stringify(cases.map((p, k) => { const o = legsLayers(legs, p, signs[k], g);\n"
        "  return [o.reaches, o.theta, Array.from(o.layers.joints), Array.from(o.layers.S_A)]; })));"
    )
    got = _node(script)
    reach = robot.reachable(poses[:, 0], poses[:, 1], poses[:, 2])
    assert [g[0] for g in got] == reach.tolist()
    assert 0 < reach.sum() < len(poses) and reach[-2:].all()
    nan = np.full((3, 2), np.nan)
    for k, ((ok, theta, joints, links), (x, y, alpha), mode) in enumerate(zip(got, poses, modes)):
        if not ok:
            continue
        # at full stretch theta_i is the root of a square root near zero: a rounding of |P_i - B_i| (1e-16
        # relative) moves it by about 1e-8 relative, in the page as in numpy; elsewhere they agree to rounding
        tol, angle_tol = (1e-9, 1e-12) if k < len(poses) - 2 else (1e-7, 1e-7)
        want = robot.ik(x, y, alpha, mode)
        turn = np.angle(np.exp(1j * (np.array(theta) - want)))  # (-pi, pi] both: the same angle, to rounding
        np.testing.assert_allclose(turn, 0.0, rtol=0, atol=angle_tol)
        P, E, B = robot.platform_joints(x, y, alpha), robot.elbows(want), robot.base_joints
        np.testing.assert_allclose(np.reshape(joints, (9, 2)), np.vstack([B, E, P]), rtol=0, atol=tol * max(dims))
        sa = np.stack([B, E, nan], axis=1).reshape(-1, 2)
        np.testing.assert_allclose(np.array(links, float).reshape(9, 2), sa, rtol=0, atol=tol * max(dims))


def test_the_parallel_panel_sends_the_page_its_legs_preview():
    panel = make("parallel")
    preview = panel.scene["preview"]
    assert preview["kind"] == "legs" and panel.fk_js == legs_javascript()
    assert preview["dims"] == list(geometry_values(panel.robot)) and preview["mode"] in panel.choices
    assert preview["degrees"] == [name == "alpha" for name in preview["sliders"]]
    assert all(name in panel.sliders for name in preview["sliders"])
    panel.layer(preview["layer"])  # a layer the kernel draws


@pytest.mark.parametrize("derivative", ["jerk", "snap", "crackle"])
def test_the_minsnap_preview_moves_the_curves_as_the_kernels_solve_does(derivative):
    # what the page computes from the "linear" preview (js/src/panel.js): the sent curve plus the offset times a row
    panel = make("minsnap")
    panel.derivative.value = derivative
    preview, at = panel._preview, panel.state()
    assert preview.kind == "linear" and preview.at == at
    names = {t[0] for t in preview.terms}
    sent = {name: panel.layer(name) for name in names}
    move = {"x": 35.0, "y": -20.0, "z": 5.0}
    with panel.hold():
        for key, d in move.items():
            panel.sliders[key].value = at[key] + d
    for name, base in sent.items():
        page = base.copy()
        for layer, slider, row in preview.terms:
            if layer == name:
                page[:, 1] += move[slider] * preview.rows[row]
        scale = max(1.0, float(np.abs(page).max()))
        np.testing.assert_allclose(page, panel.layer(name), rtol=0, atol=1e-12 * scale, err_msg=name)


def test_with_the_optimal_allocation_the_minsnap_preview_is_the_kernels_drag():
    panel = make("minsnap")
    panel.allocation.value = "optimal"
    preview, at = panel._preview, panel.state()
    sent = {name: panel.layer(name) for name in {t[0] for t in preview.terms}}
    page_move(panel, final=False, x=at["x"] + 40.0)  # a drag keeps the proportions: linear in the waypoint
    for name, base in sent.items():
        page = base.copy()
        for layer, slider, row in preview.terms:
            if layer == name and slider == "x":
                page[:, 1] += 40.0 * preview.rows[row]
        scale = max(1.0, float(np.abs(page).max()))
        np.testing.assert_allclose(page, panel.layer(name), rtol=0, atol=1e-12 * scale, err_msg=name)
    dragged = panel.layer("position x")
    page_move(panel, final=True, x=at["x"] + 40.0)  # the release optimises the proportions again
    assert np.abs(panel.layer("position x") - dragged).max() > 1e-3


def test_the_minsnap_panel_previews_only_where_the_curves_are_linear_in_the_waypoint():
    panel = make("minsnap")
    panel.allocation.value = "distance"  # the durations follow the waypoints: the kernel only
    assert panel._preview is None and panel.scene["preview"] is None
    panel.allocation.value = "optimal"
    assert panel.scene["preview"]["kind"] == "linear"
    panel.allocation.value = "equal"
    assert panel.scene["preview"]["kind"] == "linear"
    assert set(panel.scene["preview"]["at"]) == {"total", "x", "y", "z", "derivative", "allocation"}


@needs_node
def test_the_page_scrubs_to_the_sample_trajectory_at_picks():
    traj = make("trajectory").trajectories["line"]
    times = np.concatenate([[-1.0, 0.0], np.sort(np.random.default_rng(3).uniform(0, traj.t[-1], 300)), traj.t[::7]])
    times = np.concatenate([times, [traj.t[-1], 1e9], (traj.t[:-1] + traj.t[1:])[::5] / 2])  # midpoints: the tie rule
    script = (
        "import { nearest } from './src/panel.js';\n"
        f"const t = {json.dumps(traj.t.tolist())};\n"
        f"console.log(JSON.stringify({json.dumps(times.tolist())}.map(x => nearest(t, x))));"
    )
    assert _node(script) == [traj.at(x) for x in times]


# ----------------------------------------------------------------------------- static picture, registry, imports
@pytest.mark.parametrize("name", NAMES)
def test_the_static_picture_is_the_drawn_geometry_with_the_hint(panels, name):
    panel = panels[name]
    page = panel.static_html()
    assert STATIC_HINT in page and panel.message.value.split("\n")[0][:20] in page
    svg = ET.fromstring(panel.svg())
    paths = [p for p in svg.iter("{http://www.w3.org/2000/svg}path") if p.get("d")]
    assert len(paths) >= len([la for v in panel._views for la in v.layers if la.visible and la.kind == "line"])
    bundle, _ = panel._repr_mimebundle_()
    assert set(bundle) >= {"text/html", "text/plain", "application/vnd.jupyter.widget-view+json"}
    assert "image/png" not in bundle


def test_panels_are_found_by_their_id():
    panel = make("parallel")
    assert live_panels()[panel.id] is panel


def test_the_committed_bundle_is_the_one_the_widgets_load():
    bundle = ROOT / "kin" / "widgets" / "static" / "panel.js"
    assert str(ArmPanel._esm).strip() == bundle.read_text().strip()
    assert "http://" not in bundle.read_text() and "https://" not in bundle.read_text()  # nothing from a CDN


def test_the_panels_import_no_plotting():
    code = "import sys, kin.widgets; bad = [m for m in ('matplotlib', 'ipympl') if m in sys.modules]; print(bad)"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_only_a_cells_change_redraws_the_static_picture():
    """A move or a reset from the page must not redraw the output (that would replace the page's view)."""
    panel = make("arm")
    updates = []

    class Handle:
        def update(self, bundle, raw=False):
            updates.append(bundle)

    panel._display, panel._static_stale = Handle(), False  # as _ipython_display_ leaves a panel just shown
    page_move(panel, theta2=70.0)
    panel._on_msg(panel, {"kind": "reset"}, [])
    panel.update_static()  # what IPython's post_execute does after every comm message
    assert updates == []
    panel.sliders["theta2"].value = 80.0  # a cell's change
    panel.update_static()
    panel.update_static()  # once per change
    assert len(updates) == 1 and STATIC_HINT in updates[0]["text/html"]
