"""The panels in JupyterLab and Chromium, where the student feels them (issues 15, 16).

For every panel of every notebook (Run All first): the time from a key press
on a slider handle to the next frame the panel's canvas paints (20 presses,
median and p90), the frames per second painted during a 2 s continuous mouse
drag of the handle, and the time from the release to the last frame, beside
the kernel's own ``last_redraw_ms``. Figures, never assertions: the machine
is shared. ``make bench-browser`` runs only this; ``make bench`` includes it.

``KIN_BENCH_BASELINE=/path/to/a/checkout`` measures that checkout's ``kin``
and notebooks instead (``git archive <rev> | tar -x -C /path`` makes one), so
a change can be compared with what came before in the same conditions.
``KIN_BENCH_NOTEBOOKS=01,05`` limits the notebooks.
"""

import os
from pathlib import Path

from tests.browser import lab

NOTEBOOKS = [
    "01_forward_kinematics",
    "02_inverse_kinematics",
    "03_trajectories",
    "04_parallel_robot",
    "05_minimum_snap",
]
# the slider a student drags in each kind of panel (default: the first)
SLIDER = {"MinSnapPanel": "x", "TrajectoryPanel": "t", "ObstaclePanel": "cy"}
PRESSES = 20


def measure(browser, server, name):
    """Rows for every panel of one notebook."""
    context = browser.new_context(viewport=lab.VIEWPORT)
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.add_init_script(lab.PROBE)
    rows = []
    try:
        lab.open_notebook(page, server.url, name)
        lab.run_all(page)
        for panel in lab.find_panels(page):
            rows += measure_panel(page, panel, f"{panel.kind} ({name[:2]}, {SLIDER.get(panel.kind, panel.names[0])})")
            if panel.kind == "MinSnapPanel" and lab.kernel(page, f"{panel.ref}.allocation.value") != "equal":
                lab.kernel_run(page, f"{panel.ref}.allocation.value = 'equal'")  # what the notebook left: optimal
                rows += measure_panel(page, panel, f"{panel.kind} ({name[:2]}, x, equal times)")
    finally:
        context.close()
    return rows


def measure_panel(page, panel, label):
    """Key presses, a drag and its release, on the slider a student moves in this kind of panel."""
    slider = SLIDER.get(panel.kind, panel.names[0])
    keys = lab.measure_keys(page, panel, slider, PRESSES)
    kernel_ms = lab.kernel(page, f"{panel.ref}.last_redraw_ms")
    drag = lab.measure_drag(page, panel, slider)
    missed = f", {keys.missed} missed" if keys.missed else ""
    end = "ends on the handle" if drag.final_ok else "STALE END"
    return [
        (
            f"{label} key -> frame",
            f"{keys.median:.0f} / {keys.p90:.0f} ms",
            f"med / p90; kernel {kernel_ms:.0f} ms{missed}",
            "<= 100 / 150 ms",
        ),
        (f"{label} drag", f"{drag.fps:.1f} fps", f"{drag.frames} frames in {drag.seconds:.1f} s", ">= 15 fps"),
        (
            f"{label} release -> final frame",
            f"{drag.release_to_final:.0f} ms",
            f"{drag.after} frames after; {end}",
            "<= 150 ms",
        ),
    ]


def run():
    path = lab.chromium_path()
    if not path.exists():
        return [("browser panels", "skipped", f"no Chromium at {path}", "set KIN_CHROMIUM")]
    baseline = os.environ.get("KIN_BENCH_BASELINE")
    chosen = os.environ.get("KIN_BENCH_NOTEBOOKS")
    notebooks = [n for n in NOTEBOOKS if not chosen or n[:2] in chosen.split(",")]
    source = Path(baseline) / "notebooks" if baseline else None
    load = os.getloadavg()[0]
    rows = [
        (
            "browser: " + (f"baseline {baseline}" if baseline else "this checkout"),
            f"load {load:.1f}",
            f"{os.cpu_count()} cores; 1440 x 900, headless",
            "",
        )
    ]
    with lab.LabServer(notebooks=source, python_path=baseline) as server, lab.chromium() as browser:
        for name in notebooks:
            rows += measure(browser, server, name)
    return rows
