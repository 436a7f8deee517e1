"""The planar 3-RRR robot's pose panel: sliders for (alpha, X_c, Y_c), the working mode, the exact workspace."""

from __future__ import annotations

from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from ..errors import Unreachable
from ..parallel import MODES, Planar3RRR
from ..parallel.symbolic import geometry_values
from ..shapes import joined
from .base import Panel
from .fk_js import legs_javascript
from .scene import Layer, Preview, View

__all__ = ["ParallelPanel"]


class ParallelPanel(Panel):
    """Pose sliders (alpha, X_c, Y_c) and the working mode of the planar 3-RRR robot.

    The page draws the legs at once from the IK printed by sympy
    (:func:`kin.widgets.fk_js.legs_javascript`); the kernel's answer adds the
    workspace of the new orientation and the message (an unreachable pose waits
    for it: it says which leg fails).

    The exact workspace boundary for the current orientation is drawn; an
    unreachable pose says which leg fails and by how much; a pose close to a
    singularity (either measure of :meth:`kin.parallel.Planar3RRR.singularity`
    below ``near_singular``) is flagged.

    Examples
    --------
    >>> from kin.parallel import Planar3RRR
    >>> panel = ParallelPanel(Planar3RRR())
    >>> panel.sliders["x"].value = 200.0
    >>> "leg" in panel.error
    True
    >>> panel.sliders["x"].value = 50.0
    >>> drawn = panel.layer("platform")[:3]
    >>> bool(np.allclose(drawn, Planar3RRR().platform_joints(50, 50, np.pi / 6)))
    True
    """

    near_singular: ClassVar[float] = 0.05

    def __init__(self, robot: Planar3RRR, pose: Sequence[float] = (50.0, 50.0, np.pi / 6), mode: str = "+++") -> None:
        super().__init__()
        self.robot = robot
        x, y, alpha = pose
        self._slider("alpha", "α", float(np.degrees(alpha)), -90, 90, 1.0, "deg")
        self._slider("x", "X_c", x, -200, 200, 2.0, "mm")
        self._slider("y", "Y_c", y, -200, 200, 2.0, "mm")
        self.mode = self._choice("mode", "working mode", MODES, mode, kind="dropdown")
        self._boundary: tuple[float, np.ndarray] | None = None
        self._mechanism: list[Layer] = []
        self.fk_js = legs_javascript()
        self._preview = Preview(
            "legs", sliders=("x", "y", "alpha"), mode="mode", dims=geometry_values(robot), layer="joints"
        )
        self._finish()

    def pose(self) -> tuple[float, float, float]:
        """``(x, y, alpha)`` from the sliders (mm, mm, rad)."""
        s = self.sliders
        return s["x"].value, s["y"].value, float(np.radians(s["alpha"].value))

    def _boundary_at(self, alpha: float) -> np.ndarray:
        if self._boundary is None or self._boundary[0] != alpha:  # it depends on alpha only
            self._boundary = (alpha, joined(self.robot.workspace_boundary(alpha), 2))
        return self._boundary[1]

    def _mechanism_at(self, x: float, y: float, alpha: float, theta: np.ndarray) -> list[Layer]:
        P = self.robot.platform_joints(x, y, alpha)
        E = self.robot.elbows(theta)
        B = self.robot.base_joints
        nan = np.full((3, 2), np.nan)
        return [
            Layer("platform", np.vstack([P, P[:1]]), colour="#1f77b4", width=2.0, label="platform"),
            Layer("S_A", np.stack([B, E, nan], axis=1).reshape(-1, 2), colour="#000000", width=3.0, label="S_A"),
            Layer("L", np.stack([E, P, nan], axis=1).reshape(-1, 2), colour="#737373", width=2.0, label="L"),
            Layer("joints", np.vstack([B, E, P]), kind="points", colour="#000000", marker=3.0),
            Layer("centre", np.array([[x, y]]), kind="points", colour="#1f77b4", marker=4.0, symbol="x"),
        ]

    def _view(self, alpha: float, mechanism: list[Layer]) -> View:
        B = self.robot.base_joints
        reach = self.robot.R + self.robot.SA + 10
        base = Layer("base", np.vstack([B, B[:1]]), colour="#d62728", width=2.0, label="base")
        boundary = Layer(
            "workspace", self._boundary_at(alpha), colour="#2ca02c", width=1.0, label="workspace for this alpha"
        )
        return View(
            "2d",
            [boundary, base, *mechanism],
            xlim=(-reach, reach),
            ylim=(-reach, reach),
            equal=True,
            xlabel="x [mm]",
            ylabel="y [mm]",
            title="planar 3-RRR robot",
        )

    def _update(self, final: bool) -> None:
        x, y, alpha = self.pose()
        try:
            theta = self.robot.ik(x, y, alpha, self.mode.value)
        except Unreachable as exc:
            self._views = [self._view(alpha, [layer.faded(0.25) for layer in self._mechanism])]
            self._say(f"Unreachable: {exc}", error=True)
            return
        self._mechanism = self._mechanism_at(x, y, alpha, theta)
        self._views = [self._view(alpha, self._mechanism)]
        t1, t2 = (float(v) for v in self.robot.singularity(x, y, alpha, self.mode.value))
        flag = ""
        if t1 < self.near_singular:
            flag += "\nNEAR A TYPE I SINGULARITY (a leg stretched or folded)"
        if abs(t2) < self.near_singular:
            flag += "\nNEAR A TYPE II SINGULARITY (the platform gains a freedom)"
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(theta))
        self._say(f"theta1..3 = [{deg}] deg\ntype I measure {t1:.3f}, type II measure {t2:+.3f}{flag}")
