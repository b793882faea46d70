"""Building the motif structure: which polygons are drawn, the segments, the linear rows.

Done once per structure (a new complex, packing, selection or X-or-PIC choice); the per-frame
path is :mod:`freeform.engine.pattern.motifs.evaluate`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix, csr_matrix

from freeform.engine.pattern.motifs import kernels
from freeform.engine.pattern.motifs.chunks import fill_chunks, star_chunks
from freeform.engine.pattern.motifs.tables import Motifs
from freeform.engine.pattern.motifs.xcross import build_xcross, x_barrels
from freeform.engine.pattern.patch import CYCLIC, Patch
from freeform.engine.progress import report
from freeform.engine.records import frozen


def build_motifs(patch: Patch, kept: np.ndarray, x_mask: np.ndarray | None = None) -> Motifs:
    """Decide what is drawn and index it: stars of kept circles, fillers touching them.

    ``x_mask`` (H,) bool, over the patch's hexagons in polygon order: the bowtie barrels whose
    motif is the perfect X (see :func:`x_overlap`; default none).
    """
    # long only by the Motifs record, one table of its 30 fields
    report("motifs", 0, 3, "passes")  # what is drawn, the linear rows, segments and chunks
    cyc_kept, star_polys, fill_polys = _drawn(patch, kept)
    ed = _edge_tables(patch, star_polys, fill_polys)
    S, Q = len(ed.star_edge), len(ed.fill_edge)

    report("motifs", 1, 3, "passes")
    near, near_x, x_poly, x_edges = x_barrels(patch, ed.fill_index, x_mask)
    near_inst = patch.poly_ptr[near][:, None] + np.arange(6)
    lin, lin_inst, lin_extra = _linear_rows(
        patch, ed.star_edge, ed.fill_edge, x_edges.reshape(-1), near_inst.reshape(-1)
    )
    x_rows = 3 * S + 3 * Q + np.arange(x_edges.size).reshape(-1, 4)
    near_rows = 3 * S + 3 * Q + x_edges.size + np.arange(near_inst.size).reshape(-1, 6)

    report("motifs", 2, 3, "passes")
    sizes = patch.sizes
    sp, fp = ed.star_poly, ed.fill_poly
    drawn_star = cyc_kept[sp]
    se = np.flatnonzero(drawn_star)
    seg = _segments(S, Q, se, ed.s_prev, ed.s_next, ed.f_next)
    fsz = sizes[fill_polys]
    star_sizes, star_size_index = _size_classes(np.asarray(sizes[sp], np.int64))
    xc = build_xcross(patch, ed.fill_index, near, near_x, near_rows, x_poly, x_rows)
    mt = Motifs(
        patch=patch,
        star_poly=_seal(sp),
        s_prev=_seal(ed.s_prev),
        s_next=_seal(ed.s_next),
        star_n=_seal(sizes[sp]),
        star_r=_seal(patch.radius[sp]),
        star_c=_seal(patch.centre[sp]),
        star_owner=_seal(patch.vertex[sp]),
        star_edge=_seal(ed.star_edge),
        fill_poly=_seal(fp),
        f_next=_seal(ed.f_next),
        f_prev=_seal(ed.f_prev),
        fill_edge=_seal(ed.fill_edge),
        fill_twin_star=_seal(ed.fill_twin_star),
        fill_twin_fill=_seal(ed.fill_twin_fill),
        lin=lin,
        lin_inst=_seal(lin_inst),
        lin_extra=lin_extra,
        seg=_seal(seg),
        seg_poly=_seal(np.concatenate([sp[se], sp[se], fp, fp]).astype(np.int64, copy=False)),
        drawn_polys=_seal(np.concatenate([star_polys[cyc_kept[star_polys]], fill_polys])),
        drawn_star=_seal(drawn_star),
        fill_ptr=_seal(np.concatenate([[0], np.cumsum(fsz)])),
        kept=frozen(kept),
        star_sizes=_seal(star_sizes),
        star_size_index=_seal(star_size_index.reshape(-1)),
        star_rcos=_seal(patch.radius[sp] * np.cos(np.pi / sizes[sp])),
        fill_local=_seal(np.repeat(np.arange(len(fill_polys)), fsz)),
        star_chunks=star_chunks(sizes[star_polys], ed.s_next),
        fill_chunks=fill_chunks(
            fsz, ed.f_next, ed.f_prev, ed.fill_twin_star, ed.s_next, ed.s_prev, xc
        ),
        x=xc,
    )
    report("motifs", 3, 3, "passes")
    return mt


def _drawn(patch: Patch, kept: np.ndarray):
    """What is drawn: (cyc_kept (G,) bool, the cyclic polygons of kept circles; star_polys, the
    polygons with a star: those and the cyclic polygons feeding a drawn filler's rays;
    fill_polys, the fillers that share an edge with a kept circle's polygon)."""
    is_cyc = patch.kind == CYCLIC
    cyc_kept = is_cyc & (patch.vertex >= 0) & kept[np.maximum(patch.vertex, 0)]
    tw = patch.twin
    tw_poly = np.where(tw >= 0, patch.poly_of[np.maximum(tw, 0)], -1)
    edge_touches_kept = (tw_poly >= 0) & cyc_kept[np.maximum(tw_poly, 0)]
    fill_drawn = ~is_cyc & (
        np.bincount(patch.poly_of, weights=edge_touches_kept, minlength=patch.n_polygons) > 0
    )
    # stars feeding drawn fillers' rays
    fe_all = fill_drawn[patch.poly_of]
    feed = np.zeros(patch.n_polygons, bool)
    t = tw_poly[fe_all]
    t = t[t >= 0]
    feed[t[is_cyc[t]]] = True
    return cyc_kept, np.flatnonzero(cyc_kept | feed), np.flatnonzero(fill_drawn)


@dataclass(frozen=True, eq=False)
class _EdgeTables:
    """The star edges (S,) and filler edges (Q,) (patch edges), each one's index among its
    own kind (star_index, fill_index: (N,) over patch edges, -1 elsewhere), its polygon, its
    neighbours in the same polygon, and the star or filler edge across a filler edge (-1)."""

    star_edge: np.ndarray
    fill_edge: np.ndarray
    star_index: np.ndarray
    fill_index: np.ndarray
    star_poly: np.ndarray
    fill_poly: np.ndarray
    s_next: np.ndarray
    s_prev: np.ndarray
    f_next: np.ndarray
    f_prev: np.ndarray
    fill_twin_star: np.ndarray
    fill_twin_fill: np.ndarray


def _edge_tables(patch: Patch, star_polys: np.ndarray, fill_polys: np.ndarray) -> _EdgeTables:
    star_edge = _edges_of(patch, star_polys)
    fill_edge = _edges_of(patch, fill_polys)
    S, Q = len(star_edge), len(fill_edge)
    star_index = np.full(len(patch.poly_of), -1, np.int64)
    star_index[star_edge] = np.arange(S)
    fill_index = np.full(len(patch.poly_of), -1, np.int64)
    fill_index[fill_edge] = np.arange(Q)
    twin_e = patch.twin[fill_edge]
    return _EdgeTables(
        star_edge=star_edge,
        fill_edge=fill_edge,
        star_index=star_index,
        fill_index=fill_index,
        star_poly=patch.poly_of[star_edge],
        fill_poly=patch.poly_of[fill_edge],
        s_next=star_index[patch.nxt[star_edge]],
        s_prev=star_index[patch.prv[star_edge]],
        f_next=fill_index[patch.nxt[fill_edge]],
        f_prev=fill_index[patch.prv[fill_edge]],
        fill_twin_star=np.where(twin_e >= 0, star_index[np.maximum(twin_e, 0)], -1),
        fill_twin_fill=np.where(twin_e >= 0, fill_index[np.maximum(twin_e, 0)], -1),
    )


def _segments(S: int, Q: int, se, s_prev, s_next, f_next) -> np.ndarray:
    """(K, 2) point pairs of the drawn segments, written in place: for each drawn star edge
    in ``se`` x→m_prev, then x→m_next, then for each filler edge m→p and p→m_next (points
    numbered as the point table: S midpoints, S star points, S crossings, Q midpoints, Q
    apexes)."""
    nd = len(se)
    seg = np.empty((2 * nd + 2 * Q, 2), np.int64)
    seg[: 2 * nd, 0] = S + np.tile(se, 2)
    seg[:nd, 1], seg[nd : 2 * nd, 1] = s_prev[se], s_next[se]
    fm = seg[2 * nd :]
    fm[:Q, 0] = 3 * S + np.arange(Q)
    fm[:Q, 1] = fm[Q:, 0] = 3 * S + Q + np.arange(Q)
    fm[Q:, 1] = 3 * S + f_next
    return seg


def _size_classes(ssp: np.ndarray):
    """The distinct star sizes, ascending, and each star edge's index among them:
    np.unique(ssp, return_inverse=True) for small sizes, by counting instead of sorting."""
    seen = np.bincount(ssp) > 0 if len(ssp) else np.zeros(0, bool)
    return np.flatnonzero(seen).astype(ssp.dtype), (np.cumsum(seen) - 1)[ssp]


def _seal(a) -> np.ndarray:
    """Read-only and C-contiguous without a copy where possible: for arrays made here for the
    record alone (``frozen`` copies, some 20 copies of 10⁶–10⁷ entries at 10⁵ rosettes)."""
    out = np.ascontiguousarray(a)
    out.flags.writeable = False
    return out


def _edges_of(patch: Patch, polys: np.ndarray) -> np.ndarray:
    starts = patch.poly_ptr[polys]
    n = patch.sizes[polys]
    offs = np.repeat(np.cumsum(n) - n, n)
    return np.arange(int(n.sum())) - offs + np.repeat(starts, n)


def _linear_rows(patch: Patch, star_edge, fill_edge, x_edge=None, x_vertex=None):
    """Sparse rows over patch instances for every quantity linear in τ.

    Star edge e (from a to b): m = (a+b)/2; q = (m_prev + m_next)/2; d = m_next - m_prev.
    Filler edge e: m = (a+b)/2; t = b - a; corner = b. Then the midpoints of ``x_edge`` (patch
    edges of the perfect X's, XCross.rows) and the instances ``x_vertex`` (XCross.near_rows).
    Returns (rows over the used instances (R, U) CSR, the used instances (U,), the extra
    τ terms as rows over the circles (R, V) complex CSR, or None).
    """
    blocks = _row_blocks(patch.nxt, patch.prv, star_edge, fill_edge, x_edge, x_vertex)
    m, used = _csr_rows(blocks, len(patch.nxt))
    return m, used, _extra_rows(patch, m, used)


def _row_blocks(nxt, prv, star_edge, fill_edge, x_edge, x_vertex) -> list:
    """The rows of :func:`_linear_rows` as blocks ((instances per term), (weights)): each
    block has one row per entry of its instance arrays and a fixed number of terms."""
    a, b = star_edge, nxt[star_edge]
    pa, pb = prv[star_edge], star_edge  # previous edge: prv(a) → a
    na, nb = nxt[star_edge], nxt[nxt[star_edge]]  # next edge: b → nxt(b)
    fa, fb = fill_edge, nxt[fill_edge]
    xe = np.zeros(0, np.int64) if x_edge is None else np.asarray(x_edge, np.int64)
    xv = np.zeros(0, np.int64) if x_vertex is None else np.asarray(x_vertex, np.int64)
    return [
        ((a, b), (0.5, 0.5)),
        ((pa, pb, na, nb), (0.25, 0.25, 0.25, 0.25)),
        ((na, nb, pa, pb), (0.5, 0.5, -0.5, -0.5)),
        ((fa, fb), (0.5, 0.5)),
        ((fa, fb), (-1.0, 1.0)),
        ((fb,), (1.0,)),
        ((xe, nxt[xe]), (0.5, 0.5)),
        ((xv,), (1.0,)),
    ]


def _csr_rows(blocks: list, n_inst: int):
    """The blocks' rows as one CSR matrix over the instances they use, and those instances.

    Built straight in CSR form (sorted indices, repeats summed: what COO → CSR gave, without
    the COO triples and scipy's two conversion passes): every block of rows has a fixed
    number of terms per row, written by one compiled pass (:func:`kernels.write_rows`).
    """
    # the instances used, ascending, and each column's rank among them (np.unique's result,
    # by marking instead of sorting 20 entries per star edge)
    mark = np.zeros(n_inst, bool)
    for inst, _ in blocks:
        for c in inst:
            mark[c] = True
    used = np.flatnonzero(mark)
    rank = np.cumsum(mark) - 1
    n_rows = sum(len(inst[0]) for inst, _ in blocks)
    nnz = sum(len(inst) * len(inst[0]) for inst, _ in blocks)  # less where a row repeats one
    idx_t = np.int32 if max(n_rows, len(used), nnz) < 2**31 else np.int64  # as scipy picks
    indptr = np.zeros(n_rows + 1, idx_t)
    indices = np.empty(nnz, idx_t)
    data = np.empty(nnz, np.float64)
    row = pos = 0
    for inst, w in blocks:
        n = len(inst[0])
        pos = kernels.write_rows(
            rank, np.stack(inst), np.asarray(w), row, pos, indptr, indices, data
        )
        row += n
    if pos < nnz:  # repeated columns were merged: keep the arrays exactly as long as needed
        indices, data = indices[:pos].copy(), data[:pos].copy()
    m = csr_matrix((data, indices, indptr), shape=(n_rows, len(used)))
    m.has_sorted_indices = True
    return m, used


def _extra_rows(patch: Patch, m, used: np.ndarray):
    """The patch's extra τ terms (a gadget's o is a mean over several circles): as a matrix
    from the per-circle τ straight to the rows (None without gadgets)."""
    nv = len(patch.cyclic_of_vertex)
    pos = np.searchsorted(used, patch.extra_inst)
    hit = (pos < len(used)) & (used[np.minimum(pos, len(used) - 1)] == patch.extra_inst)
    ext = coo_matrix(
        (patch.extra_spoke[hit], (pos[hit], patch.extra_owner[hit])), shape=(len(used), nv)
    ).tocsr()
    return (m.astype(np.complex128) @ ext).tocsr() if ext.nnz else None
