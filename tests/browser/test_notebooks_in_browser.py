"""Every notebook in JupyterLab, as a student meets it: opened fresh, Run All, sliders, reset, play, save and reopen.

Each notebook is first re-run headless in the server's copy (what ``make
notebooks`` commits, with this checkout's panels), then:

1. opened fresh (untrusted, as after a clone): each panel is a picture with the
   line "run this cell (or Run All) to use the sliders", and no widget error;
2. Run All: no error output, nothing in JupyterLab's log console, and every
   panel in its intended first state, the browser showing the values the
   kernel holds (no echo of a scripted set, issue 16);
3. laid out for 1440 x 900: no horizontal scrolling, tracks of >= 250 px, no
   clipped label; screenshots in ``build/screenshots/``;
4. a slider moved with the keyboard changes the figure; the 3D views turn
   (drag) and zoom (right-drag) with the mouse and the sliders still work; a
   value typed into a slider's box that cannot be reached shows the panel's
   message; reset brings back the first values and view; play advances the
   time slider; the joint panel's "workspace" button, the IK panel's "same frame" and "workspace" buttons and the
   min-snap panel's minimised derivative change the figure; waypoint K2 put
   on K1 with distance-proportional times gives the panel's message;
5. saved, closed (kernel stopped) and reopened: each panel comes back as it
   was, with the line saying to run the cell, and no "model not found".

After every interaction, JupyterLab's log console must hold no error.
"""

import io
import re
from dataclasses import dataclass

import numpy as np
import pytest
from PIL import Image

from kin.widgets import STATIC_HINT

from . import lab


@dataclass(frozen=True)
class Expect:
    kinds: tuple[str, ...]  # panels the notebook must have, in order (others may be between them)
    bad: tuple[str, str, str, str]  # (panel kind, slider, value typed into its box, text of the message)


NOTEBOOKS = {
    "01_forward_kinematics": Expect(("ArmPanel",), ("ArmPanel", "theta2", "-45", "Outside the joint ranges")),
    "02_inverse_kinematics": Expect(("IKPanel",), ("IKPanel", "x", "750", "Unreachable")),
    "03_trajectories": Expect(("TrajectoryPanel", "ObstaclePanel"), ("ObstaclePanel", "cy", "0", "No plan")),
    "04_parallel_robot": Expect(("ParallelPanel",), ("ParallelPanel", "x", "200", "Unreachable")),
    "05_minimum_snap": Expect(("MinSnapPanel",), ("MinSnapPanel", "x", "700", "leaves the workspace")),
}

# Buttons a student clicks, and what the panel's message then says (each must change the figure too).
TOGGLES = {
    "ArmPanel": (("workspace", "x, y, z"),),
    "IKPanel": (("same frame", "joint solutions"), ("workspace", "joint solutions")),
    "MinSnapPanel": (("crackle", "crackle cost"), ("jerk", "jerk cost")),
}

WIDGET_REPR = re.compile(r"(FloatSlider|IntSlider|Dropdown)\(value=|[VH]Box\(children=")
WIDGET_ERRORS = ("Error displaying widget", "model not found", "Loading widget...")

# Layout facts of one panel's output, measured in the page.
LAYOUT = """node => {
  const area = node.closest('.jp-OutputArea-output') || node;
  const clipped = [...node.querySelectorAll('.widget-label, .widget-toggle-button, .widget-dropdown select, button')]
    .filter(e => e.offsetParent !== null && e.scrollWidth > e.clientWidth + 1).map(e => e.textContent.trim());
  const tracks = [...node.querySelectorAll('.widget-slider .noUi-target')].map(e => e.getBoundingClientRect().width);
  const canvas = node.querySelector('.jupyter-matplotlib-canvas-div canvas');
  return {scroll: area.scrollWidth - area.clientWidth, right: node.getBoundingClientRect().right,
          viewport: window.innerWidth, clipped, tracks, canvas: canvas ? [canvas.width, canvas.height] : null};
}"""


def assert_no_log_errors(page, what):
    errors = lab.log_errors(page) + [{"level": "page", "text": e} for e in page.kin_page_errors]
    assert not errors, f"after {what}, errors in JupyterLab's log console or the page: {errors}"


def shows_the_kernel_values(panel):
    """The browser's boxes and tracks show what the kernel holds, for every slider of the panel."""
    kernel = lab.kernel(panel.page, f"{{k: [s.value, s.track.value] for k, s in {panel.ref}.sliders.items()}}")
    for name, (value, index) in kernel.items():
        box = float(panel.box(name).input_value())
        aria = float(panel.handle(name).get_attribute("aria-valuenow"))
        assert box == pytest.approx(value, abs=0.01), (
            f"{panel.kind}.{name}: the box shows {box}, the kernel has {value}"
        )
        assert aria == index, f"{panel.kind}.{name}: the track shows step {aria}, the kernel has {index}"


def canvas_pixels(panel):
    return np.asarray(Image.open(io.BytesIO(panel.canvas().screenshot())))


def wait_for_frame(page, panel, before, timeout_ms=20_000):
    page.wait_for_function(
        "([c, n]) => (c.__kinFrames || []).length > n",
        arg=[panel.canvas().element_handle(), before],
        timeout=timeout_ms,
        polling=100,
    )
    lab.quiet(page, panel)


@pytest.mark.browser
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_panels_in_jupyterlab(page, lab_server, name):
    lab.SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    try:
        check_notebook(page, lab_server, name, NOTEBOOKS[name])
    except Exception:
        page.screenshot(path=str(lab.SCREENSHOTS / f"{name}-failure.png"))  # what the student would have seen
        raise


def check_notebook(page, server, name, expect):
    server.execute(name)

    # 1. opened fresh: pictures with the hint
    lab.open_notebook(page, server.url, name)
    text = page.locator(".jp-NotebookPanel").inner_text()
    assert not any(e in text for e in WIDGET_ERRORS), "a widget error in a freshly opened notebook"
    hints = page.locator(".kin-static .kin-hint")
    assert hints.count() >= len(expect.kinds)
    for k in range(hints.count()):
        assert hints.nth(k).is_visible() and STATIC_HINT in hints.nth(k).inner_text()
    hints.first.scroll_into_view_if_needed()
    page.screenshot(path=str(lab.SCREENSHOTS / f"{name}-fresh.png"))

    # 2. Run All: no errors, every panel in its first state, the browser showing the kernel's values
    lab.run_all(page)
    page.wait_for_timeout(1000)  # what the browser sends back after Run All would arrive by now
    lab.wait_idle(page)
    text = page.locator(".jp-NotebookPanel").inner_text()
    assert not any(e in text for e in WIDGET_ERRORS) and "Traceback" not in text
    assert not WIDGET_REPR.search(text), f"widget repr text visible: {WIDGET_REPR.search(text).group(0)}"
    assert page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").count() == 0
    assert_no_log_errors(page, "Run All")
    panels = lab.find_panels(page)
    kinds = iter(p.kind for p in panels)
    assert all(kind in kinds for kind in expect.kinds), f"panels {[p.kind for p in panels]}, expected {expect.kinds}"
    for panel in panels:
        assert lab.kernel(page, f"{panel.ref}.error") is None, f"{panel.kind} opens in an error state"
        shows_the_kernel_values(panel)
        assert not panel.node.locator(".kin-offline").is_visible()  # the saved-picture line only when not live

    # 3. layout at 1440 x 900, and screenshots
    for k, panel in enumerate(panels):
        panel.node.scroll_into_view_if_needed()
        facts = panel.node.evaluate(LAYOUT)
        assert facts["scroll"] <= 0 and facts["right"] <= facts["viewport"], f"{panel.kind} scrolls sideways: {facts}"
        assert min(facts["tracks"]) >= 250, f"{panel.kind}: slider tracks of {facts['tracks']} px"
        assert not facts["clipped"], f"{panel.kind}: clipped labels {facts['clipped']}"
        assert facts["canvas"][0] >= 500, f"{panel.kind}: a canvas of {facts['canvas']} px"
        panel.node.screenshot(path=str(lab.SCREENSHOTS / f"{name}-{k}-{panel.kind}.png"))
        page.screenshot(path=str(lab.SCREENSHOTS / f"{name}-{k}-{panel.kind}-page.png"))

    # 4. keyboard, a bad value, reset, play
    for panel in panels:
        panel.node.scroll_into_view_if_needed()
        slider = panel.names[0]
        lab.quiet(page, panel)
        before, frames = canvas_pixels(panel), len(panel.frames())
        value = lab.kernel(page, f"{panel.ref}.sliders[{slider!r}].track.value")
        panel.handle(slider).focus()
        key = "ArrowLeft" if value > 0 else "ArrowRight"
        for _ in range(3):
            page.keyboard.press(key)
        wait_for_frame(page, panel, frames)
        after = lab.kernel(page, f"{panel.ref}.sliders[{slider!r}].track.value")
        assert abs(after - value) == 3, f"{panel.kind}: three key presses moved {slider} from {value} to {after}"
        assert not np.array_equal(canvas_pixels(panel), before), f"{panel.kind}: the figure did not change"
        shows_the_kernel_values(panel)
        assert_no_log_errors(page, f"keys on {panel.kind}.{slider}")

    for panel in panels:  # the 3D views turn and zoom with the mouse, and the sliders still work
        if not lab.kernel(page, f"hasattr(getattr({panel.ref}, 'ax', None), 'azim')"):
            continue
        panel.node.scroll_into_view_if_needed()
        view = lab.kernel(page, f"[{panel.ref}.ax.azim, {panel.ref}.ax.elev, list({panel.ref}.ax.get_xlim())]")
        box = panel.canvas().bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        for button, dx, dy in (("left", 80, 20), ("right", 0, -60)):
            page.mouse.move(x, y)
            page.mouse.down(button=button)
            for k in range(1, 9):
                page.mouse.move(x + dx * k / 8, y + dy * k / 8)
                page.wait_for_timeout(40)
            page.mouse.up(button=button)
        lab.quiet(page, panel)
        turned = lab.kernel(page, f"[{panel.ref}.ax.azim, {panel.ref}.ax.elev, list({panel.ref}.ax.get_xlim())]")
        assert turned[:2] != view[:2], f"{panel.kind}: dragging the figure did not turn the view"
        assert turned[2] != view[2], f"{panel.kind}: a right-drag did not zoom"
        frames = len(panel.frames())
        value = lab.kernel(page, f"{panel.ref}.sliders[{panel.names[0]!r}].track.value")
        panel.handle(panel.names[0]).focus()
        page.keyboard.press("ArrowLeft" if value > 0 else "ArrowRight")
        wait_for_frame(page, panel, frames)
        assert lab.kernel(page, f"{panel.ref}.sliders[{panel.names[0]!r}].track.value") != value
        assert lab.kernel(page, f"{panel.ref}.ax.azim") == turned[0], "a slider move reset the turned view"
        assert_no_log_errors(page, f"turning and zooming {panel.kind}")

    for panel in panels:  # the choice buttons of a panel change the figure and say what they show
        for label, said in TOGGLES.get(panel.kind, ()):
            panel.node.scroll_into_view_if_needed()
            lab.quiet(page, panel)
            before, frames = canvas_pixels(panel), len(panel.frames())
            panel.node.locator("button", has_text=label).click()
            wait_for_frame(page, panel, frames)
            panel.node.locator(".kin-message").filter(has_text=said).wait_for(timeout=20_000)
            assert not np.array_equal(canvas_pixels(panel), before), f"{panel.kind}: '{label}' left the figure"
            assert_no_log_errors(page, f"clicking {label!r} on {panel.kind}")

    kind, slider, typed, friendly = expect.bad
    panel = next(p for p in panels if p.kind == kind)
    panel.node.scroll_into_view_if_needed()
    box = panel.box(slider)
    box.click()
    box.fill(typed)
    box.press("Enter")
    panel.node.locator(".kin-message").filter(has_text=friendly).wait_for(timeout=20_000)
    assert "Traceback" not in page.locator(".jp-NotebookPanel").inner_text()
    assert_no_log_errors(page, f"typing {typed} into {kind}.{slider}")

    for panel in (p for p in panels if p.kind == "MinSnapPanel"):  # K2 onto K1, then distance times: a message
        panel.node.scroll_into_view_if_needed()
        lab.kernel_run(
            page,
            f"""
with {panel.ref}.hold():
    for _k, _v in zip('xyz', {panel.ref}.waypoints[{panel.ref}.moving - 1]):
        {panel.ref}.sliders[_k].value = float(_v)""",
        )
        panel.node.locator("button", has_text="distance").click()
        panel.node.locator(".kin-message").filter(has_text="No trajectory").wait_for(timeout=20_000)
        assert lab.kernel(page, f"{panel.ref}.error").startswith("No trajectory")
        assert "Traceback" not in page.locator(".jp-NotebookPanel").inner_text()
        assert_no_log_errors(page, "K2 onto K1 with distance times")

    for panel in panels:
        panel.node.scroll_into_view_if_needed()
        frames = len(panel.frames())
        panel.node.locator("button", has_text="reset").click()
        wait_for_frame(page, panel, frames)
        state, first = lab.kernel(page, f"[{panel.ref}.state(), {panel.ref}.first]")
        assert state == first, f"{panel.kind}: reset left {state}, the first values are {first}"
        views = lab.kernel(page, f"[[a.azim, v[1]] for a, v, _ in {panel.ref}._views]")
        assert all(azim == first_azim for azim, first_azim in views), f"{panel.kind}: reset kept a turned view"
        shows_the_kernel_values(panel)
        assert_no_log_errors(page, f"reset of {panel.kind}")

    for panel in (p for p in panels if p.kind == "TrajectoryPanel"):
        panel.node.scroll_into_view_if_needed()
        play = panel.node.locator(".widget-play button").first
        play.click()
        page.wait_for_timeout(1500)
        page.wait_for_function(
            "h => Number(h.getAttribute('aria-valuenow')) > 5", arg=panel.handle("t").element_handle(), timeout=20_000
        )
        play.click()  # the same button pauses
        lab.quiet(page, panel)
        t = lab.kernel(page, f"{panel.ref}.sliders['t'].value")
        assert t > 0.25, f"play: the time slider is at {t} s after 1.5 s"
        shows_the_kernel_values(panel)
        assert_no_log_errors(page, "play")

    # 5. save and reopen: the panels come back as they were, saying how to use them
    page.evaluate("window.jupyterapp.commands.execute('docmanager:save')")
    page.wait_for_function("() => !window.jupyterapp.shell.currentWidget.context.model.dirty", timeout=30_000)
    page.goto("about:blank")
    lab.shutdown_kernels(server)  # another day: a new kernel, the saved widget state
    lab.open_notebook(page, server.url, name)
    offline = page.locator(".kin-panel .kin-offline")
    offline.first.wait_for(state="visible", timeout=30_000)
    text = page.locator(".jp-NotebookPanel").inner_text()
    assert not any(e in text for e in WIDGET_ERRORS), "a widget error after save and reopen"
    assert offline.count() == len(panels) and STATIC_HINT in offline.first.inner_text()
    for k in range(len(panels)):
        restored = page.locator(".kin-panel").nth(k)
        restored.scroll_into_view_if_needed()
        picture = np.asarray(Image.open(io.BytesIO(restored.locator(".jupyter-matplotlib-canvas-div").screenshot())))
        assert (picture[..., :3] < 200).any(axis=-1).sum() > 1000, "a restored panel without its figure"
    page.locator(".kin-panel").first.scroll_into_view_if_needed()
    page.screenshot(path=str(lab.SCREENSHOTS / f"{name}-reopened.png"))
