"""Fixtures for the browser tests: one JupyterLab and one headless Chromium per session (see ``lab.py``).

Both are always stopped by the fixtures' teardown. Chromium's path comes from
``KIN_CHROMIUM`` (default ``/usr/bin/chromium``); without it the tests are
skipped with a message, except in CI (``CI`` set), where that is a failure.
"""

import os

import pytest

from . import lab


def _require_chromium():
    path = lab.chromium_path()
    if path.exists():
        return
    message = f"the browser tests need Chromium at {path} (apt-get install chromium, or set KIN_CHROMIUM)"
    if os.environ.get("CI"):
        pytest.fail(message + "; in CI a missing browser is a failure", pytrace=False)
    pytest.skip(message)


@pytest.fixture(scope="session")
def lab_server():
    """A running JupyterLab over a copy of the notebooks."""
    _require_chromium()
    with lab.LabServer() as server:
        yield server


@pytest.fixture(scope="session")
def browser():
    _require_chromium()
    with lab.chromium() as chromium:
        yield chromium


@pytest.fixture
def page(browser):
    """A fresh page at 1440 x 900 that records every frame the panels' canvases paint."""
    context = browser.new_context(viewport=lab.VIEWPORT)
    pg = context.new_page()
    pg.set_default_timeout(60_000)
    pg.add_init_script(lab.PROBE)
    errors = []
    pg.on("pageerror", lambda exc: errors.append(str(exc)))
    pg.kin_page_errors = errors
    try:
        yield pg
    finally:
        context.close()
