"""Compiled linear walks over successor arrays and graphs (numba): the strand and face tracing
of :mod:`freeform.engine.pattern.strands` in O(n) sequential passes.

Why compiled: a strand or a face is a linked list (``succ[i]`` is the element after i). Ranking
linked lists with vectorised numpy means pointer jumping (Wyllie), log2(L) passes of random
gathers over the whole array, then sorts by (list, rank): at 10⁵ rosettes, 20 passes and
several sorts over 10⁷ entries. Following the links one element at a time is O(n) with no
sort, but only fast compiled. Each kernel states the numbering it must reproduce (the numpy
formulation it replaced lives on in tests/engine/strands_reference.py), so strands, faces and
colours come out in the same order as before.

Compiled where it pays (:mod:`freeform.engine.compiled`): a small design's walks run as Python,
a large one's as machine code, compiled once per machine (about 6.5 s of CPU with
:mod:`freeform.engine.pattern.motifs.kernels`) and cached outside the package. Importing this
module loads every kernel that is in the cache for the argument types the engine passes
(:func:`_warm_up`, some 0.3 s), so that a cached machine never compiles in the middle of a run.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.compiled import kernel, warm_up


@kernel
def bfs_parity(indptr: np.ndarray, indices: np.ndarray) -> np.ndarray:  # pragma: no cover
    """Breadth-first depth parity (0/1) of every node from the lowest node of its component
    (an undirected graph in CSR form, both directions stored): a 2-colouring where the graph
    is bipartite, and the same colours as BFS depth where it is not."""
    n = len(indptr) - 1
    depth = np.full(n, -1, np.int64)
    queue = np.empty(n, np.int64)
    for s in range(n):
        if depth[s] >= 0:
            continue
        depth[s] = 0
        queue[0] = s
        head, tail = 0, 1
        while head < tail:
            x = queue[head]
            head += 1
            for k in range(indptr[x], indptr[x + 1]):
                y = indices[k]
                if depth[y] < 0:
                    depth[y] = depth[x] + 1
                    queue[tail] = y
                    tail += 1
    return depth % 2


@kernel
def walk_chains(link: np.ndarray):  # pragma: no cover - compiled
    """Strands of segments joined end to end, walked: (d, length, has_free).

    Segment s has ends 2s and 2s+1, and ``link[e]`` is the end joined to e (or -1). A strand
    is a component of that joining, numbered by its lowest segment (as scipy's
    connected_components numbers components). Its *directed* segments d = 2s + dir (segment s
    entered through its end d; dir 0: its start) are listed strand after strand: an open
    strand (``has_free``) from its lowest free end to its other one, a closed strand from the
    start end of its lowest segment, stopping before it would re-enter that segment.

    One walk per strand, plus, for an open strand, the way back from its lowest segment to
    one of its free ends; walked from the other free end when that one is lower, it is
    reversed in place.
    """
    n = len(link) // 2
    seen = np.zeros(n, np.bool_)
    out = np.empty(n, np.int64)
    length = np.empty(n, np.int64)
    has_free = np.empty(n, np.bool_)
    k, t = 0, 0
    for s in range(n):
        if seen[s]:
            continue
        # back from s through its start end, to a free end or round to s again
        e = 2 * s
        closed = False
        while True:
            f = link[e]
            if f < 0:
                break
            if f // 2 == s:
                closed = True
                break
            e = f ^ 1
        h = 2 * s if closed else e
        k0 = k
        d = h
        while True:
            out[k] = d
            seen[d // 2] = True
            k += 1
            x = link[d ^ 1]
            if x < 0 or x // 2 == h // 2 or k >= n:
                break
            d = x
        if not closed and (d ^ 1) < h:  # the other free end is the lower one: walk from it
            i, j = k0, k - 1
            while i < j:
                out[i], out[j] = out[j] ^ 1, out[i] ^ 1
                i += 1
                j -= 1
            if i == j:
                out[i] ^= 1
        length[t] = k - k0
        has_free[t] = not closed
        t += 1
    return out[:k], length[:t].copy(), has_free[:t].copy()


@kernel
def strand_tables(a, b, d, ptr_seg, ptr, open_):  # pragma: no cover - compiled
    """Strand vertices and each segment's place: (ids, seg_strand, seg_pos, seg_dir).

    Strand t lists the entry of its first segment if it is open, then the exit of every
    segment (a closed strand's last exit is its first vertex and is not repeated); ``ptr`` is
    the vertex CSR, ``ptr_seg`` the directed segments' (``d``, in strand order)."""
    n = len(a)
    ids = np.empty(ptr[-1], np.int64)
    seg_strand = np.empty(n, np.int64)
    seg_pos = np.empty(n, np.int64)
    seg_dir = np.empty(n, np.int64)
    for t in range(len(ptr_seg) - 1):
        o = 1 if open_[t] else 0
        for i in range(ptr_seg[t], ptr_seg[t + 1]):
            s, dirn = d[i] >> 1, d[i] & 1
            pos = i - ptr_seg[t]
            if pos == 0 and o:
                ids[ptr[t]] = a[s] if dirn == 0 else b[s]
            ids[ptr[t] + pos + o] = b[s] if dirn == 0 else a[s]
            seg_strand[s], seg_pos[s], seg_dir[s] = t, pos, dirn
    return ids, seg_strand, seg_pos, seg_dir


@kernel
def _clockwise_after(a, b, off_a, off_b, pts, framed):  # pragma: no cover - compiled
    """(2n,) int32: for each half-edge h of :func:`trace_faces`, the half-edge next clockwise
    around h's origin. The out-going half-edges of each vertex are sorted counter-clockwise by
    angle (counting sort by vertex, then insertion sort: vertices have a handful of edges)."""
    n = len(a)
    m = 2 * n
    nv = 0
    for s in range(n):
        nv = max(nv, a[s] + 1, b[s] + 1)
    # internal tables in int32 (half the memory traffic; the caller checks m < 2³¹)
    start = np.zeros(nv + 1, np.int32)
    for s in range(n):
        start[a[s] + 1] += 1
        start[b[s] + 1] += 1
    for v in range(nv):
        start[v + 1] += start[v]
    fill = start[:-1].copy()
    ring = np.empty(m, np.int32)
    ang = np.empty(m, np.float64)
    for h in range(m):
        s = h >> 1
        if h & 1:
            o, d = b[s], a[s]
        else:
            o, d = a[s], b[s]
        dz = pts[d] - pts[o]
        if framed:
            dz += (off_a[s] - off_b[s]) if h & 1 else (off_b[s] - off_a[s])
        ang[h] = np.arctan2(dz.imag, dz.real)
        ring[fill[o]] = h
        fill[o] += 1
    cw = np.empty(m, np.int32)
    for v in range(nv):
        lo, hi = start[v], start[v + 1]
        for p in range(lo + 1, hi):  # insertion sort by angle
            x = ring[p]
            q = p - 1
            while q >= lo and ang[ring[q]] > ang[x]:
                ring[q + 1] = ring[q]
                q -= 1
            ring[q + 1] = x
        for p in range(lo, hi):  # clockwise neighbour: the previous one counter-clockwise
            cw[ring[p]] = ring[p - 1] if p > lo else ring[hi - 1]
    return cw


@kernel
def trace_faces(a, b, off_a, off_b, pts, framed):  # pragma: no cover - compiled
    """Faces of the planar graph of segments a[s]→b[s] (half-edge 2s runs a→b, 2s+1 back).

    Around each vertex the out-going half-edges are sorted counter-clockwise by angle
    (:func:`_clockwise_after`); the face left of h continues with the first half-edge
    clockwise after twin(h) at h's end. Faces are the cycles of that successor, numbered in
    order of their lowest half-edge and listed from it. While walking, each vertex is unwrapped
    across frames (``framed``, a torus: segment s sees its ends at pts + off_a[s],
    pts + off_b[s], and the frame moves by the difference of two half-edges' offsets at their
    shared vertex) and the face's signed area is summed (shoelace); faces of area <= 0 (the
    outer face of each component) are dropped.

    Returns (face_of, nf, keep_ptr, ids, shift, kept): the face of each half-edge, the number
    of faces, then for the kept faces only: CSR offsets, vertex ids, their shifts, and the
    index of each kept face among all faces.
    """
    # one compiled walk over every face (its state: the frame, the area, what was written)
    m = 2 * len(a)
    cw = _clockwise_after(a, b, off_a, off_b, pts, framed)
    face_of = np.full(m, -1, np.int64)
    ids = np.empty(m, np.int64)
    shift = np.zeros(m, np.complex128)
    keep_ptr = np.zeros(m + 1, np.int64)
    kept = np.empty(m, np.int64)
    k, f, g = 0, 0, 0  # entries written, faces seen, faces kept
    for s0 in range(m):
        if face_of[s0] >= 0:
            continue
        x = s0
        frame = 0.0 + 0.0j
        k0 = k
        first_z = 0.0 + 0.0j
        prev_z = 0.0 + 0.0j
        acc = 0.0
        while True:
            face_of[x] = f
            sx = x >> 1
            org = b[sx] if x & 1 else a[sx]
            z = pts[org]
            if framed:
                o_off = off_b[sx] if x & 1 else off_a[sx]
                shift[k] = o_off + frame
                z = z + o_off + frame
            ids[k] = org
            if k == k0:
                first_z = z
            else:
                acc += prev_z.real * z.imag - prev_z.imag * z.real
            prev_z = z
            k += 1
            y = cw[x ^ 1]
            if face_of[y] >= 0:
                break
            if framed:
                d_off = off_a[sx] if x & 1 else off_b[sx]
                sy = y >> 1
                frame += d_off - (off_b[sy] if y & 1 else off_a[sy])
            x = y
        acc += prev_z.real * first_z.imag - prev_z.imag * first_z.real
        if acc > 0:  # counter-clockwise: a bounded face
            kept[g] = f
            g += 1
            keep_ptr[g] = k
        else:
            k = k0  # drop what was written for it
        f += 1
    return face_of, f, keep_ptr[: g + 1], ids[:k], shift[:k], kept[:g]


@kernel
def edge_parity(n: int, u: np.ndarray, v: np.ndarray) -> np.ndarray:  # pragma: no cover
    """:func:`bfs_parity` of the undirected graph on n nodes with edges u[i]–v[i], its
    adjacency built by counting sort (no scipy matrix)."""
    ptr = np.zeros(n + 1, np.int64)
    for i in range(len(u)):
        ptr[u[i] + 1] += 1
        ptr[v[i] + 1] += 1
    for x in range(n):
        ptr[x + 1] += ptr[x]
    fill = ptr[:-1].copy()
    adj = np.empty(2 * len(u), np.int64)
    for i in range(len(u)):
        adj[fill[u[i]]] = v[i]
        fill[u[i]] += 1
        adj[fill[v[i]]] = u[i]
        fill[v[i]] += 1
    return bfs_parity(ptr, adj)


@kernel
def polygon_links(ptr: np.ndarray):  # pragma: no cover - compiled
    """For polygons with CSR offsets ``ptr``: each instance's polygon, next and previous
    instance around it (cyclically). Returns (poly_of, nxt, prv)."""
    n = ptr[-1]
    poly_of = np.empty(n, np.int64)
    nxt = np.empty(n, np.int64)
    prv = np.empty(n, np.int64)
    for g in range(len(ptr) - 1):
        lo, hi = ptr[g], ptr[g + 1]
        for i in range(lo, hi):
            poly_of[i] = g
            nxt[i] = i + 1 if i + 1 < hi else lo
            prv[i] = i - 1 if i > lo else hi - 1
    return poly_of, nxt, prv


@kernel
def match_twins(a: np.ndarray, b: np.ndarray, n_keys: int):  # pragma: no cover - compiled
    """For directed edges a[i]→b[i] between point keys in [0, n_keys), the edge running back
    b→a of each (or -1), by bucketing the edges by their start key (counting sort; a point
    starts a handful of edges). Returns (twin, dup): dup is an edge that repeats an earlier
    one's a→b (-1 if none), the caller's error."""
    m = len(a)
    ptr = np.zeros(n_keys + 1, np.int64)
    for i in range(m):
        ptr[a[i] + 1] += 1
    for k in range(n_keys):
        ptr[k + 1] += ptr[k]
    fill = ptr[:-1].copy()
    bucket = np.empty(m, np.int64)
    for i in range(m):  # in index order: each bucket lists its edges ascending
        bucket[fill[a[i]]] = i
        fill[a[i]] += 1
    twin = np.full(m, -1, np.int64)
    dup = -1
    for i in range(m):
        for p in range(ptr[a[i]], ptr[a[i] + 1]):
            j = bucket[p]
            if j < i and b[j] == b[i] and dup < 0:
                dup = i
        for p in range(ptr[b[i]], ptr[b[i] + 1]):
            j = bucket[p]
            if b[j] == a[i]:
                twin[i] = j
                break
    return twin, dup


@kernel
def crossing_passes(cross_j, seg_strand, seg_pos, seg_dir, closed, ptr):  # pragma: no cover
    """The passes of the crossings, and the passes in order along the strands.

    Crossing c's junction i (two segment ends that meet there, ``cross_j[c, i]``) is pass
    p = 2c + i: its strand, and its vertex index k in that strand: the position of the
    segment the strand leaves through the junction's end (of the two, the one whose segment
    comes first along the strand) + 1 on an open strand, + 0 on a closed one (its first
    vertex is the exit of its first segment). ``order`` lists the passes by (strand, k), by
    placing each at its vertex's index among all strand vertices (``ptr``); two passes at one
    vertex (never in these drawings) return ``order`` empty, and the caller sorts instead.
    Returns (strand, k, order)."""
    nc = cross_j.shape[0]
    strand = np.empty(2 * nc, np.int64)
    k = np.empty(2 * nc, np.int64)
    slot = np.full(ptr[-1], -1, np.int64)
    clash = False
    for c in range(nc):
        for i in range(2):
            e0, e1 = cross_j[c, i, 0], cross_j[c, i, 1]
            s0 = e0 // 2
            first = s0 if e0 == 2 * s0 + (1 - seg_dir[s0]) else e1 // 2
            t = seg_strand[first]
            p = 2 * c + i
            strand[p] = t
            k[p] = seg_pos[first] + (0 if closed[t] else 1)
            v = ptr[t] + k[p]
            clash |= slot[v] >= 0
            slot[v] = p
    if clash:
        return strand, k, np.empty(0, np.int64)
    order = np.empty(2 * nc, np.int64)
    n = 0
    for v in range(len(slot)):
        if slot[v] >= 0:
            order[n] = slot[v]
            n += 1
    return strand, k, order


@kernel
def alternate(order: np.ndarray, strand: np.ndarray, closed: np.ndarray):  # pragma: no cover
    """Over/under colours of the passes: (colour, conflicts).

    Passes 2c and 2c+1 are crossing c's two; ``order`` lists all passes strand by strand in
    order along each strand (``strand[p]`` is pass p's strand). Constraints "differ": the two
    passes of a crossing, consecutive passes along a strand, and on a closed strand with more
    than one pass its last and first. Colour = breadth-first depth parity from the lowest pass
    of each component of that graph (walked without building it); conflicts = constraints that
    the colouring breaks (the wrap of a two-pass closed strand counts separately from its one
    consecutive pair, as an edge list would).
    """
    m = len(order)
    nxt = np.full(m, -1, np.int64)
    prv = np.full(m, -1, np.int64)
    i = 0
    while i < m:
        j = i
        while j + 1 < m and strand[order[j + 1]] == strand[order[i]]:
            j += 1
        for q in range(i, j):
            nxt[order[q]] = order[q + 1]
            prv[order[q + 1]] = order[q]
        if closed[strand[order[i]]] and j > i:
            nxt[order[j]] = order[i]
            prv[order[i]] = order[j]
        i = j + 1
    depth = np.full(m, -1, np.int64)
    queue = np.empty(m, np.int64)
    for s in range(m):
        if depth[s] >= 0:
            continue
        depth[s] = 0
        queue[0] = s
        head, tail = 0, 1
        while head < tail:
            x = queue[head]
            head += 1
            for y in (x ^ 1, nxt[x], prv[x]):
                if y >= 0 and depth[y] < 0:
                    depth[y] = depth[x] + 1
                    queue[tail] = y
                    tail += 1
    colour = depth % 2
    conflicts = 0
    for c in range(m // 2):
        conflicts += colour[2 * c] == colour[2 * c + 1]
    i = 0
    while i < m:
        j = i
        while j + 1 < m and strand[order[j + 1]] == strand[order[i]]:
            j += 1
        for q in range(i, j):
            conflicts += colour[order[q]] == colour[order[q + 1]]
        if closed[strand[order[i]]] and j > i:
            conflicts += colour[order[j]] == colour[order[i]]
        i = j + 1
    return colour, conflicts


def _readonly(a: np.ndarray) -> np.ndarray:
    out = a.copy()
    out.flags.writeable = False
    return out


@warm_up
def _warm_up() -> None:
    """Load (or, the first time on a machine, compile) every kernel for the argument types the
    engine passes, at import: a process then never compiles in the middle of its work, where
    the pause (seconds) and the compiler's memory would land on whatever is being measured."""
    i = np.zeros(2, np.int64)
    link = np.array([-1, -1], np.int64)
    c = np.zeros(1, np.complex128)
    d, length, has_free = walk_chains(link)
    ptr = np.array([0, 2], np.int64)
    strand_tables(i[:1], i[1:], d, np.array([0, 1], np.int64), ptr, has_free)
    a, b = np.array([0], np.int64), np.array([1], np.int64)
    pts = np.zeros(2, np.complex128)
    for p in (pts, _readonly(pts)):
        trace_faces(a, b, c, c, p, True)
        trace_faces(a, b, c[:0], c[:0], p, False)
    edge_parity(2, a, b)
    alternate(np.array([0, 1], np.int64), np.zeros(2, np.int64), np.array([False]))
    crossing_passes(np.zeros((1, 2, 2), np.int64), i, i, i, np.array([False]), ptr)
    match_twins(np.array([0, 1], np.int64), np.array([1, 0], np.int64), 2)
    polygon_links(np.array([0, 2], np.int64))
