"""The PNG panels of an older checkout in JupyterLab (ipympl figures and ipywidgets sliders): the page probes
the browser benchmark keeps for its baseline (``KIN_BENCH_BASELINE``), as they were before the panels were drawn
in the page.

An init script (:data:`PROBE`) wraps ``drawImage``: ipympl draws each received picture onto the view's canvas, so
every call on it is a painted frame. The server, the browser and the kernel helpers are :mod:`.lab`'s.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

from .lab import kernel, kernel_run, wait_idle
from .measure import Latency

# ============================================================================ in the page
# Every frame a panel's canvas paints (ipympl draws each received picture onto the view's canvas with
# drawImage), and the time of every key press and mouse release, all in the page's clock (ms).
PROBE = """(() => {
  const draw = CanvasRenderingContext2D.prototype.drawImage;
  CanvasRenderingContext2D.prototype.drawImage = function (...args) {
    const c = this.canvas;
    if (c && c.isConnected && c.parentElement && c.parentElement.classList.contains('jupyter-matplotlib-canvas-div')) {
      (c.__kinFrames = c.__kinFrames || []).push(performance.now());
    }
    return draw.apply(this, args);
  };
  window.__kinKeys = [];
  window.__kinUps = [];
  document.addEventListener('keydown', () => window.__kinKeys.push(performance.now()), true);
  document.addEventListener('mouseup', () => window.__kinUps.push(performance.now()), true);
})();"""

# The cells' outputs that hold a panel: tag each with data-kin-panel="k" and return the widget model ids.
TAG_PANELS = """() => {
  const nb = window.jupyterapp.shell.currentWidget.content;
  const found = [];
  nb.widgets.forEach(cell => {
    if (!cell.outputArea) { return; }
    const model = cell.outputArea.model;
    for (let j = 0; j < model.length; j++) {
      const data = model.get(j).data['application/vnd.jupyter.widget-view+json'];
      const child = cell.outputArea.widgets[j];
      if (!data || !child || !child.node.querySelector('.widget-slider')) { continue; }
      child.node.setAttribute('data-kin-panel', String(found.length));
      found.push(data.model_id);
    }
  });
  return found;
}"""


@dataclass
class PanelView:
    """One panel on the page: its output node, its index, and where the kernel keeps it (``_kin_p[index]``)."""

    page: Any
    index: int
    model_id: str
    kind: str = ""
    names: list[str] = field(default_factory=list)

    @property
    def node(self) -> Any:
        return self.page.locator(f"[data-kin-panel='{self.index}']")

    @property
    def ref(self) -> str:
        return f"_kin_p[{self.index}]"

    def slider(self, name: str) -> Any:
        """The track (noUiSlider) of the slider ``name``."""
        return self.node.locator(".widget-slider").nth(self.names.index(name))

    def handle(self, name: str) -> Any:
        return self.slider(name).locator(".noUi-handle")

    def box(self, name: str) -> Any:
        return self.node.locator(".kin-slider").nth(self.names.index(name)).locator("input")

    def canvas(self) -> Any:
        return self.node.locator(".jupyter-matplotlib-canvas-div canvas").first

    def frames(self) -> list[float]:
        return self.canvas().evaluate("c => c.__kinFrames ? c.__kinFrames.slice() : []")


def find_panels(page: Any) -> list[PanelView]:
    """Every panel in the notebook, in order, each bound in the kernel as ``_kin_p[k]``."""
    ids = page.evaluate(TAG_PANELS)
    kernel_run(
        page,
        f"_kin_ids = {ids!r}\n"
        "_kin_all = [o for o in _kin_gc.get_objects() if isinstance(o, _kin_widgets.Panel)]\n"
        "_kin_p = {k: next(o for o in _kin_all if getattr(getattr(o, 'widget', None), 'model_id', None)"
        " == mid) for k, mid in enumerate(_kin_ids)}\n"
        "del _kin_all",
    )
    views = []
    for k, mid in enumerate(ids):
        view = PanelView(page, k, mid)
        view.kind = kernel(page, f"type(_kin_p[{k}]).__name__")
        view.names = kernel(page, f"list(_kin_p[{k}].sliders)")
        views.append(view)
    return views


def quiet(page: Any, panel: PanelView, rest_ms: float = 400.0, timeout_ms: float = 30_000.0) -> None:
    """Wait until the kernel is idle, the panel has no work waiting and its canvas has painted nothing for ``rest_ms``."""
    wait_idle(page)
    start = time.monotonic()
    while (time.monotonic() - start) * 1e3 < timeout_ms:
        settled = kernel(page, f"getattr({panel.ref}, 'settled', True)")  # a baseline's panels: always
        frames = panel.frames()
        now = page.evaluate("performance.now()")
        if settled and (not frames or now - frames[-1] >= rest_ms):
            return
        page.wait_for_timeout(100)


def measure_keys(page: Any, panel: PanelView, name: str, presses: int = 20, timeout_ms: float = 5000.0) -> Latency:
    """Press ArrowRight / ArrowLeft alternately on the handle of slider ``name``, one press at a time."""
    panel.node.scroll_into_view_if_needed()
    handle = panel.handle(name)
    handle.focus()
    times, missed = [], 0
    for k in range(presses):
        quiet(page, panel, rest_ms=250)
        n0 = len(panel.frames())
        page.keyboard.press("ArrowRight" if k % 2 == 0 else "ArrowLeft")
        t0 = page.evaluate("window.__kinKeys[window.__kinKeys.length - 1]")
        try:
            page.wait_for_function(
                "([c, n]) => (c.__kinFrames || []).length > n",
                arg=[panel.canvas().element_handle(), n0],
                timeout=timeout_ms,
                polling="raf",
            )
        except Exception:
            missed += 1
            continue
        first = [f for f in panel.frames()[n0:] if f >= t0]
        if first:
            times.append(first[0] - t0)
        else:
            missed += 1
    quiet(page, panel)
    return Latency(times, missed)


@dataclass
class Drag:
    """A continuous mouse drag of a slider handle."""

    seconds: float  # from the first move to the release (page clock)
    frames: int  # frames painted in that time
    after: int  # frames painted after the release
    release_to_final: float  # ms from the release to the last frame
    final_ok: bool  # the kernel ended on the value the handle shows

    @property
    def fps(self) -> float:
        return self.frames / self.seconds if self.seconds > 0 else float("nan")


# A mouse drag of a noUiSlider handle, driven inside the page at ``rate`` moves per second: mouse down on the
# handle, moves out by ``span`` px and back over ``seconds``, release. (Playwright's mouse.move waits for the
# renderer to acknowledge each move; on a loaded machine that caps the input at ~25 moves/s, below a real mouse.)
DRAG = """async ([handle, span, seconds, rate]) => {
  const r = handle.getBoundingClientRect();
  const x0 = r.x + r.width / 2, y = r.y + r.height / 2;
  const at = (x, buttons) => ({bubbles: true, cancelable: true, composed: true, view: window, clientX: x, clientY: y,
                               screenX: x, screenY: y, button: 0, buttons});
  handle.dispatchEvent(new MouseEvent('mousedown', at(x0, 1)));
  const start = performance.now();
  await new Promise(resolve => {
    const step = () => {
      const t = (performance.now() - start) / (1000 * seconds);
      if (t >= 1) { resolve(); return; }
      const dx = span * (t <= 0.5 ? 2 * t : 2 - 2 * t);
      handle.dispatchEvent(new MouseEvent('mousemove', at(x0 + dx, 1)));
      setTimeout(step, 1000 / rate);
    };
    step();
  });
  handle.dispatchEvent(new MouseEvent('mousemove', at(x0 + 3, 1)));
  const up = performance.now();
  handle.dispatchEvent(new MouseEvent('mouseup', at(x0 + 3, 0)));
  return [start, up];
}"""


def measure_drag(
    page: Any, panel: PanelView, name: str, seconds: float = 2.0, span_px: float = 60.0, rate_hz: float = 60.0
) -> Drag:
    """Drag the handle of slider ``name`` right and back by ``span_px`` for ``seconds`` at ``rate_hz`` moves/s."""
    panel.node.scroll_into_view_if_needed()
    quiet(page, panel)
    n0 = len(panel.frames())
    t_start, t_up = page.evaluate(DRAG, [panel.handle(name).element_handle(), span_px, seconds, rate_hz])
    quiet(page, panel, rest_ms=600)
    frames = panel.frames()[n0:]
    during = [f for f in frames if t_start <= f <= t_up]
    after = [f for f in frames if f > t_up]
    shown = float(panel.handle(name).get_attribute("aria-valuenow") or "nan")
    slider = f"{panel.ref}.sliders[{name!r}]"
    kept = kernel(page, f"getattr(getattr({slider}, 'track', {slider}), 'value')")  # a baseline's FloatSlider: value
    return Drag(
        (t_up - t_start) / 1e3, len(during), len(after), (after[-1] - t_up) if after else 0.0, abs(kept - shown) < 1e-6
    )
