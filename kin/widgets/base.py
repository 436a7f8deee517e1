"""The shared base of the panels: controls whose values the kernel keeps, and the link to the page.

A panel is an anywidget whose view (``static/panel.js``) draws in the page.
The page owns the controls while a student drags them and sends each move as
one message tagged with a sequence number; the kernel computes with :mod:`kin`
and answers with the geometry to draw (the ``scene``), tagged with the same
number, so that the page never draws an answer older than what it shows. The
kernel keeps the authoritative copy of every value: a notebook cell can set
``panel.sliders[name].value`` and assert on :meth:`Panel.layer`, headless, as
nbval does. A callback never raises: a bad value is explained in the message.
"""

from __future__ import annotations

import html
import math
import time
import weakref
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import Any, ClassVar

import anywidget
import numpy as np
import traitlets
from IPython import get_ipython

from .scene import Layer, Preview, View
from .svg import scene_svg, svg_image

__all__ = ["STATIC_HINT", "Choice", "Message", "Panel", "Slider", "live_panels"]

STATIC = Path(__file__).parent / "static"
STATIC_HINT = "run this cell (or Run All) to use the sliders"

_PANELS: weakref.WeakValueDictionary[str, Panel] = weakref.WeakValueDictionary()
_COUNTER = iter(range(1, 1 << 62))


def live_panels() -> dict[str, Panel]:
    """Every panel of this kernel that still exists, by its id (``panel.id``)."""
    return dict(_PANELS)


def _after_cell() -> None:
    """After every cell: a panel changed from code shows its new state in the saved, static picture too."""
    for panel in list(_PANELS.values()):
        panel.update_static()


def _hook_cells() -> None:
    shell = get_ipython()
    if shell is not None and _after_cell not in shell.events.callbacks["post_execute"]:
        shell.events.register("post_execute", _after_cell)


class Message:
    """The panel's message line: ``value`` is its text."""

    def __init__(self) -> None:
        self.value = ""


class Slider:
    """A labelled number in physical units: a track and a box in the page, the value in the kernel.

    A value set from code is kept exactly; out-of-range values are clamped and NaN is kept, for the panel to
    explain. Angles are in degrees on a slider and only there.

    Examples
    --------
    >>> from kin.widgets import ArmPanel
    >>> from kin.lynx import Lynxmotion
    >>> s = ArmPanel(Lynxmotion()).sliders["theta2"]
    >>> s.value = 22.918
    >>> s.value, (s.min, s.max, s.step, s.unit)
    (22.918, (-90.0, 270.0, 1.0, 'deg'))
    >>> s.value = 1e9                       # clamped to the track's end
    >>> s.value
    270.0
    """

    def __init__(self, panel: Panel, name: str, label: str, value: float, lo: float, hi: float, step: float, unit: str):
        if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo and step > 0 and math.isfinite(step)):
            raise ValueError(f"a slider needs a finite range lo < hi and a step > 0, got [{lo}, {hi}] step {step}")
        self._panel, self.name, self.label, self.unit = panel, name, label, unit
        self._min, self._max, self.step = float(lo), float(hi), float(step)
        panel._values[name] = self._clamp(value)

    def _clamp(self, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
            raise ValueError(f"{self.name} must be a number in {self.unit}, got {value!r:.40}")
        v = float(value)
        return v if math.isnan(v) else min(max(v, self._min), self._max)

    @property
    def value(self) -> float:
        """The value, in ``unit``."""
        return float(self._panel._values[self.name])

    @value.setter
    def value(self, value: float) -> None:
        self._panel._values[self.name] = self._clamp(value)
        self._panel._changed()

    @property
    def min(self) -> float:
        """The track's lower end, in ``unit``."""
        return self._min

    @property
    def max(self) -> float:
        """The track's upper end, in ``unit``: a panel may move it (a trajectory's duration)."""
        return self._max

    @max.setter
    def max(self, value: float) -> None:
        if not (math.isfinite(value) and value > self._min):
            raise ValueError(f"{self.name}'s upper end must be finite and above {self._min:g}, got {value!r}")
        self._max = float(value)
        self._panel._values[self.name] = self._clamp(self.value)
        self._panel._send_controls()

    def take(self, value: Any) -> None:
        """A value from the page (None for a box left empty or not a number): kept without an update."""
        self._panel._values[self.name] = math.nan if value is None else self._clamp(float(value))

    def spec(self) -> dict[str, Any]:
        """How the page builds the control."""
        return {
            "kind": "slider",
            "name": self.name,
            "label": self.label,
            "unit": self.unit,
            "min": self._min,
            "max": self._max,
            "step": self.step,
        }


class Choice:
    """A choice among options (toggle buttons or a drop-down), or an on/off toggle where ``options`` is None.

    ``value`` set from code must be one of the options (a ``ValueError`` names them); a value from the page
    that is not one of them is ignored.
    """

    def __init__(
        self,
        panel: Panel,
        name: str,
        label: str,
        options: Sequence[str] | None,
        value: Any = None,
        *,
        kind: str = "toggles",
        tooltip: str = "",
        disabled: bool = False,
    ) -> None:
        self._panel, self.name, self.label, self.kind = panel, name, label, kind if options is not None else "toggle"
        self.options = tuple(options) if options is not None else (False, True)
        self.tooltip, self.disabled = tooltip, disabled
        first = self.options[0] if value is None else value
        self._check(first)
        panel._values[name] = first

    def _check(self, value: Any) -> None:
        if not any(value is o or (type(value) is type(o) and value == o) for o in self.options):
            raise ValueError(f"{self.name} must be one of {', '.join(map(repr, self.options))}; got {value!r:.40}")

    @property
    def value(self) -> Any:
        """The chosen option (a bool for a toggle)."""
        return self._panel._values[self.name]

    @value.setter
    def value(self, value: Any) -> None:
        self._check(value)
        self._panel._values[self.name] = value
        self._panel._changed()

    def take(self, value: Any) -> None:
        """A value from the page: kept if it is one of the options."""
        try:
            self._check(value)
        except ValueError:
            return
        self._panel._values[self.name] = value

    def spec(self) -> dict[str, Any]:
        """How the page builds the control."""
        spec: dict[str, Any] = {"kind": self.kind, "name": self.name, "label": self.label, "tooltip": self.tooltip}
        if self.kind != "toggle":
            spec["options"] = list(self.options)
        return spec | {"disabled": self.disabled}


class Panel(anywidget.AnyWidget):
    """Base class: controls, a message line, a reset button, and views drawn in the page.

    Subclasses create their controls with :meth:`_slider` and :meth:`_choice`, then call :meth:`_finish`, and
    implement :meth:`_update`, which computes with kin and sets ``self._views`` (and ``self._preview``).

    Attributes
    ----------
    sliders : dict of str -> Slider
    choices : dict of str -> Choice
    message : Message
        ``message.value`` is the text the panel shows.
    error : str or None
        The text of the friendly error the panel shows, or None.
    last_redraw_ms : float
        Kernel time of the last update, its scene included (ms).
    """

    _esm = STATIC / "panel.js"
    _css = STATIC / "panel.css"
    controls = traitlets.List().tag(sync=True)
    values = traitlets.Dict().tag(sync=True)
    scene = traitlets.Dict().tag(sync=True)
    fk_js = traitlets.Unicode("").tag(sync=True)
    samples = traitlets.Dict().tag(sync=True)  # a samples preview's data, sent when it changes (not per answer)
    hint = traitlets.Unicode(STATIC_HINT).tag(sync=True)

    fast_while_dragging: ClassVar[bool] = False  # True: a move still being dragged gets a fast update

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.sliders: dict[str, Slider] = {}
        self.choices: dict[str, Choice] = {}
        self._values: dict[str, Any] = {}
        self.message = Message()
        self.error: str | None = None
        self.last_redraw_ms = math.nan
        self.id = f"p{next(_COUNTER)}"
        self._views: list[View] = []
        self._preview: Preview | None = None
        self._caption = ""
        self._seq = 0
        self._holding = 0
        self._dirty = False
        self._static_stale = False
        self._in_msg = False
        self._display: Any = None
        self._first: dict[str, Any] = {}
        self.on_msg(self._on_msg)

    # ------------------------------------------------------------------ building
    def _slider(self, name: str, label: str, value: float, lo: float, hi: float, step: float, unit: str) -> Slider:
        self.sliders[name] = Slider(self, name, label, value, lo, hi, step, unit)
        return self.sliders[name]

    def _choice(self, name: str, label: str, options: Sequence[str] | None, value: Any = None, **kwargs: Any) -> Choice:
        self.choices[name] = Choice(self, name, label, options, value, **kwargs)
        return self.choices[name]

    def _finish(self, caption: str = "") -> None:
        """Send the controls to the page, draw the first state, remember it for reset."""
        self._caption = caption
        self._send_controls()
        self._first = self.state()
        _PANELS[self.id] = self
        _hook_cells()
        self._refresh(final=True, from_code=True)

    def _send_controls(self) -> None:
        self.controls = [c.spec() for c in [*self.sliders.values(), *self.choices.values()]]

    # ------------------------------------------------------------------ state
    @property
    def first(self) -> dict[str, Any]:
        """The value of every control when the panel was made: what :meth:`reset` restores."""
        return dict(self._first)

    def state(self) -> dict[str, Any]:
        """The value of every slider and choice, by name."""
        return dict(self._values)

    def reset(self) -> None:
        """Every control back to its first value (the page puts its 3-D views back too)."""
        with self.hold():
            for name, value in self._first.items():
                (self.sliders[name] if name in self.sliders else self.choices[name]).take(value)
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
                self._refresh(final=True, from_code=True)

    def _changed(self) -> None:
        if self._holding:
            self._dirty = True
        else:
            self._refresh(final=True, from_code=True)

    def layer(self, name: str) -> np.ndarray:
        """The points of the drawn layer ``name`` (mm; s on a time chart), shape (n, 3) or (n, 2).

        Examples
        --------
        >>> from kin.widgets import ArmPanel
        >>> from kin.lynx import Lynxmotion
        >>> panel = ArmPanel(Lynxmotion())
        >>> panel.layer("arm").shape
        (6, 3)
        """
        for view in self._views:
            for layer in view.layers:
                if layer.name == name:
                    return np.asarray(layer.points, float).reshape(-1, view.dim).copy()
        known = sorted({layer.name for view in self._views for layer in view.layers})
        raise ValueError(f"no layer named {name!r}: this panel draws {', '.join(known)}")

    def layer_shown(self, name: str) -> bool:
        """Whether layer ``name`` is drawn (visible and with points)."""
        found = [la for v in self._views for la in v.layers if la.name == name]
        return bool(found) and found[0].visible and len(found[0].points) > 0

    # ------------------------------------------------------------------ the link to the page
    def _on_msg(self, _widget: Any, content: Any, _buffers: Any) -> None:
        self._in_msg = True  # a move or a reset from the page: the static picture is not redrawn for it
        try:
            kind = content.get("kind") if isinstance(content, dict) else None
            if kind == "hello":
                self.send({"kind": "hello"})
            elif kind == "reset":
                self.reset()
            elif kind == "set":
                seq = int(content.get("seq", 0))
                self._seq = max(self._seq, seq)
                for name, value in dict(content.get("values") or {}).items():
                    control = self.sliders.get(name) or self.choices.get(name)
                    if control is not None:
                        control.take(value)
                final = bool(content.get("final", True)) or not self.fast_while_dragging
                self._refresh(final=final, seq=seq, from_code=False)
        except Exception as exc:  # a callback never raises: the panel says what went wrong
            self._say(f"The panel could not take that value: {type(exc).__name__}: {exc}", error=True)
            self._publish(self._seq, from_code=True)
        finally:
            self._in_msg = False

    def _refresh(self, *, final: bool, seq: int | None = None, from_code: bool) -> None:
        start = time.perf_counter()
        try:
            bad = next((s for s in self.sliders.values() if not math.isfinite(s.value)), None)
            if bad is not None:
                self._views = [replace(v, layers=[la.faded(0.25) for la in v.layers]) for v in self._views]
                self._say(
                    f"{bad.label} = {bad.value} is not a number: type a value between {bad.min:g} and "
                    f"{bad.max:g} {bad.unit}.",
                    error=True,
                )
            else:
                self._update(final)
        except Exception as exc:  # a callback never raises: the panel says what went wrong
            self._say(f"The panel could not update: {type(exc).__name__}: {exc}", error=True)
        if seq is None:
            self._seq += 1
            seq = self._seq
        self._publish(seq, from_code)
        # a change made by a cell redraws the static picture after the cell (IPython runs post_execute after every
        # comm message too, and redrawing the output replaces the page's view: not for the page's own moves)
        self._static_stale = self._static_stale or (from_code and not self._in_msg)
        self.last_redraw_ms = 1e3 * (time.perf_counter() - start)

    def _publish(self, seq: int, from_code: bool) -> None:
        values = {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in self._values.items()}
        with self.hold_sync():
            preview = self._preview
            if preview is not None and preview.kind == "samples" and self.samples.get("key") != preview.key:
                self.samples = preview.samples_state()
            self.values = values
            self.scene = {
                "seq": seq,
                "from_code": from_code,
                "views": [view.state() for view in self._views],
                "preview": self._preview.state() if self._preview is not None else None,
                "message": self.message.value,
                "error": self.error is not None,
                "caption": self._caption,
            }

    def _update(self, final: bool) -> None:  # pragma: no cover - abstract
        """Compute with kin from the controls' values and set ``self._views`` and the message."""
        raise NotImplementedError

    def _say(self, text: str, *, error: bool = False) -> None:
        self.error = text if error else None
        self.message.value = text

    # ------------------------------------------------------------------ pictures and timing
    def time_redraw(self, repeats: int = 10, *, final: bool = True) -> float:
        """Median kernel time (ms) of one move: the update with kin and the scene the page is sent."""
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            self._update(final)
            _ = [view.state() for view in self._views]
            times.append(time.perf_counter() - start)
        return 1e3 * float(np.median(times))

    def svg(self) -> str:
        """The panel's views as one SVG picture, drawn from the same geometry as the page (the static fallback)."""
        return scene_svg(self._views)

    def static_html(self) -> str:
        """What a page without a widget manager shows: the picture, the message and how to bring it to life."""
        name = type(self).__name__
        style = "margin:0 0 4px 0;padding:3px 8px;color:#7a4d00;background:#fff4d6;border:1px solid #f0c36d"
        text = html.escape(self.message.value)
        return (
            f"<div class='kin-static'><p class='kin-hint' style='{style};display:inline-block'>{html.escape(name)}: "
            f"a picture only - {STATIC_HINT}.</p><br>{svg_image(self.svg())}"
            f"<pre style='font-size:12px;white-space:pre-wrap'>{text}</pre></div>"
        )

    def _bundle(self) -> dict[str, Any]:
        bundle: Any = super()._repr_mimebundle_()
        data: dict[str, Any] = dict(bundle[0] if isinstance(bundle, tuple) else bundle or {})
        data["text/html"] = self.static_html()
        data["text/plain"] = f"{type(self).__name__}: {STATIC_HINT}"
        return data

    def _repr_mimebundle_(self, **kwargs: Any) -> tuple[dict[Any, Any], dict[Any, Any]] | None:
        return self._bundle(), {}

    def _ipython_display_(self) -> None:
        from IPython.display import display

        # a display id, so that a later cell that moves the panel from code updates the static picture too
        self._display = display(self._bundle(), raw=True, display_id=True)
        self._static_stale = False

    def update_static(self) -> None:
        """After a cell that changed the panel from code: show the new state in the displayed static picture."""
        if self._display is None or not self._static_stale:
            return
        self._static_stale = False
        try:
            self._display.update(self._bundle(), raw=True)
        except Exception as exc:  # never raise out of a hook
            self._say(f"The panel could not update its picture: {type(exc).__name__}: {exc}", error=True)


def fk_preview(panel: Panel, arm: Any, frames: Sequence[str] = ("frame x", "frame y", "frame z")) -> Preview:
    """The page's preview of an arm panel: its chain from the FK printed by sympy (see :mod:`kin.widgets.fk_js`)."""
    from .fk_js import fk_javascript

    panel.fk_js = fk_javascript()
    return Preview(
        "fk", sliders=tuple(f"theta{i}" for i in range(1, 6)), dims=tuple(arm.dimensions), frames=tuple(frames)
    )


def arm_layers(transforms: np.ndarray, *, frames: bool = True, frame_size: float = 60.0, **style: Any) -> list[Layer]:
    """The arm as a polyline through its joints (layer ``arm``) and, with ``frames``, the frames' x, y, z axes."""
    from ..shapes import chain_points, frame_axes

    name = style.pop("name", "arm")
    base = {"colour": "#404040", "width": 3.0, "marker": 3.0} | style
    out = [Layer(name, chain_points(transforms), **base)]
    if frames:
        colours = ("#d62728", "#2ca02c", "#1f77b4")
        out += [
            Layer(f"frame {axis}", pts, colour=c, width=1.5, alpha=base.get("alpha", 1.0))
            for axis, pts, c in zip("xyz", frame_axes(transforms, frame_size), colours)
        ]
    return out
