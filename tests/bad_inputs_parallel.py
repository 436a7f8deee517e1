"""Bad-input entries for the planar 3-RRR robot (kin.parallel): every public method and the constructor."""

import numpy as np

from kin.parallel import Planar3RRR

from .badinput import Entry, finite_everywhere

ROBOT = Planar3RRR()
POSE = {"x": 50.0, "y": 50.0, "alpha": float(np.radians(30))}
THETA = ROBOT.ik(50.0, 50.0, np.radians(30), "+++")
#: Pose arguments broadcast: any shape is valid (a grid of poses), so these shapes must give a correct result.
SHAPES = {"wrong shape", "3-D"}


def _nan_where_unreachable(result):
    """A batch IK result: every row finite or all NaN (an unreachable pose), angles in (-pi, pi]."""
    rows = np.asarray(result).reshape(-1, 3)
    finite = np.isfinite(rows).all(axis=1)
    return bool(
        np.all(finite | np.isnan(rows).all(axis=1)) and np.all((rows[finite] > -np.pi) & (rows[finite] <= np.pi))
    )


def _singularity_measures(result):
    type1, type2 = result
    return bool(np.all(np.isnan(type1) == np.isnan(type2)) and np.all(np.asarray(type1)[~np.isnan(type1)] >= 0))


def _closed_loops(result):
    return all(
        loop.ndim == 2 and loop.shape[1] == 2 and np.array_equal(loop[0], loop[-1]) for loop in result
    ) and finite_everywhere(result)


ENTRIES = [
    Entry("Planar3RRR", lambda SA, L, R, r: Planar3RRR(SA, L, R, r), {"SA": 170.0, "L": 130.0, "R": 290.0, "r": 130.0}),
    Entry(
        "Planar3RRR.platform_joints",
        lambda x, y, alpha: ROBOT.platform_joints(x, y, alpha),
        dict(POSE),
        allowed={k: SHAPES for k in POSE},
    ),
    Entry("Planar3RRR.elbows", lambda theta: ROBOT.elbows(theta), {"theta": THETA}),
    Entry(
        "Planar3RRR.leg_lengths",
        lambda x, y, alpha, theta: ROBOT.leg_lengths(x, y, alpha, theta),
        dict(POSE, theta=THETA),
        allowed={k: SHAPES for k in POSE},
        names={k: ("theta",) for k in POSE},
    ),
    Entry(
        "Planar3RRR.passive_angles",
        lambda x, y, alpha, theta: ROBOT.passive_angles(x, y, alpha, theta),
        dict(POSE, theta=THETA),
        allowed={k: SHAPES for k in POSE},
        names={k: ("theta",) for k in POSE},
    ),
    Entry(
        "Planar3RRR.reachable",
        lambda x, y, alpha: ROBOT.reachable(x, y, alpha),
        dict(POSE),
        allowed={k: SHAPES for k in POSE},
    ),
    Entry(
        "Planar3RRR.ik",
        lambda x, y, alpha, mode: ROBOT.ik(x, y, alpha, mode),
        dict(POSE, mode="+-+"),
        allowed={k: SHAPES for k in POSE},
        check=_nan_where_unreachable,
    ),
    Entry("Planar3RRR.ik_all", lambda x, y, alpha: ROBOT.ik_all(x, y, alpha), dict(POSE)),
    Entry("Planar3RRR.fk", lambda theta: ROBOT.fk(theta), {"theta": THETA}),
    Entry(
        "Planar3RRR.workspace_area",
        lambda alpha: ROBOT.workspace_area(alpha),
        {"alpha": 0.3},
        allowed={"alpha": SHAPES},
    ),
    Entry(
        "Planar3RRR.workspace_boundary",
        lambda alpha, points_per_radian: ROBOT.workspace_boundary(alpha, points_per_radian),
        {"alpha": 0.3, "points_per_radian": 40.0},
        check=_closed_loops,
    ),
    Entry(
        "Planar3RRR.jacobians",
        lambda x, y, alpha, theta: ROBOT.jacobians(x, y, alpha, theta),
        dict(POSE, theta=THETA),
        names={k: ("theta",) for k in POSE},
    ),
    Entry(
        "Planar3RRR.singularity",
        lambda x, y, alpha, mode: ROBOT.singularity(x, y, alpha, mode),
        dict(POSE, mode="+++"),
        allowed={k: SHAPES for k in POSE},
        check=_singularity_measures,
    ),
]
