"""Build the exercise notebooks with Otter Assign and grade submissions with Otter Run (no Docker).

The masters live in ``notebooks/exercises/exNN_topic.ipynb`` (Otter Assign format: questions, solutions and
tests in one notebook). ``build`` writes, for each master, Otter's layout::

    build/exercises/<name>/student/<name>.ipynb       what the students get (no solutions, public tests)
    build/exercises/<name>/autograder/<name>.ipynb    the solutions
    build/exercises/<name>/autograder/<name>-autograder_<time>.zip   what grading needs

``grade`` runs Otter Run on every submitted notebook in the kin environment, writes one feedback file per
submission and a CSV of the scores, and prints a table.

Usage (from the repository root)::

    .venv/bin/python tools/exercises.py build [--no-run-tests] [NAME ...]
    .venv/bin/python tools/exercises.py grade NAME PATH [PATH ...] [--out DIR]

``PATH`` is a submitted ``.ipynb`` or a folder of them. ``build`` also checks that the solutions earn full
marks (Otter Assign grades them) unless ``--no-run-tests`` is given.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parents[1]
MASTERS = ROOT / "notebooks" / "exercises"
BUILD = ROOT / "build" / "exercises"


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
    otter_assign(str(master), str(dest), no_run_tests=not run_tests, no_pdfs=True)
    return built(master.stem, dest)


class QuestionResult(NamedTuple):
    """One question of a graded submission."""

    score: float
    possible: float
    messages: tuple[str, ...]  # the feedback of its failed checks, as the student sees it


def grade(submission: Path, autograder: Path, name: str | None = None) -> dict[str, QuestionResult]:
    """Grade one notebook with Otter Run (no container), in this environment: question -> result.

    With ``name`` (the exercise's name), a submission saved under another file name is graded under the name
    its Otter cell expects, so that each ``grader.check`` runs where the student ran it.
    """
    from otter.api import grade_submission

    with tempfile.TemporaryDirectory() as tmp:
        if name is not None and submission.name != f"{name}.ipynb":
            submission = Path(shutil.copy(submission, Path(tmp) / f"{name}.ipynb"))
        results = grade_submission(str(submission), str(autograder), quiet=True)
    return {
        question: QuestionResult(
            float(r.score), float(r.possible), tuple(tc.message for tc in r.test_case_results if not tc.passed)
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


def _submissions(paths: list[str]) -> list[Path]:
    found = []
    for p in map(Path, paths):
        if p.is_dir():
            found += sorted(q for q in p.glob("*.ipynb") if not q.name.startswith("."))
        elif p.suffix == ".ipynb" and p.is_file():
            found.append(p)
        else:
            raise SystemExit(f"{p} is neither a notebook (.ipynb) nor a folder of notebooks")
    if not found:
        raise SystemExit(f"no notebooks found in {', '.join(paths)}")
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build", help="otter assign every master (or the named ones) into build/exercises/")
    b.add_argument("names", nargs="*", help="exercise names or prefixes (default: all)")
    b.add_argument("--no-run-tests", action="store_true", help="do not grade the solutions while building")
    g = sub.add_parser("grade", help="grade submitted notebooks of one exercise")
    g.add_argument("name", help="the exercise, e.g. ex02_inverse_kinematics or ex02")
    g.add_argument("paths", nargs="+", help="submitted notebooks, or folders of them")
    g.add_argument(
        "--out", help="where to write scores.csv and the feedback files (default: build/exercises/<name>/graded)"
    )
    args = parser.parse_args(argv)

    if args.command == "build":
        chosen = [find(n) for n in args.names] if args.names else masters()
        for master in chosen:
            out = assign(master, BUILD / master.stem, run_tests=not args.no_run_tests)
            print(f"{master.stem}: hand out {out.student.relative_to(ROOT)}")
        return 0

    master = find(args.name)
    ex = built(master.stem, BUILD / master.stem)
    out = Path(args.out) if args.out else BUILD / master.stem / "graded"
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for path in _submissions(args.paths):
        results = grade(path, ex.autograder, ex.name)
        (out / f"{path.stem}.txt").write_text(feedback(results) + "\n", encoding="utf-8")
        total, possible = sum(r.score for r in results.values()), sum(r.possible for r in results.values())
        rows.append(
            {"submission": str(path), **{q: r.score for q, r in results.items()}, "total": total, "possible": possible}
        )
        print(f"{path.name}: {total:g} / {possible:g}")
    with open(out / "scores.csv", "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"scores in {out / 'scores.csv'}, feedback per submission in {out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
