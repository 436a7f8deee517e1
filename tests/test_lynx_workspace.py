"""The exact workspace: its boundary in the arm's vertical half-plane and its volume (issue 17)."""

import math

import numpy as np
import pytest
from matplotlib.path import Path

from kin.lynx import AxisSegment, BoundaryArc, Lynxmotion

from .conftest import ARMS

SHAPES = {
    **ARMS,
    "long upper arm": dict(L1=400.0, L2=100.0, L3=50.0),
    "theta2 in [-1, 0.5]": dict(limits=((0, 7), (-1, 0.5), (0, 7), (0, 7), (-np.inf, np.inf))),
    "theta2 unlimited": dict(limits=((0, 7), (-4, 4), (0, 7), (0, 7), (-np.inf, np.inf))),
}


def section_path(section):
    return Path(np.vstack(section.loops), closed=False) if len(section.loops) == 1 else None


def inside(section, r, z):
    """Point-in-polygon (even-odd over every loop) on the densely drawn boundary."""
    hits = np.zeros(len(r), dtype=int)
    for loop in section.loops:
        hits += Path(loop).contains_points(np.column_stack([r, z]))
    return hits % 2 == 1


def reachable_by_ik(arm, r, z, psi_count=361):
    """Independent oracle: some pitch psi gives a solution within the joint ranges (batch IK)."""
    psi = np.linspace(-np.pi, np.pi, psi_count)
    poses = np.zeros((len(r), psi_count, 5))
    poses[..., 0], poses[..., 2], poses[..., 3] = r[:, None], z[:, None], psi
    q = arm.ik(poses.reshape(-1, 5), limits=True)
    return (~np.isnan(q[:, 0])).reshape(len(r), psi_count).any(axis=1)


@pytest.mark.parametrize("dims", SHAPES.values(), ids=SHAPES.keys())
def test_fk_cloud_lies_inside_the_exact_section(dims):
    arm = Lynxmotion(**dims)
    section = arm.workspace_section(max_step=0.002)
    pts = arm.sample_workspace(40_000, rng=3)
    r, z = np.hypot(pts[:, 0], pts[:, 1]), pts[:, 2]
    ok = inside(section, r, z)
    # the drawn polygon cuts the arcs' chords: allow the points within 1e-5 of the reach of the arcs' sagitta
    sagitta = max(a.radius for a in section.arcs) * 0.002**2 / 8 + 1e-9
    outside = ~ok
    if outside.any():
        P = np.vstack(section.loops)
        gaps = np.min(np.hypot(r[outside, None] - P[:, 0], z[outside, None] - P[:, 1]), axis=1)
        assert gaps.max() <= sagitta + 0.002 * max(a.radius for a in section.arcs), gaps.max()
    assert ok.mean() > 0.999


@pytest.mark.slow  # a Monte Carlo estimate per shape
@pytest.mark.parametrize("dims", SHAPES.values(), ids=SHAPES.keys())
def test_volume_against_monte_carlo_with_an_ik_oracle(dims):
    arm = Lynxmotion(**dims)
    R = arm.L1 + arm.L2 + arm.L3
    rng = np.random.default_rng(11)
    n = 3000
    r = R * np.sqrt(rng.random(n))  # uniform in a cylinder of radius R, height 2R about the shoulder
    z = arm.d1 + rng.uniform(-R, R, n)
    hit = reachable_by_ik(arm, r, z)
    cylinder = math.pi * R**2 * 2 * R
    p = hit.mean()
    estimate, sigma = p * cylinder, math.sqrt(p * (1 - p) / n) * cylinder
    volume = arm.workspace_volume()
    assert abs(volume - estimate) <= 4 * sigma + 0.002 * volume, (volume, estimate, sigma)
    # and pointwise: the exact section says the same as the oracle except within a hair of the boundary
    agree = inside(arm.workspace_section(max_step=0.002), r, z) == hit
    assert agree.mean() > 0.99


def test_l3_zero_equal_links_closed_form():
    # L1 = L2 = L, L3 = 0: a quarter disc of radius 2L above the shoulder, half a disc of radius L about (L, 0) below
    for L in (300.0, 123.25):
        arm = Lynxmotion(d1=40.0, L1=L, L2=L, L3=0.0)
        s = arm.workspace_section()
        assert math.isclose(s.area, (math.pi * (2 * L) ** 2 / 4 + math.pi * L**2 / 2), rel_tol=1e-14)
        assert math.isclose(s.volume, 2 * math.pi * (8 / 3 + math.pi / 2) * L**3, rel_tol=1e-14)
        assert math.isclose(arm.workspace_volume(), s.volume, rel_tol=0)
        assert [(a.centre, a.radius) for a in s.arcs] == [((0.0, 40.0), 2 * L), ((L, 40.0), L)]
        assert s.axis == (AxisSegment(40.0 + 2 * L, pytest.approx(40.0, abs=1e-9)),)


def test_report_arm_section_and_fraction_of_the_ball():
    arm = Lynxmotion()
    s = arm.workspace_section()
    assert s.arcs[0] == BoundaryArc((0.0, 100.0), 750.0, 0.0, math.pi / 2)  # above the shoulder
    cap = s.arcs[1]  # below: about the elbow at theta2 = 0
    assert cap.centre == (300.0, 100.0) and cap.radius == 450.0 and cap.stop == pytest.approx(2 * math.pi)
    assert math.isclose(cap.start, math.pi + math.acos(300 / 450), rel_tol=1e-15)  # where it meets the base axis
    assert s.axis == (AxisSegment(850.0, pytest.approx(100 - math.sqrt(450**2 - 300**2), abs=1e-12)),)
    lowest = min(loop[:, 1].min() for loop in arm.workspace_section(max_step=1e-4).loops)
    assert lowest == pytest.approx(100 - 450, abs=1e-5)  # nothing below d1 - L2 - L3
    # closed form for this section: a quarter disc (first moment R^3 / 3) and a circular segment's moment
    quarter = 750.0**3 / 3
    a0, b = cap.start, 2 * math.pi
    cu, rho = 300.0, 450.0

    def F(t):
        s_ = math.sin(t)
        return 0.5 * rho * (cu * cu * s_ + 2 * cu * rho * (t / 2 + math.sin(2 * t) / 4) + rho * rho * (s_ - s_**3 / 3))

    assert math.isclose(arm.workspace_volume(), 2 * math.pi * (quarter + F(b) - F(a0)), rel_tol=1e-13)
    fraction = arm.workspace_volume() / (4 / 3 * math.pi * 750.0**3)
    assert 0.84 < fraction < 0.85  # what Fig. 3 suggests, "almost a full ball": 85 %


@pytest.mark.parametrize("dims", SHAPES.values(), ids=SHAPES.keys())
def test_boundary_points_are_on_the_boundary(dims):
    arm = Lynxmotion(**dims)
    s = arm.workspace_section()
    eps = 1e-4 * (arm.L1 + arm.L2 + arm.L3)
    for arc in s.arcs:
        t = np.linspace(arc.start, arc.stop, 9)[1:-1]
        normal = np.column_stack([np.cos(t), np.sin(t)]) * (1 if arc.stop > arc.start else -1)  # points outwards
        on = np.column_stack([arc.centre[0] + arc.radius * np.cos(t), arc.centre[1] + arc.radius * np.sin(t)])
        keep = on[:, 0] > 2 * eps
        inner, outer = on[keep] - eps * normal[keep], on[keep] + eps * normal[keep]
        assert reachable_by_ik(arm, inner[:, 0], inner[:, 1], 1441).all()
        assert not reachable_by_ik(arm, outer[:, 0], outer[:, 1], 1441).any()
    for seg in s.axis:
        zs = np.linspace(seg.start, seg.stop, 7)[1:-1]
        assert reachable_by_ik(arm, np.full(len(zs), eps), zs, 1441).all()


def test_area_and_orientation_of_the_loops():
    for dims in SHAPES.values():
        arm = Lynxmotion(**dims)
        s = arm.workspace_section(max_step=1e-3)
        shoelace = sum(0.5 * np.sum(L[:-1, 0] * L[1:, 1] - L[1:, 0] * L[:-1, 1]) for L in s.loops)
        assert math.isclose(shoelace, s.area, rel_tol=1e-5)  # counter-clockwise: the region on the left
        for loop in s.loops:
            np.testing.assert_allclose(loop[0], loop[-1], atol=1e-6)
        assert np.isnan(s.polyline()).sum() == 2 * (len(s.loops) - 1)
        assert all(np.all(loop[:, 0] >= -1e-9) for loop in s.loops)  # the half-plane r >= 0


def test_arc_points_and_steps():
    arc = BoundaryArc((0.0, 100.0), 750.0, math.pi / 2, 0.0)
    pts = arc.points(math.pi / 4)
    np.testing.assert_allclose(pts, [[0, 850], [750 / math.sqrt(2), 100 + 750 / math.sqrt(2)], [750, 100]], atol=1e-12)
    assert len(arc.points(0.01)) == math.ceil((math.pi / 2) / 0.01) + 1
    with pytest.raises(ValueError, match="max_step must be positive"):
        arc.points(0.0)
    with pytest.raises(ValueError, match=r"would need 1.57e\+12 points along one arc"):
        arc.points(1e-12)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(max_step=0.0), "max_step must be positive"),
        (dict(max_step=1e-9), "max_step must be at least 1e-06 rad"),
        (dict(max_step="fine"), r"max_step must be a finite number \(rad\)"),
    ],
)
def test_bad_section_options(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Lynxmotion().workspace_section(**kwargs)


def test_only_theta2_may_be_limited():
    arm = Lynxmotion(limits=((0, 2 * np.pi), (0, np.pi), (0, 2.0), (0, 2 * np.pi), (-1, 1)))
    with pytest.raises(
        ValueError,
        match=r"needs full turns of theta1, theta3 and theta4 .*theta3 is limited to "
        r"\[0, 114.592\] deg",
    ):
        arm.workspace_section()
    with pytest.raises(ValueError, match="theta1 is limited"):
        Lynxmotion(limits=((0, 1), (0, np.pi), (0, 7), (0, 7), (-1, 1))).workspace_volume()
    # theta5 only rolls the tool: any range gives the same workspace
    assert (
        Lynxmotion(limits=((0, 7), (0, np.pi), (0, 7), (0, 7), (0, 0))).workspace_volume()
        == Lynxmotion().workspace_volume()
    )


def test_boundary_arc_points_name_the_unit_of_max_step():
    arc = Lynxmotion().workspace_section().arcs[0]
    with pytest.raises(ValueError, match=r"max_step must be positive, got -1 rad"):
        arc.points(max_step=-1.0)
