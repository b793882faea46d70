"""Strands, crossings and faces on the sphere.

The strands' chains and the interlacing are combinatorial (:mod:`freeform.engine.pattern.strands`
never looks at coordinates for them), so the planar passes run unchanged on the sphere's motif
tables; the record is the planar :class:`~.strands.Strands` with every shift zero. Only the faces of
the arrangement need geometry: around each vertex the out-going half-edges are ordered
counter-clockwise seen from outside, by the angle of each edge's tangent at the vertex in a tangent
basis (e1, e2 = p × e1) there, and the face left of u→v continues with the first half-edge clockwise
after v→u, as in the plane. A sphere has no outer face: every face is kept (each is
counter-clockwise seen from outside). The faces are the cycles of that successor, numbered by their
lowest half-edge and listed from it (:func:`cycles`).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.geometry import cross3, dot3, unit3
from freeform.engine.pattern.motifs import Motifs
from freeform.engine.pattern.strands import (
    OTHER,
    PETAL,
    STAR,
    Strands,
    _chains,
    _interlace,
    _segments,
    _two_colour,
)


def _tangent_angles(origin: np.ndarray, dest: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Angle of each half-edge origin → dest at its origin, counter-clockwise from outside: in
    a tangent basis (e1, e2 = p × e1) at each point p, the angle of q's tangent part, which has
    the same e1, e2 components as q itself (both are orthogonal to p)."""
    axis = np.eye(3)[np.argmin(np.abs(pts), axis=1)]
    e1 = unit3(cross3(pts, axis))
    e2 = cross3(pts, e1)
    q = pts[dest]
    return np.arctan2(dot3(q, e2[origin]), dot3(q, e1[origin]))


def sphere_faces(a: np.ndarray, b: np.ndarray, pts: np.ndarray):
    """Faces of the arrangement of geodesic segments a[s]–b[s] on the sphere (half-edge 2s
    runs a→b, 2s+1 back). Returns (face_of, ptr, ids): the face of each half-edge and the
    faces' CSR of point ids, counter-clockwise seen from outside."""
    n = len(a)
    h = np.arange(2 * n)
    s = h >> 1
    origin = np.where(h & 1, b[s], a[s])
    dest = np.where(h & 1, a[s], b[s])
    ang = _tangent_angles(origin, dest, pts)
    ring = np.lexsort((ang, origin))  # counter-clockwise around each vertex
    o_sorted = origin[ring]
    first = np.r_[True, o_sorted[1:] != o_sorted[:-1]]
    start = np.flatnonzero(first)
    count = np.diff(np.r_[start, len(ring)])
    group_start = np.repeat(start, count)
    pos = np.arange(len(ring))
    prev = np.where(first, group_start + np.repeat(count, count) - 1, pos - 1)
    cw = np.empty(2 * n, np.int64)
    cw[ring] = ring[prev]  # the clockwise neighbour: the previous one counter-clockwise
    succ = cw[h ^ 1]
    order, label, ptr = cycles(succ)
    return label, ptr, origin[order]


def cycles(succ: np.ndarray):
    """The cycles of the permutation ``succ``, numbered by their lowest element and each listed
    from it: (order, label, ptr) with ``order[ptr[f]:ptr[f+1]]`` the elements of cycle f in
    succession and ``label`` the cycle of each element. Pointer jumping (faces are short: a
    few rounds), so no compiled walk is needed.
    """
    m = len(succ)
    if not m:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(1, np.int64)
    low = np.arange(m)
    jump = np.asarray(succ, np.int64)
    while True:  # low[i]: the least element within 2^k steps of i; constant on a cycle at the end
        low = np.minimum(low, low[jump])
        if np.array_equal(low[succ], low):
            break
        jump = jump[jump]
    pred = np.empty(m, np.int64)
    pred[succ] = np.arange(m)
    is_head = low == np.arange(m)
    dist = np.where(is_head, 0, 1)  # steps back to the cycle's head, by jumping over predecessors
    back = np.where(is_head, np.arange(m), pred)
    while not is_head[back].all():
        dist = dist + np.where(is_head[back], 0, dist[back])
        back = np.where(is_head[back], back, back[back])
    order = np.lexsort((dist, low))
    heads = np.flatnonzero(is_head)
    label = np.searchsorted(heads, low)
    ptr = np.concatenate([[0], np.cumsum(np.bincount(label, minlength=len(heads)))])
    return order, label, ptr


def build_sphere_strands(mt: Motifs, pts3: np.ndarray) -> Strands:
    """Strands, crossings and faces of a sphere's motif tables; ``pts3`` (T, 3) is one
    evaluated point table, used only to order the half-edges around each vertex."""
    segs = _segments(mt)
    if segs.off_a.any() or segs.off_b.any():
        raise AssertionError("sphere strands: a frame offset (the stand-in has no frames)")
    ptr, ids, shift, closed, seg_strand, seg_pos, seg_dir = _chains(segs)
    over, under, conflicts = _interlace(segs, seg_strand, seg_pos, seg_dir, ptr, closed)
    face_of, fptr, fids = sphere_faces(segs.a, segs.b, np.asarray(pts3, np.float64))
    nf = len(fptr) - 1
    kind = np.full(nf, OTHER, np.int8)
    for halfs, k in ((segs.left_petal, PETAL), (segs.left_star, STAR)):
        kind[face_of[halfs]] = k
    parity = _two_colour(nf, face_of[0::2], face_of[1::2]).astype(np.int8)
    seal = _sealed
    return Strands(
        ptr=seal(ptr),
        ids=seal(ids),
        shift=seal(shift),
        closed=seal(closed),
        cross_id=seal(segs.cross_pt),
        over=seal(over),
        under=seal(under),
        conflicts=conflicts,
        face_ptr=seal(fptr),
        face_ids=seal(fids),
        face_shift=seal(np.zeros(len(fids), np.complex128)),
        face_kind=seal(kind),
        face_parity=seal(parity),
    )


def _sealed(a) -> np.ndarray:
    out = np.ascontiguousarray(a)
    out.flags.writeable = False
    return out
