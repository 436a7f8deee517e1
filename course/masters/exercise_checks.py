"""What the exercise checks share: comparisons bound at import, and ways to tell the student's own work from kin's.

Each exercise notebook imports this module in its first cell, before any of the student's code runs (the grading
tool imports it again ahead of the submission's cells), so the comparison functions below are the real numpy
ones even if a notebook rebinds ``np.allclose`` later. It holds no answer: the checks of each question live in the
exercise's autograder, the public ones also in the student notebook.

``own(fn, forbidden)`` calls the student's ``fn`` with kin's implementation of that same step switched off: each
forbidden function's code is swapped for one that raises ``WriteItYourself`` (caught here and turned into
feedback), so the step cannot be reached through any name. ``borrowed(fn, forbidden)`` is the static side: the
kin objects that ``fn`` (or a function of the student's that it calls) names.
"""

from __future__ import annotations

import contextlib
import dis
import os
import sys
import types
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

# bound once, here: a notebook that rebinds np.allclose & co. afterwards changes nothing below
allclose = np.allclose
isclose = np.isclose
array_equal = np.array_equal
asarray = np.asarray
default_rng = np.random.default_rng
_urandom = os.urandom


class WriteItYourself(BaseException):  # a BaseException: a student's ``except Exception`` passes it on
    """Raised by a kin function that a check has switched off while it runs the student's code."""


def fresh_rng(seed: int | None = None) -> np.random.Generator:
    """The generator a hidden check draws its inputs from.

    Seeded by the check's own seed, which only the autograder holds (so a regrade gives the same score), or anew
    from the operating system without one.
    """
    return default_rng(int.from_bytes(_urandom(8), "little") if seed is None else seed)


def _target(obj: Any) -> Any:
    """The plain function behind a method, property or bound method (what ``own`` switches off)."""
    if isinstance(obj, property):
        obj = obj.fget
    return getattr(obj, "__func__", obj)


def _label(obj: Any) -> str:
    f = _target(obj)
    return f"kin's {getattr(f, '__qualname__', repr(f))}"


def _stub(*args, **kwargs):  # noqa: ARG001 - takes whatever the switched-off function took
    raise __import__("exercise_checks").WriteItYourself(__import__("sys")._getframe(0).f_code.co_qualname)


@contextlib.contextmanager
def switched_off(forbidden: tuple[Any, ...]) -> Iterator[None]:
    """Make every function in ``forbidden`` raise ``WriteItYourself`` while the block runs (its code is swapped)."""
    saved: list[tuple[Any, types.CodeType]] = []
    try:
        for f in {id(_target(obj)): _target(obj) for obj in forbidden}.values():  # one swap per function
            code = f.__code__
            if code.co_freevars or code.co_filename == _stub.__code__.co_filename:
                continue  # a closure cannot take the stub's code; a stub is already off
            f.__code__ = _stub.__code__.replace(co_name=code.co_name, co_qualname=code.co_qualname)
            saved.append((f, code))
        yield
    finally:
        for f, code in reversed(saved):
            f.__code__ = code


def _kin_instance(value: Any) -> bool:
    return type(value).__module__.split(".")[0] == "kin" and not isinstance(value, type | types.FunctionType)


def _kin_module(value: Any) -> bool:
    return isinstance(value, types.ModuleType) and value.__name__.split(".")[0] == "kin"


def _kin_function(value: Any) -> bool:
    return callable(value) and str(getattr(value, "__module__", "") or "").split(".")[0] == "kin"


def _names(code: types.CodeType) -> Iterator[tuple[str, str]]:
    """The names a code object and its nested ones use: ("import", module), ("global", name) or ("attr", name)."""
    kinds = {
        "IMPORT_NAME": "import",
        "LOAD_GLOBAL": "global",
        "LOAD_NAME": "global",
        "IMPORT_FROM": "attr",
        "LOAD_ATTR": "attr",
        "LOAD_METHOD": "attr",
    }
    for ins in dis.get_instructions(code):
        if ins.opname in kinds:
            yield kinds[ins.opname], str(ins.argval)
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield from _names(const)


def borrowed(fn: Any, forbidden: tuple[Any, ...], seen: set[int] | None = None) -> list[str]:
    """What of kin the student's ``fn`` names: a function in ``forbidden``, directly or as a method of a kin object.

    Follows the student's own functions that ``fn`` calls by name (those defined in the notebook), and the
    defaults and closure of each.
    """
    seen = set() if seen is None else seen
    if not isinstance(fn, types.FunctionType) or id(fn) in seen:
        return []
    seen.add(id(fn))
    targets = {id(_target(f)): _label(f) for f in forbidden}
    names = {_target(f).__name__ for f in forbidden}
    found: list[str] = []
    values = list(fn.__defaults__ or ()) + [c.cell_contents for c in fn.__closure__ or () if _has(c)]
    used = list(_names(fn.__code__))
    attrs = {name for kind, name in used if kind == "attr"}
    for kind, name in used:
        if kind == "import" and name.split(".")[0] == "kin":
            found.append(f"an import of {name}")
        elif kind == "global" and name in fn.__globals__:
            values.append(fn.__globals__[name])
    kin_values = [v for v in values if _kin_instance(v) or _kin_module(v) or _kin_function(v)]
    if kin_values or any(kind == "import" and name.split(".")[0] == "kin" for kind, name in used):
        found += [f"kin's {name}" for name in sorted(names & attrs)]  # e.g. a.ik() on a kin object made inside
    for value in values:
        if id(_target(value)) in targets:
            found.append(targets[id(_target(value))])
        elif _kin_instance(value) and names & attrs:
            found.append(f"kin's {type(value).__name__} object for {', '.join(sorted(names & attrs))}")
        elif _kin_module(value):
            found += [
                targets[id(_target(getattr(value, n)))]
                for n in attrs
                if hasattr(value, n) and id(_target(getattr(value, n))) in targets
            ]
        elif isinstance(value, types.FunctionType) and value.__module__ == fn.__module__:
            found += borrowed(value, forbidden, seen)
    return sorted(set(found))


def _has(cell: Any) -> bool:
    try:
        cell.cell_contents  # noqa: B018 - an empty cell raises
    except ValueError:
        return False
    return True


def own(fn: Callable[..., Any], name: str, forbidden: tuple[Any, ...] = ()) -> Callable[..., Any]:
    """``fn`` as the checks call it: refused if it names kin's own step, run with that step switched off.

    Raises ``AssertionError`` (the student's feedback) if ``fn`` is not a function, names one of ``forbidden``
    or kin's arm or robot, or reaches one of ``forbidden`` while it runs.
    """
    if not callable(fn):
        raise AssertionError(f"{name} is not a function yet: run the cell that defines it.")
    module = str(getattr(_target(fn), "__module__", "") or "")
    uses = [f"kin's {getattr(fn, '__qualname__', name)} itself"] if module.split(".")[0] == "kin" else []
    uses += borrowed(fn, forbidden)
    if uses:
        raise AssertionError(
            f"{name} uses {', '.join(uses)}: this question asks you to write that step yourself, so an answer "
            "that calls kin for it earns nothing. Use kin only to check your result, outside the function."
        )

    def call(*args, **kwargs):
        with switched_off(forbidden):
            try:
                return fn(*args, **kwargs)
            except WriteItYourself as exc:
                raise AssertionError(
                    f"{name} called kin's {exc.args[0]} while the check ran it: this question asks you to write "
                    "that step yourself, so an answer that calls kin for it earns nothing."
                ) from None

    return call


sys.modules.setdefault("exercise_checks", sys.modules[__name__])
