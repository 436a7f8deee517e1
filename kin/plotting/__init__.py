"""Matplotlib drawings of the mechanisms for the notebooks' static figures (kept out of the maths modules).

Every drawing object creates its artists once and then only moves them
(``set_data_3d``), so the same object serves a figure and an animation. The
geometry comes from :mod:`kin.shapes`, which the panels drawn in the page
(:mod:`kin.widgets`) share; the panels themselves draw no matplotlib. One file
per subject: :mod:`.arm` (Part I), :mod:`.ik` (Figs. 4-6), :mod:`.parallel`
(Part II), :mod:`.curves` (Part III), :mod:`.animation`, and :mod:`.style`.
"""

from ..shapes import arm_reach_box, sphere_wireframe, velocity_ellipse_points
from .animation import animate_arm, offline_jshtml
from .arm import (
    ArmDrawing,
    arm_axes,
    draw_frame,
    keyframe_arms,
    manipulability_plane,
    workspace_section_view,
    workspace_views,
)
from .curves import segments_view
from .ik import ik_plane_view, ik_top_view
from .parallel import Planar3RRRDrawing, leg_diagram
from .style import LEGEND_PT, line3d

__all__ = [
    "LEGEND_PT",
    "ArmDrawing",
    "Planar3RRRDrawing",
    "animate_arm",
    "arm_axes",
    "arm_reach_box",
    "draw_frame",
    "ik_plane_view",
    "ik_top_view",
    "keyframe_arms",
    "leg_diagram",
    "line3d",
    "manipulability_plane",
    "offline_jshtml",
    "segments_view",
    "sphere_wireframe",
    "velocity_ellipse_points",
    "workspace_section_view",
    "workspace_views",
]
