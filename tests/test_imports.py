"""The maths modules import without matplotlib, ipywidgets or a display."""

import subprocess
import sys


def test_maths_modules_need_no_plotting():
    code = (
        "import sys, kin, kin.lynx, kin.mdh, kin.parallel, kin.trajectory, kin.minsnap; "
        "bad = [m for m in ('matplotlib', 'ipywidgets', 'ipympl', 'cvxpy') if m in sys.modules]; "
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
