"""The compiled walks of the rosettes finish (engine/pattern/finish/kernels.py) give the pieces the
Python loops they replaced gave: the same pieces in the same order and orientation, the same
joints, the same crossings, on designs of several seeds and sizes. The loops are kept here, as
they were in engine/pattern/finish/rosettes.py, as the reference."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish import rosettes

SEEDS = [(120, 2), (150, 7), (200, 13), (400, 5), (900, 21)]


def reference_pieces(st, seg_keep, nxt, strand, face_keep, rosettes) -> dict:
    """Split every strand into its maximal stretches of kept segments, join pieces that both
    end at one crossing (a petal's tip, rule 4) and remap the crossings."""
    ptr, closed = st.ptr, st.closed
    P = len(st.ids)
    prev_keep = np.zeros(P, bool)
    prev_keep[nxt[seg_keep]] = True
    kept_vertex = seg_keep | prev_keep
    pieces: list[np.ndarray] = []
    rings: list[bool] = []
    for s in range(len(closed)):
        lo, hi = int(ptr[s]), int(ptr[s + 1])
        if hi == lo or not kept_vertex[lo:hi].any():
            continue
        k = seg_keep[lo:hi]
        n = hi - lo
        if closed[s] and k.all():
            pieces.append(np.arange(lo, hi))
            rings.append(True)
            continue
        # start after a dropped segment (closed) or at the strand's start (open)
        start = int(np.flatnonzero(~k)[0]) + 1 if closed[s] else 0
        order = (np.arange(n) + start) % n if closed[s] else np.arange(n)
        i = 0
        while i < n:
            if not k[order[i]]:
                i += 1
                continue
            j = i
            while j < n and k[order[j]]:
                j += 1
            # segments order[i..j-1] are kept: vertices order[i..j] (j wraps for closed)
            idx = order[np.arange(i, j + 1) % n] if closed[s] else order[i : j + 1]
            pieces.append(lo + idx)
            rings.append(False)
            i = j
    pieces, rings, joined = reference_join_at_tips(st, pieces, rings)
    source = np.concatenate(pieces) if pieces else np.zeros(0, np.int64)
    lens = np.array([len(q) for q in pieces], np.int64)
    new_ptr = np.concatenate([[0], np.cumsum(lens)]).astype(np.int64)
    piece = np.repeat(np.arange(len(lens)), lens)
    where = np.full((P, 2), -1, np.int64)  # old vertex -> [piece, k]
    where[source, 0] = piece
    where[source, 1] = np.arange(len(source)) - new_ptr[piece]
    over_v = ptr[st.over[:, 0]] + st.over[:, 1]
    under_v = ptr[st.under[:, 0]] + st.under[:, 1]
    ok = (where[over_v, 0] >= 0) & (where[under_v, 0] >= 0)
    over, under = where[over_v[ok]], where[under_v[ok]]
    new_closed = np.asarray(rings, bool)

    def at_end(w):
        n = lens[w[:, 0]]
        return ~new_closed[w[:, 0]] & ((w[:, 1] == 0) | (w[:, 1] == n - 1))

    swap = at_end(over) & ~at_end(under)
    over2 = np.where(swap[:, None], under, over)
    under2 = np.where(swap[:, None], over, under)
    return dict(
        face_keep=face_keep,
        seg_keep=seg_keep,
        ptr=new_ptr,
        ids=st.ids[source],
        closed=new_closed,
        source=source,
        joined=np.isin(source, joined),
        over=over2,
        under=under2,
        rosettes=rosettes,
    )


def reference_join_at_tips(st, pieces, rings):
    """Pieces of two strands that both end at one crossing (a petal's tip: the strands crossed
    there and ran on into the fringe) become one piece that turns at that vertex, so the tip
    is mitred like a star point instead of two butt ends laid over each other. Returns the
    pieces, their ring flags and the strand vertices (kept ones) where pieces were joined."""
    ptr = st.ptr
    end_of: dict[int, tuple[int, int]] = {}  # strand vertex at a piece end -> (piece, 0 | 1)
    for i, q in enumerate(pieces):
        if not rings[i]:
            end_of[int(q[0])] = (i, 0)
            end_of[int(q[-1])] = (i, 1)
    link: dict[tuple[int, int], tuple[int, int]] = {}
    joined = []
    for c in range(len(st.over)):
        vo = int(ptr[st.over[c, 0]] + st.over[c, 1])
        vu = int(ptr[st.under[c, 0]] + st.under[c, 1])
        eo, eu = end_of.get(vo), end_of.get(vu)
        if eo is None or eu is None or eo[0] == eu[0] or eo in link or eu in link:
            continue
        link[eo], link[eu] = eu, eo
        joined.append(vo)
    if not link:
        return pieces, rings, np.zeros(0, np.int64)
    done = np.zeros(len(pieces), bool)
    out, out_rings = [], []

    def walk(i, enter_end):  # traverse from piece i entered at enter_end, chain onward
        chain, ring = [], False
        while True:
            done[i] = True
            q = pieces[i] if enter_end == 0 else pieces[i][::-1]
            chain.append(q if not chain else q[1:])  # the joint vertex is listed once
            nxt = link.get((i, 1 - enter_end))
            if nxt is None:
                break
            if done[nxt[0]]:
                ring = nxt[0] == chain_start
                break
            i, enter_end = nxt
        return np.concatenate(chain), ring

    for i in range(len(pieces)):  # chains from a free end first, then the loops
        if done[i] or rings[i]:
            continue
        for e in (0, 1):
            if (i, e) not in link:
                chain_start = i
                q, ring = walk(i, e)
                out.append(q)
                out_rings.append(False)
                break
    for i in range(len(pieces)):
        if done[i]:
            continue
        if rings[i]:
            done[i] = True
            out.append(pieces[i])
            out_rings.append(True)
            continue
        chain_start = i
        q, ring = walk(i, 0)
        if ring:  # the loop closes at the start: drop the repeated first vertex
            q = q[:-1]
        out.append(q)
        out_rings.append(ring)
    return out, out_rings, np.asarray(joined, np.int64)


def _reference(structure):
    """Today's rule up to the pieces (engine.pattern.finish.rosettes._pare), then the reference
    loops."""
    calls = {}
    real = rosettes._pieces

    def capture(*args):
        calls["args"] = args
        return real(*args)

    rosettes._pieces = capture
    try:
        new = rosettes._pare(structure)
    finally:
        rosettes._pieces = real
    return new, reference_pieces(*calls["args"])


@pytest.mark.parametrize(("n", "seed"), SEEDS, ids=[f"{n}-{s}" for n, s in SEEDS])
def test_the_compiled_pieces_equal_the_loops(n, seed):
    design = build_design(delaunay(n, seed, "blue"))
    new, ref = _reference(design.structure)
    assert len(ref["ptr"]) > 2 and ref["joined"].any()  # pieces, and tips joined
    for name, value in ref.items():
        got = getattr(new, name)
        assert got.shape == np.shape(value) and np.array_equal(got, value), name


def _reference_face_of_half_edges(st, u, v):
    """engine.pattern.finish.rosettes._face_of_half_edges as it was (queries searched in their own
    order)."""
    fp, fid = st.face_ptr, st.face_ids
    m = np.diff(fp)
    face = np.repeat(np.arange(len(m)), m)
    nxt = np.arange(len(fid)) + 1
    nxt[fp[1:][m > 0] - 1] = fp[:-1][m > 0]
    big = int(max(fid.max(initial=0), st.ids.max(initial=0))) + 1
    keys = fid * big + fid[nxt]
    order = np.argsort(keys, kind="stable")
    sk = keys[order]
    q = u * big + v
    pos = np.minimum(np.searchsorted(sk, q), max(len(sk) - 1, 0))
    hit = (len(sk) > 0) & (u >= 0) & (v >= 0)
    hit = hit & (sk[pos] == q) if len(sk) else np.zeros(len(q), bool)
    return np.where(hit, face[order[pos]] if len(sk) else -1, -1)


@pytest.mark.parametrize(("n", "seed"), SEEDS[:3], ids=[f"{n}-{s}" for n, s in SEEDS[:3]])
def test_the_faces_beside_the_segments_are_as_before(n, seed):
    st = build_design(delaunay(n, seed, "blue")).structure.strands
    _, nxt_id, _ = rosettes._segments(st)
    here = np.where(nxt_id >= 0, st.ids, -1)
    left, right = rosettes._faces_of_half_edges(st, [(here, nxt_id), (nxt_id, here)])
    assert (left >= 0).any() and (right >= 0).any() and (left < 0).any()
    assert np.array_equal(left, _reference_face_of_half_edges(st, here, nxt_id))
    assert np.array_equal(right, _reference_face_of_half_edges(st, nxt_id, here))
