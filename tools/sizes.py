"""Measure the sizes of kin's files, classes and functions, and fail over the limits of the developer guide.

Limits: a file at most :data:`FILE_LIMIT` lines, a class at most :data:`CLASS_LIMIT` lines (from its first
decorator to its last line), a function at most :data:`FUNCTION_LIMIT` lines of code: from its ``def`` line to
its last line, its docstring excluded (blank lines and comments count: a function is read with them).

Usage::

    python tools/sizes.py [paths ...] [--exclude PATH ...] [--top N]

Without paths it measures ``kin/``. It prints every file, class and function over a limit and the ``--top``
longest functions, and exits with status 1 if anything is over a limit.
"""

from __future__ import annotations

import argparse
import ast
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

FILE_LIMIT = 800
CLASS_LIMIT = 400
FUNCTION_LIMIT = 60


class Size(NamedTuple):
    """One measured piece of code."""

    kind: str  # "file", "class" or "function"
    path: str
    name: str  # dotted within the file: Class.method
    line: int
    lines: int

    @property
    def limit(self) -> int:
        return {"file": FILE_LIMIT, "class": CLASS_LIMIT, "function": FUNCTION_LIMIT}[self.kind]


def _docstring_lines(node: ast.AST) -> int:
    body = getattr(node, "body", [])
    if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
        if isinstance(body[0].value.value, str):
            return body[0].end_lineno - body[0].lineno + 1  # type: ignore[operator]
    return 0


def _walk(nodes: list[ast.stmt], path: str, prefix: str) -> Iterator[Size]:
    for node in nodes:
        if isinstance(node, ast.ClassDef):
            start = node.decorator_list[0].lineno if node.decorator_list else node.lineno
            yield Size("class", path, prefix + node.name, start, node.end_lineno - start + 1)  # type: ignore[operator]
            yield from _walk(node.body, path, f"{prefix}{node.name}.")
        elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            code = node.end_lineno - node.lineno + 1 - _docstring_lines(node)  # type: ignore[operator]
            yield Size("function", path, prefix + node.name, node.lineno, code)
            yield from _walk(node.body, path, f"{prefix}{node.name}.")


def measure(path: Path) -> Iterator[Size]:
    """The sizes of one file: the file itself, then each class and function (nested ones too)."""
    text = path.read_text()
    yield Size("file", str(path), "", 1, len(text.splitlines()))
    yield from _walk(ast.parse(text, str(path)).body, str(path), "")


def files(paths: list[str], exclude: list[str]) -> list[Path]:
    """The Python files under ``paths``, without those under ``exclude``."""
    skip = [Path(p).resolve() for p in exclude]
    found = []
    for p in map(Path, paths):
        for f in sorted(p.rglob("*.py")) if p.is_dir() else [p]:
            r = f.resolve()
            if not any(r == s or s in r.parents for s in skip):
                found.append(f)
    return found


def over(paths: list[str], exclude: list[str] = ()) -> tuple[list[Size], list[Size]]:  # type: ignore[assignment]
    """Everything over its limit, and every function measured (longest first)."""
    sizes = [s for f in files(paths, list(exclude)) for s in measure(f)]
    functions = sorted((s for s in sizes if s.kind == "function"), key=lambda s: -s.lines)
    return [s for s in sizes if s.lines > s.limit], functions


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("paths", nargs="*", default=["kin"])
    parser.add_argument("--exclude", action="append", default=[], metavar="PATH")
    parser.add_argument("--top", type=int, default=5, help="list the N longest functions")
    args = parser.parse_args(argv)
    bad, functions = over(args.paths, args.exclude)
    for s in bad:
        print(f"{s.path}:{s.line}: {s.kind} {s.name or s.path} has {s.lines} lines, above {s.limit}")
    print(f"longest functions (lines of code, docstring excluded; limit {FUNCTION_LIMIT}):")
    for s in functions[: args.top]:
        print(f"  {s.lines:4d}  {s.path}:{s.line} {s.name}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
