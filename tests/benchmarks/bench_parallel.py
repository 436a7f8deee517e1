"""The 3-RRR robot: single calls (IK, DK), the vectorised workspace test and the exact area (issues 10, 15).

Every figure is beside a baseline run in the same process: a plain-Python ``math`` closed form of the same
IK (Appendix F's formula, one leg after the other), scipy's ``fsolve`` for one assembly mode, and a Python
loop port of the report's Appendix G grid test.
"""

import math

import numpy as np
from scipy.optimize import fsolve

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


def appendix_f_ik_math(x, y, alpha, SA=170.0, L=130.0, R=290.0, r=130.0):
    """Appendix F's IK for one pose in plain Python (math), no checks: the floor a single call can reach."""
    out = []
    for i in range(3):
        phi = math.radians(90 + 120 * i)
        dx = x + r * math.cos(alpha + phi) - R * math.cos(phi)
        dy = y + r * math.sin(alpha + phi) - R * math.sin(phi)
        e1, e2, e3 = -2 * SA * dy, -2 * SA * dx, dx * dx + dy * dy + SA * SA - L * L
        out.append(2 * math.atan2(-e1 + math.sqrt(e1 * e1 + e2 * e2 - e3 * e3), e3 - e2))
    return out


def single_calls(robot):
    pose = (50.0, 50.0, math.radians(30))
    t_ik, theta = best_time(robot.ik, *pose, "+++", repeats=3000)
    t_base, ref = best_time(appendix_f_ik_math, *pose, repeats=3000)
    assert np.allclose(np.angle(np.exp(1j * (np.array(ref) - theta))), 0, atol=1e-12)
    t_all, _ = best_time(robot.ik_all, *pose, repeats=2000)
    t_fk, sols = best_time(robot.fk, theta, repeats=500)

    def one_mode():
        E = robot.elbows(theta)
        P = lambda v: robot.platform_joints(v[0], v[1], v[2])  # noqa: E731
        return fsolve(lambda v: np.hypot(*(P(v) - E).T) - robot.L, np.array(pose) + [1.0, -1.0, 0.01], xtol=1e-13)

    t_fsolve, _ = best_time(one_mode, repeats=50)
    return [
        (
            "Planar3RRR.ik, one pose",
            f"{t_ik * 1e6:.1f} us",
            f"{t_ik / t_base:.1f}x plain math ({t_base * 1e6:.1f} us)",
            "<= 20 us",
        ),
        ("Planar3RRR.ik_all, one pose (8 modes)", f"{t_all * 1e6:.1f} us", f"{t_all / t_ik:.1f}x one mode", ""),
        (
            "Planar3RRR.fk, one set of angles",
            f"{t_fk * 1e6:.0f} us",
            f"{t_fk / t_base:.0f}x plain math ik; {len(sols)} modes; fsolve, 1 mode: {t_fsolve * 1e6:.0f} us",
            "<= 150 us",
        ),
    ]


def run():
    robot = Planar3RRR()
    rows = single_calls(robot)
    alpha = math.radians(15)
    g = np.linspace(-200, 200, 1000)
    X, Y = np.meshgrid(g, g, indexing="ij")
    t_vec, inside = best_time(robot.reachable, X, Y, alpha, repeats=3)
    sub = g[::10]  # 100 x 100 points for the loop: its cost per point is what the ratio compares
    t_loop, inside_loop = best_time(report_grid_loop, robot, sub, sub, alpha, repeats=1)
    assert np.array_equal(inside_loop, inside[::10, ::10])
    per_vec, per_loop = t_vec / X.size, t_loop / inside_loop.size
    rows += [
        (
            "reachable, 1000 x 1000 grid",
            f"{t_vec * 1e3:.0f} ms",
            f"{per_loop / per_vec:.0f}x the Appendix G loop",
            ">= 100x",
        ),
        ("  Appendix G loop (100 x 100 points)", f"{t_loop * 1e3:.0f} ms", f"{per_loop * 1e6:.2f} us/point", ""),
    ]
    t_area, _ = best_time(robot.workspace_area, alpha, repeats=20)
    rows.append(("workspace_area, one orientation", f"{t_area * 1e3:.2f} ms", "", "<= 5 ms"))
    alphas = np.radians(np.linspace(-60, 60, 1201))
    t_many, _ = best_time(robot.workspace_area, alphas, repeats=3)
    rows.append(
        (
            "workspace_area, 1201 orientations at once",
            f"{t_many * 1e3:.1f} ms",
            f"{t_many / len(alphas) * 1e6:.0f} us each",
            "",
        )
    )
    t_bound, _ = best_time(robot.workspace_boundary, alpha, repeats=20)
    rows.append(("workspace_boundary, one orientation (panel)", f"{t_bound * 1e3:.2f} ms", "", ""))
    return rows
