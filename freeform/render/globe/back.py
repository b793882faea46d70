"""The globe's back hemisphere: its lines drawn at half resolution into a texture that the body
pass brings in under the translucent body (globe_body.frag).

Seen only through the body, dimmed to a fifth, the far side is a faint hint: it is drawn as
lines only (no faces, no bands; an interlaced design's in its outline colour) and at half
resolution, a quarter of the fragments, which the body samples back up bilinearly, softening
it a little as a frosted body would. The lines keep the ink of the full-resolution strokes:

- thin ones (every live view: a 300-rosette globe at 1280×720 has lines of about a pixel) as
  GL lines (globe_line.vert: two vertices a run, no joints or coverage to compute). A one-pixel
  line at half resolution covers two image pixels across and lights about ``LINE_PX`` pixels
  per pixel of its length (one per step along its major axis: from 1 along an axis to 1/√2 on
  a diagonal), so its alpha is the line's width in image pixels over 2 ``LINE_PX``, times the
  foreshortening (globe.glsl's globe_k);
- wider ones (a print-sized PNG: from ``2 LINE_PX`` image pixels on, where that alpha would
  pass 1) as the front's anti-aliased strokes (pattern.vert with GLOBE 1) at half their width:
  a GL line would be a two-pixel staircase there.
"""

from __future__ import annotations

from dataclasses import replace

import moderngl
import numpy as np

from freeform.render.gl.target import set_uniform
from freeform.render.globe.fill import grown
from freeform.render.globe.view import GlobeView
from freeform.render.scene.records import CAPS, premultiplied

#: pixels a one-pixel GL line lights per pixel of its length, on average over directions
LINE_PX = 0.9


def half_view(view: GlobeView) -> GlobeView:
    """``view`` in an image of half the size (rounded up), the globe at half scale: the back
    hemisphere's texture (globe_body.frag samples it at full-image pixel × 0.5)."""
    w, h = view.size
    cx, cy = view.center_px
    return replace(
        view,
        size=((w + 1) // 2, (h + 1) // 2),
        radius_px=0.5 * view.radius_px,
        center_px=(0.5 * cx, 0.5 * cy),
    )


class GlobeBack:
    """The back hemisphere's texture and its two ways of drawing lines into it, for one
    ``GlobeDrawing`` (``lib``: its shader library; ``stroke``: the lines' style; ``n``: the
    number of runs; ``view_uniforms(prog, view)``: the drawing's projection uniforms)."""

    def __init__(self, ctx, lib, stroke, n: int, view_uniforms) -> None:
        self.ctx, self.stroke, self.view_uniforms = ctx, stroke, view_uniforms
        self.tex = self.fbo = None
        self._objs: list = []
        self.line_prog = lib.program("globe_line.vert", "globe_line.frag", {})
        self.line_buf = self._own(ctx.buffer(reserve=max(24 * n, 12)))
        self.line_vao = self._own(
            ctx.vertex_array(self.line_prog, [(self.line_buf, "3f", "a_pos3")])
        )
        self.stroke_prog = lib.program(
            "pattern.vert", "pattern.frag", {"BANDS": 0, "COVERAGE": 0, "GLOBE": 1}
        )
        self.stroke_buf = self._own(ctx.buffer(reserve=max(48 * n, 12)))
        self.flag_buf = self._own(ctx.buffer(reserve=max(4 * n, 4)))
        self.stroke_vao = self._own(
            ctx.vertex_array(
                self.stroke_prog,
                [
                    (self.stroke_buf, "3f 3f 3f 3f/i", "a_a3", "a_b3", "a_prev3", "a_next3"),
                    (self.flag_buf, "1i/i", "a_flags"),
                ],
            )
        )

    def _own(self, obj):
        self._objs.append(obj)
        return obj

    def draw(self, view: GlobeView, rows: np.ndarray, flags: np.ndarray, runs: np.ndarray) -> str:
        """Draw the back ``runs`` (indices into the runs' point ``rows (R, ≥ 4, 3)`` and
        ``flags (R,)``) of ``view`` (the full image's) into the cleared texture; which way
        ('lines' or 'strokes')."""
        self._target(view.size)
        width = 2.0 * self.stroke.half_width_px(float(view.radius_px))
        half = half_view(view)
        if width <= 2.0 * LINE_PX:
            ends = np.ascontiguousarray(rows[runs, :2])
            grown(self.line_buf, ends.nbytes).write(ends.tobytes())
            prog = self.line_prog
            self.view_uniforms(prog, half)
            ink = width / (2.0 * LINE_PX)
            set_uniform(prog, "u_color", tuple(ink * v for v in premultiplied(self.stroke.color)))
            self.line_vao.render(moderngl.LINES, vertices=2 * len(runs))
            return "lines"
        quads = np.ascontiguousarray(rows[runs, :4])
        grown(self.stroke_buf, quads.nbytes).write(quads.tobytes())
        grown(self.flag_buf, 4 * len(runs)).write(np.ascontiguousarray(flags[runs]).tobytes())
        prog, st = self.stroke_prog, self.stroke
        self.view_uniforms(prog, half)
        set_uniform(prog, "u_side", 0)
        set_uniform(prog, "u_half_width_px", 0.5 * width / 2.0)
        set_uniform(prog, "u_miter_limit", float(st.miter_limit))
        set_uniform(prog, "u_cap", CAPS[st.cap])
        set_uniform(prog, "u_color", premultiplied(st.color))
        self.stroke_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=len(runs))
        return "strokes"

    def _target(self, size: tuple[int, int]) -> None:
        """Bind the half-resolution texture (made on first use and when the image's size
        changes), cleared."""
        half = ((size[0] + 1) // 2, (size[1] + 1) // 2)
        if self.fbo is None or self.tex.size != half:
            self._release_target()
            self.tex = self.ctx.texture(half, 4, dtype="f1")
            self.tex.filter = (moderngl.LINEAR, moderngl.LINEAR)
            self.tex.repeat_x = self.tex.repeat_y = False
            self.fbo = self.ctx.framebuffer(color_attachments=[self.tex])
        self.fbo.use()
        self.ctx.viewport = (0, 0, *half)
        self.fbo.clear(0.0, 0.0, 0.0, 0.0)

    def bind(self, prog) -> None:
        """The texture as the body program's ``u_back`` (texture unit 0) and its scale."""
        self.tex.use(0)
        set_uniform(prog, "u_back", 0)
        tw, th = self.tex.size
        set_uniform(prog, "u_back_uv", (0.5 / tw, 0.5 / th))

    def _release_target(self) -> None:
        if self.fbo is not None:
            self.fbo.release()
            self.tex.release()
        self.fbo = self.tex = None

    def release(self) -> None:
        """Free the texture and the buffers (safe to call twice)."""
        self._release_target()
        for obj in reversed(self._objs):
            obj.release()
        self._objs = []


__all__ = ["LINE_PX", "GlobeBack", "half_view"]
