"""GPU rendering of freeform designs with moderngl (headless through EGL, or in the viewer).

Follow a design from the top (θ from the command line to the fragment shader); each package's
own docstring lists its modules:

- ``style``: how it looks. ``style.look.Look`` names a palette, a style and widths in ℓ;
  ``style.resolved.resolve_style`` resolves it once per drawing into a ``ResolvedStyle`` (the
  palette, background, ℓ, the ``style.stroke.StrokeStyle``, every face's colour, local widths),
  the record that everything below reads; ``style.palettes``, ``style.band_widths`` (widths
  legible in pixels) and ``style.per_rosette`` (local widths, colours by order or size) are
  what it draws on;
- ``scene``: what to draw, as data. ``scene.compose.Composition``: design + resolved style →
  the ``Scene``'s pattern layers, static per structure (strands as runs, faces as point ids,
  the stroke), a frame supplying only point tables; ``scene.frame`` (``--finish frame``),
  ``scene.overlays`` (``--show``), ``scene.deviation`` (the regularity style),
  ``scene.faces`` (face colours, triangles that follow the points), ``scene.layers``
  (explicit geometry as pattern layers), ``scene.records`` (``Scene``, ``LineLayer``,
  ``Background``), ``scene.view`` (world → pixel transforms, tiles);
- ``plane``: the pattern layer. ``plane.layer.PatternLayer`` (the record),
  ``plane.runs`` (straight runs of strands, their joints and cuts), ``plane.instances`` and
  ``plane.tables`` (the shaders' instance tables), ``plane.pattern.PreparedPattern`` (a layer
  on the GPU: ``pattern.vert`` / ``pattern.frag`` draw a quad per run, ``fill.vert`` /
  ``fill.frag`` the faces; with ``plane.copies`` and ``plane.thin_bands``),
  ``plane.live.LiveDrawing`` (the viewer's per-frame path: prepare once, upload coordinates);
  explicit geometry for notebooks, figures and tests: ``plane.interlace`` (``BandLayer``,
  ``FillLayer``), ``plane.strokes``, ``plane.api`` (``render_lines``);
- ``wallpaper``: periodic designs as GL instances of one period (``wallpaper.stamped``), from
  one period's image when periods are tiny (``wallpaper.period_texture``), live
  (``wallpaper.live``);
- ``globe``: designs on the sphere (``globe.draw.GlobeDrawing``, projected on the GPU);
- ``gl``: ``gl.context`` (the one place GL contexts are created), ``gl.shaders`` (the cached
  loader of ``freeform/shaders``), ``gl.target`` (framebuffers), ``gl.renderer.Renderer``
  (prepare a scene, draw a tile of a view) and ``PROGRAMS``, every shader program it builds,
  ``gl.offscreen`` (tiled, streamed renders to numpy and PNG);
- ``png``: the PNG reader and streaming writer; ``errors``: ``RenderError``, ``ShaderError``.

The files a design becomes are written by ``freeform.export`` (``png``, ``svg``, ``globe``,
``video``), which resolve the look once and draw through the composition.

Importing this package creates no GL context, and imports nothing below it until one of these
names is first used (``render.public`` holds them).
"""

from freeform.lazy import first_use

#: the public names, from :mod:`freeform.render.public` on first use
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


def _public():
    from freeform.render import public

    return public


__getattr__, __dir__ = first_use(__name__, globals(), __all__, _public)
