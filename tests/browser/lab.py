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
JupyterLab's log console. :mod:`.measure` times key presses, drags and
orbits from that record; the PNG panels of an older checkout keep their own
probes in :mod:`.lab_png` (the benchmark's baseline).
"""

from __future__ import annotations

import ast
import json
import os
import shutil
import socket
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
c.JupyterNotebookApp.expose_app_in_browser = True


def _kin_static_paths():
    # jupyter_server caches where a static file was found by its name alone, for every static handler: once
    # Notebook 7 (/static/notebook/) served a font, JupyterLab's request for the same hashed name (/static/lab/)
    # finds Notebook 7's path, outside its root, and gets a 403. A cached path outside the roots is looked up again.
    from jupyter_server.base.handlers import FileFindHandler

    found = FileFindHandler.get_absolute_path.__func__

    def get_absolute_path(cls, roots, path):
        cached = cls._static_paths.get(path)
        if cached and not any(cached.startswith(root) for root in roots):
            with cls._lock:
                cls._static_paths.pop(path, None)
        return found(cls, roots, path)

    FileFindHandler.get_absolute_path = classmethod(get_absolute_path)


_kin_static_paths()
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
# hash of all drawn data, the kernel's replies drawn so far (replies less those dropped as older than what is
# drawn: a paint that follows a new one is the kernel's answer) and a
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
  const LAYER = {fk: p => p.chain, ik: p => p.chain, legs: p => p.layer, linear: p => p.layer, samples: () => 'arm', sphere: p => p.layer};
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
      if (!root.isConnected) {  // a view JupyterLab has taken off the page (its output drawn anew)
        window.__kinDetachedPaints = (window.__kinDetachedPaints || 0) + 1;
        return Array.prototype.push.apply(this, items);
      }
      const p = kin.scene().preview, l = p && LAYER[p.kind] ? kin.layer(LAYER[p.kind](p)) : null;
      let h = 0;
      if (l) { for (let i = 0; i < l.pts.length; i++) { h = (h * 31 + (Math.round(l.pts[i] * 1e6) | 0)) | 0; } }
      rec.t.push(items[0]); rec.h.push(stats.hash); rec.replies.push(stats.replies - stats.dropped); rec.layer.push(h);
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


def open_in_notebook7(page: Any, url: str, name: str) -> None:
    """Open ``notebooks/name.ipynb`` in Notebook 7's own page (``/notebooks/...``, the same server) and wait for
    its kernel."""
    page.goto(f"{url}/notebooks/notebooks/{name}.ipynb")
    page.wait_for_function(
        "window.jupyterapp !== undefined && window.jupyterapp.shell.currentWidget"
        " && window.jupyterapp.shell.currentWidget.context !== undefined"
    )
    page.wait_for_selector(".jp-NotebookPanel .jp-Cell", state="attached")
    page.wait_for_function(KERNEL_IDLE, timeout=120_000, polling=250)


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
PREVIEW_LAYER = {
    "fk": "arm",
    "ik": "arm",
    "legs": "joints",
    "linear": "position x",
    "samples": "arm",
    "sphere": "obstacle",
}


@dataclass
class Paints:
    """A panel's paints since some moment: time (page clock, ms), data hash, replies drawn so far, the previewed
    layer's hash."""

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
    preview: str | None = (
        None  # "fk", "legs", "linear", "samples", "sphere": what the page draws at once; None: the kernel only
    )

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
