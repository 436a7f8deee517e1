"""Each narrative notebook reads as a course (issue 13): objectives first, errata after the idea, questions, summary.

These check the shape a teacher relies on, not the prose: the first cell states 3-5 objectives and that the asserts
are the notebook checking itself; no erratum comes before the first section; 2-4 questions with a collapsible answer;
a summary with LaTeX and links to the next notebook and the exercise master; the report's references; timing cells only
under "For developers" at the end; no private ``kin._x`` imports.
"""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
COURSE = sorted(NOTEBOOKS.glob("0[1-5]_*.ipynb"))

REFERENCES = {
    "01": ["Craig"],
    "02": ["Craig"],
    "04": ["Gosselin", "Angeles", "1990"],
    "05": ["Mellinger", "Kumar", "2011", "Richter", "Bry", "Roy", "2016", "Wang", "2022", "MINCO"],
}
TIMING = re.compile(r"timeit|perf_counter|time_redraw|best_of\(")


def cells(path):
    return json.loads(path.read_text())["cells"]


def source(cell):
    return "".join(cell["source"])


@pytest.fixture(params=COURSE, ids=lambda p: p.stem)
def notebook(request):
    return request.param


def test_five_course_notebooks():
    assert [p.stem[:2] for p in COURSE] == ["01", "02", "03", "04", "05"]


def test_opens_with_objectives_and_the_assert_sentence(notebook):
    first = source(cells(notebook)[0])
    assert first.startswith("# ")
    assert "## What you will learn" in first
    objectives = re.findall(r"^\d\. ", first.split("## What you will learn")[1].split("\n\n**")[0], flags=re.M)
    assert 3 <= len(objectives) <= 5, f"{len(objectives)} objectives"
    assert re.search(r"`assert`[^.]*notebook checking itself", first)
    assert "alert-warning" not in first and not re.search(
        r"\*\*What (the report gets wrong|this notebook corrects)", first
    )


def test_errata_sit_in_boxes_after_the_first_section(notebook):
    md = [source(c) for c in cells(notebook) if c["cell_type"] == "markdown"]
    first_section = next(i for i, s in enumerate(md) if re.search(r"^## 1\. ", s, flags=re.M))
    boxes = [i for i, s in enumerate(md) if '<div class="alert alert-warning">' in s]
    assert boxes, "no erratum box"
    assert min(boxes) >= first_section
    for i in boxes:
        for box in re.findall(r'<div class="alert alert-warning">(.*?)</div>', md[i], flags=re.S):
            assert box.strip().startswith("**Erratum"), box[:60]


def test_two_to_four_questions_with_collapsible_answers(notebook):
    md = [source(c) for c in cells(notebook) if c["cell_type"] == "markdown"]
    questions = next(s for s in md if s.startswith("## Check your understanding"))
    answers = re.findall(r"<details><summary>Answer</summary>(.*?)</details>", questions, flags=re.S)
    assert 2 <= len(answers) <= 4 and all(a.strip() for a in answers)


def test_ends_with_a_summary_linking_on(notebook):
    md = [source(c) for c in cells(notebook) if c["cell_type"] == "markdown"]
    summary = next(s for s in md if s.startswith("## Summary"))
    assert "$$" in summary, "no key equation in the summary"
    number = int(notebook.stem[:2])
    following = f"{number + 1:02d}_" if number < 5 else "00_start_here"
    assert re.search(rf"\]\({following}[a-z_]*\.ipynb\)", summary), "no link to the next notebook"
    assert f"](exercises/ex{notebook.stem}.ipynb)" in summary


def test_references_are_in_the_notebook(notebook):
    text = "\n".join(source(c) for c in cells(notebook) if c["cell_type"] == "markdown")
    for name in REFERENCES.get(notebook.stem[:2], []):
        assert name in text, f"{notebook.name} does not cite {name}"


def test_timing_cells_only_under_for_developers(notebook):
    nb = cells(notebook)
    start = next((i for i, c in enumerate(nb) if source(c).startswith("## For developers")), len(nb))
    assert all(c["cell_type"] == "code" for c in nb[start + 1 :])
    early = [source(c)[:60] for c in nb[:start] if c["cell_type"] == "code" and TIMING.search(source(c))]
    assert not early, f"timing cells before 'For developers': {early}"


@pytest.mark.parametrize("path", sorted(NOTEBOOKS.glob("*.ipynb")), ids=lambda p: p.stem)
def test_no_private_imports(path):
    code = "\n".join(source(c) for c in cells(path) if c["cell_type"] == "code")
    assert not re.search(r"(from|import)\s+kin(\.\w+)*\._\w+|from\s+kin(\.\w+)*\s+import[^\n]*\b_\w+", code)
