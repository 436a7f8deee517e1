"""The names the docstring examples of kin use (``make doctest``).

A package's topic modules take the robot as an argument (``kin.lynx.ik.ik(arm, pose)``) and do not import the
facade class at run time; their examples use it as a student does (``Lynxmotion().ik(pose)``). Each example
therefore sees, besides its own module's names, the public names of its package and of :mod:`kin`, as if it
were written at the top of the package; a name its module defines itself is never replaced.
"""

import importlib

import numpy as np
import pytest
import sympy as sp


@pytest.fixture(autouse=True)
def _doctest_names(request):
    dtest = getattr(request.node, "dtest", None)
    if dtest is None:  # not a docstring example
        return
    import kin

    module = dtest.globs.get("__name__", "")
    names = {"np": np, "sp": sp, "kin": kin} | {name: getattr(kin, name) for name in kin.__all__}
    if module.count(".") >= 2:  # kin.<package>.<module>: the package's public names too
        package = importlib.import_module(module.rsplit(".", 1)[0])
        names |= {name: value for name, value in vars(package).items() if not name.startswith("_")}
    for name, value in names.items():  # into this example's own copy of its module's globals
        dtest.globs.setdefault(name, value)
