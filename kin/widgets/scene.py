"""What a panel sends the page: views made of layers of points (mm, s), and how they travel.

A :class:`Layer` is one polyline or set of markers with its style; a
:class:`View` is a 3-D view (turned and zoomed in the page) or a 2-D plot (a
plane with equal axes, or a time chart). Points travel as binary float64
buffers (ipywidgets sends ``memoryview`` values of a widget's state as
binary), so a large curve costs its bytes and no JSON text; NaN rows break a
polyline, as they do in matplotlib.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any, Literal

import numpy as np

__all__ = ["Layer", "Preview", "View", "floats"]


def buffer(a: np.ndarray) -> memoryview:
    """The bytes of a C-contiguous array, without a copy (ipywidgets sends them as a binary buffer)."""
    return memoryview(a.data).cast("B") if a.size else memoryview(b"")


def floats(points: Any, dim: int) -> np.ndarray:
    """``points`` as a C-contiguous float64 array of shape (n, dim) (an empty input gives (0, dim))."""
    a = np.ascontiguousarray(points, dtype=np.float64)
    return a.reshape(-1, dim)


@dataclass
class Layer:
    """One thing drawn: a polyline (``kind="line"``) or markers at points (``kind="points"``).

    Attributes
    ----------
    name : str
        How the panel, its tests and the page find it.
    points : ndarray, shape (n, 2) or (n, 3)
        In the view's units (mm, or s and mm on a time chart); a NaN row breaks a line.
    label : str or None
        Its legend entry (None: not in the legend).
    marker : float
        Radius of a marker at every point (px); 0 for none. ``symbol`` is ``"o"``, ``"s"`` or ``"x"``.
    """

    name: str
    points: np.ndarray
    colour: str = "#444444"
    width: float = 1.5
    kind: Literal["line", "points"] = "line"
    dash: tuple[float, ...] = ()
    alpha: float = 1.0
    marker: float = 0.0
    symbol: Literal["o", "s", "x"] = "o"
    label: str | None = None
    visible: bool = True

    def state(self, dim: int) -> dict[str, Any]:
        """The layer as the page reads it (points as a binary buffer)."""
        pts = floats(self.points, dim)
        return {
            "name": self.name,
            "kind": self.kind,
            "pts": buffer(pts),
            "colour": self.colour,
            "width": self.width,
            "dash": list(self.dash),
            "alpha": self.alpha,
            "marker": self.marker,
            "symbol": self.symbol,
            "label": self.label,
            "visible": self.visible,
        }

    def faded(self, alpha: float) -> Layer:
        """The same layer drawn at most this opaque (a pose that is no longer valid)."""
        return replace(self, alpha=min(self.alpha, alpha))


@dataclass
class View:
    """A 3-D view (``kind="3d"``, with ``box``) or a 2-D plot (``kind="2d"``, with ``xlim`` and ``ylim``).

    Attributes
    ----------
    box : tuple of 6 floats
        ``(x0, x1, y0, y1, z0, z1)`` of a 3-D view (mm).
    camera : tuple of 2 floats
        First elevation and azimuth of a 3-D view (deg), what reset returns to.
    equal : bool
        A 2-D plot with one unit as long across as up (a plane in mm).
    """

    kind: Literal["3d", "2d"]
    layers: list[Layer]
    width: int = 540
    height: int = 500
    title: str = ""
    box: tuple[float, ...] = ()
    camera: tuple[float, float] = (25.0, -55.0)
    axes: tuple[str, str, str] = ("x [mm]", "y [mm]", "z [mm]")
    xlim: tuple[float, float] = (0.0, 1.0)
    ylim: tuple[float, float] = (0.0, 1.0)
    xlabel: str = ""
    ylabel: str = ""
    equal: bool = False

    @property
    def dim(self) -> int:
        """Coordinates per point: 3 in a 3-D view, 2 in a plot."""
        return 3 if self.kind == "3d" else 2

    def state(self) -> dict[str, Any]:
        """The view as the page reads it."""
        base: dict[str, Any] = {"kind": self.kind, "width": self.width, "height": self.height, "title": self.title}
        base["layers"] = [layer.state(self.dim) for layer in self.layers]
        if self.kind == "3d":
            return base | {"box": list(self.box), "camera": list(self.camera), "axes": list(self.axes)}
        return base | {
            "xlim": list(self.xlim),
            "ylim": list(self.ylim),
            "xlabel": self.xlabel,
            "ylabel": self.ylabel,
            "equal": self.equal,
        }


@dataclass
class Preview:
    """What the page may draw at once, before the kernel answers (see ``panel.js``).

    ``kind="fk"``: the arm's chain from the FK printed by sympy (``sliders`` are theta1..theta5 in degrees, ``dims``
    are ``d1, L1, L2, L3``); ``kind="legs"``: the 3-RRR legs from the IK printed by sympy (``sliders`` are x, y
    (mm) and alpha (deg), ``mode`` the working mode's control, ``dims`` the robot's numbers of
    :func:`kin.parallel.symbolic.geometry_values`; ``layer`` is the layer the page draws them in for certain, the
    others follow); ``kind="ik"``: the arm reaching the target, from the IK composed with the FK, printed by sympy
    (``sliders`` are x, y, z (mm), psi and mu (deg); ``shoulder`` and ``elbow`` the branch's controls, ``signs``
    the sign of sin(theta3) of each branch, ``dims`` ``d1, L1, L2, L3, L1 + L2, |L1 - L2|`` and the reach
    tolerance; layer ``chain``, the ``frames`` and the ``layer`` of the target are drawn);
    ``kind="linear"``: each of ``terms`` ``(layer, slider, row)`` adds (the slider's value less its
    value in ``at``) times ``rows[row]`` to the second coordinate of the layer's points as the kernel sent them
    (curves linear in the sliders: a min-snap trajectory's in its waypoints, for fixed durations), while every
    other value in ``at`` is unchanged; ``kind="samples"``: layer ``name`` -> ``count`` points per sample at each of
    ``times``, sent once per ``key`` (the panel's ``samples`` trait), not with every answer; ``kind="sphere"``:
    layer ``layer`` is ``unit`` scaled by the radius slider about the centre sliders.
    """

    kind: Literal["fk", "ik", "legs", "linear", "samples", "sphere"]
    sliders: tuple[str, ...] = ()
    dims: tuple[float, ...] = ()
    chain: str = "arm"
    frames: tuple[str, ...] = ()
    frame_size: float = 60.0
    times: np.ndarray | None = None
    samples: dict[str, np.ndarray] = field(default_factory=dict)
    layer: str = ""
    unit: np.ndarray | None = None
    fade: tuple[str, ...] = ()
    key: str = ""
    mode: str = ""
    branch: tuple[str, str] = ("shoulder", "elbow")
    signs: dict[str, float] = field(default_factory=dict)
    terms: tuple[tuple[str, str, int], ...] = ()
    rows: tuple[np.ndarray, ...] = ()
    at: dict[str, Any] = field(default_factory=dict)

    def state(self) -> dict[str, Any]:
        """The preview as the page reads it."""
        if self.kind in ("fk", "ik"):  # both draw the arm's chain from the printed FK
            arm = {
                "kind": self.kind,
                "sliders": list(self.sliders),
                "dims": list(self.dims),
                "chain": self.chain,
                "frames": list(self.frames),
                "frame_size": self.frame_size,
            }
            if self.kind == "fk":
                return {**arm, "degrees": True}
            return {
                **arm,
                "degrees": [name in ("psi", "mu") for name in self.sliders],
                "shoulder": self.branch[0],
                "elbow": self.branch[1],
                "signs": dict(self.signs),
                "target": self.layer,
                "layer": self.chain,
            }
        if self.kind == "legs":
            return {
                "kind": "legs",
                "sliders": list(self.sliders),
                "degrees": [name == "alpha" for name in self.sliders],
                "mode": self.mode,
                "dims": list(self.dims),
                "layer": self.layer,
            }
        if self.kind == "linear":
            return {
                "kind": "linear",
                "terms": [list(t) for t in self.terms],
                "rows": [buffer(floats(r, 1)) for r in self.rows],
                "at": dict(self.at),
                "layer": self.layer,
            }
        if self.kind == "samples":
            return {"kind": "samples", "slider": self.sliders[0], "key": self.key}
        unit = floats(self.unit if self.unit is not None else [], 3)  # a sphere
        return {
            "kind": "sphere",
            "sliders": list(self.sliders),
            "layer": self.layer,
            "unit": buffer(unit),
            "fade": list(self.fade),
        }

    def samples_state(self) -> dict[str, Any]:
        """The samples of a ``kind="samples"`` preview, as the page reads them (sent when ``key`` changes)."""
        times = floats(self.times if self.times is not None else [], 1)
        layers = {name: {"pts": buffer(floats(p, 3)), "count": int(p.shape[1])} for name, p in self.samples.items()}
        return {"key": self.key, "times": buffer(times), "layers": layers}
