"""The slider panels, headless: they redraw in place, never raise, and bad values give messages, not tracebacks."""

import asyncio
import base64
import io
import math

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.legend import Legend
from PIL import Image

from kin.lynx import Lynxmotion
from kin.minsnap import min_snap
from kin.parallel import Planar3RRR
from kin.plotting import figure_png
from kin.report import TABLE2
from kin.trajectory import free_motion, keyframe_joints, straight_line
from kin.widgets import (
    STATIC_HINT,
    ArmPanel,
    IKPanel,
    MinSnapPanel,
    ObstaclePanel,
    ParallelPanel,
    Slider,
    TrajectoryPanel,
    live_panels,
)

NAMES = ["arm", "ik", "parallel", "trajectory", "obstacle", "minsnap"]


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


def pixels(panel):
    return np.asarray(Image.open(io.BytesIO(panel.png())))


# ----------------------------------------------------------------------------- the Slider
def test_slider_keeps_a_value_set_from_code_exactly_and_shows_the_nearest_step():
    s = Slider("centre y", 125.0, -600.0, 600.0, 5.0, "mm")
    for value in (20.0, 22.918311805232928, -599.999, 125.0):
        s.value = value
        assert s.value == value  # never rounded to the step
        assert s.track.value == round((value + 600.0) / 5.0)
        assert s.box.value == pytest.approx(value, abs=0.005)  # shown to two decimals more than the step
    s.track.value = 0  # the browser's drag to the left end
    assert s.value == -600.0
    s.box.value = 33.3  # typed into the box
    assert s.value == 33.3 and s.track.value == round(633.3 / 5.0)


def test_slider_clamps_like_a_float_slider_and_keeps_nan_for_the_panel_to_explain():
    s = Slider("x", 0.0, -10.0, 10.0, 0.5, "mm")
    s.value = 1e9
    assert s.value == 10.0
    s.value = -math.inf
    assert s.value == -10.0
    s.value = 2.5
    s.value = math.nan
    assert math.isnan(s.value)
    assert s.track.value == 25 and s.box.value == 2.5  # JSON has no NaN: the views stay on the last number


def test_slider_marks_changes_from_the_browser_and_only_those():
    s = Slider("t", 0.0, 0.0, 8.0, 0.05, "s")
    seen = []
    s.observe(lambda change: seen.append((change["new"], change["owner"].user)), names="value")
    s.value = 1.0
    s.track.value = 37
    s.box.value = 2.25
    assert seen == [(1.0, False), (1.85, True), (2.25, True)]
    assert s.user is False


def test_slider_new_range_moves_track_and_box_and_clamps():
    s = Slider("t", 6.0, 0.0, 8.0, 0.05, "s")
    s.max = 4.0
    assert s.value == 4.0 and s.track.max == 80 and s.track.value == 80 and s.box.max == 4.0
    s.max = 12.0
    assert s.value == 4.0 and s.track.max == 240 and s.box.max == 12.0


def test_slider_refuses_a_range_it_cannot_show():
    with pytest.raises(ValueError, match="finite range lo < hi and a step > 0"):
        Slider("x", 0.0, 1.0, 1.0, 0.1, "mm")
    with pytest.raises(ValueError, match="finite range"):
        Slider("x", 0.0, 0.0, 1.0, 0.0, "mm")


# ----------------------------------------------------------------------------- every panel
@pytest.mark.parametrize("name", NAMES)
def test_every_slider_redraws_in_place(panels, name):
    panel = panels[name]
    figure_artists = len(panel.fig.findobj())
    for key, slider in panel.sliders.items():
        old = slider.value
        before, said = pixels(panel), panel.message.value
        slider.value = min(slider.max, old + 10 * slider.step) if old < slider.max else old - 10 * slider.step
        # the figure or the message must follow (a larger safe distance D may leave the path as it is)
        assert not np.array_equal(pixels(panel), before) or panel.message.value != said, (
            f"{name}: {key} changed nothing"
        )
        slider.value = old
    assert len(panel.fig.findobj()) == figure_artists  # artists moved in place, none added


@pytest.mark.parametrize("name", NAMES)
def test_no_slider_value_raises_out_of_a_callback(name):
    """Every slider to its min, its max and NaN, from code and from the browser's track: a message, never a raise."""
    panel = make(name)
    for key, slider in panel.sliders.items():
        first = slider.value
        for value in (slider.min, slider.max, math.nan):
            slider.value = value
            if math.isnan(value):
                assert panel.error is not None and "is not a number" in panel.error, (name, key)
                assert slider.label in panel.error
            assert "Traceback" not in panel.message.value
            assert panel.error is None or "could not" not in panel.error, (name, key, value, panel.error)
        for index in (0, slider.track.max):
            slider.track.value = index
            assert panel.error is None or "could not" not in panel.error, (name, key, index, panel.error)
        slider.value = first
        assert panel.error is None or "could not" not in panel.error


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
        assert all(line.get_alpha() < 1 for row in panel.lines for line in row)
        assert "the arm can follow it" not in panel.message.value


def test_an_unexpected_error_is_shown_not_raised(monkeypatch):
    panel = make("ik")

    def broken(*args, **kwargs):
        raise RuntimeError("boom")

    monkeypatch.setattr(panel, "_update", lambda settle: broken())
    panel.sliders["x"].value = 100.0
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


def test_scripted_sets_leave_the_state_the_script_chose():
    """Notebook 03's check: y to 20 (no plan) and back to 125 (a plan) ends with the plan."""
    panel = make("obstacle")
    panel.sliders["cy"].value = 20.0
    assert panel.error.startswith("No plan") and panel.plan is None
    panel.sliders["cy"].value = 125.0
    assert panel.error is None and panel.plan is not None and panel.sliders["cy"].value == 125.0


# ----------------------------------------------------------------------------- reset and play
@pytest.mark.parametrize("name", NAMES)
def test_reset_brings_back_every_first_value_and_view(name):
    panel = make(name)
    first, message = panel.state(), panel.message.value
    with panel.hold():
        for slider in panel.sliders.values():
            slider.value = slider.min + 0.37 * (slider.max - slider.min)
    for widget in panel.choices.values():
        widget.value = widget.options[-1] if hasattr(widget, "options") else not widget.value  # a toggle button
    for ax in panel.fig.axes:
        if hasattr(ax, "view_init"):
            ax.view_init(60, 10)
            ax.set_xlim(-100, 100)
    assert panel.state() != first
    panel.reset()
    assert panel.state() == first
    assert panel.message.value == message
    for ax, view, limits in panel._views:
        assert (ax.elev, ax.azim) == view[:2] and ax.get_xlim() == limits[0]


def test_play_follows_the_time_track_of_the_chosen_trajectory():
    panel = make("trajectory")
    assert panel.play in panel.buttons and panel.play.max == panel.sliders["t"].track.max
    panel.sliders["t"].value = 2.0  # from code: play goes on from there
    assert panel.play.value == panel.sliders["t"].track.value == 40
    panel.sliders["t"].track.value = 50  # a drag: the Play follows once the track rests
    assert panel.play.value == 50
    panel.choice.value = "line"
    line_end = panel.trajectories["line"].t[-1]
    assert panel.sliders["t"].max == pytest.approx(line_end)
    assert panel.play.max == panel.sliders["t"].track.max == round(line_end / 0.05)


# ----------------------------------------------------------------------------- drawing
@pytest.mark.parametrize("name", NAMES)
def test_a_blit_paints_what_a_full_draw_paints(name, monkeypatch):
    """The fast path (moving artists over the cached axes) gives the same picture as drawing everything."""
    panel = make(name)
    monkeypatch.setattr(panel, "_front_end", lambda: True)  # paint as if a browser were watching
    canvas = panel.fig.canvas
    FigureCanvasAgg.draw(canvas)
    for key, slider in panel.sliders.items():
        before = np.asarray(canvas.buffer_rgba()).copy()
        frames = panel.frames
        slider.track.value += -3 if slider.track.value >= 3 else 3  # what a drag does
        assert panel.frames > frames
        fast = np.asarray(canvas.buffer_rgba()).copy()
        FigureCanvasAgg.draw(canvas)
        full = np.asarray(canvas.buffer_rgba())
        assert np.abs(fast.astype(int) - full.astype(int)).max() <= 1, key
        assert not np.array_equal(fast, before) or panel.message.value, key
    assert panel.frames - panel.full_draws > 0  # most moves were blits


@pytest.mark.parametrize("name", NAMES)
def test_figures_are_readable(name):
    panel = make(name)
    assert panel.fig.dpi >= 100
    w, h = panel.fig.get_size_inches() * panel.fig.dpi
    assert w >= 500 and h >= 480  # was 400 x 360 px
    for legend in panel.fig.findobj(Legend):
        for text in legend.get_texts():
            assert text.get_fontsize() >= 9
    for ax in panel.fig.axes:
        for tick in ax.get_xticklabels() + ax.get_yticklabels():
            assert tick.get_fontsize() >= 8


def test_no_legend_entry_for_what_cannot_be_seen():
    equal = IKPanel(Lynxmotion(L1=300.0, L2=300.0))  # |L1 - L2| = 0: no inner circle
    labels = [t.get_text() for t in equal.ax.get_legend().get_texts()]
    assert "wrist reach |L1 - L2|" not in labels and "wrist reach L1 + L2" in labels
    unequal = IKPanel(Lynxmotion(L1=300.0, L2=200.0))
    assert "wrist reach |L1 - L2|" in [t.get_text() for t in unequal.ax.get_legend().get_texts()]
    obstacle = make("obstacle")
    assert "planned path" in [t.get_text() for t in obstacle.ax.get_legend().get_texts()]
    obstacle.sliders["cy"].value = 0.0  # no plan: nothing drawn as the path
    assert "planned path" not in [t.get_text() for t in obstacle.ax.get_legend().get_texts()]


def test_headless_panels_send_no_pictures(panels):
    for panel in panels.values():
        assert panel.frames == 0  # no browser: nothing rendered per change


# ----------------------------------------------------------------------------- deferred work
def test_minsnap_checks_the_ik_when_the_dragged_slider_rests():
    panel = make("minsnap")
    slider = panel.sliders["x"]

    async def drag():
        slider.track.value = slider.track.max  # 700 mm: out of reach
        await asyncio.sleep(0)  # the frame is drawn once the kernel has replied
        assert "IK check on release" in panel.message.value and panel.error is None
        await asyncio.sleep(4 * panel.settle_delay)
        return panel.error

    error = asyncio.run(drag())
    assert error is not None and "leaves the workspace" in error
    slider.track.value = slider._index(200.0)  # no event loop: the full update at once
    assert panel.error is None and "the arm can follow it" in panel.message.value


def test_minsnap_optimal_times_are_provisional_while_dragging(monkeypatch):
    import time

    import kin.widgets

    fast = kin.widgets._optimal_times

    def slow(W, total, r):  # the worker outlasts the settle delay whatever the machine's speed
        time.sleep(1.0)
        return fast(W, total, r)

    monkeypatch.setattr(kin.widgets, "_optimal_times", slow)
    panel = make("minsnap")
    panel.allocation.value = "optimal"
    optimal = panel.message.value
    assert "(optimal on release)" not in optimal
    panel._proportions = np.array([0.1, 0.2, 0.3, 0.4])
    panel.sliders["total"].value = 10.0  # from code: optimised at once
    assert "(optimal on release)" not in panel.message.value

    async def drag():
        panel.sliders["total"].track.value += 2
        await asyncio.sleep(0)
        during = panel.message.value
        await asyncio.sleep(2 * panel.settle_delay)
        resting = panel.message.value, panel.settled  # the optimum is being computed in a worker thread
        for _ in range(200):
            if panel.settled:
                break
            await asyncio.sleep(0.05)
        return during, resting, panel.message.value

    during, (resting, settled), after = asyncio.run(drag())
    assert "(optimal on release)" in during and "(optimal on release)" in resting and not settled
    assert "(optimal on release)" not in after and panel.settled
    optimum = panel.trajectory.breaks
    panel.redraw()  # the same optimum, from the cache
    np.testing.assert_allclose(panel.trajectory.breaks, optimum)


def test_the_minimised_derivative_changes_the_curve_and_its_cost():
    panel = make("minsnap")
    snap = panel.lines[0][0].get_ydata().copy()
    assert "snap cost" in panel.message.value and "mm^2/s^7" in panel.message.value
    for name, r in (("jerk", 3), ("crackle", 5)):
        panel.derivative.value = name
        assert panel.error is None and panel.trajectory.derivative == r and panel.trajectory.order == 2 * r - 1
        assert f"{name} cost" in panel.message.value and f"mm^2/s^{2 * r - 1}" in panel.message.value
        drawn = panel.lines[0][0].get_ydata()
        assert np.abs(drawn - snap).max() > 1.0, f"minimising the {name} drew the minimum-snap curve"
        # the drawn curve is the optimum of that derivative, for the durations shown
        expected = min_snap(panel.waypoints, np.diff(panel.trajectory.breaks), derivative=name)
        np.testing.assert_allclose(drawn, expected(np.linspace(0.0, 8.0, panel.samples))[:, 0], atol=1e-9)
    panel.reset()
    assert panel.derivative.value == "snap"
    np.testing.assert_allclose(panel.lines[0][0].get_ydata(), snap, atol=1e-9)


# ----------------------------------------------------------------------------- outside a running kernel
@pytest.mark.parametrize("name", NAMES)
def test_static_picture_says_how_to_use_the_sliders(name):
    panel = make(name)
    bundle = panel._repr_mimebundle_()
    assert {"text/html", "text/plain", "application/vnd.jupyter.widget-view+json"} <= set(bundle)
    assert STATIC_HINT in bundle["text/plain"] and STATIC_HINT in bundle["text/html"]
    assert "FloatSlider(" not in bundle["text/plain"]
    png = base64.b64decode(bundle["text/html"].split("base64,")[1].split("'")[0])
    assert Image.open(io.BytesIO(png)).size == tuple(round(v) for v in panel.fig.get_size_inches() * panel.dpi)
    offline = panel.widget.children[0].children[0].value  # the line a restored (disconnected) panel shows
    assert "kin-offline" in offline and STATIC_HINT in offline


def test_panels_are_found_by_the_id_in_their_css_class():
    panel = make("arm")
    css = [c for c in panel.widget._dom_classes if c.startswith("kin-id-")]
    assert css == [f"kin-id-{panel.id}"] and live_panels()[panel.id] is panel
    assert {"kin-panel", "kin-ArmPanel"} <= set(panel.widget._dom_classes)


def test_figure_png_includes_the_moving_artists():
    panel = make("arm")
    with_arm = np.asarray(Image.open(io.BytesIO(figure_png(panel.fig))))
    panel.drawing.set_alpha(0.0)
    without = np.asarray(Image.open(io.BytesIO(figure_png(panel.fig))))
    assert not np.array_equal(with_arm, without)


def test_the_stored_picture_follows_the_panel():
    """What a saved notebook shows when reopened: the panel's current picture, stored in the canvas's state."""
    panel = make("arm")
    panel.sync_picture()
    first = panel.canvas._data_url
    panel.sliders["theta1"].value = 90.0
    panel.sync_picture()
    second = panel.canvas._data_url
    assert second != first and second.startswith("data:image/png;base64,")
    stored = np.asarray(Image.open(io.BytesIO(base64.b64decode(second.split(",", 1)[1]))))
    assert stored.shape == pixels(panel).shape
    assert np.mean(np.any(stored != pixels(panel), axis=-1)) < 0.01  # the same picture (antialiasing aside)
    panel.sync_picture()  # nothing changed: nothing stored again
    assert panel.canvas._data_url is second


@pytest.mark.parametrize("pyplot_first", [True, False])
def test_importing_the_panels_keeps_the_notebooks_backend(pyplot_first):
    """ipympl's import makes itself matplotlib's backend; kin.widgets puts the notebook's choice back."""
    import subprocess
    import sys

    code = (
        "import matplotlib; matplotlib.use('svg'); "
        + ("import matplotlib.pyplot as plt; " if pyplot_first else "")
        + "import kin.widgets; import matplotlib.pyplot as plt; "
        "assert matplotlib.get_backend() == 'svg', matplotlib.get_backend(); "
        "assert type(plt.figure().canvas).__name__ == 'FigureCanvasSVG'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, env={"MPLBACKEND": "", "PATH": ""})


def test_a_new_legend_is_blitted_not_drawn_in_full(monkeypatch):
    """The obstacle panel's legend drops "planned path" when no plan exists, without a full draw of the axes."""
    panel = make("obstacle")
    monkeypatch.setattr(panel, "_front_end", lambda: True)
    canvas = panel.fig.canvas
    FigureCanvasAgg.draw(canvas)
    full_draws = panel.full_draws
    slider = panel.sliders["cy"]
    slider.track.value = slider._index(20.0)  # the goal inside the sphere: no plan
    assert panel.error.startswith("No plan") and panel.full_draws == full_draws
    assert "planned path" not in [t.get_text() for t in panel.ax.get_legend().get_texts()]
    fast = np.asarray(canvas.buffer_rgba()).copy()
    FigureCanvasAgg.draw(canvas)
    assert np.abs(fast.astype(int) - np.asarray(canvas.buffer_rgba()).astype(int)).max() <= 1


def test_the_canvas_sends_what_it_drew():
    """FastCanvas's frames (zlib level 1) decode to the canvas's pixels: in full, then as a diff of changed pixels."""
    panel = make("arm")
    canvas = panel.canvas
    FigureCanvasAgg.draw(canvas)
    canvas._png_is_old, canvas._force_full = True, True
    first = np.asarray(Image.open(io.BytesIO(canvas.get_diff_image())))
    np.testing.assert_array_equal(first, np.asarray(canvas.buffer_rgba()))
    assert canvas.get_diff_image() is None  # nothing new drawn: nothing sent
    panel.sliders["theta1"].value = 120.0
    FigureCanvasAgg.draw(canvas)
    canvas._png_is_old = True
    diff = np.asarray(Image.open(io.BytesIO(canvas.get_diff_image()))).view(np.uint32).squeeze(-1)
    now = np.asarray(canvas.buffer_rgba()).view(np.uint32).squeeze(-1)
    changed = diff != 0
    assert 0 < changed.mean() < 0.2 and np.array_equal(diff[changed], now[changed])
    assert np.array_equal(np.where(changed, diff, first.view(np.uint32).squeeze(-1)), now)


# ----------------------------------------------------------------------------- the IK panel's views
def test_ik_same_frame_draws_the_other_solutions_of_the_frame_the_arm_reaches():
    panel = make("ik")
    assert not any(g.links.get_visible() for g in panel.ghosts) and len(panel.frame_solutions) == 0
    panel.same_frame.value = True
    T = panel.drawing.transforms[-1]
    assert len(panel.frame_solutions) == 4 and "4 joint solutions" in panel.message.value
    shown = [g for g in panel.ghosts if g.links.get_visible()]
    assert len(shown) == 3
    for ghost in shown:  # each ghost reaches the drawn frame {5}, with other joint angles
        np.testing.assert_allclose(ghost.transforms[-1], T, atol=1e-9)
        assert not np.allclose(ghost.transforms[:, :3, :3], panel.drawing.transforms[:, :3, :3], atol=1e-6)
    labels = [t.get_text() for t in panel.ax.get_legend().get_texts()]
    assert "same frame: other elbow" in labels and "same frame: other shoulder" in labels
    panel.sliders["x"].value = 900.0  # out of reach: no frame, no ghosts
    assert panel.error is not None and not any(g.links.get_visible() for g in panel.ghosts)
    assert "same frame: other elbow" not in [t.get_text() for t in panel.ax.get_legend().get_texts()]
    panel.reset()
    assert not panel.same_frame.value and not any(g.links.get_visible() for g in panel.ghosts)


def test_ik_workspace_boundary_lies_in_the_targets_vertical_plane():
    panel = make("ik")
    assert not panel.outline.line.get_visible()
    panel.workspace.value = True
    x, y = panel.sliders["x"].value, panel.sliders["y"].value
    px, py, pz = (np.asarray(c, float) for c in panel.outline.line.get_data_3d())
    ok = np.isfinite(px)
    np.testing.assert_allclose(px[ok] * y - py[ok] * x, 0.0, atol=1e-9 * 750**2)  # in the plane through the target
    reach = panel.arm.L1 + panel.arm.L2 + panel.arm.L3
    r = np.hypot(px[ok], py[ok])
    assert np.isclose(np.max(np.hypot(r, pz[ok] - panel.arm.d1)), reach)  # the outer envelope
    assert "workspace boundary" in [t.get_text() for t in panel.ax.get_legend().get_texts()]
    panel.workspace.value = False
    assert "workspace boundary" not in [t.get_text() for t in panel.ax.get_legend().get_texts()]


def test_obstacle_plans_again_only_when_the_slider_rests():
    panel = make("obstacle")
    plan = panel.plan
    slider = panel.sliders["cy"]

    async def drag():
        slider.track.value -= 4  # 20 mm towards the goal
        await asyncio.sleep(0)
        during = panel.plan, panel.message.value, panel.path.get_alpha()
        for _ in range(100):
            if panel.settled:
                break
            await asyncio.sleep(0.05)
        return during

    during_plan, during_text, during_alpha = asyncio.run(drag())
    assert during_plan is plan and "planning again when the slider rests" in during_text and during_alpha < 1
    assert panel.plan is not plan and panel.error is None and panel.path.get_alpha() == 1.0
    assert panel.plan.clearance.sphere.centre[1] == slider.value


# ----------------------------------------------------------------------------- ArmPanel: the velocity ellipse


def test_arm_panel_velocity_ellipse_moves_in_place():
    arm = Lynxmotion()
    panel = ArmPanel(arm, q=(0.3, 0.8, -0.7, 0.2, 0.1))
    line, count = panel.ellipse, len(panel.ax.lines)
    q = panel.q()
    pts = np.column_stack(line.get_data_3d())
    centre = arm.fk(q)[:3]
    np.testing.assert_allclose(pts[0], pts[-1], atol=1e-9)  # closed
    np.testing.assert_allclose(
        np.cross(pts - centre, [0, 0, 1]) @ [np.cos(q[0]), np.sin(q[0]), 0], 0.0, atol=1e-9
    )  # in the arm's vertical plane
    # its semi-axes: the singular values of the in-plane velocity map with psi held, times the drawing's seconds;
    # that map is the one of the wrist centre (the last link keeps its direction), written out here
    t1, t2, t3 = q[:3]
    W = np.array(
        [
            [-arm.L1 * np.sin(t2) - arm.L2 * np.sin(t2 + t3), -arm.L2 * np.sin(t2 + t3)],
            [arm.L1 * np.cos(t2) + arm.L2 * np.cos(t2 + t3), arm.L2 * np.cos(t2 + t3)],
        ]
    )
    sigma = np.linalg.svd(W, compute_uv=False)
    reach = np.linalg.norm(pts - centre, axis=1)
    assert reach.max() == pytest.approx(0.25 * sigma[0], rel=1e-3)
    assert reach.min() == pytest.approx(0.25 * sigma[1], rel=1e-2)
    assert "|det J| = " in panel.message.value and "singular" not in panel.message.value
    panel.sliders["theta3"].value = 0.0  # stretch the elbow
    assert panel.ellipse is line and len(panel.ax.lines) == count  # updated, not redrawn
    pts = np.column_stack(line.get_data_3d())
    centre = arm.fk(panel.q())[:3]
    d = pts - centre
    assert np.linalg.matrix_rank(d - d.mean(axis=0), tol=1e-6) == 1  # flattened to a segment
    assert "singular: elbow stretched" in panel.message.value


def test_arm_panel_workspace_boundary_turns_with_theta1():
    panel = make("arm")
    assert not panel.outline.line.get_visible()
    panel.workspace.value = True
    panel.sliders["theta1"].value = 30.0
    px, py, pz = (np.asarray(c, float) for c in panel.outline.line.get_data_3d())
    ok = np.isfinite(px)
    t1 = np.radians(30.0)
    np.testing.assert_allclose(px[ok] * np.sin(t1) - py[ok] * np.cos(t1), 0.0, atol=1e-9)  # the arm's plane
    reach = panel.arm.L1 + panel.arm.L2 + panel.arm.L3
    assert np.isclose(np.max(np.hypot(np.hypot(px[ok], py[ok]), pz[ok] - panel.arm.d1)), reach)
    labels = [t.get_text() for t in panel.ax.get_legend().get_texts()]
    assert "workspace boundary" in labels and "velocity ellipse" in labels
    panel.workspace.value = False
    assert "workspace boundary" not in [t.get_text() for t in panel.ax.get_legend().get_texts()]
    panel.reset()
    assert not panel.workspace.value and not panel.outline.line.get_visible()
