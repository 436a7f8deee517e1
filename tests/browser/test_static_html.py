"""``make html`` opened from disk with the network off: every panel shows its last state, equations are typeset.

The pages are built with ``tools/static_html.py`` (what ``make html`` runs) into
a temporary folder and opened from ``file://`` in Chromium with every request
that is not to a local file aborted and recorded. One notebook is executed, as
``make html`` does (every notebook takes ~3 min): each panel's static fallback
is there (its SVG and the line saying to run the cell). Every notebook is also
converted from its saved outputs, without running it: on each page MathJax
typeset the equations (from the folder beside the page), with no MathJax error,
the console holds no error and nothing was asked of another host.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from urllib.parse import urlparse

import pytest

from kin.widgets import STATIC_HINT

from . import lab

sys.path.insert(0, str(lab.ROOT / "tools"))
import static_html  # (tools/ is not a package)

pytestmark = pytest.mark.browser

NOTEBOOK = "01_forward_kinematics"  # one ArmPanel and many equations; every notebook takes ~3 min
PANELS = 1

# The static picture is an SVG image from a data URL (JupyterLab's sanitizer removes inline SVG): decode and parse it
STATIC_PANELS = """() => [...document.querySelectorAll('.kin-static')].map(p => {
  const img = p.querySelector('img[src^="data:image/svg+xml;base64,"]');
  const text = img ? new TextDecoder().decode(Uint8Array.from(atob(img.src.split(',')[1]), c => c.charCodeAt(0))) : '';
  const doc = img ? new DOMParser().parseFromString(text, 'image/svg+xml') : null;
  return {svg: doc ? doc.querySelectorAll('svg').length : 0,
          paths: doc ? doc.querySelectorAll('polyline, path, line').length : 0,
          drawn: img ? img.naturalWidth : 0, hint: (p.querySelector('.kin-hint') || {}).textContent || ''};
})"""
TYPESET = """() => ({typeset: document.querySelectorAll('.MathJax, mjx-container, .MathJax_Display').length,
                    errors: document.querySelectorAll('.MathJax_Error, merror').length,
                    raw: [...document.querySelectorAll('.jp-MarkdownOutput')].filter(e => /\\$\\$|\\\\\\(/.test(e.textContent)).length})"""


COURSE = sorted(p.stem for p in (lab.ROOT / "notebooks").glob("*.ipynb"))


def _require_chromium() -> None:
    if not lab.chromium_path().exists():
        message = f"the browser tests need Chromium at {lab.chromium_path()}"
        if os.environ.get("CI"):
            pytest.fail(message + "; in CI a missing browser is a failure", pytrace=False)
        pytest.skip(message)


@pytest.fixture(scope="module")
def html_page(tmp_path_factory) -> Path:
    """One notebook executed and written as ``make html`` does."""
    _require_chromium()
    out = tmp_path_factory.mktemp("html")
    static_html.build([lab.ROOT / "notebooks" / f"{NOTEBOOK}.ipynb"], out)
    return out / f"{NOTEBOOK}.html"


@pytest.fixture(scope="module")
def saved_pages(tmp_path_factory) -> Path:
    """Every notebook written from its saved outputs, not run (seconds, not minutes)."""
    _require_chromium()
    out = tmp_path_factory.mktemp("html-saved")
    static_html.build([lab.ROOT / "notebooks" / f"{name}.ipynb" for name in COURSE], out, execute=False)
    return out


def open_offline(browser, path: Path) -> tuple[list[dict], dict, list[str], list[str]]:
    """Open ``path`` from disk with every other request aborted; its panels, its typesetting, errors, other hosts."""
    context = browser.new_context(viewport=lab.VIEWPORT)
    page = context.new_page()
    errors: list[str] = []
    foreign: list[str] = []

    def route(r):
        if urlparse(r.request.url).scheme in ("file", "data"):
            r.continue_()
        else:
            foreign.append(r.request.url)
            r.abort()

    context.route("**/*", route)
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda exc: errors.append(str(exc)))
    try:
        page.goto(path.as_uri())
        page.wait_for_function(
            "() => window.MathJax && MathJax.Hub && MathJax.Hub.queue.pending === 0"
            " && document.querySelectorAll('.MathJax, .MathJax_Display').length > 0",
            timeout=120_000,
            polling=250,
        )
        page.wait_for_timeout(500)  # fonts asked for by the last typeset
        return page.evaluate(STATIC_PANELS), page.evaluate(TYPESET), errors, foreign
    finally:
        context.close()


def test_html_offline_shows_panels_and_typeset_equations(browser, html_page):
    panels, math, errors, foreign = open_offline(browser, html_page)
    assert len(panels) == PANELS, panels
    for k, panel in enumerate(panels):
        assert panel["svg"] == 1 and panel["paths"] > 0 and panel["drawn"] > 0, f"panel {k} has no picture: {panel}"
        assert STATIC_HINT in panel["hint"], f"panel {k} lacks the line to run the cell: {panel}"
    assert math["typeset"] > 0 and math["errors"] == 0, math
    assert not errors, f"errors in the console: {errors}"
    assert not foreign, f"requests to other hosts: {foreign}"


@pytest.mark.parametrize("name", COURSE)
def test_every_page_typesets_offline_with_a_clean_console(browser, saved_pages, name):
    _, math, errors, foreign = open_offline(browser, saved_pages / f"{name}.html")
    assert math["typeset"] > 0 and math["errors"] == 0, math
    assert not errors, f"{name}: errors in the console: {errors}"
    assert not foreign, f"{name}: requests to other hosts: {foreign}"
