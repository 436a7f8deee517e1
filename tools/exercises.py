"""Build the exercise notebooks with Otter Assign, hand them out, and grade submissions with Otter Run (no Docker).

The masters live in ``course/masters/exNN_topic.ipynb`` (Otter Assign format: questions, solutions and tests in
one notebook), away from what ``make lab`` serves. ``build`` writes, for each master, Otter's layout::

    build/exercises/<name>/student/<name>.ipynb       what the students get (no solutions, public tests only)
    build/exercises/<name>/autograder/<name>.ipynb    the solutions
    build/exercises/<name>/autograder/<name>-autograder_<time>.zip   what grading needs (public and hidden tests)

and copies the student notebook (and the checks' helper module) into ``notebooks/exercises/``, where the course
links point. ``handout`` writes ``build/handout/kin-course.zip``: kin, the course notebooks and the student
exercises, no master and no autograder. ``grade`` runs Otter Run on every submitted notebook, each in its own
process with a fresh working directory and HOME and a time limit, appends a row to ``scores.csv`` after each
one (a rerun skips those already there) and writes one feedback file per submission.

Usage (from the repository root)::

    .venv/bin/python tools/exercises.py build [--no-run-tests] [NAME ...]
    .venv/bin/python tools/exercises.py handout [--out DIR]
    .venv/bin/python tools/exercises.py grade NAME PATH [PATH ...] [--out DIR] [--timeout S] [--jobs N]

``PATH`` is a submitted ``.ipynb`` or a folder of them (searched recursively). ``build`` also checks that the
solutions earn full marks (Otter Assign grades them) unless ``--no-run-tests`` is given.
"""

from __future__ import annotations

import argparse
import csv
import json
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import zipfile
from multiprocessing.process import BaseProcess
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]
MASTERS = ROOT / "course" / "masters"
STUDENT = ROOT / "notebooks" / "exercises"
BUILD = ROOT / "build" / "exercises"
HELPER = "exercise_checks.py"  # the checks' shared module, next to every exercise notebook
TIMEOUT = 120.0  # s per submission
# what a handout holds: kin, its set-up, the course notebooks and the student exercises (git-tracked files only)
HANDOUT = (
    "kin/",
    "notebooks/",
    "tools/lab_settings.py",
    "Makefile",
    "environment.txt",
    "pyproject.toml",
    "README.md",
    "LICENSE",
)


class Built(NamedTuple):
    """The files Otter Assign wrote for one master."""

    name: str
    student: Path  # the notebook to hand out
    solutions: Path  # the autograder copy of the notebook, with solutions
    autograder: Path  # the autograder zip that Otter Run grades with


def masters() -> list[Path]:
    """The master notebooks, in course order."""
    return sorted(MASTERS.glob("ex[0-9][0-9]_*.ipynb"))


def find(name: str) -> Path:
    """The master called ``name`` (``ex02_inverse_kinematics``, or a unique prefix such as ``ex02``)."""
    hits = [m for m in masters() if m.stem == name] or [m for m in masters() if m.stem.startswith(name)]
    if len(hits) != 1:
        known = ", ".join(m.stem for m in masters())
        raise SystemExit(f"no single exercise matches {name!r}; the exercises are: {known}")
    return hits[0]


def built(name: str, dest: Path) -> Built:
    """The output of an earlier ``assign`` of ``name`` into ``dest``."""
    zips = sorted((dest / "autograder").glob(f"{name}-autograder_*.zip"))
    if not zips:
        raise SystemExit(f"{dest} holds no autograder for {name}: run `make exercises` first")
    return Built(name, dest / "student" / f"{name}.ipynb", dest / "autograder" / f"{name}.ipynb", zips[-1])


def assign(master: Path, dest: Path, *, run_tests: bool = True) -> Built:
    """Run Otter Assign on ``master`` into ``dest`` (emptied first), and return what it wrote."""
    from otter.assign import main as otter_assign

    if dest.exists():
        shutil.rmtree(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    cwd = os.getcwd()
    try:
        os.chdir(master.parent)  # Otter resolves the master's support files from here
        otter_assign(str(master), str(dest), no_run_tests=not run_tests, no_pdfs=True)
    finally:
        os.chdir(cwd)
    return built(master.stem, dest)


def student_copy(nb_path: Path) -> str:
    """The student notebook as committed: Otter's output with stable cell ids, so a rebuild changes nothing."""
    nb = json.loads(nb_path.read_text(encoding="utf-8"))
    for k, cell in enumerate(nb["cells"]):
        cell["id"] = f"cell-{k:03d}"
    return json.dumps(nb, indent=1, ensure_ascii=False) + "\n"


def publish(ex: Built, dest: Path = STUDENT) -> Path:
    """Copy the student notebook and the checks' helper of ``ex`` into ``dest`` (``notebooks/exercises/``)."""
    dest.mkdir(parents=True, exist_ok=True)
    target = dest / f"{ex.name}.ipynb"
    target.write_text(student_copy(ex.student), encoding="utf-8")
    shutil.copy(ex.student.parent / HELPER, dest / HELPER)
    return target


def handout(out: Path) -> Path:
    """Write ``out/kin-course.zip`` (and the folder ``out/kin-course/``): what students get, nothing of grading."""
    listed = subprocess.run(["git", "ls-files", "-z", *HANDOUT], cwd=ROOT, capture_output=True, check=True)
    files = [f for f in listed.stdout.decode().split("\0") if f]
    folder = out / "kin-course"
    if folder.exists():
        shutil.rmtree(folder)
    for f in files:
        (folder / f).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / f, folder / f)
    archive = out / "kin-course.zip"
    with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as z:
        for f in files:
            z.write(folder / f, f"kin-course/{f}")
    return archive


class QuestionResult(NamedTuple):
    """One question of a graded submission."""

    score: float
    possible: float
    messages: tuple[str, ...]  # the feedback of its failed checks, as the student sees it


# run ahead of the submission's own cells: the checks' comparisons are bound before any student code, and with a
# cell limit an alarm stops a cell that runs past it (the cells after it, and their checks, still run)
_PRELUDE = "import exercise_checks  # inserted by the grader, ahead of the submission's cells"
_WATCHDOG = """
def _kin_watchdog(limit, notes):
    import signal

    def expire(signum, frame):
        with open(notes, "a", encoding="utf-8") as f:
            f.write(f"a cell ran for more than {limit:g} s and was stopped\\n")
        raise TimeoutError(f"this cell ran for more than {limit:g} s: the grader stopped it")

    signal.signal(signal.SIGALRM, expire)
    get_ipython().events.register("pre_run_cell", lambda info: signal.setitimer(signal.ITIMER_REAL, limit))
    get_ipython().events.register("post_run_cell", lambda result: signal.setitimer(signal.ITIMER_REAL, 0))


_kin_watchdog({limit!r}, {notes!r})
del _kin_watchdog
"""


def grade(
    submission: Path,
    autograder: Path,
    name: str | None = None,
    *,
    cell_limit: float | None = None,
    notes: Path | None = None,
) -> dict[str, QuestionResult]:
    """Grade one notebook with Otter Run (no container), in this process's environment: question -> result.

    The submission is graded as a copy named after the exercise (``name``, or the submission's own name), with
    the checks' helper imported ahead of its cells. With ``cell_limit`` (s), a cell that runs longer is stopped
    and a line saying so is appended to ``notes``.
    """
    import nbformat
    from otter.api import grade_submission

    with tempfile.TemporaryDirectory() as tmp:
        nb = nbformat.read(submission, as_version=4)
        prelude = _PRELUDE
        if cell_limit is not None:
            prelude += "\n" + _WATCHDOG.format(limit=float(cell_limit), notes=str(notes or Path(tmp) / "notes.txt"))
        nb.cells.insert(0, nbformat.v4.new_code_cell(prelude))
        copy = Path(tmp) / f"{name or submission.stem}.ipynb"
        nbformat.write(nb, copy)
        results = grade_submission(str(copy), str(autograder), quiet=True)
    return {
        question: QuestionResult(
            float(r.score), float(r.possible), tuple(str(tc.message) for tc in r.test_case_results if not tc.passed)
        )
        for question, r in results.results.items()
    }


def feedback(results: dict[str, QuestionResult]) -> str:
    """What a student should read: each question's score and the messages of its failed checks."""
    lines = []
    for name, r in results.items():
        lines.append(f"{name}: {r.score:g} / {r.possible:g}")
        lines += ["    " + m.replace("\n", "\n    ") for m in r.messages]
    total, possible = sum(r.score for r in results.values()), sum(r.possible for r in results.values())
    lines.append(f"total: {total:g} / {possible:g}")
    return "\n".join(lines)


def points(ex: Built) -> dict[str, float]:
    """The points of each question of ``ex`` (public and hidden tests), from its autograder."""
    from otter.test_files import ExceptionTestFile

    with zipfile.ZipFile(ex.autograder) as z:
        tests = {Path(n).stem: z.read(n).decode() for n in z.namelist() if re.fullmatch(r"tests/[^/]+\.py", n)}
    return {
        q: float(sum(tc.points or 0 for tc in ExceptionTestFile.from_string(src).test_cases))
        for q, src in sorted(tests.items())
    }


class Submission(NamedTuple):
    """A notebook to grade, and how the scores name it: its path relative to the folder it was found in."""

    path: Path
    label: str


def _submissions(paths: list[str]) -> list[Submission]:
    found = []
    for p in map(Path, paths):
        if p.is_dir():
            found += [
                Submission(q, q.relative_to(p).as_posix())
                for q in sorted(p.rglob("*.ipynb"))
                if not any(part.startswith(".") for part in q.relative_to(p).parts)
            ]
        elif p.suffix == ".ipynb" and p.is_file():
            found.append(Submission(p, p.name))
        else:
            raise SystemExit(f"{p} is neither a notebook (.ipynb) nor a folder of notebooks")
    if not found:
        raise SystemExit(f"no notebooks found in {', '.join(paths)}")
    return found


class _InProcess:
    """Stands in for nbconvert's ExecutePreprocessor in a grading worker: runs the cells in the worker's own IPython
    shell. The worker is forked from a process that has otter and kin imported, where a new kernel would import them
    again: that was most of the time a submission took. Each worker grades one submission and ends."""

    def __init__(self, config=None, **kwargs):  # noqa: ARG002 - what ExecutePreprocessor takes
        try:
            self.cwd = str(config.GradingPreprocessor.cwd) if config is not None else None
        except AttributeError:
            self.cwd = None

    def preprocess(self, nb, resources=None):
        import contextlib

        from IPython.core.interactiveshell import InteractiveShell
        from traitlets.config import Config

        if self.cwd:
            os.chdir(self.cwd)  # where Otter put the submission, its tests and the checks' helper
        config = Config()
        config.HistoryManager.enabled = False
        shell = InteractiveShell.instance(config=config)
        with open(os.devnull, "w") as sink, contextlib.redirect_stdout(sink), contextlib.redirect_stderr(sink):
            for cell in nb.cells:
                if cell.cell_type == "code":
                    shell.run_cell(cell.source, store_history=False)
        return nb, resources


def _worker(path: Path, autograder: Path, name: str, scratch: Path, result: Path, cell_limit: float) -> None:
    """Grade one submission in this (forked) process, from a fresh working directory and HOME."""
    import nbconvert.preprocessors
    import otter.logging

    nbconvert.preprocessors.ExecutePreprocessor = _InProcess  # Otter looks it up when it grades
    # in one process, the kernel's log records would come back through the log server Otter starts: keep them out
    otter.logging.send_logs = otter.logging.set_level = lambda *_: None
    home, work = Path(scratch, "home"), Path(scratch, "work")
    home.mkdir()
    work.mkdir()
    os.environ.update(HOME=str(home), TMPDIR=str(work), IPYTHONDIR=str(home / ".ipython"))
    os.environ.pop("JUPYTER_CONFIG_DIR", None)
    tempfile.tempdir = str(work)
    os.chdir(work)
    notes = Path(scratch, "notes.txt")
    try:
        graded = grade(path, autograder, name, cell_limit=cell_limit, notes=notes)
        out = {q: r._asdict() for q, r in graded.items()}
        stopped = len(notes.read_text(encoding="utf-8").splitlines()) if notes.exists() else 0
        status = f"ok, {stopped} cell(s) stopped after {cell_limit:g} s" if stopped else "ok"
    except Exception as exc:  # a notebook that cannot be read or run is a crashed submission, not a crashed class
        out, status = {}, f"crashed: {type(exc).__name__}: {str(exc)[:300]}"
    result.write_text(json.dumps({"status": status, "results": out}), encoding="utf-8")


def _kill(process: BaseProcess) -> None:
    """End a worker that ran past its time, and what it started (the notebook's kernel), by their ids."""
    import psutil

    try:
        family = psutil.Process(process.pid).children(recursive=True)
    except psutil.NoSuchProcess:
        family = []
    for p in family:
        try:
            p.kill()
        except psutil.NoSuchProcess:
            pass
    process.kill()
    process.join()


def _slug(label: str, taken: set[str]) -> str:
    """A feedback file name for ``label`` that no other submission of this folder has."""
    base = re.sub(r"[^A-Za-z0-9._-]+", "_", label.removesuffix(".ipynb").replace("/", "--")) or "submission"
    name, k = f"{base}.txt", 1
    while name in taken:
        k += 1
        name = f"{base}-{k}.txt"
    taken.add(name)
    return name


def grade_all(ex: Built, subs: list[Submission], out: Path, *, timeout: float = TIMEOUT, jobs: int = 1) -> Path:
    """Grade ``subs`` into ``out``: ``scores.csv`` gains a row as each one finishes; those already in it are skipped."""
    out.mkdir(parents=True, exist_ok=True)
    table = out / "scores.csv"
    questions = points(ex)
    fields = ["submission", "status", *questions, "total", "possible", "seconds", "feedback"]
    done, taken = set(), set()
    if table.exists():
        with open(table, newline="", encoding="utf-8") as f:
            for row in csv.DictReader(f):
                done.add(row["submission"])
                taken.add(row["feedback"])
    else:
        with open(table, "w", newline="", encoding="utf-8") as f:
            csv.DictWriter(f, fieldnames=fields).writeheader()
    pending = [s for s in subs if s.label not in done]
    if len(pending) < len(subs):
        print(f"{len(subs) - len(pending)} submissions already in {table}: skipped")
    fork = multiprocessing.get_context("fork")
    running: dict[Submission, tuple[BaseProcess, float, Path]] = {}
    with tempfile.TemporaryDirectory(prefix="kin-grading-") as scratch_root:
        while pending or running:
            while pending and len(running) < jobs:
                sub = pending.pop(0)
                scratch = Path(tempfile.mkdtemp(dir=scratch_root))
                result = scratch / "result.json"
                p = fork.Process(
                    target=_worker,
                    args=(sub.path.resolve(), ex.autograder.resolve(), ex.name, scratch, result, timeout / 2),
                )
                p.start()
                running[sub] = (p, time.monotonic(), result)
            time.sleep(0.05)
            for sub, (p, start, result) in list(running.items()):
                elapsed = time.monotonic() - start
                if p.exitcode is None and elapsed <= timeout:
                    continue
                if p.exitcode is None:
                    _kill(p)
                    status, results = f"timeout: stopped after {timeout:g} s", {}
                elif result.exists():
                    got = json.loads(result.read_text(encoding="utf-8"))
                    status, results = (
                        got["status"],
                        {
                            q: QuestionResult(r["score"], r["possible"], tuple(r["messages"]))
                            for q, r in got["results"].items()
                        },
                    )
                else:
                    status, results = f"crashed: the grading process ended with exit code {p.exitcode}", {}
                del running[sub]
                _record(table, fields, out, sub, status, results, questions, elapsed, taken)
    return table


def _record(
    table: Path,
    fields: list[str],
    out: Path,
    sub: Submission,
    status: str,
    results: dict[str, QuestionResult],
    questions: dict[str, float],
    elapsed: float,
    taken: set[str],
) -> None:
    """Append one submission's row to ``scores.csv`` and write its feedback file."""
    full = {q: results.get(q, QuestionResult(0.0, possible, ())) for q, possible in questions.items()}
    text = feedback(full)
    if status.startswith("ok,"):
        text = (
            f"One of your cells ran for more than {status.split('after ')[-1]} and was stopped by the "
            "grader; the checks after it ran without what it should have done. Run your notebook with Kernel > "
            "Restart & Run All before handing it in: it must finish in a few seconds per cell.\n" + text
        )
    elif status != "ok":
        text = (
            f"Grading did not finish ({status}): every question it did not reach scores 0. Run your notebook "
            "with Kernel > Restart & Run All: it must finish without errors and without waiting for input.\n" + text
        )
    name = _slug(sub.label, taken)
    (out / name).write_text(text + "\n", encoding="utf-8")
    total = sum(r.score for r in full.values())
    row = {
        "submission": sub.label,
        "status": status,
        **{q: f"{r.score:g}" for q, r in full.items()},
        "total": f"{total:g}",
        "possible": f"{sum(questions.values()):g}",
        "seconds": f"{elapsed:.1f}",
        "feedback": name,
    }
    with open(table, "a", newline="", encoding="utf-8") as f:
        csv.DictWriter(f, fieldnames=fields).writerow(row)
    print(f"{sub.label}: {total:g} / {sum(questions.values()):g} ({status}, {elapsed:.1f} s)", flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build", help="otter assign every master (or the named ones); publish the student notebooks")
    b.add_argument("names", nargs="*", help="exercise names or prefixes (default: all)")
    b.add_argument("--no-run-tests", action="store_true", help="do not grade the solutions while building")
    h = sub.add_parser("handout", help="write the zip a teacher gives out (no masters, no autograder)")
    h.add_argument("--out", default=str(ROOT / "build" / "handout"), help="folder for kin-course.zip")
    g = sub.add_parser("grade", help="grade submitted notebooks of one exercise")
    g.add_argument("name", help="the exercise, e.g. ex02_inverse_kinematics or ex02")
    g.add_argument("paths", nargs="+", help="submitted notebooks, or folders of them")
    g.add_argument(
        "--out", help="where to write scores.csv and the feedback files (default: build/exercises/<name>/graded)"
    )
    g.add_argument("--timeout", type=float, default=TIMEOUT, help=f"seconds per submission (default {TIMEOUT:g})")
    g.add_argument("--jobs", type=int, default=1, help="submissions graded at once (default 1)")
    args = parser.parse_args(argv)

    if args.command == "build":
        chosen = [find(n) for n in args.names] if args.names else masters()
        for master in chosen:
            out = publish(assign(master, BUILD / master.stem, run_tests=not args.no_run_tests))
            print(f"{master.stem}: hand out {out.relative_to(ROOT)}")
        return 0
    if args.command == "handout":
        print(f"handout: {handout(Path(args.out))}")
        return 0

    # imported once here, so that each forked grading process starts warm
    import IPython.core.interactiveshell  # noqa: F401
    import nbconvert.preprocessors  # noqa: F401
    import otter.api
    import otter.execute  # noqa: F401

    import kin  # noqa: F401

    master = find(args.name)
    ex = built(master.stem, BUILD / master.stem)
    out = Path(args.out) if args.out else BUILD / master.stem / "graded"
    start = time.monotonic()
    table = grade_all(ex, _submissions(args.paths), out, timeout=args.timeout, jobs=max(1, args.jobs))
    print(f"scores in {table}, feedback per submission in {out}/ ({time.monotonic() - start:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
