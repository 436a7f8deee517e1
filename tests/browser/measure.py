"""Measuring a panel on the page as a student moves it: key presses, drags of a track, turning a 3-D view.

The figures come from the page's record of every paint (see :mod:`.lab`):
the key-to-paint latency is the first paint whose drawn data changed minus the
keydown, in the page's clock; a drag counts the page's own paints and the
kernel's answers; an orbit counts paints and the messages sent to the kernel.
Used by the browser tests and by ``bench_browser``.
"""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass, field
from typing import Any

from .lab import PanelView, kernel, quiet


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


@dataclass
class Latency:
    """Key press to the first paint whose drawn data changed (ms); ``kernel``: to the first paint of the kernel's
    answer (the same as ``times`` where only the kernel computes)."""

    times: list[float]
    missed: int
    kernel: list[float] = field(default_factory=list)

    @property
    def median(self) -> float:
        return statistics.median(self.times) if self.times else float("nan")

    @property
    def p90(self) -> float:
        return percentile(self.times, 0.9) if self.times else float("nan")


def direction(panel: PanelView, name: str, steps: int = 1) -> int:
    """+1 or -1: the way slider ``name`` can move ``steps`` steps from where it is and back (not out of range)."""
    value, lo, hi, step = kernel(panel.page, f"[(s := {panel.ref}.sliders[{name!r}]).value, s.min, s.max, s.step]")
    return 1 if value + steps * step <= hi or value - steps * step < lo else -1


# keys that move slider name by one press, up and down (a trajectory's time is sampled more coarsely than its
# slider's step, so one step may show the same sample: a page key moves ten)
KEYS = {"t": ("PageUp", "PageDown")}


def measure_keys(
    page: Any, panel: PanelView, name: str, presses: int = 20, timeout_ms: float = 5000.0, rest_ms: float = 250.0
) -> Latency:
    """Press a key up and down alternately on the track of slider ``name``, one press at a time, each after
    the page has been quiet for ``rest_ms`` and the kernel idle."""
    panel.node.scroll_into_view_if_needed()
    up, down = KEYS.get(name, ("ArrowRight", "ArrowLeft"))
    first = direction(panel, name, 10 if name in KEYS else 1)
    panel.track(name).focus()
    times, kernel_times, missed = [], [], 0
    for k in range(presses):
        quiet(page, panel, rest_ms=rest_ms)
        n0 = panel.count()
        h0, r0 = panel.js("[root.kin.stats.hash, root.kin.stats.replies - root.kin.stats.dropped]")
        page.keyboard.press(up if (k % 2 == 0) == (first > 0) else down)
        t0 = page.evaluate("window.__kinKeys[window.__kinKeys.length - 1]")
        try:
            page.wait_for_function(
                "([root, n, r]) => { const rec = window.__kinRecordOf(root);"
                " return rec.t.length > n && rec.replies[rec.replies.length - 1] > r; }",
                arg=[panel.node.element_handle(), n0, r0],
                timeout=timeout_ms,
                polling="raf",
            )
        except Exception:
            missed += 1
            continue
        p = panel.paints(n0)
        changed = [t for t, h in zip(p.t, p.h) if t >= t0 and h != h0]
        answered = [t for t, r in zip(p.t, p.replies) if t >= t0 and r > r0]
        if changed:
            times.append(changed[0] - t0)
        else:
            missed += 1
        if answered:
            kernel_times.append(answered[0] - t0)
    quiet(page, panel)
    return Latency(times, missed, kernel_times)


@dataclass
class Drag:
    """A drag of a slider's track: ``inputs`` input events over ``seconds``, then the release."""

    seconds: float  # from the first input event to the release (page clock)
    inputs: int  # input events dispatched
    paints: int  # paints in that time
    answers: int  # of which paints of the kernel's answers (the others: the page's own, on an input event)
    after: int  # paints after the release
    release_to_final: float  # ms from the release to the first paint of the final picture
    release_to_last: float  # ms from the release to the last paint (the kernel's answer)
    final_ok: bool  # page and kernel end on the value the track shows

    @property
    def per_second(self) -> float:
        return self.paints / self.seconds if self.seconds > 0 else float("nan")

    @property
    def per_input(self) -> float:
        """The page's own paints per input event (the kernel's answers not counted)."""
        return (self.paints - self.answers) / self.inputs if self.inputs else float("nan")


# A drag of a range input, driven inside the page at `rate` input events per second (as a hand on a track
# gives them: the value changes and 'input' fires): out by `span` steps and back over `seconds`, to `end`
# steps from the start, then 'change' (the release). Events are paced on the clock, not chained timeouts.
DRAG = """async ([track, span, seconds, rate, dir, end]) => {
  const step = +track.step, v0 = +track.value, lo = +track.min, hi = +track.max;
  const set = (k) => { track.value = String(Math.min(Math.max(v0 + dir * k * step, lo), hi)); track.dispatchEvent(new Event('input', {bubbles: true})); };
  const start = performance.now();
  let inputs = 0;
  await new Promise(resolve => {
    const tick = () => {
      const t = (performance.now() - start) / (1000 * seconds);
      if (t >= 1) { resolve(); return; }
      set(Math.round(span * (t <= 0.5 ? 2 * t : 2 - 2 * t)));
      inputs += 1;
      setTimeout(tick, Math.max(0, start + (inputs * 1000) / rate - performance.now()));
    };
    tick();
  });
  set(end);
  inputs += 1;
  const up = performance.now();
  track.dispatchEvent(new Event('change', {bubbles: true}));
  return [start, up, inputs, +track.value];
}"""


def measure_drag(page: Any, panel: PanelView, name: str, seconds: float = 1.0, rate_hz: float = 60.0) -> Drag:
    """Drag the track of slider ``name`` for ``seconds`` at ``rate_hz`` input events per second, then let go."""
    panel.node.scroll_into_view_if_needed()
    span = max(2, round(rate_hz * seconds / 2))  # a new value at every event
    quiet(page, panel)
    dir_ = direction(panel, name, span)
    n0, r0 = panel.count(), panel.js("root.kin.stats.replies - root.kin.stats.dropped")
    t_start, t_up, inputs, shown = page.evaluate(
        DRAG, [panel.track(name).element_handle(), span, seconds, rate_hz, dir_, 3]
    )
    quiet(page, panel, rest_ms=600)
    p = panel.paints(n0)
    during = [t for t in p.t if t_start <= t <= t_up]
    replies = [r0, *p.replies]
    answers = sum(1 for i, t in enumerate(p.t) if t_start <= t <= t_up and replies[i + 1] > replies[i])
    after = [(t, h, la) for t, h, la in zip(p.t, p.h, p.layer) if t > t_up]
    if panel.preview:  # the final picture of what the page previews (the kernel adds the rest later)
        final = [t for t, _, la in after if la == p.layer[-1]]
    else:
        final = [t for t, h, _ in after if h == p.h[-1]]
    kept = kernel(page, f"{panel.ref}.sliders[{name!r}].value")
    page_value = panel.values()[name]
    return Drag(
        (t_up - t_start) / 1e3,
        inputs,
        len(during),
        answers,
        len(after),
        (final[0] - t_up) if final else float("nan"),
        (after[-1][0] - t_up) if after else 0.0,
        abs(kept - shown) < 1e-9 and abs(page_value - shown) < 1e-9,
    )


@dataclass
class Orbit:
    """Turning a 3-D view with the mouse for ``seconds``, then zooming with the wheel."""

    seconds: float
    moves: int  # pointer moves the page received while turning
    paints: int  # paints while turning
    zoom_paints: int  # paints for the wheel steps
    sent: int  # messages the panel sent the kernel meanwhile (stats.sent)
    comm: int  # comm messages on the kernel's websocket meanwhile
    turned: bool  # the picture changed by turning
    zoomed: bool  # and by zooming

    @property
    def fps(self) -> float:
        return self.paints / self.seconds if self.seconds > 0 else float("nan")

    @property
    def input_rate(self) -> float:
        return self.moves / self.seconds if self.seconds > 0 else float("nan")


def drag_mouse(
    page: Any, box: dict[str, float], seconds: float, rate_hz: float, dx: float = 120.0
) -> tuple[float, int]:
    """A left-button mouse drag across the middle of ``box``, paced at ``rate_hz`` moves per second."""
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    start, moves = time.monotonic(), 0
    while (elapsed := time.monotonic() - start) < seconds:
        f = elapsed / seconds
        page.mouse.move(x + dx * (2 * f if f <= 0.5 else 2 - 2 * f), y + 0.25 * dx * f)
        moves += 1
        pause = start + moves / rate_hz - time.monotonic()
        if pause > 0:
            time.sleep(pause)
    page.mouse.up()
    return time.monotonic() - start, moves


def measure_orbit(page: Any, panel: PanelView, seconds: float = 1.0, rate_hz: float = 30.0, wheel: int = 5) -> Orbit:
    """Turn the panel's first 3-D view by a mouse drag, then zoom it by ``wheel`` wheel steps; count paints and
    the messages sent to the kernel meanwhile."""
    panel.node.scroll_into_view_if_needed()
    quiet(page, panel)
    watch = page.kin_watch
    before, sent0, comm0 = panel.picture(), panel.stats()["sent"], watch.comm
    n0, m0 = panel.count(), page.evaluate("window.__kinMoves")
    t0 = panel.now()
    box = panel.canvas().bounding_box()
    _, _ = drag_mouse(page, box, seconds, rate_hz)
    t1 = panel.now()
    moves = page.evaluate("window.__kinMoves") - m0
    turned = panel.picture()
    n1 = panel.count()
    page.mouse.move(box["x"] + box["width"] / 2, box["y"] + box["height"] / 2)
    for _ in range(wheel):
        page.mouse.wheel(0, -120)
        page.wait_for_timeout(30)
    page.wait_for_timeout(200)
    zoomed = panel.picture()
    p = panel.paints(n0)
    return Orbit(
        (t1 - t0) / 1e3,
        moves,
        len([t for t in p.t if t0 <= t <= t1]),
        panel.count() - n1,
        panel.stats()["sent"] - sent0,
        watch.comm - comm0,
        turned != before,
        zoomed != turned,
    )
