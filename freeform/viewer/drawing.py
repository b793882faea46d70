"""The viewer's GPU side: the per-frame drawing of a design, and the textures it is drawn into.

**Drawing.** The viewer needs three calls per design: ``update(design)`` after τ/θ moved (new
coordinates, same structure), ``draw(view, target)``, ``release()``:
``freeform.draw.LiveDrawing`` (uploading only the coordinates that change), through the one
name :data:`DRAWING`.

**Pattern textures.** The pattern is drawn into an off-screen RGBA8 texture of the window's
framebuffer size, not into the window itself, and shown by the UI pass as the background under
every panel. So a frame where nothing moved costs one textured quad (the UI stays responsive with
a very large design on a software renderer), the last good picture survives a failed draw, and a
cross-fade is two textured quads with different alpha.
"""

from __future__ import annotations

import moderngl

from freeform.look import Look
from freeform.render.gpu import Target
from freeform.render.live import LiveDrawing, forget_structures

#: the drawing class the viewer uses: the per-frame path that uploads only coordinates
DRAWING = LiveDrawing


def forget_structure_caches() -> None:
    """Drop module-level caches keyed by structures that are no longer shown.

    ``freeform.draw`` memoises ℓ (the median segment length) per structure in an
    ``lru_cache(maxsize=8)``, which keeps the last eight structures alive; an exhibition that
    shows thousands of designs must not hold the previous eight in memory.
    """
    forget_structures()


def samples_for(look: Look, requested: int | None = None) -> int:
    """MSAA samples for the pattern: ``requested``, or what the headless renderer uses for this
    look (4 where faces are filled: only multisampling smooths their edges; none for lines,
    whose strokes compute exact coverage), so the window shows the same picture."""
    if requested is not None:
        return max(int(requested), 0)
    # the pattern layer computes exact coverage for strands and covers face edges with them;
    # only the deviation style's plain fills need multisampling (as offscreen.render decides)
    return 4 if look.style == "deviation" else 0


class PatternTexture:
    """An RGBA8 texture of a framebuffer size, wrapped as a render ``Target``; with ``samples``
    the drawing goes to a multisampled buffer first and :meth:`resolve` copies it over."""

    def __init__(self, ctx: moderngl.Context, size: tuple[int, int], samples: int = 0) -> None:
        self.ctx = ctx
        self.size = (max(int(size[0]), 1), max(int(size[1]), 1))
        self.texture = ctx.texture(self.size, 4, dtype="f1")
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.texture.repeat_x = self.texture.repeat_y = False
        self.fbo = ctx.framebuffer(color_attachments=[self.texture])
        samples = min(int(samples), int(ctx.info["GL_MAX_SAMPLES"]))
        self.samples = samples if samples >= 2 else 0
        if self.samples:
            rb = ctx.renderbuffer(self.size, 4, samples=self.samples, dtype="f1")
            ms = ctx.framebuffer(color_attachments=[rb])
            self.target = Target(ctx, ms, self.fbo, owned=(ms, rb, self.fbo))
        else:
            self.target = Target(ctx, self.fbo, owned=(self.fbo,))
        self.target.samples = self.samples
        self.valid = False  # holds a finished picture

    @property
    def glo(self) -> int:
        """The GL texture name (what the UI's image call takes)."""
        return int(self.texture.glo)

    def resolve(self) -> None:
        """After drawing: make the texture hold the picture (an MSAA resolve, or nothing)."""
        if self.samples:
            self.ctx.copy_framebuffer(self.fbo, self.target.fbo)

    def release(self) -> None:
        self.target.release()
        self.texture.release()
        self.valid = False
