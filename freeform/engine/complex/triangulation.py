"""The complex: a triangulated disk (or torus) and its derived topology (paper §4.1).

Faces are counter-clockwise triples of vertex indices. Everything the later stages need about the
combinatorics (flowers, boundary, depth from the boundary) is derived once here, vectorised, and
stored in a frozen :class:`Topology`.

A *corner* is a (face, slot) pair numbered ``3 * face + slot``; corner k sits at vertex
``faces.flat[k]`` and, going counter-clockwise around that vertex, sees the face's *next* vertex
and then its *prev* vertex. Chaining corners whose prev equals the next corner's next gives each
vertex's flower (its neighbours in counter-clockwise order).

Gadget markings are checked against the topology in :mod:`freeform.engine.complex.gadgets`
(``Gadgets`` is importable from here too).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra

from freeform.engine.complex.gadgets import GadgetLayout, Gadgets, gadget_input, gadget_layout
from freeform.engine.complex.topology import Topology
from freeform.engine.complex.validation import check_faces as _check_faces
from freeform.engine.complex.validation import check_vertices as _check_vertices
from freeform.engine.complex.validation import fail as _fail
from freeform.engine.complex.validation import normalised
from freeform.engine.geometry import ccw
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class Complex:
    """A validated complex. Build it with :func:`make_complex`, never directly.

    faces    : (F,3) int64 counter-clockwise
    vertices : (V,2) float64 or None  the complex's own drawing (not the packing); optional
    keep     : (V,) bool or None      an artist's keep mask for rosettes (paper §7)
    """

    faces: np.ndarray
    n_vertices: int
    vertices: np.ndarray | None
    torus: bool
    keep: np.ndarray | None
    gadgets: Gadgets
    topology: Topology
    source: str = ""
    layout: GadgetLayout | None = None  # the validated gadgets (set by make_complex)
    #: (V,) complex128 or None: ``vertices`` centred and scaled to unit RMS radius. The drawing
    #: only orients a layout, so this is what the engine uses: a complex drawn at an offset of
    #: 1e9 or a scale of 1e150 then packs exactly as the same complex drawn near 0.
    drawing: np.ndarray | None = None
    # (V,) hyperbolic radii of a patch of a regular tessellation's regular packing, whose
    # hyperbolic centres are ``vertices`` (Poincaré points): the disk packing draws it as given
    # (engine.complex.regular); None: the maximal packing, solved
    disk_radii: np.ndarray | None = None
    tuning: object = None  # engine.pattern.tuning.Tuning | None: per-rosette τ, α, colour
    #: the region a ``--complex region`` design was made for, in the design's own coordinates
    #: (the packing is fitted to it): a tuple of (n, 2) float64 rings, the outer ring first,
    #: then the holes; None for other complexes. ``--finish frame`` clips to it by default.
    region: tuple | None = None
    #: engine.complex.symmetry.Symmetry | None: the rosette group that maps the complex onto
    #: itself (``--symmetry cN|dN``), its frame and its permutation of the vertices; the
    #: packing is then made exactly symmetric (engine/packing/symmetry.py)
    symmetry: object = None


def make_complex(
    faces,
    vertices=None,
    *,
    n_vertices: int | None = None,
    torus: bool = False,
    keep=None,
    gadgets: Gadgets | None = None,
    source: str = "",
    field: str = "",
) -> Complex:
    """Validate a triangulation and derive its topology.

    Raises :class:`ComplexError` naming the offending face or vertex for: faces that are not
    triangles, out-of-range or repeated vertices in a face, repeated faces, an edge in more than
    two faces, inconsistent orientation, a vertex in no face, several components, a non-manifold
    vertex, holes, a surface that is neither a disk nor (with ``torus``) a torus, and non-finite
    coordinates; and gadgets that are misplaced or overlap (:func:`gadget_layout`).

    Sizes are checked before anything is allocated for them: at most the ``faces`` limit of
    :mod:`freeform.engine.limits`, and at most 3 vertices per face (each vertex must be in a face),
    so a vertex index of 10^12 is refused instead of sizing arrays by it. ``field`` prefixes the
    names of input fields in messages (``complex.`` for a file: ``complex.faces[12][2]``).
    """
    f = _check_faces(faces, source, field)
    verts = None if vertices is None else _check_vertices(vertices, source, field)
    n_vertices = _vertex_count(f, verts, n_vertices, source)
    drawing = None if verts is None else normalised(verts)
    if drawing is not None and not torus:
        f = _orient_by_coordinates(f, drawing)
    topo = _derive_topology(f, n_vertices, torus, source)
    keep_arr = None if keep is None else _keep_mask(keep, n_vertices, source)
    g = gadget_input(gadgets, source)
    layout = gadget_layout(topo, g, torus, source)
    return Complex(
        faces=frozen(f, np.int64),
        n_vertices=int(n_vertices),
        vertices=None if verts is None else frozen(verts, np.float64),
        torus=bool(torus),
        keep=keep_arr,
        gadgets=g,
        topology=topo,
        source=source,
        layout=layout,
        drawing=None if drawing is None else frozen(drawing, np.complex128),
    )


def _vertex_count(f: np.ndarray, verts, n_vertices: int | None, source: str) -> int:
    """The number of vertices: of the coordinates if given (then ``n_vertices`` must agree),
    else ``n_vertices`` or one more than the largest index; checked against the faces (every
    vertex in a face: at most 3 per face, before anything is sized by it)."""
    if verts is not None:
        if n_vertices is not None and n_vertices != len(verts):
            _fail(source, f"{len(verts)} vertex coordinates given for {n_vertices} vertices")
        n_vertices = len(verts)
    if n_vertices is None:
        n_vertices = int(f.max()) + 1 if len(f) else 0
    if verts is None and n_vertices > 3 * len(f):  # (coordinates, if given, are a count)
        bad = int(np.argmax(f.max(axis=1) >= 3 * len(f))) if f.max() >= 3 * len(f) else None
        what = (
            f"face {bad} names vertex {int(f[bad].max())}"
            if bad is not None
            else (f"{n_vertices} vertices are given")
        )
        _fail(
            source,
            f"{what}, but {len(f)} faces have at most {3 * len(f)} vertices (every vertex "
            "must be in a face)",
        )
    if len(f) and f.max() >= n_vertices:
        bad = int(np.argmax(f.max(axis=1) >= n_vertices))
        _fail(
            source,
            f"face {bad} names vertex {int(f[bad].max())}, but there are only "
            f"{n_vertices} vertices",
        )
    return n_vertices


def _keep_mask(keep, n_vertices: int, source: str) -> np.ndarray:
    keep_arr = np.asarray(keep)
    if keep_arr.shape != (n_vertices,):
        _fail(source, f"keep mask has shape {keep_arr.shape}, expected ({n_vertices},)")
    return frozen(keep_arr.astype(bool))


def _orient_by_coordinates(f: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Faces are stored counter-clockwise: flip a consistently clockwise complex as a whole
    (``z``: the normalised drawing, (V,) complex)."""
    p = z[f]
    if ccw(p[:, 0], p[:, 1], p[:, 2]).sum() < 0:
        return f[:, ::-1].copy()
    return f


def _derive_topology(f: np.ndarray, nv: int, torus: bool, source: str) -> Topology:
    """The :class:`Topology` of valid faces (F, 3) on nv vertices, or the error naming what
    makes them no disk (or, with ``torus``, no torus)."""
    cv = f.ravel()
    cn = np.roll(f, -1, axis=1).ravel()
    cp = np.roll(f, -2, axis=1).ravel()
    _check_edges(cv, cn, nv, source)
    _check_connected(cv, cn, nv, source)
    order, ptr, is_bnd = _chain_corners(cv, cn, cp, nv, source)
    flower, flower_corner, fptr = _flowers(order, ptr, is_bnd, cn, cp)
    on_bnd, cycles = _boundary_edges(cv, cn, nv)
    euler = nv - (len(cv) + int(on_bnd.sum())) // 2 + len(f)
    _check_surface(cycles, euler, torus, source)
    edges = _undirected_edges(cv, cn, on_bnd, nv)
    bnd_cycle = np.asarray(cycles[0] if cycles else [], np.int64)
    return Topology(
        n_vertices=nv,
        faces=frozen(f, np.int64),
        flower_ptr=frozen(fptr, np.int64),
        flower=frozen(flower, np.int64),
        flower_corner=frozen(flower_corner, np.int64),
        degree=frozen(np.diff(fptr), np.int64),
        boundary=frozen(is_bnd, bool),
        boundary_cycle=frozen(bnd_cycle, np.int64),
        depth=frozen(_depth(edges, is_bnd, nv), np.int64),
        edges=frozen(edges, np.int64),
    )


def _check_connected(cv, cn, nv: int, source: str) -> None:
    """Every vertex in a face, and one component."""
    used = np.zeros(nv, bool)
    used[cv] = True
    if not used.all():
        _fail(source, f"vertex {int(np.argmin(used))} is in no face")
    adj = coo_matrix((np.ones(len(cv)), (cv, cn)), shape=(nv, nv)).tocsr()
    ncomp, labels = connected_components(adj, directed=False)
    if ncomp > 1:
        other = int(np.argmax(labels != labels[0]))
        _fail(
            source,
            f"the complex has {ncomp} components (vertex {other} is not connected to vertex 0)",
        )


def _boundary_edges(cv, cn, nv: int):
    """(on_bnd (3F,) bool, cycles): directed edges with no reverse are boundary edges, and
    since each boundary vertex has one out-edge they chain into the boundary cycles."""
    key = cv * nv + cn
    srt = np.sort(key)  # directed edges are unique (_check_edges): a sorted search is isin
    rev = cn * nv + cv
    pos = np.minimum(np.searchsorted(srt, rev), len(srt) - 1)
    on_bnd = srt[pos] != rev
    nxt = np.full(nv, -1, np.int64)
    nxt[cv[on_bnd]] = cn[on_bnd]
    return on_bnd, _boundary_cycles(nxt)


def _check_surface(cycles: list, euler: int, torus: bool, source: str) -> None:
    """A torus: no boundary, Euler characteristic 0. A disk: one boundary cycle, Euler
    characteristic 1."""
    if torus:
        if cycles:
            _fail(source, f"a torus has no boundary, but vertex {int(cycles[0][0])} is on one")
        if euler != 0:
            _fail(source, f"not a torus: Euler characteristic V - E + F = {euler}, expected 0")
        return
    if not cycles:
        kind = "a sphere" if euler == 2 else f"a closed surface (Euler characteristic {euler})"
        hint = '; set "torus": true' if euler == 0 else ""
        _fail(source, f"the complex has no boundary: it is {kind}, not a disk{hint}")
    if len(cycles) > 1:
        _fail(
            source,
            f"the complex has {len(cycles) - 1} hole(s): {len(cycles)} boundary "
            f"cycles (vertex {int(cycles[1][0])} lies on the second)",
        )
    if euler != 1:
        _fail(
            source,
            f"not a disk: Euler characteristic V - E + F = {euler}, expected 1 "
            "(the surface has handles)",
        )


def _undirected_edges(cv, cn, on_bnd, nv: int) -> np.ndarray:
    """(E, 2) each undirected edge once, (i, j) with i < j, sorted: as its directed edge
    i < j, or as the one boundary direction."""
    once = (cv < cn) | on_bnd
    lo, hi = np.minimum(cv, cn)[once], np.maximum(cv, cn)[once]
    ekey = np.sort(lo * nv + hi)
    return np.stack([ekey // nv, ekey % nv], axis=1)


def _check_edges(cv, cn, nv, source):
    """Every directed edge once (consistent orientation); every undirected edge in <= 2 faces."""
    und = np.sort(np.stack([cv, cn], axis=1), axis=1)
    ukey = und[:, 0] * nv + und[:, 1]
    uniq, inv, counts = np.unique(ukey, return_inverse=True, return_counts=True)
    if (counts > 2).any():
        k = int(np.argmax(counts[inv] > 2))
        faces = (np.flatnonzero(inv == inv[k]) // 3).tolist()
        _fail(
            source,
            f"edge ({und[k, 0]}, {und[k, 1]}) is in {len(faces)} faces {faces}; "
            "an edge may be in at most two",
        )
    dkey = cv * nv + cn
    _, dinv, dcounts = np.unique(dkey, return_inverse=True, return_counts=True)
    if (dcounts > 1).any():
        k = int(np.argmax(dcounts[dinv] > 1))
        faces = (np.flatnonzero(dinv == dinv[k]) // 3).tolist()
        _fail(
            source,
            f"faces {faces[0]} and {faces[1]} are oriented inconsistently: both run "
            f"along edge ({cv[k]} -> {cn[k]}) in the same direction",
        )


def _chain_corners(cv, cn, cp, nv, source):
    """Order the corners around each vertex counter-clockwise.

    Returns (order, ptr, is_boundary): ``order[ptr[v]:ptr[v+1]]`` are v's corners in
    counter-clockwise order, starting, at a boundary vertex, from the corner after the boundary.
    """
    nc = len(cv)
    key = cv * nv + cn
    srt = np.argsort(key, kind="stable")
    want = cv * nv + cp
    pos = np.searchsorted(key[srt], want)
    pos = np.minimum(pos, nc - 1)
    hit = key[srt][pos] == want
    succ = np.where(hit, srt[pos], -1)
    has_pred = np.zeros(nc, bool)
    has_pred[succ[succ >= 0]] = True

    count = np.bincount(cv, minlength=nv)
    starts_per_v = np.bincount(cv[~has_pred], minlength=nv)
    if (starts_per_v > 1).any():
        v = int(np.argmax(starts_per_v > 1))
        _fail(
            source,
            f"vertex {v} is not manifold: its faces form {starts_per_v[v]} separate "
            "fans (its link is not a single path or cycle)",
        )
    is_bnd = starts_per_v == 1
    # start corner: the one without a predecessor, else the lowest-numbered corner at v
    start = np.full(nv, nc, np.int64)
    np.minimum.at(start, cv, np.arange(nc))
    lone = np.flatnonzero(~has_pred)
    start[cv[lone]] = lone

    ptr = np.zeros(nv + 1, np.int64)
    np.cumsum(count, out=ptr[1:])
    order = np.full(nc, -1, np.int64)
    cur = start.copy()
    alive = np.ones(nv, bool)
    for step in range(int(count.max())):
        idx = np.flatnonzero(alive & (step < count))
        order[ptr[idx] + step] = cur[idx]
        cur[idx] = succ[cur[idx]]
        alive[idx] = (cur[idx] >= 0) & (cur[idx] != start[idx])
        alive &= step + 1 < count
    visited = np.zeros(nc, bool)
    visited[order[order >= 0]] = True
    seen = np.bincount(cv[visited], minlength=nv)
    if (seen != count).any():
        v = int(np.argmax(seen != count))
        _fail(source, f"vertex {v} is not manifold: its link is not a single path or cycle")
    return order, ptr, is_bnd


def _flowers(order, ptr, is_bnd, cn, cp):
    """Neighbour lists from ordered corners (a boundary vertex has one more neighbour)."""
    nv = len(is_bnd)
    count = np.diff(ptr)
    deg = count + is_bnd
    fptr = np.zeros(nv + 1, np.int64)
    np.cumsum(deg, out=fptr[1:])
    owner = np.repeat(np.arange(nv), count)
    local = np.arange(len(order)) - ptr[owner]
    dst = fptr[owner] + local
    flower = np.empty(fptr[-1], np.int64)
    flower_corner = np.full(fptr[-1], -1, np.int64)
    flower[dst] = cn[order]
    flower_corner[dst] = order
    b = np.flatnonzero(is_bnd)
    last_corner = order[ptr[b + 1] - 1]
    flower[fptr[b + 1] - 1] = cp[last_corner]
    return flower, flower_corner, fptr


def _boundary_cycles(nxt: np.ndarray) -> list[np.ndarray]:
    cycles = []
    seen = np.zeros(len(nxt), bool)
    for s in np.flatnonzero(nxt >= 0):
        if seen[s]:
            continue
        cyc = []
        v = s
        while not seen[v]:
            seen[v] = True
            cyc.append(v)
            v = nxt[v]
        cycles.append(np.asarray(cyc, np.int64))
    return cycles


def _depth(edges: np.ndarray, is_bnd: np.ndarray, nv: int) -> np.ndarray:
    if not is_bnd.any():
        return np.full(nv, nv, np.int64)
    g = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(nv, nv)).tocsr()
    d = dijkstra(g, directed=False, indices=np.flatnonzero(is_bnd), unweighted=True, min_only=True)
    return np.where(np.isfinite(d), d, nv).astype(np.int64)
