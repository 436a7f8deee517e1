"""Slider panels for the notebooks: one line to build, redrawn in place, and they never raise.

A panel owns a matplotlib figure, a dict of ``sliders`` (:class:`Slider`), a
``message`` area and a reset button. Moving a slider calls the panel's
update, which moves the existing artists and repaints only them over a cached
picture of the axes (:class:`kin.plotting.Blitter`); in JupyterLab the canvas
is an ipympl widget, which sends the changed pixels to the browser. Without
a front end (nbval, nbconvert, tests) the same code runs and nothing is
painted until a picture is asked for, so a notebook can set
``panel.sliders[name].value`` and assert on the drawn data. Angles are in
degrees on the slider labels only; everything passed to :mod:`kin` is in
radians and millimetres.

Three rules keep the browser and the kernel in step:

* A value set from code is final. ipywidgets' ``FloatSlider`` view moves its
  noUiSlider handle to every value the kernel sends, reads the handle back
  (rounded to the step, and through a percentage of the range:
  ``20.0`` comes back as ``20.000000000000114`` on [-600, 600]) and, as the
  two differ, sends the read-back value to the kernel as if the student had
  moved it. While the kernel is busy (Run All) ipywidgets holds that message
  and delivers it when the kernel goes idle, after the later sets of the
  same cell: the kernel ends on the stale value. A :class:`Slider` therefore
  keeps its value in the kernel and shows it on an integer track (an
  ``IntSlider`` of step indices, whose read-back is exact) beside a box to
  type into, so a set from code is never echoed back.
* A move from the browser gets a fast frame (the moving artists only, the
  expensive checks skipped) and, once the slider rests for
  :attr:`Panel.settle_delay`, the full update. ipywidgets sends a slider's
  next value only when the kernel has handled the last one, so a drag never
  queues stale values; the frame is drawn just after the kernel has said so,
  so that the next value travels while this one is drawn.
* A callback never raises: a bad value (NaN, an unreachable target, two
  waypoints on top of each other) is explained in the message area.
"""

from __future__ import annotations

import asyncio
import base64
import html
import io
import math
import sys
import time
import warnings
import weakref
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from typing import Any, ClassVar, Literal

import ipywidgets as W
import matplotlib
import numpy as np
import traitlets
from IPython import get_ipython
from matplotlib.artist import Artist
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.image import imsave
from mpl_toolkits.mplot3d.axes3d import Axes3D
from PIL import Image

from .angles import wrap
from .errors import Unreachable
from .lynx import Lynxmotion
from .minsnap import MinSnapTrajectory, allocate_times, min_snap
from .obstacles import avoid_sphere
from .parallel import MODES, Planar3RRR
from .plotting import (
    BOX_3D,
    ELLIPSE_SECONDS,
    LEGEND_PT,
    ArmDrawing,
    Blitter,
    MinSnapDrawing,
    Planar3RRRDrawing,
    WorkspaceOutline,
    WristReach,
    arm_axes,
    figure_png,
    legend_labels,
    legend_of_visible,
    line3d,
    sphere_wireframe,
    velocity_ellipse_points,
)
from .trajectory import Trajectory, joint_path

# Importing ipympl makes it matplotlib's backend (its __init__ calls matplotlib.use), so every later figure of
# the notebook would become a widget (and the notebook several times larger). The panels only need its canvas
# class: the backend the notebook chose is put back.
_BACKEND = dict.__getitem__(matplotlib.rcParams, "backend")  # as set, without resolving "auto"
_FALLBACK = matplotlib.rcParams["backend_fallback"]
from ipympl.backend_nbagg import Canvas, FigureManager  # noqa: E402

if dict.__getitem__(matplotlib.rcParams, "backend") != _BACKEND:
    if "matplotlib.pyplot" in sys.modules and isinstance(_BACKEND, str):
        matplotlib.use(_BACKEND)
    else:
        dict.__setitem__(matplotlib.rcParams, "backend", _BACKEND)
matplotlib.rcParams["backend_fallback"] = _FALLBACK

__all__ = [
    "MINIMISED",
    "STATIC_HINT",
    "ArmPanel",
    "IKPanel",
    "MinSnapPanel",
    "ObstaclePanel",
    "Panel",
    "ParallelPanel",
    "Slider",
    "TrajectoryPanel",
    "live_panels",
]

STATIC_HINT = "run this cell (or Run All) to use the sliders"

# Sizes for a 1440 x 900 laptop screen: JupyterLab's output area is about 1000 px wide with the file
# browser open; the controls take 455 px (label, a track of >= 250 px, a box to type into), the figure the rest.
LABEL_WIDTH = "7.5em"
TRACK_WIDTH = "270px"
BOX_WIDTH = "5.5em"
CONTROLS_WIDTH = "455px"
FONT_PX = 12
LEGEND_3D = {"loc": "upper left", "bbox_to_anchor": (0.05, 0.99)}  # inside the figure: the 3D axes overhang it

# Shown only where ipywidgets marks a view disconnected: a panel restored from the widget state saved with
# the notebook, or after the kernel died. ipywidgets' broken-chain icon on every control is hidden.
_OFFLINE_HTML = (
    "<style>.kin-offline{display:none}"
    ".jupyter-widgets-disconnected .kin-offline{display:block;color:#7a4d00;background:#fff4d6;"
    "border:1px solid #f0c36d;padding:2px 8px;font-size:13px;line-height:1.5;white-space:normal}"
    ".kin-panel .jupyter-widgets-disconnected::before,.kin-panel.jupyter-widgets-disconnected::before"
    "{display:none}</style>"
    f"<div class='kin-offline'>Saved picture: {STATIC_HINT}.</div>"
)

_PANELS: weakref.WeakValueDictionary[str, Panel] = weakref.WeakValueDictionary()
_COUNTER = iter(range(1, 1 << 62))


def live_panels() -> dict[str, Panel]:
    """Every panel of this kernel that still exists, by its id (the ``kin-id-...`` CSS class of its root widget).

    The browser tests use it to find the panel behind a view on the page.
    """
    return dict(_PANELS)


def _sync_pictures() -> None:
    """After every cell: store the current picture of each panel that changed (see :meth:`Panel.sync_picture`)."""
    for panel in list(_PANELS.values()):
        panel.sync_picture()


def _hook_cells() -> None:
    shell = get_ipython()
    if shell is not None and _sync_pictures not in shell.events.callbacks["post_execute"]:
        shell.events.register("post_execute", _sync_pictures)


class FastCanvas(Canvas):
    """ipympl's canvas, sending its pictures as PNG compressed for speed (zlib level 1).

    The pictures cross a local socket, not a network: zlib level 1 encodes a
    frame in about half the time of the default (about 7 instead of 13 ms for
    a 530 x 510 px panel, for 1.7x the bytes), and the encoding is most of what
    a dragged slider costs the kernel (``make bench``).
    """

    def get_diff_image(self) -> bytes | None:
        # matplotlib's FigureCanvasWebAggCore.get_diff_image (3.8-3.11), with compress_level=1
        if not all(hasattr(self, a) for a in ("_png_is_old", "_force_full", "_last_buff")):
            return super().get_diff_image()  # another matplotlib: its own encoding
        if not self._png_is_old:
            return None
        pixels = np.asarray(self.get_renderer().buffer_rgba())
        buff = pixels.view(np.uint32).squeeze(2)
        if self._force_full or buff.shape != self._last_buff.shape or (pixels[:, :, 3] != 255).any():
            self.set_image_mode("full")
            output = buff
        else:
            self.set_image_mode("diff")
            output = np.where(buff != self._last_buff, buff, 0)
        self._last_buff = buff.copy()
        self._force_full = False
        self._png_is_old = False
        data = output.view(dtype=np.uint8).reshape((*output.shape, 4))
        with io.BytesIO() as png:
            Image.fromarray(data).save(png, format="png", compress_level=1)
            return png.getvalue()


def _canvas(fig: Figure) -> FastCanvas:
    """An ipympl canvas widget for ``fig``: no header, footer, toolbar or resize handle."""
    canvas = FastCanvas(fig)
    FigureManager(canvas, 0)  # gives the canvas a manager to send its pictures through
    canvas.header_visible = False
    canvas.footer_visible = False
    canvas.resizable = False
    canvas.toolbar_visible = False
    canvas.capture_scroll = False  # the page scrolls over the figure as anywhere else
    return canvas


def _running_loop() -> asyncio.AbstractEventLoop | None:
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


def _digits(step: float) -> int:
    """Decimals that represent every multiple of ``step`` (plus two for floating-point slack)."""
    return max(0, -math.floor(math.log10(step))) + 2


class Slider(W.HBox):
    """A labelled slider for one number in physical units: a track to drag, a box to type into.

    The value lives in the kernel (``value``, ``min``, ``max``, ``step``, as
    ipywidgets' ``FloatSlider`` has them); the track is an ``IntSlider`` over
    the step indices and the box a ``BoundedFloatText``. A value set from code
    is kept exactly (``22.918`` stays ``22.918``, the track shows the nearest
    step) and never sent back by the browser; out-of-range values are clamped
    and NaN is kept, for the panel to explain.

    Parameters
    ----------
    label, unit : str
        Shown as ``"label [unit]"``.
    value, lo, hi, step : float
        Initial value, range and step of the track, in ``unit``.

    Attributes
    ----------
    user : bool
        True while a change that came from the browser (track or box) is being handled.
    track : ipywidgets.IntSlider
    box : ipywidgets.BoundedFloatText

    Examples
    --------
    >>> s = Slider("x", 20.0, -600.0, 600.0, 5.0, "mm")
    >>> s.value = 22.918
    >>> s.value, s.track.value              # exact in the kernel; the track shows the nearest step
    (22.918, 125)
    >>> s.track.value = 130                 # what a drag in the browser does
    >>> s.value
    50.0
    >>> s.value = 1e9                       # clamped, as a FloatSlider is
    >>> s.value
    600.0
    """

    value = traitlets.CFloat(0.0)
    min = traitlets.CFloat(0.0)
    max = traitlets.CFloat(1.0)
    step = traitlets.CFloat(1.0)

    def __init__(self, label: str, value: float, lo: float, hi: float, step: float, unit: str) -> None:
        if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo and step > 0 and math.isfinite(step)):
            raise ValueError(f"a slider needs a finite range lo < hi and a step > 0, got [{lo}, {hi}] step {step}")
        self.label, self.unit = label, unit
        self.user = False
        self._syncing = True
        self._digits = _digits(step)
        self.track = W.IntSlider(
            value=0,
            min=0,
            max=self._steps(lo, hi, step),
            step=1,
            readout=False,
            continuous_update=True,
            layout=W.Layout(width=TRACK_WIDTH),
        )
        self.box = W.BoundedFloatText(value=lo, min=lo, max=hi, step=step, layout=W.Layout(width=BOX_WIDTH))
        self.name = W.Label(f"{label} [{unit}]", layout=W.Layout(width=LABEL_WIDTH))
        super().__init__(children=[self.name, self.track, self.box], layout=W.Layout(align_items="center"))
        self.add_class("kin-slider")
        self.set_trait("step", step)
        self.set_trait("min", lo)
        self.set_trait("max", hi)
        self._syncing = False
        self.value = value
        self._show(self.value)
        self.track.observe(self._from_track, names="value")
        self.box.observe(self._from_box, names="value")

    @staticmethod
    def _steps(lo: float, hi: float, step: float) -> int:
        return max(1, round((hi - lo) / step))

    def _index(self, value: float) -> int:
        return int(min(max(round((value - self.min) / self.step), 0), self.track.max))

    @traitlets.validate("value")
    def _clamp(self, proposal: Any) -> float:
        v = float(proposal["value"])
        return v if math.isnan(v) else min(max(v, self.min), self.max)

    @traitlets.observe("value")
    def _on_value(self, change: Any) -> None:
        if not self._syncing:
            self._show(change["new"])

    @traitlets.observe("min", "max", "step")
    def _on_limits(self, change: Any) -> None:
        if self._syncing:
            return
        self._syncing = True
        try:
            self._digits = _digits(self.step)
            with self.box.hold_trait_notifications():
                self.box.max, self.box.min, self.box.step = self.max, self.min, self.step
            self.track.max = self._steps(self.min, self.max, self.step)
        finally:
            self._syncing = False
        clamped = self._clamp({"value": self.value})
        if clamped != self.value:
            self.value = clamped
        else:
            self._show(self.value)

    def _show(self, value: float) -> None:
        """Put ``value`` on the track and in the box (NaN leaves both where they are: JSON has no NaN)."""
        if not math.isfinite(value):
            return
        self._syncing = True
        try:
            self.track.value = self._index(value)
            self.box.value = round(value, self._digits)
        finally:
            self._syncing = False

    def _from_track(self, change: Any) -> None:
        if not self._syncing:
            self._set_from_browser(round(self.min + change["new"] * self.step, self._digits))

    def _from_box(self, change: Any) -> None:
        if not self._syncing:
            self._set_from_browser(float(change["new"]))

    def _set_from_browser(self, value: float) -> None:
        self.user = True
        try:
            self.value = value
        finally:
            self.user = False


def _row(label: str, widget: W.Widget) -> W.HBox:
    """A control with a label in the sliders' label column."""
    return W.HBox([W.Label(label, layout=W.Layout(width=LABEL_WIDTH)), widget], layout=W.Layout(align_items="center"))


def _toggles(options: Sequence[Any], value: Any = None, width: str = "5.5em") -> W.ToggleButtons:
    widget = W.ToggleButtons(options=list(options), value=value if value is not None else options[0])
    widget.style.button_width = width
    return widget


def _chosen(widget: W.ValueWidget) -> Any:
    """The value of a choice control: one of the options the panel gave it (the Literal its kin call takes)."""
    return widget.value


def _static_html(png: bytes, name: str) -> str:
    """What a notebook shows where the panel cannot run: the picture and how to bring it to life."""
    data = base64.b64encode(png).decode("ascii")
    return (
        f"<div class='kin-static'><p class='kin-hint' style='margin:0 0 4px 0;padding:3px 8px;color:#7a4d00;"
        f"background:#fff4d6;border:1px solid #f0c36d;display:inline-block'>{html.escape(name)}: a picture "
        f"only - {STATIC_HINT}.</p><br><img src='data:image/png;base64,{data}' alt='{html.escape(name)}'></div>"
    )


class Panel:
    """Base class: a figure, its sliders, choice controls, a reset button and a message line.

    Subclasses create ``self.sliders`` (name -> :class:`Slider`), register
    their other controls in ``self.choices`` (name -> widget with a
    ``value``), create the artists, then call :meth:`_finish` with the
    artists that move; they implement :meth:`_update`.

    Attributes
    ----------
    error : str or None
        The text of the friendly error the panel shows, or None.
    last_redraw_ms : float
        Wall time of the last update and repaint in the kernel (ms).
    frames, full_draws : int
        Pictures sent to the browser, and how many of them were full draws (not blits).
    """

    figsize: ClassVar[tuple[float, float]] = (5.3, 5.1)
    dpi: ClassVar[float] = 100.0
    settle_delay: ClassVar[float] = 0.06  # s of rest after a move from the browser before the full update
    picture_delay: ClassVar[float] = 0.3  # s of rest before the picture is stored (panels without a full update)
    deferred: ClassVar[bool] = False  # True if the fast update skips work that the full one does
    constrained: ClassVar[bool] = True  # matplotlib's constrained layout, once (3D panels place their axes)
    draw_after_reply: ClassVar[bool] = True  # draw a browser's move after the kernel's reply (see _frame_soon)

    def __init__(self) -> None:
        self.fig = Figure(figsize=self.figsize, dpi=self.dpi, layout="constrained" if self.constrained else None)
        self.canvas = _canvas(self.fig)
        self.sliders: dict[str, Slider] = {}
        self.choices: dict[str, Any] = {}
        self.message = W.HTML(layout=W.Layout(width="100%"))
        self.error: str | None = None
        self.last_redraw_ms = float("nan")
        self.frames = 0
        self.full_draws = 0
        self.reset_button = W.Button(
            description="reset", icon="undo", tooltip="the first values and view again", layout=W.Layout(width="7em")
        )
        self.buttons: list[W.Widget] = [self.reset_button]
        self.id = f"p{next(_COUNTER)}"
        self._blitter: Blitter | None = None
        self._holding = 0
        self._dirty = False
        self._force_full = False
        self._frame_pending = False
        self._browser = False  # True while a change from the browser is being drawn
        self._picture_stale = True
        self._settle_handle: asyncio.TimerHandle | None = None
        self._first: dict[str, Any] = {}
        self._legend_shown: dict[int, tuple[str, ...]] = {}
        self._views: list[tuple[Axes3D, tuple[float, float, float], list[tuple[float, ...]]]] = []

    # ------------------------------------------------------------------ building
    def _finish(self, moving: Sequence[Artist], *, rows: Sequence[W.Widget] = (), caption: str = "") -> None:
        """Lay out the panel, hook the controls, draw the first state."""
        offline = W.HTML(_OFFLINE_HTML, layout=W.Layout(margin="0"))
        controls = W.VBox(
            [offline, *self.sliders.values(), *rows, W.HBox(self.buttons), self.message],
            layout=W.Layout(width=CONTROLS_WIDTH, min_width=CONTROLS_WIDTH),
        )
        view = self.canvas
        figure = W.VBox(
            [view] + ([W.HTML(f"<span style='font-size:{FONT_PX}px;color:#555'>{caption}</span>")] if caption else [])
        )
        self.widget = W.HBox([controls, figure], layout=W.Layout(flex_flow="row wrap", align_items="flex-start"))
        for cls in ("kin-panel", f"kin-{type(self).__name__}", f"kin-id-{self.id}"):
            self.widget.add_class(cls)
        _PANELS[self.id] = self
        _hook_cells()
        for s in self.sliders.values():
            s.observe(self._on_slider, names="value")
        for c in self.choices.values():
            c.observe(self._on_choice, names="value")
        self.reset_button.on_click(lambda _button: self.reset())
        self._first = self.state()
        self._views = [
            (ax, (float(ax.elev), float(ax.azim), float(ax.roll)), [ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
            for ax in self.fig.axes
            if isinstance(ax, Axes3D)
        ]
        self._blitter = Blitter(self.fig, moving)
        self._run(settle=True, draw=False)
        self._legends()
        self.fig.canvas.draw()  # the constrained layout, once
        self.fig.set_layout_engine("none")  # later redraws keep it

    # ------------------------------------------------------------------ state
    @property
    def first(self) -> dict[str, Any]:
        """The value of every slider and choice control when the panel was made: what :meth:`reset` restores."""
        return dict(self._first)

    def state(self) -> dict[str, Any]:
        """The value of every slider and choice control, by name."""
        return {**{k: s.value for k, s in self.sliders.items()}, **{k: c.value for k, c in self.choices.items()}}

    def reset(self) -> None:
        """Every control back to its first value, the 3D views back to their first angles and zoom."""
        for ax, (elev, azim, roll), (xl, yl, zl) in self._views:
            ax.view_init(elev, azim, roll)
            ax.set_xlim(xl)
            ax.set_ylim(yl)
            ax.set_zlim(zl)
        self._force_full = True  # the view may have changed: draw the axes again
        with self.hold():
            for name, value in self._first.items():
                (self.sliders[name] if name in self.sliders else self.choices[name]).value = value
            self._dirty = True

    @contextmanager
    def hold(self) -> Iterator[None]:
        """Change several controls and update once, at the end."""
        self._holding += 1
        try:
            yield
        finally:
            self._holding -= 1
            if not self._holding and self._dirty:
                self._dirty = False
                self._run(settle=True)

    # ------------------------------------------------------------------ events
    def _on_slider(self, change: Any) -> None:
        if self._holding:
            self._dirty = True
        elif change["owner"].user:
            self._frame_soon()
        else:
            self._run(settle=True)

    def _frame_soon(self) -> None:
        """Draw a move from the browser just after the kernel has told the browser it is free.

        ipywidgets sends a slider's next value only when the kernel reports it has handled the last one;
        drawing after that report lets the next value travel while this frame is drawn, and moves that
        arrive before the frame runs make one frame, of the latest value.
        """
        loop = _running_loop()
        if loop is None or not self.draw_after_reply:  # no event loop (a test driving the track): at once
            self._frame()
        elif not self._frame_pending:
            self._frame_pending = True
            loop.call_soon(self._frame)

    def _frame(self) -> None:
        self._frame_pending = False
        self._browser = True
        try:
            self._run(settle=not self.deferred)
        finally:
            self._browser = False
        self._settle_later()

    def _on_choice(self, _change: Any) -> None:
        if self._holding:
            self._dirty = True
        else:
            self._run(settle=True)

    def _settle_later(self) -> None:
        """Once the browser's changes have rested, run the full update (``settle_delay``) and store the picture."""
        if self._settle_handle is not None:
            self._settle_handle.cancel()
        loop = _running_loop()
        if loop is None:  # no event loop (a test driving the track directly): settle at once
            self._settle()
        else:
            delay = self.settle_delay if self.deferred else self.picture_delay
            self._settle_handle = loop.call_later(delay, self._settle)

    def _settle(self) -> None:
        self._settle_handle = None
        if self.deferred:
            self._browser = True
            try:
                self._run(settle=True)
            finally:
                self._browser = False
        self._rested()
        self.sync_picture()

    def _rested(self) -> None:
        """After a change from code, or once the browser's changes have rested (see :class:`TrajectoryPanel`)."""

    def sync_picture(self) -> None:
        """Keep the picture in the canvas widget's state (ipympl's ``_data_url``), which is saved with the notebook.

        A notebook saved and opened again shows each panel as it was left.
        ipympl's browser side only stores the picture *before* its last frame,
        so the kernel stores the current one: when a change from the browser
        has rested, and after every cell (an IPython ``post_execute`` hook),
        for the panels that changed.
        """
        canvas: Any = self.canvas
        if not self._picture_stale:
            return
        self._picture_stale = False
        try:
            if not self._front_end():
                FigureCanvasAgg.draw(canvas)  # nothing has been painted without a browser
            buf = io.BytesIO()
            imsave(buf, np.asarray(canvas.buffer_rgba()), format="png")
            url = "data:image/png;base64," + base64.b64encode(buf.getvalue()).decode("ascii")
            syncing = canvas.syncing_data_url
            canvas.syncing_data_url = True  # ipympl sends its _data_url only while this is set
            try:
                canvas._data_url = url
            finally:
                canvas.syncing_data_url = syncing
        except Exception as exc:  # never raise out of a callback or a hook
            self._say(f"The panel could not store its picture: {type(exc).__name__}: {exc}", error=True)

    @property
    def settled(self) -> bool:
        """True when no frame, full update or background work is waiting (what a benchmark waits for)."""
        return not self._frame_pending and self._settle_handle is None and not self._working()

    def _working(self) -> bool:
        """Whether work for the panel runs in the background (see :class:`MinSnapPanel`)."""
        return False

    def redraw(self) -> None:
        """Recompute everything from the controls (the full update) and repaint."""
        self._run(settle=True)

    # ------------------------------------------------------------------ the update
    def _run(self, *, settle: bool, draw: bool = True) -> None:
        start = time.perf_counter()
        full = False
        self._picture_stale = True
        try:
            bad = next((s for s in self.sliders.values() if not math.isfinite(s.value)), None)
            if bad is not None:
                self._show_invalid()
                self._say(
                    f"{bad.label} = {bad.value} is not a number: type a value between {bad.min:g} and "
                    f"{bad.max:g} {bad.unit}.",
                    error=True,
                )
            else:
                full = self._update(settle=settle)
        except Exception as exc:  # a callback never raises: the panel says what went wrong
            self._say(f"The panel could not update: {type(exc).__name__}: {exc}", error=True)
            full = True
        if not self._browser:
            self._rested()
        if draw:
            full, self._force_full = full or self._force_full, False
            try:
                self._draw(full)
            except Exception as exc:
                self._say(f"The panel could not draw: {type(exc).__name__}: {exc}", error=True)
        self.last_redraw_ms = 1e3 * (time.perf_counter() - start)

    def _update(self, settle: bool) -> bool:  # pragma: no cover - abstract
        """Move the artists to the controls' values; return True if the axes themselves changed."""
        raise NotImplementedError

    def _show_invalid(self) -> None:
        """Fade what is drawn: it no longer shows the controls' values."""

    def _legends(self) -> None:
        """Make the legends that name what the first update drew."""

    def _relegend(self, ax: Any, artists: Sequence[Artist], **kwargs: Any) -> None:
        """A legend naming only what is drawn, made again when that changes.

        The legend is one of the moving artists (:meth:`kin.plotting.Blitter.swap`), so an artist appearing or
        vanishing is repainted like a move, with no full draw.
        """
        shown = legend_labels(artists)
        if shown != self._legend_shown.get(id(ax)):
            self._legend_shown[id(ax)] = shown
            old = ax.get_legend()
            new = legend_of_visible(ax, artists, **kwargs)
            if self._blitter is not None:
                self._blitter.swap(old, new)

    def _axes3d(self, arm: Lynxmotion) -> Axes3D:
        """The figure's 3D axes, holding every pose of ``arm``, placed to fill the figure."""
        ax = self.fig.add_subplot(projection="3d")
        assert isinstance(ax, Axes3D)
        arm_axes(ax, arm)
        ax.set_position(BOX_3D)
        return ax

    def _front_end(self) -> bool:
        """Whether a browser view has told the canvas it is there (ipympl's ``initialized``)."""
        return not self.canvas.syncing_data_url

    def _draw(self, full: bool) -> None:
        """Send the new picture: the moving artists over the cached axes, or a full draw."""
        if not self._front_end():
            return  # no browser: the picture is drawn when one is asked for (png(), display)
        self.frames += 1
        if full or self._blitter is None or not self._blitter.blit():
            self.full_draws += 1
            self.canvas.draw()

    def _say(self, text: str, *, error: bool = False) -> None:
        self.error = text if error else None
        colour = "#b00020" if error else "#333"
        # JupyterLab breaks an output's <pre> anywhere (word-break: break-all): here only between words
        style = (
            f"color:{colour}; white-space:pre-wrap; word-break:normal; overflow-wrap:break-word; "
            f"font-size:{FONT_PX}px; margin:2px 0"
        )
        self.message.value = f"<pre class='kin-message' style='{style}'>{html.escape(text)}</pre>"

    # ------------------------------------------------------------------ pictures and timing
    def time_redraw(self, repeats: int = 10, *, full: bool = False) -> float:
        """Median wall time (ms) of what one slider move costs in the kernel.

        The update and the repaint: the moving artists over the cached axes
        (what a drag gets), or with ``full`` the full update and a full draw.
        """
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            changed = self._update(settle=full)
            canvas = self.fig.canvas
            if full or changed or self._blitter is None or not self._blitter.blit(push=False):
                assert isinstance(canvas, FigureCanvasAgg)
                FigureCanvasAgg.draw(canvas)  # the render alone, without ipympl's send
            times.append(time.perf_counter() - start)
        return 1e3 * float(np.median(times))

    def png(self) -> bytes:
        """The figure as PNG bytes (what a static page shows)."""
        return figure_png(self.fig, self.dpi)

    def _repr_mimebundle_(self, **kwargs: Any) -> dict[str, Any]:
        # ipympl's own display sets the canvas size and first image that its front-end view starts from
        # (without them the view draws a broken image at 0 x 0 px); its PNG is the static picture
        first: Any = self.canvas._repr_mimebundle_(**kwargs)
        png = base64.b64decode(first["image/png"])
        bundle: Any = self.widget._repr_mimebundle_(**kwargs)
        data: dict[str, Any] = dict(bundle[0] if isinstance(bundle, tuple) else bundle)
        name = type(self).__name__
        # JupyterLab shows the widget when it can, else the first safe type: text/html, a picture and the hint
        data["text/html"] = _static_html(png, name)
        data["text/plain"] = f"{name}: {STATIC_HINT}"
        return data


# ============================================================================ the arm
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

    constrained: ClassVar[bool] = False

    def __init__(self, arm: Lynxmotion, q: Sequence[float] = (0.0, np.pi / 4, -np.pi / 2, 0.0, 0.0)) -> None:
        super().__init__()
        self.arm = arm
        self.ax = ax = self._axes3d(arm)
        self.drawing = ArmDrawing(ax, arm, q)
        deg = np.degrees(np.asarray(q, float))
        # theta2 reaches past its range [0, 180] deg so that a student sees what the real arm cannot do
        ranges = [(0, 360), (-90, 270), (-180, 180), (-180, 180), (-180, 180)]
        for i, ((lo, hi), v) in enumerate(zip(ranges, deg), start=1):
            self.sliders[f"theta{i}"] = Slider(f"θ{i}", float(np.clip(v, lo, hi)), lo, hi, 1.0, "deg")
        # the velocity ellipse (issue 12): one line, moved in place with the arm
        self.ellipse = line3d(ax, [], [], [], color="tab:purple", lw=1.5, label="velocity ellipse")
        try:
            self.outline: WorkspaceOutline | None = WorkspaceOutline(ax, arm)
        except ValueError:  # a limited theta1, theta3 or theta4: no exact section to draw
            self.outline = None
        self.workspace = self.choices["workspace"] = W.ToggleButton(
            False,
            description="workspace",
            disabled=self.outline is None,
            tooltip="the exact workspace boundary in the arm's vertical plane"
            if self.outline is not None
            else "needs full turns of theta1, theta3 and theta4",
            layout=W.Layout(width="8em"),
        )
        extra = [self.outline.line] if self.outline is not None else []
        self._finish(
            [*self.drawing.artists, self.ellipse, *extra],
            rows=[_row("show", self.workspace)],
            caption=f"purple: velocity ellipse in the arm's plane (mm moved in {ELLIPSE_SECONDS:g} s at "
            f"|(θ2', θ3', θ4')| = 1 rad/s); drag the figure to turn the view, right-drag to zoom",
        )

    def q(self) -> np.ndarray:
        """Joint angles from the sliders (rad), shape (5,)."""
        return np.radians([self.sliders[f"theta{i}"].value for i in range(1, 6)])

    def _show_invalid(self) -> None:
        self.drawing.set_alpha(0.25)

    def _named(self) -> list[Artist]:
        """What the legend may name, in order."""
        named: list[Artist] = [self.ellipse]
        return named + ([self.outline.line] if self.outline is not None else [])

    def _update(self, settle: bool) -> bool:
        q = self.q()
        self.drawing.update(q)
        self.ellipse.set_data_3d(*velocity_ellipse_points(self.arm, q).T)
        if self.outline is not None:
            self.outline.line.set_visible(bool(self.workspace.value))
            self.outline.update(float(q[0]))
        self._relegend(self.ax, self._named(), **LEGEND_3D)
        pose = self.arm.fk(q)
        rows = "\n".join("  [" + " ".join(f"{v:8.3f}" for v in row) + "]" for row in self.drawing.transforms[-1])
        singular = self.arm.singularity(q, tol=1e-3)
        text = (
            f"x, y, z = {pose[0]:.1f}, {pose[1]:.1f}, {pose[2]:.1f} mm\n"
            f"psi = {np.degrees(pose[3]):.1f} deg, mu = {np.degrees(pose[4]):.1f} deg\n"
            f"|det J| = {self.arm.manipulability(q):.4g} mm^3"
            f"{f' (singular: {singular})' if singular else ''}\n\nT05 =\n{rows}"
        )
        inside = bool(self.arm.within_limits(q))
        self.drawing.set_alpha(1.0 if inside else 0.35)
        if not inside:
            lo, hi = np.degrees(self.arm.limits[1])
            self._say(
                f"Outside the joint ranges: theta2 = {np.degrees(q[1]):.0f} deg, the shoulder turns only "
                f"within [{lo:g}, {hi:g}] deg, so a real arm cannot take this pose.\n\n" + text,
                error=True,
            )
        else:
            self._say(text)
        return False


class IKPanel(Panel):
    """Target sliders (x, y, z, psi, mu) and branch selectors; the arm follows the chosen solution.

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
    >>> len(panel.frame_solutions), sum(g.links.get_visible() for g in panel.ghosts)
    (4, 3)
    """

    constrained: ClassVar[bool] = False
    # the other elbow of the same shoulder; the other shoulder, whose links run along the drawn arm's (theta1
    # turned by 180 deg, the upper arm leaning back): dashed, painted over the drawn arm so that it shows
    ghost_styles: ClassVar[tuple[dict[str, Any], ...]] = (
        {"color": "tab:blue", "lw": 2, "ms": 3, "alpha": 0.4, "label": "same frame: other elbow"},
        {
            "color": "tab:purple",
            "lw": 2,
            "ls": (0, (3, 3)),
            "ms": 3,
            "alpha": 0.8,
            "label": "same frame: other shoulder",
        },
        {"color": "tab:purple", "lw": 2, "ls": (3, (3, 3)), "ms": 3, "alpha": 0.8, "label": "_other shoulder"},
    )

    def __init__(self, arm: Lynxmotion, pose: Sequence[float] = (350.0, 300.0, 250.0, 0.0, 0.0)) -> None:
        super().__init__()
        self.arm = arm
        self.ax = ax = self._axes3d(arm)
        self.drawing = ArmDrawing(ax, arm)
        self.ghosts = [ArmDrawing(ax, arm, frames=False, **style) for style in self.ghost_styles]
        self.reach = WristReach(ax, arm)
        try:
            self.outline: WorkspaceOutline | None = WorkspaceOutline(ax, arm)
        except ValueError:  # a limited theta1, theta3 or theta4: no exact section to draw
            self.outline = None
        self.target = line3d(ax, [], [], [], "x", color="tab:red", ms=8, mew=2, label="target")
        self.frame_solutions = np.empty((0, 5))
        reach = arm.L1 + arm.L2 + arm.L3
        x, y, z, psi, mu = pose
        self.sliders["x"] = Slider("x", x, -reach, reach, 5.0, "mm")
        self.sliders["y"] = Slider("y", y, -reach, reach, 5.0, "mm")
        self.sliders["z"] = Slider("z", z, arm.d1 - reach, arm.d1 + reach, 5.0, "mm")
        self.sliders["psi"] = Slider("ψ", float(np.degrees(psi)), -180, 180, 1.0, "deg")
        self.sliders["mu"] = Slider("μ", float(np.degrees(mu)), -180, 180, 1.0, "deg")
        self.shoulder = self.choices["shoulder"] = _toggles(["front", "back"])
        self.elbow = self.choices["elbow"] = _toggles(["up", "down"])
        self.same_frame = self.choices["same_frame"] = W.ToggleButton(
            False,
            description="same frame",
            tooltip="the other joint solutions that reach the same frame {5}",
            layout=W.Layout(width="8em"),
        )
        self.workspace = self.choices["workspace"] = W.ToggleButton(
            False,
            description="workspace",
            disabled=self.outline is None,
            tooltip="the exact workspace boundary in the vertical plane through the target"
            if self.outline is not None
            else "needs full turns of theta1, theta3 and theta4",
            layout=W.Layout(width="8em"),
        )
        rows = [
            _row("shoulder", self.shoulder),
            _row("elbow", self.elbow),
            _row("show", W.HBox([self.same_frame, self.workspace])),
        ]
        moving = [*self.drawing.artists, *(g.links for g in self.ghosts), *self.reach.lines, self.target]
        self._finish(
            moving + ([self.outline.line] if self.outline is not None else []),
            rows=rows,
            caption="drag the figure to turn the view, right-drag to zoom",
        )

    def _named(self) -> list[Artist]:
        """What the legend may name, in order."""
        extra = [self.outline.line] if self.outline is not None else []
        return [*self.reach.lines, self.target, *(g.links for g in self.ghosts), *extra]

    def pose(self) -> np.ndarray:
        """Target pose from the sliders, ``[x, y, z, psi, mu]`` (mm, rad)."""
        s = self.sliders
        return np.array(
            [s["x"].value, s["y"].value, s["z"].value, np.radians(s["psi"].value), np.radians(s["mu"].value)]
        )

    def _show_invalid(self) -> None:
        self.drawing.set_alpha(0.25)
        self.frame_solutions = np.empty((0, 5))
        self._show_ghosts([None] * len(self.ghosts))

    def _show_ghosts(self, slots: Sequence[np.ndarray | None]) -> None:
        """Draw ghost ``k`` at joint angles ``slots[k]`` (rad), or hide it where that is None."""
        for ghost, q in zip(self.ghosts, slots):
            ghost.set_visible(q is not None)
            if q is not None:
                ghost.update(q)

    def _same_frame(self, q: np.ndarray) -> str:
        """Draw the other solutions of the frame that ``q`` reaches; the lines of text that list them all."""
        self.frame_solutions = sols = self.arm.ik_frame(self.drawing.transforms[-1])
        drawn = np.abs(wrap(sols - q)).max(axis=1) < 1e-7
        same_shoulder = np.abs(wrap(sols[:, 0] - q[0])) < 1e-7
        elbow = [s for s, d, sh in zip(sols, drawn, same_shoulder) if sh and not d][:1]
        shoulder = [s for s, sh in zip(sols, same_shoulder) if not sh][:2]
        self._show_ghosts([*elbow, None][:1] + [*shoulder, None, None][:2])
        inside = np.atleast_1d(self.arm.within_limits(sols)) if len(sols) else np.zeros(0, bool)
        lines = [f"\nthe same frame {{5}}: {len(sols)} joint solution{'s' if len(sols) != 1 else ''} [deg]"]
        for k, (sol, here, sh, ok) in enumerate(zip(sols, drawn, same_shoulder, inside), start=1):
            tag = "drawn" if here else ("other elbow" if sh else "other shoulder")
            lines.append(
                f" {k}: ["
                + ", ".join(f"{v:6.1f}" for v in np.degrees(sol))
                + f"] {tag}"
                + ("" if ok else ", theta2 out of range")
            )
        if not same_shoulder.all():
            lines.append("the other shoulder's links run along these: theta1 + 180 deg, the upper arm leaning back")
        return "\n".join(lines)

    def _update(self, settle: bool) -> bool:
        pose = self.pose()
        self.target.set_data_3d([pose[0]], [pose[1]], [pose[2]])
        self.reach.update(pose[0], pose[1], str(self.shoulder.value))
        if self.outline is not None:
            self.outline.line.set_visible(bool(self.workspace.value))
            self.outline.update(float(np.arctan2(pose[1], pose[0])))
        try:
            q = self.arm.ik(pose, elbow=_chosen(self.elbow), shoulder=_chosen(self.shoulder))
        except Unreachable as exc:
            self._show_invalid()
            self._say(f"Unreachable: {exc}", error=True)
            self._relegend(self.ax, self._named(), **LEGEND_3D)
            return False
        self.drawing.set_alpha(1.0)
        self.drawing.update(q)
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(q))
        inside = bool(self.arm.within_limits(q))
        text = f"theta1..5 = [{deg}] deg\nwithin joint ranges: {inside}" + (
            "" if inside else "  (theta2 outside [0, 180] deg)"
        )
        if self.same_frame.value:
            text += self._same_frame(q)
        else:
            self.frame_solutions = np.empty((0, 5))
            self._show_ghosts([None] * len(self.ghosts))
        self._say(text)
        self._relegend(self.ax, self._named(), **LEGEND_3D)
        return False


# ============================================================================ the parallel robot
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

    near_singular: ClassVar[float] = 0.05

    def __init__(self, robot: Planar3RRR, pose: Sequence[float] = (50.0, 50.0, np.pi / 6), mode: str = "+++") -> None:
        super().__init__()
        self.robot = robot
        ax = self.fig.add_subplot()
        self.ax = ax
        reach = robot.R + robot.SA + 10
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        self.drawing = Planar3RRRDrawing(ax, robot, boundary=True)
        ax.legend(loc="lower center", ncol=3, fontsize=LEGEND_PT)
        ax.tick_params(labelsize=LEGEND_PT - 1)
        ax.set_title("planar 3-RRR robot", fontsize=LEGEND_PT + 1)
        x, y, alpha = pose
        self.sliders["alpha"] = Slider("α", float(np.degrees(alpha)), -90, 90, 1.0, "deg")
        self.sliders["x"] = Slider("X_c", x, -200, 200, 2.0, "mm")
        self.sliders["y"] = Slider("Y_c", y, -200, 200, 2.0, "mm")
        self.mode = self.choices["mode"] = W.Dropdown(options=list(MODES), value=mode, layout=W.Layout(width="7em"))
        self._alpha_drawn: float | None = None
        self._finish(self.drawing.artists, rows=[_row("working mode", self.mode)])

    def pose(self) -> tuple[float, float, float]:
        """``(x, y, alpha)`` from the sliders (mm, mm, rad)."""
        s = self.sliders
        return s["x"].value, s["y"].value, float(np.radians(s["alpha"].value))

    def _show_invalid(self) -> None:
        self.drawing.set_alpha(0.25)

    def _update(self, settle: bool) -> bool:
        x, y, alpha = self.pose()
        if alpha != self._alpha_drawn:  # the boundary only depends on alpha
            self.drawing.set_boundary(self.robot.workspace_boundary(alpha))
            self._alpha_drawn = alpha
        try:
            theta = self.robot.ik(x, y, alpha, _chosen(self.mode))
        except Unreachable as exc:
            self.drawing.set_alpha(0.25)
            self._say(f"Unreachable: {exc}", error=True)
            return False
        self.drawing.set_alpha(1.0)
        self.drawing.update(x, y, alpha, theta)
        t1, t2 = (float(v) for v in self.robot.singularity(x, y, alpha, _chosen(self.mode)))
        flag = ""
        if t1 < self.near_singular:
            flag += "\nNEAR A TYPE I SINGULARITY (a leg stretched or folded)"
        if abs(t2) < self.near_singular:
            flag += "\nNEAR A TYPE II SINGULARITY (the platform gains a freedom)"
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(theta))
        self._say(f"theta1..3 = [{deg}] deg\ntype I measure {t1:.3f}, type II measure {t2:+.3f}{flag}")
        return False


# ============================================================================ trajectories
class TrajectoryPanel(Panel):
    """Scrub (or play) time along one of several trajectories and see the arm at that instant.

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

    constrained: ClassVar[bool] = False

    def __init__(self, arm: Lynxmotion, trajectories: dict[str, Trajectory]) -> None:
        super().__init__()
        self.arm = arm
        self.trajectories = dict(trajectories)
        if not self.trajectories:
            raise ValueError("TrajectoryPanel needs at least one trajectory, got none")
        self.ax = ax = self._axes3d(arm)
        self.path = line3d(ax, [], [], [], color="tab:green", lw=1.2, label="end-effector path")
        self.keys = line3d(ax, [], [], [], "s", color="k", ms=4, label="keyframes")
        self.obstacle = line3d(ax, [], [], [], color="tab:red", lw=0.5, alpha=0.6, label="obstacle")
        self.drawing = ArmDrawing(ax, arm, frame_size=40)
        first = next(iter(self.trajectories.values()))
        self.choice = self.choices["choice"] = W.Dropdown(
            options=list(self.trajectories), layout=W.Layout(width="16em")
        )
        self.sliders["t"] = Slider("t", 0.0, 0.0, float(first.t[-1]), 0.05, "s")
        track = self.sliders["t"].track
        # animates in place: the Play widget steps the track in the browser (a link there, one way: a drag of the
        # track then sends no Play messages), the kernel draws what it can keep up with and, when the time slider
        # rests, puts the Play where the track is, so that play goes on from there
        self.play = W.Play(
            value=0,
            min=0,
            max=track.max,
            step=1,
            interval=50,
            show_repeat=False,
            description="play",
            layout=W.Layout(width="7em"),
        )
        W.jsdlink((self.play, "value"), (track, "value"))
        traitlets.dlink((track, "max"), (self.play, "max"))
        self.buttons.append(self.play)
        self._shown: Trajectory | None = None
        self._finish(
            self.drawing.artists,
            rows=[_row("trajectory", self.choice)],
            caption="drag the figure to turn the view, right-drag to zoom",
        )

    def _rested(self) -> None:
        if not self.play.playing:
            self.play.value = self.sliders["t"].track.value

    def _on_choice(self, change: Any) -> None:
        with self.hold():  # the new duration and the new trajectory: one update
            self.sliders["t"].max = float(self.trajectories[str(self.choice.value)].t[-1])
            super()._on_choice(change)

    def _update(self, settle: bool) -> bool:
        traj = self.trajectories[str(self.choice.value)]
        full = False
        if self._shown is not traj:  # the static layers only change with the choice
            self.path.set_data_3d(*traj.p.T)
            keys = traj.p[[traj.at(tk) for tk in traj.keyframe_times]]
            self.keys.set_data_3d(*keys.T)
            sphere = traj.clearance.sphere if traj.clearance is not None else None
            wire = sphere_wireframe(*sphere) if sphere is not None else np.empty((0, 3))
            self.obstacle.set_data_3d(*wire.T)
            legend_of_visible(self.ax, [self.path, self.keys, self.obstacle], **LEGEND_3D)
            self._shown = traj
            full = True
        i = traj.at(min(self.sliders["t"].value, traj.t[-1]))
        self.drawing.update(traj.q[i])
        self.drawing.set_alpha(1.0)
        x, y, z = traj.p[i]
        deg = ", ".join(f"{v:.1f}" for v in np.degrees(traj.q[i]))
        self._say(
            f"t = {traj.t[i]:.2f} s of {traj.t[-1]:.2f} s\nend effector ({x:.1f}, {y:.1f}, {z:.1f}) mm\n"
            f"theta1..5 = [{deg}] deg"
        )
        return full

    def _show_invalid(self) -> None:
        self.drawing.set_alpha(0.25)


class ObstaclePanel(Panel):
    """Move a spherical obstacle between two poses; the avoidance path is planned again on every change.

    Sliders: the sphere's centre (mm), its radius R and the safe distance D
    (mm). The panel shows the minimum clearance of the end effector and of
    the links, or, when no plan exists (for instance the goal inside the
    sphere), says why. While a slider is dragged the sphere follows it and
    the last plan is faded; the plan is made again once the slider rests
    (:attr:`Panel.settle_delay`), so the sphere keeps up with the hand.

    Examples
    --------
    >>> from kin.lynx import Lynxmotion
    >>> panel = ObstaclePanel(Lynxmotion(L3=0.0), [500, 250, 100, 0, 0], [500, 0, 100, 0, 0])
    >>> panel.sliders["cy"].value = 20.0          # the sphere swallows the goal
    >>> panel.error.startswith("No plan")
    True
    """

    constrained: ClassVar[bool] = False
    deferred: ClassVar[bool] = True  # planning takes 50-200 ms: while a slider is dragged only the sphere moves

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
        self.ax = ax = self._axes3d(arm)
        self.path = line3d(ax, [], [], [], color="tab:green", lw=1.5, label="planned path")
        self.sphere = line3d(ax, [], [], [], color="tab:red", lw=0.5, alpha=0.7, label="obstacle")
        self.ends = line3d(ax, *np.vstack([self.start[:3], self.goal[:3]]).T, "s", color="k", ms=4, label="start, goal")
        self.drawing = ArmDrawing(ax, arm, frame_size=40)
        for key, value in zip(("cx", "cy", "cz"), centre):
            self.sliders[key] = Slider(f"centre {key[1]}", float(value), -600, 600, 5.0, "mm")
        self.sliders["R"] = Slider("radius R", radius, 5, 200, 5.0, "mm")
        self.sliders["D"] = Slider("safe D", safe, 0, 200, 5.0, "mm")
        self.plan: Trajectory | None = None
        self._finish(
            [self.path, self.sphere, *self.drawing.artists],
            caption="drag the figure to turn the view, right-drag to zoom",
        )

    def _show_invalid(self) -> None:
        self.plan = None
        self.path.set_data_3d([], [], [])
        self.drawing.set_alpha(0.2)

    def _relegend_obstacle(self) -> bool:
        self._relegend(self.ax, [self.path, self.sphere, self.ends], **LEGEND_3D)
        return False

    def _update(self, settle: bool) -> bool:
        s = self.sliders
        centre = np.array([s["cx"].value, s["cy"].value, s["cz"].value])
        R, D = s["R"].value, s["D"].value
        self.sphere.set_data_3d(*sphere_wireframe(centre, R).T)
        if not settle:  # a move from the browser: the sphere follows the hand, the last plan fades until the rest
            self.path.set_alpha(0.35)
            self.drawing.set_alpha(0.35)
            self._say(
                f"sphere at ({centre[0]:.0f}, {centre[1]:.0f}, {centre[2]:.0f}) mm, R = {R:g} mm, "
                f"D = {D:g} mm\nplanning again when the slider rests"
            )
            return self._relegend_obstacle()
        self.path.set_alpha(1.0)
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always", UserWarning)
                plan = avoid_sphere(self.arm, self.start, self.goal, centre, R, D, self.speed, dt=0.1)
        except ValueError as exc:
            self._show_invalid()
            self._say(f"No plan: {exc}".replace("No plan: no plan: ", "No plan: "), error=True)
            return self._relegend_obstacle()
        self.plan = plan
        self.drawing.set_alpha(1.0)
        self.path.set_data_3d(*plan.p.T)
        self.drawing.update(plan.q[len(plan.q) // 2])
        note = "\n".join(str(w.message) for w in caught)
        report = plan.clearance
        assert report is not None  # avoid_sphere always reports its clearances
        self._say(
            f"required clearance {report.required:.1f} mm\n"
            f"end effector keeps {report.min_end:.1f} mm, links keep {report.min_link:.1f} mm\n"
            f"path {plan.path_length():.0f} mm in {plan.duration:.1f} s" + (f"\n{note}" if note else "")
        )
        return self._relegend_obstacle()


# ============================================================================ minimum snap
Minimised = Literal["jerk", "snap", "crackle"]
#: What the panel's "minimise" control offers (kin.minsnap.DERIVATIVES: 3, 4, 5), each with its own curve. The
#: order of the polynomials is not a control: the optimum for derivative r has degree 2r - 1 whatever the basis.
MINIMISED: tuple[Minimised, ...] = ("jerk", "snap", "crackle")


def _optimal_times(W: np.ndarray, total: float, derivative: Minimised) -> np.ndarray | Exception:
    """``allocate_times(W, total, "optimal", ...)``, or the error it raised (it may run in a worker thread)."""
    try:
        return allocate_times(W, total, "optimal", derivative=derivative)
    except ValueError as exc:
        return exc


class MinSnapPanel(Panel):
    """Minimum-snap trajectory through waypoints: the minimised derivative, time allocation, total time, one waypoint.

    The derivative whose squared integral is minimised is jerk, snap (the
    report's Eq. 48, the default) or crackle; each gives its own curve, a
    polynomial of degree 5, 7 or 9 on every segment, solved by the banded
    solver of :func:`kin.minsnap.min_snap`. (Raising the polynomial order
    for the same cost would draw the same curve, so the order is not a
    control.)

    The position, velocity and acceleration of every axis redraw on each
    change. With an ``arm``, the path is also followed by the IK (on release
    of a dragged slider; at once for a value set from code); a path that
    leaves the workspace (or a waypoint out of reach) is reported in the
    panel.

    While a slider is dragged, the "optimal" time allocation keeps the last
    optimal proportions (the optimisation takes longer than a frame) and the
    axes only grow; both are redone when the slider rests.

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

    figsize: ClassVar[tuple[float, float]] = (5.3, 5.6)
    deferred: ClassVar[bool] = True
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
        self.drawing = MinSnapDrawing(self.fig, "xyz"[: self.waypoints.shape[1]])
        self.lines = self.drawing.lines
        self.derivative = self.choices["derivative"] = _toggles(MINIMISED, "snap", width="5.5em")
        self.allocation = self.choices["allocation"] = _toggles(["equal", "distance", "optimal"], width="6em")
        self.sliders["total"] = Slider("T total", total, 2.0, 20.0, 0.5, "s")
        for key, v in zip("xyz", self.waypoints[moving]):
            self.sliders[key] = Slider(f"K{moving} {key}", float(v), -700.0, 700.0, 5.0, "mm")
        self.trajectory: MinSnapTrajectory | None = None
        self._optimal: dict[tuple[bytes, float, str], np.ndarray | Exception] = {}
        self._proportions: np.ndarray | None = None
        self._optimising: tuple[bytes, float, str] | None = None
        self._finish(
            self.drawing.artists, rows=[_row("minimise", self.derivative), _row("segment times", self.allocation)]
        )

    def _show_invalid(self) -> None:
        self.trajectory = None
        self.drawing.set_alpha(0.25)

    def _durations(self, W: np.ndarray, total: float, settle: bool) -> tuple[np.ndarray, bool]:
        """Segment durations (s) and whether they are provisional (kept from the last optimum while dragging).

        The optimal allocation takes longer than a frame (about 0.4 s here): a
        value set from code gets it at once; a move from the browser keeps the
        last optimal proportions and, once the slider rests, the optimum is
        computed in a worker thread and drawn when it is ready, so the panel
        keeps answering meanwhile.
        """
        method = _chosen(self.allocation)
        if method != "optimal":
            return allocate_times(W, total, method), False
        key = (W.tobytes(), float(total), self.minimised())
        found = self._optimal.get(key)
        if found is None and settle:
            loop = _running_loop() if self._browser else None
            if loop is None:
                found = self._optimal[key] = _optimal_times(W, total, self.minimised())
            else:
                self._optimise_later(loop, W, total)
        if isinstance(found, Exception):
            raise found
        if found is not None:
            self._proportions = found / found.sum()
            return found, False
        if self._proportions is not None and len(self._proportions) == len(W) - 1:
            return total * self._proportions, True
        return allocate_times(W, total, "distance"), True

    def _working(self) -> bool:
        return self._optimising is not None

    def _optimise_later(self, loop: asyncio.AbstractEventLoop, W: np.ndarray, total: float) -> None:
        if self._optimising is not None:  # one at a time: when it is done, the panel asks for the current one
            return
        key = (W.tobytes(), float(total), self.minimised())
        self._optimising = key
        future = loop.run_in_executor(None, _optimal_times, W.copy(), float(total), self.minimised())
        future.add_done_callback(lambda done: self._optimised(key, done))

    def _optimised(self, key: tuple[bytes, float, str], done: asyncio.Future[Any]) -> None:
        """In the kernel's thread again: keep the optimum (one entry: a drag never grows the cache) and redraw."""
        self._optimising = None
        try:
            self._optimal = {key: done.result()}
        except Exception as exc:  # never raise out of a callback
            self._optimal = {key: exc}
        self._settle()

    def minimised(self) -> Minimised:
        """The derivative the control says to minimise: ``"jerk"``, ``"snap"`` or ``"crackle"``."""
        value = self.derivative.value
        return value if value in MINIMISED else "snap"

    def _solve(self, W: np.ndarray, T: np.ndarray) -> MinSnapTrajectory:
        return min_snap(W, T, method="fast", derivative=self.minimised())

    def _update(self, settle: bool) -> bool:
        W = self.waypoints.copy()
        W[self.moving] = [self.sliders[k].value for k in "xyz"[: W.shape[1]]]
        total = self.sliders["total"].value
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # solver chatter; the residual is checked by min_snap
                T, provisional = self._durations(W, total, settle)
                traj = self._solve(W, T)
        except ValueError as exc:
            self._show_invalid()
            self._say(f"No trajectory: {exc}", error=True)
            return False
        self.trajectory = traj
        self.drawing.set_alpha(1.0)
        t = np.linspace(0.0, total, self.samples)
        values = [traj(t, nu) for nu in range(3)]
        changed = self.drawing.update(t, values, traj.breaks, W, tight=settle)
        text = (
            f"durations {np.array2string(T, precision=2)} s"
            + (" (optimal on release)" if provisional else "")
            + f"\n{self.minimised()} cost {traj.cost():.4g} mm^2/s^{2 * traj.derivative - 1}"
            + f"\npeak speed {self.drawing.peak_speed:.1f} mm/s"
        )
        if self.arm is not None:
            if not settle:
                self._say(text + "\nIK check on release")
                return changed
            poses = np.column_stack([traj(t), np.zeros((len(t), 2))])
            try:
                joint_path(self.arm, poses, t, name="minimum-snap path")
            except Unreachable as exc:
                self._say(text + f"\nthe path leaves the workspace: {exc}", error=True)
                return changed
            text += f"\nthe arm can follow it (IK at {self.samples} samples, joint ranges kept)"
        self._say(text)
        return changed
