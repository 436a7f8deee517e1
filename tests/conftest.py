"""Shared fixtures and hypothesis settings for the unit tests."""

import json
import math
import os
from functools import cache

import numpy as np
import pytest
from hypothesis import settings

settings.register_profile("kin", max_examples=200, deadline=None)
# CI replays the same examples every run (a landing must not hinge on luck); locally each run explores new ones
settings.register_profile("ci", max_examples=200, deadline=None, derandomize=True, database=None)
settings.register_profile("explore", max_examples=2000, deadline=None)
# make mutants: thousands of runs of the same tests, so fewer examples, the same ones each run (no false kills)
settings.register_profile("mutants", max_examples=30, deadline=None, derandomize=True, database=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "kin"))


@cache
def _mutmut_durations() -> dict[str, float]:
    try:  # written by mutmut's first (stats) run, in the mutants/ directory the runs work in
        with open("mutmut-stats.json") as f:
            return json.load(f)["duration_by_test"]
    except (OSError, ValueError, KeyError):
        return {}


def pytest_collection_modifyitems(config, items):
    # make mutants collects the doctests of the mutated modules, where mutmut keeps a copy of each function (and
    # its docstring) per mutant: only the doctests of the real names run, once
    copies = [item for item in items if "__mutmut_" in item.nodeid]
    if copies:
        items[:] = [item for item in items if "__mutmut_" not in item.nodeid]
        config.hook.pytest_deselected(items=copies)
    # make mutants: mutmut passes a mutant's tests in arbitrary order and stops at the first failure (-x), so
    # the fastest first: a mutant the 5000-case bad-input table does not see is killed before that table runs
    if "__mutmut_" in os.environ.get("MUTANT_UNDER_TEST", ""):
        durations = _mutmut_durations()
        items.sort(key=lambda item: durations.get(item.nodeid, math.inf))


#: Arms of several shapes: the report's, its trajectory variant, unequal links, no base height.
ARMS = {
    "report": dict(),
    "L3=0": dict(L3=0.0),
    "L1!=L2": dict(L1=250.0, L2=400.0, L3=80.0),
    "d1=0": dict(d1=0.0, L1=320.0, L2=180.0, L3=200.0),
}


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
