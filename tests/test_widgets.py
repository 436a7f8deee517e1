"""The slider panels, headless: they redraw in place, and bad slider values give messages, not tracebacks."""

import numpy as np
import pytest

from kin.lynx import Lynxmotion
from kin.parallel import Planar3RRR
from kin.report import TABLE2
from kin.trajectory import free_motion, keyframe_joints
from kin.widgets import ArmPanel, IKPanel, MinSnapPanel, ObstaclePanel, ParallelPanel, TrajectoryPanel


def all_panels():
    arm0 = Lynxmotion(L3=0.0)
    traj = free_motion(arm0, keyframe_joints(arm0, TABLE2))
    return {
        "arm": ArmPanel(Lynxmotion()),
        "ik": IKPanel(Lynxmotion()),
        "parallel": ParallelPanel(Planar3RRR()),
        "trajectory": TrajectoryPanel(arm0, {"free": traj}),
        "obstacle": ObstaclePanel(arm0, TABLE2[0], [500, 0, 100, 0, 0]),
        "minsnap": MinSnapPanel(TABLE2[:, :3], arm=arm0),
    }


@pytest.fixture(scope="module")
def panels():
    return all_panels()


@pytest.mark.parametrize("name", ["arm", "ik", "parallel", "trajectory", "obstacle", "minsnap"])
def test_every_slider_redraws_without_error(panels, name):
    panel = panels[name]
    figure_artists = len(panel.fig.findobj())
    for key, slider in panel.sliders.items():
        old = slider.value
        before, said = panel.png(), panel.message.value
        slider.value = min(slider.max, old + 10 * slider.step) if old < slider.max else old - 10 * slider.step
        # the figure or the message must follow (a larger safe distance D may leave the path as it is)
        assert panel.png() != before or panel.message.value != said, f"{name}: moving {key} changed nothing"
        slider.value = old
    assert len(panel.fig.findobj()) == figure_artists        # artists moved in place, none added
    bundle = panel._repr_mimebundle_()
    assert {"image/png", "text/plain", "application/vnd.jupyter.widget-view+json"} <= set(bundle)
    assert "FloatSlider(" not in bundle["text/plain"]


@pytest.mark.parametrize("name, key, value, text", [
    ("arm", "theta2", -45.0, "Outside the joint ranges"),
    ("ik", "x", 750.0, "beyond the reach"),
    ("parallel", "x", 200.0, "leg 2"),
    ("obstacle", "cy", 0.0, "goal is inside the obstacle"),
    ("minsnap", "x", 700.0, "leaves the workspace"),
])
def test_unreachable_values_give_friendly_messages(name, key, value, text):
    panel = all_panels()[name]
    assert panel.error is None
    panel.sliders[key].value = value
    assert panel.error is not None and text in panel.error
    assert "Traceback" not in panel.message.value and text in panel.message.value


def test_ik_panel_follows_the_target():
    panel = IKPanel(Lynxmotion())
    target = {"x": 300.0, "y": -200.0, "z": 350.0, "psi": 20.0, "mu": -40.0}
    for key, value in target.items():
        panel.sliders[key].value = value
    end = np.array([c[-1] for c in panel.drawing.links.get_data_3d()])
    np.testing.assert_allclose(end, [300.0, -200.0, 350.0], atol=1e-9)
