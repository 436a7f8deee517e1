"""What one slider move costs each panel in the kernel, and where it goes (issues 15, 25).

For every panel: the median wall time of a move as the page sends it (the
'set' message handled: the update with kin, the scene, the sync of the
traits with their binary buffers), and of a move still being dragged where the
panel has a fast update for it; beside it :meth:`kin.widgets.Panel.time_redraw`
(the update and the scene alone, in the same process: the sync's share is the
difference) and the bytes of geometry one answer carries. The page's side is
in ``bench_browser``.
"""

import time

import numpy as np

from kin.lynx import Lynxmotion
from kin.parallel import Planar3RRR
from kin.report import TABLE2
from kin.trajectory import free_motion, keyframe_joints
from kin.widgets import ArmPanel, IKPanel, MinSnapPanel, ObstaclePanel, ParallelPanel, TrajectoryPanel

SLIDER = {"ArmPanel": "theta2", "MinSnapPanel": "x", "TrajectoryPanel": "t", "ObstaclePanel": "cy"}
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


def moves(panel, name, final):
    """Median ms of MOVES 'set' messages, one step of slider ``name`` each (ten out, ten back, ...)."""
    slider = panel.sliders[name]
    start_value, times = slider.value, []
    for k in range(MOVES):
        step = 1 if (k // 10) % 2 == 0 else -1
        value = min(max(slider.value + step * slider.step, slider.min), slider.max)
        message = {"kind": "set", "seq": panel._seq + 1, "values": {name: value}, "final": final}
        start = time.perf_counter()
        panel._on_msg(panel, message, [])
        times.append(time.perf_counter() - start)
    slider.value = start_value
    return 1e3 * float(np.median(times))


def geometry_bytes(panel):
    return sum(np.asarray(layer.points).nbytes for view in panel._views for layer in view.layers)


def run():
    rows = []
    for panel in panels():
        kind = type(panel).__name__
        name = SLIDER.get(kind, next(iter(panel.sliders)))
        move = moves(panel, name, final=True)
        redraw = panel.time_redraw(10)
        sync = max(move - redraw, 0.0)
        rows.append(
            (
                f"{kind} move from the page ({name}, kernel)",
                f"{move:.1f} ms",
                f"update + scene {redraw:.1f} ms, sync {100 * sync / move:.0f}%; {geometry_bytes(panel) / 1e3:.1f} kB",
                "<= 45 ms key to paint, round trip included",
            )
        )
        if panel.fast_while_dragging:
            fast = moves(panel, name, final=False)
            rows.append(
                (
                    f"{kind} move while dragging (kernel)",
                    f"{fast:.1f} ms",
                    f"{move / fast:.1f}x faster than on release",
                    ">= 15 frames/s while dragging",
                )
            )
        if panel.error:
            rows.append((f"{kind} ended in an error", "", panel.error[:60], ""))
    return rows
