"""The pattern layer as data: strands (``runs.StrandNet`` and their straight ``runs.Runs``),
optional faces and the point table of one frame, with the stroke that draws them. No GL:
``render.scene.compose`` makes these of a design, ``render.scene.layers`` of explicit geometry,
and ``render.plane.pattern`` puts one on the GPU.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from freeform.render.plane.runs import Runs, StrandNet, build_runs
from freeform.render.scene.faces import FaceFill
from freeform.render.style.stroke import StrokeStyle


@dataclass(frozen=True, eq=False)
class PatternLayer:
    """Strands (as ``StrandNet`` + ``Runs``), optional faces, and this frame's point table.

    points : (T,) complex128 — the point table all ids index
    stroke : how strands are drawn (None: faces only)
    faces : filled faces under the strokes (None: none)
    strand_fill : (S,) int64 band fill index per strand (None: 0 for all)
    width_scale : (T,) float64 bands: a factor on the half-width, outline and gap at every
                  point of the table, interpolated along each run (``--band-width local``;
                  None: 1 everywhere). Fixed per structure, like the ids.
    copies : (K,) complex128 a wallpaper's period drawn once per lattice translation, as GL
             instances (``render.wallpaper.stamped``; the prepared layer's ``set_copies`` changes
             them per tile); None: drawn once, as it is
    """

    net: StrandNet
    runs: Runs
    points: np.ndarray
    stroke: StrokeStyle | None = None
    faces: FaceFill | None = None
    strand_fill: np.ndarray | None = None
    width_scale: np.ndarray | None = None
    copies: np.ndarray | None = None

    @property
    def needs_msaa(self) -> bool:
        """Faces are triangles whose edges only multisampling smooths: a layer with visible
        faces asks for it (strokes compute their own exact coverage either way)."""
        return self.faces is not None and bool(self.faces.visible_mask().any())

    def bounds(self) -> tuple[float, float, float, float] | None:
        """World bounds of the strands grown by the stroke's half-width (None when empty)."""
        ids = self.net.ids
        if self.faces is not None:
            ids = np.concatenate([ids, self.faces.ids])
        if not len(ids):
            return None
        z = self.points[ids]
        st = self.stroke
        grow = st.half_width if st is not None and st.units == "world" else 0.0
        return (
            float(z.real.min() - grow),
            float(z.imag.min() - grow),
            float(z.real.max() + grow),
            float(z.imag.max() + grow),
        )

    def pad_px(self) -> float:
        """Pixels to keep free around the bounds: a half-width given in pixels."""
        st = self.stroke
        return st.half_width if st is not None and st.units == "px" else 0.0

    def with_points(self, points: np.ndarray) -> PatternLayer:
        """The same layer for another frame's point table."""
        return replace(self, points=np.asarray(points, dtype=np.complex128))

    def with_frame(self, points: np.ndarray, colors: np.ndarray | None = None) -> PatternLayer:
        """The same layer for another frame's point table and (if given) face colours."""
        faces = self.faces
        if colors is not None and faces is not None:
            faces = FaceFill(faces.ptr, faces.ids, colors)
        return replace(self, points=np.asarray(points, dtype=np.complex128), faces=faces)


def pattern_layer(
    net: StrandNet,
    points: np.ndarray,
    stroke: StrokeStyle | None,
    faces: FaceFill | None = None,
    strand_fill: np.ndarray | None = None,
    runs: Runs | None = None,
) -> PatternLayer:
    """A ``PatternLayer``, building the runs if not given (the GPU layer splits runs where the
    points bend them; ``vector.strand_pieces`` callers use ``runs.split_bent``)."""
    points = np.asarray(points, dtype=np.complex128).reshape(-1)
    runs = runs if runs is not None else build_runs(net)
    return PatternLayer(net, runs, points, stroke, faces, strand_fill)


__all__ = ["PatternLayer", "pattern_layer"]
