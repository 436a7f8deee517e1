"""What one slider move costs each panel in the kernel, and where it goes (issue 15).

For every panel: the median wall time of a move from the browser (the fast
update and the repaint of the moving artists, with the PNG of the changed
pixels that ipympl sends) and of the full update with a full draw; then, with
cProfile over the same moves, the share spent inside kin's maths (the calls
the panel and its drawings make), in the repaint (blit: restore, paint,
diff, PNG) and in everything else (the panel's own Python, ipywidgets).
The browser's side is in ``bench_browser``.
"""

import cProfile
import pstats
import time
from pathlib import Path

import numpy as np

from kin.lynx import Lynxmotion
from kin.parallel import Planar3RRR
from kin.report import TABLE2
from kin.trajectory import free_motion, keyframe_joints
from kin.widgets import ArmPanel, IKPanel, MinSnapPanel, ObstaclePanel, ParallelPanel, TrajectoryPanel

MATHS = {
    f"{name}.py"
    for name in ("lynx", "parallel", "trajectory", "obstacles", "minsnap", "ppoly", "mdh", "angles", "_check", "errors")
}
CALLERS = {"widgets.py", "plotting.py"}
SLIDER = {"MinSnapPanel": "x", "TrajectoryPanel": "t", "ObstaclePanel": "cy"}
MOVES = 30


def panels():
    arm, arm0 = Lynxmotion(), Lynxmotion(L3=0.0)
    return [
        ArmPanel(arm),
        IKPanel(arm),
        ParallelPanel(Planar3RRR()),
        TrajectoryPanel(arm0, {"free": free_motion(arm0, keyframe_joints(arm0, TABLE2))}),
        ObstaclePanel(arm0, TABLE2[0], [500, 0, 100, 0, 0]),
        MinSnapPanel(TABLE2[:, :3], arm=arm0),
    ]


def as_in_a_browser(panel):
    """Paint and encode as if a browser were watching (the send itself goes nowhere)."""
    panel._front_end = lambda: True
    panel.canvas.syncing_data_url = False
    panel.canvas.draw()


def move(panel, slider, k):
    """One move from the browser: a step of the track, drawn as the kernel draws it (fast update, repaint)."""
    step = 1 if (k // 10) % 2 == 0 else -1
    panel._browser = True
    with panel.hold():
        slider.user = True
        slider.set_trait("value", slider._clamp({"value": slider.value + step * slider.step}))
        slider.user = False
        panel._dirty = False
    panel._run(settle=not panel.deferred)
    panel._browser = False


def split(panel, slider):
    """Seconds in kin's maths (called from the panel's code), in the repaint, and in total, over MOVES moves."""
    profile = cProfile.Profile()
    profile.enable()
    for k in range(MOVES):
        move(panel, slider, k)
    profile.disable()
    stats = pstats.Stats(profile).stats
    maths = repaint = total = 0.0
    for (path, _line, name), (_cc, _nc, _tt, ct, callers) in stats.items():
        file = Path(path).name
        if file in MATHS:
            maths += sum(c[3] for (cpath, _, _), c in callers.items() if Path(cpath).name in CALLERS)
        if file == "plotting.py" and name == "blit":
            repaint += ct
        if file == "widgets.py" and name == "_run":
            total += ct
    return maths, repaint, total


def run():
    rows = []
    for panel in panels():
        kind = type(panel).__name__
        slider = panel.sliders[SLIDER.get(kind, next(iter(panel.sliders)))]
        as_in_a_browser(panel)
        times = []
        for k in range(MOVES):
            start = time.perf_counter()
            move(panel, slider, k)
            times.append(time.perf_counter() - start)
        fast = 1e3 * float(np.median(times))
        full = panel.time_redraw(5, full=True)
        maths, repaint, total = split(panel, slider)
        share = (
            f"kin {100 * maths / total:.0f}%, repaint {100 * repaint / total:.0f}%, other "
            f"{100 * (total - maths - repaint) / total:.0f}%"
        )
        rows.append((f"{kind} move from the browser (kernel)", f"{fast:.1f} ms", share, "< ~100 ms (with the browser)"))
        rows.append((f"{kind} full update + full draw", f"{full:.0f} ms", "on release, from code, new view", ""))
    return rows
