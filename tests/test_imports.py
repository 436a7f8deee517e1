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


def test_bridges_to_the_arm_need_no_serial_port_library_or_urdf_library():
    code = (
        "import sys, kin.urdf, kin.ssc32; "
        "bad = [m for m in ('matplotlib', 'serial', 'yourdfpy', 'trimesh') if m in sys.modules]; "
        "assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
