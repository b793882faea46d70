"""The CPU half of putting a ``PatternLayer`` on the GPU: everything its first upload needs
that is computed rather than copied (pure numpy, no GL), so that it can run off the render
thread — the viewer's builder prepares the tables of a structure it has just rebuilt (a bowtie
barrel's X/PIC flip) and the render thread, adopting it, only creates and fills buffers
(``render.plane.live.scene_tables`` keeps them on ``structure.derived``; ``live.warm_drawing``).

``layer_tables(layer)`` gives, per layer: the runs' instance tables (gather rows, flags, the
local width factor at each run's ends), the visible faces, the face of every face vertex and a
triangulation made for the layer's points. ``LayerTables.triangles`` is a fresh copy each time
it is read: a ``FaceTriangles`` follows the points from frame to frame (it re-triangulates
faces that fold), so one drawing must not move the triangles of another.
"""

from __future__ import annotations

from copy import deepcopy
from dataclasses import dataclass

import numpy as np

from freeform.render.plane.instances import run_flags, run_gather
from freeform.render.scene.faces import FaceFill, FaceTriangles


@dataclass(frozen=True, eq=False)
class LayerTables:
    """What ``pattern.PreparedPattern`` uploads at its start, computed (see the module
    docstring).

    gather, flags : the runs' instance tables (None without a stroke)
    k : (R, 2) float32 local width factor at each run's ends (bands only, else None)
    faces : the visible faces (None: none); keep: (G,) bool which of the layer's faces they are
    face_of_vertex : (F,) int64 the face of every visible face vertex
    """

    gather: np.ndarray | None
    flags: np.ndarray | None
    k: np.ndarray | None
    faces: FaceFill | None
    keep: np.ndarray | None
    face_of_vertex: np.ndarray | None
    _triangles: FaceTriangles | None

    @property
    def triangles(self) -> FaceTriangles | None:
        """A copy of the triangulation made for the layer's points (each drawing moves its own)."""
        return self.triangulation(copy=True)

    def triangulation(self, copy: bool = True) -> FaceTriangles | None:
        """The triangulation made for the layer's points: a copy (tables kept for other
        drawings, as ``triangles``) or, for a caller that made these tables for itself, the
        one made here (no copy of a large table)."""
        if self._triangles is None or not copy:
            return self._triangles
        return deepcopy(self._triangles)


def width_factors(layer, gather: np.ndarray) -> np.ndarray:
    """(R, 2) float32: the layer's local width factor at the two ends of every run row."""
    ws = layer.width_scale
    k = np.ones((len(gather), 2)) if ws is None else np.asarray(ws)[gather[:, :2]]
    return k.astype(np.float32)


def layer_tables(layer) -> LayerTables:
    """The tables of one ``PatternLayer`` (pure: reads the layer only)."""
    gather = flags = k = None
    if layer.stroke is not None:
        bands = layer.stroke.kind == "bands"
        gather = run_gather(layer.runs, bands)
        fill = layer.strand_fill if bands else None
        flags = run_flags(layer.runs, fill, len(layer.stroke.fills))
        k = width_factors(layer, gather) if bands and len(gather) else None
    faces = layer.faces.visible() if layer.faces is not None else None
    faces = faces if faces is not None and faces.count else None
    keep = layer.faces.visible_mask() if layer.faces is not None else None
    fov = tri = None
    if faces is not None:
        fov = np.repeat(np.arange(faces.count), np.diff(faces.ptr))
        tri = FaceTriangles(faces.ptr, layer.points[faces.ids])
    return LayerTables(gather, flags, k, faces, keep, fov, tri)


def write_by_rows(buf, rows, n: int, step: int = 1 << 20) -> None:
    """Write ``rows(lo, hi)`` (an array of rows lo … hi − 1 of a table of ``n``) into the GL
    buffer ``buf`` one slice at a time, each after the last: the gathered temporaries stay a
    slice, not a table (the run and face tables of 100,000 points are hundreds of MB)."""
    offset = 0
    for lo in range(0, n, step):
        part = rows(lo, min(n, lo + step))
        buf.write(part, offset=offset)
        offset += part.nbytes


def write_triangles(buf, tri: np.ndarray) -> None:
    """A triangulation's ``(N, 3)`` vertex indices into an index buffer, as uint32."""
    write_by_rows(buf, lambda lo, hi: tri[lo:hi].astype(np.uint32), len(tri))


__all__ = ["LayerTables", "layer_tables", "width_factors", "write_by_rows", "write_triangles"]
