"""Compiled walks of the *rosettes* finish (:mod:`freeform.engine.pattern.finish.rosettes`, rule 4):
cutting strands into their kept pieces and joining pieces at petal tips, one element at a time
(numba).

Both were Python loops over strands and crossings (at 100,000 points: hundreds of thousands
of strands, millions of crossings, seconds of interpreter time). The kernels below follow the
loops they replaced step for step, so the pieces, their order and their orientation are the
same (tests/engine/pattern/test_finish_kernels.py checks them against those loops on several seeds).
Output is flat: the pieces' strand vertices ``src`` and their CSR ``starts``, a ring flag a
piece.

``cache=True``: the machine code is kept next to this file, so only a machine's first run
pays the compile (about a second).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.compiled import kernel


@kernel
def split_pieces(ptr, closed, seg_keep, kept_vertex):
    """Every strand's maximal stretches of kept segments, strand by strand: a closed strand
    kept whole is one ring; else a closed strand starts after its first dropped segment, an
    open one at its start. Returns ``(src, starts, rings)``: the strand vertices of the pieces
    (a piece holds the vertices of its segments and the end of its last one)."""
    P = len(seg_keep)
    src = np.empty(P, np.int64)
    starts = np.zeros(P + 1, np.int64)
    rings = np.zeros(P, np.bool_)
    nv = 0
    npc = 0
    for s in range(len(closed)):
        lo, hi = ptr[s], ptr[s + 1]
        n = hi - lo
        if n == 0:
            continue
        any_kept = False
        for i in range(lo, hi):
            if kept_vertex[i]:
                any_kept = True
                break
        if not any_kept:
            continue
        first_drop = -1
        for i in range(n):
            if not seg_keep[lo + i]:
                first_drop = i
                break
        ring = closed[s]
        if ring and first_drop < 0:
            for i in range(n):
                src[nv] = lo + i
                nv += 1
            rings[npc] = True
            npc += 1
            starts[npc] = nv
            continue
        start = first_drop + 1 if ring else 0
        i = 0
        while i < n:
            oi = (i + start) % n if ring else i
            if not seg_keep[lo + oi]:
                i += 1
                continue
            j = i
            while j < n:
                oj = (j + start) % n if ring else j
                if not seg_keep[lo + oj]:
                    break
                j += 1
            # segments i .. j-1 (in the strand's order from start) kept: vertices i .. j
            last = j if ring else min(j, n - 1)
            for q in range(i, last + 1):
                src[nv] = lo + ((q + start) % n if ring else q)
                nv += 1
            npc += 1
            starts[npc] = nv
            i = j
    return src[:nv], starts[: npc + 1], rings[:npc]


@kernel
def _walk(src, starts, link, done, out, nv, i, enter, chain_start):
    """Append the chain from piece ``i`` entered at end ``enter`` to ``out`` (from ``nv``);
    the new length and whether it closed on ``chain_start``."""
    first = True
    ring = False
    while True:
        done[i] = True
        a, b = starts[i], starts[i + 1]
        skip = 0 if first else 1  # the joint vertex is listed once
        if enter == 0:
            for k in range(a + skip, b):
                out[nv] = src[k]
                nv += 1
        else:
            for k in range(b - 1 - skip, a - 1, -1):
                out[nv] = src[k]
                nv += 1
        first = False
        nxt_p = link[i, 1 - enter, 0]
        if nxt_p < 0:
            break
        if done[nxt_p]:
            ring = nxt_p == chain_start
            break
        i, enter = nxt_p, link[i, 1 - enter, 1]
    return nv, ring


@kernel
def join_at_tips(src, starts, rings, over_v, under_v, n_vertices):
    """Pieces of two strands that both end at one crossing become one piece turning there
    (:func:`.finish._join_at_tips`): crossings in order, each end joined once. Returns
    ``(src, starts, rings, joined)`` with ``joined`` the over strand's vertex of each joint."""
    link, joined = _tip_links(src, starts, rings, over_v, under_v, n_vertices)
    if len(joined) == 0:
        return src, starts, rings, joined
    out, out_starts, out_rings = _chain_pieces(src, starts, rings, link)
    return out, out_starts, out_rings, joined


@kernel
def _tip_links(src, starts, rings, over_v, under_v, n_vertices):
    """link (P, 2, 2): for each open piece's end (0 its start, 1 its end) the (piece, end) it
    is joined to at a crossing where both end, or -1; and the over vertex of each joint."""
    npc = len(rings)
    end_piece = np.full(n_vertices, -1, np.int64)
    end_side = np.zeros(n_vertices, np.int64)
    for i in range(npc):
        if not rings[i]:
            end_piece[src[starts[i]]] = i
            end_side[src[starts[i]]] = 0
            end_piece[src[starts[i + 1] - 1]] = i
            end_side[src[starts[i + 1] - 1]] = 1
    link = np.full((npc, 2, 2), -1, np.int64)
    joined = np.empty(len(over_v), np.int64)
    nj = 0
    for c in range(len(over_v)):
        vo, vu = over_v[c], under_v[c]
        po, pu = end_piece[vo], end_piece[vu]
        if po < 0 or pu < 0 or po == pu:
            continue
        so, su = end_side[vo], end_side[vu]
        if link[po, so, 0] >= 0 or link[pu, su, 0] >= 0:
            continue
        link[po, so, 0], link[po, so, 1] = pu, su
        link[pu, su, 0], link[pu, su, 1] = po, so
        joined[nj] = vo
        nj += 1
    return link, joined[:nj]


@kernel
def _chain_pieces(src, starts, rings, link):
    """The pieces joined along ``link``: chains from a free end first, then the loops (a ring
    stays as it is). Returns (vertices, CSR offsets, closed) of the joined pieces."""
    npc = len(rings)
    done = np.zeros(npc, np.bool_)
    out = np.empty(len(src), np.int64)
    out_starts = np.zeros(npc + 1, np.int64)
    out_rings = np.zeros(npc, np.bool_)
    nv = 0
    no = 0
    for i in range(npc):  # chains from a free end first, then the loops
        if done[i] or rings[i]:
            continue
        for e in range(2):
            if link[i, e, 0] < 0:
                nv, _ = _walk(src, starts, link, done, out, nv, i, e, i)
                no += 1
                out_starts[no] = nv
                break
    for i in range(npc):
        if done[i]:
            continue
        if rings[i]:
            done[i] = True
            for k in range(starts[i], starts[i + 1]):
                out[nv] = src[k]
                nv += 1
            out_rings[no] = True
            no += 1
            out_starts[no] = nv
            continue
        nv, ring = _walk(src, starts, link, done, out, nv, i, 0, i)
        if ring:  # the loop closes at the start: drop the repeated first vertex
            nv -= 1
        out_rings[no] = ring
        no += 1
        out_starts[no] = nv
    return out[:nv], out_starts[: no + 1], out_rings[:no]


__all__ = ["join_at_tips", "split_pieces"]
