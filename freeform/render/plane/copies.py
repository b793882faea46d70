"""How a prepared pattern layer is instanced: drawn once (``DrawnOnce``), or a wallpaper's one
period drawn once per lattice translation, the copy being the GL instance (``PeriodCopies``,
``render.wallpaper.stamped``).

Both answer the same small questions of the layer's stroke and face buffers
(``render.plane.pattern``): which program variant (``defines``), how many vertex rows a run
takes (``rows_per_run``) and the attribute divisor of its rows (``divisor``), which extra
attributes a vertex array binds (``attributes``), how a run's instance row becomes its vertex
rows (``per_vertex``), and how runs and face triangles are drawn (``draw_runs``,
``draw_faces``).

With copies the ``COPIES 1`` programs are used: a run's rows are vertex rows (4 a run,
``instances.per_vertex``) drawn as indexed triangles (``instances.quad_indices``), the faces'
triangles are drawn once per copy, and a per-instance attribute ``a_copy_px`` (``view.glsl``)
shifts every copy by its translation in pixels, written once per view scale. ``set`` changes
the copies (per tile) without touching anything else.
"""

from __future__ import annotations

import moderngl
import numpy as np

from freeform.render.plane.instances import copy_offsets_px, per_vertex


class DrawnOnce:
    """A layer drawn as it is: one instance per run (4 vertices, a triangle strip), its faces'
    triangles once."""

    copies = None
    defines: dict = {}
    rows_per_run = 1
    divisor = "/i"

    def attributes(self) -> list:
        """Extra vertex-array bindings: none."""
        return []

    def per_vertex(self, rows: np.ndarray) -> np.ndarray:
        """A run's instance rows as the buffer takes them: as they are."""
        return rows

    def draw_runs(self, vao: moderngl.VertexArray, count: int, scale: float) -> None:
        """Every run once (``scale``: the view's pixels per world unit, unused)."""
        vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=count)

    def draw_faces(self, vao: moderngl.VertexArray, vertices: int, scale: float) -> None:
        """The faces' ``vertices`` (3 a triangle) once."""
        vao.render(moderngl.TRIANGLES, vertices=vertices)

    def objects(self) -> list:
        """The GL objects it owns: none."""
        return []

    def release(self) -> None:
        pass


class PeriodCopies:
    """A period drawn once per lattice translation in ``copies`` ((K,) complex, world units),
    each copy a GL instance (see the module docstring)."""

    defines = {"COPIES": 1}
    rows_per_run = 4
    divisor = "/v"

    def __init__(self, ctx: moderngl.Context, copies: np.ndarray) -> None:
        self.buffer = ctx.buffer(reserve=8)
        self.copies: np.ndarray = np.zeros(0, np.complex128)
        self._scale: float | None = None  # the view scale the buffer was written for
        self.set(copies)

    def set(self, copies: np.ndarray) -> None:
        """Draw these copies ((K,) complex) from the next draw on."""
        self.copies, self._scale = np.asarray(copies, np.complex128).reshape(-1), None

    def attributes(self) -> list:
        """The per-instance offset of the copy in pixels (``a_copy_px``)."""
        return [(self.buffer, "2f/i", "a_copy_px")]

    def per_vertex(self, rows: np.ndarray) -> np.ndarray:
        """A run's instance rows repeated for the 4 corners of its quad."""
        return per_vertex(rows)

    def upload(self, scale: float) -> int:
        """Write the copies' offsets in pixels at ``scale`` (once per scale); how many."""
        if self._scale != scale:
            px = copy_offsets_px(self.copies, scale)
            if self.buffer.size < max(px.nbytes, 8):
                self.buffer.orphan(max(px.nbytes, 8))
            if len(px):
                self.buffer.write(px.tobytes())
            self._scale = scale
        return len(self.copies)

    def draw_runs(self, vao: moderngl.VertexArray, count: int, scale: float) -> None:
        """Every run of every copy: two indexed triangles a run, an instance a copy."""
        if self.upload(scale):
            vao.render(moderngl.TRIANGLES, vertices=6 * count, instances=len(self.copies))

    def draw_faces(self, vao: moderngl.VertexArray, vertices: int, scale: float) -> None:
        """The faces' triangles once per copy."""
        if self.upload(scale):
            vao.render(moderngl.TRIANGLES, vertices=vertices, instances=len(self.copies))

    def objects(self) -> list:
        """The GL objects it owns: the offsets' buffer."""
        return [self.buffer]

    def release(self) -> None:
        self.buffer.release()


__all__ = ["DrawnOnce", "PeriodCopies"]
