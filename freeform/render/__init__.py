"""GPU rendering of freeform designs with moderngl (headless through EGL, or in the viewer).

Layers of this package, from the bottom:

- ``context``: the one place GL contexts are created (``headless_context``, ``window_context``);
- ``shaders``: the cached loader of ``freeform/shaders`` (includes, ``#define`` variants);
- ``view``: world → pixel transforms and tiles; ``strokes``: segments/polylines → instances;
- ``scene``: layers and styles as plain data; ``gpu``: ``Renderer`` and ``Target``;
- ``offscreen``: tiled, streamed renders to numpy and PNG; ``png``: the PNG writer;
- ``api``: ``render_lines`` and friends; ``bench``: frame-rate measurements.

Importing this package creates no GL context.
"""

from freeform.render.api import line_geometry, render_lines
from freeform.render.context import headless_context, window_context
from freeform.render.errors import RenderError, ShaderError
from freeform.render.offscreen import iter_bands, render, render_png
from freeform.render.png import read_png, write_png
from freeform.render.scene import Background, LineLayer, LineStyle, Scene
from freeform.render.strokes import Polylines, polyline_strokes, segment_strokes
from freeform.render.view import Tile, View, fit_view

__all__ = [
    "Background",
    "LineLayer",
    "LineStyle",
    "Polylines",
    "RenderError",
    "Scene",
    "ShaderError",
    "Tile",
    "View",
    "fit_view",
    "headless_context",
    "iter_bands",
    "line_geometry",
    "polyline_strokes",
    "read_png",
    "render",
    "render_lines",
    "render_png",
    "segment_strokes",
    "window_context",
    "write_png",
]
