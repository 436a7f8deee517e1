"""A panel's views as a static SVG picture: what a page without a kernel or a widget manager shows.

Drawn from the same :class:`~kin.widgets.scene.View` geometry as the page, with
the page's projection (``js/src/views.js``: an orthographic camera at the
view's first elevation and azimuth), so the picture in ``make html`` or a plain
notebook viewer is the panel's last state.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .scene import Layer, View

__all__ = ["scene_svg", "svg_image"]

Project = Callable[[np.ndarray], np.ndarray]


def _ticks(lo: float, hi: float, n: int = 5) -> np.ndarray:
    """Nice tick positions covering [lo, hi], as the page places them."""
    if not hi > lo:
        return np.array([lo])
    raw = (hi - lo) / n
    mag = 10.0 ** np.floor(np.log10(raw))
    step = next((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), raw)
    return np.arange(np.ceil(lo / step - 1e-9), np.floor(hi / step + 1e-9) + 1) * step


def _projector3d(view: View) -> Project:
    b = np.asarray(view.box, float)
    centre = (b[0::2] + b[1::2]) / 2
    half = np.linalg.norm(b[1::2] - b[0::2]) / 2
    scale = 0.62 * min(view.width, view.height - 16) / half  # as views.js
    elev, azim = np.radians(view.camera)
    ca, sa, ce, se = np.cos(azim), np.sin(azim), np.cos(elev), np.sin(elev)
    ox, oy = view.width / 2, 16 + (view.height - 16) / 2

    def to(p: np.ndarray) -> np.ndarray:
        x, y, z = (p - centre).T
        u, v = -sa * x + ca * y, -se * ca * x - se * sa * y + ce * z
        return np.column_stack([ox + scale * u, oy - scale * v])

    return to


def _path(xy: np.ndarray) -> str:
    """An SVG path through the rows of ``xy``; rows with NaN break it."""
    parts, pen = [], "M"
    for x, y in xy:
        if not (np.isfinite(x) and np.isfinite(y)):
            pen = "M"
            continue
        parts.append(f"{pen}{x:.1f} {y:.1f}")
        pen = "L"
    return " ".join(parts)


def _layer(xy: np.ndarray, layer: Layer) -> str:
    style = f'stroke="{layer.colour}" stroke-width="{layer.width}" opacity="{layer.alpha}"'
    dash = f' stroke-dasharray="{" ".join(map(str, layer.dash))}"' if layer.dash else ""
    out = [f'<path d="{_path(xy)}" fill="none" {style}{dash}/>'] if layer.kind == "line" else []
    if layer.marker > 0:
        ok = xy[np.isfinite(xy).all(axis=1)]
        out += [f'<circle cx="{x:.1f}" cy="{y:.1f}" r="{layer.marker}" fill="{layer.colour}"/>' for x, y in ok]
    return "".join(out)


def _text(x: float, y: float, text: str, size: int = 11, colour: str = "#333") -> str:
    return f'<text x="{x:.1f}" y="{y:.1f}" font-size="{size}" fill="{colour}">{html.escape(text)}</text>'


def _legend(layers: Sequence[Layer], x: float, y: float) -> str:
    out = []
    for layer in (la for la in layers if la.label and la.visible and len(la.points)):
        out.append(f'<path d="M{x} {y} L{x + 22} {y}" stroke="{layer.colour}" stroke-width="2"/>')
        out.append(_text(x + 28, y + 4, layer.label or ""))
        y += 15
    return "".join(out)


def _view3d(view: View) -> str:
    to = _projector3d(view)
    b = view.box
    corners = np.array([[x, y, z] for x in b[0:2] for y in b[2:4] for z in b[4:6]])
    edges = [(i, j) for i in range(8) for j in range(i + 1, 8) if (corners[i] != corners[j]).sum() == 1]
    out = [f'<path d="{_path(to(corners[[i, j]]))}" stroke="#e3e3e3" fill="none"/>' for i, j in edges]
    for x in _ticks(b[0], b[1], 4):
        u, v = to(np.array([[x, b[2], b[4]]]))[0]
        out.append(_text(u - 8, v + 12, f"{x:g}", 10, "#666"))
    for z in _ticks(b[4], b[5], 4):
        u, v = to(np.array([[b[0], b[3], z]]))[0]
        out.append(_text(u - 30, v + 4, f"{z:g}", 10, "#666"))
    for name, p in zip(
        view.axes,
        (
            [(b[0] + b[1]) / 2, b[2] - 0.12 * (b[3] - b[2]), b[4]],
            [b[1] + 0.12 * (b[1] - b[0]), (b[2] + b[3]) / 2, b[4]],
            [b[0], b[3], b[5] + 0.05 * (b[5] - b[4])],
        ),
    ):
        u, v = to(np.array([p]))[0]
        out.append(_text(u, v, name, 12))
    out += [_layer(to(np.asarray(la.points, float).reshape(-1, 3)), la) for la in view.layers if la.visible]
    return "".join(out)


def _view2d(view: View) -> str:
    left, right, top, bottom = 58, 10, 20 if view.title else 8, 36 if view.xlabel else 18
    (x0, x1), (y0, y1) = view.xlim, view.ylim
    w, h = view.width - left - right, view.height - top - bottom
    if view.equal:  # one unit as long across as up, as the page does it
        sx, sy = w / (x1 - x0), h / (y1 - y0)
        if sx > sy:
            c, r = (x0 + x1) / 2, w / sy / 2
            x0, x1 = c - r, c + r
        else:
            c, r = (y0 + y1) / 2, h / sx / 2
            y0, y1 = c - r, c + r

    def to(p: Any) -> np.ndarray:
        p = np.asarray(p, float).reshape(-1, 2)
        return np.column_stack([left + (p[:, 0] - x0) / (x1 - x0) * w, top + h - (p[:, 1] - y0) / (y1 - y0) * h])

    out = [f'<rect x="{left}" y="{top}" width="{w}" height="{h}" fill="none" stroke="#999"/>']
    out += [_text(to([[x, y0]])[0, 0] - 10, top + h + 13, f"{x:g}", 10, "#666") for x in _ticks(x0, x1)]
    out += [_text(24, to([[x0, y]])[0, 1] + 4, f"{y:g}", 10, "#666") for y in _ticks(y0, y1, 4)]
    out += [_layer(to(la.points), la) for la in view.layers if la.visible]
    out.append(_text(left + w / 2 - 20, view.height - 6, view.xlabel, 12))
    yl = top + h / 2
    out.append(
        f'<text transform="translate(12 {yl:.0f}) rotate(-90)" font-size="11" text-anchor="middle">'
        f"{html.escape(view.ylabel)}</text>"
    )
    return "".join(out)


def scene_svg(views: Sequence[View]) -> str:
    """The views stacked top to bottom as one ``<svg>`` element (px; the geometry in its own units).

    Examples
    --------
    >>> from kin.widgets.scene import Layer, View
    >>> view = View("2d", [Layer("line", np.array([[0.0, 0.0], [1.0, 1.0]]), label="a line")], xlabel="x [mm]")
    >>> svg = scene_svg([view])
    >>> svg.startswith("<svg") and "a line" in svg and "x [mm]" in svg
    True
    """
    parts, y = [], 0
    for view in views:
        body = _view3d(view) if view.kind == "3d" else _view2d(view)
        legend = _legend(view.layers, 8 if view.kind == "3d" else 66, 30)
        title = _text(8, 12, view.title, 12) if view.title else ""
        parts.append(f'<g transform="translate(0 {y})"><rect width="{view.width}" height="{view.height}" fill="#fff"/>')
        parts.append(f"{body}{legend}{title}</g>")
        y += view.height + 4
    width = max((v.width for v in views), default=0)
    return (
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{max(y - 4, 0)}" '
        f'font-family="sans-serif">{"".join(parts)}</svg>'
    )


def svg_image(svg: str) -> str:
    """An ``<img>`` element showing ``svg`` from a data URL.

    JupyterLab's sanitizer removes an inline ``<svg>`` from the HTML of an untrusted notebook (a fresh clone)
    and keeps an image, so the static picture travels as one.

    Examples
    --------
    >>> svg_image("<svg/>")
    '<img alt="the panel as a picture" src="data:image/svg+xml;base64,PHN2Zy8+">'
    """
    data = base64.b64encode(svg.encode()).decode("ascii")
    return f'<img alt="the panel as a picture" src="data:image/svg+xml;base64,{data}">'
