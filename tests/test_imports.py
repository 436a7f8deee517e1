"""The maths modules import without matplotlib, ipywidgets or a display."""

import subprocess
import sys


def imports_none_of(modules, forbidden):
    check = f"bad = [m for m in {forbidden!r} if m in sys.modules]; assert not bad, bad"
    code = f"import sys, {', '.join(modules)}; {check}"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_maths_modules_need_no_plotting():
    imports_none_of(
        ["kin", "kin.lynx", "kin.mdh", "kin.parallel", "kin.trajectory", "kin.minsnap"],
        ("matplotlib", "ipywidgets", "ipympl", "cvxpy"),
    )


def test_bridges_to_the_arm_need_no_serial_port_library_or_urdf_library():
    imports_none_of(["kin.urdf", "kin.ssc32"], ("matplotlib", "serial", "yourdfpy", "trimesh"))
