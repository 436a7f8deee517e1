"""Grading a class folder with ``tools/exercises.py grade``: a submission that loops for ever is stopped (by the cell
limit, or killed at the time limit when it turns the alarm off), one that is not a notebook is reported as crashed,
each gets its row and its feedback file, and a rerun resumes without grading anything twice.

In a file of its own so that it runs beside the exercise tests (``make slow`` hands each file to a worker).
"""

from __future__ import annotations

import csv
import shutil
import time

import nbformat
import pytest

from .exercise_answers import CHEATS
from .exercise_tool import tool, with_answers

pytestmark = [
    pytest.mark.filterwarnings("ignore:Traits should be given as instances:DeprecationWarning"),
    pytest.mark.filterwarnings("ignore:The inplace keyword in DataFrame.drop is deprecated"),
]
slow = pytest.mark.slow

NAME = "ex03_trajectories"
# s per submission (the cell limit is half): a solved notebook grades in about 5 s, 10 s on a loaded machine
TIMEOUT = 30.0


@slow
def test_grading_survives_endless_loops_a_crash_and_a_rerun(tmp_path):
    ex = tool.assign(tool.find(NAME), tmp_path / "built", run_tests=False)
    name = NAME
    folder = tmp_path / "class"
    for student in ("alice", "bob"):  # the same file name in two folders: two rows, two feedback files
        (folder / student).mkdir(parents=True)
        shutil.copy(ex.solutions, folder / student / f"{name}.ipynb")
    loops = {  # one the cell limit stops, one that turns the alarm off and must be killed
        "loop.ipynb": "while True:\n    pass",
        # (it sleeps: a second spinning core would only slow the others)
        "stubborn.ipynb": "import signal, time\nsignal.signal(signal.SIGALRM, signal.SIG_IGN)\nwhile True:\n    time.sleep(1)",
    }
    for file, code in loops.items():
        nb = nbformat.read(ex.solutions, as_version=4)
        nb.cells.insert(2, nbformat.v4.new_code_cell(code))
        nbformat.write(nb, folder / file)
    (folder / "broken.ipynb").write_text("{ this is not a notebook", encoding="utf-8")
    with_answers(ex.solutions, CHEATS[name], folder / "cheat.ipynb")  # graded in the workers' own shell too
    out, timeout = tmp_path / "graded", TIMEOUT
    subs = tool._submissions([str(folder)])
    start = time.monotonic()
    table = tool.grade_all(ex, subs, out, timeout=timeout, jobs=2)
    elapsed = time.monotonic() - start
    with open(table, newline="", encoding="utf-8") as f:
        rows = {row["submission"]: row for row in csv.DictReader(f)}
    solved = [f"alice/{name}.ipynb", f"bob/{name}.ipynb"]
    assert set(rows) == {*solved, *loops, "broken.ipynb", "cheat.ipynb"}
    assert float(rows["cheat.ipynb"]["total"]) <= float(rows["cheat.ipynb"]["possible"]) / 2, rows["cheat.ipynb"]
    for label in [*solved, "loop.ipynb"]:  # the stopped cell only wasted time: the answers after it count
        assert rows[label]["status"].startswith("ok") and rows[label]["total"] == rows[label]["possible"], rows[label]
    assert "1 cell(s) stopped" in rows["loop.ipynb"]["status"]
    assert rows["stubborn.ipynb"]["status"].startswith("timeout") and float(rows["stubborn.ipynb"]["total"]) == 0
    assert rows["broken.ipynb"]["status"].startswith("crashed") and float(rows["broken.ipynb"]["total"]) == 0
    names = [row["feedback"] for row in rows.values()]
    assert len(set(names)) == 6 and all((out / n).is_file() for n in names)
    assert "did not finish" in (out / rows["stubborn.ipynb"]["feedback"]).read_text(encoding="utf-8")
    assert "was stopped" in (out / rows["loop.ipynb"]["feedback"]).read_text(encoding="utf-8")
    assert elapsed < 2 * timeout + 60, f"{elapsed:.0f} s: the endless loops held up the class"
    tool.grade_all(ex, subs, out, timeout=timeout, jobs=2)  # a rerun resumes: nothing is graded twice
    with open(table, newline="", encoding="utf-8") as f:
        assert len(list(csv.DictReader(f))) == 6
