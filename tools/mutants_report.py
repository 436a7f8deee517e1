"""Summarise mutmut's results per module (``make mutants-report``; run at the end of ``make mutants``).

Reads the ``mutants/<path>.py.meta`` files mutmut 3 writes (JSON; ``exit_code_by_key`` maps each mutant's
name to the exit code of its test run, ``null`` while not yet run) and prints, per module, the number of
mutants and how each ended, then the names of the survivors.

Columns
-------
total      mutants generated in the module
tested     mutants whose tests have run (total minus "not checked")
killed     a test failed (pytest exit code 1, or 3 for an internal error)
survived   every test passed
timeout    the run exceeded its CPU limit (counted apart: on a shared machine it may be load, not a kill)
other      no tests cover the mutant, skipped, suspicious, segfault, caught by the type checker
killed%    killed / tested
expl%      (killed + survivors listed in tests/MUTANTS.md as equivalent) / tested

``--markdown`` prints the same table as Markdown, with the date and the load averages, for tests/MUTANTS.md.

The exit-code table mirrors ``mutmut.stats.status_by_exit_code`` (mutmut 3.8), so this script needs
neither mutmut nor the project installed.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import signal
import sys
from dataclasses import dataclass, field
from pathlib import Path

#: mutmut 3.8's meaning of each exit code (mutmut/stats.py); anything else is "suspicious"
STATUS_BY_EXIT_CODE: dict[int | None, str] = {
    1: "killed",
    3: "killed",
    0: "survived",
    5: "no tests",
    2: "check was interrupted by user",
    None: "not checked",
    33: "no tests",
    34: "skipped",
    35: "suspicious",
    36: "timeout",
    37: "caught by type check",
    -24: "timeout",
    24: "timeout",
    152: "timeout",
    255: "timeout",
    -11: "segfault",
    -9: "segfault",
}

#: a mutant's name as mutmut prints it, e.g. kin.ppoly.x_jumps__mutmut_3 or kin.ppoly.xǁCǁm__mutmut_12
MUTANT_NAME = re.compile(r"kin\.[\w.ǁ]+?__mutmut_\d+")


def status_of(exit_code: int | None) -> str:
    """The status mutmut gives an exit code."""
    return STATUS_BY_EXIT_CODE.get(exit_code, "suspicious")


@dataclass
class ModuleResult:
    """How the mutants of one module ended."""

    module: str
    total: int = 0
    tested: int = 0
    killed: int = 0
    survived: int = 0
    timeout: int = 0
    other: int = 0
    survivors: list[str] = field(default_factory=list)
    timeouts: list[str] = field(default_factory=list)
    explained: list[str] = field(default_factory=list)

    @property
    def killed_percent(self) -> float:
        return 100.0 * self.killed / self.tested if self.tested else float("nan")

    @property
    def explained_percent(self) -> float:
        return 100.0 * (self.killed + len(self.explained)) / self.tested if self.tested else float("nan")


def module_of_meta(meta: Path, mutants_dir: Path) -> str:
    """``mutants/kin/ppoly.py.meta`` -> ``kin.ppoly``."""
    relative = meta.relative_to(mutants_dir).as_posix()
    return relative.removesuffix(".py.meta").replace("/", ".")


def summarise(meta: Path, mutants_dir: Path, equivalent: set[str]) -> ModuleResult:
    """Count the statuses in one ``.meta`` file; ``equivalent`` are the names listed in MUTANTS.md."""
    exit_code_by_key: dict[str, int | None] = json.loads(meta.read_text())["exit_code_by_key"]
    result = ModuleResult(module_of_meta(meta, mutants_dir))
    for name, exit_code in sorted(exit_code_by_key.items(), key=lambda item: natural_key(item[0])):
        status = status_of(exit_code)
        result.total += 1
        if status == "not checked":
            continue
        result.tested += 1
        if status == "killed":
            result.killed += 1
        elif status == "survived":
            result.survived += 1
            result.survivors.append(name)
            if name in equivalent:
                result.explained.append(name)
        elif status == "timeout":
            result.timeout += 1
            result.timeouts.append(name)
        else:
            result.other += 1
    return result


def natural_key(name: str) -> tuple[str, int]:
    """Sort ``..._mutmut_9`` before ``..._mutmut_10``."""
    stem, _, number = name.rpartition("__mutmut_")
    return (stem, int(number) if number.isdigit() else -1)


def equivalent_names(path: Path) -> set[str]:
    """Every mutant name mentioned in ``tests/MUTANTS.md`` (empty if the file is missing)."""
    if not path.exists():
        return set()
    return set(MUTANT_NAME.findall(path.read_text()))


def with_package_totals(results: list[ModuleResult]) -> list[ModuleResult]:
    """The results, each package's modules followed by a row ``kin.pkg (all)`` that sums them."""
    out: list[ModuleResult] = []
    by_package: dict[str, list[ModuleResult]] = {}
    for r in results:
        package = r.module.rsplit(".", 1)[0] if r.module.count(".") >= 2 else r.module
        by_package.setdefault(package, []).append(r)
    for package, rows in by_package.items():
        out.extend(rows)
        if len(rows) > 1:
            total = ModuleResult(f"{package} (all)")
            for r in rows:
                for name in ("total", "tested", "killed", "survived", "timeout", "other"):
                    setattr(total, name, getattr(total, name) + getattr(r, name))
                total.explained += r.explained
            out.append(total)
    return out


def format_table(results: list[ModuleResult]) -> str:
    header = (
        f"{'module':<26} {'total':>6} {'tested':>6} {'killed':>6} {'surv':>5} {'tmout':>5} {'other':>5} "
        f"{'killed%':>7} {'expl%':>6}"
    )
    lines = [header, "-" * len(header)]
    for r in results:
        lines.append(
            f"{r.module:<26} {r.total:>6} {r.tested:>6} {r.killed:>6} {r.survived:>5} {r.timeout:>5} {r.other:>5} "
            f"{r.killed_percent:>7.1f} {r.explained_percent:>6.1f}"
        )
    return "\n".join(lines)


def format_markdown(results: list[ModuleResult], when: datetime.date, load: tuple[float, float, float]) -> str:
    """The table as Markdown for tests/MUTANTS.md, with the date and the machine's load averages."""
    lines = [
        "| module | total | tested | killed | survived | timeout | other | killed % | explained % |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in results:
        lines.append(
            f"| `{r.module}` | {r.total} | {r.tested} | {r.killed} | {r.survived} | {r.timeout} | {r.other} "
            f"| {r.killed_percent:.1f} | {r.explained_percent:.1f} |"
        )
    lines.append("")
    lines.append(
        f"Table of {when.isoformat()}; load averages {load[0]:.2f}, {load[1]:.2f}, {load[2]:.2f} (1, 5, 15 min)."
    )
    return "\n".join(lines)


def _in(module: str, wanted: set[str]) -> bool:
    """Whether ``module`` is one of ``wanted`` or inside one of them (a package)."""
    return any(module == w or module.startswith(w + ".") for w in wanted)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").split("\n", 1)[0])
    parser.add_argument("--mutants-dir", type=Path, default=Path("mutants"), help="mutmut's output (default mutants/)")
    parser.add_argument(
        "--equivalent",
        type=Path,
        default=Path("tests/MUTANTS.md"),
        help="the list of equivalent mutants (default tests/MUTANTS.md)",
    )
    parser.add_argument(
        "--module",
        action="append",
        default=[],
        help="only this module, e.g. kin.ppoly (repeatable; a trailing * is ignored)",
    )
    parser.add_argument(
        "--all-survivors", action="store_true", help="also list the survivors already explained in MUTANTS.md"
    )
    parser.add_argument(
        "--markdown", action="store_true", help="print only the table, as Markdown with the date and the load"
    )
    args = parser.parse_args(argv)
    if hasattr(signal, "SIGPIPE"):  # `make mutants-report | head` ends quietly
        signal.signal(signal.SIGPIPE, signal.SIG_DFL)

    metas = sorted(args.mutants_dir.rglob("*.py.meta"))
    if not metas:
        print(f"No mutmut results under {args.mutants_dir}/ (run `make mutants` first).", file=sys.stderr)
        return 1
    wanted = {m.rstrip("*").rstrip(".") for m in args.module}
    equivalent = equivalent_names(args.equivalent)
    results = [summarise(meta, args.mutants_dir, equivalent) for meta in metas]
    # a package names its modules too: kin.minsnap is kin.minsnap.fast, kin.minsnap.qp, ...
    results = [r for r in results if r.total and (_in(r.module, wanted) if wanted else r.tested)]
    if not results:
        print("No tested mutants for the modules asked for.", file=sys.stderr)
        return 1

    if args.markdown:
        load = os.getloadavg() if hasattr(os, "getloadavg") else (float("nan"),) * 3
        print(format_markdown(with_package_totals(results), datetime.date.today(), load))
        return 0
    print(format_table(with_package_totals(results)))
    for r in results:
        unexplained = [n for n in r.survivors if args.all_survivors or n not in r.explained]
        if unexplained:
            label = "survivors" if args.all_survivors else "survivors not in MUTANTS.md"
            print(f"\n{r.module}: {len(unexplained)} {label}")
            print("\n".join(f"  {n}" for n in unexplained))
        if r.timeouts:
            print(f"\n{r.module}: {len(r.timeouts)} timeouts")
            print("\n".join(f"  {n}" for n in r.timeouts))
    return 0


if __name__ == "__main__":
    sys.exit(main())
