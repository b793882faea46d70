"""Where geometry, appearance and GPU code meet: the ``Renderer``.

``Renderer.prepare(scene)`` turns every layer of a scene into a pattern layer
(``render.scene.layers.as_pattern``: explicit lines, bands and faces are pattern layers over their
own point table) and uploads it (``pattern.PreparedPattern``: float64 → float32, world points
relative to the scene's anchor). ``Renderer.draw(prepared, view, tile, target)`` draws one tile
of a view into a ``render.gl.target.Target``:

1. the background, written without blending;
2. per layer, first to last: its faces, triangles straight onto the target (premultiplied
   "over"); then its strokes, one instance per straight run (``pattern.vert`` /
   ``pattern.frag``), straight onto the target, or, for a translucent line colour, united in
   the coverage buffer first (MAX blending) and coloured onto the target once
   (``composite.frag``), so that crossings do not darken.

The same calls draw into the viewer's window (``Target.window``) and into off-screen tiles
(``Target.offscreen``, used by ``offscreen.py``). One stroke program family (pattern.vert /
pattern.frag and its variants), one fill program (fill.vert / fill.frag).
"""

from __future__ import annotations

import moderngl

from freeform.render.errors import RenderError
from freeform.render.gl.shaders import ShaderLibrary, library
from freeform.render.gl.target import Frame, Target, park, set_uniform
from freeform.render.plane.pattern import PreparedPattern
from freeform.render.scene.layers import as_pattern
from freeform.render.scene.records import Scene, premultiplied
from freeform.render.scene.view import Tile, View

__all__ = ["PROGRAMS", "Frame", "PreparedScene", "Renderer", "Target", "park", "set_uniform"]

#: every program the renderer builds: (vertex, fragment, defines). ``Renderer.program`` refuses
#: any other, so that the shader tests, which build each of these, cover everything drawn.
PROGRAMS: tuple[tuple[str, str, dict], ...] = (
    ("fullscreen.vert", "background.frag", {"GRADIENT": 1}),  # gradient backgrounds
    ("pattern.vert", "pattern.frag", {"BANDS": 0, "COVERAGE": 0}),  # lines, thin bands
    ("pattern.vert", "pattern.frag", {"BANDS": 0, "COVERAGE": 1}),  # translucent lines
    ("pattern.vert", "pattern.frag", {"BANDS": 1, "COVERAGE": 0}),  # interlaced bands
    ("fullscreen.vert", "composite.frag", {}),  # a translucent line layer's union
    ("fill.vert", "fill.frag", {}),  # faces
    # a wallpaper's period drawn once per copy (GL instances, render.wallpaper.stamped)
    ("pattern.vert", "pattern.frag", {"BANDS": 0, "COPIES": 1, "COVERAGE": 0}),
    ("pattern.vert", "pattern.frag", {"BANDS": 0, "COPIES": 1, "COVERAGE": 1}),
    ("pattern.vert", "pattern.frag", {"BANDS": 1, "COPIES": 1, "COVERAGE": 0}),
    ("fill.vert", "fill.frag", {"COPIES": 1}),
    ("fullscreen.vert", "wrap.frag", {}),  # a wallpaper of tiny periods from one's image
)
#: the globe's programs (render/globe/draw.py: designs on the sphere, projected on the GPU)
PROGRAMS += (
    ("pattern.vert", "pattern.frag", {"BANDS": 0, "COVERAGE": 0, "GLOBE": 1}),  # globe lines
    ("pattern.vert", "pattern.frag", {"BANDS": 1, "COVERAGE": 0, "GLOBE": 1}),  # globe bands
    ("globe_fill.vert", "globe_fill.frag", {}),  # globe faces
    ("globe_body.vert", "globe_body.frag", {}),  # the globe's body
    ("globe_line.vert", "globe_line.frag", {}),  # the back hemisphere's lines
)
_KNOWN = {(v, f, tuple(sorted(d.items()))) for v, f, d in PROGRAMS}


class PreparedScene:
    """A scene uploaded to one context; release it (or use ``with``) when done."""

    def __init__(self, scene: Scene, anchor: tuple[float, float], layers: list) -> None:
        self.scene = scene
        self.anchor = anchor
        self.layers = layers

    def release(self) -> None:
        """Free the scene's GPU buffers."""
        for layer in self.layers:
            layer.release()
        self.layers = []

    def __enter__(self) -> PreparedScene:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


class Renderer:
    """Draws prepared scenes with the package's shaders on one context."""

    def __init__(self, ctx: moderngl.Context, shaders: ShaderLibrary | None = None) -> None:
        self.ctx = ctx
        self.shaders = shaders or library()
        self._bg_grad = self.program("fullscreen.vert", "background.frag", {"GRADIENT": 1})
        self._fullscreen: dict[int, moderngl.VertexArray] = {}

    def program(self, vertex: str, fragment: str, defines: dict | None = None) -> moderngl.Program:
        """A cached program from the shader library (one of :data:`PROGRAMS`)."""
        key = (vertex, fragment, tuple(sorted((defines or {}).items())))
        if key not in _KNOWN:
            raise RenderError(f"program {vertex} + {fragment} {defines or {}} is not in PROGRAMS")
        return self.shaders.program(self.ctx, vertex, fragment, defines)

    def fullscreen(self, prog: moderngl.Program) -> moderngl.VertexArray:
        """The attribute-less full-viewport triangle for ``prog``."""
        key = prog.glo
        if key not in self._fullscreen:
            self._fullscreen[key] = self.ctx.vertex_array(prog, [])
        return self._fullscreen[key]

    def prepare(self, scene: Scene, tables=None, one_frame: bool = False) -> PreparedScene:
        """Upload every layer of ``scene`` (``tables``: each layer's ``render.plane.tables.
        LayerTables``, computed beforehand; None: computed here). ``one_frame``: the scene's
        own points only, never another frame (an off-screen image: less memory)."""
        anchor = scene.anchor()
        layers = []
        tables = tables or [None] * len(scene.layers)
        try:
            for layer, t in zip(scene.layers, tables, strict=True):
                layers.append(PreparedPattern(self, as_pattern(layer), anchor, t, one_frame))
        except BaseException:
            for prepared in layers:
                prepared.release()
            raise
        return PreparedScene(scene, anchor, layers)

    # -- passes -------------------------------------------------------------------------------

    def set_view_uniforms(self, prog: moderngl.Program, frame: Frame) -> None:
        """The ``view.glsl`` uniforms for this frame's view and tile."""
        set_uniform(prog, "u_px_per_world", frame.view.scale)
        set_uniform(prog, "u_px_offset", frame.px_offset)
        ox, oy = frame.view.gl_origin(frame.tile)
        set_uniform(prog, "u_tile_origin", (float(ox), float(oy)))
        set_uniform(prog, "u_tile_size", (float(frame.tile.w), float(frame.tile.h)))

    def begin_coverage(self, frame: Frame, components: int) -> None:
        """Bind and clear a coverage buffer (1 or 4 channels); MAX blending."""
        _, fbo = frame.target.coverage(components)
        frame.coverage = components
        fbo.use()
        self.ctx.viewport = (0, 0, frame.tile.w, frame.tile.h)
        fbo.clear(0.0, 0.0, 0.0, 0.0, viewport=(0, 0, frame.tile.w, frame.tile.h))
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_equation = moderngl.MAX
        self.ctx.blend_func = (moderngl.ONE, moderngl.ONE)

    def begin_composite(self, frame: Frame) -> None:
        """Bind the colour target; premultiplied-alpha "over" blending."""
        frame.target.fbo.use()
        self.ctx.viewport = (0, 0, frame.tile.w, frame.tile.h)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_equation = moderngl.FUNC_ADD
        self.ctx.blend_func = (moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)

    def composite(self, prog: moderngl.Program, frame: Frame) -> None:
        """Colour the coverage buffer onto the target with ``prog`` (a composite.frag variant)."""
        frame.target.coverage(frame.coverage)[0].use(location=0)
        set_uniform(prog, "u_coverage", 0)
        self.fullscreen(prog).render(moderngl.TRIANGLES, vertices=3)

    def draw(self, prepared: PreparedScene, view: View, tile: Tile | None, target: Target) -> None:
        """Draw one tile of ``view`` (the whole view when ``tile`` is None) into ``target``."""
        tile = tile or Tile(0, 0, view.width, view.height)
        if tile.w > target.size[0] or tile.h > target.size[1]:
            raise RenderError(f"tile {tile.w}×{tile.h} does not fit the target {target.size}")
        frame = Frame(view, tile, target, view.anchor_offset(prepared.anchor))
        ctx = self.ctx
        ctx.disable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        target.fbo.use()
        ctx.viewport = (0, 0, tile.w, tile.h)
        ctx.disable(moderngl.BLEND)
        bg = prepared.scene.background
        if bg.bottom is None:  # a flat colour: a clear is much cheaper than a full-screen pass
            target.fbo.clear(*premultiplied(bg.color), viewport=(0, 0, tile.w, tile.h))
        else:
            prog = self._bg_grad
            self.set_view_uniforms(prog, frame)
            set_uniform(prog, "u_color", premultiplied(bg.color))
            set_uniform(prog, "u_color_bottom", premultiplied(bg.bottom))
            set_uniform(prog, "u_image_height", float(view.height))
            self.fullscreen(prog).render(moderngl.TRIANGLES, vertices=3)
        for layer in prepared.layers:
            layer.draw(self, frame)
        ctx.disable(moderngl.BLEND)
        ctx.blend_equation = moderngl.FUNC_ADD
