"""A design's geometry as numpy arrays: what the library's :class:`freeform.Design` hands out and
the design file's derived geometry holds (docs/formats.md, ``--with-geometry``).

Points are rows of D coordinates: D = 2 (x, y) in the plane and the Poincaré disk, D = 3 (unit
vectors x, y, z) on the sphere. Lists of different lengths (strands, faces, polygons) are one
array of points and the offsets of each list in it (``ptr``: list i is ``points[ptr[i]:ptr[i +
1]]``), with a column per list for what it is; ``len()``, indexing and iteration give the lists.

- rosettes: a structured array, one row per drawn rosette (:func:`rosettes`);
- strands: :class:`Strands` (points, ptr, closed);
- crossings: a structured array, one row per crossing (:func:`crossings`), indexing the strands;
- faces: :class:`Faces` (points, ptr, kind, parity), the faces of the strands' arrangement;
- polygons: :class:`Polygons` (points, ptr, kind, vertex), the patch's drawn polygons at τ.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from freeform.engine.pattern.patch import CYCLIC, KIND_NAMES
from freeform.engine.pattern.strands import REGION_NAMES


def rosette_dtype(dim: int) -> np.dtype:
    """The rows of :func:`rosettes`: ``vertex`` (int64, the circle of the complex), ``order``
    (int64, the number of star points), ``center`` (float64 (dim,)), ``radius`` (float64: the
    circle's radius; on the sphere its angular radius in radians)."""
    return np.dtype(
        [
            ("vertex", np.int64),
            ("order", np.int64),
            ("center", np.float64, (dim,)),
            ("radius", np.float64),
        ]
    )


def crossing_dtype(dim: int) -> np.dtype:
    """The rows of :func:`crossings`: ``point`` (float64 (dim,)), ``over`` and ``under`` (int64
    (2,) each: [strand, k], the strand passing over or under and the index of the crossing among
    its points)."""
    return np.dtype(
        [("point", np.float64, (dim,)), ("over", np.int64, (2,)), ("under", np.int64, (2,))]
    )


@dataclass(frozen=True, eq=False)
class Ragged:
    """Lists of points in one array: list i is ``points[ptr[i]:ptr[i + 1]]``.

    points : (P, D) float64
    ptr    : (N + 1,) int64, ptr[0] = 0 and ptr[-1] = P
    """

    points: np.ndarray
    ptr: np.ndarray

    def __len__(self) -> int:
        return len(self.ptr) - 1

    def __getitem__(self, i: int) -> np.ndarray:
        """(m, D) float64: the points of list ``i``."""
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"index {i} out of range for {n} lists")
        i %= n
        return self.points[self.ptr[i] : self.ptr[i + 1]]

    def __iter__(self) -> Iterator[np.ndarray]:
        for i in range(len(self)):
            yield self[i]

    @property
    def sizes(self) -> np.ndarray:
        """(N,) int64: the number of points of each list."""
        return np.diff(self.ptr)

    def __repr__(self) -> str:
        return f"<{type(self).__name__}: {len(self)}, {len(self.points)} points>"


@dataclass(frozen=True, eq=False, repr=False)
class Strands(Ragged):
    """The strands: each a polyline through the motifs' points (a periodic design's strands cut
    where they leave the period cell, each piece moved into the base cell, as the design file
    lists them).

    closed : (N,) bool, whether strand i closes on itself (its last point joins its first)
    """

    closed: np.ndarray


@dataclass(frozen=True, eq=False, repr=False)
class Faces(Ragged):
    """The faces of the strands' arrangement, as closed polygons.

    kind   : (N,) str, "star", "petal" or "other"
    parity : (N,) int64, 0 or 1: the two colours of the arrangement
    """

    kind: np.ndarray
    parity: np.ndarray


@dataclass(frozen=True, eq=False, repr=False)
class Polygons(Ragged):
    """The patch's drawn polygons (paper §4.3) at the design's τ, counter-clockwise.

    kind   : (N,) str, "cyclic" (a rosette's polygon), "pentagon" or "hexagon" (fillers)
    vertex : (N,) int64, the circle of a cyclic polygon; -1 for a filler
    """

    kind: np.ndarray
    vertex: np.ndarray


def _xy(z: np.ndarray) -> np.ndarray:
    """(n,) complex → (n, 2) float64; rows of 3 coordinates stay as they are."""
    z = np.asarray(z)
    if np.iscomplexobj(z):
        return np.stack([z.real, z.imag], 1)
    return np.asarray(z, np.float64).reshape(len(z), -1)


def _dim(d) -> int:
    return 3 if d.is_globe else 2


def rosettes(d) -> np.ndarray:
    """(R,) structured array of ``rosette_dtype``: every drawn rosette of the engine design
    ``d``."""
    s = d.structure
    verts = np.flatnonzero(s.kept)
    out = np.zeros(len(verts), rosette_dtype(_dim(d)))
    out["vertex"] = verts
    out["order"] = s.patch.sizes[s.patch.cyclic_of_vertex[verts]]
    out["center"] = np.asarray(s.packing.centers)[verts].reshape(len(verts), -1)
    out["radius"] = np.asarray(s.packing.radii)[verts]
    return out


def strands(d) -> Strands:
    """The strands of the engine design ``d`` (see :class:`Strands`)."""
    st = d.structure.strands
    if d.is_globe or not d.periodic:
        return Strands(_xy(d.strand_points()), np.asarray(st.ptr, np.int64), st.closed.copy())
    pieces, _ = d.strand_listing()
    ptr = np.concatenate([[0], np.cumsum([len(p) for p, _ in pieces])]).astype(np.int64)
    pts = np.concatenate([p for p, _ in pieces]) if pieces else np.zeros(0, complex)
    return Strands(_xy(pts), ptr, np.array([c for _, c in pieces], bool))


def crossings(d) -> np.ndarray:
    """(C,) structured array of ``crossing_dtype``: where two strands cross, which passes
    over and which under (indices into :func:`strands`)."""
    st = d.structure.strands
    if d.is_globe or not d.periodic:
        over, under = np.asarray(st.over, np.int64), np.asarray(st.under, np.int64)
    else:
        _, where = d.strand_listing()
        over = where[st.ptr[st.over[:, 0]] + st.over[:, 1]]
        under = where[st.ptr[st.under[:, 0]] + st.under[:, 1]]
    lines = strands(d)
    out = np.zeros(len(over), crossing_dtype(_dim(d)))
    if len(over):
        out["point"] = lines.points[lines.ptr[over[:, 0]] + over[:, 1]]
        out["over"], out["under"] = over, under
    return out


def faces(d) -> Faces:
    """The faces of the arrangement of the engine design ``d`` (see :class:`Faces`)."""
    st = d.structure.strands
    if d.is_globe:
        pts = np.asarray(d.geometry.points3)[st.face_ids]
    else:
        pts = _xy(d.geometry.points[st.face_ids] + st.face_shift)
    kind = np.array(REGION_NAMES)[np.asarray(st.face_kind, np.int64)]
    return Faces(pts, np.asarray(st.face_ptr, np.int64), kind, np.asarray(st.face_parity, np.int64))


def polygons(d) -> Polygons:
    """The drawn polygons of the patch of the engine design ``d`` at its τ (see
    :class:`Polygons`)."""
    s = d.structure
    p = s.patch
    z = s.sphere_patch.points(d.tau) if d.is_globe else p.points(d.tau)
    g = np.asarray(s.motifs.drawn_polys, np.int64)
    lo, hi = p.poly_ptr[g], p.poly_ptr[g + 1]
    ptr = np.concatenate([[0], np.cumsum(hi - lo)]).astype(np.int64)
    idx = np.repeat(lo - ptr[:-1], hi - lo) + np.arange(ptr[-1])
    kind = np.array(KIND_NAMES)[np.asarray(p.kind[g], np.int64)]
    vertex = np.where(p.kind[g] == CYCLIC, p.vertex[g], -1).astype(np.int64)
    return Polygons(_xy(z[idx]), ptr, kind, vertex)
