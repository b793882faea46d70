"""Where geometry, appearance and GPU code meet: the ``Renderer`` and its ``Target``.

``Renderer.prepare(scene)`` uploads a scene's layers (float64 → float32 instance buffers, world
points relative to the scene's anchor). ``Renderer.draw(prepared, view, tile, target)`` draws
one tile of a view into a target:

1. the background, written without blending;
2. per line/band layer: clear the float coverage buffer, draw every stroke instance into it with
   MAX blending (``stroke.frag``), then colour it onto the target with premultiplied "over"
   (``composite.frag``);
3. per fill layer: triangles straight onto the target, premultiplied "over" (MSAA smooths the
   edges).

The same calls draw into the viewer's window (``Target.window``) and into off-screen tiles
(``Target.offscreen``, used by ``offscreen.py``).
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import moderngl
import numpy as np

from freeform.render.errors import RenderError
from freeform.render.scene import CAPS, LineLayer, Scene, premultiplied
from freeform.render.shaders import ShaderLibrary, library
from freeform.render.view import Tile, View


def set_uniform(prog: moderngl.Program, name: str, value: object) -> None:
    """Set a uniform if the linked program uses it (unused uniforms are optimised away)."""
    if name in prog:
        prog[name].value = value


_parking: weakref.WeakKeyDictionary[moderngl.Context, moderngl.Framebuffer] = (
    weakref.WeakKeyDictionary()
)


def park(ctx: moderngl.Context) -> None:
    """Bind a framebuffer that lives as long as the context: the window's, or a 1×1 one."""
    if ctx.screen is not None:
        ctx.screen.use()
        return
    if ctx not in _parking:
        _parking[ctx] = ctx.simple_framebuffer((1, 1))
    _parking[ctx].use()


class Target:
    """A colour framebuffer to draw into, plus a float RGBA coverage buffer of the same size.

    size : (W, H) of the framebuffer; tiles drawn into it may be smaller (they use the
    bottom-left ``tile.w × tile.h`` corner).
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        fbo: moderngl.Framebuffer,
        resolve: moderngl.Framebuffer | None = None,
        owned: tuple = (),
    ) -> None:
        self.ctx = ctx
        self.fbo = fbo
        self.resolve = resolve
        self.size: tuple[int, int] = tuple(fbo.size)  # type: ignore[assignment]
        self._owned = list(owned)
        self._coverage: dict[int, tuple[moderngl.Texture, moderngl.Framebuffer]] = {}

    def coverage(self, components: int) -> tuple[moderngl.Texture, moderngl.Framebuffer]:
        """The half-float coverage buffer with 1 (lines) or 4 (bands) channels, made on first
        use, and its framebuffer."""
        if components not in self._coverage:
            tex = self.ctx.texture(self.size, components, dtype="f2")
            tex.filter = (moderngl.NEAREST, moderngl.NEAREST)
            self._coverage[components] = (tex, self.ctx.framebuffer(color_attachments=[tex]))
        return self._coverage[components]

    @classmethod
    def offscreen(cls, ctx: moderngl.Context, size: tuple[int, int], samples: int = 4) -> Target:
        """An RGBA8 target of ``size`` with ``samples``× MSAA (clamped to the GPU's maximum;
        0 or 1 for none) and a single-sample resolve buffer for reading back."""
        limit = int(ctx.info["GL_MAX_SAMPLES"])
        max_size = int(ctx.info["GL_MAX_RENDERBUFFER_SIZE"])
        if max(size) > max_size:
            raise RenderError(
                f"target {size[0]}×{size[1]} exceeds the GPU's maximum "
                f"renderbuffer size {max_size}; render in tiles"
            )
        samples = min(int(samples), limit)
        samples = samples if samples >= 2 else 0
        resolve_rb = ctx.renderbuffer(size, 4, dtype="f1")
        resolve = ctx.framebuffer(color_attachments=[resolve_rb])
        if samples:
            ms_rb = ctx.renderbuffer(size, 4, samples=samples, dtype="f1")
            fbo = ctx.framebuffer(color_attachments=[ms_rb])
            target = cls(ctx, fbo, resolve, owned=(fbo, ms_rb, resolve, resolve_rb))
        else:
            target = cls(ctx, resolve, None, owned=(resolve, resolve_rb))
        target.samples = samples
        return target

    @classmethod
    def window(cls, ctx: moderngl.Context, fbo: moderngl.Framebuffer | None = None) -> Target:
        """Wrap the window's framebuffer (default: ``ctx.screen``); make a new one on resize."""
        fbo = fbo if fbo is not None else ctx.screen
        if fbo is None:
            raise RenderError("the context has no window framebuffer (is it a headless one?)")
        target = cls(ctx, fbo)
        target.samples = int(fbo.samples) if hasattr(fbo, "samples") else 0
        return target

    samples: int = 0

    def read(self, w: int | None = None, h: int | None = None) -> np.ndarray:
        """The bottom-left ``w × h`` pixels as ``(h, w, 4) uint8``, row 0 the TOP row.

        Resolves MSAA first. Values are premultiplied by alpha (as drawn).
        """
        w = self.size[0] if w is None else w
        h = self.size[1] if h is None else h
        src = self.fbo
        if self.resolve is not None:
            self.ctx.copy_framebuffer(self.resolve, self.fbo)
            src = self.resolve
        data = src.read(viewport=(0, 0, w, h), components=4, alignment=1)
        return np.frombuffer(data, dtype=np.uint8).reshape(h, w, 4)[::-1].copy()

    def release(self) -> None:
        """Free the GPU memory this target allocated (not a wrapped window framebuffer)."""
        # moderngl re-binds "the current framebuffer" after creating objects; if that were one
        # of ours after deletion, the next call would raise GL_INVALID_OPERATION. Park first.
        park(self.ctx)
        for tex, fbo in self._coverage.values():
            fbo.release()
            tex.release()
        for obj in self._owned:
            obj.release()
        self._owned, self._coverage = [], {}


_STROKE_FORMAT = "2f 2f 2f 2f 2f/i"
_STROKE_ATTRS = ("a_p0", "a_p1", "a_n0", "a_n1", "a_join")


def pack_strokes(geometry, anchor: tuple[float, float]) -> np.ndarray:
    """Stroke instances as ``(n, 10) float32``: p0−anchor, p1−anchor, n0, n1, join."""
    a = np.asarray(anchor, dtype=np.float64)
    cols = [geometry.p0 - a, geometry.p1 - a, geometry.n0, geometry.n1, geometry.join]
    return np.ascontiguousarray(np.concatenate(cols, axis=1), dtype=np.float32)


@dataclass
class _Frame:
    view: View
    tile: Tile
    target: Target
    px_offset: tuple[float, float]
    coverage: int = 1  # channels of the coverage buffer in use


class _PreparedLines:
    """A ``LineLayer`` on the GPU: one instance buffer and its vertex array."""

    def __init__(self, renderer: Renderer, layer: LineLayer, anchor: tuple[float, float]):
        self.layer = layer
        self.count = layer.geometry.count
        self.prog = renderer.program("stroke.vert", "stroke.frag", {"BANDS": 0})
        self.comp = renderer.program("fullscreen.vert", "composite.frag", {"BANDS": 0})
        self.buffer = self.vao = None
        if self.count:
            data = pack_strokes(layer.geometry, anchor)
            self.buffer = renderer.ctx.buffer(data.tobytes())
            self.vao = renderer.ctx.vertex_array(
                self.prog, [(self.buffer, _STROKE_FORMAT, *_STROKE_ATTRS)]
            )

    def draw(self, renderer: Renderer, frame: _Frame) -> None:
        if not self.count:
            return
        style = self.layer.style
        hw_px, hw_world = style.half_widths(frame.view.scale)
        renderer.set_view_uniforms(self.prog, frame)
        set_uniform(self.prog, "u_half_width_px", hw_px)
        set_uniform(self.prog, "u_half_width_world", hw_world)
        set_uniform(self.prog, "u_cap", CAPS[style.cap])
        renderer.begin_coverage(frame, 1)
        self.vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.count)
        renderer.begin_composite(frame)
        set_uniform(self.comp, "u_color", premultiplied(style.color))
        renderer.composite(self.comp, frame)

    def release(self) -> None:
        for obj in (self.vao, self.buffer):
            if obj is not None:
                obj.release()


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

    #: layer type → prepared-layer class; ``interlace.py`` registers bands and fills.
    layer_types: dict[type, type] = {LineLayer: _PreparedLines}

    def __init__(self, ctx: moderngl.Context, shaders: ShaderLibrary | None = None) -> None:
        self.ctx = ctx
        self.shaders = shaders or library()
        self._bg_grad = self.program("fullscreen.vert", "background.frag", {"GRADIENT": 1})
        self._fullscreen: dict[int, moderngl.VertexArray] = {}

    def program(self, vertex: str, fragment: str, defines: dict | None = None) -> moderngl.Program:
        """A cached program from the shader library."""
        return self.shaders.program(self.ctx, vertex, fragment, defines)

    def fullscreen(self, prog: moderngl.Program) -> moderngl.VertexArray:
        """The attribute-less full-viewport triangle for ``prog``."""
        key = prog.glo
        if key not in self._fullscreen:
            self._fullscreen[key] = self.ctx.vertex_array(prog, [])
        return self._fullscreen[key]

    def prepare(self, scene: Scene) -> PreparedScene:
        """Upload every layer of ``scene``."""
        anchor = scene.anchor()
        layers = []
        try:
            for layer in scene.layers:
                kind = self.layer_types.get(type(layer))
                if kind is None:
                    raise RenderError(f"no renderer for layer type {type(layer).__name__}")
                layers.append(kind(self, layer, anchor))
        except BaseException:
            for prepared in layers:
                prepared.release()
            raise
        return PreparedScene(scene, anchor, layers)

    # -- passes -------------------------------------------------------------------------------

    def set_view_uniforms(self, prog: moderngl.Program, frame: _Frame) -> None:
        """The ``view.glsl`` uniforms for this frame's view and tile."""
        set_uniform(prog, "u_px_per_world", frame.view.scale)
        set_uniform(prog, "u_px_offset", frame.px_offset)
        ox, oy = frame.view.gl_origin(frame.tile)
        set_uniform(prog, "u_tile_origin", (float(ox), float(oy)))
        set_uniform(prog, "u_tile_size", (float(frame.tile.w), float(frame.tile.h)))

    def begin_coverage(self, frame: _Frame, components: int) -> None:
        """Bind and clear a coverage buffer (1 or 4 channels); MAX blending."""
        _, fbo = frame.target.coverage(components)
        frame.coverage = components
        fbo.use()
        self.ctx.viewport = (0, 0, frame.tile.w, frame.tile.h)
        fbo.clear(0.0, 0.0, 0.0, 0.0, viewport=(0, 0, frame.tile.w, frame.tile.h))
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_equation = moderngl.MAX
        self.ctx.blend_func = (moderngl.ONE, moderngl.ONE)

    def begin_composite(self, frame: _Frame) -> None:
        """Bind the colour target; premultiplied-alpha "over" blending."""
        frame.target.fbo.use()
        self.ctx.viewport = (0, 0, frame.tile.w, frame.tile.h)
        self.ctx.enable(moderngl.BLEND)
        self.ctx.blend_equation = moderngl.FUNC_ADD
        self.ctx.blend_func = (moderngl.ONE, moderngl.ONE_MINUS_SRC_ALPHA)

    def composite(self, prog: moderngl.Program, frame: _Frame) -> None:
        """Colour the coverage buffer onto the target with ``prog`` (a composite.frag variant)."""
        frame.target.coverage(frame.coverage)[0].use(location=0)
        set_uniform(prog, "u_coverage", 0)
        self.fullscreen(prog).render(moderngl.TRIANGLES, vertices=3)

    def draw(self, prepared: PreparedScene, view: View, tile: Tile | None, target: Target) -> None:
        """Draw one tile of ``view`` (the whole view when ``tile`` is None) into ``target``."""
        tile = tile or Tile(0, 0, view.width, view.height)
        if tile.w > target.size[0] or tile.h > target.size[1]:
            raise RenderError(f"tile {tile.w}×{tile.h} does not fit the target {target.size}")
        frame = _Frame(view, tile, target, view.anchor_offset(prepared.anchor))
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
