"""The minimum-snap panel: one waypoint, the total time, the time allocation and the minimised derivative."""

from __future__ import annotations

import warnings
from dataclasses import replace
from typing import Any, ClassVar, Literal

import numpy as np

from ..errors import Unreachable
from ..lynx import Lynxmotion
from ..minsnap import MinSnapTrajectory, allocate_times, min_snap
from ..trajectory import joint_path
from .base import Panel
from .scene import Layer, Preview, View

__all__ = ["MINIMISED", "MinSnapPanel", "Minimised"]

Minimised = Literal["jerk", "snap", "crackle"]
#: What the panel's "minimise" control offers (kin.minsnap.DERIVATIVES: 3, 4, 5), each with its own curve. The
#: order of the polynomials is not a control: the optimum for derivative r has degree 2r - 1 whatever the basis.
MINIMISED: tuple[Minimised, ...] = ("jerk", "snap", "crackle")
COLOURS = ("#d62728", "#2ca02c", "#17becf")
CHARTS = (("position", "{u}"), ("velocity", "{u}/s"), ("acceleration", "{u}/s²"))
SHORT = {"acceleration": "accel."}  # a chart 190 px high holds a label of about 20 characters


def _limits(values: np.ndarray, extra: np.ndarray | None = None) -> tuple[float, float]:
    """A chart's vertical range: the data (and ``extra``) with 8% room either side."""
    data = values if extra is None else np.concatenate([values.ravel(), extra.ravel()])
    lo, hi = float(np.min(data)), float(np.max(data))
    spread = hi - lo if hi > lo else max(1.0, abs(hi))
    return lo - 0.08 * spread, hi + 0.08 * spread


class MinSnapPanel(Panel):
    """Minimum-snap trajectory through waypoints: the minimised derivative, time allocation, total time, one waypoint.

    The derivative whose squared integral is minimised is jerk, snap (the
    report's Eq. 48, the default) or crackle; each gives its own curve, a
    polynomial of degree 5, 7 or 9 on every segment, solved by the banded
    solver of :func:`kin.minsnap.min_snap`. The position, velocity and
    acceleration of every axis are drawn against time. With an ``arm``, the
    path is also followed by the IK when the hand lets go of a slider (at once
    for a value set from code); a path that leaves the workspace is reported.
    While a slider is dragged, the "optimal" allocation keeps the last optimal
    proportions (the optimisation takes longer than a frame); it is redone on
    release. The page draws a waypoint's move at once: for fixed durations the
    optimum is linear in the waypoints, so the curves move by the offset times
    the trajectory through a unit waypoint, which the kernel sends with every
    answer (its answer then replaces the preview). With equal segment times
    that is the kernel's answer; with the optimal allocation it is the answer
    while dragging (the last optimal proportions), and the kernel's answer to a
    key press or a release has the proportions optimised again.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> panel = MinSnapPanel(TABLE2[:, :3], arm=Lynxmotion(L3=0.0))
    >>> panel.sliders["x"].value = 750.0                  # K2 pulled out of reach
    >>> "leaves the workspace" in panel.error
    True
    >>> with panel.hold():                                 # K2 onto K1: a segment of zero length
    ...     for key, value in zip("xyz", TABLE2[1, :3]):
    ...         panel.sliders[key].value = value
    >>> panel.allocation.value = "distance"
    >>> panel.error.startswith("No trajectory")
    True
    """

    fast_while_dragging: ClassVar[bool] = True
    samples: ClassVar[int] = 400

    def __init__(self, waypoints: Any, arm: Lynxmotion | None = None, moving: int = 2, total: float = 8.0) -> None:
        super().__init__()
        self.waypoints = np.array(waypoints, dtype=float)
        if self.waypoints.ndim != 2 or len(self.waypoints) < 2 or not 0 <= moving < len(self.waypoints):
            raise ValueError(
                f"MinSnapPanel needs waypoints of shape (M + 1, D) with M >= 1 and a moving index in "
                f"range, got shape {self.waypoints.shape} and moving={moving}"
            )
        self.arm, self.moving = arm, moving
        self.names = "xyz"[: self.waypoints.shape[1]]
        self._slider("total", "T total", total, 2.0, 20.0, 0.5, "s")
        for key, v in zip(self.names, self.waypoints[moving]):
            self._slider(key, f"K{moving} {key}", float(v), -700.0, 700.0, 5.0, "mm")
        self.derivative = self._choice("derivative", "minimise", MINIMISED, "snap")
        self.allocation = self._choice("allocation", "segment times", ("equal", "distance", "optimal"))
        self.trajectory: MinSnapTrajectory | None = None
        self.peak_speed = float("nan")
        self._proportions: np.ndarray | None = None
        self._unit: tuple[Any, np.ndarray] | None = None
        self._finish()

    def minimised(self) -> Minimised:
        """The derivative the control says to minimise: ``"jerk"``, ``"snap"`` or ``"crackle"``."""
        value = self.derivative.value
        return value if value in MINIMISED else "snap"

    def _durations(self, W: np.ndarray, total: float, final: bool) -> tuple[np.ndarray, bool]:
        """Segment durations (s) and whether they are provisional (the last optimal proportions, while dragging)."""
        method = self.allocation.value
        if method != "optimal":
            return allocate_times(W, total, method), False
        if final or self._proportions is None or len(self._proportions) != len(W) - 1:
            T = allocate_times(W, total, "optimal", derivative=self.minimised())
            self._proportions = T / T.sum()
            return T, False
        return total * self._proportions, True

    def _charts(self, t: np.ndarray, values: list[np.ndarray], breaks: np.ndarray, W: np.ndarray) -> list[View]:
        views = []
        for nu, (name, unit) in enumerate(CHARTS):
            data = values[nu]
            layers = [
                Layer(f"{name} {n}", np.column_stack([t, data[:, i]]), colour=c, label=n if nu == 0 else None)
                for i, (n, c) in enumerate(zip(self.names, COLOURS))
            ]
            if nu == 0:
                marks = np.column_stack([np.repeat(breaks[None, :], W.shape[1], 0).ravel(), W.T.ravel()])
                layers.append(
                    Layer(
                        "waypoints", marks, kind="points", colour="#000000", marker=3.0, symbol="s", label="waypoints"
                    )
                )
            views.append(
                View(
                    "2d",
                    layers,
                    height=190,
                    xlim=(float(t[0]), float(t[-1])),
                    ylim=_limits(data, W if nu == 0 else None),
                    ylabel=f"{SHORT.get(name, name)} [{unit.format(u='mm')}]",
                    xlabel="t [s]" if nu == 2 else "",
                )
            )
        return views

    def _update(self, final: bool) -> None:
        W = self.waypoints.copy()
        W[self.moving] = [self.sliders[k].value for k in self.names]
        total = self.sliders["total"].value
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # solver chatter; the residual is checked by min_snap
                T, provisional = self._durations(W, total, final)
                traj = min_snap(W, T, method="fast", derivative=self.minimised())
        except ValueError as exc:
            self.trajectory = None
            self._views = [replace(v, layers=[la.faded(0.25) for la in v.layers]) for v in self._views]
            self._say(f"No trajectory: {exc}", error=True)
            return
        self.trajectory = traj
        t = np.linspace(0.0, total, self.samples)
        values = [traj(t, nu) for nu in range(3)]
        self.peak_speed = float(np.max(np.linalg.norm(values[1], axis=1)))
        self._views = self._charts(t, values, traj.breaks, W)
        # the durations do not follow the waypoint with equal or optimal allocation (the page keeps the last optimal
        # proportions, as a drag does here; a key press or a release optimises them again); with "distance" they do
        self._preview = self._linear(T, t) if self.allocation.value in ("equal", "optimal") else None
        text = (
            f"durations {np.array2string(T, precision=2)} s"
            + (" (optimal on release)" if provisional else "")
            + f"\n{self.minimised()} cost {traj.cost():.4g} mm^2/s^{2 * traj.derivative - 1}"
            + f"\npeak speed {self.peak_speed:.1f} mm/s"
        )
        check, bad = self._ik_check(traj, t, final)
        self._say(text + check, error=bad)

    def _unit_curves(self, T: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Position, velocity, acceleration at ``t`` (shape (3, n)) through a unit moving waypoint, zero elsewhere.

        For these durations, what a unit move of that waypoint adds to every curve.
        """
        key = (tuple(T), self.minimised(), len(t))
        if self._unit is None or self._unit[0] != key:
            E = np.zeros((len(self.waypoints), 1))
            E[self.moving] = 1.0
            unit = min_snap(E, T, method="fast", derivative=self.minimised())
            self._unit = (key, np.stack([unit(t, nu)[:, 0] for nu in range(3)]))
        return self._unit[1]

    def _linear(self, T: np.ndarray, t: np.ndarray) -> Preview:
        """The page's preview of a waypoint's move: every curve and the waypoint's marks, linear in its sliders."""
        rows = [*self._unit_curves(T, t)]
        marks = len(self.waypoints)
        terms = []
        for j, key in enumerate(self.names):
            terms += [(f"{name} {key}", key, nu) for nu, (name, _) in enumerate(CHARTS)]
            mark = np.zeros(marks * len(self.names))
            mark[j * marks + self.moving] = 1.0  # the marks are axis by axis, waypoint by waypoint
            terms.append(("waypoints", key, len(rows)))
            rows.append(mark)
        first = f"position {self.names[0]}"
        return Preview("linear", terms=tuple(terms), rows=tuple(rows), at=self.state(), layer=first)

    def _ik_check(self, traj: MinSnapTrajectory, t: np.ndarray, final: bool) -> tuple[str, bool]:
        """Whether the arm can follow the path (on release: the IK at every drawn sample), and if it cannot."""
        if self.arm is None:
            return "", False
        if not final:
            return "\nIK check on release", False
        poses = np.column_stack([traj(t), np.zeros((len(t), 2))])
        try:
            joint_path(self.arm, poses, t, name="minimum-snap path")
        except Unreachable as exc:
            return f"\nthe path leaves the workspace: {exc}", True
        return f"\nthe arm can follow it (IK at {self.samples} samples, joint ranges kept)", False
