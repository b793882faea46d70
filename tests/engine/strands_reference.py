"""The strand builder as it was before the compiled walks (pointer jumping, lexsorts), kept as
the reference that tests/engine/pattern/test_strands_equal.py compares the shipped one with.

Copied from freeform/engine/pattern/strands.py at commit 5405e28; only the imports changed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra

from freeform.engine.pattern.motifs import Motifs
from freeform.engine.pattern.strands import Strands
from freeform.engine.records import frozen

STAR, PETAL, OTHER = 0, 1, 2
REGION_NAMES = ("star", "petal", "other")


# ----------------------------------------------------------------------------- segments


@dataclass(frozen=True)
class _Segs:
    a: np.ndarray  # start point (canonical id)
    b: np.ndarray  # end point
    off_a: np.ndarray  # (N,) complex: canonical point + off = the point in the segment's frame
    off_b: np.ndarray
    link: np.ndarray  # (2N,) end joined to each end (end 2s is s's start, 2s+1 its end) or -1
    cross_pt: np.ndarray  # (C,) canonical point of each crossing
    cross_j: np.ndarray  # (C, 2, 2) the two junctions (pairs of ends) that cross there
    left_star: np.ndarray  # half-edges (2s + side) with a rosette centre on their left
    left_petal: np.ndarray  # half-edges with a petal on their left


def _segments(mt: Motifs) -> _Segs:
    S, Q = mt.n_star, mt.n_fill
    de = np.flatnonzero(mt.drawn_star)  # drawn star edges
    nd = len(de)
    slot = np.full(S, -1, np.int64)
    slot[de] = np.arange(nd)
    x_id, y_id = S + de, 2 * S + de
    # per drawn star edge e: A1 = x_e→y_e, A2 = y_e→m_next, B1 = x_e→y_prev, B2 = y_prev→m_prev
    A1, A2, B1, B2 = (np.arange(nd) + k * nd for k in range(4))
    nxt, prv = mt.s_next[de], mt.s_prev[de]
    star_a = np.concatenate([x_id, y_id, x_id, 2 * S + prv])
    star_b = np.concatenate([y_id, nxt, 2 * S + prv, prv])
    # per drawn filler edge e: C1 = m_e→p_e, C2 = p_e→m_next
    base = 4 * nd
    fe = np.arange(Q)
    C1, C2 = base + fe, base + Q + fe
    canon, coff = _canonical_midpoints(mt)
    # a bowtie barrel's perfect X: its apexes at o (edge 5) and o' (edge 2) are one point, the
    # crossing; use o's point id for both
    drawn_x = mt.x.own[:, 0] >= 0
    xo, xp = mt.x.own[drawn_x, 2], mt.x.own[drawn_x, 3]
    apex_id = 3 * S + Q + fe
    apex_id[xp] = 3 * S + Q + xo
    fill_a = np.concatenate([canon[fe], apex_id])
    fill_b = np.concatenate([apex_id, canon[mt.f_next]])
    zero_s, zero_q = np.zeros(4 * nd, np.complex128), np.zeros(Q, np.complex128)
    off_a = np.concatenate([zero_s, coff, zero_q])
    off_b = np.concatenate([zero_s, zero_q, coff[mt.f_next]])
    a = np.concatenate([star_a, fill_a])
    b = np.concatenate([star_b, fill_b])
    link = np.full(2 * len(a), -1, np.int64)

    def join(e1, e2):
        link[e1], link[e2] = e2, e1

    start, end = lambda s: 2 * s, lambda s: 2 * s + 1  # noqa: E731
    join(start(A1), start(B1))  # at x_e
    join(end(A1), start(A2))  # at y_e, along x_e → m_next
    nslot = slot[nxt]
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

    cross_pt = np.concatenate([y_id, canon[to_star], canon[ff], apex_id[xo]])
    cross_j = np.concatenate(
        [
            np.stack(
                [
                    np.stack([end(A1), start(A2)], 1),
                    np.stack([end(B1[nslot]), start(B2[nslot])], 1),
                ],
                1,
            ),
            np.stack(
                [np.stack([f_plus[to_star], s_plus], 1), np.stack([f_minus[to_star], s_minus], 1)],
                1,
            ),
            np.stack(
                [
                    np.stack([f_plus[ff], f_plus[tf[ff]]], 1),
                    np.stack([f_minus[ff], f_minus[tf[ff]]], 1),
                ],
                1,
            ),
            np.stack(
                [
                    np.stack([end(C1[xo]), end(C1[xp])], 1),
                    np.stack([start(C2[xo]), start(C2[xp])], 1),
                ],
                1,
            ),
        ]
    ).reshape(-1, 2, 2)
    return _Segs(
        a=a,
        b=b,
        off_a=off_a,
        off_b=off_b,
        link=link,
        cross_pt=cross_pt,
        cross_j=cross_j,
        left_star=2 * A1,
        left_petal=2 * B2,
    )


def _canonical_midpoints(mt: Motifs):
    """Point id of each filler edge's midpoint, shared with the drawn polygon across it, and
    the offset carrying that point into the filler's own frame (nonzero only on a torus)."""
    S, Q = mt.n_star, mt.n_fill
    own = 3 * S + np.arange(Q)
    canon = own.copy()
    off = np.zeros(Q, np.complex128)
    shift = mt.patch.twin_shift[mt.fill_edge]  # twin's coordinates + shift = ours
    ts, tf = mt.fill_twin_star, mt.fill_twin_fill
    star = (ts >= 0) & mt.drawn_star[np.maximum(ts, 0)]
    canon[star] = ts[star]
    off[star] = shift[star]
    other = (tf >= 0) & (3 * S + tf < own)
    canon[other] = 3 * S + tf[other]
    off[other] = shift[other]
    return canon, off


# ----------------------------------------------------------------------------- chains


def _chains(segs: _Segs):
    """Order the segments into strands. Returns (ptr, ids, closed, seg_strand, seg_pos,
    seg_dir) where seg_pos is each segment's index in its strand and seg_dir 0 if it is
    traversed a→b."""
    n = len(segs.a)
    link = segs.link
    # strands are the components of the graph segment - segment through linked ends
    lk = np.flatnonzero(link >= 0)
    g = coo_matrix((np.ones(len(lk)), (lk // 2, link[lk] // 2)), shape=(n, n))
    n_str, label = connected_components(g, directed=False)
    free = link < 0
    has_free = np.bincount(label[np.flatnonzero(free) // 2], minlength=n_str) > 0
    # head: the lowest free end of an open strand, the start end of the lowest segment of a
    # closed one; the strand is walked entering its head segment through that end
    head_end = np.full(n_str, np.iinfo(np.int64).max)
    fe = np.flatnonzero(free)
    np.minimum.at(head_end, label[fe // 2], fe)
    lowest = np.full(n_str, np.iinfo(np.int64).max)
    np.minimum.at(lowest, label, np.arange(n))
    head_end = np.where(has_free, head_end, 2 * lowest)
    # directed segment d = 2s + dir (dir 0: entered at its start end). From d we leave through
    # end 2s + (1 - dir) and enter the next segment at link of that end.
    d_all = np.arange(2 * n)
    exit_end = 2 * (d_all // 2) + (1 - d_all % 2)
    nxt_end = link[exit_end]
    succ = np.where(nxt_end >= 0, nxt_end, -1)  # entering end e ↔ directed 2(e//2) + e%2
    # cut closed strands just before their head, in both orientations (the other orientation
    # is discarded below, but pointer jumping needs chains, not cycles)
    cl = head_end[~has_free]
    cut = np.zeros(2 * n + 1, bool)  # index -1 (no successor) lands on the spare last slot
    cut[cl], cut[cl + 1] = True, True
    succ[cut[succ]] = -1
    # keep only the orientation reached from the heads
    on = np.zeros(2 * n, bool)
    on[head_end] = True
    rank = _list_rank(succ, on)
    keep = rank >= 0
    d = np.flatnonzero(keep)
    strand = label[d // 2]
    order = np.lexsort((rank[d], strand))
    d = d[order]
    strand = strand[order]
    length = np.bincount(strand, minlength=n_str)
    seg = d // 2
    dirn = d % 2
    entry = np.where(dirn == 0, segs.a[seg], segs.b[seg])
    exit_ = np.where(dirn == 0, segs.b[seg], segs.a[seg])
    off_in = np.where(dirn == 0, segs.off_a[seg], segs.off_b[seg])
    off_out = np.where(dirn == 0, segs.off_b[seg], segs.off_a[seg])
    ptr_seg = np.concatenate([[0], np.cumsum(length)])
    pos_in = np.arange(len(d)) - ptr_seg[strand]
    first = ptr_seg[:-1]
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
    # vertices: the entry of the first segment (open), then every exit (closed: the last exit
    # is the first vertex again and is not repeated)
    nverts = length + open_
    ptr = np.concatenate([[0], np.cumsum(nverts)])
    ids = np.empty(ptr[-1], np.int64)
    shift = np.empty(ptr[-1], np.complex128)
    where = ptr[strand] + pos_in + open_[strand]
    ids[where] = exit_
    shift[where] = out_shift
    ids[ptr[:-1][open_]] = entry[first[open_]]
    shift[ptr[:-1][open_]] = off_in[first[open_]]
    seg_pos = np.empty(n, np.int64)
    seg_pos[seg] = pos_in
    seg_strand = np.empty(n, np.int64)
    seg_strand[seg] = strand
    seg_dir = np.empty(n, np.int64)
    seg_dir[seg] = dirn
    return ptr, ids, shift, ~open_, seg_strand, seg_pos, seg_dir


def _list_rank(succ: np.ndarray, heads: np.ndarray) -> np.ndarray:
    """Rank (distance from the head) of every element on a chain that starts at a head, else -1.

    Wyllie's pointer jumping: each round doubles how far every element sees ahead, so a chain
    of length L takes log2(L) rounds. ``succ`` must be a union of chains (no cycles).
    """
    n = len(succ)
    dist = (succ >= 0).astype(np.int64)  # distance to the chain's tail
    far = np.where(succ >= 0, succ, np.arange(n))  # farthest element known, finally the tail
    jump = succ.copy()
    act = np.flatnonzero(jump >= 0)
    while len(act):
        j = jump[act]
        dist[act] += dist[j]
        far[act] = far[j]
        jump[act] = jump[j]
        act = act[jump[act] >= 0]
    head_idx = np.flatnonzero(heads)
    total = np.full(n, -1, np.int64)
    total[far[head_idx]] = dist[head_idx]  # chains are identified by their tails
    length = total[far]
    return np.where(length >= 0, length - dist, -1)


# ----------------------------------------------------------------------------- interlacing


def _interlace(segs, seg_strand, seg_pos, seg_dir, ptr, closed):
    """(over, under, conflicts): [strand, k] per crossing, alternating along every strand."""
    nc = len(segs.cross_pt)
    if not nc:
        z = np.zeros((0, 2), np.int64)
        return z, z, 0
    j = segs.cross_j  # (C, 2 junctions, 2 ends)
    # a pass: the junction's vertex index in its strand = position of the segment we leave
    # from + 1; of the two ends, take the one whose segment precedes the other along the strand
    e0, e1 = j[..., 0], j[..., 1]
    s0, s1 = e0 // 2, e1 // 2
    leaves0 = e0 == 2 * s0 + (1 - seg_dir[s0])  # the strand leaves s0 through e0
    first = np.where(leaves0, s0, s1)
    strand = seg_strand[first]
    # the vertex after segment p is index p + 1 (open) or p (closed: the first vertex is the
    # exit of the first segment)
    k = seg_pos[first] + (~closed[strand])
    passes_strand = strand.reshape(-1)
    passes_k = k.reshape(-1)
    npass = 2 * nc
    # constraints: the two passes of a crossing differ; consecutive passes along a strand differ
    order = np.lexsort((passes_k, passes_strand))
    ps = passes_strand[order]
    same = ps[1:] == ps[:-1]
    u = list(order[:-1][same])
    v = list(order[1:][same])
    # closed strands: last pass ↔ first pass
    starts = np.flatnonzero(np.concatenate([[True], ps[1:] != ps[:-1]]))
    ends = np.concatenate([starts[1:], [len(ps)]]) - 1
    wrap = closed[ps[starts]] & (ends > starts)
    u += list(order[ends[wrap]])
    v += list(order[starts[wrap]])
    u += list(np.arange(0, npass, 2))
    v += list(np.arange(1, npass, 2))
    u, v = np.asarray(u, np.int64), np.asarray(v, np.int64)
    colour = _two_colour(npass, u, v)
    conflicts = int((colour[u] == colour[v]).sum())
    over_first = colour[0::2] == 0
    pk = np.stack([passes_strand, passes_k], 1).reshape(nc, 2, 2)
    over = np.where(over_first[:, None], pk[:, 0], pk[:, 1])
    under = np.where(over_first[:, None], pk[:, 1], pk[:, 0])
    return over, under, conflicts


def _two_colour(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """0/1 per node with u-v edges joining different colours where possible (BFS depth parity
    from one root per component)."""
    g = coo_matrix((np.ones(len(u)), (u, v)), shape=(n + 1, n + 1)).tocsr()
    ncomp, lab = connected_components(g[:n, :n], directed=False)
    roots = np.full(ncomp, n)
    np.minimum.at(roots, lab, np.arange(n))
    # a virtual node joined to each component's root: depth parity is a 2-colouring
    g = coo_matrix(
        (
            np.ones(len(u) + ncomp),
            (np.concatenate([u, np.full(ncomp, n)]), np.concatenate([v, roots])),
        ),
        shape=(n + 1, n + 1),
    ).tocsr()
    depth = dijkstra(g, directed=False, indices=n, unweighted=True)[:n]
    return (depth.astype(np.int64) + 1) % 2


# ----------------------------------------------------------------------------- faces


def _faces(segs: _Segs, pts: np.ndarray):
    """Trace the faces of the planar graph. Returns (ptr, ids, shift, kind, parity) for the
    bounded counter-clockwise faces."""
    n = len(segs.a)
    if not n:
        z = np.zeros(1, np.int64)
        e = np.zeros(0, np.int8)
        return z, np.zeros(0, np.int64), np.zeros(0, np.complex128), e, e
    # half-edge h = 2s (a→b) or 2s+1 (b→a)
    org = np.empty(2 * n, np.int64)
    dst = np.empty(2 * n, np.int64)
    o_off = np.empty(2 * n, np.complex128)
    d_off = np.empty(2 * n, np.complex128)
    org[0::2], org[1::2] = segs.a, segs.b
    dst[0::2], dst[1::2] = segs.b, segs.a
    o_off[0::2], o_off[1::2] = segs.off_a, segs.off_b
    d_off[0::2], d_off[1::2] = segs.off_b, segs.off_a
    za, zb = pts[org] + o_off, pts[dst] + d_off  # both ends in the segment's own frame
    ang = np.angle(zb - za)
    # around each vertex, counter-clockwise: one float key (vertex + angle as a fraction of a
    # turn) sorts twice as fast as a lexsort; 10^7 vertices still leave 1e-8 of a turn
    order = np.argsort(org + (ang + np.pi) * (0.999 / (2 * np.pi)))
    pos = np.empty(2 * n, np.int64)
    pos[order] = np.arange(2 * n)
    first_of = np.searchsorted(org[order], org[order], side="left")
    count = np.bincount(org, minlength=int(org.max()) + 1)[org[order]]
    # clockwise neighbour of a half-edge around its origin: the previous one in ccw order
    prev_in_ring = order[first_of + (np.arange(2 * n) - first_of - 1) % count]
    cw_of = np.empty(2 * n, np.int64)
    cw_of[order] = prev_in_ring
    nxt = cw_of[np.arange(2 * n) ^ 1]  # next(h) = first clockwise after twin(h), at dst(h)
    g = coo_matrix((np.ones(2 * n), (np.arange(2 * n), nxt)), shape=(2 * n, 2 * n))
    nf, face_of = connected_components(g, directed=True, connection="strong")
    # order each face's half-edges: cut each cycle before its lowest half-edge and rank
    start = np.full(nf, 2 * n)
    np.minimum.at(start, face_of, np.arange(2 * n))
    is_start = np.zeros(2 * n, bool)
    is_start[start] = True
    succ = np.where(is_start[nxt], -1, nxt)
    rank = _list_rank(succ, is_start)
    order = np.lexsort((rank, face_of))
    fo = face_of[order]
    size = np.bincount(face_of, minlength=nf)
    ptr_all = np.concatenate([[0], np.cumsum(size)])
    # unwrap each face across frames (a torus): between consecutive half-edges the frame moves
    # by the difference of their offsets at the shared vertex
    step = np.zeros(2 * n, np.complex128)
    step[1:] = d_off[order[:-1]] - o_off[order[1:]]
    step[ptr_all[:-1]] = 0
    csum = np.cumsum(step)
    vshift = o_off[order] + csum - csum[ptr_all[:-1]][fo]
    vz = pts[org[order]] + vshift
    nxt_in_face = np.arange(2 * n) + 1
    nxt_in_face[ptr_all[1:] - 1] = ptr_all[:-1]
    area = np.bincount(fo, weights=(np.conj(vz) * vz[nxt_in_face]).imag, minlength=nf) / 2
    keep = np.flatnonzero(area > 0)  # the outer face of each component runs clockwise
    sel = (area > 0)[fo]
    fids, fshift = org[order][sel], vshift[sel]
    fptr = np.concatenate([[0], np.cumsum(size[keep])])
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
    segs = _segments(mt)
    ptr, ids, shift, closed, seg_strand, seg_pos, seg_dir = _chains(segs)
    over, under, conflicts = _interlace(segs, seg_strand, seg_pos, seg_dir, ptr, closed)
    fptr, fids, fshift, kind, parity = _faces(segs, pts)
    return Strands(
        ptr=frozen(ptr),
        ids=frozen(ids),
        shift=frozen(shift),
        closed=frozen(closed),
        cross_id=frozen(segs.cross_pt),
        over=frozen(over),
        under=frozen(under),
        conflicts=conflicts,
        face_ptr=frozen(fptr),
        face_ids=frozen(fids),
        face_shift=frozen(fshift),
        face_kind=frozen(kind),
        face_parity=frozen(parity),
    )
