"""The instancing hooks of a prepared pattern layer (``pattern._PreparedPattern``): a
wallpaper's one period drawn once per lattice translation, the copy being the GL instance
(``render.wallpaper.stamped``).

A layer prepared with ``PatternLayer.copies`` uses the ``COPIES 1`` programs: its run rows are
vertex rows (4 a run, ``instances.per_vertex``) drawn as indexed triangles
(``instances.quad_indices``), its faces' triangles are drawn once per copy, and a per-instance
attribute ``a_copy_px`` (``view.glsl``) shifts every copy by its translation in pixels, written
once per view scale. ``set_copies`` changes the copies (per tile) without touching the rest.
"""

from __future__ import annotations

import moderngl
import numpy as np

from freeform.render.gl.target import Frame
from freeform.render.plane.instances import copy_offsets_px, per_vertex


class Copies:
    """Mixin of ``_PreparedPattern``: ``copy_buf`` is None (drawn once) or the copies' buffer."""

    copy_buf = None
    copies: np.ndarray | None = None
    _copies_px: float | None = None

    def set_copies(self, copies: np.ndarray) -> None:
        """Draw the layer once per lattice translation in ``copies`` ((K,) complex) from now on
        (a layer prepared with ``copies``)."""
        self.copies, self._copies_px = np.asarray(copies, np.complex128).reshape(-1), None

    def _copy_attr(self) -> list:
        return [] if self.copy_buf is None else [(self.copy_buf, "2f/i", "a_copy_px")]

    def _per_vertex(self, rows: np.ndarray) -> np.ndarray:
        return rows if self.copy_buf is None else per_vertex(rows)

    def _write_copies(self, scale: float) -> int:
        """Upload the copies' offsets in pixels at this scale (once per scale); how many."""
        if self._copies_px != scale:
            px = copy_offsets_px(self.copies, scale)
            if self.copy_buf.size < max(px.nbytes, 8):
                self.copy_buf.orphan(max(px.nbytes, 8))
            if len(px):
                self.copy_buf.write(px.tobytes())
            self._copies_px = scale
        return len(self.copies)

    def _render_runs(self, vao, frame: Frame) -> None:
        """Every run once (an instance each) or, with copies, every run of every copy."""
        if self.copy_buf is None:
            vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.count)
        elif self._write_copies(frame.view.scale):
            vao.render(moderngl.TRIANGLES, vertices=6 * self.count, instances=len(self.copies))
