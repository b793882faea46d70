"""The motif tables' builders as they were before the linear-time pass (COO → CSR for the
linear rows, a mask over every array per chunk for the fillers' chunks), kept as the reference
that tests/engine/pattern/test_strands_equal.py compares the shipped ones with.

Copied from freeform/engine/pattern/motifs/build.py and chunks.py at commit d6e4676; only the
imports changed, and the split into runs of whole fillers is a plain loop here (:func:`runs`),
not the shipped code's.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix

from freeform.engine.pattern.motifs.chunks import CHUNK, FillChunk
from freeform.engine.pattern.patch import Patch
from freeform.engine.records import frozen


def runs(sizes, chunk: int = CHUNK) -> list[tuple[int, int]]:
    """Consecutive polygons of the given sizes split into runs (lo, hi) of edges: each run as
    many whole polygons as fit in ``chunk`` edges, and at least one."""
    out, lo, hi = [], 0, 0
    for size in np.asarray(sizes).tolist():
        if hi > lo and hi + size - lo > chunk:
            out.append((lo, hi))
            lo = hi
        hi += size
    if hi > lo:
        out.append((lo, hi))
    return out


def linear_rows(patch: Patch, star_edge, fill_edge, x_edge=None, x_vertex=None):
    """Sparse rows over patch instances for every quantity linear in τ.

    Star edge e (from a to b): m = (a+b)/2; q = (m_prev + m_next)/2; d = m_next - m_prev.
    Filler edge e: m = (a+b)/2; t = b - a; corner = b. Then the midpoints of ``x_edge`` (patch
    edges of the perfect X's, XCross.rows) and the instances ``x_vertex`` (XCross.near_rows).
    """
    nxt, prv = patch.nxt, patch.prv
    rows, cols, vals = [], [], []

    def add(row0, inst_list, weights):
        n = len(inst_list[0])
        for inst, w in zip(inst_list, weights, strict=True):
            rows.append(row0 + np.arange(n))
            cols.append(inst)
            vals.append(np.full(n, w, np.float64))

    S, Q = len(star_edge), len(fill_edge)
    a, b = star_edge, nxt[star_edge]
    pa, pb = prv[star_edge], star_edge  # previous edge: prv(a) → a
    na, nb = nxt[star_edge], nxt[nxt[star_edge]]  # next edge: b → nxt(b)
    add(0, [a, b], [0.5, 0.5])
    add(S, [pa, pb, na, nb], [0.25, 0.25, 0.25, 0.25])
    add(2 * S, [na, nb, pa, pb], [0.5, 0.5, -0.5, -0.5])
    fa, fb = fill_edge, nxt[fill_edge]
    add(3 * S, [fa, fb], [0.5, 0.5])
    add(3 * S + Q, [fa, fb], [-1.0, 1.0])
    add(3 * S + 2 * Q, [fb], [1.0])
    xe = np.zeros(0, np.int64) if x_edge is None else np.asarray(x_edge, np.int64)
    add(3 * S + 3 * Q, [xe, nxt[xe]], [0.5, 0.5])
    xv = np.zeros(0, np.int64) if x_vertex is None else np.asarray(x_vertex, np.int64)
    add(3 * S + 3 * Q + len(xe), [xv], [1.0])
    r = np.concatenate(rows)
    c = np.concatenate(cols)
    v = np.concatenate(vals)
    # the instances used, ascending, and each column's rank among them (np.unique's result,
    # by marking instead of sorting 20 entries per star edge)
    mark = np.zeros(len(nxt), bool)
    mark[c] = True
    used = np.flatnonzero(mark)
    cinv = (np.cumsum(mark) - 1)[c]
    shape = (3 * S + 3 * Q + len(xe) + len(xv), len(used))
    m = coo_matrix((v, (r, cinv)), shape=shape).tocsr()
    m.sum_duplicates()
    # the patch's extra τ terms (a gadget's o is a mean over several circles): as a matrix
    # from the per-circle τ straight to the rows
    nv = len(patch.cyclic_of_vertex)
    pos = np.searchsorted(used, patch.extra_inst)
    hit = (pos < len(used)) & (used[np.minimum(pos, len(used) - 1)] == patch.extra_inst)
    ext = coo_matrix(
        (patch.extra_spoke[hit], (pos[hit], patch.extra_owner[hit])), shape=(len(used), nv)
    ).tocsr()
    extra = (m.astype(np.complex128) @ ext).tocsr() if ext.nnz else None
    return m, used, extra


def fill_chunks(fsz, f_next, f_prev, twin_star, s_next, s_prev, xc) -> tuple:
    chunks = []
    # X rays: the hexagon's rays toward o and o' point at the crossing; across those edges the
    # pentagons' rays continue the X's lines away from it
    # (mid and twin columns are edges 0, 3, 5, 2: toward o is the end of edge 5 and the start
    # of edge 0, toward o' the end of edge 2 and the start of edge 3. A line straight through
    # a midpoint that leans toward the edge's end on one side leans toward the other end on
    # the other side, which is the end of the twin edge: plus rays continue as plus rays)
    plus_e = np.concatenate([xc.own[:, 2], xc.own[:, 3], xc.twin[:, 2], xc.twin[:, 3]])
    minus_e = np.concatenate([xc.own[:, 0], xc.own[:, 1], xc.twin[:, 0], xc.twin[:, 1]])
    hh = np.arange(len(xc.poly))
    plus_h, minus_h = np.tile(hh, 4), np.tile(hh, 4)
    away = np.repeat([False, False, True, True], len(hh))
    keep_p, keep_m = plus_e >= 0, minus_e >= 0
    plus_e, plus_h, plus_away = plus_e[keep_p], plus_h[keep_p], away[keep_p]
    minus_e, minus_h, minus_away = minus_e[keep_m], minus_h[keep_m], away[keep_m]
    xa_e = np.concatenate([xc.own[:, 2], xc.own[:, 3]])  # apexes at o (edge 5), o' (edge 2)
    xa_h = np.tile(hh, 2)
    xa_h, xa_e = xa_h[xa_e >= 0], xa_e[xa_e >= 0]
    pic = xc.drawn_edges[~xc.drawn_x]
    pic_o, pic_p = pic[:, 5], pic[:, 2]  # a barrel's edges lie in one chunk (whole fillers)
    for lo, hi in runs(fsz):
        nxt, prv = f_next[lo:hi] - lo, f_prev[lo:hi] - lo
        tw = twin_star[lo:hi]
        star = np.flatnonzero(tw >= 0)
        size = np.repeat(fsz, fsz)[lo:hi]
        rows, cur, own = [], nxt[nxt], np.arange(hi - lo)
        for k in range(2, int(size.max())):  # the edges of each apex's filler but its own two
            rows.append(frozen(np.where(k < size, cur, own)))
            cur = nxt[cur]
        ends = np.cumsum(fsz)
        sizes = fsz[(ends > lo) & (ends <= hi)]
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        chunks.append(
            FillChunk(
                lo=lo,
                hi=hi,
                nxt=frozen(nxt),
                prv=frozen(prv),
                theta=frozen(np.flatnonzero(tw < 0)),
                star=frozen(star),
                twin=frozen(tw[star]),
                twin_next=frozen(s_next[tw[star]]),
                twin_prev=frozen(s_prev[tw[star]]),
                kernel=tuple(rows),
                starts=frozen(starts),
                owner=frozen(np.repeat(np.arange(len(sizes)), sizes)),
                inv_size=frozen(1.0 / sizes),
                uniform=int(sizes[0]) if len(sizes) and (sizes == sizes[0]).all() else 0,
                **_x_local(lo, hi, plus_e, plus_h, plus_away, minus_e, minus_h, minus_away),
                xa=frozen(xa_e[(xa_e >= lo) & (xa_e < hi)] - lo),
                xa_h=frozen(xa_h[(xa_e >= lo) & (xa_e < hi)]),
                xb_o=frozen(pic_o[(pic_o >= lo) & (pic_o < hi)] - lo),
                xb_p=frozen(pic_p[(pic_o >= lo) & (pic_o < hi)] - lo),
            )
        )
    return tuple(chunks)


def _x_local(lo, hi, plus_e, plus_h, plus_away, minus_e, minus_h, minus_away) -> dict:
    a = (plus_e >= lo) & (plus_e < hi)
    b = (minus_e >= lo) & (minus_e < hi)
    return dict(
        xr_plus=frozen(plus_e[a] - lo),
        xr_plus_h=frozen(plus_h[a]),
        xr_plus_away=frozen(plus_away[a]),
        xr_minus=frozen(minus_e[b] - lo),
        xr_minus_h=frozen(minus_h[b]),
        xr_minus_away=frozen(minus_away[b]),
    )
