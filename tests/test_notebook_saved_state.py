"""The committed notebooks carry their panels' saved widget state, drawn by the page code the package ships.

A notebook opened without a kernel (after a clone, in ``make html``) draws each panel from the widget state saved
with it, module included (anywidget saves the ES module in the state). A stale copy would show students yesterday's
page code, and the browser tests open the committed notebooks as they are: when this fails, run ``make notebooks``.
"""

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUNDLE = ROOT / "kin" / "widgets" / "static" / "panel.js"
WITH_PANELS = sorted((ROOT / "notebooks").glob("0[1-5]_*.ipynb"))


def saved_modules(path: Path) -> list[str]:
    meta = json.loads(path.read_text(encoding="utf-8"))["metadata"]
    state = meta.get("widgets", {}).get("application/vnd.jupyter.widget-state+json", {}).get("state", {})
    return [m["state"]["_esm"] for m in state.values() if "_esm" in m.get("state", {})]


@pytest.mark.parametrize("path", WITH_PANELS, ids=lambda p: p.stem)
def test_saved_panels_use_the_shipped_bundle(path):
    modules = saved_modules(path)
    assert modules, f"{path.name} saved no panel state: run make notebooks"
    stale = sum(m.strip() != BUNDLE.read_text(encoding="utf-8").strip() for m in modules)
    assert stale == 0, f"{path.name}: {stale} of {len(modules)} panels saved an older page bundle: run make notebooks"
