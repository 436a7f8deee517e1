"""JupyterLab in a real browser, for the browser tests and the browser benchmark.

:class:`LabServer` runs a throw-away JupyterLab from this project's
environment on a free loopback port with no token, and with temporary root
(a copy of the notebooks, so running them never touches the committed files),
workspace, settings, data (a fresh trust database: a notebook opens untrusted,
as a fresh clone does) and runtime folders; its application settings and server
configuration are the ones ``make lab`` ships (``tools/lab_settings.py``). :func:`chromium` starts a
headless Chromium under Playwright: ``KIN_CHROMIUM`` names the executable
(default ``/usr/bin/chromium``; the GitHub workflow sets Google Chrome's path).

The page helpers drive a notebook as a student does (open it, Run All, press
keys on a slider, drag it, click reset and play, save and reopen) and read
what happened: the frames each panel's canvas painted (an init script wraps
``drawImage``), the kernel's view of a panel (``user_expressions``), and
JupyterLab's log console.
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import lab_settings  # noqa: E402  (tools/ is not a package)

SCREENSHOTS = ROOT / "build" / "screenshots"
VIEWPORT = {"width": 1440, "height": 900}
WIDGET_MIME = "application/vnd.jupyter.widget-view+json"

# Chromium flags for a closed network (no background fetches, sync, first-run, GPU) and for steady timing in a
# headless window (no throttling of timers or rendering in the background)
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--disable-background-timer-throttling",
    "--disable-renderer-backgrounding",
    "--disable-backgrounding-occluded-windows",
]

SERVER_CONFIG = """
c.ServerApp.ip = "127.0.0.1"
c.ServerApp.port = {port}
c.ServerApp.port_retries = 0
c.ServerApp.allow_root = True
c.ServerApp.open_browser = False
c.ServerApp.root_dir = {root!r}
c.IdentityProvider.token = ""
c.ServerApp.password = ""
c.ServerApp.disable_check_xsrf = True
c.LabApp.workspaces_dir = {workspaces!r}
c.LabApp.user_settings_dir = {settings!r}
c.LabApp.app_settings_dir = {app_settings!r}
c.LabApp.expose_app_in_browser = True
c.LabApp.news_url = None
c.LabApp.check_for_updates_class = "jupyterlab.NeverCheckForUpdate"
"""

# Render every cell (JupyterLab 4 only renders the visible ones by default) and skip the news prompt.
USER_SETTINGS = {
    "@jupyterlab/notebook-extension/tracker.jupyterlab-settings": '{"windowingMode": "none"}',
    "@jupyterlab/apputils-extension/notification.jupyterlab-settings": '{"fetchNews": "false", "checkForUpdates": false}',
}


def chromium_path() -> Path:
    return Path(os.environ.get("KIN_CHROMIUM", "/usr/bin/chromium"))


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LabServer:
    """A running JupyterLab over a copy of ``notebooks``; ``url`` is its base URL, ``root`` its folder.

    Parameters
    ----------
    notebooks : Path
        Folder of notebooks to copy (default: this project's).
    python_path : str, optional
        Put first on the kernel's ``PYTHONPATH`` (the benchmark's baseline: another checkout's ``kin``).
    execute : iterable of str
        Notebooks (stems) to re-run headless in the copy first, with ``jupyter nbconvert --execute``: what
        ``make notebooks`` commits, with the panels of this checkout.
    """

    def __init__(
        self, notebooks: Path | None = None, python_path: str | None = None, execute: tuple[str, ...] = ()
    ) -> None:
        self.base = Path(tempfile.mkdtemp(prefix="kin-lab-"))
        dirs = {n: self.base / n for n in ("root", "ws", "settings", "app", "data", "runtime", "config")}
        for folder in dirs.values():
            folder.mkdir()
        self.root = dirs["root"]
        shutil.copytree(notebooks or ROOT / "notebooks", self.root / "notebooks")
        for name, text in USER_SETTINGS.items():
            path = dirs["settings"] / name
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_text(text)
        lab_settings.write(dirs["app"])
        port = _free_port()
        config = lab_settings.write_server_config(dirs["config"])  # what make lab ships, then the test set-up
        assert config is not None
        config.write_text(
            config.read_text()
            + SERVER_CONFIG.format(
                port=port,
                root=str(self.root),
                workspaces=str(dirs["ws"]),
                settings=str(dirs["settings"]),
                app_settings=str(dirs["app"]),
            )
        )
        self.env = dict(
            os.environ,
            JUPYTER_CONFIG_DIR=str(dirs["config"]),
            JUPYTER_RUNTIME_DIR=str(dirs["runtime"]),
            JUPYTER_DATA_DIR=str(dirs["data"]),
            MPLBACKEND="Agg",
            PYDEVD_DISABLE_FILE_VALIDATION="1",
        )
        if python_path:
            self.env["PYTHONPATH"] = os.pathsep.join(filter(None, [python_path, self.env.get("PYTHONPATH")]))
        self._execute = tuple(execute)
        self.url = f"http://127.0.0.1:{port}"
        self._config = config
        self._proc: subprocess.Popen[bytes] | None = None
        self._log: Any = None

    def execute(self, stem: str) -> None:
        """Re-run one notebook of the copy headless, saving its outputs (restart and run all)."""
        path = self.root / "notebooks" / f"{stem}.ipynb"
        env = {k: v for k, v in self.env.items() if k not in ("JUPYTER_CONFIG_DIR", "JUPYTER_DATA_DIR")}
        subprocess.run(
            [
                sys.executable,
                "-m",
                "jupyter",
                "nbconvert",
                "--to",
                "notebook",
                "--execute",
                "--inplace",
                "--log-level=ERROR",
                str(path),
            ],
            env=env,
            check=True,
            cwd=path.parent,
            timeout=300,
        )

    def __enter__(self) -> LabServer:
        for stem in self._execute:
            self.execute(stem)
        self._log = open(self.base / "server.log", "w")
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "jupyter", "lab"],
            env=self.env,
            stdout=self._log,
            stderr=subprocess.STDOUT,
            cwd=self.root,
        )
        deadline = time.monotonic() + 90
        while True:
            try:
                with urllib.request.urlopen(f"{self.url}/api/status", timeout=2) as response:
                    if response.status == 200:
                        return self
            except OSError:
                pass
            if self._proc.poll() is not None or time.monotonic() > deadline:
                self.__exit__()
                raise RuntimeError(
                    f"JupyterLab did not start; its log:\n{(self.base / 'server.log').read_text()[-3000:]}"
                )
            time.sleep(0.3)

    def __exit__(self, *exc: object) -> None:
        if self._proc is not None:
            self._proc.terminate()
            try:
                self._proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self._proc.kill()
                self._proc.wait()
            self._proc = None
        if self._log is not None:
            self._log.close()
        shutil.rmtree(self.base, ignore_errors=True)


@contextmanager
def chromium():
    """Headless Chromium under Playwright (the system's, never a downloaded one)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=str(chromium_path()), headless=True, args=CHROMIUM_ARGS)
        try:
            yield browser
        finally:
            browser.close()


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

KERNEL_IDLE = """() => {
    const panel = window.jupyterapp.shell.currentWidget;
    const kernel = panel && panel.sessionContext && panel.sessionContext.session
        && panel.sessionContext.session.kernel;
    return kernel && kernel.connectionStatus === 'connected' && kernel.status === 'idle';
}"""

KERNEL_EXPR = """async (expr) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  const reply = await kernel.requestExecute({code: '', silent: true, store_history: false,
                                             user_expressions: {out: expr}}).done;
  const r = reply.content.user_expressions.out;
  if (r.status !== 'ok') { return {error: r.ename + ': ' + r.evalue}; }
  return {value: r.data['text/plain']};
}"""

KERNEL_RUN = """async (code) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  const reply = await kernel.requestExecute({code, silent: true, store_history: false}).done;
  return reply.content.status === 'ok' ? '' : reply.content.ename + ': ' + reply.content.evalue;
}"""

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

LOG_ENTRIES = """(level) => {
  const registry = window.jupyterapp.pluginRegistry._plugins.get('@jupyterlab/logconsole-extension:plugin').service;
  const logger = registry.getLogger(window.jupyterapp.shell.currentWidget.context.path);
  if (level) { logger.level = level; }
  const m = logger.outputAreaModel, out = [];
  for (let i = 0; i < m.length; i++) {
    const o = m.get(i), j = o.toJSON();
    out.push({level: o.level, type: j.output_type, text: (j.text || j.evalue || JSON.stringify(j.data || {})).slice(0, 400)});
  }
  return out;
}"""


def open_notebook(page: Any, url: str, name: str, *, reset: bool = True) -> None:
    """Open ``notebooks/name.ipynb`` and wait for its kernel."""
    page.goto(f"{url}/lab/tree/notebooks/{name}.ipynb" + ("?reset" if reset else ""))
    page.wait_for_function(
        "window.jupyterapp !== undefined && window.jupyterapp.shell.currentWidget !== null"
        " && window.jupyterapp.shell.currentWidget.context !== undefined"
    )
    page.wait_for_selector(".jp-NotebookPanel .jp-Cell", state="attached")
    page.wait_for_function(KERNEL_IDLE, timeout=120_000, polling=250)
    page.evaluate(LOG_ENTRIES, "debug")  # keep every message the kernel sends outside a cell


def shutdown_kernels(server: LabServer) -> None:
    """Stop every kernel session of the server, as closing the notebook (or coming back another day) does."""
    with urllib.request.urlopen(f"{server.url}/api/sessions") as response:
        sessions = json.loads(response.read())
    for session in sessions:
        request = urllib.request.Request(f"{server.url}/api/sessions/{session['id']}", method="DELETE")
        with urllib.request.urlopen(request) as response:
            response.read()


def run_all(page: Any) -> None:
    """Clear the outputs, Run All, and wait for every cell to finish and the kernel to go idle."""
    page.evaluate("window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs')")
    page.wait_for_function("""() => [...document.querySelectorAll('.jp-CodeCell .jp-InputArea-prompt')]
                                   .every(p => !/\\d/.test(p.textContent))""")
    page.evaluate("window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function(
        """() => {
            const prompts = [...document.querySelectorAll('.jp-CodeCell .jp-InputArea-prompt')].map(p => p.textContent);
            return prompts.length > 0 && prompts.every(t => /\\[\\d+\\]/.test(t));
        }""",
        timeout=240_000,
        polling=500,
    )
    wait_idle(page)
    kernel_run(page, "import gc as _kin_gc, json as _kin_json, kin.widgets as _kin_widgets")


def wait_idle(page: Any, timeout_ms: int = 60_000) -> None:
    page.wait_for_function(KERNEL_IDLE, timeout=timeout_ms, polling=100)


def kernel_run(page: Any, code: str) -> None:
    error = page.evaluate(KERNEL_RUN, code)
    if error:
        raise AssertionError(f"kernel code failed: {error}\n{code}")


def kernel(page: Any, expr: str) -> Any:
    """The value of a Python expression in the notebook's kernel, passed through JSON."""
    reply = page.evaluate(KERNEL_EXPR, f"_kin_json.dumps({expr})")
    if "error" in reply:
        raise AssertionError(f"kernel expression failed: {reply['error']}\n{expr}")
    return json.loads(ast.literal_eval(reply["value"]))


def log_entries(page: Any) -> list[dict[str, str]]:
    """JupyterLab's log console for the current notebook: what the kernel sent outside any cell."""
    return page.evaluate(LOG_ENTRIES, None)


def log_errors(page: Any) -> list[dict[str, str]]:
    return [e for e in log_entries(page) if e["level"] in ("error", "critical") or e["type"] == "error"]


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


def percentile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, max(0, round(q * (len(ordered) - 1))))]


@dataclass
class Latency:
    """Key press on a slider handle to the next painted frame of the panel's canvas (ms)."""

    times: list[float]
    missed: int

    @property
    def median(self) -> float:
        return statistics.median(self.times) if self.times else float("nan")

    @property
    def p90(self) -> float:
        return percentile(self.times, 0.9) if self.times else float("nan")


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
