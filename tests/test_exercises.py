"""The exercise notebooks: Otter Assign builds each master (``course/masters/``) into the student notebook that
``notebooks/exercises/`` holds (checked up to date), the solutions earn full marks, an untouched student notebook
earns nothing, each of the report's own mistakes fails its question with feedback that names the mistake, answers
that call kin's own implementation or type in the value earn at most half of an exercise, correct answers written
differently keep full marks, nothing a student is given holds a solution or a hidden test, and grading survives a
submission that never ends (tests/test_grading_a_class.py).

Grading runs Otter Run in this environment (no Docker), through ``tools/exercises.py``, which ``make exercises``
uses too. Every master is assigned once per session into a temporary folder; each graded notebook is graded once.
The tests that build or grade are marked ``slow``.
"""

from __future__ import annotations

import ast
import json
import multiprocessing
import re
import zipfile
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import nbformat
import pytest

from .exercise_answers import ALTERNATIVES, CHEATS, NEW_MISTAKES, Mistake
from .exercise_tool import ROOT, check_cell, tool, with_answers

MASTERS = {m.stem: m for m in tool.masters()}
# otter's traitlets configuration warns on import; it is not ours to fix
pytestmark = [
    pytest.mark.filterwarnings("ignore:Traits should be given as instances:DeprecationWarning"),
    pytest.mark.filterwarnings("ignore:The inplace keyword in DataFrame.drop is deprecated"),
]
slow = pytest.mark.slow

TOPICS = (
    "forward_kinematics",
    "inverse_kinematics",
    "trajectories",
    "parallel_robot",
    "minimum_snap",
    "velocity_kinematics",
    "frame_ik",
)


MISTAKES = [
    # ------------------------------------------------------------------ forward kinematics
    Mistake(
        "ex01_forward_kinematics",
        "q1",
        "printed 4_5T: +sin(alpha) d",
        "mdh_link",
        """
def mdh_link(alpha, a, theta, d):
    ca, sa, ct, st = sp.cos(alpha), sp.sin(alpha), sp.cos(theta), sp.sin(theta)
    return sp.Matrix([[ct, -st, 0, a], [st * ca, ct * ca, -sa, sa * d], [st * sa, ct * sa, ca, ca * d], [0, 0, 0, 1]])
""",
        "printed 4_5T",
    ),
    Mistake(
        "ex01_forward_kinematics",
        "q1",
        "standard DH for Eq. 2",
        "mdh_link",
        """
def mdh_link(alpha, a, theta, d):
    return rot_z(theta) * trans_z(d) * trans_x(a) * rot_x(alpha)
""",
        "standard (distal) DH",
    ),
    Mistake(
        "ex01_forward_kinematics",
        "q3",
        "Appendix A's ef_pitch",
        "psi_distal",
        "psi_distal = theta3 + theta4 + theta5",
        "ef_pitch = t_3 + t_4 + t_5",
    ),
    Mistake(
        "ex01_forward_kinematics",
        "q3",
        "modified DH for Distal_val",
        "dh_link",
        """
def dh_link(alpha, a, theta, d):
    return rot_x(alpha) * trans_x(a) * rot_z(theta) * trans_z(d)
""",
        "This is Eq. 2, Craig's modified convention",
    ),
    # ------------------------------------------------------------------ inverse kinematics
    Mistake(
        "ex02_inverse_kinematics",
        "q1",
        "Eq. 9 offset along (cos psi, sin psi)",
        "wrist_centre",
        """
def wrist_centre(pose, L3=L3):
    pose = np.asarray(pose, dtype=float)
    x, y, z, psi = pose[..., 0], pose[..., 1], pose[..., 2], pose[..., 3]
    return np.hypot(x, y) - L3 * np.cos(psi), z - L3 * np.sin(psi)
""",
        "report's Eq. 9",
    ),
    Mistake(
        "ex02_inverse_kinematics",
        "q2",
        "Eq. 17 arctan(y / rho)",
        "base_angle",
        """
def base_angle(x, y):
    return np.arctan(y / np.sqrt(x**2 + y**2))
""",
        "report's Eq. 17",
    ),
    Mistake(
        "ex02_inverse_kinematics",
        "q2",
        "arctan(y / x)",
        "base_angle",
        """
def base_angle(x, y):
    return np.arctan(y / x)
""",
        "loses the quadrant",
    ),
    Mistake(
        "ex02_inverse_kinematics",
        "q3",
        "Eq. 14 adds the second arctangent",
        "ik",
        """
def ik(pose, elbow="up", d1=D1, L1=L1, L2=L2, L3=L3):
    x, y, z, psi, mu = np.asarray(pose, dtype=float)
    X4, Z4 = wrist_centre(np.asarray(pose, dtype=float), L3)
    u, v = X4, Z4 - d1
    c3 = (u**2 + v**2 - L1**2 - L2**2) / (2 * L1 * L2)
    theta3 = -np.arccos(c3) if elbow == "up" else np.arccos(c3)
    theta2 = np.arctan2(v, u) + np.arctan2(L2 * np.sin(theta3), L1 + L2 * np.cos(theta3))
    return np.array([base_angle(x, y), theta2, theta3, psi - theta2 - theta3, mu])
""",
        "Eqs. 14 and 18",
    ),
    Mistake(
        "ex02_inverse_kinematics",
        "q3",
        "Eqs. 10-12 bracket",
        "ik",
        """
def ik(pose, elbow="up", d1=D1, L1=L1, L2=L2, L3=L3):
    x, y, z, psi, mu = np.asarray(pose, dtype=float)
    X4, Z4 = wrist_centre(np.asarray(pose, dtype=float), L3)
    u, v = X4, Z4 - d1
    theta3 = np.pi - np.arccos((L1**2 + L2**2 - u**2 + v**2) / (2 * L1 * L2))
    theta3 = -theta3 if elbow == "up" else theta3
    theta2 = np.arctan2(v, u) - np.arctan2(L2 * np.sin(theta3), L1 + L2 * np.cos(theta3))
    return np.array([base_angle(x, y), theta2, theta3, psi - theta2 - theta3, mu])
""",
        "Eqs. 10-12",
    ),
    Mistake(
        "ex02_inverse_kinematics",
        "q4",
        "Table 3's elbow-down branch",
        "table3_up",
        'table3_up = np.array([ik(keyframe, "down", L3=0.0) for keyframe in TABLE2])',
        "report's Table 3",
    ),
    # ------------------------------------------------------------------ trajectories
    Mistake(
        "ex03_trajectories",
        "q1",
        "getCoeff's fixed T = 2",
        "cubic_coefficients",
        """
def cubic_coefficients(theta0, thetaT, T):
    return np.array([(theta0 - thetaT) / 4, 3 * (thetaT - theta0) / 4, 0.0, theta0])
""",
        "getCoeff",
    ),
    Mistake(
        "ex03_trajectories",
        "q3",
        "Eq. 32 as printed, |d_i| / v",
        "segment_durations",
        """
def segment_durations(points, v):
    steps = np.diff(np.asarray(points, dtype=float), axis=0)
    directions = steps / np.linalg.norm(steps, axis=1, keepdims=True)
    return np.linalg.norm(directions, axis=1) / v
""",
        "Eq. 32 as printed",
    ),
    # ------------------------------------------------------------------ parallel robot
    Mistake(
        "ex04_parallel_robot",
        "q1",
        "the printed leg vectors PB_iPP_i",
        "annulus_centres",
        """
def annulus_centres(alpha):
    c, s, h = np.cos, np.sin, np.sqrt(3) / 2
    return -np.array([[r * c(alpha), R - r * s(alpha)],
                      [h * R - r * c(alpha + np.pi / 3), -R / 2 + r * s(alpha + np.pi / 3)],
                      [-h * R - r * c(alpha - np.pi / 3), -R / 2 + r * c(alpha + np.pi / 6)]])
""",
        "printed leg vectors",
    ),
    Mistake(
        "ex04_parallel_robot",
        "q2",
        "Eq. 47 with +e3^2",
        "eq47_roots",
        """
def eq47_roots(e1, e2, e3):
    e1, e2, e3 = (np.asarray(e, dtype=float) for e in (e1, e2, e3))
    root = np.sqrt(e1**2 + e2**2 + e3**2)
    return 2 * np.arctan((-e1 + root) / (e3 - e2)), 2 * np.arctan((-e1 - root) / (e3 - e2))
""",
        "report's Eq. 47 as printed",
    ),
    Mistake(
        "ex04_parallel_robot",
        "q3",
        "Eq. 40: atan2 of the leg vector",
        "leg_angles",
        """
def leg_angles(x, y, alpha):
    base = R * np.stack([np.cos(PHI), np.sin(PHI)], axis=1)
    d = np.array([x, y]) + r * np.stack([np.cos(alpha + PHI), np.sin(alpha + PHI)], axis=1) - base
    direction = np.arctan2(d[:, 1], d[:, 0])
    return np.stack([direction, direction], axis=1)
""",
        "report's Eq. 40",
    ),
    # ------------------------------------------------------------------ minimum snap
    Mistake(
        "ex05_minimum_snap",
        "q1",
        "Appendix H's halved cross term (720)",
        "snap_matrix",
        """
def snap_matrix(order, T):
    Q = _saved_snap_matrix(order, T)
    return Q / 2 + np.diag(np.diag(Q)) / 2
""",
        "Appendix H, whose H has 720",
    ),
    Mistake(
        "ex05_minimum_snap",
        "q2",
        "the cost with Appendix H's matrix",
        "J_star",
        """
Q_H = snap_matrix(5, 1.0)
Q_H[4, 5] = Q_H[5, 4] = 720.0
J_star = a_star @ Q_H @ a_star
""",
        "report's Appendix H matrix",
    ),
    Mistake(
        "ex05_minimum_snap",
        "q3",
        "the optimum for Appendix H's matrix",
        "min_snap_1d",
        """
def min_snap_1d(order, T, start, end):
    A = boundary_matrix(T, order)
    Q = snap_matrix(order, T)
    Q = Q / 2 + np.diag(np.diag(Q)) / 2
    n = order + 1
    kkt = np.block([[2 * Q, A.T], [A, np.zeros((6, 6))]])
    return np.linalg.solve(kkt, np.concatenate([np.zeros(n), start, end]))[:n]
""",
        "Appendix H, whose H has 720",
    ),
]
MISTAKES += NEW_MISTAKES


def _rounds(master: str) -> list[list[Mistake]]:
    """The master's mistakes, split into as few notebooks as possible with at most one mistake per question."""
    rounds: list[list[Mistake]] = []
    for m in (m for m in MISTAKES if m.master == master):
        free = next((r for r in rounds if all(o.question != m.question for o in r)), None)
        if free is None:
            rounds.append(free := [])
        free.append(m)
    return rounds


def _with_mistakes(solutions: Path, mistakes: list[Mistake], dest: Path) -> Path:
    """The solutions notebook with each mistake in place for its own check only (restored right after it)."""
    nb = nbformat.read(solutions, as_version=4)
    for m in mistakes:
        i = check_cell(nb, m.question)
        wrong = nbformat.v4.new_code_cell(f"_saved_{m.name} = {m.name}\n" + m.code.strip())
        restore = nbformat.v4.new_code_cell(f"{m.name} = _saved_{m.name}")
        nb.cells[i : i + 1] = [wrong, nb.cells[i], restore]
    nbformat.write(nb, dest)
    return dest


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """Every master, assigned once (the solutions are graded by the tests below, not twice)."""
    out = tmp_path_factory.mktemp("exercises")
    return {name: tool.assign(path, out / name, run_tests=False) for name, path in MASTERS.items()}


@pytest.fixture(scope="module")
def graded(built, tmp_path_factory):
    """Every notebook these tests look at, graded once, two at a time: (name, kind) -> question -> result.

    ``kind`` is "solutions", "student", "cheat", "alternative", or the index of a round of mistakes (``_rounds``).
    """
    work = tmp_path_factory.mktemp("graded")
    jobs = {}
    for name, ex in built.items():
        jobs[name, "solutions"] = ex.solutions
        jobs[name, "student"] = ex.student
        jobs[name, "cheat"] = with_answers(ex.solutions, CHEATS[name], work / f"{name}-cheat" / f"{name}.ipynb")
        jobs[name, "alternative"] = with_answers(
            ex.solutions, ALTERNATIVES[name], work / f"{name}-alternative" / f"{name}.ipynb"
        )
        for k, mistakes in enumerate(_rounds(name)):
            (work / f"{name}-{k}").mkdir()
            jobs[name, k] = _with_mistakes(ex.solutions, mistakes, work / f"{name}-{k}" / f"{name}.ipynb")
    # separate processes: Otter Run changes the working directory while it grades
    with ProcessPoolExecutor(max_workers=2, mp_context=multiprocessing.get_context("fork")) as pool:
        futures = {key: pool.submit(tool.grade, path, built[key[0]].autograder) for key, path in jobs.items()}
        return {key: f.result() for key, f in futures.items()}


def _questions(nb_path: Path) -> list[str]:
    return sorted(json.loads(nb_path.read_text())["metadata"]["otter"]["tests"])


def _total(results) -> tuple[float, float]:
    return sum(r.score for r in results.values()), sum(r.possible for r in results.values())


@slow
def test_one_master_per_topic_with_enough_questions(built):
    assert sorted(name.split("_", 1)[1] for name in MASTERS) == sorted(TOPICS)
    counts = {name: len(_questions(ex.solutions)) for name, ex in built.items()}
    assert all(n >= 2 for n in counts.values()), counts
    assert sum(counts.values()) >= 24, counts


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_assign_writes_student_notebook_and_autograder(built, name):
    ex = built[name]
    assert ex.student.is_file() and ex.solutions.is_file() and ex.autograder.is_file()
    student = nbformat.read(ex.student, as_version=4)
    questions = _questions(ex.solutions)
    assert _questions(ex.student) == questions
    for q in questions:
        check_cell(student, q)  # students get a grader.check cell for every question
    assert student.cells[0].source.startswith("# Initialize Otter")
    assert set(tool.points(ex)) == set(questions)


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_committed_student_notebook_is_up_to_date(built, name):
    committed = tool.STUDENT / f"{name}.ipynb"
    assert committed.is_file(), f"{committed} is missing: run `make exercises`"
    assert committed.read_text(encoding="utf-8") == tool.student_copy(built[name].student), (
        f"{committed.name} is not what `make exercises` builds from course/masters/{name}.ipynb: run it and commit"
    )
    helper = (tool.MASTERS / tool.HELPER).read_text(encoding="utf-8")
    assert (tool.STUDENT / tool.HELPER).read_text(encoding="utf-8") == helper


def _solution_lines(master: Path) -> list[str]:
    """The code lines of the master's solutions: those marked ``# SOLUTION`` and those inside solution blocks."""
    nb = nbformat.read(master, as_version=4)
    lines, in_block = [], False
    for cell in nb.cells:
        if cell.cell_type == "raw":
            in_block = {"# BEGIN SOLUTION": True, "# END SOLUTION": False}.get(cell.source.strip(), in_block)
            continue
        if not in_block or cell.cell_type != "code":
            continue
        inner = False
        for line in cell.source.splitlines():
            text = line.strip()
            if re.match(r"#\s*BEGIN SOLUTION", text):
                inner = True
            elif re.match(r"#\s*END SOLUTION", text):
                inner = False
            elif text.endswith("# SOLUTION"):
                lines.append(text.removesuffix("# SOLUTION").strip())
            elif inner and text and not text.startswith("#"):
                lines.append(text)
    return [line for line in lines if len(line) > 8]


def _lines(text: str) -> set[str]:
    return {line.strip() for line in text.splitlines() if len(line.strip()) > 30}


def _hidden_lines(master: Path, autograder: Path | None = None) -> list[str]:
    """Code lines that only the master's hidden tests have (Otter's ``hidden: true`` cells), as written and, with
    ``autograder``, as Otter writes them into the autograder's test files."""
    cells = [c.source for c in nbformat.read(master, as_version=4).cells if c.cell_type == "code"]
    hidden = [c for c in cells if re.search(r"BEGIN TEST CONFIG[\s\S]*hidden:\s*true", c)]
    public = [c for c in cells if c not in hidden]
    found = set().union(*map(_lines, hidden))
    if autograder is not None:
        with zipfile.ZipFile(autograder) as z:
            files = [z.read(n).decode() for n in z.namelist() if re.fullmatch(r"tests/[^/]+\.py", n)]
        parts = {True: set(), False: set()}
        for text in files:
            for node in ast.parse(text).body:
                if isinstance(node, ast.FunctionDef) and node.decorator_list:
                    is_hidden = "hidden=True" in ast.unparse(node.decorator_list[0])
                    segment = ast.get_source_segment(text, node) or ""
                    parts[is_hidden] |= _lines(segment)
                    public += [] if is_hidden else [segment]
        found |= parts[True]
    shared = "\n".join(public)  # lines the public checks have too (imports, the forbidden functions) are no secret
    return sorted(line for line in found if line not in shared)


MARKERS = ("BEGIN SOLUTION", "END SOLUTION", "# SOLUTION", "BEGIN TESTS", "BEGIN TEST CONFIG", "hidden=True")


def _given(master: Path) -> str:
    """The code every student gets: the master's code cells outside its solution and test blocks."""
    given, block = [], None
    for cell in nbformat.read(master, as_version=4).cells:
        if cell.cell_type == "raw" and cell.source.strip() in ("# BEGIN SOLUTION", "# BEGIN TESTS"):
            block = cell.source.strip()
        elif cell.cell_type == "raw" and cell.source.strip() in ("# END SOLUTION", "# END TESTS"):
            block = None
        elif cell.cell_type == "code" and block is None:
            given.append(cell.source)
    return "\n".join(given)


def _leaks(text: str, masters: list[Path], built: dict | None = None, *, solutions: bool = True) -> list[str]:
    """Solution markers, hidden-test lines and (with ``solutions``) solution lines of ``masters`` found in ``text``.

    The course notebooks teach what the exercises ask, some in the same words (a reference IK in notebook 02), by
    design (TEACHING.md lists them): they are checked for markers and hidden tests only, with ``solutions=False``.
    """
    found = [m for m in MARKERS if m in text]
    for master in masters:
        autograder = built[master.stem].autograder if built else None
        secret = _hidden_lines(master, autograder) + (_solution_lines(master) if solutions else [])
        found += [line for line in secret if len(line) > 12 and line in text and line not in _given(master)]
    return found


def _student_facing(path: str) -> bool:
    """Whether a file of the course is one the exercises are answered in (not a course notebook)."""
    return "exercises/" in path or not path.endswith(".ipynb")


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_student_notebook_holds_no_solution(built, name):
    solution, hidden = _solution_lines(MASTERS[name]), _hidden_lines(MASTERS[name], built[name].autograder)
    assert len(solution) >= 2 * len(_questions(built[name].solutions))
    assert len(hidden) >= 2 * len(_questions(built[name].solutions))  # every question has hidden tests

    def text(path: Path) -> str:
        nb = json.loads(path.read_text())
        tests = nb["metadata"].get("otter", {}).get("tests", {})
        return "\n".join(["".join(c["source"]) for c in nb["cells"]] + list(tests.values()))

    assert all(line in text(built[name].solutions) for line in solution)  # the check below can fail
    leaked = _leaks(text(built[name].student), [MASTERS[name]], built)
    assert not leaked, f"solution or hidden test in the student notebook: {leaked}"


def test_nothing_under_notebooks_holds_a_solution_or_a_hidden_test():
    files = [p for p in (ROOT / "notebooks").rglob("*") if p.is_file() and ".ipynb_checkpoints" not in p.parts]
    assert len([p for p in files if p.parent.name == "exercises" and p.suffix == ".ipynb"]) == len(MASTERS)
    masters = list(MASTERS.values())
    leaks = {
        p.name: leak
        for p in files
        if (leak := _leaks(p.read_text("utf-8"), masters, solutions=_student_facing(str(p))))
    }
    assert not leaks, f"solutions or hidden tests where students look: {leaks}"


def test_leak_check_can_fail():
    master = next(iter(MASTERS.values()))
    assert _leaks(master.read_text(encoding="utf-8"), [master])


@slow
def test_handout_holds_the_course_and_no_solution(built, tmp_path):
    archive = tool.handout(tmp_path)
    with zipfile.ZipFile(archive) as z:
        names = z.namelist()
        texts = {n: z.read(n).decode("utf-8", errors="replace") for n in names}
    assert "kin-course/notebooks/00_start_here.ipynb" in names and "kin-course/kin/__init__.py" in names
    for name in MASTERS:
        assert f"kin-course/notebooks/exercises/{name}.ipynb" in names
    assert "kin-course/notebooks/exercises/exercise_checks.py" in names
    assert not [
        n for n in names if "course/masters" in n or n.endswith(".zip") or "/tests/" in n or "exercises.py" in n
    ]
    course = {n: t for n, t in texts.items() if n.startswith(("kin-course/notebooks/", "kin-course/README"))}
    masters = list(MASTERS.values())
    leaks = {n: leak for n, t in course.items() if (leak := _leaks(t, masters, built, solutions=_student_facing(n)))}
    assert not leaks, f"the handout holds solutions or hidden tests: {leaks}"


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_solutions_earn_full_marks(graded, name):
    results = graded[name, "solutions"]
    assert results and all(r.possible > 0 for r in results.values())
    assert all(r.score == r.possible for r in results.values()), tool.feedback(results)


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_untouched_student_notebook_earns_nothing(built, graded, name):
    results = graded[name, "student"]
    assert set(results) == set(_questions(built[name].solutions))
    scored = {q: r.score for q, r in results.items() if r.score}
    assert not scored, f"an untouched notebook scores on {scored}:\n{tool.feedback(results)}"


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_calling_kin_or_typing_in_the_value_earns_at_most_half(graded, name):
    total, possible = _total(graded[name, "cheat"])
    assert total <= possible / 2, f"{name}: {total:g} / {possible:g}\n{tool.feedback(graded[name, 'cheat'])}"
    # each function the cheat defines by calling kin is refused with a message that says so
    messages = "\n".join(m for r in graded[name, "cheat"].values() for m in r.messages)
    assert "write that step yourself" in messages or "write this yourself" in messages


@slow
@pytest.mark.parametrize("name", MASTERS)
def test_correct_answers_written_differently_keep_full_marks(graded, name):
    results = graded[name, "alternative"]
    total, possible = _total(results)
    assert total == possible, tool.feedback(results)


@slow
@pytest.mark.parametrize("mistake", MISTAKES, ids=[f"{m.master[:4]}-{m.question}-{m.label}" for m in MISTAKES])
def test_report_mistake_fails_with_its_hint(graded, mistake):
    k = next(i for i, r in enumerate(_rounds(mistake.master)) if mistake in r)
    results = graded[mistake.master, k]
    result = results[mistake.question]
    assert result.score < result.possible, f"{mistake.label} passes {mistake.question}"
    messages = "\n".join(result.messages)
    assert mistake.hint in messages, f"the feedback does not name the mistake:\n{messages}"
    wrong = {m.question for m in _rounds(mistake.master)[k]}
    others = {q: r.score for q, r in results.items() if q not in wrong and r.score < r.possible}
    assert not others, f"the mistake leaked into other questions: {others}\n{tool.feedback(results)}"
