"""Slider panels for the notebooks, drawn in the page: one line to build, and they never raise.

The kernel computes with :mod:`kin` and sends geometry; the page (an anywidget,
``static/panel.js``, bundled from ``js/src`` by ``make js``) draws it, turns and
zooms the 3-D views by itself, and previews what it can compute at once (the
arm's chain from the FK printed by sympy, the arm reaching a target from the
IK printed the same way, the 3-RRR legs, a min-snap waypoint's move, a
trajectory's samples, a sphere).
Angles are in degrees on the slider labels only; everything passed to
:mod:`kin` is in radians and millimetres.

One file per panel: :mod:`.arm` (:class:`ArmPanel`), :mod:`.ik` (:class:`IKPanel`),
:mod:`.parallel` (:class:`ParallelPanel`), :mod:`.trajectory`
(:class:`TrajectoryPanel`, :class:`ObstaclePanel`), :mod:`.minsnap`
(:class:`MinSnapPanel`); :mod:`.base` holds what they share, :mod:`.scene`
what travels to the page, :mod:`.svg` the static picture, :mod:`.fk_js` the
functions printed by sympy.
"""

from .arm import ArmPanel
from .base import STATIC_HINT, Choice, Panel, Slider, live_panels
from .ik import IKPanel
from .minsnap import MINIMISED, MinSnapPanel
from .parallel import ParallelPanel
from .trajectory import ObstaclePanel, TrajectoryPanel

__all__ = [
    "MINIMISED",
    "STATIC_HINT",
    "ArmPanel",
    "Choice",
    "IKPanel",
    "MinSnapPanel",
    "ObstaclePanel",
    "Panel",
    "ParallelPanel",
    "Slider",
    "TrajectoryPanel",
    "live_panels",
]
