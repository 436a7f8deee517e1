"""Redraw time of every slider panel (render included): target under about 100 ms."""

from kin.lynx import Lynxmotion
from kin.parallel import Planar3RRR
from kin.report import TABLE2
from kin.trajectory import free_motion, keyframe_joints
from kin.widgets import ArmPanel, IKPanel, MinSnapPanel, ObstaclePanel, ParallelPanel, TrajectoryPanel


def run():
    arm, arm0 = Lynxmotion(), Lynxmotion(L3=0.0)
    panels = [ArmPanel(arm), IKPanel(arm), ParallelPanel(Planar3RRR()),
              TrajectoryPanel(arm0, {"free": free_motion(arm0, keyframe_joints(arm0, TABLE2))}),
              ObstaclePanel(arm0, TABLE2[0], [500, 0, 100, 0, 0]), MinSnapPanel(TABLE2[:, :3], arm=arm0)]
    return [(f"{type(p).__name__} redraw + render", f"{p.time_redraw():.0f} ms", "", "< ~100 ms") for p in panels]
