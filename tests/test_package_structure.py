"""The package a student can open (issue 24): files, classes and functions within their sizes, no import cycle."""

import ast
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
KIN = ROOT / "kin"
_spec = importlib.util.spec_from_file_location("kin_sizes_tool", ROOT / "tools" / "sizes.py")
assert _spec is not None and _spec.loader is not None
sizes = importlib.util.module_from_spec(_spec)
sys.modules[_spec.name] = sizes  # its NamedTuple needs its module
_spec.loader.exec_module(sizes)


def test_files_classes_and_functions_are_within_their_limits():
    bad, functions = sizes.over([str(KIN)])
    assert functions, "nothing was measured"
    assert not bad, "\n".join(f"{s.path}:{s.line} {s.kind} {s.name} has {s.lines} lines, above {s.limit}" for s in bad)


def test_the_size_checker_counts_code_without_the_docstring(tmp_path):
    body = "\n".join(f"    x{i} = {i}" for i in range(sizes.FUNCTION_LIMIT))
    doc = '    """A docstring\n\n    of four lines.\n    """\n'
    (tmp_path / "at_limit.py").write_text(f"def f():\n{doc}{body[: body.rindex(chr(10))]}\n")
    (tmp_path / "over.py").write_text(f"def f():\n{doc}{body}\n")
    bad, _ = sizes.over([str(tmp_path)])
    assert [(Path(s.path).name, s.name, s.lines) for s in bad] == [("over.py", "f", sizes.FUNCTION_LIMIT + 1)]
    big = "class C:\n" + "\n".join(f"    a{i} = {i}" for i in range(sizes.CLASS_LIMIT)) + "\n"
    (tmp_path / "over.py").write_text(big)
    (tmp_path / "at_limit.py").write_text("\n" * sizes.FILE_LIMIT)
    bad, _ = sizes.over([str(tmp_path)])
    assert [(s.kind, s.lines) for s in bad] == [("class", sizes.CLASS_LIMIT + 1)]


def _modules() -> dict[str, Path]:
    out = {}
    for path in sorted(KIN.rglob("*.py")):
        parts = path.relative_to(KIN.parent).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _type_checking(node: ast.AST) -> bool:
    return isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test)


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The kin modules a module imports when it runs (anywhere in it, imports under TYPE_CHECKING aside)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if _type_checking(node):
            return
        targets = []
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package.split(".")
            base = base[: len(base) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            targets = [module] + [f"{module}.{a.name}" for a in node.names]
        for t in targets:
            if t in modules:
                found.add(t)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text()))
    # a submodule's own packages are being imported already when it runs: not an edge
    return {t for t in found if not (name == t or name.startswith(t + "."))}


def test_no_import_cycle_among_kin_modules():
    modules = _modules()
    graph = {name: _imports(name, path, modules) for name, path in modules.items()}
    assert graph["kin.obstacles"] >= {"kin.sphere", "kin.trajectory"}, "the graph misses imports"
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                pytest.fail("import cycle: " + " -> ".join(stack[stack.index(nxt) :] + [nxt]))
            if nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for name in sorted(graph):
        if name not in state:
            visit(name)


def test_the_cycle_check_sees_a_cycle(tmp_path, monkeypatch):
    a = tmp_path / "kin" / "a.py"
    a.parent.mkdir()
    a.write_text("from .b import x\n")
    (tmp_path / "kin" / "b.py").write_text("def f():\n    from .a import y  # inside a function: still a cycle\n")
    (tmp_path / "kin" / "c.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .a import z\n"
    )
    modules = {"kin.a": a, "kin.b": tmp_path / "kin" / "b.py", "kin.c": tmp_path / "kin" / "c.py"}
    graph = {name: _imports(name, path, modules) for name, path in modules.items()}
    assert graph == {"kin.a": {"kin.b"}, "kin.b": {"kin.a"}, "kin.c": set()}


def test_every_kin_module_imports_in_a_fresh_interpreter():
    names = sorted(_modules())
    code = "import importlib, sys\nfor name in sys.argv[1:]:\n    importlib.import_module(name)\n"
    subprocess.run([sys.executable, "-c", code, *names], check=True, cwd=KIN.parent)
