"""Slider panels for the notebooks: one line to build, redrawn in place.

A panel owns a matplotlib figure, a dict of ``sliders`` (ipywidgets) and a
``message`` area. Moving a slider calls :meth:`Panel.redraw`, which moves the
existing artists (``set_data``) and asks the canvas to ``draw_idle``: no new
figure, no new PNG cell, no flicker. In JupyterLab the canvas is an ipympl
widget; without a front end (nbval, nbconvert) the same code runs on an Agg
canvas, so a notebook can set ``panel.sliders[name].value`` and assert on the
drawn data. Angles are in degrees on the slider labels only; everything
passed to :mod:`kin` is in radians and millimetres.
"""

import base64
import html
import io
import time

import ipywidgets as W
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .errors import Unreachable
from .plotting import ArmDrawing, Planar3RRRDrawing, arm_axes, sphere_wireframe
from .trajectory import joint_path

__all__ = ["Panel", "ArmPanel", "IKPanel", "ParallelPanel", "TrajectoryPanel", "ObstaclePanel", "MinSnapPanel"]


def _canvas(fig):
    """An ipympl canvas widget for ``fig`` if ipympl is available, else an Agg canvas."""
    try:
        from ipympl.backend_nbagg import Canvas, FigureManager
    except ImportError:  # pragma: no cover - ipympl is pinned in environment.txt
        return FigureCanvasAgg(fig)
    canvas = Canvas(fig)
    FigureManager(canvas, 0)  # gives draw_idle somewhere to send its refresh
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.resizable = False
    canvas.toolbar_visible = False
    return canvas


def _slider(description, value, lo, hi, step, unit):
    return W.FloatSlider(value=value, min=lo, max=hi, step=step, description=f"{description} [{unit}]",
                         continuous_update=True, readout_format=".1f",
                         style={"description_width": "6em"}, layout=W.Layout(width="22em"))


class Panel:
    """Base class: a figure, its sliders and a message line, shown side by side.

    Subclasses create ``self.sliders`` (name -> widget) and the artists, then
    call :meth:`_finish`; they implement :meth:`redraw`.
    """

    figsize = (5.0, 4.5)
    dpi = 80

    def __init__(self):
        self.fig = Figure(figsize=self.figsize, dpi=self.dpi, layout="constrained")
        self.canvas = _canvas(self.fig)
        self.sliders = {}
        self.message = W.HTML(layout=W.Layout(width="24em"))
        self.error = None  # text of the last friendly error shown, or None
        self.last_redraw_ms = float("nan")

    def _finish(self, extra=()):
        controls = W.VBox([*self.sliders.values(), *extra, self.message])
        view = self.canvas if isinstance(self.canvas, W.DOMWidget) else W.HTML("")
        self.widget = W.HBox([controls, view])
        for s in self.sliders.values():
            s.observe(self._on_change, names="value")
        self._update()
        self.fig.canvas.draw()
        self.fig.set_layout_engine("none")  # layout fixed after the first draw: later redraws skip it
        self.redraw()

    def _on_change(self, _change):
        self.redraw()

    def redraw(self):
        """Recompute from the slider values and move the artists."""
        start = time.perf_counter()
        self._update()
        self.canvas.draw_idle()
        self.last_redraw_ms = 1e3 * (time.perf_counter() - start)

    def _update(self):  # pragma: no cover - abstract
        raise NotImplementedError

    def _say(self, text, *, error=False):
        self.error = text if error else None
        colour = "#b00020" if error else "#333"
        style = f"color:{colour}; white-space:pre-wrap; font-size:11px"
        self.message.value = f"<pre class='kin-message' style='{style}'>{html.escape(text)}</pre>"

    def time_redraw(self, repeats=10):
        """Median wall time (ms) of a full redraw including rendering the figure."""
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            self._update()
            self.fig.canvas.draw()
            times.append(time.perf_counter() - start)
        return 1e3 * float(np.median(times))

    def png(self):
        """The figure as PNG bytes (what a static page shows)."""
        buf = io.BytesIO()
        self.fig.savefig(buf, format="png", dpi=self.dpi)
        return buf.getvalue()

    def _repr_mimebundle_(self, **kwargs):
        if isinstance(self.canvas, W.DOMWidget):
            # ipympl's own display sets the canvas size and first image that its front-end view starts from
            # (without them the view draws a broken image at 0 x 0 px); its PNG is also the static fallback
            png = self.canvas._repr_mimebundle_(**kwargs)["image/png"]
        else:
            png = base64.b64encode(self.png()).decode("ascii")
        data = self.widget._repr_mimebundle_(**kwargs)
        if isinstance(data, tuple):
            data = data[0]
        data["image/png"] = png
        data["text/plain"] = f"{type(self).__name__}: open the notebook in JupyterLab to use the sliders"
        return data


class ArmPanel(Panel):
    """One slider per joint of the arm; draws links and joint frames, prints the pose and T05.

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
    >>> float(panel.drawing.links.get_data_3d()[2][-2])  # the wrist, straight up: d1 + L1 + L2
    700.0
    >>> panel.sliders["theta2"].value = -30.0            # below the shoulder range [0, 180] deg
    >>> panel.error.startswith("Outside the joint ranges")
    True
    """

    def __init__(self, arm, q=(0.0, np.pi / 4, -np.pi / 2, 0.0, 0.0)):
        super().__init__()
        self.arm = arm
        ax = self.fig.add_subplot(projection="3d")
        arm_axes(ax, arm)
        self.ax = ax
        self.drawing = ArmDrawing(ax, arm, q)
        deg = np.degrees(np.asarray(q, float))
        # theta2 reaches past its range [0, 180] deg so that a student sees what the real arm cannot do
        ranges = [(0, 360), (-90, 270), (-180, 180), (-180, 180), (-180, 180)]
        for i, ((lo, hi), v) in enumerate(zip(ranges, deg), start=1):
            self.sliders[f"theta{i}"] = _slider(f"θ{i}", float(np.clip(v, lo, hi)), lo, hi, 1.0, "deg")
        self._finish()

    def q(self):
        """Joint angles from the sliders (rad), shape (5,)."""
        return np.radians([self.sliders[f"theta{i}"].value for i in range(1, 6)])

    def _update(self):
        q = self.q()
        self.drawing.update(q)
        pose = self.arm.fk(q)
        T = self.arm.transforms(q)[-1]
        rows = "\n".join("  [" + " ".join(f"{v:8.3f}" for v in row) + "]" for row in T)
        text = (f"x, y, z = {pose[0]:.1f}, {pose[1]:.1f}, {pose[2]:.1f} mm\n"
                f"psi = {np.degrees(pose[3]):.1f} deg, mu = {np.degrees(pose[4]):.1f} deg\n\nT05 =\n{rows}")
        inside = bool(self.arm.within_limits(q))
        self.drawing.set_alpha(1.0 if inside else 0.35)
        if not inside:
            lo, hi = np.degrees(self.arm.limits[1])
            self._say(f"Outside the joint ranges: theta2 = {np.degrees(q[1]):.0f} deg, the shoulder turns only "
                      f"within [{lo:g}, {hi:g}] deg, so a real arm cannot take this pose.\n\n" + text, error=True)
            return
        self._say(text)


class IKPanel(Panel):
    """Target sliders (x, y, z, psi, mu) and branch selectors; the arm follows the chosen solution.

    The reach limits of the wrist centre (circles of radius L1 + L2 and
    |L1 - L2| about the shoulder, in the arm's vertical plane) are drawn; an
    unreachable target leaves the arm where it was and shows why.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> panel = IKPanel(Lynxmotion())
    >>> panel.sliders["x"].value = 900.0
    >>> "beyond the reach" in panel.error
    True
    """

    def __init__(self, arm, pose=(350.0, 300.0, 250.0, 0.0, 0.0)):
        super().__init__()
        self.arm = arm
        ax = self.fig.add_subplot(projection="3d")
        arm_axes(ax, arm)
        self.ax = ax
        self.drawing = ArmDrawing(ax, arm)
        (self.outer,) = ax.plot([], [], [], ls="--", lw=1, color="tab:orange", label="wrist reach L1 + L2")
        (self.inner,) = ax.plot([], [], [], ls=":", lw=1, color="tab:purple", label="wrist reach |L1 - L2|")
        (self.target,) = ax.plot([], [], [], "x", color="tab:red", ms=8, mew=2, label="target")
        ax.legend(loc="upper left", fontsize=7)
        reach = arm.L1 + arm.L2 + arm.L3
        x, y, z, psi, mu = pose
        self.sliders["x"] = _slider("x", x, -reach, reach, 5.0, "mm")
        self.sliders["y"] = _slider("y", y, -reach, reach, 5.0, "mm")
        self.sliders["z"] = _slider("z", z, arm.d1 - reach, arm.d1 + reach, 5.0, "mm")
        self.sliders["psi"] = _slider("ψ", np.degrees(psi), -180, 180, 1.0, "deg")
        self.sliders["mu"] = _slider("μ", np.degrees(mu), -180, 180, 1.0, "deg")
        self.shoulder = W.ToggleButtons(options=["front", "back"], description="shoulder")
        self.elbow = W.ToggleButtons(options=["up", "down"], description="elbow")
        for w in (self.shoulder, self.elbow):
            w.style.button_width = "5em"
            w.observe(self._on_change, names="value")
        self._finish(extra=[self.shoulder, self.elbow])

    def pose(self):
        """Target pose from the sliders, ``[x, y, z, psi, mu]`` (mm, rad)."""
        s = self.sliders
        return np.array([s["x"].value, s["y"].value, s["z"].value,
                         np.radians(s["psi"].value), np.radians(s["mu"].value)])

    def _update(self):
        pose = self.pose()
        self.target.set_data_3d([pose[0]], [pose[1]], [pose[2]])
        shoulder = self.shoulder.value
        yaw = np.arctan2(pose[1], pose[0]) + (np.pi if shoulder == "back" else 0.0)
        a = np.linspace(0, 2 * np.pi, 121)
        for line, radius in ((self.outer, self.arm.L1 + self.arm.L2), (self.inner, abs(self.arm.L1 - self.arm.L2))):
            u, v = radius * np.cos(a), radius * np.sin(a)
            line.set_data_3d(u * np.cos(yaw), u * np.sin(yaw), self.arm.d1 + v)
        try:
            q = self.arm.ik(pose, elbow=self.elbow.value, shoulder=shoulder)
        except Unreachable as exc:
            self.drawing.set_alpha(0.25)
            self._say(f"Unreachable: {exc}", error=True)
            return
        self.drawing.set_alpha(1.0)
        self.drawing.update(q)
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(q))
        inside = bool(self.arm.within_limits(q))
        self._say(f"theta1..5 = [{deg}] deg\nwithin joint ranges: {inside}"
                  + ("" if inside else "  (theta2 outside [0, 180] deg)"))


class ParallelPanel(Panel):
    """Pose sliders (alpha, X_c, Y_c) and the working mode of the planar 3-RRR robot.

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
    """

    figsize = (5.0, 4.6)
    near_singular = 0.05

    def __init__(self, robot, pose=(50.0, 50.0, np.pi / 6), mode="+++"):
        super().__init__()
        from .parallel import MODES

        self.robot = robot
        ax = self.fig.add_subplot()
        self.ax = ax
        reach = robot.R + robot.SA + 10
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        (self.boundary,) = ax.plot([], [], color="tab:green", lw=1, label="workspace for this alpha")
        self.drawing = Planar3RRRDrawing(ax, robot)
        ax.legend(loc="upper right", fontsize=7)
        ax.set_title("planar 3-RRR robot", fontsize=9)
        x, y, alpha = pose
        self.sliders["alpha"] = _slider("α", float(np.degrees(alpha)), -90, 90, 1.0, "deg")
        self.sliders["x"] = _slider("X_c", x, -200, 200, 2.0, "mm")
        self.sliders["y"] = _slider("Y_c", y, -200, 200, 2.0, "mm")
        self.mode = W.Dropdown(options=list(MODES), value=mode, description="mode",
                               style={"description_width": "6em"}, layout=W.Layout(width="14em"))
        self.mode.observe(self._on_change, names="value")
        self._alpha_drawn = None
        self._finish(extra=[self.mode])

    def pose(self):
        """``(x, y, alpha)`` from the sliders (mm, mm, rad)."""
        s = self.sliders
        return s["x"].value, s["y"].value, float(np.radians(s["alpha"].value))

    def _update(self):
        x, y, alpha = self.pose()
        if alpha != self._alpha_drawn:  # the boundary only depends on alpha
            loops = self.robot.workspace_boundary(alpha)
            pts = np.vstack([np.vstack([lp, [np.nan, np.nan]]) for lp in loops]) if loops else np.empty((0, 2))
            self.boundary.set_data(pts[:, 0], pts[:, 1])
            self._alpha_drawn = alpha
        try:
            theta = self.robot.ik(x, y, alpha, self.mode.value)
        except Unreachable as exc:
            for artist in (self.drawing.outline, self.drawing.actuated, self.drawing.passive):
                artist.set_alpha(0.25)
            self._say(f"Unreachable: {exc}", error=True)
            return
        for artist in (self.drawing.outline, self.drawing.actuated, self.drawing.passive):
            artist.set_alpha(1.0)
        self.drawing.update(x, y, alpha, theta)
        t1, t2 = (float(v) for v in self.robot.singularity(x, y, alpha, self.mode.value))
        flag = ""
        if t1 < self.near_singular:
            flag += "\nNEAR A TYPE I SINGULARITY (a leg stretched or folded)"
        if abs(t2) < self.near_singular:
            flag += "\nNEAR A TYPE II SINGULARITY (the platform gains a freedom)"
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(theta))
        self._say(f"theta1..3 = [{deg}] deg\ntype I measure {t1:.3f}, type II measure {t2:+.3f}{flag}")


class TrajectoryPanel(Panel):
    """Scrub time along one of several trajectories and see the arm at that instant.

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
    >>> [round(float(c[-1]), 6) for c in panel.drawing.links.get_data_3d()]
    [200.0, 400.0, 300.0]
    """

    def __init__(self, arm, trajectories):
        super().__init__()
        self.arm = arm
        self.trajectories = dict(trajectories)
        ax = self.fig.add_subplot(projection="3d")
        arm_axes(ax, arm)
        self.ax = ax
        (self.path,) = ax.plot([], [], [], color="tab:green", lw=1.2, label="end-effector path")
        (self.keys,) = ax.plot([], [], [], "s", color="k", ms=4, label="keyframes")
        (self.obstacle,) = ax.plot([], [], [], color="tab:red", lw=0.5, alpha=0.6)
        self.drawing = ArmDrawing(ax, arm, frame_size=40)
        ax.legend(loc="upper left", fontsize=7)
        longest = max(tr.t[-1] for tr in self.trajectories.values())
        self.choice = W.Dropdown(options=list(self.trajectories), description="trajectory",
                                 style={"description_width": "6em"}, layout=W.Layout(width="22em"))
        self.choice.observe(self._on_choice, names="value")
        self.sliders["t"] = _slider("t", 0.0, 0.0, float(longest), 0.05, "s")
        self._shown = None
        self._finish(extra=[self.choice])

    def _on_choice(self, _change):
        traj = self.trajectories[self.choice.value]
        self.sliders["t"].max = float(traj.t[-1])
        self.redraw()

    def _update(self):
        traj = self.trajectories[self.choice.value]
        if self._shown is not traj:  # the static layers only change with the choice
            self.path.set_data_3d(*traj.p.T)
            keys = traj.p[[traj.at(tk) for tk in traj.keyframe_times]]
            self.keys.set_data_3d(*keys.T)
            sphere = traj.clearance.sphere if traj.clearance is not None else None
            wire = sphere_wireframe(*sphere) if sphere is not None else np.empty((0, 3))
            self.obstacle.set_data_3d(*wire.T)
            self._shown = traj
        i = traj.at(min(self.sliders["t"].value, traj.t[-1]))
        self.drawing.update(traj.q[i])
        x, y, z = traj.p[i]
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(traj.q[i]))
        self._say(f"t = {traj.t[i]:.2f} s of {traj.t[-1]:.2f} s\nend effector ({x:.1f}, {y:.1f}, {z:.1f}) mm\n"
                  f"theta1..5 = [{deg}] deg")


class ObstaclePanel(Panel):
    """Move a spherical obstacle between two poses; the avoidance path is planned again on every change.

    Sliders: the sphere's centre (mm), its radius R and the safe distance D
    (mm). The panel shows the minimum clearance of the end effector and of
    the links, or, when no plan exists (for instance the goal inside the
    sphere), says why.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> panel = ObstaclePanel(Lynxmotion(L3=0.0), [500, 250, 100, 0, 0], [500, 0, 100, 0, 0])
    >>> panel.sliders["cy"].value = 20.0          # the sphere swallows the goal
    >>> panel.error.startswith("No plan")
    True
    """

    def __init__(self, arm, start, goal, centre=(500.0, 125.0, 100.0), radius=50.0, safe=100.0, speed=20.0):
        super().__init__()
        self.arm = arm
        self.start, self.goal, self.speed = np.asarray(start, float), np.asarray(goal, float), speed
        ax = self.fig.add_subplot(projection="3d")
        arm_axes(ax, arm)
        self.ax = ax
        (self.path,) = ax.plot([], [], [], color="tab:green", lw=1.5, label="planned path")
        (self.sphere,) = ax.plot([], [], [], color="tab:red", lw=0.5, alpha=0.7, label="obstacle")
        ax.plot(*np.vstack([self.start[:3], self.goal[:3]]).T, "s", color="k", ms=4, label="start, goal")
        self.drawing = ArmDrawing(ax, arm, frame_size=40)
        ax.legend(loc="upper left", fontsize=7)
        for key, value in zip(("cx", "cy", "cz"), centre):
            self.sliders[key] = _slider(f"centre {key[1]}", float(value), -600, 600, 5.0, "mm")
        self.sliders["R"] = _slider("R", radius, 5, 200, 5.0, "mm")
        self.sliders["D"] = _slider("D", safe, 0, 200, 5.0, "mm")
        self.plan = None
        self._finish()

    def _update(self):
        import warnings

        from .obstacles import avoid_sphere

        s = self.sliders
        centre = np.array([s["cx"].value, s["cy"].value, s["cz"].value])
        R, D = s["R"].value, s["D"].value
        self.sphere.set_data_3d(*sphere_wireframe(centre, R).T)
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", UserWarning)
                plan = avoid_sphere(self.arm, self.start, self.goal, centre, R, D, self.speed, dt=0.1)
        except ValueError as exc:
            self.plan = None
            self.path.set_data_3d([], [], [])
            self.drawing.set_alpha(0.2)
            self._say(f"No plan: {exc}".replace("No plan: no plan: ", "No plan: "), error=True)
            return
        self.plan = plan
        self.drawing.set_alpha(1.0)
        self.path.set_data_3d(*plan.p.T)
        self.drawing.update(plan.q[len(plan.q) // 2])
        note = "\n".join(str(w.message) for w in caught)
        report = plan.clearance
        self._say(f"required clearance {report.required:.1f} mm\n"
                  f"end effector keeps {report.min_end:.1f} mm, links keep {report.min_link:.1f} mm\n"
                  f"path {plan.path_length():.0f} mm in {plan.duration:.1f} s" + (f"\n{note}" if note else ""))


class MinSnapPanel(Panel):
    """Minimum-snap trajectory through waypoints: order, time allocation, total time and one waypoint.

    The position, velocity and acceleration of every axis redraw on each
    change. With an ``arm``, the path is also followed by the IK; a path that
    leaves the workspace (or a waypoint out of reach) is reported in the panel.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> from kin.report import TABLE2
    >>> panel = MinSnapPanel(TABLE2[:, :3], arm=Lynxmotion(L3=0.0))
    >>> panel.sliders["x"].value = 750.0                  # K2 pulled out of reach
    >>> "leaves the workspace" in panel.error
    True
    """

    figsize = (6.0, 5.0)

    def __init__(self, waypoints, arm=None, moving=2, total=8.0):
        super().__init__()
        self.waypoints = np.array(waypoints, dtype=float)
        self.arm, self.moving = arm, moving
        self.axes = [self.fig.add_subplot(3, 1, i + 1) for i in range(3)]
        colours = ("tab:red", "tab:green", "tab:cyan")
        self.lines = [[ax.plot([], [], color=c, label=f"{n}")[0] for c, n in zip(colours, "xyz")] for ax in self.axes]
        (self.marks,) = self.axes[0].plot([], [], "ks", ms=3)
        for ax, label in zip(self.axes, ("position [mm]", "velocity [mm/s]", "acceleration [mm/s^2]")):
            ax.set_ylabel(label, fontsize=8)
            ax.grid(True)
        self.axes[0].legend(fontsize=7, ncol=3, loc="upper right")
        self.axes[-1].set_xlabel("t [s]")
        self.order = W.Dropdown(options=[5, 7, 9], value=7, description="order",
                                style={"description_width": "6em"}, layout=W.Layout(width="14em"))
        self.allocation = W.ToggleButtons(options=["equal", "distance", "optimal"], description="times")
        self.allocation.style.button_width = "6.5em"
        self.sliders["total"] = _slider("T total", total, 2.0, 20.0, 0.5, "s")
        for key, v in zip("xyz", self.waypoints[moving]):
            self.sliders[key] = _slider(f"K{moving} {key}", float(v), -700.0, 700.0, 5.0, "mm")
        for w in (self.order, self.allocation):
            w.observe(self._on_change, names="value")
        self.trajectory = None
        self._finish(extra=[self.order, self.allocation])

    def _update(self):
        from .minsnap import allocate_times, min_snap

        W = self.waypoints.copy()
        W[self.moving] = [self.sliders[k].value for k in "xyz"]
        total = self.sliders["total"].value
        T = allocate_times(W, total, self.allocation.value)
        try:
            traj = min_snap(W, T, order=self.order.value, method="fast" if self.order.value == 7 else "cvxpy")
        except ValueError as exc:
            self._say(f"No trajectory: {exc}", error=True)
            return
        self.trajectory = traj
        t = np.linspace(0.0, total, 400)
        for ax, lines, nu in zip(self.axes, self.lines, range(3)):
            values = traj(t, nu)
            for i, line in enumerate(lines):
                line.set_data(t, values[:, i])
            ax.relim()
            ax.autoscale_view()
        self.marks.set_data(traj.breaks, W[:, 0])
        text = (f"durations {np.array2string(T, precision=2)} s\nsnap cost {traj.snap_cost():.4g} mm^2/s^7\n"
                f"peak speed {np.linalg.norm(traj(t, 1), axis=1).max():.1f} mm/s")
        if self.arm is not None:
            poses = np.column_stack([traj(t), np.zeros((len(t), 2))])
            try:
                joint_path(self.arm, poses, t, name="minimum-snap path")
            except Unreachable as exc:
                self._say(text + f"\nthe path leaves the workspace: {exc}", error=True)
                return
            text += "\nthe arm can follow it (IK at 400 samples, joint ranges kept)"
        self._say(text)
