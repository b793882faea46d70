"""Level of detail for a wallpaper whose periods are a few pixels across: one period's image.

At ``--window 0,0,2000,2000`` on ``torus-hex --grid 6x6`` an image of 1600 pixels holds 32,000
periods of 8 pixels each, 1,616 band runs and 2,520 face triangles a period: 260 million
primitives that a software rasteriser needs minutes to draw, for runs a third of a pixel long.
Past ``LOD_PRIMITIVES`` instanced primitives the wallpaper is drawn instead from the image of
one period: the base cell ``{u·w1 + v·w2}`` at the anchor (and a margin) is drawn once,
instanced like a tile but ``LOD_SAMPLES`` times finer, into a texture; every image pixel is then
the mean of k × k samples of it, each sample's world point wrapped into the base cell by the
lattice (``shaders/wrap.frag``). The cost is one period's drawing and k² texel reads a pixel,
whatever the number of periods; memory one period texture (at most ``LOD_TEXTURE`` texels a
side) besides the image.

What changes: a sample is taken within half a texel (1 / (2k) pixel) of its place, and the
k × k box filter replaces the strokes' analytic coverage, so edges are anti-aliased a little
differently; widths that ``min_px`` holds at a device pixel are held at k texels, the same
pixel. The result is the instanced render at k times the scale averaged over k × k pixels
(``LOD_REF_MEAN``, ``LOD_CORRELATION``: tests), which differs from the instanced render at the
image's own scale only by the anti-aliasing filter.
"""

from __future__ import annotations

import math

import moderngl
import numpy as np

from freeform.render.gl.target import Frame, Target, set_uniform
from freeform.render.scene.view import Tile, View

#: instanced primitives (runs × 2 + face triangles, times the periods in the image) past which
#: the period texture is drawn instead: llvmpipe draws about 1.5 million a second on the
#: development machine, under load (64×64 periods of torus-hex 6x6, 23.5 million primitives,
#: took 16.8 s with an idle neighbour and 45 s with a busy one drawn as instances; from the
#: texture, a few seconds)
LOD_PRIMITIVES = 10_000_000
#: samples per pixel along each axis (texels of the period texture per pixel)
LOD_SAMPLES = 4
#: the largest side of a period texture (texels); a bigger period is drawn instanced
LOD_TEXTURE = 2048
#: the period-texture render is the instanced render at k times the scale averaged over k × k
#: pixels, within ``LOD_REF_MEAN`` per channel on average, correlating ``LOD_CORRELATION``
#: (measured at periods of 50 to 150 pixels: a correlation of 0.988 at worst, 0.998 on a
#: random torus at 150 pixels, with a mean difference of 1.7); against the instanced
#: render at the image's scale, whose analytic anti-aliasing of 2-pixel bands comes out about
#: 2 % lighter, every block of ``LOD_BLOCK``² pixels keeps its mean within ``LOD_MEAN``
#: (2–5 on torus-hex, 8.9 on the random torus)
LOD_REF_MEAN = 3.0
LOD_CORRELATION = 0.98
LOD_BLOCK = 10
LOD_MEAN = 10.0


def period_primitives(layer) -> int:
    """Primitives one copy of a period's ``PatternLayer`` draws: two triangles a run, and a
    face of n vertices n − 2 triangles (visible faces only)."""
    runs = 2 * layer.runs.count if layer.stroke is not None else 0
    faces = 0
    if layer.faces is not None:
        n = np.diff(layer.faces.ptr)[layer.faces.visible_mask()]
        faces = int(np.maximum(n - 2, 0).sum())
    return runs + faces


def texture_view(lattice, anchor, scale: float) -> View:
    """The view of the period texture: the base cell at ``anchor`` and two texels around it,
    ``scale`` texels per world unit."""
    w1, w2 = (complex(*v) for v in np.asarray(lattice, dtype=np.float64).reshape(2, 2))
    z = complex(*anchor) + np.array([0, w1, w2, w1 + w2])
    x0, x1, y0, y1 = z.real.min(), z.real.max(), z.imag.min(), z.imag.max()
    w = math.ceil((x1 - x0) * scale) + 4
    h = math.ceil((y1 - y0) * scale) + 4
    return View(w, h, scale, (0.5 * (x0 + x1), 0.5 * (y0 + y1)))


def instanced_primitives(scene, view: View) -> float:
    """About how many primitives ``view`` of ``scene`` (a ``StampedScene``) draws as
    instances: the periods the image shows (its area in world units / a cell's, within the
    window) times one period's."""
    (ax, ay), (bx, by) = np.asarray(scene.lattice, dtype=np.float64).reshape(2, 2)
    cell = abs(ax * by - ay * bx)
    x0, y0, x1, y1 = scene.window
    w = min(view.width / view.scale, x1 - x0)
    h = min(view.height / view.scale, y1 - y0)
    return w * h / cell * period_primitives(scene.period_layer)


def lod_wanted(scene, view: View, max_side: int, past: float = LOD_PRIMITIVES) -> bool:
    """Whether ``scene`` (a ``StampedScene``) is cheaper drawn from its period texture (whose
    side may be at most ``max_side``, the GPU's, texels): more than ``past`` instanced
    primitives (the viewer's threshold is lower, ``render.wallpaper.live.LIVE_LOD_PRIMITIVES``)."""
    if instanced_primitives(scene, view) <= past:
        return False
    tv = texture_view(scene.lattice, scene.anchor_point, LOD_SAMPLES * view.scale)
    return max(tv.size) <= min(LOD_TEXTURE, max_side)


class PeriodTexture:
    """Draws the tiles of one view of a ``StampedScene`` from its period texture (made here
    with the prepared period scene, released on ``__exit__``)."""

    def __init__(self, renderer, prepared, scene, view: View) -> None:
        ctx = renderer.ctx
        self.renderer, self.view, self.anchor = renderer, view, prepared.anchor
        self.lattice = np.asarray(scene.lattice, dtype=np.float64).reshape(2, 2)
        k = LOD_SAMPLES
        tv = texture_view(self.lattice, self.anchor, k * view.scale)
        self.tex_offset = tv.anchor_offset(self.anchor)
        layer = prepared.layers[0]
        layer.set_copies(scene.window_copies(tv_window(tv)))
        target = Target.offscreen(ctx, tv.size, 4 if scene.needs_msaa() else 0)
        try:
            # a width held at a device pixel is k texels here, and bands are drawn as lines
            # where the image's are
            with layer.finer(k):
                renderer.draw(prepared, tv, None, target)
            pixels = target.read()  # premultiplied, row 0 the top
        finally:
            target.release()
        self.texture = ctx.texture(tv.size, 4, np.ascontiguousarray(pixels[::-1]).tobytes())
        self.texture.filter = (moderngl.LINEAR, moderngl.LINEAR)
        self.prog = renderer.program("fullscreen.vert", "wrap.frag", {})

    def __call__(self, tile: Tile, target: Target) -> None:
        """Draw ``tile`` of the view into ``target``."""
        ctx, prog = self.renderer.ctx, self.prog
        frame = Frame(self.view, tile, target, self.view.anchor_offset(self.anchor))
        target.fbo.use()
        ctx.viewport = (0, 0, tile.w, tile.h)
        ctx.disable(moderngl.BLEND)
        self.renderer.set_view_uniforms(prog, frame)
        self.texture.use(location=0)
        (ax, ay), (bx, by) = self.lattice
        inv = np.linalg.inv(np.array([[ax, bx], [ay, by]]))
        set_uniform(prog, "u_period", 0)
        set_uniform(prog, "u_tex_offset", tuple(float(v) for v in self.tex_offset))
        set_uniform(prog, "u_tex_scale", float(LOD_SAMPLES * self.view.scale))
        set_uniform(prog, "u_lattice", (float(ax), float(ay), float(bx), float(by)))
        set_uniform(prog, "u_to_lattice", tuple(float(v) for v in inv.T.reshape(-1)))
        set_uniform(prog, "u_samples", LOD_SAMPLES)
        self.renderer.fullscreen(prog).render(moderngl.TRIANGLES, vertices=3)

    def __enter__(self) -> PeriodTexture:
        return self

    def __exit__(self, *exc: object) -> None:
        self.texture.release()


def tv_window(view: View) -> tuple[float, float, float, float]:
    """The world rectangle a whole view shows."""
    (x0, y1), (x1, y0) = view.pixel_to_world(np.array([[0, 0], [view.width, view.height]]))
    return (float(x0), float(y0), float(x1), float(y1))


__all__ = ["LOD_PRIMITIVES", "LOD_SAMPLES", "PeriodTexture", "lod_wanted", "texture_view"]
