"""Explicit geometry in one call: segments and polylines to stroke geometry or a numpy image
(notebooks, tests). Designs are drawn through ``render.scene.compose`` instead."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import moderngl
import numpy as np

from freeform.render.gl.offscreen import render
from freeform.render.plane.strokes import (
    Polylines,
    StrokeGeometry,
    polyline_strokes,
    segment_strokes,
)
from freeform.render.scene.records import Background, Color, LineLayer, LineStyle, Scene
from freeform.render.scene.view import View


def line_geometry(
    segments: np.ndarray | None = None,
    polylines: Polylines | Sequence[np.ndarray] | None = None,
    closed: bool | Sequence[bool] = False,
    miter_limit: float = 4.0,
) -> StrokeGeometry:
    """Stroke instances for lone segments ``(N, 4)`` and/or polylines (mitred joints).

    polylines : a ``Polylines`` (CSR: ``strand_ptr``, ``strand_points``, ``closed``) or a list
                of ``(m, 2)`` arrays with ``closed`` one flag or one per polyline.
    """
    parts = []
    if segments is not None:
        parts.append(segment_strokes(segments))
    if polylines is not None:
        if not isinstance(polylines, Polylines):
            polylines = Polylines.from_list(polylines, closed)
        parts.append(polyline_strokes(polylines, miter_limit))
    if not parts:
        return segment_strokes(np.zeros((0, 4)))
    if len(parts) == 1:
        return parts[0]
    fields = ("p0", "p1", "n0", "n1", "join", "line", "k0")
    return StrokeGeometry(*(np.concatenate([getattr(p, f) for p in parts]) for f in fields))


def render_lines(
    segments: np.ndarray | None = None,
    *,
    polylines: Polylines | Sequence[np.ndarray] | None = None,
    closed: bool | Sequence[bool] = False,
    size: tuple[int, int] = (1024, 1024),
    width_px: float | None = 2.0,
    width_world: float | None = None,
    color: Color = "#202020",
    background: Color = "#ffffff",
    margin: float = 0.05,
    bounds: tuple[float, float, float, float] | None = None,
    view: View | None = None,
    cap: Literal["butt", "round", "square"] = "round",
    miter_limit: float = 4.0,
    tile: int | None = None,
    samples: int | None = None,
    ctx: moderngl.Context | None = None,
) -> np.ndarray:
    """Draw segments and/or polylines as anti-aliased lines; returns ``(H, W, 4) uint8``.

    segments : (N, 4) float64 world segments ``[x0, y0, x1, y1]`` (``design.segments``)
    polylines, closed : strands (see ``line_geometry``); their joints are mitred
    size : (W, H) pixels; width_px / width_world : line width in pixels or world units
    (give ``width_world`` to override ``width_px``); bounds : world rectangle to fit (default:
    the lines' bounds) with ``margin`` (fraction of the smaller side) on every side, or an
    explicit ``view``. Row 0 of the result is the top of the image; y is up in the world.
    """
    if width_world is not None:
        style = LineStyle(width_world, "world", color, cap, miter_limit)
    elif width_px is not None:
        style = LineStyle(width_px, "px", color, cap, miter_limit)
    else:
        raise ValueError("give width_px or width_world")
    geometry = line_geometry(segments, polylines, closed, miter_limit)
    scene = Scene((LineLayer(geometry, style),), Background(background), bounds)
    return render(scene, size, view=view, margin=margin, tile=tile, samples=samples, ctx=ctx)
