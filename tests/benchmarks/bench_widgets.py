"""Redraw time of the slider panels (render included): target under about 100 ms."""

from kin.lynx import Lynxmotion
from kin.widgets import ArmPanel, IKPanel


def run():
    arm = Lynxmotion()
    rows = []
    for panel in (ArmPanel(arm), IKPanel(arm)):
        rows.append((f"{type(panel).__name__} redraw + render", f"{panel.time_redraw():.0f} ms", "", "< ~100 ms"))
    return rows
