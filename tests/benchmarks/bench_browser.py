"""The panels in JupyterLab and Chromium, where the student feels them (issue 25's protocol).

For every panel of notebooks 01-05 (Run All first), on the slider a student
moves in it:

* key to paint: 20 key presses x 3 passes, each press made when the page has
  painted nothing for 250 ms and the kernel is idle; the latency is the first
  paint whose drawn data changed (the hash the page keeps of every paint) minus
  the keydown, in the page's clock; beside it the key to the kernel's answer;
* drags of 1 s at 30 and at 60 input events per second on the track: paints per
  input event and per second, the time from the release to the final frame
  (where the page previews: the previewed layer's final frame; the kernel's last
  frame beside it), and whether page and kernel end on the value let go;
* turning a 3-D view with a mouse drag (paced at 30 moves/s) and zooming it with
  the wheel: frames per second against the moves the page received, and the
  messages sent to the kernel meanwhile;
* the load average with each figure.

``KIN_BENCH_BASELINE=<checkout>`` (for instance ``git worktree add /tmp/kin-old
29b6aaf``, the last PNG panels) runs that checkout's notebooks and ``kin`` in a
second JupyterLab beside this one, in the same browser and the same Python
environment, measured interleaved pass by pass with the old probes
(:mod:`tests.browser.lab_png`: ipympl's ``drawImage``), for the ratio of key to
paint. ``KIN_BENCH_NOTEBOOKS=01,05`` limits the notebooks, ``KIN_BENCH_PRESSES``
the presses per pass. Each row prints the issue's target and whether it is met;
the figures are never assertions (the machine is shared).
"""

from __future__ import annotations

import os
import statistics
from contextlib import ExitStack
from pathlib import Path

from tests.browser import lab, lab_png, measure

NOTEBOOKS = [
    "01_forward_kinematics",
    "02_inverse_kinematics",
    "03_trajectories",
    "04_parallel_robot",
    "05_minimum_snap",
]
# the slider a student moves in each kind of panel (default: the first)
SLIDER = {"ArmPanel": "theta2", "MinSnapPanel": "x", "TrajectoryPanel": "t", "ObstaclePanel": "cy"}
PASSES = 3
RATES = (30.0, 60.0)


def load() -> float:
    return os.getloadavg()[0]


def met(ok: bool) -> str:
    return "met" if ok else "NOT met"


def ms(values: list[float]) -> tuple[float, float]:
    """Median and p90 (ms), NaN for none."""
    if not values:
        return float("nan"), float("nan")
    return statistics.median(values), measure.percentile(values, 0.9)


class Session:
    """One notebook open in one page, Run All done, its panels found."""

    def __init__(self, browser, server, name, old=False):
        self.page = lab.new_page(browser)
        self.old = old
        if old:
            self.page.add_init_script(lab_png.PROBE)
        lab.open_notebook(self.page, server.url, name)
        lab.run_all(self.page)
        self.panels = (lab_png if old else lab).find_panels(self.page)

    def close(self):
        self.page.context.close()


def slider_of(panel) -> str:
    return SLIDER.get(panel.kind, panel.names[0])


def keys(session, panel, presses):
    """One pass of key presses: latencies (ms) to the changed paint and to the kernel's, and the load."""
    if session.old:
        got = lab_png.measure_keys(session.page, panel, slider_of(panel), presses)
        return got.times, got.times, got.missed, load()
    got = measure.measure_keys(session.page, panel, slider_of(panel), presses)
    return got.times, got.kernel, got.missed, load()


def measure_notebook(browser, server, baseline, name, presses):
    """Rows for every panel of one notebook."""
    rows = []
    with ExitStack() as stack:
        new = Session(browser, server, name)
        stack.callback(new.close)
        old = None
        if baseline is not None:
            old = Session(browser, baseline, name, old=True)
            stack.callback(old.close)
        for k, panel in enumerate(new.panels):
            then = None
            if old is not None:
                then = next((p for p in old.panels if p.kind == panel.kind and p.index >= k), None)
            rows += measure_panel(new, panel, old, then, name, presses)
    return rows


def measure_panel(new, panel, old, then, name, presses):
    label = f"{panel.kind} ({name[:2]}, {slider_of(panel)})"
    previews = panel.preview is not None
    page = new.page
    # key to paint, interleaved with the baseline pass by pass
    now_t, now_k, missed, loads = [], [], 0, []
    then_t, then_missed = [], 0
    for _ in range(PASSES):
        t, kt, m, la = keys(new, panel, presses)
        now_t += t
        now_k += kt
        missed += m
        loads.append(la)
        if then is not None:
            t, _, m, la = keys(old, then, presses)
            then_t += t
            then_missed += m
            loads.append(la)
    kernel_ms = lab.kernel(page, f"{panel.ref}.last_redraw_ms")
    med, p90 = ms(now_t)
    kmed, kp90 = ms(now_k)
    load_text = f"load {min(loads):.1f}-{max(loads):.1f}"
    miss = f", {missed} missed" if missed else ""
    if previews:
        target, ok = "<= 16 / 16 ms", med <= 16 and p90 <= 16
    else:
        target, ok = "<= 45 / 70 ms", med <= 45 and p90 <= 70
    rows = [
        (
            f"{label} key -> paint",
            f"{med:.1f} / {p90:.1f} ms",
            f"med / p90 of {len(now_t)}; kernel's frame {kmed:.0f} / {kp90:.0f} ms; kernel {kernel_ms:.0f} ms; "
            f"{load_text}{miss}",
            f"{target}: {met(ok)}",
        )
    ]
    if then is not None:
        omed, op90 = ms(then_t)
        ratio = omed / med if med > 0 else float("inf")
        rows.append(
            (
                f"{label} PNG panel key -> frame",
                f"{omed:.0f} / {op90:.0f} ms",
                f"this checkout {ratio:.1f}x faster (medians); {len(then_t)} presses"
                + (f", {then_missed} missed" if then_missed else ""),
                f">= 3x faster: {met(ratio >= 3)}",
            )
        )
    for rate in RATES:
        rows += drag_rows(new, panel, old, then, label, rate, kernel_ms)
    if lab.kernel(page, f"any(v.kind == '3d' for v in {panel.ref}._views)"):
        rows += orbit_rows(new, panel, old, then, label)
    return rows


def drag_rows(new, panel, old, then, label, rate, kernel_ms):
    drag = measure.measure_drag(new.page, panel, slider_of(panel), 1.0, rate)
    la = load()
    compute = lab.kernel(new.page, f"{panel.ref}.last_redraw_ms")
    end = "ends on the value let go" if drag.final_ok else "STALE END"
    achieved = f"{drag.inputs} inputs in {drag.seconds:.2f} s"
    if panel.preview:
        target, ok = ">= 0.9 paint per input", drag.per_input >= 0.9
        rtarget, rok = "0 ms (one frame)", drag.release_to_final <= 16
    else:
        target, ok = ">= 15 paints/s", drag.per_second >= 15
        rtarget, rok = f"<= 150 + {compute:.0f} ms", drag.release_to_final <= 150 + compute
    rows = [
        (
            f"{label} drag {rate:.0f}/s",
            f"{drag.per_input:.2f}/input {drag.per_second:.1f}/s",
            f"{drag.paints} paints ({drag.answers} the kernel's), {achieved}; load {la:.1f}",
            f"{target}: {met(ok)}",
        ),
        (
            f"{label} drag {rate:.0f}/s release -> final",
            f"{drag.release_to_final:.1f} ms",
            f"kernel's last frame {drag.release_to_last:.0f} ms; {end}",
            f"{rtarget}: {met(rok)}",
        ),
    ]
    if then is not None:
        was = lab_png.measure_drag(old.page, then, slider_of(then), seconds=1.0, rate_hz=rate)
        rows.append(
            (
                f"{label} PNG panel drag {rate:.0f}/s",
                f"{was.fps:.1f} frames/s",
                f"release -> final {was.release_to_final:.0f} ms; load {load():.1f}",
                "",
            )
        )
    return rows


def orbit_rows(new, panel, old, then, label):
    orbit = measure.measure_orbit(new.page, panel, seconds=1.0, rate_hz=30.0)
    ok = orbit.paints >= 0.9 * orbit.moves and orbit.comm == 0 and orbit.sent == 0
    rows = [
        (
            f"{label} orbit",
            f"{orbit.fps:.1f} frames/s",
            f"{orbit.moves} moves ({orbit.input_rate:.0f}/s), {orbit.comm} kernel messages, "
            f"{orbit.zoom_paints} paints for 5 wheel steps; load {load():.1f}",
            f"input rate, 0 messages: {met(ok)}",
        )
    ]
    if then is not None:
        rows.append(png_orbit(old, then, label))
    return rows


def png_orbit(old, panel, label):
    """The PNG panel turned by the same mouse drag: frames it painted and the messages it sent the kernel."""
    page = old.page
    panel.node.scroll_into_view_if_needed()
    lab_png.quiet(page, panel)
    n0, c0, m0 = len(panel.frames()), page.kin_watch.comm, page.evaluate("window.__kinMoves")
    seconds, _ = measure.drag_mouse(page, panel.canvas().bounding_box(), 1.0, 30.0)
    moves = page.evaluate("window.__kinMoves") - m0
    comm = page.kin_watch.comm - c0
    lab_png.quiet(page, panel)
    frames = len(panel.frames()) - n0
    return (
        f"{label} PNG panel orbit",
        f"{frames / seconds:.1f} frames/s",
        f"{moves} moves, {comm} kernel messages (frames until quiet); load {load():.1f}",
        "",
    )


def run():
    path = lab.chromium_path()
    if not path.exists():
        return [("browser panels", "skipped", f"no Chromium at {path}", "set KIN_CHROMIUM")]
    baseline = os.environ.get("KIN_BENCH_BASELINE")
    chosen = os.environ.get("KIN_BENCH_NOTEBOOKS")
    presses = int(os.environ.get("KIN_BENCH_PRESSES", "20"))
    notebooks = [n for n in NOTEBOOKS if not chosen or n[:2] in chosen.split(",")]
    rows = [
        (
            "browser: this checkout" + (f" and the PNG panels of {baseline}" if baseline else ""),
            f"load {load():.1f}",
            f"{os.cpu_count()} cores; 1440 x 900, headless; {PASSES} x {presses} presses",
            "",
        )
    ]
    with ExitStack() as stack:
        server = stack.enter_context(lab.LabServer())
        old = None
        if baseline:
            old = stack.enter_context(lab.LabServer(notebooks=Path(baseline) / "notebooks", python_path=baseline))
        browser = stack.enter_context(lab.chromium())
        for name in notebooks:
            rows += measure_notebook(browser, server, old, name, presses)
    rows.append(("browser: at the end", f"load {load():.1f}", "", ""))
    return rows
