"""The arm's target panel: the pose (x, y, z, psi, mu), the IK branch, and the same frame's other solutions."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..angles import wrap
from ..errors import Unreachable
from ..lynx import BRANCHES, Lynxmotion
from ..lynx.ik import _ELBOW_SIGN
from ..shapes import wrist_reach
from .arm import _outline, arm_view, outline_layer
from .base import Panel, arm_layers
from .fk_js import ik_javascript
from .scene import Layer, Preview

__all__ = ["IKPanel"]

# the other elbow of the same shoulder; the other shoulder, whose links run along the drawn arm's (theta1 turned
# by 180 deg, the upper arm leaning back): dashed, so that it shows over the drawn arm
GHOSTS: tuple[dict[str, Any], ...] = (
    {"colour": "#1f77b4", "width": 2.0, "marker": 2.0, "alpha": 0.4, "label": "same frame: other elbow"},
    {
        "colour": "#9467bd",
        "width": 2.0,
        "marker": 2.0,
        "alpha": 0.8,
        "dash": (6, 6),
        "label": "same frame: other shoulder",
    },
    {"colour": "#9467bd", "width": 2.0, "marker": 2.0, "alpha": 0.8, "dash": (6, 6)},
)


class IKPanel(Panel):
    """Target sliders (x, y, z, psi, mu) and branch selectors; the arm follows the chosen solution.

    The page draws the arm at once from kin's IK and FK printed by sympy
    (:func:`kin.widgets.fk_js.ik_javascript`); the kernel's answer adds the
    wrist's reach, the ghosts and the message (an unreachable target waits for
    it: it says by how much).

    The reach of the wrist centre (circles of radius L1 + L2 and, when it is
    not zero, |L1 - L2| about the shoulder, in the arm's vertical plane) is
    drawn; an unreachable target leaves the arm where it was, faded, and says
    why. Two toggles add to the view:

    * "same frame": the frame {5} that the drawn solution reaches has up to
      four joint solutions (:meth:`kin.lynx.Lynxmotion.ik_frame`: shoulder
      front or back, elbow up or down); the others are drawn as ghost arms
      and all are listed. With the back shoulder the same frame has the pose
      vector ``[x, y, z, -psi, mu + pi]``, so :meth:`~kin.lynx.Lynxmotion.ik_all`
      of one pose vector finds only two of them.
    * "workspace": the exact boundary of the workspace
      (:meth:`kin.lynx.Lynxmotion.workspace_section`) in the vertical plane
      through the target.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> panel = IKPanel(Lynxmotion())
    >>> panel.sliders["x"].value = 900.0
    >>> "beyond the reach" in panel.error
    True
    >>> panel.reset()
    >>> panel.same_frame.value = True           # the other solutions of the frame the arm reaches
    >>> len(panel.frame_solutions), sum(panel.layer_shown(f"ghost {k}") for k in range(3))
    (4, 3)
    """

    def __init__(self, arm: Lynxmotion, pose: Sequence[float] = (350.0, 300.0, 250.0, 0.0, 0.0)) -> None:
        super().__init__()
        self.arm = arm
        self._rz = _outline(arm)
        self.frame_solutions = np.empty((0, 5))
        reach = arm.L1 + arm.L2 + arm.L3
        x, y, z, psi, mu = pose
        self._slider("x", "x", x, -reach, reach, 5.0, "mm")
        self._slider("y", "y", y, -reach, reach, 5.0, "mm")
        self._slider("z", "z", z, arm.d1 - reach, arm.d1 + reach, 5.0, "mm")
        self._slider("psi", "ψ", float(np.degrees(psi)), -180, 180, 1.0, "deg")
        self._slider("mu", "μ", float(np.degrees(mu)), -180, 180, 1.0, "deg")
        self.shoulder = self._choice("shoulder", "shoulder", ("front", "back"))
        self.elbow = self._choice("elbow", "elbow", ("up", "down"))
        self.same_frame = self._choice(
            "same_frame", "same frame", None, False, tooltip="the other joint solutions that reach the same frame {5}"
        )
        self.workspace = self._choice(
            "workspace",
            "workspace",
            None,
            False,
            disabled=self._rz is None,
            tooltip="the exact workspace boundary in the vertical plane through the target"
            if self._rz is not None
            else "needs full turns of theta1, theta3 and theta4",
        )
        self._q: np.ndarray | None = None
        self.fk_js = ik_javascript()
        g = arm._g
        self._preview = Preview(
            "ik",
            sliders=("x", "y", "z", "psi", "mu"),
            dims=(g.d1, g.L1, g.L2, g.L3, g.outer, g.inner, g.tol),
            frames=("frame x", "frame y", "frame z"),
            signs={f"{s} {e}": _ELBOW_SIGN[s, e] for s, e in BRANCHES},
            layer="target",
        )
        self._finish(caption="drag the view to turn it, scroll to zoom")

    def pose(self) -> np.ndarray:
        """Target pose from the sliders, ``[x, y, z, psi, mu]`` (mm, rad)."""
        s = self.sliders
        return np.array(
            [s["x"].value, s["y"].value, s["z"].value, np.radians(s["psi"].value), np.radians(s["mu"].value)]
        )

    def _ghosts(self, slots: Sequence[np.ndarray | None]) -> list[Layer]:
        out = []
        for k, (q, style) in enumerate(zip(slots, GHOSTS)):
            pts = self.arm.transforms(q) if q is not None else np.zeros((0, 4, 4))
            layer = arm_layers(pts, frames=False, name=f"ghost {k}", **style)[0] if q is not None else None
            out.append(layer or Layer(f"ghost {k}", np.empty((0, 3)), visible=False, **style))
        return out

    def _same_frame(self, q: np.ndarray) -> tuple[list[Layer], str]:
        """The other solutions of the frame that ``q`` reaches as ghost arms; the lines of text that list them all."""
        self.frame_solutions = sols = self.arm.ik_frame(self.arm.transforms(q)[-1])
        drawn = np.abs(wrap(sols - q)).max(axis=1) < 1e-7
        same_shoulder = np.abs(wrap(sols[:, 0] - q[0])) < 1e-7
        elbow = [s for s, d, sh in zip(sols, drawn, same_shoulder) if sh and not d][:1]
        shoulder = [s for s, sh in zip(sols, same_shoulder) if not sh][:2]
        ghosts = self._ghosts([*elbow, None][:1] + [*shoulder, None, None][:2])
        inside = np.atleast_1d(self.arm.within_limits(sols)) if len(sols) else np.zeros(0, bool)
        lines = [f"\nthe same frame {{5}}: {len(sols)} joint solution{'s' if len(sols) != 1 else ''} [deg]"]
        for k, (sol, here, sh, ok) in enumerate(zip(sols, drawn, same_shoulder, inside), start=1):
            tag = "drawn" if here else ("other elbow" if sh else "other shoulder")
            degrees = ", ".join(f"{v:6.1f}" for v in np.degrees(sol))
            lines.append(f" {k}: [{degrees}] {tag}" + ("" if ok else ", theta2 out of range"))
        if not same_shoulder.all():
            lines.append("the other shoulder's links run along these: theta1 + 180 deg, the upper arm leaning back")
        return ghosts, "\n".join(lines)

    def _scenery(self, pose: np.ndarray) -> list[Layer]:
        """The target, the wrist's reach and the workspace boundary in the target's plane."""
        circles = wrist_reach(self.arm, pose[0], pose[1], str(self.shoulder.value))
        styles = [("wrist reach L1 + L2", "#ff7f0e", (6, 4)), ("wrist reach |L1 - L2|", "#9467bd", (2, 3))]
        reach = [Layer(n, c, colour=col, width=1.2, dash=d, label=n) for c, (n, col, d) in zip(circles, styles)]
        target = Layer("target", pose[None, :3], colour="#d62728", kind="points", marker=6, symbol="x", label="target")
        outline = outline_layer(self._rz, float(np.arctan2(pose[1], pose[0])), bool(self.workspace.value))
        return [*reach, target, outline]

    def _update(self, final: bool) -> None:
        pose = self.pose()
        scenery = self._scenery(pose)
        try:
            q = self.arm.ik(pose, elbow=self.elbow.value, shoulder=self.shoulder.value)
        except Unreachable as exc:
            self.frame_solutions = np.empty((0, 5))
            last = self.arm.transforms(self._q) if self._q is not None else self.arm.transforms(np.zeros(5))
            self._views = [arm_view(self.arm, [*arm_layers(last, alpha=0.25), *self._ghosts([None] * 3), *scenery])]
            self._say(f"Unreachable: {exc}", error=True)
            return
        self._q = q
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(q))
        inside = bool(self.arm.within_limits(q))
        text = f"theta1..5 = [{deg}] deg\nwithin joint ranges: {inside}" + (
            "" if inside else "  (theta2 outside [0, 180] deg)"
        )
        if self.same_frame.value:
            ghosts, more = self._same_frame(q)
            text += more
        else:
            self.frame_solutions = np.empty((0, 5))
            ghosts = self._ghosts([None] * 3)
        self._views = [arm_view(self.arm, [*arm_layers(self.arm.transforms(q)), *ghosts, *scenery])]
        self._say(text)
