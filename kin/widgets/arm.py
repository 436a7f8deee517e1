"""The arm's joint panel: one slider per joint, the arm and its frames, the velocity ellipse, the pose and T05."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..lynx import Lynxmotion
from ..shapes import ELLIPSE_SECONDS, arm_reach_box, section_outline, velocity_ellipse_points
from .base import Panel, arm_layers, fk_preview
from .scene import Layer, View

__all__ = ["ArmPanel", "arm_view", "outline_layer"]


def arm_view(arm: Lynxmotion, layers: list[Layer]) -> View:
    """A 3-D view that holds every pose of ``arm`` (mm)."""
    (x0, x1), (y0, y1), (z0, z1) = arm_reach_box(arm)
    return View("3d", layers, box=(x0, x1, y0, y1, z0, z1))


def outline_layer(rz: np.ndarray | None, azimuth: float, shown: bool) -> Layer:
    """The exact workspace boundary (``rz`` from :func:`kin.shapes.section_outline`) in the plane at ``azimuth``."""
    pts = (
        np.empty((0, 3))
        if rz is None
        else np.column_stack([rz[:, 0] * np.cos(azimuth), rz[:, 0] * np.sin(azimuth), rz[:, 1]])
    )
    return Layer(
        "workspace boundary", pts, colour="#000000", width=1.0, alpha=0.6, label="workspace boundary", visible=shown
    )


def _outline(arm: Lynxmotion) -> np.ndarray | None:
    try:
        return section_outline(arm)
    except ValueError:  # a limited theta1, theta3 or theta4: no exact section to draw
        return None


class ArmPanel(Panel):
    """One slider per joint of the arm; draws links and joint frames, prints the pose and T05.

    The page draws the chain at once from the FK printed by sympy (:mod:`kin.widgets.fk_js`); the kernel's
    answer adds the velocity ellipse, the workspace boundary and the message.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    q : array_like, shape (5,), optional
        Initial joint angles (rad).

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> panel = ArmPanel(Lynxmotion())
    >>> panel.sliders["theta2"].value = 90.0             # degrees on the slider
    >>> panel.sliders["theta3"].value = 0.0
    >>> float(panel.layer("arm")[-2, 2])                 # the wrist, straight up: d1 + L1 + L2
    700.0
    >>> panel.sliders["theta2"].value = -30.0            # below the shoulder range [0, 180] deg
    >>> panel.error.startswith("Outside the joint ranges")
    True
    """

    def __init__(self, arm: Lynxmotion, q: Sequence[float] = (0.0, np.pi / 4, -np.pi / 2, 0.0, 0.0)) -> None:
        super().__init__()
        self.arm = arm
        deg = np.degrees(np.asarray(q, float))
        # theta2 reaches past its range [0, 180] deg so that a student sees what the real arm cannot do
        ranges = [(0, 360), (-90, 270), (-180, 180), (-180, 180), (-180, 180)]
        for i, ((lo, hi), v) in enumerate(zip(ranges, deg), start=1):
            self._slider(f"theta{i}", f"θ{i}", float(np.clip(v, lo, hi)), lo, hi, 1.0, "deg")
        self._rz = _outline(arm)
        self.workspace = self._choice(
            "workspace",
            "workspace",
            None,
            False,
            disabled=self._rz is None,
            tooltip="the exact workspace boundary in the arm's vertical plane"
            if self._rz is not None
            else "needs full turns of theta1, theta3 and theta4",
        )
        self._preview = fk_preview(self, arm)
        self._finish(
            caption=f"purple: velocity ellipse in the arm's plane (mm moved in {ELLIPSE_SECONDS:g} s at "
            f"|(θ2', θ3', θ4')| = 1 rad/s); drag the view to turn it, scroll to zoom"
        )

    def q(self) -> np.ndarray:
        """Joint angles from the sliders (rad), shape (5,)."""
        return np.radians([self.sliders[f"theta{i}"].value for i in range(1, 6)])

    def _update(self, final: bool) -> None:
        q = self.q()
        T = self.arm.transforms(q)
        inside = bool(self.arm.within_limits(q))
        alpha = 1.0 if inside else 0.35
        ellipse = Layer(
            "velocity ellipse",
            velocity_ellipse_points(self.arm, q),
            colour="#9467bd",
            label="velocity ellipse",
            alpha=alpha,
        )
        outline = outline_layer(self._rz, float(q[0]), bool(self.workspace.value))
        self._views = [arm_view(self.arm, [*arm_layers(T, alpha=alpha), ellipse, outline])]
        pose = self.arm.fk(q)
        rows = "\n".join("  [" + " ".join(f"{v:8.3f}" for v in row) + "]" for row in T[-1])
        singular = self.arm.singularity(q, tol=1e-3)
        text = (
            f"x, y, z = {pose[0]:.1f}, {pose[1]:.1f}, {pose[2]:.1f} mm\n"
            f"psi = {np.degrees(pose[3]):.1f} deg, mu = {np.degrees(pose[4]):.1f} deg\n"
            f"|det J| = {self.arm.manipulability(q):.4g} mm^3"
            f"{f' (singular: {singular})' if singular else ''}\n\nT05 =\n{rows}"
        )
        if not inside:
            lo, hi = np.degrees(self.arm.limits[1])
            self._say(
                f"Outside the joint ranges: theta2 = {np.degrees(q[1]):.0f} deg, the shoulder turns only "
                f"within [{lo:g}, {hi:g}] deg, so a real arm cannot take this pose.\n\n" + text,
                error=True,
            )
        else:
            self._say(text)
