"""The thin-band path of a prepared pattern layer (``pattern._PreparedPattern``): bands too
narrow on screen for a ribbon (``render.style.band_widths``) are drawn as lines of one colour, which
costs less than half as much per pixel as a band with its outline, cuts and gaps."""

from __future__ import annotations

import numpy as np

from freeform.render.gl.target import Frame, set_uniform
from freeform.render.plane.runs import CLIP_SLOTS
from freeform.render.scene.records import CAPS, premultiplied
from freeform.render.style.band_widths import band_line_below_px

#: bands with a half-width below this many pixels are drawn as lines in their mean colour
#: (with an outline minimum, below ``band_line_below_px`` too)
LOD_BAND_PX = 0.75


class ThinBands:
    """Mixin of ``_PreparedPattern``: when its bands are thin, and how they are then drawn."""

    #: bands thinner than this are drawn as lines (``LOD_BAND_PX``; a period texture drawn k
    #: times finer sets k times it on its layers)
    thin_px = LOD_BAND_PX
    _thin_vao = None
    _thin_vao_for = None

    def _thin(self, scale: float) -> bool:
        """Whether the bands are drawn as lines at ``scale`` pixels per world unit."""
        st = self.stroke
        if st.kind != "bands" or len(st.fills) != 1:
            return False
        # thin_px is k times LOD_BAND_PX in a period texture drawn k times finer: so is the
        # pixel rule
        k = self.thin_px / LOD_BAND_PX
        lod = max(self.thin_px, k * band_line_below_px(st.min_px) if st.outline > 0 else 0.0)
        ws = self.layer.width_scale  # local widths: thin only if the widest band is
        kmax = 1.0 if ws is None or not len(ws) else float(np.max(ws))
        return st.half_width * scale * kmax < lod

    def _draw_thin_bands(self, renderer, frame: Frame) -> None:
        """Bands thinner than ``2 · LOD_BAND_PX`` pixels: their outline, cuts and gaps are
        below a pixel, so they are drawn as lines (butt ends) in the band's mean colour (fill
        and outline mixed by area), which costs less than half as much per pixel."""
        if self._thin_vao is None or self._thin_vao_for is not self.run_vao:
            if self._thin_vao is not None:
                self._objs.remove(self._thin_vao)
                self._thin_vao.release()
            copies = {} if self.copy_buf is None else {"COPIES": 1}
            self.thin_prog = renderer.program(
                "pattern.vert", "pattern.frag", {"BANDS": 0, "COVERAGE": 0, **copies}
            )
            pad, d = f"{16 * CLIP_SLOTS}x", "/i" if self.copy_buf is None else "/v"
            ibo = {"index_buffer": self.run_ibo, "index_element_size": 4} if copies else {}
            self._thin_vao = self._own(
                self.ctx.vertex_array(
                    self.thin_prog,
                    [
                        (self.run_buf, f"4f 4f {pad}{d}", "a_ab", "a_nbr"),
                        (self.flag_buf, "1i" + d, "a_flags"),
                        *self._copy_attr(),
                    ],
                    **ibo,
                )
            )
            self._thin_vao_for = self.run_vao
        st, prog, scale = self.stroke, self.thin_prog, frame.view.scale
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
        self._render_runs(self._thin_vao, frame)
