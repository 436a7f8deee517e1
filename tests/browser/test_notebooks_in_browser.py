"""Every notebook in JupyterLab, as a student runs it: widgets render, sliders redraw, errors are friendly."""

import re
from pathlib import Path

import pytest

SCREENSHOTS = Path(__file__).resolve().parents[2] / "build" / "screenshots"

# notebook -> (number of sliders it defines, one value typed into one panel's slider that makes the
# target unreachable: (panel index, slider index, value), the friendly text the panel must then show)
NOTEBOOKS = {
    "01_forward_kinematics": (5, (0, 1, "-45"), "Outside the joint ranges"),
    "02_inverse_kinematics": (5, (0, 0, "750"), "Unreachable"),
    "03_trajectories": (6, (1, 1, "0"), "No plan"),
    "04_parallel_robot": (3, (0, 1, "200"), "Unreachable"),
    "05_minimum_snap": (4, (0, 1, "700"), "leaves the workspace"),
}

WIDGET_REPR = re.compile(r"(FloatSlider|IntSlider|Dropdown)\(value=|[VH]Box\(children=")


KERNEL_IDLE = """() => {
    const panel = window.jupyterapp.shell.currentWidget;
    const kernel = panel && panel.sessionContext && panel.sessionContext.session
        && panel.sessionContext.session.kernel;
    return kernel && kernel.connectionStatus === 'connected' && kernel.status === 'idle';
}"""


def run_all(page, url, name):
    page.goto(f"{url}/lab/tree/notebooks/{name}.ipynb?reset")
    page.wait_for_function("window.jupyterapp !== undefined && window.jupyterapp.shell.currentWidget !== null")
    page.wait_for_selector(".jp-NotebookPanel .jp-Cell", state="attached")
    page.wait_for_function(KERNEL_IDLE, timeout=120_000, polling=250)
    # start from empty outputs, so that "every prompt shows a number" means this run has finished
    page.evaluate("window.jupyterapp.commands.execute('notebook:clear-all-cell-outputs')")
    page.wait_for_function("""() => [...document.querySelectorAll('.jp-CodeCell .jp-InputArea-prompt')]
                                   .every(p => !/\\d/.test(p.textContent))""")
    page.evaluate("window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function(
        """() => {
            const prompts = [...document.querySelectorAll('.jp-CodeCell .jp-InputArea-prompt')].map(p => p.textContent);
            return prompts.length > 0 && prompts.every(t => /\\[\\d+\\]/.test(t));
        }""", timeout=180_000, polling=500)
    page.wait_for_function(KERNEL_IDLE, timeout=60_000, polling=250)


def panels(page):
    """The output areas that hold a slider panel, in notebook order."""
    return page.locator(".jp-OutputArea-output:has(.widget-slider)")


def canvas_png(panel):
    return panel.locator(".jupyter-matplotlib-canvas-div").first.screenshot()


def wait_for_change(panel, before, page, timeout_s=15):
    for _ in range(int(timeout_s / 0.25)):
        page.wait_for_timeout(250)
        after = canvas_png(panel)
        if after != before:
            return after
    raise AssertionError("the panel's figure did not change after the slider moved")


def set_readout(page, panel, index, value):
    """Type a value into a slider's readout, as a student would."""
    readout = panel.locator(".widget-slider .widget-readout").nth(index)
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type(value)
    page.keyboard.press("Enter")


@pytest.mark.browser
@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_widgets_work_in_jupyterlab(page, lab_server, name):
    try:
        check_notebook(page, lab_server, name)
    except Exception:
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / f"{name}-failure.png"))  # what the student would have seen
        raise


def check_notebook(page, lab_server, name):
    n_sliders, (panel_index, slider_index, bad_value), friendly = NOTEBOOKS[name]
    run_all(page, lab_server, name)

    text = page.locator(".jp-NotebookPanel").inner_text()
    assert "Error displaying widget" not in text
    assert not WIDGET_REPR.search(text), f"widget repr text visible: {WIDGET_REPR.search(text).group(0)}"
    assert page.locator(".jp-NotebookPanel .widget-slider").count() == n_sliders
    assert page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").count() == 0

    found = panels(page)
    assert found.count() >= 1
    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    for k in range(found.count()):  # move one slider of each panel with the keyboard, as a student would
        panel = found.nth(k)
        panel.scroll_into_view_if_needed()
        before = canvas_png(panel)
        handle = panel.locator(".widget-slider .noUi-handle").first
        handle.focus()
        for _ in range(5):
            page.keyboard.press("ArrowRight")
        wait_for_change(panel, before, page)
        if k == 0:
            panel.screenshot(path=str(SCREENSHOTS / f"{name}.png"))
    assert "Traceback" not in page.locator(".jp-NotebookPanel").inner_text()

    panel = found.nth(panel_index)
    panel.scroll_into_view_if_needed()
    set_readout(page, panel, slider_index, bad_value)
    message = panel.locator(".kin-message")
    message.filter(has_text=friendly).wait_for(timeout=20_000)
    assert "Traceback" not in page.locator(".jp-NotebookPanel").inner_text()
