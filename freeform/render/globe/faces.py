"""The globe's face triangles (no GL): each face triangulated in the tangent plane at its
centroid, and, per τ/θ frame, the check that no triangle has folded.

A face on the sphere is a spherical polygon whose corners are unit vectors; its triangles are
drawn as flat chords (globe_fill.vert). The plane's ``faces.FaceTriangles`` keeps one slot of
m − 2 triangles per face, re-triangulating (fan, then earcut) the faces whose triangles fold
when the vertices move. On the sphere its charts are the tangent planes at the centroids, axes
(e1, e2) with e1 × e2 = n the outward centroid direction, so a face counter-clockwise seen
from outside stays counter-clockwise (``tangent_charts``). The signed area of a triangle in its
chart is ((b − a) × (c − a)) · n, orthographic projection along n keeping exactly that
component, so the per-frame fold check needs no chart: ``SphereFaceTriangles`` computes it in
3D, in one compiled pass (``folded3``), and builds charts only for the faces earcut must fill
(measured at ``sphere --points 300``, 64,368 face vertices: all charts and the plane's check
took 9.6 ms a frame).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.compiled import kernel, warm_up
from freeform.render.scene.faces import FaceTriangles


def tangent_charts(points3: np.ndarray, ptr: np.ndarray) -> np.ndarray:
    """``(F,) complex128``: each face's vertices in the tangent plane at its centroid, axes
    (e1, e2) with e1 × e2 the outward normal, so a face counter-clockwise seen from outside stays
    counter-clockwise (``faces.FaceTriangles`` triangulates and checks folds in these charts)."""
    ptr = np.asarray(ptr, dtype=np.int64)
    m = np.diff(ptr)
    face = np.repeat(np.arange(len(m)), m)
    c = np.add.reduceat(points3, ptr[:-1], axis=0) if len(points3) else np.zeros((0, 3))
    c /= np.maximum(np.linalg.norm(c, axis=1, keepdims=True), 1e-300)
    # e1: any unit tangent (the larger of two candidate cross products), e2 = c × e1
    t = np.cross(c, np.array([0.0, 0.0, 1.0]))
    alt = np.cross(c, np.array([1.0, 0.0, 0.0]))
    small = np.linalg.norm(t, axis=1) < 0.5
    t[small] = alt[small]
    e1 = t / np.linalg.norm(t, axis=1, keepdims=True)
    e2 = np.cross(c, e1)
    p = points3
    return np.einsum("ij,ij->i", p, e1[face]) + 1j * np.einsum("ij,ij->i", p, e2[face])


@kernel
def folded3(p, ptr, tri, face_of_tri, eps):  # pragma: no cover - compiled
    """(G,) bool: faces with a triangle whose signed area in the face's chart,
    ((b − a) × (c − a)) · n over |n| for the centroid direction n, is below −eps times the
    squared lengths of its two edges from a (``faces.FaceTriangles.folded``'s tolerance)."""
    g = len(ptr) - 1
    n = np.zeros((g, 3))
    for f in range(g):
        for i in range(ptr[f], ptr[f + 1]):
            n[f, 0] += p[i, 0]
            n[f, 1] += p[i, 1]
            n[f, 2] += p[i, 2]
        s = np.sqrt(n[f, 0] ** 2 + n[f, 1] ** 2 + n[f, 2] ** 2)
        if s > 0.0:
            n[f, 0] /= s
            n[f, 1] /= s
            n[f, 2] /= s
    out = np.zeros(g, dtype=np.bool_)
    for k in range(len(tri)):
        a, b, c = tri[k, 0], tri[k, 1], tri[k, 2]
        f = face_of_tri[k]
        u0, u1, u2 = p[b, 0] - p[a, 0], p[b, 1] - p[a, 1], p[b, 2] - p[a, 2]
        v0, v1, v2 = p[c, 0] - p[a, 0], p[c, 1] - p[a, 1], p[c, 2] - p[a, 2]
        area = (
            (u1 * v2 - u2 * v1) * n[f, 0]
            + (u2 * v0 - u0 * v2) * n[f, 1]
            + (u0 * v1 - u1 * v0) * n[f, 2]
        )
        if area < -eps * (u0 * u0 + u1 * u1 + u2 * u2 + v0 * v0 + v1 * v1 + v2 * v2):
            out[f] = True
    return out


class SphereFaceTriangles(FaceTriangles):
    """``faces.FaceTriangles`` over face vertices on the sphere: ``update(p3)`` takes the
    ``(F, 3)`` unit vectors, checks folds in 3D and charts only when something folded."""

    def __init__(self, ptr: np.ndarray, p3: np.ndarray) -> None:
        super().__init__(ptr, tangent_charts(np.asarray(p3, np.float64), ptr))

    def folded(self, z: np.ndarray) -> np.ndarray:
        if np.iscomplexobj(z):  # a chart: the plane's check
            return super().folded(z)
        return folded3(z, self.ptr, self.tri, self.face_of_tri, 1e-9)

    def update(self, z: np.ndarray, exact=None) -> bool:
        """Re-triangulate the faces that folded: ``z`` either charts (complex) or the face
        vertices' unit vectors ``(F, 3)``, charted only for the faces earcut must fill."""
        if np.iscomplexobj(z):
            return super().update(z, exact)
        p3 = np.ascontiguousarray(z, dtype=np.float64)
        bad = self.folded(p3) & ~self.stuck
        if not bad.any():
            return False
        self.retriangulate(bad, p3, lambda faces: self._charts(p3, faces))
        return True

    def _charts(self, p3: np.ndarray, faces: np.ndarray) -> np.ndarray:
        """(F,) complex: the tangent charts of ``faces`` (zero elsewhere)."""
        lo, hi = self.ptr[faces], self.ptr[faces + 1]
        idx = np.concatenate([np.arange(a, b) for a, b in zip(lo, hi, strict=True)])
        sub = np.concatenate([[0], np.cumsum(hi - lo)])
        z = np.zeros(len(p3), np.complex128)
        z[idx] = tangent_charts(p3[idx], sub)
        return z


@warm_up
def _warm_up() -> None:
    p = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    folded3(p, np.array([0, 3]), np.array([[0, 1, 2]]), np.array([0]), 1e-9)


__all__ = ["SphereFaceTriangles", "folded3", "tangent_charts"]
