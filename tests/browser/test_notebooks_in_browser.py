"""Every notebook in JupyterLab, as a student meets it: opened fresh, Run All, sliders, a busy kernel, save and reopen.

The panels are drawn in the page (``kin/widgets``, ``js/src``). Each notebook is
opened as committed (``make notebooks`` saves its outputs; nbval checks them and
tests/test_notebook_saved_state.py that their saved panels carry this
checkout's bundle, so nothing is run twice here), then:

1. opened fresh (untrusted, as after a clone): each panel is its static picture
   (HTML with an SVG) with the line "run this cell (or Run All) to use the
   sliders", and no widget error;
2. Run All: no error output, nothing in JupyterLab's log console, and every
   panel free of errors with the page showing the values the kernel holds;
3. laid out for 1440 x 900: no horizontal scrolling, tracks of >= 250 px, no
   clipped label; screenshots in ``build/screenshots/``;
4. a slider moved with the keyboard changes the drawn data and the kernel's
   value; where the page previews (the arm's chain from the printed FK, the
   arm reaching a target from the printed IK, the 3-RRR legs, a min-snap
   waypoint's move, a trajectory's samples, the obstacle's sphere) the preview
   drawn before the kernel answers is the kernel's answer (to 1e-9 mm), and
   the page's FK equals the kernel's to 1e-9 mm at several joint angles; the
   3-D views turn (drag) and zoom (wheel) with no message to the kernel; the
   toggles change the figure; a value typed into a box that cannot be reached
   shows the panel's message;
   reset brings back the first values and view; play advances the time;
5. a busy kernel (a long cell computing in C): the waiting mark shows, the key
   presses made meanwhile reach the kernel as at most two messages, and the
   last value wins;
6. saved, kernel stopped, reopened: each panel comes back drawing its last
   state from the saved widget state, with the waiting mark and the line saying
   to run the cell, and no "model not found".

Throughout, JupyterLab's log console, the browser's console and the page hold
no error.
"""

import math
import re
from dataclasses import dataclass

import numpy as np
import pytest

from kin.widgets import STATIC_HINT

from . import lab, measure


@dataclass(frozen=True)
class Expect:
    kinds: tuple[str, ...]  # panels the notebook must have, in order (others may be between them)
    bad: tuple[str, str, str, str]  # (panel kind, slider, value typed into its box, text of the message)


NOTEBOOKS = {
    "01_forward_kinematics": Expect(("ArmPanel",), ("ArmPanel", "theta2", "-45", "Outside the joint ranges")),
    "02_inverse_kinematics": Expect(("ArmPanel", "IKPanel"), ("IKPanel", "x", "750", "Unreachable")),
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

# the slider a test moves in each kind of panel (default: the first)
SLIDER = {"TrajectoryPanel": "t", "ObstaclePanel": "cy", "MinSnapPanel": "x"}

WIDGET_REPR = re.compile(r"(FloatSlider|IntSlider|Dropdown)\(value=|[VH]Box\(children=")
WIDGET_ERRORS = ("Error displaying widget", "model not found", "Loading widget...")

# Layout facts of one panel, measured in the page.
LAYOUT = """root => {
  const area = root.closest('.jp-OutputArea-output') || root;
  const clipped = [...root.querySelectorAll('.kin-label, button, select')]
    .filter(e => e.offsetParent !== null && e.scrollWidth > e.clientWidth + 1).map(e => e.textContent.trim());
  const tracks = [...root.querySelectorAll('input.kin-track')].map(e => e.getBoundingClientRect().width);
  const canvases = [...root.querySelectorAll('canvas.kin-canvas')].map(c => c.getBoundingClientRect().width);
  return {scroll: area.scrollWidth - area.clientWidth, right: root.getBoundingClientRect().right,
          viewport: window.innerWidth, clipped, tracks, canvases};
}"""


# The width of a static panel's picture as drawn: an inline SVG, or an SVG image (as an untrusted notebook
# keeps it: JupyterLab's sanitizer removes inline SVG from untrusted HTML); 0 if there is none.
STATIC_PICTURE = """node => {
  const svg = node.querySelector('svg'), img = node.querySelector("img[src^='data:image/svg+xml']");
  if (svg) { return svg.getBoundingClientRect().width; }
  return img && img.complete ? img.naturalWidth && img.getBoundingClientRect().width : 0;
}"""


def assert_no_errors(page, what):
    errors = lab.log_errors(page) + [{"level": "page", "text": e} for e in page.kin_watch.errors]
    assert not errors, f"after {what}, errors in JupyterLab's log console or the page: {errors}"


def notebook_text(page):
    return page.locator(".jp-NotebookPanel").inner_text()


def shows_the_kernel_values(panel):
    """The page's values, boxes and tracks show what the kernel holds, for every slider of the panel."""
    kernel = lab.kernel(panel.page, f"{{k: [s.value, s.step] for k, s in {panel.ref}.sliders.items()}}")
    page_values = panel.values()
    for name, (value, step) in kernel.items():
        assert page_values[name] == pytest.approx(value, abs=1e-9), (
            f"{panel.kind}.{name}: the page holds {page_values[name]}, the kernel {value}"
        )
        box = float(panel.box(name).input_value())
        track = float(panel.track(name).input_value())
        assert box == pytest.approx(value, abs=0.01), (
            f"{panel.kind}.{name}: the box shows {box}, the kernel has {value}"
        )
        assert abs(track - value) <= step / 2 + 1e-9, f"{panel.kind}.{name}: the track shows {track}, kernel {value}"


def wait_for_paint(page, panel, before, timeout_ms=20_000):
    """Wait for a paint after the ``before``-th, then for a quiet page and an idle kernel."""
    page.wait_for_function(
        "([root, n]) => window.__kinRecordOf(root).t.length > n",
        arg=[panel.node.element_handle(), before],
        timeout=timeout_ms,
        polling=100,
    )
    lab.quiet(page, panel)


def plan_keys(page, panel, name, times):
    """The key that moves slider ``name`` up (or down, where up leaves the range) ``times`` presses and back,
    the kernel's value now, and the move the presses make: each press a step (ten for a page key) from where
    the track is, put on the track's grid of steps from its lower end, as a range input does."""
    step, value, lo, hi = lab.kernel(page, f"[(s := {panel.ref}.sliders[{name!r}]).step, s.value, s.min, s.max]")
    up, down = measure.KEYS.get(name, ("ArrowRight", "ArrowLeft"))
    per = 10 if name in measure.KEYS else 1
    way = measure.direction(panel, name, per * times)
    v = value
    for _ in range(times):
        v = min(max(v + way * per * step, lo), hi)
        v = lo + math.floor((v - lo) / step + 0.5) * step
    return (up if way > 0 else down), value, v - value


def press(page, panel, name, times):
    """Press the key that moves slider ``name`` ``times`` times; returns the kernel's value before and the move."""
    key, value, moved = plan_keys(page, panel, name, times)
    panel.track(name).focus()
    for _ in range(times):
        page.keyboard.press(key)
    return value, moved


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
    opened_fresh(page, server, name, expect)
    panels = run_all(page, name, expect)
    layout(page, name, panels)
    for panel in panels:
        keyboard(page, panel)
        if panel.preview == "linear":  # exact with equal segment times (optimal: the drag's proportions)
            allocation = lab.kernel(page, f"{panel.ref}.allocation.value")
            lab.in_kernel(page, f"{panel.ref}.allocation.value = 'equal'")
            preview_is_the_kernels(page, panel)
            lab.in_kernel(page, f"{panel.ref}.allocation.value = {allocation!r}")
        elif panel.preview:
            preview_is_the_kernels(page, panel)
        if panel.preview == "fk":
            page_fk_is_the_kernels(page, panel, panels)
        if lab.kernel(page, f"any(v.kind == '3d' for v in {panel.ref}._views)"):
            orbit_and_zoom(page, panel)
        toggles(page, panel)
    bad_value(page, panels, expect)
    for panel in (p for p in panels if p.kind == "MinSnapPanel"):
        same_waypoint(page, panel, panels)
    for panel in panels:
        reset(page, panel, panels)
    for panel in (p for p in panels if p.kind == "TrajectoryPanel"):
        play(page, panel)
    busy_kernel(page, panels[-1])
    save_and_reopen(page, server, name, panels)


def opened_fresh(page, server, name, expect):
    """1. Opened fresh: the static pictures with the hint, no widget error."""
    lab.open_notebook(page, server.url, name)
    assert not any(e in notebook_text(page) for e in WIDGET_ERRORS), "a widget error in a freshly opened notebook"
    statics = page.locator(".kin-static")
    assert statics.count() >= len(expect.kinds), f"{statics.count()} static pictures, expected {len(expect.kinds)}"
    for k in range(statics.count()):
        static = statics.nth(k)
        assert static.locator(".kin-hint").is_visible() and STATIC_HINT in static.locator(".kin-hint").inner_text()
        shown = static.evaluate(STATIC_PICTURE)
        assert shown >= 200, f"a static panel without its SVG picture (drawn {shown} px wide)"
    statics.first.scroll_into_view_if_needed()
    page.screenshot(path=str(lab.SCREENSHOTS / f"{name}-fresh.png"))
    assert_no_errors(page, "opening the notebook")


def run_all(page, name, expect):
    """2. Run All: no errors; every panel without an error, the page showing the kernel's values."""
    lab.run_all(page)
    page.wait_for_timeout(1000)  # what the page sends back after Run All would arrive by now
    lab.wait_idle(page)
    text = notebook_text(page)
    assert not any(e in text for e in WIDGET_ERRORS) and "Traceback" not in text
    assert not WIDGET_REPR.search(text), f"widget repr text visible: {WIDGET_REPR.search(text).group(0)}"
    assert page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").count() == 0
    assert_no_errors(page, "Run All")
    panels = lab.find_panels(page)
    kinds = iter(p.kind for p in panels)
    assert all(kind in kinds for kind in expect.kinds), f"panels {[p.kind for p in panels]}, expected {expect.kinds}"
    for panel in panels:
        assert lab.kernel(page, f"{panel.ref}.error") is None, f"{panel.kind} opens in an error state"
        assert panel.stats()["paints"] >= 1 and not panel.waiting(), f"{panel.kind}: not drawn, or waiting"
        shows_the_kernel_values(panel)
    return panels


def layout(page, name, panels):
    """3. Layout at 1440 x 900, and screenshots."""
    for k, panel in enumerate(panels):
        panel.node.scroll_into_view_if_needed()
        facts = panel.node.evaluate(LAYOUT)
        assert facts["scroll"] <= 0 and facts["right"] <= facts["viewport"], f"{panel.kind} scrolls sideways: {facts}"
        assert min(facts["tracks"]) >= 250, f"{panel.kind}: slider tracks of {facts['tracks']} px"
        assert not facts["clipped"], f"{panel.kind}: clipped labels {facts['clipped']}"
        assert min(facts["canvases"]) >= 500, f"{panel.kind}: canvases of {facts['canvases']} px"
        panel.node.screenshot(path=str(lab.SCREENSHOTS / f"{name}-{k}-{panel.kind}.png"))


def keyboard(page, panel):
    """4. Three key presses on the track: the drawn data and the kernel's value change."""
    panel.node.scroll_into_view_if_needed()
    slider = SLIDER.get(panel.kind, panel.names[0])
    lab.quiet(page, panel)
    hash0, n0 = panel.stats()["hash"], panel.count()
    value, moved = press(page, panel, slider, 3)
    wait_for_paint(page, panel, n0)
    after = lab.kernel(page, f"{panel.ref}.sliders[{slider!r}].value")
    assert after == pytest.approx(value + moved, abs=1e-6), f"{panel.kind}: 3 presses took {slider} {value} -> {after}"
    assert panel.stats()["hash"] != hash0, f"{panel.kind}: the drawn data did not change"
    shows_the_kernel_values(panel)
    assert_no_errors(page, f"keys on {panel.kind}.{slider}")


# Press a key on a track inside the page and read the previewed layer at once, before any answer of the kernel.
PREVIEW_NOW = """(root, [k, key, name]) => {
  const track = root.querySelectorAll('input.kin-track')[k], stats = root.kin.stats;
  const replies = stats.replies, before = Array.from(root.kin.layer(name).pts);
  track.dispatchEvent(new KeyboardEvent('keydown', {key, bubbles: true, cancelable: true}));
  return {before, drawn: Array.from(root.kin.layer(name).pts), replies: stats.replies - replies};
}"""


def as_floats(values):
    return np.array([math.nan if v is None else v for v in values], float)


def preview_is_the_kernels(page, panel):
    """4. What the page draws at once on a key press is what the kernel then sends (1e-9 mm)."""
    slider = {"fk": "theta2", "ik": "x", "legs": "alpha", "linear": "x", "samples": "t", "sphere": "cy"}[panel.preview]
    layer = lab.PREVIEW_LAYER[panel.preview]
    per = 10 if slider in measure.KEYS else 1
    up, down = measure.KEYS.get(slider, ("ArrowRight", "ArrowLeft"))
    key = up if measure.direction(panel, slider, per) > 0 else down
    lab.quiet(page, panel)
    n0 = panel.count()
    got = panel.node.evaluate(PREVIEW_NOW, [panel.names.index(slider), key, layer])
    assert got["replies"] == 0, "the kernel answered inside the key press: no preview was measured"
    drawn, before = as_floats(got["drawn"]), as_floats(got["before"])
    assert drawn.shape != before.shape or not np.array_equal(drawn, before, equal_nan=True), (
        f"{panel.kind}: the page did not preview {layer!r} (the kernel's answer alone would move it)"
    )
    wait_for_paint(page, panel, n0)
    kernel = as_floats(lab.kernel(page, f"{panel.ref}.layer({layer!r}).ravel().tolist()"))
    assert drawn.shape == kernel.shape, (
        f"{panel.kind}: the page previewed {drawn.shape}, the kernel sent {kernel.shape}"
    )
    np.testing.assert_allclose(drawn, kernel, rtol=0, atol=1e-9, equal_nan=True, err_msg=f"{panel.kind}: {layer}")
    assert_no_errors(page, f"the preview of {panel.kind}")


def page_fk_is_the_kernels(page, panel, panels):
    """4. The page's FK (printed by sympy) against the kernel's chain and frames, at several joint angles."""
    rng = np.random.default_rng(25)
    lows, highs = np.array([0, -90, -180, -180, -180]), np.array([360, 270, 180, 180, 180])
    for q_deg in [[0, 90, 0, 0, 0], [0, 0, 0, 0, 0], *rng.uniform(lows, highs, (4, 5)).round(6).tolist()]:
        sets = "\n    ".join(f"{panel.ref}.sliders['theta{i}'].value = {v!r}" for i, v in enumerate(q_deg, 1))
        lab.in_kernel(page, f"with {panel.ref}.hold():\n    {sets}")
        shown = [panel.values()[f"theta{i}"] for i in range(1, 6)]
        assert shown == pytest.approx(q_deg, abs=1e-12), f"the page holds {shown} after the kernel set {q_deg}"
        q = np.radians(q_deg).tolist()
        fk = panel.js("root.kin.fkChain(arg)", q)
        kernel = lab.kernel(
            page, f"[{panel.ref}.layer(n).ravel().tolist() for n in ('arm', 'frame x', 'frame y', 'frame z')]"
        )
        for got, want, what in zip([fk["chain"], *fk["axes"]], kernel, ("chain", "x axes", "y axes", "z axes")):
            np.testing.assert_allclose(
                as_floats(got), as_floats(want), rtol=0, atol=1e-9, equal_nan=True, err_msg=f"{what} at {q_deg} deg"
            )


def orbit_and_zoom(page, panel):
    """4. Turning and zooming the 3-D view: the picture changes, and the kernel hears nothing."""
    orbit = measure.measure_orbit(page, panel, seconds=0.6)
    assert orbit.turned and orbit.zoomed, f"{panel.kind}: turning or zooming left the picture: {orbit}"
    assert orbit.paints >= 1 and orbit.zoom_paints >= 1, f"{panel.kind}: {orbit}"
    assert orbit.sent == 0 and orbit.comm == 0, f"{panel.kind}: turning sent the kernel messages: {orbit}"
    assert_no_errors(page, f"turning and zooming {panel.kind}")


def toggles(page, panel):
    """4. The choice buttons change the figure and say what they show."""
    for label, said in TOGGLES.get(panel.kind, ()):
        panel.node.scroll_into_view_if_needed()
        lab.quiet(page, panel)
        before, n0 = panel.picture(), panel.count()
        panel.node.locator("button.kin-toggle, .kin-toggles button", has_text=label).first.click()
        wait_for_paint(page, panel, n0)
        panel.node.locator(".kin-message").filter(has_text=said).wait_for(timeout=20_000)
        assert panel.picture() != before, f"{panel.kind}: '{label}' left the figure as it was"
        assert_no_errors(page, f"clicking {label!r} on {panel.kind}")


def bad_value(page, panels, expect):
    """4. A value typed into a box that the maths refuses: the panel says why, in its message."""
    kind, slider, typed, friendly = expect.bad
    panel = next(p for p in panels if p.kind == kind)
    panel.node.scroll_into_view_if_needed()
    box = panel.box(slider)
    box.fill(typed)
    box.press("Enter")
    message = panel.node.locator("pre.kin-message.kin-error").filter(has_text=friendly)
    message.wait_for(timeout=20_000)
    assert lab.kernel(page, f"{panel.ref}.sliders[{slider!r}].value") == float(typed)
    assert "Traceback" not in notebook_text(page)
    assert_no_errors(page, f"typing {typed} into {kind}.{slider}")


def same_waypoint(page, panel, panels):
    """4. K2 put on K1 with distance-proportional times: the panel's message."""
    panel.node.scroll_into_view_if_needed()
    lab.in_kernel(
        page,
        f"""
with {panel.ref}.hold():
    for _k, _v in zip('xyz', {panel.ref}.waypoints[{panel.ref}.moving - 1]):
        {panel.ref}.sliders[_k].value = float(_v)""",
    )
    panel.node.locator(".kin-toggles button", has_text="distance").click()
    panel.node.locator("pre.kin-message.kin-error").filter(has_text="No trajectory").wait_for(timeout=20_000)
    assert lab.kernel(page, f"{panel.ref}.error").startswith("No trajectory")
    assert "Traceback" not in notebook_text(page)
    assert_no_errors(page, "K2 onto K1 with distance times")


# Click reset and read the pictures at once: the page puts its 3-D views back before the kernel answers.
RESET_NOW = """root => {
  [...root.querySelectorAll('button.kin-button')].find(b => b.textContent === 'reset').click();
  return [...root.querySelectorAll('canvas.kin-canvas')].map(c => c.toDataURL()).join(' ');
}"""


def reset(page, panel, panels):
    """4. Reset: the first values in kernel and page, and (in a 3-D view) the first camera, at once."""
    panel.node.scroll_into_view_if_needed()
    panel.node.locator("button.kin-button", has_text="reset").click()
    lab.settle(page)
    first = lab.kernel(page, f"{panel.ref}.first")
    page.wait_for_function(
        "([root, first]) => Object.entries(first).every(([k, v]) => root.kin.values()[k] === v)",
        arg=[panel.node.element_handle(), first],
        timeout=20_000,
    )
    state = lab.kernel(page, f"{panel.ref}.state()")
    assert state == first, f"{panel.kind}: reset left {state}, the first values are {first}"
    shows_the_kernel_values(panel)
    if lab.kernel(page, f"any(v.kind == '3d' for v in {panel.ref}._views)"):
        lab.quiet(page, panel)
        picture = panel.picture()
        measure.drag_mouse(page, panel.canvas().bounding_box(), 0.3, 30.0)
        assert panel.picture() != picture, f"{panel.kind}: the drag did not turn the view"
        assert panel.node.evaluate(RESET_NOW) == picture, f"{panel.kind}: reset kept a turned view"
        lab.settle(page)
    assert_no_errors(page, f"reset of {panel.kind}")


def play(page, panel):
    """4. Play advances the time slider in the page; pause leaves the kernel on the page's time."""
    panel.node.scroll_into_view_if_needed()
    lab.quiet(page, panel)
    hash0 = panel.stats()["hash"]
    button = panel.node.locator("button.kin-button", has_text="play")
    button.click()
    page.wait_for_timeout(1500)
    page.wait_for_function("root => root.kin.values().t > 0.25", arg=panel.node.element_handle(), timeout=20_000)
    panel.node.locator("button.kin-button", has_text="pause").click()
    lab.quiet(page, panel)
    t = lab.kernel(page, f"{panel.ref}.sliders['t'].value")
    assert t > 0.25, f"play: the time slider is at {t} s after 1.5 s"
    assert panel.stats()["hash"] != hash0, "play: the drawn arm did not move"
    shows_the_kernel_values(panel)
    assert_no_errors(page, "play")


def busy_cell(page, seconds):
    """A cell that keeps the kernel from answering for about ``seconds``: a sum in C that holds the GIL.

    (ipykernel 7 handles comm messages while a cell waits, ``time.sleep`` included, so a sleeping cell leaves the
    panels answering; a cell computing in C without releasing the GIL does not.)
    """
    per = lab.kernel(
        page, "(lambda c, t: (sum(range(10**7)), c() - t)[1])(*(lambda c: (c, c()))(__import__('time').perf_counter))"
    )
    return f"sum(range({int(seconds / per * 1e7)}))"


def busy_kernel(page, panel, presses=5):
    """5. Keys pressed while the kernel runs a long cell: the mark shows, moves coalesce, the last one wins."""
    panel.node.scroll_into_view_if_needed()
    slider = SLIDER.get(panel.kind, panel.names[0])
    lab.quiet(page, panel)
    sent0, sets0 = panel.stats()["sent"], page.kin_watch.sets
    key, value, moved = plan_keys(page, panel, slider, presses)  # the kernel will not answer for a while
    lab.kernel_start(page, busy_cell(page, 3.0))
    page.wait_for_timeout(300)  # the cell has started (it holds the GIL: not even its "busy" status comes out)
    panel.track(slider).focus()
    n0, dropped0 = panel.count(), panel.stats()["dropped"]
    for _ in range(presses):
        page.keyboard.press(key)
        page.wait_for_timeout(60)
    t_last = page.evaluate("window.__kinKeys[window.__kinKeys.length - 1]")
    page.wait_for_function(
        "root => getComputedStyle(root.querySelector('.kin-waiting')).display === 'block'",
        arg=panel.node.element_handle(),
        timeout=2500,
    )
    assert STATIC_HINT in panel.node.locator(".kin-waiting").inner_text()
    lab.wait_idle(page, 30_000)
    lab.quiet(page, panel)
    sent, sets = panel.stats()["sent"] - sent0, page.kin_watch.sets - sets0
    assert 1 <= sent <= 2 and 1 <= sets <= 2, f"{presses} presses on a busy kernel sent {sent} ({sets} on the wire)"
    kept = lab.kernel(page, f"{panel.ref}.sliders[{slider!r}].value")
    assert kept == pytest.approx(value + moved, abs=1e-6), f"the kernel kept {kept}, the last press {value + moved}"
    assert not panel.waiting(), "the waiting mark stayed after the kernel answered"
    if panel.preview:  # the answer to the first press comes after the last: it must not take the picture back
        p = panel.paints(n0)
        shown = [h for t, h in zip(p.t, p.layer) if t > t_last]
        assert shown and all(h == p.layer[-1] for h in shown), f"{panel.kind}: a late answer was drawn: {shown}"
        assert panel.stats()["dropped"] > dropped0, f"{panel.kind}: no late answer was dropped"
    shows_the_kernel_values(panel)
    assert_no_errors(page, "keys on a busy kernel")


def save_and_reopen(page, server, name, panels):
    """6. Saved, kernel stopped, reopened: each panel draws its last state from the saved widget state."""
    last = [panel.stats()["hash"] for panel in panels]
    page.evaluate("window.jupyterapp.commands.execute('docmanager:save')")
    page.wait_for_function("() => !window.jupyterapp.shell.currentWidget.context.model.dirty", timeout=30_000)
    page.goto("about:blank")
    lab.shutdown_kernels(server)  # another day: a new kernel, the saved widget state
    lab.open_notebook(page, server.url, name)
    page.wait_for_function(
        "n => [...document.querySelectorAll('.kin-panel-root')].filter(r => r.kin).length >= n",
        arg=len(panels),
        timeout=30_000,
    )
    roots = page.locator(".kin-panel-root")
    assert roots.count() == len(panels), f"{roots.count()} panels after reopening, {len(panels)} saved"
    marks = page.locator(".kin-panel-root .kin-waiting")
    for k in range(len(panels)):
        marks.nth(k).wait_for(state="visible", timeout=10_000)
        assert STATIC_HINT in marks.nth(k).inner_text()
        drawn = roots.nth(k).evaluate("root => [root.kin.stats.paints, root.kin.stats.hash]")
        assert drawn[0] >= 1 and drawn[1] == last[k], f"{panels[k].kind} reopened drawing {drawn}, saved {last[k]}"
    assert not any(e in notebook_text(page) for e in WIDGET_ERRORS), "a widget error after save and reopen"
    roots.first.scroll_into_view_if_needed()
    page.screenshot(path=str(lab.SCREENSHOTS / f"{name}-reopened.png"))
    assert_no_errors(page, "save and reopen")
