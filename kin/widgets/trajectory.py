"""Panels of the arm's trajectories: a time scrubber over planned motions, and a sphere to plan around."""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import ClassVar

import numpy as np

from ..lynx import Lynxmotion
from ..obstacles import avoid_sphere
from ..shapes import frame_axes, sphere_wireframe
from ..trajectory import Trajectory
from .arm import arm_view
from .base import Panel, arm_layers
from .scene import Layer, Preview

__all__ = ["ObstaclePanel", "TrajectoryPanel"]

TOOL_FRAME_MM = 40.0  # length of the drawn tool-frame axes


def _tool_frame(T: np.ndarray) -> list[np.ndarray]:
    """The tool frame's x, y, z axes at every sample, each shape (N, 3, 3): origin, tip, a NaN row."""
    return [axis.reshape(len(T), 3, 3) for axis in frame_axes(T[:, -1], TOOL_FRAME_MM)]


class TrajectoryPanel(Panel):
    """Scrub (or play) time along one of several trajectories and see the arm at that instant.

    The kernel sends the chosen trajectory's arm at every sample once; the page then scrubs and plays it by
    itself (the sample nearest the time, as :meth:`kin.trajectory.Trajectory.at` picks it), and the kernel's
    answer adds the message.

    Parameters
    ----------
    arm : kin.lynx.Lynxmotion
    trajectories : dict of str -> kin.trajectory.Trajectory

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> from kin.trajectory import free_motion, keyframe_joints
    >>> arm = Lynxmotion(L3=0.0)
    >>> panel = TrajectoryPanel(arm, {"free": free_motion(arm, keyframe_joints(arm, TABLE2))})
    >>> panel.sliders["t"].value = 4.0                         # the keyframe K2, reached at 4 s
    >>> panel.layer("arm")[-1].round(6).tolist()
    [200.0, 400.0, 300.0]
    """

    def __init__(self, arm: Lynxmotion, trajectories: dict[str, Trajectory]) -> None:
        super().__init__()
        self.arm = arm
        self.trajectories = dict(trajectories)
        if not self.trajectories:
            raise ValueError("TrajectoryPanel needs at least one trajectory, got none")
        first = next(iter(self.trajectories.values()))
        self.choice = self._choice("choice", "trajectory", tuple(self.trajectories), kind="dropdown")
        self._slider("t", "t", 0.0, 0.0, float(first.t[-1]), 0.05, "s")
        self._shown: tuple[Trajectory, list[Layer], Preview] | None = None
        self._finish(caption="play runs in the page; drag the view to turn it, scroll to zoom")

    def _static(self, traj: Trajectory) -> tuple[list[Layer], Preview]:
        """The layers that change only with the choice, and the arm at every sample for the page."""
        keys = traj.p[[traj.at(tk) for tk in traj.keyframe_times]]
        sphere = traj.clearance.sphere if traj.clearance is not None else None
        wire = sphere_wireframe(*sphere) if sphere is not None else np.empty((0, 3))
        layers = [
            Layer("path", traj.p, colour="#2ca02c", width=1.2, label="end-effector path"),
            Layer("keyframes", keys, kind="points", colour="#000000", marker=3.0, symbol="s", label="keyframes"),
            Layer("obstacle", wire, colour="#d62728", width=0.5, alpha=0.6, label="obstacle"),
        ]
        T = self.arm.transforms(traj.q)
        axes = _tool_frame(T)
        samples = {"arm": _chains(T)}
        samples |= {f"tool {a}": axis for a, axis in zip("xyz", axes)}
        key = f"{next(k for k, v in self.trajectories.items() if v is traj)}:{id(traj)}"
        return layers, Preview("samples", sliders=("t",), times=traj.t, samples=samples, key=key)

    def _update(self, final: bool) -> None:
        traj = self.trajectories[str(self.choice.value)]
        if self._shown is None or self._shown[0] is not traj:
            self.sliders["t"].max = float(traj.t[-1])
            self._shown = (traj, *self._static(traj))
        _, layers, self._preview = self._shown
        i = traj.at(min(self.sliders["t"].value, traj.t[-1]))
        T = self.arm.transforms(traj.q[i])
        arm = arm_layers(T, frames=False)
        tool = [
            Layer(f"tool {a}", axis, colour=c, width=1.5)
            for a, axis, c in zip("xyz", frame_axes(T[-1:], TOOL_FRAME_MM), ("#d62728", "#2ca02c", "#1f77b4"))
        ]
        self._views = [arm_view(self.arm, [*layers, *arm, *tool])]
        x, y, z = traj.p[i]
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(traj.q[i]))
        self._say(
            f"t = {traj.t[i]:.2f} s of {traj.t[-1]:.2f} s\nend effector ({x:.1f}, {y:.1f}, {z:.1f}) mm\n"
            f"theta1..5 = [{deg}] deg"
        )


def _chains(T: np.ndarray) -> np.ndarray:
    """Chain points of every configuration of a batch of transforms (N, 5, 4, 4): shape (N, 6, 3)."""
    return np.concatenate([np.zeros((len(T), 1, 3)), T[:, :, :3, 3]], axis=1)


class ObstaclePanel(Panel):
    """Move a spherical obstacle between two poses; the avoidance path is planned again on every change.

    Sliders: the sphere's centre (mm), its radius R and the safe distance D
    (mm). The panel shows the minimum clearance of the end effector and of
    the links, or, when no plan exists (for instance the goal inside the
    sphere), says why. While a slider is dragged the page moves the sphere
    and fades the last plan; the plan is made again when the hand lets go.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> panel = ObstaclePanel(Lynxmotion(L3=0.0), [500, 250, 100, 0, 0], [500, 0, 100, 0, 0])
    >>> panel.sliders["cy"].value = 20.0          # the sphere swallows the goal
    >>> panel.error.startswith("No plan")
    True
    """

    fast_while_dragging: ClassVar[bool] = True  # planning takes 50-200 ms: while dragging only the sphere moves

    def __init__(
        self,
        arm: Lynxmotion,
        start: Sequence[float],
        goal: Sequence[float],
        centre: Sequence[float] = (500.0, 125.0, 100.0),
        radius: float = 50.0,
        safe: float = 100.0,
        speed: float = 20.0,
    ) -> None:
        super().__init__()
        self.arm = arm
        self.start, self.goal, self.speed = np.asarray(start, float), np.asarray(goal, float), speed
        for key, value in zip(("cx", "cy", "cz"), centre):
            self._slider(key, f"centre {key[1]}", float(value), -600, 600, 5.0, "mm")
        self._slider("R", "radius R", radius, 5, 200, 5.0, "mm")
        self._slider("D", "safe D", safe, 0, 200, 5.0, "mm")
        self.plan: Trajectory | None = None
        self._drawn: list[Layer] = []
        self._preview = Preview(
            "sphere",
            sliders=("cx", "cy", "cz", "R"),
            layer="obstacle",
            unit=sphere_wireframe([0, 0, 0], 1.0),
            fade=("planned path", "arm", "frame x", "frame y", "frame z"),
        )
        self._finish(caption="drag the view to turn it, scroll to zoom")

    def _update(self, final: bool) -> None:
        s = self.sliders
        centre = np.array([s["cx"].value, s["cy"].value, s["cz"].value])
        R, D = s["R"].value, s["D"].value
        sphere = Layer(
            "obstacle", sphere_wireframe(centre, R), colour="#d62728", width=0.5, alpha=0.7, label="obstacle"
        )
        ends = Layer(
            "start, goal",
            np.vstack([self.start[:3], self.goal[:3]]),
            kind="points",
            colour="#000000",
            marker=3.0,
            symbol="s",
            label="start, goal",
        )
        if not final:  # a drag: the sphere follows the hand, the last plan fades until the hand lets go
            self._views = [arm_view(self.arm, [sphere, ends, *(la.faded(0.35) for la in self._drawn)])]
            where = f"sphere at ({centre[0]:.0f}, {centre[1]:.0f}, {centre[2]:.0f}) mm, R = {R:g} mm, D = {D:g} mm"
            self._say(f"{where}\nplanning again when the slider rests")
            return
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", UserWarning)
                plan = avoid_sphere(self.arm, self.start, self.goal, centre, R, D, self.speed, dt=0.1)
        except ValueError as exc:
            self.plan, self._drawn = None, []
            self._views = [arm_view(self.arm, [sphere, ends])]
            self._say(f"No plan: {exc}".replace("No plan: no plan: ", "No plan: "), error=True)
            return
        self.plan = plan
        path = Layer("planned path", plan.p, colour="#2ca02c", width=1.5, label="planned path")
        self._drawn = [path, *arm_layers(self.arm.transforms(plan.q[len(plan.q) // 2]), frame_size=40.0)]
        self._views = [arm_view(self.arm, [sphere, ends, *self._drawn])]
        note = "\n".join(str(w.message) for w in caught)
        report = plan.clearance
        assert report is not None  # avoid_sphere always reports its clearances
        self._say(
            f"required clearance {report.required:.1f} mm\n"
            f"end effector keeps {report.min_end:.1f} mm, links keep {report.min_link:.1f} mm\n"
            f"path {plan.path_length():.0f} mm in {plan.duration:.1f} s" + (f"\n{note}" if note else "")
        )
