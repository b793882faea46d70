"""Where the drawing goes: a ``Target`` (a colour framebuffer plus the float coverage buffer a
translucent line layer is united in), the ``Frame`` a draw call passes to every layer, and
``set_uniform``. No shaders here; ``renderer.Renderer`` draws.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import moderngl
import numpy as np

from freeform.render.errors import RenderError
from freeform.render.scene.view import Tile, View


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
        """The half-float coverage buffer with ``components`` channels (1: a translucent line
        layer's union), made on first use, and its framebuffer."""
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


@dataclass
class Frame:
    """One draw call: the view, the tile of it being drawn, the target, the anchor's pixel
    offset, and the channels of the coverage buffer in use."""

    view: View
    tile: Tile
    target: Target
    px_offset: tuple[float, float]
    coverage: int = 1  # channels of the coverage buffer in use


_Frame = Frame  # the name the layers used before render/gl/target.py
