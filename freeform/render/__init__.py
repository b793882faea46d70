"""GPU rendering of freeform designs with moderngl (headless through EGL, or in the viewer).

Follow a design from the top (θ from the command line to the fragment shader):

- ``compose``: design + ``freeform.render.style.look.Look`` → a ``Scene`` of ``PatternLayer``s
(strands as
  ``runs``, faces as point ids, the stroke style with widths from ℓ); ``deviation``: that style's
  layers. The static part is built once per structure, a frame supplies only point tables;
- ``live``: ``LiveDrawing``, the per-frame path (the viewer): prepare once, upload coordinates;
- ``gpu``: ``Renderer`` (prepare a scene, draw a tile of a view into a ``target.Target``) and
  ``PROGRAMS``, every shader program it builds; ``pattern``: a pattern layer on the GPU
  (``pattern.vert`` / ``pattern.frag``: a quad per straight run; ``fill.vert`` / ``fill.frag``);
  ``faces``: face colours and their per-frame triangulation; ``instances``: the runs' instance
  tables; ``runs``: straight runs of strands, their joints and cuts;
- ``offscreen``: tiled, streamed renders to numpy and PNG (``freeform.export.png`` for designs);
  ``png``: the PNG writer; ``view``: world → pixel transforms and tiles;
- explicit geometry (notebooks, figures, tests): ``scene`` (``LineLayer``, ``Scene``),
  ``interlace`` (``BandLayer``, ``FillLayer``), ``strokes``, ``api`` (``render_lines``);
  ``layers.as_pattern`` turns them into pattern layers, so they share the one GPU path;
- ``context``: the one place GL contexts are created; ``shaders``: the cached shader loader;
  ``palettes``: colour schemes and ``face_colors``; ``bench``: frame-rate measurements.

Importing this package creates no GL context.
"""

from freeform.render.errors import RenderError, ShaderError
from freeform.render.gl.context import headless_context, window_context
from freeform.render.gl.offscreen import iter_bands, render, render_png
from freeform.render.plane.api import line_geometry, render_lines
from freeform.render.plane.interlace import (
    BandLayer,
    BandStyle,
    Crossings,
    Faces,
    FillLayer,
    band_geometry,
    triangulate_faces,
)
from freeform.render.plane.layer import PatternLayer, pattern_layer
from freeform.render.plane.runs import Runs, StrandNet, build_runs
from freeform.render.plane.strokes import Polylines, polyline_strokes, segment_strokes
from freeform.render.png import read_png, write_png
from freeform.render.scene.faces import FaceFill
from freeform.render.scene.records import Background, LineLayer, LineStyle, Scene
from freeform.render.scene.view import Tile, View, fit_view
from freeform.render.style.palettes import PALETTES, Palette, palette
from freeform.render.style.stroke import StrokeStyle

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
