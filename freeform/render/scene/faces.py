"""Faces over a point table: their colours (``FaceFill``) and a triangulation that follows
the points from frame to frame (``FaceTriangles``). Pure numpy (mapbox_earcut where a fan fails).

Triangulations. Faces keep their vertices while τ and θ move, but a triangulation made for one
shape may fold over for another (a concave face whose reflex corner moves). ``FaceTriangles``
keeps a fixed number of triangles per face (m − 2), checks their orientation each frame in one
vectorised pass and re-triangulates only the faces that folded (the sturdiest fan from one of
its vertices when one works, else mapbox_earcut).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.compiled import kernel, warm_up
from freeform.engine.geometry import cross, dot
from freeform.render.errors import RenderError


@dataclass(frozen=True, eq=False)
class FaceFill:
    """Faces over the point table and their colours.

    ptr : (G+1,) int64 — face g is ``ids[ptr[g]:ptr[g+1]]``, counter-clockwise
    ids : (F,) int64 — point-table ids of the face vertices
    colors : (G, 4) float64 — straight-alpha colour of each face (alpha 0: not drawn)
    """

    ptr: np.ndarray
    ids: np.ndarray
    colors: np.ndarray

    def __post_init__(self) -> None:
        ptr = np.asarray(self.ptr, dtype=np.int64)
        ids = np.asarray(self.ids, dtype=np.int64)
        col = np.asarray(self.colors, dtype=np.float64).reshape(-1, 4)
        if ptr[0] != 0 or ptr[-1] != len(ids) or np.any(np.diff(ptr) < 0):
            raise ValueError("faces: ptr must be non-decreasing from 0 to len(ids)")
        if len(col) != len(ptr) - 1:
            raise ValueError("faces: one colour per face")
        for name, v in (("ptr", ptr), ("ids", ids), ("colors", col)):
            object.__setattr__(self, name, v)

    @property
    def count(self) -> int:
        """Number of faces G."""
        return int(len(self.ptr) - 1)

    def visible_mask(self) -> np.ndarray:
        """(G,) bool: the faces with a colour (alpha > 0) and at least three vertices."""
        return (self.colors[:, 3] > 0) & (np.diff(self.ptr) >= 3)

    def visible(self) -> FaceFill:
        """Only the faces with a colour (alpha > 0) and at least three vertices."""
        keep = self.visible_mask()
        if keep.all():
            return self
        sizes = np.diff(self.ptr)[keep]
        ptr = np.concatenate([[0], np.cumsum(sizes)])
        pick = np.repeat(keep, np.diff(self.ptr))
        return FaceFill(ptr, self.ids[pick], self.colors[keep])


@kernel
def folded_faces(z, tri, face_of_tri, faces, eps):  # pragma: no cover - compiled
    """(faces,) bool: the faces with a triangle (rows of ``tri (N, 3)``, indices into
    ``z (F,) complex``) whose doubled signed area is below −eps times the squared lengths of
    its two edges from its first vertex, computed in ``z``'s precision (``eps`` of its real
    type): one pass, where numpy took three gathers and six temporaries per triangle."""
    out = np.zeros(faces, dtype=np.bool_)
    for k in range(len(tri)):
        a = z[tri[k, 0]]
        e1 = z[tri[k, 1]] - a
        e2 = z[tri[k, 2]] - a
        a2 = e1.real * e2.imag - e1.imag * e2.real
        n = e1.real * e1.real + e1.imag * e1.imag + (e2.real * e2.real + e2.imag * e2.imag)
        if a2 < -eps * n:
            out[face_of_tri[k]] = True
    return out


def _xy(z: np.ndarray) -> np.ndarray:
    return np.stack([z.real, z.imag], axis=-1)


class FaceTriangles:
    """A triangulation of every face with a fixed slot of m − 2 triangles per face.

    ptr : (G+1,) face CSR over face vertices 0 … F−1 (indices are face-vertex indices, not
    point ids). ``tri`` is ``(sum(m−2), 3) int64``; a face that earcut cannot fill completely
    (a self-touching polygon) pads its slot with degenerate triangles.
    """

    def __init__(self, ptr: np.ndarray, z: np.ndarray) -> None:
        self.ptr = np.asarray(ptr, dtype=np.int64)
        m = np.diff(self.ptr)
        self.slot = np.concatenate([[0], np.cumsum(np.maximum(m - 2, 0))])
        self.face_of_tri = np.repeat(np.arange(len(m)), np.maximum(m - 2, 0))
        self.tri = self._fan(np.arange(int(self.slot[-1])))
        self.stuck = np.zeros(len(m), dtype=bool)  # faces no triangulation fills cleanly
        self.update(z)

    def _fan(self, rows: np.ndarray) -> np.ndarray:
        """(len(rows), 3) the fan from each face's first vertex in the triangle slots ``rows``
        (made when needed, not kept: 150 MB at 100,000 points)."""
        face = self.face_of_tri[rows]
        first = self.ptr[face]
        j = rows - self.slot[face]
        return np.stack([first, first + j + 1, first + j + 2], axis=1)

    def folded(self, z: np.ndarray) -> np.ndarray:
        """Faces with a triangle of negative area for face-vertex positions ``z (F,) complex``
        (complex64 is enough: the tolerance follows the precision), in one compiled pass."""
        eps = 1e-5 if z.dtype == np.complex64 else 1e-9
        real = np.float32 if z.dtype == np.complex64 else np.float64
        z = np.ascontiguousarray(z, dtype=np.complex64 if real is np.float32 else np.complex128)
        return folded_faces(z, self.tri, self.face_of_tri, len(self.ptr) - 1, real(eps))

    def update(self, z: np.ndarray, exact=None) -> bool:
        """Re-triangulate the faces that folded for positions ``z``; whether any changed.

        exact : optional callable giving the float64 positions (``z`` itself by default), used
        only when something must be re-triangulated.
        """
        bad = self.folded(z) & ~self.stuck
        if not bad.any():
            return False
        self.retriangulate(bad, exact() if exact is not None else z)
        return True

    def retriangulate(self, bad: np.ndarray, z: np.ndarray, chart=None) -> None:
        """Re-triangulate the faces ``bad`` (G,) bool at positions ``z`` (what ``folded``
        takes); ``chart(faces)``: the positions the new triangles are chosen in (``z`` by
        default), for a caller whose ``z`` are not plane coordinates (render.globe.faces).

        Each face gets the fan that folds least (:meth:`_best_fans`), earcut only where every
        fan folds: a star's fan from its first vertex has triangles of nearly zero area that
        fold back and forth as τ and θ move, and the sturdiest fan stays good frame after frame.
        """
        faces = np.flatnonzero(bad)
        zc = z if chart is None else chart(faces)
        for g in self._best_fans(faces, zc):
            self.tri[self.slot[g] : self.slot[g + 1]] = self._earcut(g, zc)
        self.stuck = self.folded(z)  # self-intersecting faces: retried when they come good

    def _best_fans(self, faces: np.ndarray, z: np.ndarray) -> np.ndarray:
        """Give each of ``faces`` the fan, from one of its vertices, whose thinnest triangle
        (signed area over the squared lengths of its two edges from the apex, ``folded``'s
        measure) is the widest, where that fan does not fold; the faces whose fans all fold.
        Vectorised per face size: (faces, m apexes, m − 2 triangles)."""
        eps = 1e-5 if z.dtype == np.complex64 else 1e-9
        sizes = np.diff(self.ptr)[faces]
        left = []
        for m in np.unique(sizes[sizes >= 3]):
            fs = faces[sizes == m]
            apex = np.arange(m)[None, :, None]
            j = np.arange(m - 2)[None, None, :]
            first = self.ptr[fs][:, None, None]
            a = np.broadcast_to(first + apex, (len(fs), m, m - 2))
            b = first + (apex + j + 1) % m
            c = first + (apex + j + 2) % m
            e1, e2 = z[b] - z[a], z[c] - z[a]
            norm = dot(e1, e1) + dot(e2, e2)
            with np.errstate(divide="ignore", invalid="ignore"):
                worst = np.where(norm > 0, cross(e1, e2) / norm, 0.0).min(axis=2)
            best = worst.argmax(axis=1)
            pick = np.arange(len(fs))
            good = worst[pick, best] >= -eps
            rows = self.slot[fs[good]][:, None] + np.arange(m - 2)
            k = best[good]
            g = pick[good]
            self.tri[rows] = np.stack([a[g, k], b[g, k], c[g, k]], axis=-1)
            left.append(fs[~good])
        return np.concatenate(left) if left else np.zeros(0, np.int64)

    def _earcut(self, g: int, z: np.ndarray) -> np.ndarray:
        try:
            import mapbox_earcut  # imported here: only filled faces need it
        except ImportError as exc:
            raise RenderError(
                "filling faces needs mapbox_earcut: pip install mapbox-earcut"
            ) from exc
        a, b = int(self.ptr[g]), int(self.ptr[g + 1])
        m = b - a
        xy = _xy(z[a:b])
        idx = mapbox_earcut.triangulate_float64(xy, np.array([m], dtype=np.uint32))
        idx = np.asarray(idx, dtype=np.int64).reshape(-1, 3)[: m - 2] + a
        if len(idx) < m - 2:
            pad = np.full((m - 2 - len(idx), 3), a, dtype=np.int64)
            idx = np.concatenate([idx, pad])
        return idx

    def release_stuck(self) -> None:
        """Forget which faces could not be filled cleanly (call when the shape changed a lot)."""
        self.stuck[:] = False


@warm_up
def _warm_up() -> None:
    tri = np.array([[0, 1, 2]], dtype=np.int64)
    for z in (np.array([0, 1, 1j], np.complex64), np.array([0, 1, 1j], np.complex128)):
        folded_faces(z, tri, np.zeros(1, np.int64), 1, z.real.dtype.type(1e-5))
