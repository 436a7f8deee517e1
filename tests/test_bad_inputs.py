"""One table: every public entry point x every argument x every hostile value (see tests/badinput.py).

The entry points are listed per topic in ``tests/bad_inputs_*.py``. Each case must raise a
``ValueError`` whose message is a sentence naming the argument, or return a correct result.
"""

import importlib
import pkgutil
import re
import signal
import warnings
from pathlib import Path

import pytest

from .badinput import BAD_VALUES, MUST_REFUSE

HERE = Path(__file__).parent
TOPICS = sorted(m.name for m in pkgutil.iter_modules([str(HERE)]) if m.name.startswith("bad_inputs_"))
ENTRIES = [e for t in TOPICS for e in importlib.import_module(f"tests.{t}").ENTRIES]
CASES = [(e, arg, bad) for e in ENTRIES for arg in e.arguments() for bad in BAD_VALUES]
#: A bad value must be dealt with quickly: refused at the door, not after a long computation.
SECONDS = 20


def _alarm(signum, frame):
    raise TimeoutError(f"the call did not return within {SECONDS} s")


def test_every_topic_lists_entries():
    # the topics: shared, lynx, parallel, trajectory (with obstacles), minsnap
    assert "bad_inputs_shared" in TOPICS
    assert all(e.kwargs for e in ENTRIES)


@pytest.mark.slow
@pytest.mark.parametrize("entry, arg, bad", CASES, ids=[f"{e.name}-{a}-{b}" for e, a, b in CASES])
def test_bad_value(entry, arg, bad):
    kwargs = dict(entry.kwargs, **{arg: BAD_VALUES[bad]})
    previous = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(SECONDS)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", RuntimeWarning)  # overflow, invalid value, divide by zero
            warnings.filterwarnings("ignore", category=UserWarning)
            result = entry.call(**kwargs)
    except ValueError as exc:
        message = str(exc)
        words = (arg, *entry.names.get(arg, ()))
        assert len(message) >= 20 and " " in message, f"{entry.name}({arg}={bad}): message too short: {message!r}"
        assert any(re.search(rf"\b{re.escape(w)}\b", message) for w in words), (
            f"{entry.name}({arg}={bad}): the message does not name {words}: {message!r}"
        )
        return
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    allowed = entry.allowed.get(arg, set())
    assert bad not in MUST_REFUSE or bad in allowed, f"{entry.name}({arg}={bad}) was accepted: {result!r}"
    assert entry.check(result), f"{entry.name}({arg}={bad}) returned a wrong or non-finite result: {result!r}"
