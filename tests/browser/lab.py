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
keys on a slider, drag it, turn a 3-D view, click reset and play, save and
reopen) and read what happened: each panel's own record of its paints
(``root.kin.stats``: when, and a hash of the data drawn), the messages the
page sent to the kernel (``stats.sent`` and the websocket frames, counted by
:class:`Watch`), the kernel's view of a panel (``user_expressions``), and
JupyterLab's log console. The PNG panels of an older checkout keep their own
probes in :mod:`.lab_png` (the benchmark's baseline).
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
# In every page: the time of every key press, mouse release and pointer move (page clock, ms), and a record of
# every paint of every panel, kept on the panel's output (which outlives its view: JupyterLab draws an output
# anew when the kernel updates its display) beside root.kin.stats (which the page trims): the paint's time, the
# hash of all drawn data, the kernel's replies so far (a paint that follows a new reply is the kernel's) and a
# hash of the layer the page previews. The page pushes each paint's time into stats.times after it has drawn
# and set stats.hash, so the record is taken there. window.__kinViews counts the views recorded.
PROBE = """(() => {
  window.__kinKeys = [];
  window.__kinUps = [];
  window.__kinMoves = 0;
  window.__kinViews = 0;
  document.addEventListener('keydown', () => window.__kinKeys.push(performance.now()), true);
  document.addEventListener('mouseup', () => window.__kinUps.push(performance.now()), true);
  document.addEventListener('pointermove', () => { window.__kinMoves += 1; }, true);
  const LAYER = {fk: p => p.chain, samples: () => 'arm', sphere: p => p.layer};
  window.__kinRecordOf = root => { window.__kinRecord(root); return (root.closest('.jp-OutputArea-output') || root).__kinRec; };
  window.__kinRecord = root => {
    const kin = root.kin;
    if (!kin || kin.stats.__kinRecorded) { return; }
    kin.stats.__kinRecorded = true;
    window.__kinViews += 1;
    const out = root.closest('.jp-OutputArea-output') || root;
    const rec = out.__kinRec = out.__kinRec || {t: [], h: [], replies: [], layer: []};
    const stats = kin.stats;
    stats.times.push = function (...items) {
      const p = kin.scene().preview, l = p && LAYER[p.kind] ? kin.layer(LAYER[p.kind](p)) : null;
      let h = 0;
      if (l) { for (let i = 0; i < l.pts.length; i++) { h = (h * 31 + (Math.round(l.pts[i] * 1e6) | 0)) | 0; } }
      rec.t.push(items[0]); rec.h.push(stats.hash); rec.replies.push(stats.replies); rec.layer.push(h);
      return Array.prototype.push.apply(this, items);
    };
  };
  const scan = () => document.querySelectorAll('.kin-panel-root').forEach(root => window.__kinRecord(root));
  new MutationObserver(() => { scan(); queueMicrotask(scan); }).observe(document, {childList: true, subtree: true});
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

# Start code on the notebook's kernel and return at once (a long cell: the kernel is busy meanwhile).
KERNEL_START = """(code) => {
  const kernel = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
  kernel.requestExecute({code, silent: false, store_history: false});
  return true;
}"""

# The model ids of the panels' outputs (a div.kin-panel-root inside a widget output), in the notebook's order.
TAG_PANELS = """() => {
  const nb = window.jupyterapp.shell.currentWidget.content;
  const found = [];
  nb.widgets.forEach(cell => {
    if (!cell.outputArea) { return; }
    const model = cell.outputArea.model;
    for (let j = 0; j < model.length; j++) {
      const data = model.get(j).data['application/vnd.jupyter.widget-view+json'];
      const child = cell.outputArea.widgets[j];
      const root = child && child.node.querySelector('.kin-panel-root');
      if (!data || !root || !root.kin) { continue; }
      window.__kinRecord(root);
      found.push(data.model_id);
    }
  });
  return found;
}"""

READ_RECORD = """([root, n]) => {
  const r = window.__kinRecordOf(root);
  return {t: r.t.slice(n), h: r.h.slice(n), replies: r.replies.slice(n), layer: r.layer.slice(n), n: r.t.length};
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


class Watch:
    """What a page sends its kernels (comm messages on the websockets) and every error it reports.

    ``errors`` collects Playwright's page errors and the console's error messages; ``comm`` counts the
    ``comm_msg`` frames the page sent (each 'set', 'reset' and 'hello' of a panel is one), ``sets`` the 'set'
    messages among them; ``updates`` counts the ``update_display_data`` messages received (each draws a panel's
    output anew).
    """

    def __init__(self, page: Any) -> None:
        self.errors: list[str] = []
        self.comm = 0
        self.sets = 0
        self.updates = 0
        page.on("pageerror", lambda exc: self.errors.append(f"page error: {exc}"))
        page.on("console", self._console)
        page.on("websocket", self._socket)

    def _console(self, message: Any) -> None:
        if message.type == "error":
            self.errors.append(f"console: {message.text}"[:500])

    def _socket(self, ws: Any) -> None:
        ws.on("framesent", self._frame)
        ws.on("framereceived", self._received)

    def _received(self, payload: Any) -> None:
        data = payload if isinstance(payload, bytes) else str(payload).encode()
        self.updates += b"update_display_data" in data

    def _frame(self, payload: Any) -> None:
        data = payload if isinstance(payload, bytes) else str(payload).encode()
        if b"comm_msg" in data:
            self.comm += 1
            self.sets += b'"kind":"set"' in data


def new_page(browser: Any) -> Any:
    """A page at 1440 x 900 with :data:`PROBE` and a :class:`Watch` (``page.kin_watch``)."""
    context = browser.new_context(viewport=VIEWPORT)
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.add_init_script(PROBE)
    page.kin_watch = Watch(page)
    return page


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


def kernel_start(page: Any, code: str) -> None:
    """Start ``code`` on the notebook's kernel without waiting for it (it keeps the kernel busy)."""
    page.evaluate(KERNEL_START, code)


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


# the layer each kind of preview draws at once (see Preview in kin/widgets/scene.py)
PREVIEW_LAYER = {"fk": "arm", "samples": "arm", "sphere": "obstacle"}


@dataclass
class Paints:
    """A panel's paints since some moment: time (page clock, ms), data hash, replies so far, previewed layer's hash."""

    t: list[float]
    h: list[int]
    replies: list[int]
    layer: list[int]


@dataclass
class PanelView:
    """One panel on the page (``div.kin-panel-root``), its index, and where the kernel keeps it (``_kin_p[index]``)."""

    page: Any
    index: int
    model_id: str
    kind: str = ""
    names: list[str] = field(default_factory=list)
    preview: str | None = None  # "fk", "samples", "sphere": what the page draws at once; None: the kernel only

    @property
    def node(self) -> Any:
        """The panel's view (its newest, if JupyterLab has drawn the output anew)."""
        return self.page.locator(".jp-OutputArea-output .kin-panel-root").nth(self.index)

    @property
    def ref(self) -> str:
        return f"_kin_p[{self.index}]"

    def track(self, name: str) -> Any:
        """The range input of the slider ``name``."""
        return self.node.locator("input.kin-track").nth(self.names.index(name))

    def box(self, name: str) -> Any:
        """The number box of the slider ``name``."""
        return self.node.locator("input.kin-box").nth(self.names.index(name))

    def canvas(self, k: int = 0) -> Any:
        return self.node.locator("canvas.kin-canvas").nth(k)

    def js(self, body: str, arg: Any = None) -> Any:
        """Evaluate ``(root, arg) => body`` on the panel's root (``root.kin`` is the page's panel)."""
        return self.node.evaluate(f"(root, arg) => {body}", arg)

    def stats(self) -> dict[str, Any]:
        return self.js("({...root.kin.stats, times: undefined, hashes: undefined})")

    def values(self) -> dict[str, Any]:
        return self.js("root.kin.values()")

    def count(self) -> int:
        """Paints recorded so far."""
        return self.js("window.__kinRecordOf(root).t.length")

    def paints(self, since: int = 0) -> Paints:
        """The paints recorded from the ``since``-th on."""
        r = self.page.evaluate(READ_RECORD, [self.node.element_handle(), since])
        return Paints(r["t"], r["h"], r["replies"], r["layer"])

    def picture(self) -> str:
        """Every canvas of the panel as data URLs, joined: equal strings, equal pictures."""
        return self.js("[...root.querySelectorAll('canvas.kin-canvas')].map(c => c.toDataURL()).join(' ')")

    def waiting(self) -> bool:
        """Whether the "waiting for the kernel" mark shows."""
        return self.js("getComputedStyle(root.querySelector('.kin-waiting')).display !== 'none'")

    def now(self) -> float:
        return self.page.evaluate("performance.now()")


def find_panels(page: Any) -> list[PanelView]:
    """Every panel in the notebook, in order, each bound in the kernel as ``_kin_p[k]`` (by its model id)."""
    ids = page.evaluate(TAG_PANELS)
    kernel_run(
        page,
        f"_kin_ids = {ids!r}\n"
        "_kin_live = _kin_widgets.live_panels().values()\n"
        "_kin_p = {k: next(p for p in _kin_live if p.model_id == mid) for k, mid in enumerate(_kin_ids)}\n"
        "del _kin_live",
    )
    views = []
    for k, mid in enumerate(ids):
        view = PanelView(page, k, mid)
        view.kind, view.names, view.preview = kernel(
            page,
            f"[type(_kin_p[{k}]).__name__, list(_kin_p[{k}].sliders), getattr(_kin_p[{k}]._preview, 'kind', None)]",
        )
        views.append(view)
    page.kin_views = (page.evaluate("window.__kinViews"), page.kin_watch.updates)
    return views


def settle(page: Any) -> None:
    """Wait for the kernel to be idle and for every output it updated since :func:`find_panels` to be drawn anew.

    After a cell, and after every comm message, the kernel's hook puts each panel changed from code (by a cell,
    or by reset) into its displayed static picture too, and JupyterLab then draws that output anew: a new view.
    """
    wait_idle(page)
    page.evaluate("1")  # the websocket frames received so far are counted by now
    views, updates = page.kin_views
    page.wait_for_function("n => window.__kinViews >= n", arg=views + page.kin_watch.updates - updates)


def in_kernel(page: Any, code: str) -> None:
    """Run ``code`` in the kernel, as a cell that changes panels does, and wait for the views it draws anew."""
    kernel_run(page, code)
    settle(page)


def quiet(page: Any, panel: PanelView, rest_ms: float = 400.0, timeout_ms: float = 30_000.0) -> None:
    """Wait until the kernel is idle, the panel waits for no answer and has painted nothing for ``rest_ms``."""
    wait_idle(page)
    start = time.monotonic()
    while (time.monotonic() - start) * 1e3 < timeout_ms:
        last, now, waiting = page.evaluate(
            """root => { const t = window.__kinRecordOf(root).t; return [t.length ? t[t.length - 1] : -1e9, performance.now(),
                         getComputedStyle(root.querySelector('.kin-waiting')).display !== 'none']; }""",
            panel.node.element_handle(),
        )
        if not waiting and now - last >= rest_ms and page.evaluate(KERNEL_IDLE):
            return
        page.wait_for_timeout(50)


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
        h0, r0 = panel.js("[root.kin.stats.hash, root.kin.stats.replies]")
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
    n0, r0 = panel.count(), panel.stats()["replies"]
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
