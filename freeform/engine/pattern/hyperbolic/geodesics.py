"""Drawing geodesics: every drawn segment of a hyperbolic design subdivided along its geodesic.

In the Poincaré disk a geodesic segment is an arc of a circle orthogonal to the rim (or a piece
of a diameter). The renderer and the vector writers draw straight runs between point-table
points, so a hyperbolic design is drawn over a *virtual* point table: the design's points, then
k − 1 points inside each drawn segment, on its geodesic. The strands, crossings and faces are
re-indexed over it once per structure (:func:`refine`); a frame only computes the virtual points
(:meth:`Refinement.points`, one vectorised pass), so τ and θ animate as in the plane.

Points on a segment. Between Poincaré points p and q, the point at fraction s ∈ (0, 1) of the
hyperbolic length (:func:`geodesic_points`); even steps of hyperbolic length are even in the
picture to first order and never bunch the pieces at one end.

How many pieces. The sagitta of an arc (its largest distance from its chord) falls with the
square of the number of pieces; a segment whose geodesic midpoint lies δ from its chord's
midpoint, of chord length L, gets k = ceil(sqrt(δ / (SAGITTA · L))) pieces (at most MAX_PIECES),
so that no piece strays more than SAGITTA of its segment's length from its arc: under a pixel
for a segment drawn 1000 pixels long, whatever the zoom. k is fixed per structure (from the
reference geometry): a frame's point count never changes.

Straight vertices. Every vertex of the refined strands is a bend of the polyline (however
slight), so none is marked straight: each piece is its own run, with its joints (the runs'
contract, ``render.plane.runs``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.pattern.hyperbolic.lorentz import from_origin, to_origin
from freeform.engine.records import frozen

#: each piece stays within this fraction of its segment's chord length from the true arc
SAGITTA = 1e-3
#: most pieces one segment is cut into
MAX_PIECES = 24
#: every subdivided point lies on its segment's circle orthogonal to the rim to this (relative
#: to the circle's radius; absolute on a diameter)
ORTHOGONAL_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class Refinement:
    """The virtual point table of a subdivided drawing.

    n_points : T, the design's point count (virtual ids [0, T) are the design's points)
    a, b (W,) int64, s (W,) float64 : virtual point T + i lies on the geodesic from point a[i]
                                      to point b[i], at hyperbolic fraction s[i]
    """

    n_points: int
    a: np.ndarray
    b: np.ndarray
    s: np.ndarray

    def points(self, pts: np.ndarray) -> np.ndarray:
        """(T + W,) complex: the design's Poincaré points ``pts (T,)`` and the virtual ones."""
        return np.concatenate([pts, geodesic_points(pts[self.a], pts[self.b], self.s)])

    def values(self, v: np.ndarray) -> np.ndarray:
        """(T + W,) a per-point value ``v (T,)`` (a local band width) on the virtual table, the
        virtual points' interpolated between their segment's ends."""
        v = np.asarray(v, np.float64)
        return np.concatenate([v, (1 - self.s) * v[self.a] + self.s * v[self.b]])


def geodesic_points(p: np.ndarray, q: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(W,) complex: the points at hyperbolic fraction s of the geodesics from p to q
    (Poincaré points, all (W,)): in the frame of p (``lorentz.to_origin``) the geodesic is the
    ray to w = q's image, and the point at fraction s of its length 2 artanh|w| is
    tanh(s artanh|w|) w/|w|, moved back."""
    w = to_origin(p, q)
    r = np.abs(w)
    with np.errstate(invalid="ignore", divide="ignore"):
        step = np.where(r > 0, np.tanh(s * np.arctanh(r)) / r, s)
    return from_origin(p, step * w)


def pieces(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(E,) int64: how many pieces the geodesic segments p → q (Poincaré points) are drawn in
    (module docstring)."""
    mid = geodesic_points(p, q, np.full(len(p), 0.5))
    delta = np.abs(mid - 0.5 * (p + q))
    length = np.abs(q - p)
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.ceil(np.sqrt(delta / (SAGITTA * length)))
    k = np.where(np.isfinite(k), k, 1)
    return np.clip(k, 1, MAX_PIECES).astype(np.int64)


@dataclass(frozen=True, eq=False)
class Edges:
    """The distinct drawn edges of a point table and their subdivision.

    key (E,) int64 sorted   a · T + b for each edge a < b
    start (E,) int64        virtual id of its first interior point (then k − 1 in order a → b)
    k (E,) int64            its pieces
    """

    key: np.ndarray
    start: np.ndarray
    k: np.ndarray


def _edges(pairs: np.ndarray, n_points: int, ref: np.ndarray) -> tuple[Edges, Refinement]:
    """The distinct undirected edges among ``pairs (M, 2)`` and their refinement at the
    reference points ``ref (T,)``."""
    lo, hi = pairs.min(axis=1), pairs.max(axis=1)
    key = np.unique(lo * n_points + hi)
    a, b = key // n_points, key % n_points
    k = pieces(ref[a], ref[b])
    inner = k - 1
    start = n_points + np.concatenate([[0], np.cumsum(inner)[:-1]]) if len(k) else inner
    e = np.repeat(np.arange(len(k)), inner)
    j = np.arange(int(inner.sum())) - np.repeat(start - n_points, inner) + 1
    refinement = Refinement(
        n_points=n_points,
        a=frozen(a[e]),
        b=frozen(b[e]),
        s=frozen(j / np.repeat(k, inner).astype(np.float64)),
    )
    return Edges(key=key, start=start, k=k), refinement


def _refine_cycles(ptr: np.ndarray, ids: np.ndarray, closed: np.ndarray, edges: Edges, n: int):
    """Chains ``ids`` (CSR ``ptr``; ``closed`` ones wrap) with each edge's interior points
    inserted: (new ptr, new ids, old vertex → new vertex index within its chain)."""
    counts = np.diff(ptr)
    chain = np.repeat(np.arange(len(counts)), counts)
    local = np.arange(len(ids)) - ptr[chain]
    last = local == counts[chain] - 1
    nxt_i = np.where(last, ptr[chain], np.arange(len(ids)) + 1)
    has_edge = ~last | closed[chain]  # the edge from this vertex to the next one
    a = ids
    b = ids[np.minimum(nxt_i, max(len(ids) - 1, 0))] if len(ids) else ids
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    pos = np.searchsorted(edges.key, lo * n + hi)
    pos = np.minimum(pos, max(len(edges.key) - 1, 0))
    inner = np.where(has_edge & (a != b), edges.k[pos] - 1, 0) if len(edges.key) else 0 * ids
    size = 1 + inner  # each vertex, then its edge's interior points
    new_ptr = np.concatenate([[0], np.cumsum(np.bincount(chain, size, len(counts)))]).astype(
        np.int64
    )
    off = np.cumsum(size) - size  # where each old vertex lands (global)
    new_ids = np.empty(int(size.sum()), np.int64)
    new_ids[off] = ids
    rows = np.repeat(np.arange(len(ids)), inner)
    j = np.arange(len(rows)) - np.repeat(np.cumsum(inner) - inner, inner) + 1
    forward = a[rows] < b[rows]
    kk = edges.k[pos[rows]] if len(rows) else rows
    step = np.where(forward, j, kk - j)
    new_ids[off[rows] + j] = edges.start[pos[rows]] + step - 1
    return new_ptr, new_ids, off - new_ptr[chain]


def refine(strand_ptr, strand_ids, closed, over, under, face_ptr, face_ids, ref: np.ndarray):
    """The strands (CSR ``strand_ptr``, ``strand_ids``, ``closed``), their crossings
    ``over``/``under`` ((C, 2) [strand, k]) and faces (CSR ``face_ptr``, ``face_ids``, closed
    chains) over the virtual point table of the design whose reference Poincaré points are
    ``ref (T,)``. Returns (strand_ptr, strand_ids, over, under, face_ptr, face_ids,
    :class:`Refinement`)."""
    n = len(ref)
    sp, si, sc = (np.asarray(v) for v in (strand_ptr, strand_ids, closed))
    fp, fi = np.asarray(face_ptr), np.asarray(face_ids)
    pairs = [_chain_pairs(sp, si, sc), _chain_pairs(fp, fi, np.ones(len(fp) - 1, bool))]
    pairs = np.concatenate(pairs)
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    edges, refinement = _edges(pairs, n, ref)
    nsp, nsi, where = _refine_cycles(sp, si, sc, edges, n)
    nfp, nfi, _ = _refine_cycles(fp, fi, np.ones(len(fp) - 1, bool), edges, n)

    def moved(c):
        c = np.asarray(c, np.int64).reshape(-1, 2)
        return np.stack([c[:, 0], where[sp[c[:, 0]] + c[:, 1]]], 1) if len(c) else c

    return nsp, nsi, moved(over), moved(under), nfp, nfi, refinement


def _chain_pairs(ptr: np.ndarray, ids: np.ndarray, closed: np.ndarray) -> np.ndarray:
    """(M, 2) the consecutive id pairs of every chain (wrapping where closed)."""
    counts = np.diff(ptr)
    chain = np.repeat(np.arange(len(counts)), counts)
    local = np.arange(len(ids)) - ptr[chain]
    last = local == counts[chain] - 1
    nxt = np.where(last, ptr[chain], np.arange(len(ids)) + 1)
    keep = ~last | closed[chain]
    if not len(ids):
        return np.zeros((0, 2), np.int64)
    return np.stack([ids[keep], ids[nxt[keep]]], 1).astype(np.int64)
