r"""Plane regions bounded by circles: intersections, arcs, exact areas, boundary loops (private).

Robot-agnostic geometry behind the exact constant-orientation workspace of the planar 3-RRR robot
(report Part II, Fig. 14): for a fixed orientation each leg confines the platform centre to an
annulus, and the workspace is the intersection of three annuli. Here a *region* is the intersection
of *sides* of circles: the inside of a circle (side ``+1``, a disc) or its outside (side ``-1``, the
complement of a disc). An annulus is the inside of its outer circle and the outside of its inner one.

The boundary of such a region is made of circular arcs. :func:`region_boundary` cuts every circle
where another one crosses it and keeps the pieces that lie on the correct side of every other
circle; :func:`green_area` integrates Green's theorem over them in closed form (no grid, no
polygon); :func:`sample_arcs` and :func:`chain_loops` turn them into closed polylines for plotting.

Every function is pure and vectorised over leading batch axes ``(...)`` (e.g. one batch entry per
platform orientation). Lengths are in any one unit (mm in :mod:`kin`), angles in rad, measured
counter-clockwise from the x axis about each circle's centre.

Tolerances (relative to the ``scale`` argument, a typical length of the problem)
-------------------------------------------------------------------------------
:data:`COINCIDENT_TOL`
    Two circles whose centres and radii agree to this are one circle.
:data:`TANGENT_TOL`
    Two circles whose centre distance is within this of ``r1 + r2`` or ``|r1 - r2|`` touch
    without crossing (the lens they would cut off has a relative area below 1e-13).
:data:`CHAIN_TOL`
    Arc ends closer than this are joined in one loop.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CHAIN_TOL",
    "COINCIDENT_TOL",
    "TANGENT_TOL",
    "Arcs",
    "CircleIntersection",
    "annuli_boundary",
    "chain_loops",
    "green_area",
    "intersect_circles",
    "region_boundary",
    "sample_arcs",
    "total_angle",
]

COINCIDENT_TOL = 1e-9
TANGENT_TOL = 1e-9
CHAIN_TOL = 1e-6

#: Where on an arc its side of the other circles is tested (fractions of its angular span). Two
#: points, because an arc that does not cross a circle may still touch it, at one point at most.
_PROBES = np.array([1.0 / 3.0, 2.0 / 3.0])

Float = NDArray[np.float64]


class CircleIntersection(NamedTuple):
    """Where two circles meet.

    Attributes
    ----------
    points : ndarray, shape (..., 2, 2)
        The two meeting points ``(x, y)``; equal for tangent circles; NaN where ``n_points`` is 0 or -1.
    n_points : ndarray of int, shape (...)
        2 for crossing circles, 1 for tangent ones (within :data:`TANGENT_TOL`), 0 for circles that
        do not meet, -1 for coincident circles (every point is shared).
    """

    points: Float
    n_points: NDArray[np.int_]


class Arcs(NamedTuple):
    """Pieces of ``n`` circles, batched over ``(...)``: piece ``k`` of circle ``j`` spans ``[start, end]``.

    Attributes
    ----------
    centres : ndarray, shape (..., n, 2)
        Circle centres.
    radii : ndarray, shape (..., n)
        Circle radii (>= 0).
    start, end : ndarray, shape (..., n, K)
        Angular span of each piece (rad), ``start <= end <= start + 2 pi``.
    sides : ndarray, shape (n,)
        +1 where the region lies inside the circle (the piece runs counter-clockwise around it),
        -1 where it lies outside (the piece runs clockwise).
    keep : ndarray of bool, shape (..., n, K)
        The pieces that bound the region (the others are padding or lie outside it).
    """

    centres: Float
    radii: Float
    start: Float
    end: Float
    sides: Float
    keep: NDArray[np.bool_]


def _default_scale(centres: Float, radii: Float) -> Float:
    """A typical length of each batch entry: its largest radius (or centre offset, if larger)."""
    return np.maximum(np.max(np.abs(radii), axis=-1), np.max(np.abs(centres), axis=(-2, -1)))


def _triangle_height(dist: Float, r1: Float, r2: Float) -> Float:
    """Height over the side ``dist`` of the triangle with sides (dist, r1, r2), by Kahan's stable Heron formula.

    Zero where the triangle does not exist (the circles of radii r1, r2 at that distance do not cross).
    """
    s = np.sort(np.stack(np.broadcast_arrays(dist, r1, r2)), axis=0)[::-1]  # a >= b >= c
    a, b, c = s[0], s[1], s[2]
    product = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c))
    safe = np.where(dist > 0, dist, 1.0)
    return np.where(dist > 0, 0.5 * np.sqrt(np.maximum(product, 0.0)) / safe, 0.0)


def intersect_circles(
    centre1: ArrayLike, radius1: ArrayLike, centre2: ArrayLike, radius2: ArrayLike, *, scale: ArrayLike | None = None
) -> CircleIntersection:
    """The points where two circles meet, vectorised.

    Parameters
    ----------
    centre1, centre2 : array_like, shape (..., 2)
        Centres.
    radius1, radius2 : array_like, shape (...)
        Radii (>= 0).
    scale : array_like, optional
        Typical length for the tolerances; default the larger radius.

    Returns
    -------
    CircleIntersection
        The points (clockwise of the line from ``centre1`` to ``centre2`` first) and how many there are.

    Examples
    --------
    >>> hit = intersect_circles([0.0, 0.0], 5.0, [8.0, 0.0], 5.0)
    >>> hit.points.tolist(), int(hit.n_points)
    ([[4.0, -3.0], [4.0, 3.0]], 2)
    >>> int(intersect_circles([0.0, 0.0], 1.0, [3.0, 0.0], 1.0).n_points)
    0
    """
    c1, c2 = np.asarray(centre1, dtype=float), np.asarray(centre2, dtype=float)
    r1, r2 = np.asarray(radius1, dtype=float), np.asarray(radius2, dtype=float)
    tol = TANGENT_TOL * (np.maximum(r1, r2) if scale is None else np.asarray(scale, dtype=float))
    d = c2 - c1
    dist = np.hypot(d[..., 0], d[..., 1])
    coincident = (dist <= tol) & (np.abs(r1 - r2) <= tol)
    tangent = ~coincident & ((np.abs(dist - (r1 + r2)) <= tol) | (np.abs(dist - np.abs(r1 - r2)) <= tol))
    crossing = ~coincident & ~tangent & (dist < r1 + r2) & (dist > np.abs(r1 - r2))
    safe = np.where(dist > 0, dist, 1.0)
    along = (dist * dist + (r1 - r2) * (r1 + r2)) / (2.0 * safe)  # from centre1 towards centre2
    height = np.where(crossing, _triangle_height(dist, r1, r2), 0.0)
    e = d / safe[..., None]
    perp = np.stack([-e[..., 1], e[..., 0]], axis=-1)
    foot = c1 + along[..., None] * e
    points = np.stack([foot - height[..., None] * perp, foot + height[..., None] * perp], axis=-2)
    n_points = np.where(coincident, -1, np.where(crossing, 2, np.where(tangent, 1, 0)))
    points = np.where((n_points > 0)[..., None, None], points, np.nan)
    return CircleIntersection(points, n_points)


def region_boundary(centres: ArrayLike, radii: ArrayLike, sides: ArrayLike, *, scale: ArrayLike | None = None) -> Arcs:
    """The arcs bounding the intersection of sides of ``n`` circles, vectorised over a batch.

    Every circle is cut at the points where another circle crosses it; a piece bounds the region
    when it lies on the correct side of every other circle. That side is tested at two interior
    points of the piece (the one farther from the other circle decides), so a piece that touches
    another circle is still classified correctly. Circles that coincide (within
    :data:`COINCIDENT_TOL`) are one circle: with the same side, only the first is kept; with
    opposite sides, the region has no area along them and neither is kept.

    Parameters
    ----------
    centres : array_like, shape (..., n, 2)
        Circle centres.
    radii : array_like, shape (n,) or (..., n)
        Radii (>= 0; a circle of radius 0 bounds nothing).
    sides : array_like, shape (n,)
        +1: the region lies inside this circle; -1: outside it.
    scale : array_like, shape (...), optional
        Typical length for the tolerances; default the largest radius or centre coordinate.

    Returns
    -------
    Arcs
        ``K = 2 n`` pieces per circle, of which ``keep`` marks the boundary.

    Examples
    --------
    Two unit discs whose centres are one radius apart bound a lens by one arc of each:

    >>> arcs = region_boundary([[0.0, 0.0], [1.0, 0.0]], [1.0, 1.0], [1, 1])
    >>> int(arcs.keep.sum()), np.degrees(arcs.end - arcs.start)[arcs.keep].round(6).tolist()
    (2, [120.0, 120.0])
    """
    c = np.asarray(centres, dtype=float)
    n = c.shape[-2]
    rho = np.broadcast_to(np.asarray(radii, dtype=float), c.shape[:-1])
    side = np.asarray(sides, dtype=float)
    tol = COINCIDENT_TOL * (_default_scale(c, rho) if scale is None else np.asarray(scale, dtype=float))
    tol = np.asarray(tol)[..., None, None]

    # pairwise relations, [..., j, k]: circle k seen from circle j
    dvec = c[..., None, :, :] - c[..., :, None, :]
    dist = np.hypot(dvec[..., 0], dvec[..., 1])
    rj, rk = rho[..., :, None], rho[..., None, :]
    coincident = (dist <= tol) & (np.abs(rj - rk) <= tol)
    crossing = ~coincident & (dist > np.abs(rj - rk) + tol) & (dist < rj + rk - tol) & (rj > 0) & (rk > 0)
    safe = np.where(crossing, dist, 1.0)
    along = (dist * dist + (rj - rk) * (rj + rk)) / (2.0 * safe)
    half = np.arctan2(np.where(crossing, _triangle_height(dist, rj, rk), 0.0), along)
    direction = np.arctan2(dvec[..., 1], dvec[..., 0])
    cuts = np.concatenate([direction - half, direction + half], axis=-1)  # (..., n, 2n)
    cuts = np.where(np.concatenate([crossing, crossing], axis=-1), np.mod(cuts, 2 * np.pi), np.nan)
    cuts = np.sort(cuts, axis=-1)  # NaN last
    m = np.sum(~np.isnan(cuts), axis=-1)  # cuts per circle
    cuts[..., 0] = np.where(m == 0, 0.0, cuts[..., 0])  # an uncut circle: one full turn
    m = np.maximum(m, 1)
    idx = np.arange(2 * n)
    following = np.concatenate([cuts[..., 1:], cuts[..., :1]], axis=-1)
    last = idx == (m[..., None] - 1)
    start = np.where(idx < m[..., None], cuts, 0.0)
    end = np.where(last, cuts[..., :1] + 2 * np.pi, np.where(idx < m[..., None], following, 0.0))

    # side of every other circle at two probes on each piece: s > 0 outside circle l, s < 0 inside
    t = start[..., None] + (end - start)[..., None] * _PROBES  # (..., n, K, P)
    px = c[..., :, None, None, 0] + rho[..., :, None, None] * np.cos(t)
    py = c[..., :, None, None, 1] + rho[..., :, None, None] * np.sin(t)
    cl = c[..., None, None, None, :, :]  # (..., 1, 1, 1, n, 2)
    s = np.hypot(px[..., None] - cl[..., 0], py[..., None] - cl[..., 1]) - rho[..., None, None, None, :]
    decisive = np.take_along_axis(s, np.argmax(np.abs(s), axis=-2)[..., None, :], axis=-2)[..., 0, :]
    correct_side = (-side * decisive >= 0.0) | coincident[..., :, None, :]  # (..., n, K, n)
    inside = np.all(correct_side, axis=-1)

    same_side = side[:, None] == side[None, :]
    earlier = np.tril(np.ones((n, n), dtype=bool), k=-1)
    repeated = np.any(coincident & same_side & earlier, axis=-1)  # a copy of an earlier circle
    opposed = np.any(coincident & ~same_side, axis=-1)  # the region is empty along it
    keep = (idx < m[..., None]) & inside & ~(repeated | opposed)[..., None] & (rho > 0)[..., None]
    return Arcs(c, np.array(rho), start, end, side, keep)


def annuli_boundary(centres: ArrayLike, inner: ArrayLike, outer: ArrayLike, *, scale: ArrayLike | None = None) -> Arcs:
    """The arcs bounding the intersection of ``m`` annuli (report Fig. 14), vectorised over a batch.

    Parameters
    ----------
    centres : array_like, shape (..., m, 2)
        Common centre of each annulus.
    inner, outer : array_like, shape (m,)
        Inner and outer radii (``0 <= inner <= outer``; ``inner = 0`` gives a disc).
    scale : array_like, shape (...), optional
        Typical length for the tolerances (see :func:`region_boundary`).

    Returns
    -------
    Arcs
        For ``n = 2 m`` circles: the outer circles first (side +1), then the inner ones (side -1).

    Examples
    --------
    One annulus is bounded by its two full circles:

    >>> arcs = annuli_boundary([[0.0, 0.0]], [1.0], [2.0])
    >>> float(green_area(arcs) / np.pi)
    3.0
    """
    c = np.asarray(centres, dtype=float)
    r_in, r_out = np.asarray(inner, dtype=float), np.asarray(outer, dtype=float)
    m = c.shape[-2]
    return region_boundary(
        np.concatenate([c, c], axis=-2),
        np.concatenate([r_out, r_in]),
        np.concatenate([np.ones(m), -np.ones(m)]),
        scale=scale,
    )


def green_area(arcs: Arcs) -> Float:
    r"""Area enclosed by the kept arcs, by Green's theorem in closed form.

    Over an arc of radius :math:`\rho` about :math:`(c_x, c_y)` from :math:`a_0` to :math:`a_1`,

    .. math:: \tfrac12\oint x\,dy - y\,dx = \tfrac12\Big(\rho^2 (a_1 - a_0)
              + \rho\big(c_x(\sin a_1 - \sin a_0) - c_y(\cos a_1 - \cos a_0)\big)\Big),

    with the sign of the circle's side (pieces of outer circles run counter-clockwise, of inner
    circles clockwise). The differences of sines and cosines are taken in product form, accurate
    for short arcs. Exact to rounding: no grid and no polygon.

    Parameters
    ----------
    arcs : Arcs
        From :func:`region_boundary` or :func:`annuli_boundary`.

    Returns
    -------
    ndarray, shape (...)
        The area (square units), 0 where the region is empty (never negative). The sum is taken about
        the mean of the centres, so that a region far from the origin loses no accuracy.

    Examples
    --------
    The area common to three unit discs centred at the corners of a unit equilateral triangle
    (a Reuleaux triangle) is :math:`(\pi - \sqrt 3) / 2`:

    >>> corners = [[0.0, 0.0], [1.0, 0.0], [0.5, np.sqrt(3) / 2]]
    >>> area = green_area(region_boundary(corners, [1.0, 1.0, 1.0], [1, 1, 1]))
    >>> bool(np.isclose(area, (np.pi - np.sqrt(3)) / 2, rtol=1e-14, atol=0))
    True
    """
    rho = arcs.radii[..., None]
    # about the mean centre: the area of a closed boundary does not depend on the origin, its rounding does
    centres = arcs.centres - np.mean(arcs.centres, axis=-2, keepdims=True)
    cx, cy = centres[..., 0][..., None], centres[..., 1][..., None]
    span = arcs.end - arcs.start
    mid, half = 0.5 * (arcs.start + arcs.end), 0.5 * span
    dsin = 2.0 * np.cos(mid) * np.sin(half)  # sin a1 - sin a0
    dcos = -2.0 * np.sin(mid) * np.sin(half)  # cos a1 - cos a0
    piece = 0.5 * (rho * rho * span + rho * (cx * dsin - cy * dcos))
    area = np.sum(np.where(arcs.keep, arcs.sides[:, None] * piece, 0.0), axis=(-2, -1))
    return np.maximum(area, 0.0)  # arcs that enclose nothing (or rounding of a region of no area) give 0, not < 0


def total_angle(arcs: Arcs) -> Float:
    """Sum of the angular spans of the kept arcs (rad), shape (...): what sampling them costs.

    Examples
    --------
    >>> float(total_angle(annuli_boundary([[0.0, 0.0]], [1.0], [2.0])) / np.pi)
    4.0
    """
    return np.sum(np.where(arcs.keep, arcs.end - arcs.start, 0.0), axis=(-2, -1))


def sample_arcs(arcs: Arcs, points_per_radian: float) -> list[Float]:
    """Points along each kept arc of one (unbatched) boundary, in the direction that keeps the region on the left.

    Parameters
    ----------
    arcs : Arcs
        Without batch axes (``centres`` of shape (n, 2)).
    points_per_radian : float
        Sampling density; every arc gets at least its two end points.

    Returns
    -------
    list of ndarray, each shape (p, 2)
        One polyline per kept arc, starting and ending exactly at the arc's ends.

    Examples
    --------
    >>> pieces = sample_arcs(region_boundary([[0.0, 0.0], [1.0, 0.0]], [1.0, 1.0], [1, 1]), 3.0)
    >>> [p.shape for p in pieces]
    [(8, 2), (8, 2)]
    """
    if arcs.centres.ndim != 2:
        raise ValueError(f"sample_arcs takes one boundary, got centres of shape {arcs.centres.shape}")
    pieces = []
    for j, k in zip(*np.nonzero(arcs.keep)):  # the few arcs of one boundary, not samples
        a0, a1 = arcs.start[j, k], arcs.end[j, k]
        t = np.linspace(a0, a1, max(2, int(np.ceil((a1 - a0) * points_per_radian)) + 1))
        if arcs.sides[j] < 0:
            t = t[::-1]
        pieces.append(arcs.centres[j] + arcs.radii[j] * np.stack([np.cos(t), np.sin(t)], axis=-1))
    return pieces


def chain_loops(pieces: list[Float], tol: float) -> list[Float]:
    """Join polylines whose ends meet (within ``tol``) into closed loops.

    Parameters
    ----------
    pieces : list of ndarray, each shape (p, 2)
        Oriented polylines, e.g. from :func:`sample_arcs`.
    tol : float
        Largest gap between the end of one piece and the start of the next (same unit as the points).

    Returns
    -------
    list of ndarray, each shape (q, 2)
        Closed loops: the first point is repeated at the end. A piece whose chain does not come back
        to its start within ``tol`` is returned as it is, closed by a straight segment.

    Examples
    --------
    >>> a = np.array([[0.0, 0.0], [1.0, 0.0]])
    >>> b = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    >>> chain_loops([a, b], 1e-9)[0].tolist()
    [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    loops, left = [], list(pieces)
    while left:
        loop = [left.pop(0)]
        while left and np.hypot(*(loop[-1][-1] - loop[0][0])) > tol:
            gaps = [float(np.hypot(*(p[0] - loop[-1][-1]))) for p in left]
            k = int(np.argmin(gaps))
            if gaps[k] > tol:
                break
            loop.append(left.pop(k)[1:])
        pts = np.vstack(loop)
        if np.hypot(*(pts[-1] - pts[0])) <= tol:
            pts = pts[:-1]
        loops.append(np.vstack([pts, pts[:1]]))
    return loops
