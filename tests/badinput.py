"""The bad-input table: every public entry point of kin, called with every kind of hostile value.

Each topic lists its entry points in ``tests/bad_inputs_<topic>.py`` as :class:`Entry` objects
(``ENTRIES = [...]``); ``tests/test_bad_inputs.py`` crosses them with :data:`BAD_VALUES` into one
parametrised table. A call with a bad value must either

* raise a ``ValueError`` (or subclass, e.g. ``kin.Unreachable``) whose message is at least a sentence
  and names the argument (or one of the names in ``Entry.names``), or
* return a correct result: ``Entry.check(result)`` is true (default: every float in it is finite);
  values in :data:`MUST_REFUSE` may not be accepted at all, unless ``Entry.allowed`` lists them.

Nothing else passes: no TypeError, IndexError, ZeroDivisionError, numpy warning, hang or silent NaN.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: The hostile values, by name. ``"wrong shape"`` and ``"empty"`` are shapes no argument accepts.
BAD_VALUES: dict[str, Any] = {
    "nan": float("nan"),
    "inf": float("inf"),
    "-inf": float("-inf"),
    "None": None,
    "True": True,
    "string": "abc",
    "empty": [],
    "wrong shape": np.zeros((2, 7)),
    "3-D": np.zeros((2, 2, 2)),
    "huge": 1e300,
    "tiny": 1e-300,
    "negative": -1.0,
    "zero": 0.0,
    "object": object(),
    "nan array": np.array([np.nan, 1.0, 2.0]),
    "complex": 1 + 2j,
    "ragged": [[0.0, 1.0], [2.0]],
    "bool inside": [[0.0, True], [2.0, 3.0]],
}

#: Values that no numeric argument may take: a call given one must refuse it (unless ``Entry.allowed``
#: says that argument takes it, e.g. ``None`` for an optional one, ``True`` for a flag).
MUST_REFUSE = {
    "nan",
    "inf",
    "-inf",
    "None",
    "True",
    "string",
    "wrong shape",
    "3-D",
    "object",
    "nan array",
    "complex",
    "ragged",
}


def finite_everywhere(result: Any) -> bool:
    """True if every float in ``result`` (arrays, tuples, dataclass fields, attributes) is finite."""
    seen: set[int] = set()

    def walk(x: Any, depth: int = 0) -> bool:
        if depth > 4 or id(x) in seen:
            return True
        seen.add(id(x))
        if isinstance(x, np.ndarray):
            return x.dtype.kind not in "fc" or bool(np.all(np.isfinite(x)))
        if isinstance(x, (float, np.floating, complex)):
            return bool(np.isfinite(x))
        if isinstance(x, (list, tuple)):
            return all(walk(v, depth + 1) for v in x)
        if isinstance(x, Mapping):
            return all(walk(v, depth + 1) for v in x.values())
        if hasattr(x, "__dict__") and not isinstance(x, type):
            return all(walk(v, depth + 1) for k, v in vars(x).items() if not k.startswith("_"))
        return True

    return walk(result)


@dataclass
class Entry:
    """One public entry point and the arguments to fuzz.

    Attributes
    ----------
    name : str
        How the table names it, e.g. ``"Lynxmotion.ik"``.
    call : callable
        ``call(**kwargs)`` runs the entry point.
    kwargs : dict
        Valid arguments; each fuzzed argument is replaced in turn by every bad value.
    fuzz : tuple of str
        The arguments to replace (default: all of ``kwargs``).
    check : callable
        ``check(result) -> bool`` for a call that returns: is the result correct? Default
        :func:`finite_everywhere`.
    allowed : dict of str -> set of str
        Per argument, the names of bad values that are legitimately fine for it (the call must then
        return and pass ``check``); e.g. ``{"t0": {"negative", "zero"}}``.
    names : tuple of str
        Other words the error message may use for the argument (e.g. ``("speed", "mm/s")``).
    """

    name: str
    call: Callable[..., Any]
    kwargs: dict[str, Any]
    fuzz: tuple[str, ...] = ()
    check: Callable[[Any], bool] = finite_everywhere
    allowed: dict[str, set[str]] = field(default_factory=dict)
    names: dict[str, tuple[str, ...]] = field(default_factory=dict)

    def arguments(self) -> tuple[str, ...]:
        return self.fuzz or tuple(self.kwargs)
