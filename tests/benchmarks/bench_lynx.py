"""Batch FK, workspace sampling and batch IK of the Lynxmotion arm (issues: foundation, IK)."""

import numpy as np

from kin import wrap
from kin.lynx import Lynxmotion

from . import best_time

N = 10**6


def closed_form_fk(q, d1=100.0, L1=300.0, L2=300.0, L3=150.0):
    """Hand-written numpy closed form of the position (Eq. 6 in general dimensions)."""
    t1, t2, t3, t4 = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    t23 = t2 + t3
    t234 = t23 + t4
    radial = L1 * np.cos(t2) + L2 * np.cos(t23) + L3 * np.sin(t234)
    return np.stack([np.cos(t1) * radial, np.sin(t1) * radial,
                     d1 + L1 * np.sin(t2) + L2 * np.sin(t23) - L3 * np.cos(t234)], axis=-1)


def naive_matrix_fk(arm, q):
    """Five stacked (N, 4, 4) matrix products: what a straightforward port of the report does."""
    T = arm.transforms(q)
    return T[:, -1, :3, 3]


def closed_form_ik(P, d1=100.0, L1=300.0, L2=300.0, L3=150.0):
    """Hand-written numpy closed form of the front / elbow-up branch, no checks."""
    x, y, z, psi, mu = P.T
    u = np.hypot(x, y) - L3 * np.sin(psi)
    v = z - d1 + L3 * np.cos(psi)
    c3 = np.clip((u * u + v * v - L1 * L1 - L2 * L2) / (2 * L1 * L2), -1, 1)
    t3 = -np.arccos(c3)
    t2 = np.arctan2(v, u) - np.arctan2(L2 * np.sin(t3), L1 + L2 * np.cos(t3))
    return np.stack([np.arctan2(y, x), t2, t3, psi - t2 - t3, mu], axis=-1)


def run():
    arm = Lynxmotion()
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, (N, 5))
    rows = []

    t_kin, pose = best_time(arm.fk, q)
    t_ref, ref = best_time(closed_form_fk, q)
    assert np.abs(pose[:, :3] - ref).max() < 1e-9
    rows.append(("fk, 1e6 configurations", f"{t_kin * 1e3:.0f} ms", f"{t_kin / t_ref:.2f}x numpy closed form",
                 "<= 3x"))
    t_naive, _ = best_time(naive_matrix_fk, arm, q, repeats=2)
    rows.append(("  naive (N,4,4) products (context)", f"{t_naive * 1e3:.0f} ms", f"{t_naive / t_ref:.1f}x", ""))

    t_ws, _ = best_time(arm.sample_workspace, N, rng=1)
    rows.append(("sample_workspace, 1e6 samples", f"{t_ws * 1e3:.0f} ms", "", "< 1 s"))

    q_in = wrap(rng.uniform(-np.pi, np.pi, (N, 5)))
    q_in[:, 1] = rng.uniform(0.05, np.pi - 0.05, N)
    poses = arm.fk(q_in)
    t_ik, q_ik = best_time(arm.ik, poses)
    t_ik_ref, _ = best_time(closed_form_ik, poses)
    rows.append(("ik (one branch), 1e6 poses", f"{t_ik * 1e3:.0f} ms", f"{t_ik / t_ik_ref:.2f}x numpy closed form",
                 "<= 3x"))
    rows.append(("  ik throughput", f"{N / t_ik / 1e6:.1f} M poses/s", "", ""))

    sols = np.stack([arm.ik(poses, elbow=e, shoulder=s) for s, e in
                     (("front", "up"), ("front", "down"), ("back", "up"), ("back", "down"))], axis=1)
    match = np.nanmin(np.abs(wrap(sols - q_in[:, None])).max(axis=2), axis=1)
    ok = ~np.isnan(sols[..., 0])
    back = arm.fk(sols[ok])
    target = np.repeat(poses[:, None], 4, axis=1)[ok]
    pos_err = np.abs(back[:, :3] - target[:, :3]).max()
    ang_err = np.abs(wrap(back[:, 3:] - target[:, 3:])).max()
    rows.append(("round trip fk(ik(fk(q))), 1e6 q x 4 branches", f"{pos_err:.1e} mm", f"{ang_err:.1e} rad",
                 "<= 1e-9 mm"))
    rows.append(("  q recovered among the branches", f"{match.max():.1e} rad worst", "", ""))
    return rows
