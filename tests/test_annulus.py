"""The annulus geometry (kin._annulus) on textbook cases: lenses, annuli, disjoint, nested, tangent, coincident."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from kin import _annulus as A

mpmath.mp.dps = 40


def lens_area(d, r1, r2):
    """Area common to two discs (radii r1, r2, centres d apart), the textbook formula in 40 digits."""
    d, r1, r2 = mpmath.mpf(d), mpmath.mpf(r1), mpmath.mpf(r2)
    if d >= r1 + r2:
        return 0.0
    if d <= abs(r1 - r2):
        return float(mpmath.pi * min(r1, r2) ** 2)
    a1 = mpmath.acos((d * d + r1 * r1 - r2 * r2) / (2 * d * r1))
    a2 = mpmath.acos((d * d + r2 * r2 - r1 * r1) / (2 * d * r2))
    return float(
        r1 * r1 * a1 + r2 * r2 * a2 - mpmath.sqrt((-d + r1 + r2) * (d + r1 - r2) * (d - r1 + r2) * (d + r1 + r2)) / 2
    )


def discs(centres, radii):
    return A.green_area(A.region_boundary(centres, radii, np.ones(len(radii))))


def shoelace(loop):
    return 0.5 * np.sum(loop[:-1, 0] * loop[1:, 1] - loop[1:, 0] * loop[:-1, 1])


# ------------------------------------------------------------------------------------------ two circles
def test_intersect_circles_textbook():
    hit = A.intersect_circles([0.0, 0.0], 5.0, [8.0, 0.0], 5.0)
    assert int(hit.n_points) == 2
    np.testing.assert_allclose(hit.points, [[4.0, -3.0], [4.0, 3.0]], atol=1e-15)
    tangent = A.intersect_circles([0.0, 0.0], 1.0, [2.0, 0.0], 1.0)
    assert int(tangent.n_points) == 1
    np.testing.assert_allclose(tangent.points, [[1.0, 0.0], [1.0, 0.0]], atol=1e-15)
    inside = A.intersect_circles([0.0, 0.0], 3.0, [1.0, 0.0], 2.0)  # internally tangent at (3, 0)
    assert int(inside.n_points) == 1
    np.testing.assert_allclose(inside.points[0], [3.0, 0.0], atol=1e-15)
    assert int(A.intersect_circles([0.0, 0.0], 1.0, [3.0, 0.0], 1.0).n_points) == 0  # apart
    assert int(A.intersect_circles([0.0, 0.0], 3.0, [0.5, 0.0], 1.0).n_points) == 0  # nested
    same = A.intersect_circles([1.0, 1.0], 2.0, [1.0, 1.0], 2.0)
    assert int(same.n_points) == -1 and np.isnan(same.points).all()


@given(d=st.floats(0.01, 3.9), r2=st.floats(0.1, 2.5), turn=st.floats(-np.pi, np.pi))
def test_intersection_points_lie_on_both_circles(d, r2, turn):
    c2 = d * np.array([math.cos(turn), math.sin(turn)]) + [0.3, -0.2]
    hit = A.intersect_circles([0.3, -0.2], 1.5, c2, r2)
    if int(hit.n_points) == 2:
        np.testing.assert_allclose(np.hypot(*(hit.points - [0.3, -0.2]).T), 1.5, rtol=1e-12)
        np.testing.assert_allclose(np.hypot(*(hit.points - c2).T), r2, rtol=1e-12)
        d, v = c2 - [0.3, -0.2], hit.points - [0.3, -0.2]
        cross = d[0] * v[:, 1] - d[1] * v[:, 0]
        assert cross[0] < 0 < cross[1]  # clockwise one first
    elif int(hit.n_points) == 1:  # tangent: one point, twice
        assert min(abs(d - (1.5 + r2)), abs(d - abs(1.5 - r2))) <= 1e-9 * max(1.5, r2)
        np.testing.assert_allclose(hit.points[0], hit.points[1])
        np.testing.assert_allclose(np.hypot(*(hit.points[0] - c2)), r2, rtol=1e-9)
    else:
        assert int(hit.n_points) == 0 and (d >= 1.5 + r2 - 1e-8 or d <= abs(1.5 - r2) + 1e-8)


def test_intersect_circles_is_vectorised():
    c1 = np.zeros((4, 2))
    c2 = np.array([[8.0, 0.0], [0.0, 8.0], [20.0, 0.0], [0.0, 0.0]])
    hit = A.intersect_circles(c1, np.full(4, 5.0), c2, np.full(4, 5.0))
    assert hit.points.shape == (4, 2, 2) and hit.n_points.tolist() == [2, 2, 0, -1]


# ------------------------------------------------------------------------------------------ areas
@given(d=st.floats(0.0, 5.0), r1=st.floats(0.2, 2.0), r2=st.floats(0.2, 3.0))
@example(d=1e-10, r1=1.0, r2=1.0)  # found by CI: one disc within the coincidence tolerance
def test_area_of_two_discs_is_the_lens(d, r1, r2):
    area = float(discs([[0.0, 0.0], [d, 0.0]], [r1, r2]))
    tangent = min(abs(d - (r1 + r2)), abs(d - abs(r1 - r2)))
    # within the tangency tolerance the sliver it ignores is tiny; within the coincidence
    # tolerance two discs are one, and the crescent it ignores is about 2 r d
    big = max(r1, r2)
    coincident = d <= A.COINCIDENT_TOL * big and abs(r1 - r2) <= A.COINCIDENT_TOL * big
    slack = 1e-12 + 10 * tangent**1.5 + (4 * big * (d + abs(r1 - r2)) if coincident else 0.0)
    assert area == pytest.approx(lens_area(d, r1, r2), rel=1e-12, abs=slack)


@pytest.mark.parametrize(
    "d, r1, r2",
    [(1.0, 1.0, 1.0), (3.0, 2.0, 2.5), (0.5, 1.0, 0.7), (4.4, 2.0, 2.5), (1e-6, 1.0, 1.0), (1.999999, 1.0, 1.0)],
)
def test_lens_textbook_cases(d, r1, r2):
    # including two almost coinciding discs and two almost tangent ones
    assert float(discs([[0.0, 0.0], [d, 0.0]], [r1, r2])) == pytest.approx(lens_area(d, r1, r2), rel=1e-12)
    shifted = float(discs([[100.0, -50.0], [100.0, -50.0 + d]], [r1, r2]))  # Green's sum far from the origin
    assert shifted == pytest.approx(lens_area(d, r1, r2), rel=1e-10)


def test_full_annulus_and_its_loops():
    arcs = A.annuli_boundary([[2.0, -1.0]], [1.0], [3.0])
    assert float(A.green_area(arcs)) == pytest.approx(8 * np.pi, rel=1e-15)
    assert float(A.total_angle(arcs)) == pytest.approx(4 * np.pi, rel=1e-15)
    loops = A.chain_loops(A.sample_arcs(arcs, 200.0), 1e-9)
    assert len(loops) == 2
    areas = sorted(shoelace(lp) for lp in loops)  # the hole runs clockwise
    assert areas[0] == pytest.approx(-np.pi, rel=1e-4) and areas[1] == pytest.approx(9 * np.pi, rel=1e-4)


def test_disjoint_nested_and_tangent_discs():
    assert float(discs([[0.0, 0.0], [5.0, 0.0]], [1.0, 1.0])) == 0.0
    assert float(discs([[0.0, 0.0], [0.5, 0.2]], [3.0, 1.0])) == pytest.approx(np.pi, rel=1e-15)
    assert float(discs([[0.0, 0.0], [2.0, 0.0]], [1.0, 1.0])) == 0.0  # touching outside
    assert float(discs([[0.0, 0.0], [2.0, 0.0]], [3.0, 1.0])) == pytest.approx(np.pi, rel=1e-15)  # touching inside
    empty = A.region_boundary([[0.0, 0.0], [5.0, 0.0]], [1.0, 1.0], [1, 1])
    assert not empty.keep.any() and A.chain_loops(A.sample_arcs(empty, 10.0), 1e-9) == []


def test_tangent_at_a_probe_point_is_classified_by_the_other_probe():
    """Disc B touches circle A exactly where the first probe of A's uncut circle lies (angle 2 pi / 3):
    only the second probe tells that A is outside B."""
    at = 2 * np.pi / 3
    centres = [[0.0, 0.0], [2 * np.cos(at), 2 * np.sin(at)]]
    assert float(discs(centres, [1.0, 1.0])) == 0.0
    outside = A.green_area(A.region_boundary(centres, [1.0, 1.0], [1, -1]))  # A minus B: all of A
    assert float(outside) == pytest.approx(np.pi, rel=1e-15)


def test_reuleaux_triangle():
    corners = [[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3) / 2]]
    arcs = A.region_boundary(corners, [1.0, 1.0, 1.0], [1, 1, 1])
    assert float(A.green_area(arcs)) == pytest.approx((np.pi - np.sqrt(3)) / 2, rel=1e-14)
    assert int(arcs.keep.sum()) == 3 and float(A.total_angle(arcs)) == pytest.approx(np.pi, rel=1e-14)
    (loop,) = A.chain_loops(A.sample_arcs(arcs, 2000.0), 1e-9)
    assert shoelace(loop) == pytest.approx((np.pi - np.sqrt(3)) / 2, rel=1e-6)


def test_coincident_circles_count_once():
    three = A.annuli_boundary([[0.0, 0.0]] * 3, [1.0] * 3, [2.0] * 3)
    assert float(A.green_area(three)) == pytest.approx(3 * np.pi, rel=1e-15)
    assert int(three.keep.sum()) == 2  # one outer and one inner circle
    touching = A.annuli_boundary([[0.0, 0.0]] * 2, [1.0, 2.0], [2.0, 3.0])  # the outer of one is the inner of the other
    assert float(A.green_area(touching)) == 0.0 and not touching.keep.any()
    overlap = A.annuli_boundary([[0.0, 0.0]] * 2, [1.0, 0.5], [2.0, 1.5])
    assert float(A.green_area(overlap)) == pytest.approx(1.25 * np.pi, rel=1e-15)


@pytest.mark.parametrize("delta", [0.0, 1e-15, 1e-12, 3e-10, 1e-9, 2e-9, 5e-9, 1e-8, 1e-6, 1e-3])
def test_nearly_coincident_annuli_are_continuous(delta):
    """Three equal annuli whose centres are delta apart: the area shrinks by O(delta), never doubles.
    (The first landing doubled the 3-RRR workspace here, at alpha ~ 1e-9 with R = r.)"""
    exact = np.pi * (300.0**2 - 40.0**2)
    centres = delta * 300.0 * np.array([[1.0, 0.0], [-0.5, 0.8660254037844386], [-0.5, -0.8660254037844386]])
    area = float(A.green_area(A.annuli_boundary(centres / 300.0, [40.0 / 300.0] * 3, [1.0] * 3, scale=1.0)) * 300.0**2)
    assert exact - 2 * 2 * np.pi * 340.0 * delta * 300.0 - 1e-9 <= area <= exact * (1 + 1e-14)


def test_batch_equals_one_by_one(rng):
    centres = rng.uniform(-1, 1, (50, 3, 2))
    arcs = A.annuli_boundary(centres, [0.3] * 3, [1.5] * 3)
    batch = A.green_area(arcs)
    assert batch.shape == (50,)
    one = [float(A.green_area(A.annuli_boundary(c, [0.3] * 3, [1.5] * 3))) for c in centres]
    np.testing.assert_allclose(batch, one, rtol=1e-15)


@pytest.mark.parametrize("seed", range(4))
def test_three_annuli_against_monte_carlo(seed):
    rng = np.random.default_rng(seed)
    centres = rng.uniform(-0.6, 0.6, (3, 2))
    arcs = A.annuli_boundary(centres, [0.2, 0.35, 0.1], [1.2, 1.0, 1.4])
    n = 1_000_000
    pts = rng.uniform(-2.5, 2.5, (n, 2))
    inside = np.ones(n, dtype=bool)
    for c, lo, hi in zip(centres, [0.2, 0.35, 0.1], [1.2, 1.0, 1.4]):
        d = np.hypot(*(pts - c).T)
        inside &= (d >= lo) & (d <= hi)
    p = inside.mean()
    estimate, sigma = p * 25.0, math.sqrt(p * (1 - p) / n) * 25.0
    assert abs(float(A.green_area(arcs)) - estimate) < 4 * sigma
    loops = A.chain_loops(A.sample_arcs(arcs, 5000.0), 1e-9)
    assert sum(shoelace(lp) for lp in loops) == pytest.approx(float(A.green_area(arcs)), rel=1e-5)
    assert all(np.array_equal(lp[0], lp[-1]) for lp in loops)


def test_lens_far_from_the_origin():
    for offset in (1e3, 1e6, 1e7):
        for d in (1.0, 2 - 1.5e-9):
            arcs = A.region_boundary([[offset, -offset], [offset + d, -offset]], [1.0, 1.0], [1, 1], scale=1.0)
            d_stored = (offset + d) - offset  # the distance the rounded centres really have
            assert float(A.green_area(arcs)) == pytest.approx(lens_area(d_stored, 1.0, 1.0), rel=1e-6, abs=1e-18)


def test_green_area_is_never_negative():
    hole = A.annuli_boundary([[0.0, 0.0]], [1.0], [2.0])
    only_hole = hole._replace(keep=hole.keep & (hole.sides < 0)[:, None])  # a clockwise circle alone
    assert float(A.green_area(only_hole)) == 0.0
    assert float(A.green_area(hole._replace(keep=hole.keep & (hole.sides > 0)[:, None]))) == pytest.approx(4 * np.pi)


def test_green_area_of_short_arcs_is_accurate():
    """Pieces of a few ulps: the sine and cosine differences in product form keep them exact."""
    arcs = A.annuli_boundary([[0.0, 0.0]], [0.0], [1.0])
    cuts = np.linspace(0.0, 2 * np.pi, 2001)
    start = np.broadcast_to(cuts[:-1], (2, 2000)).copy()
    end = np.broadcast_to(cuts[1:], (2, 2000)).copy()
    keep = np.zeros((2, 2000), dtype=bool)
    keep[0] = True
    many = A.Arcs(arcs.centres + [[1e3, -2e3]], arcs.radii, start, end, arcs.sides, keep)
    assert float(A.green_area(many)) == pytest.approx(np.pi, rel=1e-12)


def test_sample_arcs_takes_one_boundary_and_chain_closes_open_pieces():
    batched = A.annuli_boundary(np.zeros((2, 1, 2)), [1.0], [2.0])
    with pytest.raises(ValueError, match="sample_arcs takes one boundary"):
        A.sample_arcs(batched, 10.0)
    piece = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    (loop,) = A.chain_loops([piece], 1e-9)
    np.testing.assert_array_equal(loop, [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]])
    a, b = np.array([[0.0, 0.0], [1.0, 0.0]]), np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    assert [lp.shape for lp in A.chain_loops([b, a], 1e-9)] == [(4, 2)]
    far = np.array([[5.0, 5.0], [6.0, 5.0]])
    assert len(A.chain_loops([a, far], 1e-9)) == 2  # pieces that do not meet stay apart
    pieces = A.sample_arcs(A.region_boundary([[0.0, 0.0], [1.0, 0.0]], [1.0, 1.0], [1, 1]), 3.0)
    assert [p.shape for p in pieces] == [(8, 2), (8, 2)]
    assert [p.shape for p in A.sample_arcs(A.region_boundary([[0.0, 0.0], [1.0, 0.0]], [1.0, 1.0], [1, 1]), 0.0)] == [
        (2, 2),
        (2, 2),
    ]
