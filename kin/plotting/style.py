"""What every figure of kin shares: the frame axes' colours, the legend size, a 3-D line."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

from mpl_toolkits.mplot3d.art3d import Line3D
from mpl_toolkits.mplot3d.axes3d import Axes3D

if TYPE_CHECKING:  # the drawings only read attributes of these; the maths modules never import this one
    pass


__all__ = ["LEGEND_PT", "line3d"]


_AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z of each joint frame


LEGEND_PT = 9.0  # legends and axis labels are at least this size (pt); tick labels one point smaller


def line3d(ax: Axes3D, *args: Any, **kwargs: Any) -> Line3D:
    """``ax.plot(x, y, z, ...)`` for one line, typed as the ``Line3D`` it is."""
    return cast(Line3D, ax.plot(*args, **kwargs)[0])
