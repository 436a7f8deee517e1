"""The arm animation and its offline player (kin.plotting.animate_arm, kin.plotting.offline_jshtml)."""

import re

import matplotlib
import pytest

matplotlib.use("Agg")

from kin.lynx import Lynxmotion
from kin.plotting import animate_arm, offline_jshtml
from kin.report import TABLE2
from kin.trajectory import straight_line


@pytest.fixture(scope="module")
def animation():
    arm = Lynxmotion(L3=0.0)
    return animate_arm(arm, straight_line(arm, TABLE2, 50.0, dt=0.2), frames=4, figsize=(2, 2))


def test_frames_follow_the_trajectory(animation):
    frames = list(animation.new_frame_seq())
    assert len(frames) == 4 and frames[0] == 0 and frames[-1] > frames[-2] > frames[1] > 0
    assert animation._fig.dpi >= 100


def test_player_needs_no_network(animation):
    html = offline_jshtml(animation, fps=4)
    assert not re.search(r"https?://", html) and "font-awesome" not in html and 'class="fa' not in html
    buttons = re.findall(r'<button title="([^"]+)"', html)
    assert buttons == [
        "Decrease speed",
        "First frame",
        "Previous frame",
        "Play backwards",
        "Pause",
        "Play",
        "Next frame",
        "Last frame",
        "Increase speed",
    ]
    assert html.count('<span aria-hidden="true">') == 9 and "\u25b6" in html
    assert html.count("data:image/") == 4  # the frames are embedded, not linked


def test_frames_must_be_two_or_more():
    arm = Lynxmotion(L3=0.0)
    with pytest.raises(ValueError, match="frames must be an integer >= 2"):
        animate_arm(arm, straight_line(arm, TABLE2[:2], 50.0), frames=1)
