r"""The exact section of the Lynxmotion arm's workspace in its vertical half-plane (private).

Geometry (report section 1.3), in the arm's plane with the shoulder at the origin: with theta3 and
theta4 turning fully, the end of the chain sweeps the annulus of radii ``rho_in = |L2 - L3|`` and
``rho_out = L2 + L3`` about the elbow, and the elbow runs along the arc ``L1 (cos t, sin t)`` as
the shoulder angle ``t`` runs over its intervals. A point is reached iff its distance to the elbow
meets ``[rho_in, rho_out]`` for some ``t``; the distance along an arc is continuous, so iff its
smallest value over the arc is at most ``rho_out`` and its largest at least ``rho_in``
(:func:`member`).

The boundary of a union of swept annuli is made of two families of circles: the envelopes of the
sweep (radii ``|L1 +- rho|`` about the shoulder: where the elbow's direction is along the point's)
and the annuli at the ends of the intervals. :func:`section` cuts every such circle where any other
one crosses it, where the base axis crosses it and, whatever rounding says about tangency, at the
points where an envelope touches an end annulus (the angles ``e`` and ``e + pi`` of every interval
end ``e``, on both families): an envelope bounds the section only between two such points, and
those tangencies are where a computed crossing is unreliable. Each piece between cuts is kept if the
points a hair inside and outside it differ in membership, oriented with the region on its left, and
Green's theorem over the pieces gives the area and the first moment about the base axis in closed
form (Pappus: the volume is ``2 pi`` times the moment).

Tolerances, relative to the arm's size ``L1 + L2 + L3``: circles whose centres and radii agree to
:data:`MERGE` are one circle (smaller ones are dropped), membership is probed :data:`PROBE` either
side of a piece. A feature of the section thinner than about ``MERGE`` may be missed: the area and
volume are exact to a relative ``1e-8`` (the sliver such a feature can hold), and to rounding
otherwise.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

Float = NDArray[np.float64]

#: Circles closer than this (centres and radii, x the arm's size) are one; smaller circles are dropped.
MERGE = 1e-9
#: Membership is probed this far (x the arm's size; at most a quarter of the radius) either side of a piece.
PROBE = 1e-10
#: Cut angles closer than this (rad) are one.
ANGLE_MERGE = 1e-12
_TWO_PI = 2.0 * math.pi


class Arc(NamedTuple):
    """A boundary arc in the shoulder's frame: centre (u, v), radius, from ``start`` to ``stop`` (rad)."""

    cu: float
    cv: float
    radius: float
    start: float
    stop: float


class Section(NamedTuple):
    """The section in the shoulder's frame: arcs, axis pieces ``(v_top, v_bottom)``, area, first moment."""

    arcs: list[Arc]
    axis: list[tuple[float, float]]
    area: float  #: mm^2
    moment: float  #: integral of u over the section (mm^3)


def intervals_of(theta2: tuple[float, float]) -> list[tuple[float, float]]:
    """The shoulder-angle intervals that reach the half-plane: the range and its mirror image ``pi - t``.

    A point at ``-r`` is the point at ``+r`` with theta1 + pi. A range of a full turn or more is ``(0, 2 pi)``.
    """
    lo, hi = theta2
    if not hi - lo < _TWO_PI:
        return [(0.0, _TWO_PI)]
    return [(lo, hi), (math.pi - hi, math.pi - lo)]


def member(
    u: Float, v: Float, L1: float, rho_in: float, rho_out: float, intervals: Sequence[tuple[float, float]]
) -> NDArray[np.bool_]:
    """Is the point (u, v) (shoulder frame, mm) reached with the shoulder angle in one of the intervals.

    The smallest and largest distances to the elbow's arc are ``|P - L1|`` and ``P + L1`` where the
    arc passes the point's direction (or the opposite one), else those to the arc's ends, each
    computed as a difference of coordinates: accurate to rounding of the arm's size, also where
    the distance is small.

    Examples
    --------
    >>> member(np.array([450.0, 0.0]), np.array([0.0, -700.0]), 300.0, 150.0, 450.0, [(0.0, np.pi)]).tolist()
    [True, False]
    """
    P = np.hypot(u, v)
    phi = np.arctan2(v, u)
    hit = np.zeros(np.shape(P), dtype=bool)
    for a, b in intervals:
        if not b - a < _TWO_PI:
            hit |= (np.abs(P - L1) <= rho_out) & (P + L1 >= rho_in)
            continue
        ea = np.hypot(u - L1 * math.cos(a), v - L1 * math.sin(a))
        eb = np.hypot(u - L1 * math.cos(b), v - L1 * math.sin(b))
        dmin = np.where(np.mod(phi - a, _TWO_PI) <= b - a, np.abs(P - L1), np.minimum(ea, eb))
        dmax = np.where(np.mod(phi + math.pi - a, _TWO_PI) <= b - a, P + L1, np.maximum(ea, eb))
        hit |= (dmin <= rho_out) & (dmax >= rho_in)
    return hit


def crossings(c1: tuple[float, float], r1: float, c2: tuple[float, float], r2: float) -> list[float]:
    """Angles on circle 1 where it meets circle 2 (none if they do not cross or coincide)."""
    dx, dy = c2[0] - c1[0], c2[1] - c1[1]
    d = math.hypot(dx, dy)
    if d == 0.0 or d > r1 + r2 or d < abs(r1 - r2):
        return []
    base = math.atan2(dy, dx)
    spread = math.acos(max(-1.0, min(1.0, (d * d + r1 * r1 - r2 * r2) / (2 * d * r1))))
    return [base - spread, base + spread]


def arc_integrals(cu: float, rho: float, t0: float, t1: float) -> tuple[float, float]:
    """Along an arc of centre (cu, .), radius rho: the integrals of u dv and u^2 / 2 dv (Green's theorem).

    Neither depends on the height of the centre: dv = rho cos(t) dt.

    Examples
    --------
    >>> [round(x, 12) for x in arc_integrals(0.0, 1.0, -np.pi / 2, np.pi / 2)]  # half disc: area, moment
    [1.570796326795, 0.666666666667]
    """

    def area(t: float) -> float:
        return cu * rho * math.sin(t) + rho * rho * (t / 2 + math.sin(2 * t) / 4)

    def moment(t: float) -> float:
        s = math.sin(t)
        return 0.5 * rho * (cu * cu * s + 2 * cu * rho * (t / 2 + math.sin(2 * t) / 4) + rho * rho * (s - s**3 / 3))

    return area(t1) - area(t0), moment(t1) - moment(t0)


class _Circle(NamedTuple):
    centre: tuple[float, float]
    radius: float
    ends: tuple[float, ...]  # directions (rad) at which this circle touches a circle of the other family
    envelope_of: frozenset[int]  # the annuli (0 outer, 1 inner circle) whose sweep it envelopes
    end_of: frozenset[int]  # the annuli it is an end of


def _tangent(a: _Circle, b: _Circle) -> bool:
    """Tangent by construction: the envelope of an annulus' circle and that circle at an end of the sweep."""
    return bool(a.envelope_of & b.end_of or a.end_of & b.envelope_of)


def _circles(
    L1: float, rho_in: float, rho_out: float, intervals: Sequence[tuple[float, float]], eps: float
) -> list[_Circle]:
    """The circles that can bound the section, each once (envelopes first, then the end annuli)."""
    full = not intervals[0][1] - intervals[0][0] < _TWO_PI
    ends = () if full else tuple(sorted({x for ab in intervals for x in ab}))
    turned = tuple(e + s for e in ends for s in (0.0, math.pi))
    none: frozenset[int] = frozenset()
    found = [
        _Circle((0.0, 0.0), abs(L1 + sign * rho), turned, frozenset([i]), none)
        for i, rho in enumerate((rho_out, rho_in))
        for sign in (1.0, -1.0)
    ]
    for e in ends:
        centre = (L1 * math.cos(e), L1 * math.sin(e))
        found += [
            _Circle(centre, rho, (e, e + math.pi), none, frozenset([i])) for i, rho in enumerate((rho_out, rho_in))
        ]
    unique: list[_Circle] = []
    for c in found:
        same = [
            k for k, o in enumerate(unique) if abs(c.radius - o.radius) <= eps and math.dist(c.centre, o.centre) <= eps
        ]
        if same:
            o = unique[same[0]]
            unique[same[0]] = o._replace(
                ends=o.ends + c.ends, envelope_of=o.envelope_of | c.envelope_of, end_of=o.end_of | c.end_of
            )
        elif c.radius > eps:
            unique.append(c)
    return unique


def _cuts(k: int, circles: Sequence[_Circle]) -> Float:
    """Sorted cut angles of circle k in [0, 2 pi), with the first repeated + 2 pi at the end.

    A circle is not crossed with those it touches by construction: rounding would turn the tangency into
    two crossings about 1e-8 rad apart, a sliver no probe can resolve; the tangent point is among its ends.
    """
    me = circles[k]
    c, r = me.centre, me.radius
    cuts = [0.0, *me.ends]
    cuts += [
        t for j, o in enumerate(circles) if j != k and not _tangent(me, o) for t in crossings(c, r, o.centre, o.radius)
    ]
    if abs(c[0]) <= r:  # where the base axis u = 0 crosses it
        half = math.acos(max(-1.0, min(1.0, -c[0] / r)))
        cuts += [half, -half]
    ts = np.sort(np.mod(cuts, _TWO_PI))
    ts = ts[np.concatenate([[True], np.diff(ts) > ANGLE_MERGE])]
    if _TWO_PI - ts[-1] <= ANGLE_MERGE and len(ts) > 1:
        ts = ts[:-1]
    return np.append(ts, ts[0] + _TWO_PI)


def _runs(ts: Float, side: NDArray[np.int_]) -> list[tuple[float, float, int]]:
    """Neighbouring pieces of one circle on the same side (+1 region inside, -1 outside, 0 none) merged."""
    runs: list[list[float]] = []
    for t0, t1, s in zip(ts[:-1].tolist(), ts[1:].tolist(), side.tolist()):
        if s == 0:
            continue
        if runs and runs[-1][1] == t0 and runs[-1][2] == s:
            runs[-1][1] = t1
        else:
            runs.append([t0, t1, s])
    if len(runs) > 1 and runs[-1][1] == runs[0][0] + _TWO_PI and runs[-1][2] == runs[0][2]:
        runs[0] = [runs[-1][0], runs[0][1] + _TWO_PI, runs[0][2]]
        runs.pop()
    return [(t0, t1, int(s)) for t0, t1, s in runs]


def section(L1: float, L2: float, L3: float, theta2: tuple[float, float]) -> Section:
    """The exact section in the shoulder's frame for the shoulder range ``theta2`` (rad; lengths in mm).

    Examples
    --------
    >>> s = section(300.0, 300.0, 0.0, (0.0, np.pi))   # a quarter disc of radius 600 and a half disc of 300
    >>> [(a.cu, a.cv, a.radius) for a in s.arcs], s.axis
    ([(0.0, 0.0, 600.0), (300.0, 0.0, 300.0)], [(600.0, 0.0)])
    >>> bool(np.isclose(s.area, np.pi * 600**2 / 4 + np.pi * 300**2 / 2, rtol=1e-15))
    True
    """
    rho_in, rho_out = abs(L2 - L3), L2 + L3
    intervals = intervals_of(theta2)
    scale = L1 + L2 + L3
    circles = _circles(L1, rho_in, rho_out, intervals, MERGE * scale)
    cuts = [_cuts(k, circles) for k in range(len(circles))]
    # one membership call for the probes of every piece: a hair inside and outside its middle
    mids = np.concatenate([0.5 * (ts[:-1] + ts[1:]) for ts in cuts])
    owner = np.concatenate([np.full(len(ts) - 1, k) for k, ts in enumerate(cuts)])
    cu = np.array([c.centre[0] for c in circles])[owner]
    cv = np.array([c.centre[1] for c in circles])[owner]
    r = np.array([c.radius for c in circles])[owner]
    delta = np.minimum(PROBE * scale, 0.25 * r)
    cos, sin = np.cos(mids), np.sin(mids)
    probe_r = np.concatenate([r - delta, r + delta])
    u = np.tile(cu, 2) + probe_r * np.tile(cos, 2)
    v = np.tile(cv, 2) + probe_r * np.tile(sin, 2)
    hit = member(u, v, L1, rho_in, rho_out, intervals).reshape(2, -1)
    # a piece counts if the membership differs across it, within the half-plane r > 0
    side = np.where(hit[0] == hit[1], 0, np.where(hit[0], 1, -1)) * (cu + r * cos > delta)
    arcs: list[Arc] = []
    area = moment = 0.0
    first = np.concatenate([[0], np.cumsum([len(ts) - 1 for ts in cuts])])
    for k, (c, ts) in enumerate(zip(circles, cuts)):
        for t0, t1, s in _runs(ts, side[first[k] : first[k + 1]]):
            start, stop = (t0, t1) if s > 0 else (t1, t0)  # the region on the left
            arcs.append(Arc(c.centre[0], c.centre[1], c.radius, start, stop))
            da, dm = arc_integrals(c.centre[0], c.radius, start, stop)
            area, moment = area + da, moment + dm
    return Section(arcs, _axis(circles, L1, rho_in, rho_out, intervals, scale), area, moment)


def _axis(
    circles: Sequence[_Circle],
    L1: float,
    rho_in: float,
    rho_out: float,
    intervals: Sequence[tuple[float, float]],
    scale: float,
) -> list[tuple[float, float]]:
    """The pieces of the base axis on the boundary, each from the top down (the region, r > 0, on the left)."""
    zs = []
    for c in circles:
        if abs(c.centre[0]) <= c.radius:
            h = math.sqrt(max((c.radius - abs(c.centre[0])) * (c.radius + abs(c.centre[0])), 0.0))
            zs += [c.centre[1] - h, c.centre[1] + h]
    z = np.sort(zs)
    z = z[np.concatenate([[True], np.diff(z) > MERGE * scale])] if len(z) else z
    if len(z) < 2:
        return []
    mid = 0.5 * (z[:-1] + z[1:])
    inside = member(np.full(len(mid), PROBE * scale), mid, L1, rho_in, rho_out, intervals)
    spans: list[list[float]] = []
    for z0, z1, keep in zip(z[:-1].tolist(), z[1:].tolist(), inside.tolist()):
        if keep:
            if spans and spans[-1][1] == z0:
                spans[-1][1] = z1
            else:
                spans.append([z0, z1])
    return [(z1, z0) for z0, z1 in spans]
