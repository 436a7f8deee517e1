"""The Lynxmotion arm: batch FK/IK, transforms, single-call fast paths, ik_frame, ik_path (issues 10, 14, 15).

Single calls are compared with a plain-Python ``math`` closed form of the same computation, timed in the
same run; batches with a hand-written numpy closed form. Figures, not assertions: the machine is shared.
"""

import math
import time
import timeit

import numpy as np

from kin import wrap
from kin.lynx import BRANCHES, Lynxmotion
from kin.lynx.symbolic import _SINGLE

from . import best_time

N = 10**6
D1, L1, L2, L3 = 100.0, 300.0, 300.0, 150.0


def closed_form_fk(q, d1=D1, L1=L1, L2=L2, L3=L3):
    """Hand-written numpy closed form of the position (Eq. 6 in general dimensions)."""
    t1, t2, t3, t4 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    t23 = t2 + t3
    t234 = t23 + t4
    radial = L1 * np.cos(t2) + L2 * np.cos(t23) + L3 * np.sin(t234)
    return np.stack(
        [np.cos(t1) * radial, np.sin(t1) * radial, d1 + L1 * np.sin(t2) + L2 * np.sin(t23) - L3 * np.cos(t234)], axis=-1
    )


def closed_form_ik(P, d1=D1, L1=L1, L2=L2, L3=L3):
    """Hand-written numpy closed form of the front / elbow-up branch, no checks."""
    x, y, z, psi, mu = P.T
    u = np.hypot(x, y) - L3 * np.sin(psi)
    v = z - d1 + L3 * np.cos(psi)
    c3 = np.clip((u * u + v * v - L1 * L1 - L2 * L2) / (2 * L1 * L2), -1, 1)
    t3 = -np.arccos(c3)
    t2 = np.arctan2(v, u) - np.arctan2(L2 * np.sin(t3), L1 + L2 * np.cos(t3))
    return np.stack([np.arctan2(y, x), t2, t3, psi - t2 - t3, mu], axis=-1)


def closed_form_jacobian(q, L1=L1, L2=L2, L3=L3):
    """Hand-written numpy closed form of the analytic Jacobian d[x, y, z, psi, mu]/dq (Eq. 6 differentiated)."""
    t1, t2, t3, t4 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    c1, s1 = np.cos(t1), np.sin(t1)
    t23 = t2 + t3
    t234 = t23 + t4
    c2, s2, c23, s23, c234, s234 = np.cos(t2), np.sin(t2), np.cos(t23), np.sin(t23), np.cos(t234), np.sin(t234)
    r4, z4 = L3 * s234, L3 * c234  # d r / d theta4 = L3 c234 ...
    r3, z3 = L2 * c23 + r4, L2 * s23 - z4  # z here is the height minus d1
    r2, z2 = L1 * c2 + r3, L1 * s2 + z3
    J = np.zeros((len(q), 5, 5))
    J[:, 0, 0], J[:, 1, 0] = -s1 * r2, c1 * r2
    for k, dr in ((1, -z2), (2, -z3), (3, z4)):
        J[:, 0, k], J[:, 1, k] = c1 * dr, s1 * dr
    J[:, 2, 1], J[:, 2, 2], J[:, 2, 3] = r2, r3, r4
    J[:, 3, 1:4] = 1.0
    J[:, 4, 4] = 1.0
    return J


def closed_form_tool_frame(q, d1=D1, L1=L1, L2=L2, L3=L3):
    """Hand-written numpy closed form of T05 (the product of Table 1, simplified by hand)."""
    t1, t2, t3, t4, t5 = q.T
    t23 = t2 + t3
    t234 = t23 + t4
    c1, s1, c5, s5, c234, s234 = np.cos(t1), np.sin(t1), np.cos(t5), np.sin(t5), np.cos(t234), np.sin(t234)
    r = L1 * np.cos(t2) + L2 * np.cos(t23) + L3 * s234
    T = np.zeros((len(q), 4, 4))
    T[:, 0, 0] = s1 * s5 + c1 * c5 * c234
    T[:, 0, 1] = s1 * c5 - s5 * c1 * c234
    T[:, 0, 2] = s234 * c1
    T[:, 0, 3] = r * c1
    T[:, 1, 0] = s1 * c5 * c234 - s5 * c1
    T[:, 1, 1] = -s1 * s5 * c234 - c1 * c5
    T[:, 1, 2] = s1 * s234
    T[:, 1, 3] = r * s1
    T[:, 2, 0] = s234 * c5
    T[:, 2, 1] = -s5 * s234
    T[:, 2, 2] = -c234
    T[:, 2, 3] = d1 + L1 * np.sin(t2) + L2 * np.sin(t23) - L3 * c234
    T[:, 3, 3] = 1.0
    return T


def math_fk(q):
    """Plain-Python closed form of one pose (the baseline of fk's single call)."""
    t1, t2, t3, t4, t5 = q
    t23 = t2 + t3
    t234 = t23 + t4
    r = L1 * math.cos(t2) + L2 * math.cos(t23) + L3 * math.sin(t234)
    return [
        math.cos(t1) * r,
        math.sin(t1) * r,
        D1 + L1 * math.sin(t2) + L2 * math.sin(t23) - L3 * math.cos(t234),
        t234,
        t5,
    ]


def math_ik(p, sigma=1.0, up=True):
    """Plain-Python closed form of one branch of one pose (the same half-angle elbow), no checks."""
    x, y, z, psi, mu = p
    u = sigma * math.hypot(x, y) - L3 * math.sin(psi)
    v = z - D1 + L3 * math.cos(psi)
    D = math.hypot(u, v)
    if D > L1 + L2 or D < abs(L1 - L2):
        return None
    num, den = (L1 + L2 - D) * (L1 + L2 + D), (D - abs(L1 - L2)) * (D + abs(L1 - L2))
    c3 = (den - num) / (num + den)
    s3 = (-sigma if up else sigma) * 2 * math.sqrt(num * den) / (num + den)
    t3 = math.atan2(s3, c3)
    k1, k2 = L1 + L2 * c3, L2 * s3
    t2 = math.atan2(k1 * v - k2 * u, k1 * u + k2 * v)
    return [math.atan2(y, x) + (0.0 if sigma > 0 else math.pi), t2, t3, psi - t2 - t3, mu]


def math_ik_all(p):
    return [math_ik(p, s, u) for s in (1.0, -1.0) for u in (True, False)]


def per_call(fn, *args, number=2000, repeat=7):
    """Best CPU time of one call (s): the time this process ran, so waiting for a core on a shared machine does not count."""
    return min(timeit.repeat(lambda: fn(*args), number=number, repeat=repeat, timer=time.process_time)) / number


def paired(fn, ref, arg, number=2000, repeat=15):
    """Best CPU time of one call of ``fn`` and of ``ref`` (s), timed in alternation so that load hits both alike."""
    best_fn = best_ref = math.inf
    for _ in range(repeat):
        best_fn = min(best_fn, timeit.timeit(lambda: fn(arg), number=number, timer=time.process_time) / number)
        best_ref = min(best_ref, timeit.timeit(lambda: ref(arg), number=number, timer=time.process_time) / number)
    return best_fn, best_ref


def run():
    arm = Lynxmotion()
    rng = np.random.default_rng(0)
    rows = []

    # ---------------------------------------------------------------- single calls (issue 15)
    q1 = [0.3, 0.8, -0.7, 0.2, 0.1]
    pose1 = arm.fk(q1).tolist()
    frame1 = arm.transforms(q1)[-1]
    for label, fn, ref, arg, target in [
        ("fk(q), one configuration", arm.fk, math_fk, q1, "<= 2.5x"),
        ("jacobian(q), one configuration (5, 5)", arm.jacobian, math_fk, q1, "<= 1.25x plain fk"),
        ("geometric_jacobian(q), one configuration (6, 5)", arm.geometric_jacobian, math_fk, q1, "<= 1.25x plain fk"),
        ("ik(pose), one pose", arm.ik, math_ik, pose1, "<= 20x"),
        ("ik_all(pose), one pose", arm.ik_all, math_ik_all, pose1, "<= 25x"),
    ]:
        t_kin, t_ref = paired(fn, ref, arg)
        rows.append((label, f"{t_kin * 1e6:.2f} us", f"{t_kin / t_ref:.1f}x plain math ({t_ref * 1e6:.2f} us)", target))
    # what holds the single Jacobian back: its printed kernel and the (5, 5) array from its 25 floats, no checks
    dims, jac = arm._dims, _SINGLE.jacobian
    t_floor, t_ref = paired(lambda q: np.fromiter(jac(q, dims), float, 25).reshape(5, 5), math_fk, q1)
    t_array, _ = paired(lambda J: np.fromiter(J, float, 25).reshape(5, 5), lambda _: math_fk(q1), jac(q1, dims))
    rows.append(
        (
            "  jacobian floor: kernel + (5, 5) array, unchecked",
            f"{t_floor * 1e6:.2f} us",
            f"{t_floor / t_ref:.1f}x plain math; the array alone {t_array / t_ref:.1f}x",
            "",
        )
    )
    t_tf1 = per_call(arm.transforms, q1)
    rows.append(("transforms(q), one configuration", f"{t_tf1 * 1e6:.2f} us", "", ""))
    t_frame, t_ref = paired(arm.ik_frame, lambda _: math_fk(q1), frame1, number=500)
    rows.append(
        (
            "ik_frame(T), one frame (4 solutions, checked)",
            f"{t_frame * 1e6:.1f} us",
            f"{t_frame / t_ref:.0f}x plain math fk ({t_ref * 1e6:.2f} us)",
            "<= 30 us, <= 20x",
        )
    )
    t_pof = per_call(arm.pose_of_frame, frame1, number=500)
    rows.append(("pose_of_frame(T), one frame", f"{t_pof * 1e6:.0f} us", "", ""))

    # ---------------------------------------------------------------- batches
    q = rng.uniform(-np.pi, np.pi, (N, 5))
    t_kin, pose = best_time(arm.fk, q)
    t_ref, ref = best_time(closed_form_fk, q)
    assert np.abs(pose[:, :3] - ref).max() < 1e-9
    rows.append(("fk, 1e6 configurations", f"{t_kin * 1e3:.0f} ms", f"{t_kin / t_ref:.2f}x numpy closed form", "<= 3x"))
    t_tf, T = best_time(arm.transforms, q, repeats=3)
    assert np.abs(T[:, -1, :3, 3] - pose[:, :3]).max() < 1e-9
    rows.append(
        (
            "transforms, 1e6 configurations (N, 5, 4, 4)",
            f"{t_tf / N * 1e6:.2f} us/config",
            f"{t_tf / t_kin:.1f}x fk in this run",
            "<= 1.0 us, <= 4x",
        )
    )
    del T
    t_end, T = best_time(arm.tool_frame, q, repeats=3)
    t_end_ref, T_ref = best_time(closed_form_tool_frame, q, repeats=3)
    assert np.abs(T - T_ref).max() < 1e-9
    rows.append(
        (
            "tool_frame, 1e6 configurations (N, 4, 4)",
            f"{t_end / N * 1e6:.2f} us/config",
            f"{t_end / t_end_ref:.2f}x numpy closed form",
            "<= 1.2x",
        )
    )
    del T, T_ref

    t_jac, J = best_time(arm.jacobian, q, repeats=3)
    t_jac_ref, J_ref = best_time(closed_form_jacobian, q, repeats=3)
    assert np.abs(J - J_ref).max() < 1e-9
    rows.append(
        (
            "jacobian, 1e6 configurations (N, 5, 5)",
            f"{t_jac * 1e3:.0f} ms",
            f"{t_jac / t_jac_ref:.2f}x numpy closed form",
            "<= 3x",
        )
    )
    del J, J_ref

    t_ws, _ = best_time(arm.sample_workspace, N, rng=1)
    rows.append(("sample_workspace, 1e6 samples", f"{t_ws * 1e3:.0f} ms", "", "< 1 s"))

    q_in = wrap(rng.uniform(-np.pi, np.pi, (N, 5)))
    q_in[:, 1] = rng.uniform(0.05, np.pi - 0.05, N)
    poses = arm.fk(q_in)
    t_ik, _ = best_time(arm.ik, poses)
    t_ik_ref, _ = best_time(closed_form_ik, poses)
    rows.append(
        ("ik (one branch), 1e6 poses", f"{t_ik * 1e3:.0f} ms", f"{t_ik / t_ik_ref:.2f}x numpy closed form", "<= 3x")
    )
    rows.append(("  ik throughput", f"{N / t_ik / 1e6:.1f} M poses/s", "", ""))

    sols = np.stack([arm.ik(poses, elbow=e, shoulder=s) for s, e in BRANCHES], axis=1)
    match = np.nanmin(np.abs(wrap(sols - q_in[:, None])).max(axis=2), axis=1)
    ok = ~np.isnan(sols[..., 0])
    back = arm.fk(sols[ok])
    target = np.repeat(poses[:, None], 4, axis=1)[ok]
    pos_err = np.abs(back[:, :3] - target[:, :3]).max()
    ang_err = np.abs(wrap(back[:, 3:] - target[:, 3:])).max()
    rows.append(
        ("round trip fk(ik(fk(q))), 1e6 q x 4 branches", f"{pos_err:.1e} mm", f"{ang_err:.1e} rad", "<= 1e-9 mm")
    )
    rows.append(("  q recovered among the branches", f"{match.max():.1e} rad worst", "", ""))

    frames = arm.transforms(q_in[: 10**5])[:, -1]
    t_fb, S = best_time(arm.ik_frame, frames, repeats=3)
    rows.append(
        (
            "ik_frame, 1e5 frames (N, 4, 5)",
            f"{t_fb * 1e3:.0f} ms",
            f"{t_fb / 1e5 * 1e6:.2f} us/frame, {np.mean(~np.isnan(S[..., 0])) * 4:.2f} solutions each",
            "",
        )
    )
    s = np.linspace(0, 1, 10**5)[:, None]
    path = (1 - s) * [450, -200, 150, -0.3, -3.0] + s * [300, 350, 350, 0.4, 3.0]
    t_path, _ = best_time(arm.ik_path, path, repeats=3)
    rows.append(("ik_path, 1e5 samples (prefix scan)", f"{t_path * 1e3:.0f} ms", "", ""))
    t_vol = per_call(Lynxmotion(L2=301.0).workspace_section, number=5, repeat=3)
    rows.append(
        (
            "workspace_section (exact arcs, volume)",
            f"{t_vol * 1e3:.1f} ms",
            f"volume {arm.workspace_volume():.6e} mm^3",
            "",
        )
    )
    return rows
