"""The patch (paper §4.3, §5): cyclic polygons and fillers, linear in τ.

For an interior circle v (centre c, radius r, degree k) the 2k-gon has the tangency points
T[v,w] with its neighbours and the midpoints M of the arcs between consecutive tangencies,
scaled about c by τ. Every vertex of every polygon is therefore

    anchor + τ_owner · spoke

with anchor = c and spoke = r · (unit direction); the incentre o of a face does not depend on τ.
The patch is built once, as index arrays and these (anchor, spoke, owner) triples; a new τ (one
global value, or one per circle) re-evaluates every vertex in one fused pass.

Notation. A *vertex instance* belongs to one polygon (polygons share no instances; on a torus
the same point appears in different frames). The edge numbered i runs from instance i to the next
instance of its polygon. For face f = (u, v, w) counter-clockwise, the pentagon of its edge (u, v)
is o, M[u,f], T[u,v], T[v,u], M[v,f]:

    edge 0  o → M[u,f]        twin: edge 4 of the pentagon of (w, u) in f
    edge 1  M[u,f] → T[u,v]   twin: u's cyclic polygon, edge T[u,v] → M[u,f]
    edge 2  T[u,v] → T[v,u]   twin: edge 2 of the pentagon of (v, u) in the face across uv;
                              the side passes through the tangency point of u and v
    edge 3  T[v,u] → M[v,f]   twin: v's cyclic polygon, edge M[v,f] → T[v,u]
    edge 4  M[v,f] → o        twin: edge 0 of the pentagon of (v, w) in f

Gadgets (paper §5) act after packing: their circles are removed, and a neighbour
builds its polygon from the tangencies it keeps, the arc across a run of r removed neighbours
split into r + 1 equal pieces. The faces of a gadget lose their pentagons; the hole gets the
gadget's fillers (four pentagons around a square's o; four pentagons and the barrel hexagon
of a bowtie). An o there is the mean of three or four arc points of different circles, so it
does not fit one owner: its τ-dependence is kept as *extra terms* τ[circle] · spoke (one per
arc point, see :meth:`Patch.tau_terms`), and for one global τ everything is still A + τ·B.
The twin rules above, and the gadgets' own, come out of one sort: every instance carries the
key of the point it is (a tangency T by its flower entry, an arc point, an incentre, a gadget
o), and an edge's twin is the edge running between the same two keys the other way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.complex.triangulation import Complex
from freeform.engine.geometry import unit
from freeform.engine.packing.layout import Packing
from freeform.engine.pattern import walks
from freeform.engine.pattern.arcs import Arcs, circle_arcs
from freeform.engine.progress import report
from freeform.engine.records import frozen

CYCLIC, PENTAGON, HEXAGON = 0, 1, 2
KIND_NAMES = ("cyclic", "pentagon", "hexagon")


@dataclass(frozen=True, eq=False)
class Patch:
    """Polygons of the patch as functions of τ.

    poly_ptr  : (G+1,) int64      CSR offsets of polygon vertex instances
    kind      : (G,) int8         CYCLIC, PENTAGON or HEXAGON
    vertex    : (G,) int64        the circle of a cyclic polygon, else -1
    face      : (G,) int64        the face of a filler outside the gadgets, else -1
    gadget    : (G,) int64        the gadget of a gadget filler (GadgetLayout numbering), else -1
    anchor    : (N,) complex128   vertex instance = anchor + τ[owner] · spoke (+ extra terms)
    spoke     : (N,) complex128
    owner     : (N,) int64        circle whose τ scales the instance, -1 for none
    extra_inst, extra_owner, extra_spoke : (X,)  further terms τ[extra_owner] · extra_spoke
                                  added to instance extra_inst: a gadget's o is the mean of
                                  arc points of 3 or 4 circles, so it has one term per circle
                                  (its own owner is -1 and its spoke 0)
    key       : (N,) int64        which point an instance is: instances with one key are one
                                  point of the patch (in different frames on a torus)
    poly_of   : (N,) int64        polygon of each instance (and of the edge starting there)
    nxt, prv  : (N,) int64        next / previous instance (edge) in the same polygon
    twin      : (N,) int64        edge on the other side of each edge, -1 on the outline
    twin_shift: (N,) complex128   twin's coordinates + twin_shift = ours (0 in the plane)
    centre    : (G,) complex128   circle centre of a cyclic polygon (nan for fillers)
    radius    : (G,) float64      circle radius of a cyclic polygon (nan for fillers)
    """

    poly_ptr: np.ndarray
    kind: np.ndarray
    vertex: np.ndarray
    face: np.ndarray
    gadget: np.ndarray
    anchor: np.ndarray
    spoke: np.ndarray
    owner: np.ndarray
    extra_inst: np.ndarray
    extra_owner: np.ndarray
    extra_spoke: np.ndarray
    key: np.ndarray
    poly_of: np.ndarray
    nxt: np.ndarray
    prv: np.ndarray
    twin: np.ndarray
    twin_shift: np.ndarray
    centre: np.ndarray
    radius: np.ndarray
    cyclic_of_vertex: np.ndarray  # (V,) polygon index of each circle's cyclic polygon, or -1

    @property
    def n_polygons(self) -> int:
        return len(self.kind)

    @property
    def sizes(self) -> np.ndarray:
        return np.diff(self.poly_ptr)

    def points(self, tau) -> np.ndarray:
        """Vertex instances for a global τ (float) or per-circle τ ((V,) array). (N,) complex."""
        z = evaluate_linear(self.anchor, self.spoke, self.owner, tau)
        if len(self.extra_inst):
            t = tau if np.ndim(tau) == 0 else np.asarray(tau, np.float64)[self.extra_owner]
            np.add.at(z, self.extra_inst, t * self.extra_spoke)
        return z

    def tau_terms(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Every τ term of every instance, (inst, circle, spoke) each (M,): instance inst moves
        by spoke per unit of τ[circle] (∂z/∂τ, the owner's terms and the extra ones)."""
        has = np.flatnonzero(self.owner >= 0)
        return (
            np.concatenate([has, self.extra_inst]),
            np.concatenate([self.owner[has], self.extra_owner]),
            np.concatenate([self.spoke[has], self.extra_spoke]),
        )


def evaluate_linear(anchor, spoke, owner, tau) -> np.ndarray:
    """anchor + τ[owner] · spoke, with τ a scalar or a per-circle array (owner -1: no τ)."""
    if np.ndim(tau) == 0:
        return anchor + np.where(owner >= 0, tau, 0.0) * spoke
    t = np.asarray(tau, np.float64)
    return anchor + np.where(owner >= 0, t[np.maximum(owner, 0)], 0.0) * spoke


def build_patch(cx: Complex, pk: Packing, has_polygon: np.ndarray | None = None) -> Patch:
    """Cyclic polygons for the circles in ``has_polygon`` (default: interior ones), the three
    pentagons of every face outside the gadgets, and each gadget's fillers (paper §5).

    Circles removed by a gadget never have a polygon. Instances are numbered: cyclic polygons
    (in circle order), the pentagons of the faces outside gadgets (in corner order), then the
    gadget fillers (squares, then bowties). Twins are found by matching point keys (see
    :class:`Patch`), which makes the rules of the module docstring, and those of the gadgets,
    one sort.
    """
    report("patch", 0, 3, "passes")  # cyclic polygons, pentagons and fillers, twins
    topo = cx.topology
    nf, nv = len(topo.faces), topo.n_vertices
    layout = cx.layout
    removed = layout.removed if layout is not None else np.zeros(nv, bool)
    face_gadget = layout.face_gadget if layout is not None else np.full(nf, -1, np.int64)
    if has_polygon is None:
        has_polygon = topo.interior.copy()
    has_polygon = np.asarray(has_polygon, bool) & ~removed
    corners = _corner_directions(topo.faces, pk)
    arcs = circle_arcs(topo, removed, corners.u_next, corners.u_prev, corners.u_mid, corners.angle)
    # keys: T entries [0, D), arc points [D, D + n_arc), incentres, then the gadgets' o's
    key_o = len(topo.flower) + int(arcs.ptr[-1])
    key_go = key_o + nf
    cyc = _cyclic_polygons(topo, pk, arcs, has_polygon)
    report("patch", 1, 3, "passes")
    corner = np.flatnonzero(face_gadget[np.arange(3 * nf) // 3] < 0)  # faces keeping pentagons
    gad = _gadget_fillers(cx, pk, arcs, key_go)  # (in the plane: refused on a torus)
    inst, pent = _instances(cyc, len(corner), gad)
    _write_pentagons(inst, pent, corner, topo, pk, corners, arcs, key_o)
    n_p = len(corner)
    sizes = np.concatenate([cyc.sizes, np.full(n_p, 5), gad.sizes]).astype(np.int64)
    poly_ptr = np.concatenate([[0], np.cumsum(sizes)])
    poly_of, nxt, prv = walks.polygon_links(poly_ptr)
    report("patch", 2, 3, "passes")
    twin = _match_twins(inst.key, nxt, key_go + gad.n_o)
    shift = _twin_shifts(pk, twin, nxt, pent, corner, topo.faces)
    patch = _record(pk, cyc, corner, gad, inst, poly_ptr, poly_of, nxt, prv, twin, shift, nv)
    report("patch", 3, 3, "passes")
    return patch


@dataclass(frozen=True, eq=False)
class _Corners:
    """Each face corner k = 3f + s (the circle v = faces[f, s]) in its face's own frame:

    z_v     (3F,) complex  v's centre there (zl: (F, 3), the face's three centres)
    u_next  (3F,) complex  unit direction of v's tangency with the corner's next circle
    u_prev  (3F,) complex  the same with the previous circle
    u_mid   (3F,) complex  the bisector, toward the minor arc's midpoint (the face angle < π)
    angle   (3F,) float64  the face angle at v, in (0, π)
    """

    zl: np.ndarray
    z_v: np.ndarray
    u_next: np.ndarray
    u_prev: np.ndarray
    u_mid: np.ndarray
    angle: np.ndarray


def _corner_directions(faces: np.ndarray, pk: Packing) -> _Corners:
    zl = pk.z[faces] + pk.face_shift  # (F,3) centres in each face's own frame
    k = np.arange(3 * len(faces))
    f, s = k // 3, k % 3
    z_v = zl.ravel()
    u_next = unit(zl[f, (s + 1) % 3] - z_v)
    u_prev = unit(zl[f, (s + 2) % 3] - z_v)
    u_mid = unit(u_next + u_prev)
    return _Corners(zl, z_v, u_next, u_prev, u_mid, np.angle(u_prev / u_next))


@dataclass(frozen=True, eq=False)
class _Cyclic:
    """The cyclic polygons' circles (n,), their sizes (n,) and their instances' (anchor, spoke,
    owner, key), each (m,)."""

    circles: np.ndarray
    sizes: np.ndarray
    anchor: np.ndarray
    spoke: np.ndarray
    owner: np.ndarray
    key: np.ndarray


def _cyclic_polygons(topo, pk: Packing, arcs: Arcs, has_polygon: np.ndarray) -> _Cyclic:
    """Around each circle, every kept tangency T followed by the points of the arc after it
    (one M, or the new points of an arc across removed circles)."""
    D = len(topo.flower)
    cyc_v = np.flatnonzero(has_polygon)
    entries = _ranges(topo.flower_ptr[cyc_v], topo.degree[cyc_v])
    emit = np.where(arcs.kept[entries], 1 + arcs.count[entries], 0)
    cyc_sizes = np.bincount(
        np.repeat(np.arange(len(cyc_v)), topo.degree[cyc_v]), weights=emit, minlength=len(cyc_v)
    ).astype(np.int64)
    e_of = np.repeat(entries, emit)
    j_of = np.arange(len(e_of)) - np.repeat(np.cumsum(emit) - emit, emit)
    is_t = j_of == 0
    arc_i = arcs.ptr[e_of] + np.maximum(j_of - 1, 0)
    owner_c = topo.flower_owner[e_of]
    dirs = arcs.tdir[e_of]
    dirs[~is_t] = arcs.dir[arc_i[~is_t]]
    key_c = np.where(is_t, e_of, D + arc_i)
    return _Cyclic(cyc_v, cyc_sizes, pk.z[owner_c], pk.radii[owner_c] * dirs, owner_c, key_c)


@dataclass(frozen=True, eq=False)
class _Instances:
    """Every instance's anchor, spoke (complex), owner and key (int64), each (N,)."""

    anchor: np.ndarray
    spoke: np.ndarray
    owner: np.ndarray
    key: np.ndarray


def _instances(cyc: _Cyclic, n_p: int, gad: _GadgetFillers) -> tuple[_Instances, slice]:
    """The instance arrays, allocated once with the cyclic polygons' and the gadget fillers'
    rows written in: cyclic polygons, then the pentagons (n_p rows of 5, left for
    :func:`_write_pentagons` at the returned slice), then the gadget fillers."""
    n_c = len(cyc.key)
    n_inst = n_c + 5 * n_p + len(gad.key)
    inst = _Instances(
        anchor=np.empty(n_inst, np.complex128),
        spoke=np.empty(n_inst, np.complex128),
        owner=np.empty(n_inst, np.int64),
        key=np.empty(n_inst, np.int64),
    )
    pent = slice(n_c, n_c + 5 * n_p)
    for name in ("anchor", "spoke", "owner", "key"):
        out = getattr(inst, name)
        out[:n_c], out[pent.stop :] = getattr(cyc, name), getattr(gad, name)
    return inst, pent


def _write_pentagons(
    inst: _Instances, pent: slice, ku, topo, pk: Packing, c: _Corners, arcs: Arcs, key_o: int
) -> None:
    """The pentagon of edge u→v of face f for each corner ku = 3f + s of u (rows of 5: o,
    M[u,f], T[u,v], T[v,u], M[v,f]), written into the instance rows ``pent``."""
    faces, r = topo.faces, pk.radii
    cv = faces.ravel()
    D = len(topo.flower)
    fk, sk = ku // 3, ku % 3
    kv = 3 * fk + (sk + 1) % 3  # corners of u and v (pentagon of edge u→v in f)
    ra, rb, rc = r[faces[:, 0]], r[faces[:, 1]], r[faces[:, 2]]
    zl = c.zl
    incentre = ((rb + rc) * zl[:, 0] + (ra + rc) * zl[:, 1] + (ra + rb) * zl[:, 2]) / (
        2 * (ra + rb + rc)
    )
    n_p = len(ku)
    eu = arcs.entry_of_corner[ku]  # u's entry toward v: T[u,v], and M[u,f] after it
    ev = arcs.entry_of_corner[kv]  # v's entry toward w: M[v,f] after it, T[v,u] next
    pa, ps = inst.anchor[pent].reshape(n_p, 5), inst.spoke[pent].reshape(n_p, 5)
    po, pkey = inst.owner[pent].reshape(n_p, 5), inst.key[pent].reshape(n_p, 5)
    pa[:, 0], pa[:, 1], pa[:, 3] = incentre[fk], c.z_v[ku], c.z_v[kv]
    pa[:, 2], pa[:, 4] = pa[:, 1], pa[:, 3]
    ps[:, 0] = 0
    ps[:, 1], ps[:, 2] = r[cv[ku]] * c.u_mid[ku], r[cv[ku]] * c.u_next[ku]
    ps[:, 3], ps[:, 4] = r[cv[kv]] * c.u_prev[kv], r[cv[kv]] * c.u_mid[kv]
    po[:, 0], po[:, 1], po[:, 3] = -1, cv[ku], cv[kv]
    po[:, 2], po[:, 4] = po[:, 1], po[:, 3]
    pkey[:, 0], pkey[:, 1], pkey[:, 2] = key_o + fk, D + arcs.ptr[eu], eu
    pkey[:, 3], pkey[:, 4] = arcs.next_entry[ev], D + arcs.ptr[ev]


def _twin_shifts(pk: Packing, twin, nxt, pent: slice, ku, faces) -> np.ndarray:
    """(N,) complex: what carries each edge's twin's coordinates into its own frame. Zero in
    the plane; on a torus an instance's offset is its face's frame (a pentagon's corner
    instances carry their corner's face_shift)."""
    shift = np.zeros(len(twin), np.complex128)
    fs = pk.face_shift.ravel()
    if fs.any():
        n_p = len(ku)
        kv = 3 * (ku // 3) + (ku % 3 + 1) % 3
        off = np.zeros(len(twin), np.complex128)
        po_ = off[pent].reshape(n_p, 5)
        po_[:, 1], po_[:, 3] = fs[ku], fs[kv]
        po_[:, 2], po_[:, 4] = po_[:, 1], po_[:, 3]
        has = twin >= 0
        shift[has] = off[has] - off[nxt[twin[has]]]  # twin's coordinates + shift = ours
    return shift


def _record(
    pk, cyc: _Cyclic, ku, gad, inst: _Instances, poly_ptr, poly_of, nxt, prv, twin, shift, nv
) -> Patch:
    """The :class:`Patch` of the polygons in instance order: cyclic, pentagons, gadgets'."""
    cyc_v, n_p, n_gad = cyc.circles, len(ku), len(gad.sizes)
    n_cyc = len(cyc_v)
    kind = np.concatenate(
        [np.full(n_cyc, CYCLIC, np.int8), np.full(n_p, PENTAGON, np.int8), gad.kind]
    )
    fk = ku // 3
    extra_inst = gad.extra_inst + len(cyc.key) + 5 * n_p  # gadget fillers come last
    return Patch(
        poly_ptr=_seal(poly_ptr, np.int64),
        kind=_seal(kind),
        vertex=_seal(np.concatenate([cyc_v, np.full(n_p + n_gad, -1)]), np.int64),
        face=_seal(np.concatenate([np.full(n_cyc, -1), fk, np.full(n_gad, -1)]), np.int64),
        gadget=_seal(np.concatenate([np.full(n_cyc + n_p, -1), gad.gadget]), np.int64),
        anchor=_seal(inst.anchor),
        spoke=_seal(inst.spoke),
        owner=_seal(inst.owner),
        extra_inst=_seal(extra_inst, np.int64),
        extra_owner=frozen(gad.extra_owner, np.int64),
        extra_spoke=frozen(gad.extra_spoke, np.complex128),
        key=_seal(inst.key, np.int64),
        poly_of=_seal(poly_of, np.int64),
        nxt=_seal(nxt, np.int64),
        prv=_seal(prv, np.int64),
        twin=_seal(twin),
        twin_shift=_seal(shift),
        centre=_seal(np.concatenate([pk.z[cyc_v], np.full(n_p + n_gad, np.nan + 0j)])),
        radius=_seal(np.concatenate([pk.radii[cyc_v], np.full(n_p + n_gad, np.nan)])),
        cyclic_of_vertex=_seal(_index_of(cyc_v, nv)),
    )


def _seal(a, dtype=None) -> np.ndarray:
    """Read-only, C-contiguous, of ``dtype``: for arrays made here and held by the record alone
    (``frozen`` would copy them once more; at 10⁵ rosettes that is 20 passes over 10⁷ items)."""
    out = np.ascontiguousarray(a, dtype=dtype)
    out.flags.writeable = False
    return out


def _index_of(cyc_v: np.ndarray, nv: int) -> np.ndarray:
    out = np.full(nv, -1, np.int64)
    out[cyc_v] = np.arange(len(cyc_v))
    return out


@dataclass(frozen=True, eq=False)
class _GadgetFillers:
    sizes: np.ndarray
    kind: np.ndarray
    gadget: np.ndarray
    key: np.ndarray
    anchor: np.ndarray
    spoke: np.ndarray
    owner: np.ndarray
    extra_inst: np.ndarray  # local to the gadget fillers' instances
    extra_owner: np.ndarray
    extra_spoke: np.ndarray
    n_o: int


_T, _ARC, _O = 0, 1, 2


def _gadget_fillers(cx: Complex, pk: Packing, arcs: Arcs, key_go: int) -> _GadgetFillers:
    """The fillers of the square and bowtie gadgets (paper §5), from vertex specs.

    Square at a, neighbours b, c, d, e counter-clockwise; i_X is X's arc point facing the
    hole (the arc after T[X, next around a]); o = mean(i_b, i_c, i_d, i_e). For consecutive
    (X, Y): pentagon o, i_X, T[X,Y], T[Y,X], i_Y.

    Bowtie a, b, c, d, e, f: i on C's arc after T[c,d]; k on E's after T[e,f]; D's arc after
    T[d,e] holds j' then j (j nearer C), F's after T[f,c] holds ℓ then ℓ' (ℓ nearer C).
    o = mean(i, j, ℓ), o' = mean(j', k, ℓ'); pentagons o i T[c,d] T[d,c] j,
    o ℓ T[f,c] T[c,f] i, o' j' T[d,e] T[e,d] k, o' k T[e,f] T[f,e] ℓ' and the barrel hexagon
    o j j' o' ℓ' ℓ (all counter-clockwise).

    A spec is (kind, entry, j): a tangency T of flower entry ``entry``, point j of the arc after
    it, or (j) a gadget's o. Squares are o's 0..S-1, bowties' o and o' are S + 2t and S + 2t + 1.
    """
    topo = cx.topology
    lay = cx.layout
    S = 0 if lay is None else len(lay.square_ring)
    B = 0 if lay is None else len(lay.bowtie_roles)
    blocks = []
    if S:
        blocks.append(_square_specs(lay.square_ring, topo.flower_entry))
    if B:
        blocks.append(_bowtie_specs(lay.bowtie_roles, topo.flower_entry, S))
    if not blocks:
        z = np.zeros(0, np.int64)
        zc = np.zeros(0, np.complex128)
        return _GadgetFillers(z, np.zeros(0, np.int8), z, z, zc, zc, z, z, z, zc, 0)
    return _fillers_of(blocks, topo, pk, arcs, key_go)


@dataclass(frozen=True, eq=False)
class _Specs:
    """One kind of gadget's fillers as vertex specs (see :func:`_gadget_fillers`).

    kind, entry, j (n,)     each filler vertex's spec, polygon after polygon
    sizes, gadget, poly_kind (g,)   each filler's vertex count, gadget and kind
    o_entry, o_j (m, k)     the (entry, j) of the k arc points each of the block's m o's averages
    """

    kind: np.ndarray
    entry: np.ndarray
    j: np.ndarray
    sizes: np.ndarray
    gadget: np.ndarray
    poly_kind: np.ndarray
    o_entry: np.ndarray
    o_j: np.ndarray


def _square_specs(ring: np.ndarray, ent) -> _Specs:
    """The four pentagons of each square gadget, ``ring`` (S, 4) its neighbours in order."""
    S = len(ring)
    X, Y = ring, np.roll(ring, -1, 1)
    e_xy = ent(X.ravel(), Y.ravel()).reshape(S, 4)
    e_yx = ent(Y.ravel(), X.ravel()).reshape(S, 4)
    e_yz = np.roll(e_xy, -1, 1)
    o = np.repeat(np.arange(S)[:, None], 4, 1)
    z0 = np.zeros((S, 4), np.int64)
    return _Specs(
        kind=np.broadcast_to([_O, _ARC, _T, _T, _ARC], (S, 4, 5)).reshape(-1),
        entry=np.stack([z0 - 1, e_xy, e_xy, e_yx, e_yz], 2).reshape(-1),
        j=np.stack([o, z0, z0, z0, z0], 2).reshape(-1),
        sizes=np.full(4 * S, 5),
        gadget=np.repeat(np.arange(S), 4),
        poly_kind=np.full(4 * S, PENTAGON),
        o_entry=e_xy,
        o_j=np.zeros_like(e_xy),
    )


def _bowtie_specs(roles: np.ndarray, ent, S: int) -> _Specs:
    """The four pentagons and the barrel hexagon of each bowtie, ``roles`` (B, 6) its
    a, b, c, d, e, f; its o's are numbered after the S squares'."""
    B = len(roles)
    a, b, c, d, e, f = roles.T
    cd, dc, de, ed = ent(c, d), ent(d, c), ent(d, e), ent(e, d)
    ef, fe, fc, cf = ent(e, f), ent(f, e), ent(f, c), ent(c, f)
    o1, o2 = S + 2 * np.arange(B), S + 2 * np.arange(B) + 1
    # (kind, entry, j) of o, i, j, j', k, ℓ, ℓ', o' and the tangencies
    O1, O2 = (_O, -1, o1), (_O, -1, o2)
    i_, k_ = (_ARC, cd, 0), (_ARC, ef, 0)
    jp, j_ = (_ARC, de, 0), (_ARC, de, 1)
    l_, lp = (_ARC, fc, 0), (_ARC, fc, 1)
    tangency = dict(cd=cd, dc=dc, de=de, ed=ed, ef=ef, fe=fe, fc=fc, cf=cf)
    T = {n: (_T, v, 0) for n, v in tangency.items()}
    polys = [
        (PENTAGON, [O1, i_, T["cd"], T["dc"], j_]),
        (PENTAGON, [O1, l_, T["fc"], T["cf"], i_]),
        (PENTAGON, [O2, jp, T["de"], T["ed"], k_]),
        (PENTAGON, [O2, k_, T["ef"], T["fe"], lp]),
        (HEXAGON, [O1, j_, jp, O2, lp, l_]),
    ]
    verts = [v for _, vs in polys for v in vs]  # 26 specs per bowtie
    col = lambda t: np.stack([np.broadcast_to(v[t], (B,)) for v in verts], 1)  # noqa: E731
    # o's (o1, o2 interleaved, as numbered): o = mean(i, j, ℓ), o' = mean(j', k, ℓ')
    ent3 = np.stack([np.stack([cd, de, fc], 1), np.stack([de, ef, fc], 1)], 1)
    j3 = np.broadcast_to(np.array([[0, 1, 0], [0, 0, 1]]), (B, 2, 3))
    return _Specs(
        kind=col(0).reshape(-1),
        entry=col(1).reshape(-1),
        j=col(2).reshape(-1),
        sizes=np.tile([len(vs) for _, vs in polys], B),
        gadget=np.repeat(S + np.arange(B), len(polys)),
        poly_kind=np.tile([k for k, _ in polys], B),
        o_entry=ent3.reshape(2 * B, 3),
        o_j=j3.reshape(2 * B, 3),
    )


def _fillers_of(blocks: list[_Specs], topo, pk: Packing, arcs: Arcs, key_go: int):
    """The gadget fillers' instances from their specs: a tangency or an arc point is its
    circle's centre plus τ·r·direction; an o has the mean of its arc points' centres as its
    anchor and one τ term per arc point (extra terms)."""
    kind = np.concatenate([b.kind for b in blocks])
    e_ = np.concatenate([b.entry for b in blocks])
    j_all = np.concatenate([b.j for b in blocks])
    D = len(topo.flower)
    r, z = pk.radii, pk.z
    own_e = topo.flower_owner
    is_o = kind == _O
    e0 = np.maximum(e_, 0)
    v = np.where(is_o, -1, own_e[e0])
    arc_at = arcs.ptr[e0] + np.where(is_o, 0, j_all)
    dirs = np.where(kind == _T, arcs.tdir[e0], arcs.dir[np.minimum(arc_at, len(arcs.dir) - 1)])
    key = np.where(kind == _T, e_, D + arc_at)
    key = np.where(is_o, key_go + j_all, key)
    # the o's, numbered as the blocks list them: each is the mean of m arc points (m = 4 for a
    # square, 3 for a bowtie), so its anchor is the mean of their centres and it has one τ term
    # per arc point, spoke / m
    o_arc = [(b.o_entry, b.o_j) for b in blocks]
    o_anchor = np.concatenate([z[own_e[oe]].mean(axis=1) for oe, _ in o_arc])
    o_m = np.concatenate([np.full(len(oe), oe.shape[1]) for oe, _ in o_arc])
    o_ptr = np.concatenate([[0], np.cumsum(o_m)])
    t_own = np.concatenate([own_e[oe].ravel() for oe, _ in o_arc])
    t_spoke = np.concatenate(
        [(r[own_e[oe]] * arcs.dir[arcs.ptr[oe] + oj] / oe.shape[1]).ravel() for oe, oj in o_arc]
    )
    oi = np.flatnonzero(is_o)  # instances that are o's, and which o each is
    which = j_all[oi]
    anchor = np.where(is_o, 0j, z[np.maximum(v, 0)])
    anchor[oi] = o_anchor[which]
    spoke = np.where(is_o, 0j, r[np.maximum(v, 0)] * dirs)
    count = o_m[which]
    xi = np.repeat(oi, count)
    t_idx = _ranges(o_ptr[which], count)
    return _GadgetFillers(
        sizes=np.concatenate([b.sizes for b in blocks]).astype(np.int64),
        kind=np.concatenate([b.poly_kind for b in blocks]).astype(np.int8),
        gadget=np.concatenate([b.gadget for b in blocks]).astype(np.int64),
        key=key.astype(np.int64),
        anchor=anchor,
        spoke=spoke,
        owner=v.astype(np.int64),
        extra_inst=xi.astype(np.int64),
        extra_owner=t_own[t_idx].astype(np.int64),
        extra_spoke=t_spoke[t_idx],
        n_o=len(o_m),
    )


def _match_twins(key: np.ndarray, nxt: np.ndarray, n_keys: int) -> np.ndarray:
    """Edge i runs from point key[i] to key[nxt[i]]; its twin is the edge running back."""
    a = np.asarray(key, np.int64)
    b = a[nxt]
    twin, dup = walks.match_twins(a, b, int(n_keys))
    if dup >= 0:
        raise AssertionError(f"patch: edge {dup} ({a[dup]} -> {b[dup]}) is in two polygons")
    return twin


def _ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Concatenation of arange(s, s + n) for each (s, n), vectorised."""
    total = int(lengths.sum())
    offs = np.repeat(np.cumsum(lengths) - lengths, lengths)
    return np.arange(total) - offs + np.repeat(starts, lengths)
