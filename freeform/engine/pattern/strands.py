"""Strands, crossings, interlacing and faces (docs/architecture.md), built once, evaluated per
frame.

Strands. Motif segments join end to end: at a star point x and a filler apex p two segments
meet and the strand turns; at an edge midpoint four segment ends meet, and each pairs with the
one pointing the opposite way (the segment leaning toward its edge's end on one side continues as
the one leaning toward the other side's edge end, which is the same corner), so strands run
straight through. Star segments are split where they cross inside the star (at y), which makes
every crossing a vertex of both strands. The pairing is combinatorial: it never looks at
coordinates. In a bowtie barrel that draws the perfect X (motifs.XCross) the two apexes near
o and o' are one point, the X's crossing: there the strands run straight through (m5 → c → m2,
m0 → c → m3) and cross, instead of turning.

Chains. A strand is a chain of *directed* segments: from each directed segment the link of its exit
end leads to the next. Strands are the components of that linking and are walked from their heads
(an open strand from its lowest free end, a closed one from its lowest-numbered segment, stopping
before it comes round) in one compiled linear pass (:mod:`freeform.engine.pattern.walks`; vectorised
pointer jumping took log2(L) passes of random gathers and a sort).

Interlacing. Walking along a strand, crossings alternate over and under, and each crossing has
one strand over. Both are constraints "these two passes differ" on a graph whose nodes are the
passes (two per crossing): 2-colour it breadth-first (compiled), one component at a time. It is
bipartite for these drawings (every vertex of the arrangement has even degree); any conflict is
counted, not hidden.

Faces. Trace the planar graph of split segments: at every vertex sort the outgoing half-edges by
angle; the face to the left of u→v continues with the first half-edge clockwise after v→u.
Faces are 2-coloured across edges. A face is a *star* (the centre of a rosette: left of x→y),
a *petal* (left of y→m, it holds a polygon vertex of the rosette) or *other*. The angles come from
one reference geometry; the combinatorics hold while τ and θ move.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.errors import LimitError
from freeform.engine.pattern import walks
from freeform.engine.pattern.motifs import Motifs
from freeform.engine.progress import report

STAR, PETAL, OTHER = 0, 1, 2
REGION_NAMES = ("star", "petal", "other")


@dataclass(frozen=True, eq=False)
class Strands:
    """Strand, crossing and face structure; coordinates are gathers from the point table.

    ptr (T+1,), ids (P,)       strand vertices (point-table ids), CSR by strand
    shift (P,) complex         vertex = point + shift (unwraps frames on a torus; 0 in the plane)
    closed (T,) bool           closed strands list each vertex once (no repeat of the first);
                               on a torus a strand that advances by a period is open, its last
                               vertex its first translated by that period
    cross_id (C,)              point-table id of each crossing
    over, under (C, 2)         [strand, k]: k is the index of the crossing among the strand's
                               vertices
    conflicts                  crossings where alternation could not be satisfied (0 expected)
    face_ptr (G+1,), face_ids  faces of the arrangement (counter-clockwise), point-table ids,
    face_shift                 and their shifts
    face_kind (G,)             STAR, PETAL or OTHER
    face_parity (G,)           0/1, adjacent faces differ
    """

    ptr: np.ndarray
    ids: np.ndarray
    shift: np.ndarray
    closed: np.ndarray
    cross_id: np.ndarray
    over: np.ndarray
    under: np.ndarray
    conflicts: int
    face_ptr: np.ndarray
    face_ids: np.ndarray
    face_shift: np.ndarray
    face_kind: np.ndarray
    face_parity: np.ndarray

    @property
    def n_strands(self) -> int:
        return len(self.closed)

    @property
    def n_faces(self) -> int:
        return len(self.face_kind)


# ----------------------------------------------------------------------------- segments


@dataclass(frozen=True)
class _Segs:
    a: np.ndarray  # start point (canonical id)
    b: np.ndarray  # end point
    off_a: np.ndarray  # (N,) complex: canonical point + off = the point in the segment's frame
    off_b: np.ndarray  # (both empty in the plane, where every offset is 0)
    link: np.ndarray  # (2N,) end joined to each end (end 2s is s's start, 2s+1 its end) or -1
    cross_pt: np.ndarray  # (C,) canonical point of each crossing
    cross_j: np.ndarray  # (C, 2, 2) the two junctions (pairs of ends) that cross there
    left_star: np.ndarray  # half-edges (2s + side) with a rosette centre on their left
    left_petal: np.ndarray  # half-edges with a petal on their left


def _segments(mt: Motifs) -> _Segs:
    """The drawn segments: their ends (point ids, and frames on a torus), how their ends join
    into strands, and the junctions that cross (:class:`_Segs`)."""
    nb = _numbering(mt)
    a, b, off_a, off_b = _ends(mt, nb)
    link, cross_pt, cross_j = _junctions(mt, nb)
    return _Segs(
        a=a,
        b=b,
        off_a=off_a,
        off_b=off_b,
        link=link,
        cross_pt=cross_pt,
        cross_j=cross_j,
        left_star=2 * nb.A1,
        left_petal=2 * nb.B2,
    )


@dataclass(frozen=True, eq=False)
class _Numbering:
    """How the drawn segments are numbered, in blocks. Per drawn star edge e (its index among
    them: ``slot``, -1 for an undrawn star edge): A1 = x_e→y_e, A2 = y_e→m_next,
    B1 = x_e→y_prev, B2 = y_prev→m_prev; then per filler edge e: C1 = m_e→p_e,
    C2 = p_e→m_next. Point ids: ``y_id`` of the drawn star edges' crossings, ``canon`` of each
    filler edge's midpoint (shared with the polygon across it; ``coff`` its frame offset on a
    torus, else None), ``apex_id`` of each filler apex; ``xo``, ``xp`` the filler edges whose
    apexes are a perfect X's crossing at o and o' (one point, o's id)."""

    drawn: np.ndarray
    slot: np.ndarray
    A1: np.ndarray
    A2: np.ndarray
    B1: np.ndarray
    B2: np.ndarray
    C1: np.ndarray
    C2: np.ndarray
    y_id: np.ndarray
    canon: np.ndarray
    coff: np.ndarray | None
    apex_id: np.ndarray
    xo: np.ndarray
    xp: np.ndarray


def _numbering(mt: Motifs) -> _Numbering:
    S, Q = mt.n_star, mt.n_fill
    de = np.flatnonzero(mt.drawn_star)  # drawn star edges
    nd = len(de)
    slot = np.full(S, -1, np.int64)
    slot[de] = np.arange(nd)
    A1, A2, B1, B2 = (np.arange(nd) + k * nd for k in range(4))
    fe = np.arange(Q)
    canon, coff = _canonical_midpoints(mt)
    # a bowtie barrel's perfect X: its apexes at o (edge 5) and o' (edge 2) are one point, the
    # crossing; use o's point id for both
    drawn_x = mt.x.own[:, 0] >= 0
    xo, xp = mt.x.own[drawn_x, 2], mt.x.own[drawn_x, 3]
    apex_id = 3 * S + Q + fe
    apex_id[xp] = 3 * S + Q + xo
    return _Numbering(
        drawn=de,
        slot=slot,
        A1=A1,
        A2=A2,
        B1=B1,
        B2=B2,
        C1=4 * nd + fe,
        C2=4 * nd + Q + fe,
        y_id=2 * S + de,
        canon=canon,
        coff=coff,
        apex_id=apex_id,
        xo=xo,
        xp=xp,
    )


def _ends(mt: Motifs, nb: _Numbering):
    """(a, b, off_a, off_b): each segment's start and end point ids, written in place block by
    block, and on a torus the offsets that carry them into the segment's frame (both empty in
    the plane)."""
    S, Q = mt.n_star, mt.n_fill
    de = nb.drawn
    nd = len(de)
    x_id, y_id = S + de, nb.y_id
    nxt, prv = mt.s_next[de], mt.s_prev[de]
    n = 4 * nd + 2 * Q
    a, b = np.empty(n, np.int64), np.empty(n, np.int64)
    a[nb.A1], a[nb.A2], a[nb.B1], a[nb.B2] = x_id, y_id, x_id, 2 * S + prv
    b[nb.A1], b[nb.A2], b[nb.B1], b[nb.B2] = y_id, nxt, 2 * S + prv, prv
    base = 4 * nd
    canon, coff, apex_id = nb.canon, nb.coff, nb.apex_id
    a[base : base + Q], a[base + Q :] = canon, apex_id
    b[base : base + Q], b[base + Q :] = apex_id, canon[mt.f_next]
    if coff is not None and coff.any():  # a torus: segments see shared midpoints from frames
        zero_s, zero_q = np.zeros(4 * nd, np.complex128), np.zeros(Q, np.complex128)
        off_a = np.concatenate([zero_s, coff, zero_q])
        off_b = np.concatenate([zero_s, zero_q, coff[mt.f_next]])
    else:  # the plane: every offset is 0, and none is stored
        off_a = off_b = np.zeros(0, np.complex128)
    return a, b, off_a, off_b


def _junctions(mt: Motifs, nb: _Numbering):
    """(link, cross_pt, cross_j): the end joined to each segment end (end 2s is s's start,
    2s + 1 its end; -1 for a free end), the point of each crossing and the two junctions
    (pairs of ends) that cross there."""
    Q = mt.n_fill
    A1, A2, B1, B2, C1, C2 = nb.A1, nb.A2, nb.B1, nb.B2, nb.C1, nb.C2
    xo, xp, slot = nb.xo, nb.xp, nb.slot
    link = np.full(2 * (4 * len(nb.drawn) + 2 * Q), -1, np.int64)

    def join(e1, e2):
        link[e1], link[e2] = e2, e1

    start, end = lambda s: 2 * s, lambda s: 2 * s + 1  # noqa: E731
    join(start(A1), start(B1))  # at x_e
    join(end(A1), start(A2))  # at y_e, along x_e → m_next
    nslot = slot[mt.s_next[nb.drawn]]
    join(end(B1[nslot]), start(B2[nslot]))  # at y_e, along x_next → m_e
    turn = np.ones(Q, bool)
    turn[xo] = turn[xp] = False
    join(end(C1[turn]), start(C2[turn]))  # at the apex
    # at an X the strands run straight through the crossing: m5 → c → m2 and m0 → c → m3
    join(end(C1[xo]), end(C1[xp]))
    join(start(C2[xo]), start(C2[xp]))
    # midpoints: toward-end pairs with toward-end, toward-start with toward-start
    f_plus, f_minus = start(C1), end(C2[mt.f_prev])
    ts = mt.fill_twin_star
    to_star = np.flatnonzero((ts >= 0) & mt.drawn_star[np.maximum(ts, 0)])
    t = ts[to_star]
    s_plus = end(B2[slot[mt.s_next[t]]])  # the segment y_t → m_t coming from x_next(t)
    s_minus = end(A2[slot[mt.s_prev[t]]])  # the segment y_prev(t) → m_t
    join(f_plus[to_star], s_plus)
    join(f_minus[to_star], s_minus)
    tf = mt.fill_twin_fill
    ff = np.flatnonzero((tf >= 0) & (np.arange(Q) < tf))
    join(f_plus[ff], f_plus[tf[ff]])
    join(f_minus[ff], f_minus[tf[ff]])

    cross_pt = np.concatenate([nb.y_id, nb.canon[to_star], nb.canon[ff], nb.apex_id[xo]])
    # the two junctions (pairs of ends) crossing at each point, block by block as cross_pt
    cross_j = np.empty((len(cross_pt), 2, 2), np.int64)
    lo = 0
    for (j0a, j0b), (j1a, j1b) in (
        ((end(A1), start(A2)), (end(B1[nslot]), start(B2[nslot]))),
        ((f_plus[to_star], s_plus), (f_minus[to_star], s_minus)),
        ((f_plus[ff], f_plus[tf[ff]]), (f_minus[ff], f_minus[tf[ff]])),
        ((end(C1[xo]), end(C1[xp])), (start(C2[xo]), start(C2[xp]))),
    ):
        hi = lo + len(j0a)
        cross_j[lo:hi, 0, 0], cross_j[lo:hi, 0, 1] = j0a, j0b
        cross_j[lo:hi, 1, 0], cross_j[lo:hi, 1, 1] = j1a, j1b
        lo = hi
    return link, cross_pt, cross_j


def _canonical_midpoints(mt: Motifs):
    """Point id of each filler edge's midpoint, shared with the drawn polygon across it, and
    the offset carrying that point into the filler's own frame (nonzero only on a torus; None
    where the patch has no frames, the plane)."""
    S, Q = mt.n_star, mt.n_fill
    own = 3 * S + np.arange(Q)
    canon = own.copy()
    ts, tf = mt.fill_twin_star, mt.fill_twin_fill
    star = (ts >= 0) & mt.drawn_star[np.maximum(ts, 0)]
    canon[star] = ts[star]
    other = (tf >= 0) & (3 * S + tf < own)
    canon[other] = 3 * S + tf[other]
    if not mt.patch.twin_shift.any():
        return canon, None
    off = np.zeros(Q, np.complex128)
    shift = mt.patch.twin_shift[mt.fill_edge]  # twin's coordinates + shift = ours
    off[star] = shift[star]
    off[other] = shift[other]
    return canon, off


# ----------------------------------------------------------------------------- chains


def _chains(segs: _Segs):
    """Order the segments into strands. Returns (ptr, ids, closed, seg_strand, seg_pos,
    seg_dir) where seg_pos is each segment's index in its strand and seg_dir 0 if it is
    traversed a→b."""
    link = segs.link
    # strands are the components of the graph segment - segment through linked ends, walked
    # as directed segments d = 2s + dir (dir 0: entered at its start end) from their heads:
    # the lowest free end of an open strand, the start end of the lowest segment of a closed
    # one (which stops before re-entering its head segment); strand after strand
    d, length, has_free = walks.walk_chains(link)
    n_str = len(length)
    ptr_seg = np.concatenate([[0], np.cumsum(length)])
    first = ptr_seg[:-1]
    framed = len(segs.off_a) > 0  # a torus; in the plane all offsets are 0 (and not stored)
    if framed:
        strand = np.repeat(np.arange(n_str), length)
        seg, dirn = d // 2, d % 2
        off_in = np.where(dirn == 0, segs.off_a[seg], segs.off_b[seg])
        off_out = np.where(dirn == 0, segs.off_b[seg], segs.off_a[seg])
        # Unwrap across frames (a torus): a junction is one canonical point seen from two
        # segments' frames; the next segment's frame moves by the difference of the offsets.
        step = np.zeros(len(d), np.complex128)
        step[1:] = off_out[:-1] - off_in[1:]
        step[first] = 0
        csum = np.cumsum(step)
        frame = csum - csum[first][strand]
        out_shift = off_out + frame
        # a strand closed on the torus may still advance by a period vector in the plane
        last = ptr_seg[1:] - 1
        period = out_shift[last] - off_in[first]
        advances = ~has_free & (np.abs(period) > 1e-9 * (1 + np.abs(out_shift).max(initial=0)))
        open_ = has_free | advances
    else:
        open_ = has_free
    # vertices: the entry of the first segment (open), then every exit (closed: the last exit
    # is the first vertex again and is not repeated)
    nverts = length + open_
    ptr = np.concatenate([[0], np.cumsum(nverts)])
    ids, seg_strand, seg_pos, seg_dir = walks.strand_tables(segs.a, segs.b, d, ptr_seg, ptr, open_)
    shift = np.zeros(ptr[-1], np.complex128)  # in the plane every frame is the same
    if framed:
        pos_in = np.arange(len(d)) - ptr_seg[strand]
        shift[ptr[strand] + pos_in + open_[strand]] = out_shift
        shift[ptr[:-1][open_]] = off_in[first[open_]]
    return ptr, ids, shift, ~open_, seg_strand, seg_pos, seg_dir


# ----------------------------------------------------------------------------- interlacing


def _interlace(segs, seg_strand, seg_pos, seg_dir, ptr, closed):
    """(over, under, conflicts): [strand, k] per crossing, alternating along every strand."""
    nc = len(segs.cross_pt)
    if not nc:
        z = np.zeros((0, 2), np.int64)
        return z, z, 0
    # pass 2c + i: junction i of crossing c, at vertex k of its strand (compiled: one loop,
    # which also places the passes in order along the strands)
    passes_strand, passes_k, order = walks.crossing_passes(
        segs.cross_j, seg_strand, seg_pos, seg_dir, closed, ptr
    )
    npass = 2 * nc
    if len(order) != npass:  # a vertex passed twice, which these drawings never do: sort
        order = np.lexsort((passes_k, passes_strand))
    # constraints: the two passes of a crossing differ, consecutive passes along a strand too
    colour, conflicts = walks.alternate(order, passes_strand, closed)
    conflicts = int(conflicts)
    over_first = colour[0::2] == 0
    over, under = np.empty((nc, 2), np.int64), np.empty((nc, 2), np.int64)
    for col, val in ((0, passes_strand), (1, passes_k)):
        a, b = val[0::2], val[1::2]
        over[:, col] = np.where(over_first, a, b)
        under[:, col] = np.where(over_first, b, a)
    return over, under, conflicts


def _two_colour(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """0/1 per node with u-v edges joining different colours where possible (BFS depth parity
    from the lowest node of each component)."""
    u, v = (np.ascontiguousarray(x, np.int64) for x in (u, v))
    return walks.edge_parity(n, u, v)


# ----------------------------------------------------------------------------- faces


def _faces(segs: _Segs, pts: np.ndarray):
    """Trace the faces of the planar graph. Returns (ptr, ids, shift, kind, parity) for the
    bounded counter-clockwise faces."""
    n = len(segs.a)
    if not n:
        z = np.zeros(1, np.int64)
        e = np.zeros(0, np.int8)
        return z, np.zeros(0, np.int64), np.zeros(0, np.complex128), e, e
    # half-edge h = 2s (a→b) or 2s+1 (b→a); faces traced in one compiled pass
    framed = len(segs.off_a) > 0  # a torus: segments in their own frames
    if 2 * n >= 2**31:  # the tracer's tables are int32 (a design far past any memory here)
        raise LimitError(f"strands: {n} segments, more than the face tracer takes (2³⁰)")
    face_of, nf, fptr, fids, fshift, keep = walks.trace_faces(
        segs.a, segs.b, segs.off_a, segs.off_b, np.asarray(pts, np.complex128), framed
    )
    remap = np.full(nf, -1, np.int64)
    remap[keep] = np.arange(len(keep))
    kind = np.full(len(keep), OTHER, np.int8)
    for halfs, k in ((segs.left_petal, PETAL), (segs.left_star, STAR)):
        f = remap[face_of[halfs]]
        kind[f[f >= 0]] = k
    # 2-colouring across edges: faces left of h and of twin(h) differ
    fa, fb = face_of[0::2], face_of[1::2]
    colour = _two_colour(nf, fa, fb)
    return fptr, fids, fshift, kind, colour[keep].astype(np.int8)


# ----------------------------------------------------------------------------- entry points


def build_strands(mt: Motifs, pts: np.ndarray) -> Strands:
    """Strands, crossings and faces for a motif structure; ``pts`` is one evaluated point
    table (any valid τ, θ) used only to order edges around vertices for the faces."""
    report("strands", 0, 3, "passes")
    segs = _segments(mt)
    ptr, ids, shift, closed, seg_strand, seg_pos, seg_dir = _chains(segs)
    report("strands", 1, 3, "passes")
    over, under, conflicts = _interlace(segs, seg_strand, seg_pos, seg_dir, ptr, closed)
    report("strands", 2, 3, "passes")
    fptr, fids, fshift, kind, parity = _faces(segs, pts)
    report("strands", 3, 3, "passes")
    return Strands(
        ptr=_sealed(ptr),
        ids=_sealed(ids),
        shift=_sealed(shift),
        closed=_sealed(closed),
        cross_id=_sealed(segs.cross_pt),
        over=_sealed(over),
        under=_sealed(under),
        conflicts=conflicts,
        face_ptr=_sealed(fptr),
        face_ids=_sealed(fids),
        face_shift=_sealed(fshift),
        face_kind=_sealed(kind),
        face_parity=_sealed(parity),
    )


def _sealed(a) -> np.ndarray:
    """A read-only view of an array this module just made and hands to the record alone (the
    record's arrays must not be writable; a copy, as ``frozen`` makes, would cost a pass over
    10⁷ entries for nothing)."""
    out = np.ascontiguousarray(a)
    out.flags.writeable = False
    return out
