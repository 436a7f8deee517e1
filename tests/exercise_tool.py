"""What the exercise tests share: ``tools/exercises.py`` loaded as a module, and the notebook editors that write a
graded variant of a solutions notebook (answers inserted before a question's check)."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("kin_exercises_tool", ROOT / "tools" / "exercises.py")
assert _spec is not None and _spec.loader is not None
tool = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = tool  # the grading workers find tool.grade by name
_spec.loader.exec_module(tool)


def check_cell(nb, question: str) -> int:
    """The index of ``question``'s one ``grader.check`` cell."""
    hits = [
        i for i, c in enumerate(nb.cells) if c.cell_type == "code" and c.source.strip() == f'grader.check("{question}")'
    ]
    assert len(hits) == 1, f"expected one grader.check cell for {question}, found {len(hits)}"
    return hits[0]


def with_answers(solutions: Path, answers: dict[str, str], dest: Path) -> Path:
    """The solutions notebook with ``answers`` (question -> code) run just before each question's check."""
    nb = nbformat.read(solutions, as_version=4)
    for question, code in answers.items():
        i = check_cell(nb, question)
        nb.cells.insert(i, nbformat.v4.new_code_cell(code.strip()))
    dest.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, dest)
    return dest
