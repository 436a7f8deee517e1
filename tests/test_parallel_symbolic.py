"""The 3-RRR legs in sympy (kin.parallel.symbolic) are the numeric IK's own formulas: evaluated, they give its angles."""

import math

import numpy as np
import pytest
import sympy as sp

from kin.parallel import MODES, Planar3RRR
from kin.parallel.symbolic import GEOMETRY, POSE, SIGNS, geometry_values, legs_expressions


@pytest.fixture(scope="module")
def legs():
    helpers = {"hypot": math.hypot, "select": lambda c, a, b: a if c else b}
    return sp.lambdify((*POSE, *SIGNS, *GEOMETRY), legs_expressions().flat(), modules=[helpers, "math"], cse=True)


@pytest.mark.parametrize("dims", [(170.0, 130.0, 290.0, 130.0), (100.0, 250.0, 300.0, 60.0)])
def test_the_symbolic_legs_evaluate_to_the_numeric_ik_and_points(legs, dims):
    robot = Planar3RRR(*dims)
    rng = np.random.default_rng(5)
    poses = np.column_stack([rng.uniform(-150, 150, (200, 2)), rng.uniform(-np.pi, np.pi, 200)])
    reach = robot.reachable(poses[:, 0], poses[:, 1], poses[:, 2])
    assert 20 < reach.sum() < 190
    for (x, y, alpha), ok in zip(poses, reach):
        mode = MODES[rng.integers(8)]
        signs = [1.0 if c == "+" else -1.0 for c in mode]
        out = np.array(legs(x, y, alpha, *signs, *geometry_values(robot)), float)
        assert out[3:6].tolist() == [1.0] * 3 if ok else out[3:6].min() == 0.0
        if not ok:
            continue
        theta = robot.ik(x, y, alpha, mode)
        np.testing.assert_allclose(out[:3], theta, rtol=0, atol=1e-12)
        np.testing.assert_allclose(out[6:12].reshape(3, 2), robot.platform_joints(x, y, alpha), rtol=0, atol=1e-10)
        np.testing.assert_allclose(out[12:].reshape(3, 2), robot.elbows(theta), rtol=0, atol=1e-10)


def test_the_symbolic_wrap_at_minus_pi_is_exact():
    # the numeric IK wraps theta <= -math.pi to theta + 2 math.pi: in sympy (and so in the page) that is pi
    # itself, not a 15-digit float
    for theta in legs_expressions().theta:
        floats = {float(f) for f in theta.atoms(sp.Float)}
        assert floats <= {0.0, 1.0} and theta.has(sp.pi), floats
