"""GPU rendering of freeform designs with moderngl (headless through EGL, or in the viewer).

Layers of this package, from the bottom:

- ``context``: the one place GL contexts are created (``headless_context``, ``window_context``);
- ``shaders``: the cached loader of ``freeform/shaders`` (includes, ``#define`` variants);
- ``view``: world → pixel transforms and tiles; ``strokes``: segments/polylines → instances;
- ``scene``: layers and styles as plain data; ``gpu``: ``Renderer`` and ``Target``;
- ``offscreen``: tiled, streamed renders to numpy and PNG; ``png``: the PNG writer;
- ``runs``: straight runs of strands (merged once per structure, joints and cuts as point ids);
- ``pattern``: the pattern layer the designs are drawn with (``freeform.draw``): faces, lines or
  interlaced bands from one point table per frame, straight onto the target;
- ``vector``: the same shapes as vector geometry, for SVG;
- ``interlace``: interlaced bands and filled faces from explicit geometry (``design_scene``);
  ``palettes``: the built-in colour schemes;
- ``api``: ``render_lines``, ``design_scene``; ``bench``: frame-rate measurements.

Importing this package creates no GL context.
"""

from freeform.render.api import line_geometry, render_lines
from freeform.render.context import headless_context, window_context
from freeform.render.errors import RenderError, ShaderError
from freeform.render.interlace import (
    BandLayer,
    BandStyle,
    Crossings,
    Faces,
    FillLayer,
    band_geometry,
    triangulate_faces,
)
from freeform.render.offscreen import iter_bands, render, render_png
from freeform.render.palettes import PALETTES, Palette, palette
from freeform.render.faces import FaceFill
from freeform.render.pattern import PatternLayer, StrokeStyle, pattern_layer
from freeform.render.png import read_png, write_png
from freeform.render.runs import Runs, StrandNet, build_runs
from freeform.render.scene import Background, LineLayer, LineStyle, Scene
from freeform.render.strokes import Polylines, polyline_strokes, segment_strokes
from freeform.render.view import Tile, View, fit_view

__all__ = [
    "Background",
    "band_geometry",
    "BandLayer",
    "BandStyle",
    "Crossings",
    "build_runs",
    "FaceFill",
    "Faces",
    "FillLayer",
    "fit_view",
    "headless_context",
    "iter_bands",
    "line_geometry",
    "LineLayer",
    "LineStyle",
    "Palette",
    "palette",
    "PALETTES",
    "pattern_layer",
    "PatternLayer",
    "polyline_strokes",
    "Polylines",
    "read_png",
    "render",
    "render_lines",
    "render_png",
    "RenderError",
    "Runs",
    "Scene",
    "segment_strokes",
    "ShaderError",
    "StrandNet",
    "StrokeStyle",
    "Tile",
    "triangulate_faces",
    "View",
    "window_context",
    "write_png",
]
