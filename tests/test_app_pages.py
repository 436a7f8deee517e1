"""The lecture app's pages (``app/*.ipynb``, served by ``make app``): one a course notebook, with all its panels.

Each page is run here, in-process, as Voila runs it: it must build, in order,
the panels that its course notebook builds, each without an error message. The
pages are committed without outputs (Voila runs them for every visitor).
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path
from typing import Any

import pytest

from kin.widgets import Panel

ROOT = Path(__file__).resolve().parents[1]
COURSE = sorted(p.stem for p in (ROOT / "notebooks").glob("0[1-9]_*.ipynb"))
BUILT = re.compile(r"widgets\.(\w+Panel)\(")


def code_of(path: Path) -> str:
    cells = json.loads(path.read_text())["cells"]
    return "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")


def run_page(name: str) -> list[Any]:
    """What the page shows: every ``display(...)`` and the value of its last line, in order."""
    tree = ast.parse(code_of(ROOT / "app" / f"{name}.ipynb"))
    shown: list[Any] = []
    namespace: dict[str, Any] = {"display": shown.append}
    last = tree.body.pop()
    assert isinstance(last, ast.Expr), f"the last line of app/{name}.ipynb must be the panel it shows"
    exec(compile(tree, name, "exec"), namespace)
    shown.append(eval(compile(ast.Expression(last.value), name, "eval"), namespace))
    return shown


def test_every_course_notebook_with_panels_has_a_page():
    with_panels = [n for n in COURSE if BUILT.search(code_of(ROOT / "notebooks" / f"{n}.ipynb"))]
    pages = sorted(p.stem for p in (ROOT / "app").glob("*.ipynb"))
    assert pages == with_panels


@pytest.mark.parametrize("name", sorted(p.stem for p in (ROOT / "app").glob("*.ipynb")))
def test_page_builds_the_notebooks_panels(name):
    expected = BUILT.findall(code_of(ROOT / "notebooks" / f"{name}.ipynb"))
    shown = run_page(name)
    assert [type(p).__name__ for p in shown] == expected
    for panel in shown:
        assert isinstance(panel, Panel) and panel.error is None, f"{name}: {type(panel).__name__}: {panel.error}"
    cells = json.loads((ROOT / "app" / f"{name}.ipynb").read_text())["cells"]
    assert all(not c.get("outputs") for c in cells if c["cell_type"] == "code"), f"app/{name}.ipynb has outputs"
