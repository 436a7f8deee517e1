"""Workspace test and exact area of the 3-RRR robot (issue: parallel robot)."""

import math

import numpy as np

from kin.parallel import Planar3RRR

from . import best_time


def report_grid_loop(robot, xs, ys, alpha):
    """Python-loop port of the report's Appendix G per-point test (real roots of Eq. 47 for all legs)."""
    SA, L, r = robot.SA, robot.L, robot.r
    base = robot.base_joints
    inside = []
    for x in xs:
        for y in ys:
            ok = True
            for i in range(3):
                a = alpha + math.radians(90 + 120 * i)
                dx, dy = x + r * math.cos(a) - base[i, 0], y + r * math.sin(a) - base[i, 1]
                e1, e2, e3 = -2 * dy * SA, -2 * dx * SA, dx * dx + dy * dy + SA * SA - L * L
                if e1 * e1 + e2 * e2 - e3 * e3 < 0:
                    ok = False
                    break
            inside.append(ok)
    return np.array(inside).reshape(len(xs), len(ys))


def run():
    robot = Planar3RRR()
    alpha = math.radians(15)
    g = np.linspace(-200, 200, 1000)
    X, Y = np.meshgrid(g, g, indexing="ij")
    t_vec, inside = best_time(robot.reachable, X, Y, alpha, repeats=3)
    sub = g[::10]  # 100 x 100 points for the loop: its cost per point is what the ratio compares
    t_loop, inside_loop = best_time(report_grid_loop, robot, sub, sub, alpha, repeats=1)
    assert np.array_equal(inside_loop, inside[::10, ::10])
    per_vec, per_loop = t_vec / X.size, t_loop / inside_loop.size
    rows = [("reachable, 1000 x 1000 grid", f"{t_vec * 1e3:.0f} ms", f"{per_loop / per_vec:.0f}x the Appendix G loop",
             ">= 100x"),
            ("  Appendix G loop (100 x 100 points)", f"{t_loop * 1e3:.0f} ms", f"{per_loop * 1e6:.2f} us/point", "")]
    t_area, _ = best_time(robot.workspace_area, alpha, repeats=20)
    rows.append(("workspace_area, one orientation", f"{t_area * 1e3:.2f} ms", "", "<= 5 ms"))
    alphas = np.radians(np.linspace(-60, 60, 1201))
    t_many, _ = best_time(robot.workspace_area, alphas, repeats=3)
    rows.append(("workspace_area, 1201 orientations at once", f"{t_many * 1e3:.1f} ms",
                 f"{t_many / len(alphas) * 1e6:.0f} us each", ""))
    theta = robot.ik(50.0, 50.0, math.radians(30), "+++")
    t_fk, sols = best_time(robot.fk, theta, repeats=20)
    rows.append(("fk (direct kinematics), one set of angles", f"{t_fk * 1e3:.2f} ms", f"{len(sols)} assembly modes", ""))
    return rows
