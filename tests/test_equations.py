"""The equation index, kin/EQUATIONS.md: every equation found by its number, in code that carries its label."""

import importlib
import inspect
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
INDEX = ROOT / "kin" / "EQUATIONS.md"
#: The report's numbered equations and appendix listings.
EQUATIONS = [f"Eq. {n}" for n in range(1, 56)]
LISTINGS = [f"Appendix {c}" for c in "ABCDEFGH"]
#: Equations that no function computes (the notebook does the arithmetic).
NO_CODE = {"Eq. 1"}
#: The equations the issue names: each must be found, by its number, in code outside the as-printed copies.
REQUIRED = {6, *range(9, 20), *range(41, 48), 50}


def rows() -> dict[str, dict[str, object]]:
    out = {}
    for line in INDEX.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 5 and re.fullmatch(r"Eq\. \d+|Appendix [A-H]", cells[0]):
            assert cells[0] not in out, f"{cells[0]} is listed twice"
            out[cells[0]] = {
                "code": re.findall(r"`([\w.]+)`", cells[2]),
                "printed": re.findall(r"`([\w.]+)`", cells[3]),
                "notebook": cells[4],
            }
    return out


def resolve(dotted: str) -> object:
    """The object a dotted name names: the longest importable module, then attributes."""
    parts = dotted.split(".")
    for k in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:k]))
        except ImportError:
            continue
        for name in parts[k:]:
            obj = getattr(obj, name)  # AttributeError: the index names something that does not exist
        return obj
    raise ImportError(dotted)


def labelled(source: str, label: str) -> bool:
    """Whether the source carries ``label`` as a whole number (``Eq. 1`` is not found in ``Eq. 10``)."""
    return re.search(re.escape(label) + r"(?!\d)", source) is not None


def test_the_index_lists_every_equation_and_listing_once():
    assert list(rows()) == EQUATIONS + LISTINGS


@pytest.mark.parametrize("label", EQUATIONS + LISTINGS)
def test_each_entry_names_functions_that_exist_and_carry_its_label(label):
    entry = rows()[label]
    if label in NO_CODE:
        assert not entry["code"]
        return
    assert entry["code"], f"{label}: no function computes it"
    for dotted in entry["code"]:
        assert dotted.startswith("kin.") and not dotted.startswith("kin.report."), dotted
        obj = resolve(dotted)
        source = inspect.getsource(obj.fget if isinstance(obj, property) else obj)  # type: ignore[arg-type]
        assert labelled(source, label), f"{dotted} does not carry the label {label!r}"
    for dotted in entry["printed"]:
        assert dotted.startswith("kin.report."), dotted
        resolve(dotted)


@pytest.mark.parametrize("label", EQUATIONS + LISTINGS)
def test_each_entry_names_a_notebook_section_that_exists(label):
    match = re.fullmatch(r"(\d\d) §(\d+)", str(rows()[label]["notebook"]))
    assert match, rows()[label]["notebook"]
    (path,) = (ROOT / "notebooks").glob(f"{match[1]}_*.ipynb")
    cells = json.loads(path.read_text())["cells"]
    headings = {line for c in cells if c["cell_type"] == "markdown" for line in "".join(c["source"]).splitlines()}
    assert any(h.startswith(f"## {match[2]}. ") for h in headings), f"{path.name} has no section {match[2]}"


@pytest.mark.parametrize("n", sorted(REQUIRED))
def test_grep_finds_the_code_of_each_required_equation(n):
    """What a student's ``grep -rn "Eq. N" kin`` shows: code outside the as-printed copies, not only kin.report."""
    hits = [
        p
        for p in (ROOT / "kin").rglob("*.py")
        if "report" not in p.relative_to(ROOT / "kin").parts and labelled(p.read_text(), f"Eq. {n}")
    ]
    assert hits, f"Eq. {n} is labelled nowhere outside kin/report"


def test_no_equation_range_in_the_labels():
    """Labels are single numbers: a range (``Eqs. 9-15``) hides the numbers inside it from grep."""
    ranges = [
        f"{p.relative_to(ROOT)}: {m.group(0)}"
        for p in (ROOT / "kin").rglob("*.py")
        if "report" not in p.relative_to(ROOT / "kin").parts
        for m in re.finditer(r"Eqs?\. ?\d+ ?[-–] ?\d+", p.read_text())
    ]
    assert not ranges, ranges


def test_the_label_check_is_exact():
    assert labelled("see Eq. 1.", "Eq. 1") and not labelled("see Eq. 10", "Eq. 1")
    assert not labelled("Eqs. 9-15", "Eq. 10")
