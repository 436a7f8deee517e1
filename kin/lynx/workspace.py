"""The workspace of the arm (report section 1.3): random clouds, the exact section and volume, the joint ranges."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._annulus import chain_loops
from .._check import finite_array, flag, integer, positive_scalar, sample_budget
from .._check import rng as make_rng
from .._section import section
from .model import _TWO_PI, ANGLE_TOL, Float, _Geometry

if TYPE_CHECKING:
    from .arm import Lynxmotion

_SECTION_JOIN = 1e-6  # loop ends closer than this (x the arm's size) are joined


class WorkspaceSamples(NamedTuple):
    """Random configurations within the joint ranges and the positions they reach."""

    points: Float  #: (n, 3) positions of the end of the chain in frame {0} (mm)
    q: Float  #: (n, 5) the joint samples (rad)


class BoundaryArc(NamedTuple):
    """A circular arc of the workspace boundary in the arm's vertical half-plane ``(r, z)``.

    Traversed from ``start`` to ``stop`` (rad, measured from the +r direction, counter-clockwise
    positive), the reachable region lies on the left.
    """

    centre: tuple[float, float]  #: (r, z) of the circle's centre (mm)
    radius: float  #: mm
    start: float  #: rad
    stop: float  #: rad

    def points(self, max_step: float = 0.01) -> Float:
        """Points along the arc, shape (k, 2) as ``(r, z)`` (mm), at most ``max_step`` rad apart.

        Examples
        --------
        >>> BoundaryArc((0.0, 100.0), 750.0, np.pi / 2, 0.0).points(np.pi / 4).round(1)
        array([[  0. , 850. ],
               [530.3, 630.3],
               [750. , 100. ]])
        """
        step = positive_scalar(max_step, "max_step", unit="rad")
        count = sample_budget(abs(self.stop - self.start) / step, "points along one arc (sweep / max_step)")
        t = np.linspace(self.start, self.stop, max(count, 1) + 1)
        return np.column_stack([self.centre[0] + self.radius * np.cos(t), self.centre[1] + self.radius * np.sin(t)])


class AxisSegment(NamedTuple):
    """A piece of the base axis ``r = 0`` on the boundary, from ``start`` down to ``stop`` (z, mm)."""

    start: float  #: z (mm)
    stop: float  #: z (mm), below start: the region (r > 0) lies on the left


@dataclass(frozen=True, eq=False)
class WorkspaceSection:
    """The exact boundary of the reachable region in the arm's vertical half-plane ``(r >= 0, z)``.

    Revolved about the base axis it is the workspace of the end of the chain (report section 1.3).

    Attributes
    ----------
    arcs : tuple of BoundaryArc
        The circular pieces of the boundary.
    axis : tuple of AxisSegment
        The pieces on the base axis (where the region touches ``r = 0``).
    loops : tuple of ndarray, each shape (k, 2)
        The boundary as closed polylines of ``(r, z)`` points (mm), ready to draw.
    area : float
        Area of the section (mm^2), exact (Green's theorem over the arcs).
    volume : float
        Volume of the workspace (mm^3), exact: Pappus' theorem, ``2 pi`` times the first moment of
        the section about the base axis.
    """

    arcs: tuple[BoundaryArc, ...]
    axis: tuple[AxisSegment, ...]
    loops: tuple[Float, ...]
    area: float
    volume: float

    def polyline(self) -> Float:
        """All loops in one array of shape (M, 2) as ``(r, z)`` (mm), separated by NaN rows (one ``plot`` draws them).

        Examples
        --------
        >>> line = Lynxmotion().workspace_section(max_step=0.1).polyline()
        >>> line.shape, bool(np.isnan(line).any())        # one loop: no separators
        ((42, 2), False)
        """
        gap = np.full((1, 2), np.nan)
        return np.vstack([np.vstack([loop, gap]) for loop in self.loops])[:-1]


def _workspace_section(g: _Geometry, theta2: tuple[float, float], max_step: float) -> WorkspaceSection:
    """The exact section (report section 1.3) for the geometry ``g``, theta2 within ``theta2`` (rad).

    The candidate circles (envelopes about the shoulder, annuli at the ends of the theta2 range) are cut
    where they cross each other and the base axis, and where an envelope touches an end annulus (cuts by
    construction, not computed crossings); a piece bounds the section when points just inside and just
    outside it differ in membership (``kin._section``). Area and first moment are integrated in closed
    form along the arcs (Green's theorem), the volume by Pappus' theorem; the pieces are chained into
    closed loops for drawing.
    """
    s = section(g.L1, g.L2, g.L3, theta2)
    arcs = [BoundaryArc((a.cu, a.cv + g.d1), a.radius, a.start, a.stop) for a in s.arcs]
    axis = [AxisSegment(top + g.d1, bottom + g.d1) for top, bottom in s.axis]
    pieces = [a.points(max_step) for a in arcs] + [np.array([[0.0, a.start], [0.0, a.stop]]) for a in axis]
    return WorkspaceSection(
        arcs=tuple(arcs),
        axis=tuple(axis),
        loops=tuple(chain_loops(pieces, _SECTION_JOIN * (g.L1 + g.L2 + g.L3))),
        area=s.area,
        volume=_TWO_PI * s.moment,
    )


def sample_workspace(arm: Lynxmotion, n: int, rng: Any = None, return_q: bool = False) -> Float | WorkspaceSamples:
    """Positions of the end of the chain for ``n`` random joint vectors within the ranges.

    Parameters
    ----------
    n : int
        Number of samples, 0 <= n <= ``kin._check.MAX_SAMPLES`` (refused before any memory is
        touched above it).
    rng : int or numpy.random.Generator, optional
        Seed or generator, for reproducible clouds.
    return_q : bool
        Also return the joint samples.

    Returns
    -------
    points : ndarray, shape (n, 3)
        Positions (mm) in frame {0}.
    WorkspaceSamples
        ``(points, q)`` if ``return_q``: ``q`` of shape (n, 5) uniform in each range
        (theta5 in [-pi, pi] when unlimited).

    Examples
    --------
    >>> pts = Lynxmotion().sample_workspace(1000, rng=0)
    >>> pts.shape, bool(np.all(np.linalg.norm(pts - [0, 0, 100], axis=1) <= 750 + 1e-9))
    ((1000, 3), True)
    >>> Lynxmotion().sample_workspace(10**12)
    Traceback (most recent call last):
    ...
    ValueError: this call would need 1e+12 joint samples (n), above the limit of 1e+08 (kin._check.MAX_SAMPLES)
    """
    count = sample_budget(integer(n, "n", minimum=0), "joint samples (n)")
    generator = make_rng(rng)
    want_q = flag(return_q, "return_q")
    lim = np.array(arm.limits)
    lo = np.where(np.isfinite(lim[:, 0]), lim[:, 0], -np.pi)
    hi = np.where(np.isfinite(lim[:, 1]), lim[:, 1], np.pi)
    q = lo + (hi - lo) * generator.random((count, 5))
    pts = arm.fk(q)[:, :3]
    return WorkspaceSamples(pts, q) if want_q else pts


def workspace_section(arm: Lynxmotion, max_step: float = 0.01) -> WorkspaceSection:
    r"""The exact boundary of the workspace in the arm's vertical half-plane ``(r >= 0, z)``.

    With theta1, theta3 and theta4 turning fully, the end of the chain sweeps, for each
    shoulder angle, the annulus of radii :math:`|L_2 - L_3|` and :math:`L_2 + L_3` about the
    elbow; the elbow runs along an arc of radius :math:`L_1` about the shoulder as theta2
    runs over its range, and a point at ``-r`` is the point at ``+r`` with theta1 + pi. The
    boundary is therefore made of circular arcs: the envelopes (radii
    :math:`L_1 \pm (L_2 \pm L_3)` about the shoulder) and the annuli at the ends of the
    theta2 range. Only theta2 may be limited, to any interval. Each circle is cut where another
    crosses it and where an envelope touches an end annulus, and a piece is kept where the
    points either side of it differ in reach (``kin._section``); area and volume are exact to
    rounding, or to a relative 1e-8 of ``(L1 + L2 + L3)^2`` and ``^3`` for a section with a
    feature thinner than 1e-9 of that size.

    Parameters
    ----------
    max_step : float
        Largest angle between the points drawn along an arc (rad).

    Returns
    -------
    WorkspaceSection
        Arcs, axis segments, closed loops of points, the exact area (mm^2) and volume (mm^3).

    Raises
    ------
    ValueError
        If theta1, theta3 or theta4 is limited to less than a full turn.

    Examples
    --------
    >>> s = Lynxmotion().workspace_section()
    >>> [(a.centre, a.radius) for a in s.arcs]   # 750 mm about the shoulder, L2 + L3 about the elbow at theta2 = 0
    [((0.0, 100.0), 750.0), ((300.0, 100.0), 450.0)]
    >>> s.axis                                   # the base axis, from the top of the ball down
    (AxisSegment(start=850.0, stop=-235.41019662496848),)
    >>> round(s.volume / (4 / 3 * np.pi * 750**3), 4)   # fraction of the ball of radius L1 + L2 + L3
    0.8468
    """
    step = positive_scalar(max_step, "max_step", unit="rad")
    restricted = [k for k in (0, 2, 3) if not arm._full[k]]
    if restricted:
        k = restricted[0]
        lo, hi = np.degrees(arm.limits[k])
        raise ValueError(
            f"workspace_section needs full turns of theta1, theta3 and theta4 (only theta2 may be "
            f"limited); theta{k + 1} is limited to [{lo:g}, {hi:g}] deg"
        )
    if step < 1e-6:
        raise ValueError(f"max_step must be at least 1e-06 rad (a million points per radian), got {step:g}")
    return _workspace_section(arm._g, arm.limits[1], step)


def workspace_volume(arm: Lynxmotion) -> float:
    """The exact volume of the workspace of the end of the chain (mm^3).

    Pappus' theorem over :meth:`workspace_section`: :math:`2\\pi` times the first moment of
    the section about the base axis, integrated in closed form along its arcs.

    Returns
    -------
    float
        mm^3.

    Examples
    --------
    >>> f"{Lynxmotion().workspace_volume():.9e}"
    '1.496496135e+09'
    >>> a = Lynxmotion(L3=0.0)       # L1 = L2 = L: a quarter ball of radius 2L and half a torus-like cap
    >>> bool(np.isclose(a.workspace_volume(), 2 * np.pi * (8 / 3 + np.pi / 2) * 300.0**3, rtol=1e-14))
    True
    """
    return arm._section.volume


def within_limits(arm: Lynxmotion, q: ArrayLike) -> bool | NDArray[np.bool_]:
    """Whether joint vectors lie within the joint ranges.

    Angles are compared modulo 2 pi with a slack of :data:`ANGLE_TOL`: a servo angle of
    -30 deg is the same as 330 deg, so a range of 360 deg admits every angle and only
    theta2 in [0, pi] actually restricts the arm.

    Parameters
    ----------
    q : array_like, shape (5,) or (N, 5)
        Joint angles (rad).

    Returns
    -------
    bool or ndarray of bool, shape (N,)

    Examples
    --------
    >>> arm = Lynxmotion()
    >>> arm.within_limits([[0, 0.5, -1, 2, 0], [0, -0.3717, 0.7435, -0.3717, 0]])
    array([ True, False])
    """
    inside = _in_limits(arm, finite_array(q, "q", last=5, ndim=(1, 2)))
    return bool(inside) if inside.ndim == 0 else inside


def _in_limits(arm: Lynxmotion, q: Float) -> NDArray[np.bool_]:
    """:meth:`within_limits` for a checked array of shape (..., 5)."""
    return np.all(_joints_in_limits(arm, q), axis=-1)


def _joints_in_limits(arm: Lynxmotion, q: Float) -> NDArray[np.bool_]:
    """Joint by joint, whether each angle of a checked array (..., 5) lies in its range (shape (..., 5))."""
    lo = arm._lo
    a = lo + np.mod(q - lo, _TWO_PI)  # representative in [lo, lo + 2 pi)
    return (a <= arm._hi + ANGLE_TOL) | (a >= lo + _TWO_PI - ANGLE_TOL) | arm._full
