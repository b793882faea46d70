"""Convenience functions: a design to a scene or a numpy image in one call (notebooks, CLI)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import moderngl
import numpy as np

from freeform.render.interlace import (
    BandLayer,
    BandStyle,
    Crossings,
    Faces,
    FillLayer,
    band_geometry,
)
from freeform.render.offscreen import render
from freeform.render.palettes import DEFAULT_PALETTE, Palette
from freeform.render.palettes import palette as get_palette
from freeform.render.scene import Background, Color, LineLayer, LineStyle, Scene
from freeform.render.strokes import Polylines, StrokeGeometry, polyline_strokes, segment_strokes
from freeform.render.view import View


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


def _median_segment_length(strands: Polylines) -> float:
    g = polyline_strokes(strands)
    if g.count == 0:
        return 1.0
    length = np.hypot(*(g.p1 - g.p0).T)
    return float(np.median(length)) or 1.0


def design_scene(
    style: Literal["lines", "filled", "interlaced"] = "lines",
    *,
    segments: np.ndarray | None = None,
    strands: Polylines | None = None,
    crossings: Crossings | None = None,
    faces: Faces | None = None,
    palette: Palette | str = DEFAULT_PALETTE,
    line_width_px: float = 2.0,
    band_half_width: float | None = None,
    band_gap: float | None = None,
    band_outline: float | None = None,
    gap_fill: Literal["under", "outline"] = "under",
    color_faces_by: Literal["parity", "kind"] = "kind",
    per_strand_colors: bool = False,
    bounds: tuple[float, float, float, float] | None = None,
) -> Scene:
    """The scene for one of the command line's ``--style`` values.

    - ``lines``: the strands (mitred joints) or, without strands, the segments, in the
      palette's line colour, ``line_width_px`` wide;
    - ``filled``: the faces coloured by kind or parity, with the lines on top;
    - ``interlaced``: the faces (if given) under interlaced bands (strands and crossings).

    Band sizes are world units; by default they follow the strands' median segment length ℓ:
    half-width 0.12 ℓ, gap 0.032 ℓ, outline 0.024 ℓ (the classic tools' w = 0.03, gap = 0.008
    for a tile edge of 1, where segments are about a quarter of the edge).
    """
    pal = get_palette(palette) if isinstance(palette, str) else palette
    layers: list = []
    if style in ("filled", "interlaced") and faces is not None:
        layers.append(FillLayer.from_palette(faces, pal, by=color_faces_by))
    elif style == "filled":
        raise ValueError("the 'filled' style needs faces")
    if style in ("lines", "filled"):
        if strands is None and segments is None:
            raise ValueError(f"the {style!r} style needs strands or segments")
        geo = line_geometry(None, strands) if strands is not None else line_geometry(segments)
        layers.append(LineLayer(geo, LineStyle(line_width_px, "px", pal.line, "round")))
    elif style == "interlaced":
        if strands is None:
            raise ValueError("the 'interlaced' style needs strands (and crossings)")
        ell = _median_segment_length(strands)
        band = BandStyle.from_palette(
            pal,
            half_width=band_half_width if band_half_width is not None else 0.12 * ell,
            gap=band_gap if band_gap is not None else 0.032 * ell,
            outline=band_outline if band_outline is not None else 0.024 * ell,
            per_strand=per_strand_colors,
            gap_fill=gap_fill,
        )
        layers.append(BandLayer(band_geometry(strands, crossings, band), band))
    else:
        raise ValueError(f"style must be 'lines', 'filled' or 'interlaced', not {style!r}")
    return Scene(tuple(layers), Background(pal.background), bounds)
