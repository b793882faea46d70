"""Bands too narrow on screen for a ribbon (``render.style.band_widths``), drawn as lines of one
colour: a pass of the prepared layer's strokes (``pattern.StrokeBuffers``) that costs less than
half as much per pixel as a band with its outline, cuts and gaps.

``ThinBands`` owns its program and vertex array (over the strokes' own run buffers, remade when
those are reallocated); the strokes ask it ``wanted(stroke, width_scale, scale)`` per draw and,
if so, ``draw(renderer, frame, strokes)`` draws them instead of the band program.
"""

from __future__ import annotations

import numpy as np

from freeform.render.gl.target import Frame, set_uniform
from freeform.render.plane.runs import CLIP_SLOTS
from freeform.render.scene.records import CAPS, premultiplied
from freeform.render.style.band_widths import band_line_below_px
from freeform.render.style.stroke import StrokeStyle

#: bands with a half-width below this many pixels are drawn as lines in their mean colour
#: (with an outline minimum, below ``band_line_below_px`` too)
LOD_BAND_PX = 0.75


class ThinBands:
    """When a layer's bands are thin on screen, and how they are then drawn.

    fineness : texels per device pixel of the image being drawn (1; a period texture drawn k
    times finer, ``render.wallpaper.period_texture``, sets k): the thresholds scale with it,
    so bands are drawn as lines where the image's are.
    """

    #: bands thinner than this (times ``fineness``) are drawn as lines (``LOD_BAND_PX``)
    thin_px = LOD_BAND_PX

    def __init__(self) -> None:
        self.fineness = 1.0
        self.prog = None
        self.vao = None
        self._for = None  # the strokes' vertex array the one here shares buffers with

    def wanted(self, stroke: StrokeStyle, width_scale: np.ndarray | None, scale: float) -> bool:
        """Whether bands of ``stroke`` (local width factors ``width_scale (T,)`` or None) are
        drawn as lines at ``scale`` pixels per world unit."""
        if stroke.kind != "bands" or len(stroke.fills) != 1:
            return False
        thin_px = self.fineness * self.thin_px
        k = thin_px / LOD_BAND_PX  # the pixel rule scales as the threshold does
        lod = max(thin_px, k * band_line_below_px(stroke.min_px) if stroke.outline > 0 else 0.0)
        ws = width_scale  # local widths: thin only if the widest band is
        kmax = 1.0 if ws is None or not len(ws) else float(np.max(ws))
        return stroke.half_width * scale * kmax < lod

    def draw(self, renderer, frame: Frame, strokes) -> None:
        """Draw ``strokes`` (a ``pattern.StrokeBuffers`` of bands thinner than ``2 ·
        LOD_BAND_PX`` pixels) as lines with butt ends in the band's mean colour (fill and
        outline mixed by area): their outline, cuts and gaps are below a pixel."""
        if self.vao is None or self._for is not strokes.vao:
            self._bind(renderer, strokes)
        st, prog, scale = strokes.stroke, self.prog, frame.view.scale
        # the outline's share at its drawn width (at least ``min_px``): thin bands read as lines
        # of the outline colour rather than pale ones that vanish on a pale ground
        hw, o, _ = st.band_px(scale)
        k = min(o / max(hw, 1e-9), 1.0)
        fill, line = np.array(premultiplied(st.fills[0])), np.array(premultiplied(st.outline_color))
        renderer.set_view_uniforms(prog, frame)
        set_uniform(prog, "u_half_width_px", hw)
        set_uniform(prog, "u_miter_limit", float(st.miter_limit))
        set_uniform(prog, "u_cap", CAPS["butt"])
        set_uniform(prog, "u_color", tuple(float(v) for v in (1 - k) * fill + k * line))
        strokes.instancing.draw_runs(self.vao, strokes.count, scale)

    def _bind(self, renderer, strokes) -> None:
        """The line program's vertex array over the strokes' run buffers (the band rows hold
        the cut after a, b, prev and next: skipped)."""
        self.release()
        inst = strokes.instancing
        self.prog = renderer.program(
            "pattern.vert", "pattern.frag", {"BANDS": 0, "COVERAGE": 0, **inst.defines}
        )
        pad, d = f"{16 * CLIP_SLOTS}x", inst.divisor
        ibo = {}
        if strokes.ibo is not None:
            ibo = {"index_buffer": strokes.ibo, "index_element_size": 4}
        self.vao = renderer.ctx.vertex_array(
            self.prog,
            [
                (strokes.buf, f"4f 4f {pad}{d}", "a_ab", "a_nbr"),
                (strokes.flag_buf, "1i" + d, "a_flags"),
                *inst.attributes(),
            ],
            **ibo,
        )
        self._for = strokes.vao

    def objects(self) -> list:
        """The GL objects it owns: its vertex array, once made."""
        return [] if self.vao is None else [self.vao]

    def release(self) -> None:
        if self.vao is not None:
            self.vao.release()
            self.vao = self._for = None


__all__ = ["LOD_BAND_PX", "ThinBands"]
