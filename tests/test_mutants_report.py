"""tools/mutants_report.py: the per-module table of mutmut's results (``make mutants-report``)."""

import datetime
import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
if not (ROOT / "tools" / "mutants_report.py").exists():  # under mutmut, which copies kin/ and tests/ only
    pytest.skip("tools/ is not here", allow_module_level=True)
_spec = importlib.util.spec_from_file_location("kin_mutants_report", ROOT / "tools" / "mutants_report.py")
assert _spec is not None and _spec.loader is not None
report = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = report  # its dataclass needs its module
_spec.loader.exec_module(report)


def _meta(path, codes):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"exit_code_by_key": codes}))


def test_counts_per_module_and_per_package(tmp_path, capsys):
    mutants = tmp_path / "mutants"
    _meta(mutants / "kin" / "pkg" / "a.py.meta", {"kin.pkg.a.x_f__mutmut_1": 1, "kin.pkg.a.x_f__mutmut_2": 0})
    _meta(mutants / "kin" / "pkg" / "b.py.meta", {"kin.pkg.b.x_g__mutmut_1": 0, "kin.pkg.b.x_g__mutmut_2": None})
    _meta(mutants / "kin" / "pkg" / "__init__.py.meta", {})
    listed = tmp_path / "MUTANTS.md"
    listed.write_text("- `kin.pkg.b.x_g__mutmut_1`: equivalent.\n")
    args = ["--mutants-dir", str(mutants), "--equivalent", str(listed), "--module", "kin.pkg"]
    assert report.main(args) == 0
    out = capsys.readouterr().out
    rows = {
        line.split()[0] + (" (all)" if "(all)" in line else ""): line.split()[-8:] for line in out.splitlines()[2:5]
    }
    assert rows["kin.pkg.a"] == ["2", "2", "1", "1", "0", "0", "50.0", "50.0"]
    assert rows["kin.pkg.b"] == ["2", "1", "0", "1", "0", "0", "0.0", "100.0"]
    assert rows["kin.pkg (all)"] == ["4", "3", "1", "2", "0", "0", "33.3", "66.7"]
    assert "kin.pkg.__init__" not in out  # a module without mutants
    assert "kin.pkg.a: 1 survivors not in MUTANTS.md\n  kin.pkg.a.x_f__mutmut_2" in out


def test_markdown_table_has_the_date_and_the_load():
    r = report.ModuleResult("kin.x", total=3, tested=2, killed=1, survived=1)
    text = report.format_markdown([r], datetime.date(2026, 12, 22), (1.0, 2.5, 3.25))
    assert "| `kin.x` | 3 | 2 | 1 | 1 | 0 | 0 | 50.0 | 50.0 |" in text
    assert text.endswith("Table of 2026-12-22; load averages 1.00, 2.50, 3.25 (1, 5, 15 min).")
