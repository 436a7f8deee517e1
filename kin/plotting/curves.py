"""A piecewise polynomial against time, a colour per segment (the report's Fig. 15)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.lines import Line2D

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    from ..ppoly import PiecewisePolynomial


__all__ = ["segments_view"]


# ============================================================================ Part III figures
def segments_view(
    ax: Axes, spline: PiecewisePolynomial, dimension: int = 0, *, label: str = "x", unit: str = "mm", n: int = 60
) -> list[Line2D]:
    """One axis of a piecewise polynomial, each segment in its own colour, its breaks marked (the report's Fig. 15).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    spline : kin.ppoly.PiecewisePolynomial
        Any piecewise polynomial (a :class:`kin.minsnap.MinSnapTrajectory` too).
    dimension : int
        Which coordinate to draw.
    label, unit : str
        The coordinate's name and unit, for the axis label.
    n : int
        Points drawn per segment.

    Returns
    -------
    list of Line2D
        One line per segment, ``p_0 .. p_{M-1}``.

    Examples
    --------
    >>> import matplotlib.figure
    >>> from kin.ppoly import PiecewisePolynomial
    >>> ax = matplotlib.figure.Figure().add_subplot()
    >>> lines = segments_view(ax, PiecewisePolynomial([[[0.0], [1.0]], [[1.0], [-0.5]]], [1.0, 2.0]))
    >>> [line.get_label() for line in lines], float(lines[1].get_xdata()[-1])
    (['$p_{0}(t)$', '$p_{1}(t)$'], 3.0)
    """
    breaks = np.asarray(spline.breaks, dtype=float)
    lines: list[Line2D] = []
    for k, (t0, t1) in enumerate(zip(breaks[:-1], breaks[1:])):
        t = np.linspace(t0, t1, n)
        y = spline(t)[:, dimension]
        (line,) = ax.plot(t, y, lw=2, label=f"$p_{{{k}}}(t)$")
        lines.append(line)
    for tb in breaks:
        ax.axvline(tb, color="0.6", lw=0.8, ls="--", zorder=0)
    knots = spline(breaks)[:, dimension]
    ax.plot(breaks, knots, "ko", ms=4, label="waypoints")
    ax.set_xticks(breaks, [f"$t_{{{k}}}$\n{tb:.3g} s" for k, tb in enumerate(breaks)])
    ax.set_xlabel("time t")
    ax.set_ylabel(f"{label} [{unit}]")
    return lines
