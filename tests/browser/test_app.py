"""The lecture app (``make app``) in Chromium: every page renders its panels, offline, with a clean console.

A Voila server of the app (``tools/lecture_app.py``) runs on a free loopback port for
the module and is stopped after it. Each page of the app is opened with every
request to a host other than 127.0.0.1 aborted (and recorded), then:

1. each panel is drawn in the page (``div.kin-panel-root`` with its canvases);
2. a key press on a slider's track changes the drawn data (``root.kin.stats.hash``),
   and the kernel answers (a reply arrives and the message line changes);
   reset brings back the first drawing; dragging a 3-D view turns it (a paint)
   with no message to the kernel; play advances a trajectory's time;
3. the console holds no error and the page raised none, and no request or
   websocket went to a host other than 127.0.0.1.

The listing page links every page, and the server stops the kernels of pages
closed for 10 minutes (its log says so). A page load time (navigation to every
panel drawn) is printed for the record, not asserted.
"""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import urlparse

import pytest

from . import lab

sys.path.insert(0, str(lab.ROOT / "tools"))
import lecture_app  # (tools/ is not a package)

pytestmark = pytest.mark.browser

# Each page, and the panels it must draw, in order.
PAGES = {
    "01_forward_kinematics": 1,
    "02_inverse_kinematics": 2,
    "03_trajectories": 2,
    "04_parallel_robot": 1,
    "05_minimum_snap": 1,
}
LOCAL = "127.0.0.1"

# Per panel: the drawn data's hash, the message line and the kernel's replies, for before and after a key press.
PANEL_STATE = """root => ({hash: root.kin.stats.hash, replies: root.kin.stats.replies, sent: root.kin.stats.sent,
                         paints: root.kin.stats.paints, values: JSON.stringify(root.kin.values()),
                         message: root.querySelector('.kin-message').textContent,
                         canvases: root.querySelectorAll('canvas.kin-canvas').length,
                         views3d: (root.kin.scene().views || []).map((v, i) => v.kind === '3d' ? i : -1).filter(i => i >= 0)})"""
REPLIED = "([root, n]) => root.kin.stats.replies > n"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind((LOCAL, 0))
        return s.getsockname()[1]


@dataclass(frozen=True)
class Server:
    url: str
    log: Path


@pytest.fixture(scope="module")
def app_server():
    """A running Voila server of the app, stopped (with its kernels) after the module."""
    if not lab.chromium_path().exists():
        message = f"the browser tests need Chromium at {lab.chromium_path()}"
        if os.environ.get("CI"):
            pytest.fail(message + "; in CI a missing browser is a failure", pytrace=False)
        pytest.skip(message)
    port = _free_port()
    with tempfile.TemporaryDirectory(prefix="kin-app-") as runtime:
        env = lecture_app.environment() | {"JUPYTER_RUNTIME_DIR": runtime, "TMPDIR": runtime}  # its files go too
        log_path = Path(runtime) / "voila.log"
        log = open(log_path, "w")
        proc = subprocess.Popen(lecture_app.command(port), env=env, stdout=log, stderr=subprocess.STDOUT, cwd=runtime)
        url = f"http://{LOCAL}:{port}"
        try:
            deadline = time.monotonic() + 90
            while True:
                try:
                    with urllib.request.urlopen(url + "/", timeout=2) as response:
                        if response.status == 200:
                            break
                except OSError:
                    pass
                if proc.poll() is not None or time.monotonic() > deadline:
                    raise RuntimeError(f"Voila did not start; its log:\n{log_path.read_text()}")
                time.sleep(0.3)
            yield Server(url, log_path)
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=20)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            log.close()


@pytest.fixture
def offline_page(browser):
    """A page that aborts every request to another host and records it, its console errors and page errors."""
    context = browser.new_context(viewport=lab.VIEWPORT)
    page = context.new_page()
    page.set_default_timeout(120_000)
    page.kin_errors, page.kin_foreign = [], []

    def route(r):
        if urlparse(r.request.url).hostname == LOCAL:
            r.continue_()
        else:
            page.kin_foreign.append(r.request.url)
            r.abort()

    context.route(lambda url: urlparse(url).scheme in ("http", "https"), route)
    page.on("console", lambda m: page.kin_errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda exc: page.kin_errors.append(str(exc)))
    page.on("websocket", lambda ws: None if urlparse(ws.url).hostname == LOCAL else page.kin_foreign.append(ws.url))
    try:
        yield page
    finally:
        context.close()


def test_listing_links_every_page(app_server, offline_page):
    offline_page.goto(app_server.url + "/")
    links = offline_page.locator("a").evaluate_all("as => as.map(a => a.getAttribute('href'))")
    assert links == [f"/voila/render/{name}.ipynb" for name in PAGES], links
    assert not offline_page.kin_errors and not offline_page.kin_foreign, (
        offline_page.kin_errors,
        offline_page.kin_foreign,
    )


@pytest.mark.parametrize("name", list(PAGES))
def test_page_draws_its_panels_and_the_kernel_answers(app_server, offline_page, name):
    page = offline_page
    start = time.monotonic()
    page.goto(f"{app_server.url}/voila/render/{name}.ipynb")
    roots = page.locator("div.kin-panel-root")
    page.wait_for_function(
        "n => [...document.querySelectorAll('div.kin-panel-root')].filter(r => r.kin"
        " && r.querySelector('canvas.kin-canvas')).length === n",
        arg=PAGES[name],
        polling=200,
    )
    print(f"\n{name}: every panel drawn {time.monotonic() - start:.1f} s after navigation")
    assert roots.count() == PAGES[name]
    for k in range(PAGES[name]):
        root = roots.nth(k)
        what = f"{name} panel {k}"
        first = root.evaluate(PANEL_STATE)
        assert first["canvases"] >= 1, f"{what} has no canvas"
        key_press(page, root, first, what)
        reset(page, root, first, what)
        orbit(page, root, what)
        if root.locator("button.kin-button", has_text="play").is_visible():
            play(page, root, what)
    assert not page.kin_errors, f"{name}: errors in the console: {page.kin_errors}"
    assert not page.kin_foreign, f"{name}: requests to other hosts: {page.kin_foreign}"


def key_press(page, root, before, what):
    """ArrowRight on the first slider's track: the drawing changes and the kernel's answer changes the message."""
    root.locator("input.kin-track").first.focus()
    page.keyboard.press("ArrowRight")
    page.wait_for_function(REPLIED, arg=[root.element_handle(), before["replies"]], polling=100)
    after = root.evaluate(PANEL_STATE)
    assert after["hash"] != before["hash"], f"{what}: the key press did not change the drawing"
    assert after["message"] != before["message"], f"{what}: the kernel's answer left the message"


def reset(page, root, first, what):
    """The reset button: the kernel puts every control back, and the page draws the first state again."""
    replies = root.evaluate(PANEL_STATE)["replies"]
    root.locator("button.kin-button", has_text="reset").click()
    page.wait_for_function(REPLIED, arg=[root.element_handle(), replies], polling=100)
    after = root.evaluate(PANEL_STATE)
    assert (after["hash"], after["values"]) == (first["hash"], first["values"]), f"{what}: reset"


def orbit(page, root, what):
    """A drag on each 3-D view repaints it, and sends nothing to the kernel."""
    before = root.evaluate(PANEL_STATE)
    for i in before["views3d"]:
        canvas = root.locator("canvas.kin-canvas").nth(i)
        canvas.scroll_into_view_if_needed()
        box = canvas.bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        for step in range(1, 6):
            page.mouse.move(x + 12 * step, y + 4 * step)
        page.mouse.up()
    after = root.evaluate(PANEL_STATE)
    assert after["paints"] >= before["paints"] + len(before["views3d"]), f"{what}: the 3-D view did not turn"
    assert after["sent"] == before["sent"], f"{what}: turning the view sent a message to the kernel"


def play(page, root, what):
    """Play advances the time slider and the drawing, in the page; a second click pauses."""
    before = root.evaluate(PANEL_STATE)
    button = root.locator("button.kin-button", has_text="play")
    button.click()
    page.wait_for_timeout(600)
    root.locator("button.kin-button", has_text="pause").click()
    after = root.evaluate(PANEL_STATE)
    assert after["hash"] != before["hash"] and after["values"] != before["values"], f"{what}: play"


def test_server_stops_the_kernels_of_closed_pages(app_server, offline_page):
    # the server starts its culler with the first kernel: open a page
    offline_page.goto(f"{app_server.url}/voila/render/04_parallel_robot.ipynb")
    offline_page.wait_for_selector("div.kin-panel-root canvas.kin-canvas")
    assert "Culling kernels with idle durations > 600 seconds" in app_server.log.read_text()
