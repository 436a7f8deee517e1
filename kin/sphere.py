"""A sphere obstacle and what a plan round it keeps: :class:`Sphere`, :func:`sphere_clearance`, the report.

Both :mod:`kin.obstacles` (which plans round the sphere) and :mod:`kin.trajectory` (whose :class:`Trajectory`
carries the report) import them from here, so neither imports the other.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._check import finite_array, finite_scalar, positive_scalar

__all__ = ["ClearanceReport", "Sphere", "sphere_clearance"]


def _distances(points: NDArray[np.float64], centre: NDArray[np.float64]) -> NDArray[np.float64]:
    """Euclidean distances from points (..., 3) to a centre (3,), without overflow (hypot)."""
    with np.errstate(over="ignore", invalid="ignore"):
        d = points - centre
        out = np.hypot(np.hypot(d[..., 0], d[..., 1]), d[..., 2])
    if not np.all(np.isfinite(out)):
        raise ValueError("the points and the centre are too far apart for floating point")
    return out


class Sphere:
    """A spherical obstacle: ``centre`` (mm), shape (3,), and ``radius`` (mm), > 0.

    Iterating gives ``(centre, radius)``, so ``Sphere`` unpacks like the pair it replaces.

    Parameters
    ----------
    centre : array_like, shape (3,)
        (mm)
    radius : float
        (mm), > 0.

    Examples
    --------
    >>> ball = Sphere([500, 125, 100], 50.0)
    >>> centre, radius = ball
    >>> centre.tolist(), radius, float(ball.clearance([500, 250, 100]))
    ([500.0, 125.0, 100.0], 50.0, 75.0)
    """

    __slots__ = ("centre", "radius")

    def __init__(self, centre: ArrayLike, radius: float) -> None:
        c = finite_array(centre, "centre", last=3, ndim=(1,)).copy()
        c.flags.writeable = False
        self.centre: NDArray[np.float64] = c
        self.radius: float = positive_scalar(radius, "radius", unit="mm")

    def __iter__(self) -> Iterator[Any]:
        return iter((self.centre, self.radius))

    def __repr__(self) -> str:
        return f"Sphere(centre={self.centre.tolist()}, radius={self.radius:g})"

    def clearance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Distance from points (..., 3) to the surface (mm); negative inside. See :func:`sphere_clearance`.

        Examples
        --------
        >>> Sphere([0, 0, 0], 2.0).clearance([[0, 3, 4], [1, 0, 0]]).tolist()
        [3.0, -1.0]
        """
        return sphere_clearance(points, self.centre, self.radius)


@dataclass(frozen=True, eq=False)
class ClearanceReport:
    """What a plan round a sphere keeps (all in mm; clearance is the distance from the sphere's surface).

    Attributes
    ----------
    sphere : Sphere
        The obstacle.
    required : float
        ``min(D, start clearance, goal clearance)``: what the plan had to keep.
    min_end, min_link : float
        Smallest clearance of the end effector and of any link, over every sample.
    end : ndarray, shape (N,)
        End-effector clearance per sample.
    links : ndarray, shape (N, 4)
        Clearance of base column, upper arm, forearm and wrist per sample.
    waypoints : ndarray, shape (W, 3)
        Start, the points where the path's pieces meet (the tangent points of a detour), goal.
    start, goal : float
        Clearance of the start and of the goal.

    Examples
    --------
    >>> r = ClearanceReport(Sphere([0, 0, 0], 1.0), 2.0, 2.5, 3.0, [2.5, 3.0], [[3, 3, 3, 3]] * 2,
    ...                     [[3, 0, 0], [4, 0, 0]], 2.0, 3.0)
    >>> r.min_end, r.links.shape
    (2.5, (2, 4))
    """

    sphere: Sphere
    required: float
    min_end: float
    min_link: float
    end: NDArray[np.float64]
    links: NDArray[np.float64]
    waypoints: NDArray[np.float64]
    start: float
    goal: float

    def __post_init__(self) -> None:
        if not isinstance(self.sphere, Sphere):
            raise ValueError(f"sphere must be a kin.obstacles.Sphere, got {self.sphere!r:.40}")
        for name in ("required", "min_end", "min_link", "start", "goal"):
            object.__setattr__(self, name, finite_scalar(getattr(self, name), name, unit="mm"))
        end = finite_array(self.end, "end", ndim=(1,))
        links = finite_array(self.links, "links", last=4, ndim=(2,))
        if len(end) == 0 or len(links) != len(end):
            raise ValueError(
                f"end and links must have the same number of samples (>= 1), got {len(end)} and {len(links)}"
            )
        object.__setattr__(self, "end", end)
        object.__setattr__(self, "links", links)
        object.__setattr__(self, "waypoints", finite_array(self.waypoints, "waypoints", last=3, ndim=(2,)))


def sphere_clearance(points: ArrayLike, centre: ArrayLike, radius: float) -> NDArray[np.float64]:
    """Distance from points to the surface of a sphere (mm); negative inside.

    Parameters
    ----------
    points : array_like, shape (..., 3)
        Positions (mm).
    centre : array_like, shape (3,)
        Centre of the sphere (mm).
    radius : float
        Its radius (mm), > 0.

    Returns
    -------
    ndarray, shape (...)

    Examples
    --------
    >>> sphere_clearance([[0, 0, 3], [0, 0, 0]], [0, 0, 0], 1.0).tolist()
    [2.0, -1.0]
    """
    pts = finite_array(points, "points", last=3)
    c = finite_array(centre, "centre", last=3, ndim=(1,))
    return _distances(pts, c) - positive_scalar(radius, "radius", unit="mm")
