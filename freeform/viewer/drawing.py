"""The viewer's GPU side: the per-frame drawing of a design, and the textures it is drawn into.

**Picture.** :class:`Picture` joins them: it keeps the drawing of the model's structure with the
state's look, brings it up to date with the live parameters (``Model.live``: coordinates only,
then ``drawing.update``), draws it into the current texture when the camera or size changed,
and shows the textures as the background of the UI pass (cross-faded in an exhibition).

**Drawing.** The viewer needs three calls per design: ``update(design)`` after τ/θ moved (new
coordinates, same structure), ``draw(view, target)``, ``release()``:
``freeform.render.plane.live.LiveDrawing`` (uploading only the coordinates that change), through the
one name :data:`DRAWING`.

**Pattern textures.** The pattern is drawn into an off-screen RGBA8 texture of the window's
framebuffer size, not into the window itself, and shown by the UI pass as the background under
every panel. So a frame where nothing moved costs one textured quad (the UI stays responsive with
a very large design on a software renderer), the last good picture survives a failed draw, and a
cross-fade is two textured quads with different alpha.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import moderngl
import numpy as np
from imgui_bundle import imgui

from freeform.render.gl.renderer import Target
from freeform.render.plane.live import LiveDrawing
from freeform.render.style.look import Look
from freeform.viewer import globe

#: the drawing class the viewer uses: the per-frame path that uploads only coordinates
DRAWING = LiveDrawing


def samples_for(look: Look, requested: int | None = None) -> int:
    """MSAA samples for the pattern: ``requested`` (``--samples``), else 4 only where faces are
    filled whose edges no strand covers (the ``deviation`` style's fillers), else none.

    Strokes compute their own exact coverage (pattern.frag: the pixel's distance to the band's
    edges); in the ``filled`` and ``interlaced`` styles every face edge lies on a strand's
    centre line, under its band or line, so multisampling the faces changes only pixels where
    a thin band lets a face edge show through, by a few levels (the image comparison in
    tests/viewer/test_drawing_samples.py: mean 1/255, 99th percentile 17/255 at 1280×720),
    for 1.5 to 2.5 times the drawing time on a software renderer. PNGs keep multisampling
    (``PatternLayer.needs_msaa``: their time is not a frame's)."""
    if requested is not None:
        return max(int(requested), 0)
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
        self.requested = int(samples)  # what Picture.ensure_textures was asked for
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


class Picture:
    """The pattern on screen: its drawing and two textures ([current, previous]); see the
    module docstring. Every GL object here is made on the window's context and released by
    :meth:`release` (recovery makes them again)."""

    def __init__(self) -> None:
        self.textures: list[PatternTexture] = []
        self.fading = False
        self.samples = -1
        self.drawing = None
        self._forget()

    def _forget(self) -> None:
        self.drawing = None
        self.structure = None  # what the drawing draws
        self.look = None
        self.params = None  # the live parameters last uploaded
        self.key = None  # (camera, size) of the picture in the current texture

    def release(self, log=None) -> None:
        """Release the drawing and the textures (a broken context may refuse: logged)."""
        for obj in (self.drawing, *self.textures):
            if obj is not None:
                try:
                    obj.release()
                except Exception as e:  # noqa: BLE001
                    if log is not None:
                        log.debug("release failed: %s", e)
        self._forget()
        self.textures, self.fading = [], False

    def drop_drawing(self) -> None:
        """A new design: its drawing is made at the next :meth:`update`."""
        if self.drawing is not None:
            self.drawing.release()
        self._forget()

    def ensure_textures(self, ctx, fb: tuple[int, int], samples: int) -> bool:
        """Two textures of the framebuffer's size, the current one with ``samples``; True if
        the current one was remade. A change of samples alone (an exhibition going from a plane
        to a globe, whose MSAA differ) remakes only the current texture: the previous one holds
        its resolved picture, which a cross-fade is still fading out."""
        if self.textures and self.textures[0].size == fb:
            if self.samples == samples:
                return False
            self.textures[0].release()
            self.textures[0] = PatternTexture(ctx, fb, samples)
            self.samples, self.key = samples, None
            return True
        for t in self.textures:
            t.release()
        self.samples = samples
        self.textures = [PatternTexture(ctx, fb, samples), PatternTexture(ctx, fb, samples)]
        self.fading = False
        self.key = None
        return True

    def fade_in(self) -> None:
        """The current picture becomes the one faded out under the next design's."""
        if len(self.textures) == 2 and self.textures[0].valid:
            self.textures.reverse()
            self.samples = self.textures[0].requested
            self.fading = True
        else:
            self.fading = False

    def show(self, alpha: float = 1.0) -> None:
        """Add the textures to imgui's background draw list: the current picture, faded in
        (``alpha`` < 1) over the previous one."""
        if not self.textures:
            return
        io = imgui.get_io()
        dl = imgui.get_background_draw_list()
        size = (io.display_size.x, io.display_size.y)
        cur, old = self.textures
        if self.fading and alpha < 1.0 and old.valid:
            dl.add_image(imgui.ImTextureRef(old.glo), (0, 0), size, (0, 1), (1, 0))
            a = max(0, min(255, round(alpha * 255)))
            white = imgui.IM_COL32(255, 255, 255, a)
            dl.add_image(imgui.ImTextureRef(cur.glo), (0, 0), size, (0, 1), (1, 0), white)
        else:
            self.fading = False
            dl.add_image(imgui.ImTextureRef(cur.glo), (0, 0), size, (0, 1), (1, 0))

    def update(
        self,
        ctx,
        model,
        look: Look,
        live,
        camera,
        fb: tuple[int, int],
        finish: bool = False,
        after_live: Callable[[], None] | None = None,
    ) -> tuple[float | None, float | None]:
        """Bring the current texture up to date; returns (update s, draw s) where work was
        done. ``after_live()`` runs after the model's frame path (to pass on background work)."""
        if self.drawing is None or self.look != look or self.structure is not model.structure:
            # a new look, or a new structure (a bowtie barrel's X/PIC flip, built in the
            # background and adopted by the model): the drawing's static buffers are remade
            if self.drawing is not None:
                self.drawing.release()
                self.drawing = None
            self.drawing = globe.drawing_for(ctx, model.structure, look, DRAWING)
            self.structure, self.look, self.params, self.key = model.structure, look, None, None
        update_s = draw_s = None
        if live != self.params:
            t = time.perf_counter()
            # coordinates only: whatever more these parameters call for goes to the builder
            design = model.live(live)
            if after_live is not None:
                after_live()
            self.drawing.update(design)
            self.params, self.key = live, None
            update_s = time.perf_counter() - t
        key = (camera, fb)
        cur = self.textures[0]
        if key != self.key or not cur.valid:
            t = time.perf_counter()
            view = camera.view(fb)
            if getattr(model.design, "periodic", False):  # (a globe is not)
                self._cover(view)
            self.drawing.draw(view, cur.target)
            cur.resolve()
            if finish:
                ctx.finish()
            cur.valid = True
            self.key = key
            draw_s = time.perf_counter() - t
        return update_s, draw_s

    def _cover(self, view) -> None:
        """A periodic design is endless: when a pan or zoom shows more than the stamped periods,
        stamp the visible rectangle again, grown by half its size so that small moves are free."""
        w, h = view.width, view.height
        corners = view.pixel_to_world(np.array([[0.0, 0.0], [w, h], [0.0, h], [w, 0.0]]))
        x0, y0 = corners.min(axis=0)
        x1, y1 = corners.max(axis=0)
        win = self.drawing.window
        if win is not None and win[0] <= x0 and win[1] <= y0 and x1 <= win[2] and y1 <= win[3]:
            return
        pad = 0.5 * max(x1 - x0, y1 - y0)
        self.drawing.set_window((x0 - pad, y0 - pad, x1 + pad, y1 + pad))
