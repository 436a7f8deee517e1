"""The drawing of one 3-RRR leg with its angles (kin.plotting.leg_diagram, the report's Fig. 13)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure

from kin import plotting
from kin.parallel import Planar3RRR


@pytest.mark.parametrize("leg", [1, 2, 3])
def test_leg_diagram_draws_the_actual_numbers(leg):
    robot = Planar3RRR()
    pose = (50.0, 50.0, np.radians(30))
    theta = robot.ik(*pose, "+-+")
    ax = Figure().add_subplot()
    artists = plotting.leg_diagram(ax, robot, pose, theta, leg=leg)
    texts = [a.get_text() for a in artists if hasattr(a, "get_text")]
    psi = robot.passive_angles(*pose, theta)[leg - 1]
    assert f"$\\theta_{leg} = {np.degrees(theta[leg - 1]):.1f}°$" in texts
    assert f"$\\psi_{leg} = {np.degrees(psi):.1f}°$" in texts
    assert {f"$B_{leg}$", f"$E_{leg}$", f"$P_{leg}$", "$S_A$ = 170 mm", "$L$ = 130 mm"} <= set(texts)
    joints = next(a for a in artists if getattr(a, "get_marker", lambda: None)() == "o")
    B, E, P = robot.base_joints[leg - 1], robot.elbows(theta)[leg - 1], robot.platform_joints(*pose)[leg - 1]
    np.testing.assert_allclose(np.column_stack(joints.get_data()), [B, E, P])
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert x0 < min(B[0], E[0], P[0]) and max(B[0], E[0], P[0]) < x1 and y0 < min(B[1], E[1], P[1]) < y1
