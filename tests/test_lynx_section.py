"""The exact workspace section for any shoulder range and any dimensions (issue 23), against Monte Carlo.

The oracle is independent of :mod:`kin._section`: it solves the law of cosines for the shoulder angles that put
the elbow at a distance in ``[|L2 - L3|, L2 + L3]`` from the point and asks whether they meet the theta2 range
(the library instead bounds the distance to the elbow's arc and integrates along boundary arcs).
"""

import math

import numpy as np
import pytest
from matplotlib.path import Path

from kin import _section
from kin.lynx import Lynxmotion

FREE = (0.0, 7.0)  # theta1, theta3, theta4: full turns
#: Standard errors a Monte Carlo estimate may stray: P(|Z| > 5) = 5.7e-7, so 2 x 120 seeded checks pass by luck
#: with probability 1 - 1.4e-4 if the exact values are right, while a wrong arc moves them by hundreds of sigmas.
SIGMAS = 5.0


def arm_with(theta2, **dims):
    return Lynxmotion(**dims, limits=(FREE, theta2, FREE, FREE, (-np.inf, np.inf)))


def overlaps(x, y, a, b):
    """Whether [x, y] (x <= y, arrays) meets [a, b] modulo 2 pi."""
    return (np.mod(x - a, 2 * np.pi) <= b - a) | (np.mod(a - x, 2 * np.pi) <= y - x)


def reached(arm, r, z):
    """Independent membership: points (r >= 0, z) of the half-plane that the arm reaches."""
    L1, rho_in, rho_out = arm.L1, abs(arm.L2 - arm.L3), arm.L2 + arm.L3
    a, b = arm.limits[1]
    v = z - arm.d1
    P = np.hypot(r, v)
    with np.errstate(divide="ignore", invalid="ignore"):  # P = 0: the quotients are +-inf or nan, clipped below
        c_lo = (P * P + L1 * L1 - rho_out**2) / (2 * L1 * P)
        c_hi = (P * P + L1 * L1 - rho_in**2) / (2 * L1 * P)
    some = (c_lo <= 1) & (c_hi >= -1)  # the elbow circle meets the annulus about the point
    near, far = np.arccos(np.clip(c_hi, -1, 1)), np.arccos(np.clip(c_lo, -1, 1))  # |t - phi| in [near, far]
    if b - a >= 2 * np.pi:
        return some
    hit = np.zeros(np.shape(r), dtype=bool)
    for u in (r, -r):  # the point at -r is the point at +r with theta1 + pi
        phi = np.arctan2(v, u)
        hit |= some & (overlaps(phi + near, phi + far, a, b) | overlaps(phi - far, phi - near, a, b))
    return hit


def monte_carlo(arm, n, rng):
    """Area and volume of the section, each with its standard error, from n uniform points of a box."""
    R = arm.L1 + arm.L2 + arm.L3
    r, z = R * rng.random(n), arm.d1 + R * rng.uniform(-1.0, 1.0, n)
    box = 2 * R * R
    hit = reached(arm, r, z)
    ring = 2 * np.pi * r * hit  # Pappus pointwise: each point of the section sweeps a circle
    root = math.sqrt(n)
    return (hit.mean() * box, hit.std() / root * box), (ring.mean() * box, ring.std() / root * box), (r, z, hit)


def random_arms(count, seed):
    """Random dimensions and shoulder ranges, every fifth of a degenerate kind."""
    rng = np.random.default_rng(seed)
    for i in range(count):
        d1 = float(rng.choice([0.0, rng.uniform(0.0, 300.0)]))
        L1, L2 = rng.uniform(10.0, 500.0, 2)
        L3 = rng.uniform(0.0, 300.0)
        kind = i % 5
        if kind == 1:
            L1 = L2 + L3  # the inner envelope shrinks to the shoulder
        elif kind == 2:
            L3 = 0.0  # the annulus is a circle
        elif kind == 3:
            L3 = L2  # the annulus is a disc
        width = rng.choice([rng.uniform(0.0, np.pi), rng.uniform(np.pi, 2 * np.pi), rng.uniform(0.0, 0.3)])
        lo = rng.uniform(-2 * np.pi, 2 * np.pi)  # often without the straight-up pose pi / 2
        yield arm_with((lo, lo + width), d1=d1, L1=L1, L2=L2, L3=L3)


def close_enough(exact, estimate, sigma, scale):
    return abs(exact - estimate) <= SIGMAS * sigma + 1e-12 * scale


@pytest.mark.slow  # a Monte Carlo estimate per arm (about 5 s)
def test_volume_and_area_of_120_random_arms_against_monte_carlo():
    rng = np.random.default_rng(2023)
    bad = []
    for arm in random_arms(120, seed=23):
        s = arm.workspace_section()
        (A, sA), (V, sV), _ = monte_carlo(arm, 100_000, rng)
        R = arm.L1 + arm.L2 + arm.L3
        if not (close_enough(s.area, A, sA, R**2) and close_enough(s.volume, V, sV, R**3)):
            bad.append((arm.dimensions, arm.limits[1], s.area / A, s.volume / V))
    assert not bad, bad


def test_the_section_has_the_same_points_as_the_oracle():
    # the loops, not only their integrals: a point the two disagree on lies on the drawn boundary
    rng = np.random.default_rng(7)
    for arm in list(random_arms(120, seed=23))[::6]:
        R = arm.L1 + arm.L2 + arm.L3
        s = arm.workspace_section(max_step=2e-3)
        *_, (r, z, hit) = monte_carlo(arm, 10_000, rng)
        inside = np.zeros(len(r), dtype=int)
        for loop in s.loops:
            inside += Path(loop).contains_points(np.column_stack([r, z]))
        wrong = (inside % 2 == 1) != hit
        if wrong.any():
            P = np.vstack(s.loops)
            gap = np.min(np.hypot(r[wrong, None] - P[:, 0], z[wrong, None] - P[:, 1]), axis=1)
            assert gap.max() <= 2e-3 * R, (arm.dimensions, arm.limits[1], gap.max() / R)


ISSUE = {  # the arms of the issue, with the volumes its Monte Carlo and Pappus grid gave
    "theta2 in (0.3, 2.0)": (dict(L1=400.0, L2=150.0, L3=30.0), (0.3, 2.0), 4.02e8),
    "theta2 in (0.3, 2.8)": (dict(L1=400.0, L2=150.0, L3=30.0), (0.3, 2.8), 4.02e8),
    "(80, 200, 350, 50)": (dict(d1=80.0, L1=200.0, L2=350.0, L3=50.0), (0.3, 2.0), None),
}


@pytest.mark.slow  # 1e6 Monte Carlo samples each
@pytest.mark.parametrize(("dims", "theta2", "quoted"), ISSUE.values(), ids=ISSUE.keys())
def test_the_arms_of_the_issue(dims, theta2, quoted):
    arm = arm_with(theta2, **dims)
    (_, _), (V, sV), _ = monte_carlo(arm, 1_000_000, np.random.default_rng(1))
    assert close_enough(arm.workspace_volume(), V, sV, 0.0), (arm.workspace_volume(), V, sV)
    if quoted:
        assert arm.workspace_volume() == pytest.approx(quoted, rel=0.002)


def test_degenerate_arms_and_ranges():
    rng = np.random.default_rng(5)
    arms = [
        arm_with((0.3, 2.0), L1=300.0, L2=200.0, L3=100.0),  # L1 = L2 + L3
        arm_with((-2.0, 2.5), L1=300.0, L2=200.0, L3=0.0),  # L3 = 0, wider than pi
        arm_with((2.0, 4.0), L1=300.0, L2=120.0, L3=120.0),  # L2 = L3, below the shoulder
        arm_with((-1.0, -1.0), L1=300.0, L2=200.0, L3=50.0),  # one shoulder angle: two annuli
        arm_with((0.0, 2 * np.pi - 1e-3), L1=300.0, L2=200.0, L3=50.0),  # almost a full turn
        arm_with((1.0, 1.0 + 2 * np.pi), L1=300.0, L2=200.0, L3=50.0),  # a full turn
    ]
    for arm in arms:
        s = arm.workspace_section()
        (A, sA), (V, sV), _ = monte_carlo(arm, 400_000, rng)
        assert close_enough(s.area, A, sA, 0.0) and close_enough(s.volume, V, sV, 0.0), (arm.limits[1], s.area, A)


def test_one_shoulder_angle_is_two_annuli_in_closed_form():
    # theta2 fixed at -1 rad: the annulus about the elbow and its mirror image, disjoint and both inside r > 0
    L1, L2, L3 = 300.0, 100.0, 40.0
    s = arm_with((-1.0, -1.0), L1=L1, L2=L2, L3=L3).workspace_section()
    annulus = math.pi * ((L2 + L3) ** 2 - (L2 - L3) ** 2)
    assert s.area == pytest.approx(annulus, rel=1e-13)  # the mirror image lies at -r: only one annulus
    assert s.volume == pytest.approx(2 * math.pi * L1 * math.cos(-1.0) * annulus, rel=1e-13)


def test_an_envelope_is_cut_where_it_touches_an_end_annulus():
    # the outer envelope of theta2 in (0.3, 2.0) bounds the section between 0.3 and 2.0 only: the tangent points
    # are cuts even when rounding says the circles do not meet
    s = _section.section(400.0, 150.0, 30.0, (0.3, 2.0))
    outer = [a for a in s.arcs if (a.cu, a.cv, a.radius) == (0.0, 0.0, 580.0)]
    assert [(a.start, a.stop) for a in outer] == [(pytest.approx(0.3, abs=1e-15), pytest.approx(math.pi / 2))]


def test_a_rounding_of_the_inputs_moves_nothing_but_rounding():
    # a decision about which arcs bound the section must not flip with the last bits of the dimensions or range
    worst = 0.0
    for arm in random_arms(200, seed=99):
        L1, L2, L3, (lo, hi) = arm.L1, arm.L2, arm.L3, arm.limits[1]
        base = _section.section(L1, L2, L3, (lo, hi))
        R = L1 + L2 + L3
        for k, dt in ((1e97, 0.0), (1 + 3e-16, 1e-15), (1 - 5e-16, -1e-15)):
            s = _section.section(L1 * k, L2 * k, L3 * k, (lo + dt, hi + dt))
            worst = max(worst, abs(s.area / k**2 - base.area) / R**2, abs(s.moment / k**3 - base.moment) / R**3)
    assert worst <= 1e-12, worst
