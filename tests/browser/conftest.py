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
    """A running JupyterLab over a copy of the notebooks, shared by every browser test."""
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
    """A fresh page at 1440 x 900 that stamps key presses and records page errors, console errors and the
    messages sent to the kernel (``page.kin_watch``)."""
    pg = lab.new_page(browser)
    try:
        yield pg
    finally:
        pg.context.close()
