"""The test order under ``make mutants`` (tests/conftest.py): fastest first, so a mutant dies early."""

import json
from types import SimpleNamespace

from . import conftest


def _items(*names):
    return [SimpleNamespace(nodeid=n) for n in names]


def test_under_mutmut_the_fastest_tests_run_first(tmp_path, monkeypatch):
    (tmp_path / "mutmut-stats.json").write_text(json.dumps({"duration_by_test": {"a": 3.0, "b": 0.5, "c": 1.0}}))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MUTANT_UNDER_TEST", "kin.lynx.x_f__mutmut_1")
    conftest._mutmut_durations.cache_clear()
    try:
        items = _items("a", "unknown", "b", "c")
        conftest.pytest_collection_modifyitems(None, items)
        assert [i.nodeid for i in items] == ["b", "c", "a", "unknown"]  # a test without a duration goes last
    finally:
        conftest._mutmut_durations.cache_clear()


def test_outside_mutmut_the_order_is_kept(monkeypatch):
    monkeypatch.setenv("MUTANT_UNDER_TEST", "")
    items = _items("a", "b")
    conftest.pytest_collection_modifyitems(None, items)
    assert [i.nodeid for i in items] == ["a", "b"]


def test_the_copies_of_a_docstring_mutmut_makes_are_dropped():
    deselected = []
    config = SimpleNamespace(hook=SimpleNamespace(pytest_deselected=lambda items: deselected.extend(items)))
    items = _items(
        "kin/sphere.py::kin.sphere.Sphere",
        "kin/sphere.py::kin.sphere.x_sphere_clearance__mutmut_3",
        "kin/sphere.py::kin.sphere.x_sphere_clearance__mutmut_orig",
        "tests/test_a.py::test_b",
    )
    conftest.pytest_collection_modifyitems(config, items)
    assert [i.nodeid for i in items] == ["kin/sphere.py::kin.sphere.Sphere", "tests/test_a.py::test_b"]
    assert [i.nodeid.rsplit("__", 1)[1] for i in deselected] == ["mutmut_3", "mutmut_orig"]
