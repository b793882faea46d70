"""The public names of :mod:`freeform.render`, imported together: the package imports this module
on first use of one of them, so that importing the package (the command line reads
``render.style`` for its flags) loads neither GL nor the scene."""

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
