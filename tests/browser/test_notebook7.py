"""A notebook in Notebook 7 (the ``notebook`` package's own pages, ``/tree`` and ``/notebooks/...``), served by the
same server as the JupyterLab tests.

The file browser lists the notebooks; notebook 01 opens in its own page, Run All
runs it with no error, and its arm panel answers keys on a slider: the page
paints the chain at once (the printed FK) and the kernel keeps the value the
page shows; nothing reaches the browser's console.
"""

import pytest

from . import lab, measure


@pytest.mark.browser
def test_a_notebook_runs_and_its_panel_answers_in_notebook_7(page, lab_server):
    # Notebook 7.6.6 itself reports errors on its pages in this environment ("Cannot convert undefined or null to
    # object" and "reading 'schema'", from its own bundle), with or without a panel: the errors of its file
    # browser and of a notebook without a panel are what the panels' notebook may have, and no more
    page.goto(f"{lab_server.url}/tree/notebooks")
    page.locator(".jp-DirListing-item", has_text="01_forward_kinematics").first.wait_for(timeout=60_000)
    assert "/lab" not in page.url, f"Notebook 7's file browser sent the page to {page.url}"
    lab.open_in_notebook7(page, lab_server.url, "00_start_here")
    page.wait_for_timeout(1000)
    known = set(page.kin_watch.errors)
    page.kin_watch.errors.clear()
    lab.open_in_notebook7(page, lab_server.url, "01_forward_kinematics")
    assert "/notebooks/" in page.url and page.locator("#jp-top-panel, #top-panel-wrapper").count() >= 1
    lab.run_all(page)
    text = page.locator(".jp-NotebookPanel").inner_text()
    assert "Traceback" not in text and "Error displaying widget" not in text
    assert page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").count() == 0
    arm = next(p for p in lab.find_panels(page) if p.kind == "ArmPanel")
    assert arm.stats()["paints"] >= 1 and not arm.waiting()
    start, way = lab.kernel(page, f"{arm.ref}.sliders['theta2'].value"), measure.direction(arm, "theta2")
    keys = measure.measure_keys(page, arm, "theta2", presses=5)  # up, down, up, down, up
    assert keys.missed == 0 and len(keys.times) == 5, f"keys on theta2 in Notebook 7: {keys}"
    assert keys.median < 100, f"key to paint in Notebook 7: {keys.times} ms (the page previews the chain)"
    kept = lab.kernel(page, f"{arm.ref}.sliders['theta2'].value")
    assert kept == pytest.approx(start + way, abs=1e-9) and arm.values()["theta2"] == pytest.approx(kept, abs=1e-9)
    assert set(page.kin_watch.errors) <= known, f"errors beyond Notebook 7's own ({known}): {page.kin_watch.errors}"
    print(f"Notebook 7: key to paint {keys.times} ms")
