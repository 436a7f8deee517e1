"""Fixtures for the browser tests: one JupyterLab and one headless Chromium per session (see ``lab.py``).

Both are always stopped by the fixtures' teardown. ``make browser`` runs the tests on two workers (each its own
JupyterLab and Chromium): they wait on the page about half the time, so two share the two cores. The tests are
put in two groups of about equal length (:data:`WORKER`), so that each worker starts one server, once.

Chromium's path comes from
``KIN_CHROMIUM`` (default ``/usr/bin/chromium``); without it the tests are
skipped with a message, except in CI (``CI`` set), where that is a failure.
"""

import os

import pytest

from . import lab

# The worker each browser test runs on (``--dist loadgroup``), by test file or by notebook; seconds measured on
# 2 quiet cores: JupyterLab 01 39, 02 56, 03 45, 04 37, 05 36; Notebook 7 17; static HTML 50; Voila 22.
WORKER = {
    "02_inverse_kinematics": "a",
    "03_trajectories": "a",
    "01_forward_kinematics": "a",
    "test_notebook7.py": "a",
    "04_parallel_robot": "b",
    "05_minimum_snap": "b",
    "test_static_html.py": "b",
    "test_app.py": "b",
}


def pytest_collection_modifyitems(items):
    for item in items:
        notebook = getattr(item, "callspec", None) and item.callspec.params.get("name")
        key = notebook if item.path.name == "test_notebooks_in_browser.py" else item.path.name
        item.add_marker(pytest.mark.xdist_group(WORKER.get(key, "b")))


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
