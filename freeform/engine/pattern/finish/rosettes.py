"""The finish of a freeform design's edge: pare the drawing to whole rosettes.

Lin & Kaplan show a freeform design as "a core of whole rosettes" (§4.4, Fig. 6c). The patch around
the outermost rosettes still holds fillers, and their motifs (half 5-point stars, stubs) make a
ragged fringe. This module decides, from the combinatorics alone (strands and faces of
``engine.pattern.strands``, the star tables of ``engine.pattern.motifs``), which faces and strand
segments a *rosettes* finish keeps. It is pure index arithmetic, done once per structure.

The rule (our reading of "whole rosette"; the paper gives no algorithm):

1. A face belongs to a rosette when it is its STAR face or one of its PETAL faces. Both hold
   star crossings y of that rosette only (point ids in ``[2S, 3S)`` of the motif point table),
   which is how a face is assigned to its polygon (``Motifs.star_poly``).
2. A rosette is *whole* when it is drawn (``structure.kept``), its star face exists and it has
   one petal face per polygon vertex (``patch.sizes``): its full ring of petals is closed by
   strands. A rosette at the boundary whose petal is open (no filler closes it) is not whole.
2b. Of the whole rosettes, those that hang on the rest by one neighbour, bridge two, or float
   apart are dropped (``clean_silhouette``): each kept one touches (through filler faces or
   strand edges) two kept ones that close a triangle or a quadrilateral of touching kept
   rosettes with it, and the kept rosettes are one connected piece (every piece, for a
   region's design).
3. The kept region is the union of the kept whole rosettes' star and petal faces, with the holes it
   encloses: every other face is kept unless it connects, through faces that are not rosette
   faces, to the outside (a strand segment with a face on one side only). So the small stars
   between three rosettes stay, the notches between two petals of one outer rosette, which open
   onto the fringe, go: nothing outside the outermost petals.
4. A strand segment is kept when a kept face lies on either side of it. The kept segments of a
   strand form pieces; a crossing survives when both strands keep that vertex. A piece that
   ends at a crossing (it ran on into the fringe) is made the *under* strand there, so that it
   ends tucked under the strand that runs on along the edge instead of as a stub over it.
   (This breaks over/under alternation only at those last crossings, which is the point.)

Doubt: for designs whose outer ring of rosettes has open petals everywhere (a tiny complex), the
rule keeps only the inner rosettes; with no whole rosette at all it keeps nothing, and the
caller falls back to the unpared drawing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from freeform.engine.pattern.finish.kernels import join_at_tips, split_pieces
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.pattern.strands import PETAL, STAR
from freeform.engine.progress import report

#: the steps of ``_pare`` reported as the "finish" stage
FINISH_STEPS = 5


@dataclass(frozen=True, eq=False)
class Pared:
    """The strands and faces a *rosettes* finish keeps.

    face_keep (G,) bool          faces kept
    seg_keep (P,) bool           strand segment from vertex i to the next one kept (the last
                                 vertex of an open strand: False)
    ptr (S'+1,), ids (P',)       the kept pieces as strands (CSR), point-table ids
    closed (S',) bool            pieces that are whole closed strands
    source (P',) int64           the strand vertex (index into ``strands.ids``) of each
    joined (P',) bool            vertices where two pieces were joined at a tip (they turn)
    over, under (C', 2) int64    crossings kept, ``[piece, k]``
    rosettes (R,) int64          the whole rosettes' circles (vertices of the complex)
    """

    face_keep: np.ndarray
    seg_keep: np.ndarray
    ptr: np.ndarray
    ids: np.ndarray
    closed: np.ndarray
    source: np.ndarray
    joined: np.ndarray
    over: np.ndarray
    under: np.ndarray
    rosettes: np.ndarray

    @property
    def empty(self) -> bool:
        return not len(self.ids)


def _segments(st) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every strand vertex i: the id of the next vertex along its strand (-1 at the end of
    an open strand), and the strand of each vertex."""
    n = np.diff(st.ptr)
    strand = np.repeat(np.arange(len(n)), n)
    nxt = np.arange(len(st.ids)) + 1
    last = st.ptr[1:] - 1
    has = n > 0
    nxt[last[has]] = np.where(st.closed[has], st.ptr[:-1][has], -1)
    nxt_id = np.where(nxt >= 0, st.ids[np.maximum(nxt, 0)], -1)
    return nxt, nxt_id, strand


def _face_of_half_edges(st, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """The face to the left of each half-edge u → v (point ids), -1 where there is none."""
    return _faces_of_half_edges(st, [(u, v)])[0]


def _faces_of_half_edges(st, pairs) -> list[np.ndarray]:
    """:func:`_face_of_half_edges` of every ``(u, v)`` in ``pairs``, the faces' edges sorted
    once. The queries are sorted too: a search in sorted order walks the table once, where
    queries in strand order jump about it (at 100,000 points, 5.6 s of the finish's 17)."""
    fp, fid = st.face_ptr, st.face_ids
    m = np.diff(fp)
    face = np.repeat(np.arange(len(m)), m)
    nxt = np.arange(len(fid)) + 1
    nxt[fp[1:][m > 0] - 1] = fp[:-1][m > 0]
    big = int(max(fid.max(initial=0), st.ids.max(initial=0))) + 1
    keys = fid * big + fid[nxt]
    order = np.argsort(keys, kind="stable")
    sk = keys[order]
    out = []
    for u, v in pairs:
        q = u * big + v
        if not len(sk):
            out.append(np.full(len(q), -1, np.int64))
            continue
        qo = np.argsort(q)
        pos = np.minimum(np.searchsorted(sk, q[qo]), len(sk) - 1)
        found = np.empty(len(q), np.int64)
        found[qo] = np.where(sk[pos] == q[qo], face[order[pos]], -1)
        out.append(np.where((u >= 0) & (v >= 0), found, -1))
    return out


def face_polygon(structure) -> np.ndarray:
    """(G,) int64: the cyclic polygon whose star crossings y a face holds (rule 1), or -1 (a
    face of the fillers only). For STAR and PETAL faces this is their rosette."""
    st, mo = structure.strands, structure.motifs
    S = len(mo.star_poly)
    fp, fid = st.face_ptr, st.face_ids
    G = st.n_faces
    face = np.repeat(np.arange(G), np.diff(fp))
    is_y = (fid >= 2 * S) & (fid < 3 * S)
    poly = np.full(G, -1, np.int64)
    poly[face[is_y]] = mo.star_poly[fid[is_y] - 2 * S]
    return poly


def face_rosette(structure) -> np.ndarray:
    """(G,) int64: the circle (vertex of the complex) of the rosette a STAR or PETAL face
    belongs to, -1 for other faces."""
    st = structure.strands
    poly = face_polygon(structure)
    rosette = ((st.face_kind == STAR) | (st.face_kind == PETAL)) & (poly >= 0)
    return np.where(rosette, structure.patch.vertex[np.maximum(poly, 0)], -1)


def whole_rosette_faces(structure) -> tuple[np.ndarray, np.ndarray]:
    """(G,) bool: star and petal faces of whole rosettes (rules 1–2); (R,) their circles."""
    st, patch = structure.strands, structure.patch
    poly = face_polygon(structure)
    rosette_face = ((st.face_kind == STAR) | (st.face_kind == PETAL)) & (poly >= 0)
    npoly = patch.n_polygons
    stars = np.bincount(poly[rosette_face & (st.face_kind == STAR)], minlength=npoly)
    petals = np.bincount(poly[rosette_face & (st.face_kind == PETAL)], minlength=npoly)
    cyc = patch.cyclic_of_vertex
    verts = np.flatnonzero(structure.kept & (cyc >= 0))
    pv = cyc[verts]
    whole = (stars[pv] == 1) & (petals[pv] == patch.sizes[pv])
    whole_poly = np.zeros(npoly, bool)
    whole_poly[pv[whole]] = True
    return rosette_face & whole_poly[np.maximum(poly, 0)], verts[whole]


def pare_to_rosettes(structure) -> Pared:
    """The faces and strand pieces of ``structure`` that a *rosettes* finish keeps (see the
    module docstring); computed once per structure (cached on ``structure.derived``)."""
    return structure.derived.get(("finish", "rosettes"), lambda: _pare(structure))


def rosette_contacts(structure, anchor: np.ndarray, left: np.ndarray, right: np.ndarray):
    """(K, 3) int64 contacts between whole rosettes: rows ``(a, b, c)``, circles a < b and
    the contact's id c, a contact being a filler face (no rosette's star or petal; c = its
    face id) edge-adjacent to faces of both, or a strand segment with a face of each on its
    sides (c = G + the segment's index).

    anchor (G,) bool: the whole rosettes' faces; left, right (P,) int64: the faces on either
    side of every strand segment (-1: none)."""
    G = len(anchor)
    ros = np.where(anchor, face_rosette(structure), -1)
    filler = face_rosette(structure) < 0
    seg = np.flatnonzero((left >= 0) & (right >= 0))
    f, g = left[seg], right[seg]
    rf, rg = ros[f], ros[g]
    direct = (rf >= 0) & (rg >= 0) & (rf != rg)
    rows = [np.stack([np.minimum(rf, rg), np.maximum(rf, rg), G + seg], 1)[direct]]
    # (filler face, rosette) incidences, each once (sorted by face), then the rosette pairs of
    # each filler: incidence i with i + off while both are of one face
    inc_f = np.concatenate([g[(rf >= 0) & filler[g]], f[(rg >= 0) & filler[f]]])
    inc_r = np.concatenate([rf[(rf >= 0) & filler[g]], rg[(rg >= 0) & filler[f]]])
    big = int(max(ros.max(initial=0), 0)) + 1
    key = np.unique(inc_f.astype(np.int64) * big + inc_r)
    inc_f, inc_r = key // big, key % big
    off = 1
    while off < len(key):
        same = inc_f[off:] == inc_f[:-off]
        if not same.any():
            break
        a, b = inc_r[:-off][same], inc_r[off:][same]
        rows.append(np.stack([np.minimum(a, b), np.maximum(a, b), inc_f[off:][same]], 1))
        off += 1
    return np.concatenate(rows).astype(np.int64)


def rosette_graph(rosettes: np.ndarray, contacts: np.ndarray):
    """(R, R) csr 0/1: the whole rosettes (in the order of ``rosettes``) that touch, from the
    ``(a, b, ...)`` circle pairs of ``rosette_contacts``."""
    R = len(rosettes)
    pos = np.full(int(max(rosettes.max(initial=-1), contacts[:, :2].max(initial=-1))) + 2, -1)
    pos[rosettes] = np.arange(R)
    a, b = pos[contacts[:, 0]], pos[contacts[:, 1]]
    ok = (a >= 0) & (b >= 0) & (a != b)
    adj = coo_matrix((np.ones(int(ok.sum())), (a[ok], b[ok])), shape=(R, R)).tocsr()
    return ((adj + adj.T) > 0).astype(np.int64).tocsr()


def nestled(adj, keep: np.ndarray) -> np.ndarray:
    """(R,) bool: kept rosettes lying on a triangle or a quadrilateral of kept rosettes that
    touch in turn. With M the kept touching graph and T = M² (paths of length two): i is on a
    triangle when a neighbour j also has a common neighbour with it (T ∘ M ≠ 0 in row i), on a
    quadrilateral i-b-j-d when some j ≠ i is reached by two paths of length two (T[i, j] ≥ 2)."""
    k = keep.astype(np.int64)
    m = adj.multiply(k[:, None]).multiply(k[None, :]).tocsr()
    t = (m @ m).tocsr()
    t.setdiag(0)
    t.eliminate_zeros()
    tri = np.diff(t.multiply(m).tocsr().indptr) > 0
    quad = np.zeros(len(keep), bool)
    rows = np.repeat(np.arange(len(keep)), np.diff(t.indptr))
    quad[rows[t.data >= 2]] = True
    return keep & (tri | quad)


def clean_silhouette(
    rosettes: np.ndarray, contacts: np.ndarray, every_piece: bool = False
) -> np.ndarray:
    """(R,) bool: which whole rosettes a clean edge keeps (rule 2b).

    Paring to whole rosettes leaves, at the edge, rosettes that hang on the rest by one
    neighbour (a tangency), bridge two by a bead each side, or float apart: from a distance
    the silhouette is a blob with beads on it. Whole rosettes touch only where their circles
    do (two contacts, the faces at the tangency, for every such pair: rosette_contacts), so
    the rule is about the touching graph: a rosette is kept when it lies on a triangle or a
    quadrilateral of kept rosettes (as filler polygons of the complex are): it nestles into
    the edge between neighbours that touch each other. Others are peeled, round after round,
    until every kept one does; of what remains the largest connected piece is kept (most
    rosettes; a tie: the piece with the lowest circle), or with ``every_piece`` (a region's
    design, whose parts are all wanted) every piece. If peeling would leave nothing (a chain,
    a handful of rosettes), the largest piece of all whole rosettes is kept.
    Deterministic: each round peels every rosette that fails at once.
    """
    R = len(rosettes)
    if R == 0:
        return np.zeros(0, bool)
    adj = rosette_graph(rosettes, contacts)
    keep = np.ones(R, bool)
    while True:
        drop = keep & ~nestled(adj, keep)
        if not drop.any():
            break
        keep &= ~drop
    if not keep.any():
        keep[:] = True
    elif every_piece:
        return keep
    sub = np.flatnonzero(keep)
    _, label = connected_components(adj[sub][:, sub], directed=False)
    sizes = np.bincount(label)
    best = max(range(len(sizes)), key=lambda c: (sizes[c], -int(rosettes[sub[label == c]].min())))
    out = np.zeros(R, bool)
    out[sub[label == best]] = True
    return out


def _pare(structure) -> Pared:
    st = structure.strands
    G = st.n_faces
    report("finish", 0, FINISH_STEPS, "steps")
    whole, rosettes = whole_rosette_faces(structure)
    nxt, nxt_id, strand = _segments(st)
    has_seg = nxt >= 0
    here = np.where(has_seg, st.ids, -1)
    left, right = _faces_of_half_edges(st, [(here, nxt_id), (nxt_id, here)])
    out = G
    lf, rf = np.where(left >= 0, left, out), np.where(right >= 0, right, out)
    report("finish", 1, FINISH_STEPS, "steps")
    # rule 2b: a clean silhouette. Rosettes touch through filler faces the region keeps
    # (rule 3), which depends on the rosettes kept: peel and recompute until nothing changes
    # (each round keeps a subset of the last, so this ends)
    contacts = rosette_contacts(structure, whole, left, right)
    report("finish", 2, FINISH_STEPS, "steps")
    of_face = face_rosette(structure)
    holes = hole_faces(structure)
    keep_r = np.ones(len(rosettes), bool)
    while True:
        anchor = whole & np.isin(of_face, rosettes[keep_r])
        face_keep = _region(anchor, has_seg, lf, rf, G, holes)
        live = (contacts[:, 2] >= G) | face_keep[np.minimum(contacts[:, 2], G - 1)]
        new = keep_r & clean_silhouette(
            rosettes,
            contacts[live & _both(contacts, rosettes, keep_r), :2],
            every_piece=structure.complex.region is not None,
        )
        if np.array_equal(new, keep_r) or not new.any():
            break
        keep_r = new
    rosettes = rosettes[keep_r]
    report("finish", 3, FINISH_STEPS, "steps")
    keep_ext = np.r_[face_keep, False]
    seg_keep = has_seg & (keep_ext[lf] | keep_ext[rf])
    pared = _pieces(st, seg_keep, nxt, strand, face_keep, rosettes)
    report("finish", FINISH_STEPS, FINISH_STEPS, "steps")
    return pared


def _both(contacts: np.ndarray, rosettes: np.ndarray, keep_r: np.ndarray) -> np.ndarray:
    """Contacts between two kept rosettes."""
    k = rosettes[keep_r]
    return np.isin(contacts[:, 0], k) & np.isin(contacts[:, 1], k)


def hole_faces(structure) -> np.ndarray:
    """(H,) int64: the faces, at the structure's reference geometry, that hold the centre of
    the largest circle drawn inside each hole of the complex's region (the circles filling a
    hole are never kept, so that face is the hole's empty middle); none without a region."""
    cx = structure.complex
    if cx.region is None or len(cx.region) < 2 or cx.vertices is None:
        return np.zeros(0, np.int64)
    pk, st, mt = structure.packing, structure.strands, structure.motifs
    q = []
    for ring in cx.region[1:]:
        inside = _in_polygon(cx.vertices, np.asarray(ring)) & ~structure.kept
        if inside.any():
            v = np.flatnonzero(inside)
            q.append(pk.z[v[np.argmax(pk.radii[v])]])
    if not q:
        return np.zeros(0, np.int64)
    ref = evaluate_motifs(mt, structure.tau, structure.theta, structure.cache).points
    z = ref[st.face_ids] + st.face_shift
    face = np.repeat(np.arange(st.n_faces), np.diff(st.face_ptr))
    nxt = np.arange(len(z)) + 1
    nxt[st.face_ptr[1:] - 1] = st.face_ptr[:-1]
    out = []
    for p in q:  # the faces whose edges a ray from p crosses an odd number of times
        a, b = z - p, z[nxt] - p
        up = (a.imag > 0) != (b.imag > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = a.real + (0 - a.imag) * (b.real - a.real) / (b.imag - a.imag)
        hits = np.bincount(face[up & (x > 0)], minlength=st.n_faces)
        out.extend(np.flatnonzero(hits % 2 == 1).tolist())
    return np.unique(np.asarray(out, np.int64))


def _in_polygon(p: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """(n,) bool: points p (n, 2) strictly inside the ring (m, 2), by the crossings of a ray."""
    a, b = ring, np.roll(ring, -1, axis=0)
    px, py = p[:, 0:1], p[:, 1:2]
    up = (a[None, :, 1] > py) != (b[None, :, 1] > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = a[None, :, 0] + (py - a[None, :, 1]) * (b[None, :, 0] - a[None, :, 0]) / (
            b[None, :, 1] - a[None, :, 1]
        )
    return ((up & (px < x)).sum(axis=1) % 2) == 1


def _region(anchor, has_seg, lf, rf, G, holes=None) -> np.ndarray:
    """(G,) bool, rule 3: the anchor faces and every face not joined to the outside (node G, and
    the ``holes`` faces) through faces that are not anchors, across strand segments."""
    out = G
    free = has_seg & ~np.r_[anchor, False][lf] & ~np.r_[anchor, False][rf]
    h = np.zeros(0, np.int64) if holes is None else holes[~anchor[holes]]
    rows = np.concatenate([lf[free], h])
    cols = np.concatenate([rf[free], np.full(len(h), out)])
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(G + 1, G + 1))
    _, label = connected_components(graph, directed=False)
    face_keep = anchor | (label[:G] != label[out])
    if not anchor.any():
        face_keep[:] = False
    return face_keep


def _pieces(st, seg_keep, nxt, strand, face_keep, rosettes) -> Pared:
    """Split every strand into its maximal stretches of kept segments, join pieces that both
    end at one crossing (a petal's tip, rule 4) and remap the crossings (the walks compiled:
    :mod:`freeform.engine.pattern.finish.kernels`)."""
    ptr, closed = st.ptr, st.closed
    P = len(st.ids)
    prev_keep = np.zeros(P, bool)
    prev_keep[nxt[seg_keep]] = True
    kept_vertex = seg_keep | prev_keep
    src, starts, rings = split_pieces(
        np.asarray(ptr, np.int64), np.asarray(closed, np.bool_), seg_keep, kept_vertex
    )
    report("finish", 4, FINISH_STEPS, "steps")
    over_v = (ptr[st.over[:, 0]] + st.over[:, 1]).astype(np.int64)
    under_v = (ptr[st.under[:, 0]] + st.under[:, 1]).astype(np.int64)
    # pieces of two strands that both end at one crossing (a petal's tip: the strands crossed
    # there and ran on into the fringe) become one piece that turns at that vertex, so the
    # tip is mitred like a star point instead of two butt ends laid over each other
    source, new_ptr, new_closed, joined = join_at_tips(src, starts, rings, over_v, under_v, P)
    lens = np.diff(new_ptr)
    piece = np.repeat(np.arange(len(lens)), lens)
    where = np.full((P, 2), -1, np.int64)  # old vertex -> [piece, k]
    where[source, 0] = piece
    where[source, 1] = np.arange(len(source)) - new_ptr[piece]
    ok = (where[over_v, 0] >= 0) & (where[under_v, 0] >= 0)
    over, under = where[over_v[ok]], where[under_v[ok]]

    def at_end(w):
        n = lens[w[:, 0]]
        return ~new_closed[w[:, 0]] & ((w[:, 1] == 0) | (w[:, 1] == n - 1))

    swap = at_end(over) & ~at_end(under)
    over2 = np.where(swap[:, None], under, over)
    under2 = np.where(swap[:, None], over, under)
    return Pared(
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


__all__ = [
    "Pared",
    "clean_silhouette",
    "face_polygon",
    "face_rosette",
    "pare_to_rosettes",
    "rosette_contacts",
    "whole_rosette_faces",
]
