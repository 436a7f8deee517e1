"""The workspace of the 3-RRR robot at a fixed orientation: an intersection of annuli, its area and boundary."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .. import _annulus
from .._check import finite_array, finite_scalar, positive_scalar, sample_budget
from .model import PHI, Float

if TYPE_CHECKING:
    from .robot import Planar3RRR


def _annuli(robot: Planar3RRR, alpha: Float) -> tuple[Float, Float, Float]:
    """Centres (A, 3, 2), inner and outer radii (3,) of the three annuli, in units of S_A + L."""
    unit = robot.SA + robot.L
    ang = alpha[:, None] + PHI
    centres = (robot._base - robot.r * np.stack([np.cos(ang), np.sin(ang)], axis=-1)) / unit
    return centres, np.full(3, abs(robot.SA - robot.L) / unit), np.ones(3)


def workspace_area(robot: Planar3RRR, alpha: ArrayLike) -> float | Float:
    """Exact area of the constant-orientation workspace (mm^2), vectorised over ``alpha``.

    For a fixed orientation, leg i confines the centre C to an annulus of radii ``|S_A - L|``
    and ``S_A + L`` about ``B_i - r (cos(alpha + phi_i), sin(alpha + phi_i))``; the workspace
    (the report's Fig. 14) is the intersection of the three. Its boundary is made of circular
    arcs (:func:`kin._annulus.annuli_boundary`) and its area is Green's integral over them in
    closed form: no grid and no polygon, exact to rounding.

    Parameters
    ----------
    alpha : float or array_like, shape (...)
        Platform orientation(s) (rad).

    Returns
    -------
    float or ndarray, shape (...)
        Area in mm^2; 0 where the annuli have no common point.

    Examples
    --------
    >>> robot = Planar3RRR(SA=170.0, L=130.0, R=290.0, r=290.0)  # platform = base: three concentric annuli
    >>> bool(np.isclose(robot.workspace_area(0.0), np.pi * (300.0**2 - 40.0**2)))
    True
    """
    a = finite_array(alpha, "alpha")
    sample_budget(a.size, "orientations (the size of alpha)")
    flat = a.ravel()
    chunk = 4096  # orientations per block: bounded memory for any size
    area = (
        np.concatenate(
            [
                _annulus.green_area(_annulus.annuli_boundary(*_annuli(robot, flat[lo : lo + chunk])))
                for lo in range(0, max(flat.size, 1), chunk)
            ]
        )
        * (robot.SA + robot.L) ** 2
    )
    return float(area[0]) if a.ndim == 0 else area.reshape(a.shape)


def workspace_boundary(robot: Planar3RRR, alpha: float, points_per_radian: float = 40.0) -> list[Float]:
    """The boundary of the constant-orientation workspace as closed polygons, for plotting.

    The exact arcs of :meth:`workspace_area`, sampled. Outer boundaries run counter-clockwise,
    holes clockwise (the shoelace sum over all loops is the area). Appendix G instead keeps the grid
    points whose angles are real (:func:`kin.report.appendix_g_points`).

    Parameters
    ----------
    alpha : float
        Platform orientation (rad).
    points_per_radian : float
        Sampling density of the arcs (every arc keeps its two end points); the total is
        limited to :data:`kin._check.MAX_SAMPLES` points.

    Returns
    -------
    list of ndarray, each shape (n, 2)
        Closed loops (first point repeated at the end), mm. Empty if the workspace is empty.

    Examples
    --------
    >>> (loop,) = Planar3RRR().workspace_boundary(0.0)
    >>> bool(np.all(loop[0] == loop[-1])), round(float(loop[:, 1].max()), 1)
    (True, 161.1)
    """
    a = finite_scalar(alpha, "alpha", unit="rad")
    density = positive_scalar(points_per_radian, "points_per_radian", unit="points per rad")
    arcs = _annulus.annuli_boundary(*_annuli(robot, np.array([a])))
    span = float(_annulus.total_angle(arcs)[0])
    sample_budget(
        span * density + 2 * int(arcs.keep.sum()),
        f"boundary points (points_per_radian = {density:g} over {span:.3g} rad of arcs)",
    )
    one = _annulus.Arcs(arcs.centres[0], arcs.radii[0], arcs.start[0], arcs.end[0], arcs.sides, arcs.keep[0])
    unit = robot.SA + robot.L
    pieces = [p * unit for p in _annulus.sample_arcs(one, density)]
    return _annulus.chain_loops(pieces, _annulus.CHAIN_TOL * unit)
