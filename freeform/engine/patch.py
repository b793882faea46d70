"""The patch (paper §4.3, DESIGN §4): cyclic polygons and filler pentagons, linear in τ.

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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .complex import Complex
from .packing import Packing
from .records import frozen

CYCLIC, PENTAGON, HEXAGON = 0, 1, 2
KIND_NAMES = ("cyclic", "pentagon", "hexagon")


@dataclass(frozen=True, eq=False)
class Patch:
    """Polygons of the patch as functions of τ.

    poly_ptr  : (G+1,) int64      CSR offsets of polygon vertex instances
    kind      : (G,) int8         CYCLIC, PENTAGON or HEXAGON
    vertex    : (G,) int64        the circle of a cyclic polygon, else -1
    face      : (G,) int64        the face of a filler, else -1
    anchor    : (N,) complex128   vertex instance = anchor + τ[owner] · spoke
    spoke     : (N,) complex128
    owner     : (N,) int64        circle whose τ scales the instance, -1 for none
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
    anchor: np.ndarray
    spoke: np.ndarray
    owner: np.ndarray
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
        return evaluate_linear(self.anchor, self.spoke, self.owner, tau)


def evaluate_linear(anchor, spoke, owner, tau) -> np.ndarray:
    """anchor + τ[owner] · spoke, with τ a scalar or a per-circle array (owner -1: no τ)."""
    if np.ndim(tau) == 0:
        return anchor + np.where(owner >= 0, tau, 0.0) * spoke
    t = np.asarray(tau, np.float64)
    return anchor + np.where(owner >= 0, t[np.maximum(owner, 0)], 0.0) * spoke


def _unit(z: np.ndarray) -> np.ndarray:
    return z / np.abs(z)


def build_patch(cx: Complex, pk: Packing, has_polygon: np.ndarray | None = None) -> Patch:
    """Cyclic polygons for the circles in ``has_polygon`` (default: interior ones) and the three
    pentagons of every face."""
    topo = cx.topology
    faces = topo.faces
    nf, nv = len(faces), topo.n_vertices
    r = pk.radii
    if has_polygon is None:
        has_polygon = topo.interior.copy()
    zl = pk.z[faces] + pk.face_shift  # (F,3) centres in each face's own frame
    k = np.arange(3 * nf)
    f, s = k // 3, k % 3
    cv = faces.ravel()
    z_v = zl.ravel()
    z_next = zl[f, (s + 1) % 3]
    z_prev = zl[f, (s + 2) % 3]
    u_next = _unit(z_next - z_v)  # direction of v's tangency with its next neighbour in f
    u_prev = _unit(z_prev - z_v)
    u_mid = _unit(u_next + u_prev)  # the face angle at v is < π: the bisector is the minor arc's
    entry_of_corner = np.full(3 * nf, -1, np.int64)
    fc = topo.flower_corner
    entry_of_corner[fc[fc >= 0]] = np.flatnonzero(fc >= 0)

    # ---- cyclic polygons: T_0, M_0, T_1, M_1, ... around each circle with a polygon
    cyc_v = np.flatnonzero(has_polygon)
    deg = topo.degree[cyc_v]
    cyc_sizes = 2 * deg
    cyc_ptr = np.concatenate([[0], np.cumsum(cyc_sizes)])
    n_cyc_inst = int(cyc_ptr[-1])
    owner_c = np.repeat(cyc_v, cyc_sizes)
    entries = _ranges(topo.flower_ptr[cyc_v], deg)
    corners = fc[entries]
    dirs = np.empty(n_cyc_inst, np.complex128)
    dirs[0::2] = u_next[corners]
    dirs[1::2] = u_mid[corners]
    anchor_c = pk.z[owner_c]
    spoke_c = r[owner_c] * dirs

    # ---- pentagons: (f, s) for each face and slot, 5 instances each
    ku, kv = k, 3 * f + (s + 1) % 3  # corners of u and v (pentagon of edge u→v in f)
    ra, rb, rc = r[faces[:, 0]], r[faces[:, 1]], r[faces[:, 2]]
    incentre = ((rb + rc) * zl[:, 0] + (ra + rc) * zl[:, 1] + (ra + rb) * zl[:, 2]) / (
        2 * (ra + rb + rc)
    )
    pent_anchor = np.stack([incentre[f], z_v[ku], z_v[ku], z_v[kv], z_v[kv]], axis=1)
    pent_spoke = np.stack(
        [
            np.zeros(3 * nf, np.complex128),
            r[cv[ku]] * u_mid[ku],
            r[cv[ku]] * u_next[ku],
            r[cv[kv]] * u_prev[kv],
            r[cv[kv]] * u_mid[kv],
        ],
        axis=1,
    )
    pent_owner = np.stack([np.full(3 * nf, -1, np.int64), cv[ku], cv[ku], cv[kv], cv[kv]], axis=1)

    n_cyc = len(cyc_v)
    n_pent = 3 * nf
    base_p = n_cyc_inst
    pent_start = base_p + 5 * k  # instance index of vertex 0 of pentagon k

    cyclic_of_vertex = np.full(nv, -1, np.int64)
    cyclic_of_vertex[cyc_v] = np.arange(n_cyc)
    cyc_start_of_v = np.full(nv, -1, np.int64)
    cyc_start_of_v[cyc_v] = cyc_ptr[:-1]

    n_inst = n_cyc_inst + 5 * n_pent
    twin = np.full(n_inst, -1, np.int64)
    shift = np.zeros(n_inst, np.complex128)
    fs = pk.face_shift.ravel()

    # cyclic edges ↔ pentagon edges 1 and 3
    local = np.arange(n_cyc_inst) - np.repeat(cyc_ptr[:-1], cyc_sizes)
    corner_i = corners[np.arange(n_cyc_inst) // 2]  # corner of entry i (T_i, M_i share it)
    even = local % 2 == 0
    ev = np.flatnonzero(even)
    od = np.flatnonzero(~even)
    # T_i → M_i  ↔  pentagon (corner_i) edge 1
    twin[ev] = pent_start[corner_i[ev]] + 1
    shift[ev] = -fs[corner_i[ev]]
    # M_i → T_{i+1}  ↔  pentagon of (w → v) in the same face, edge 3; w is v's prev in the face
    kw = 3 * (corner_i[od] // 3) + (corner_i[od] % 3 + 2) % 3
    twin[od] = pent_start[kw] + 3
    shift[od] = -fs[corner_i[od]]

    # pentagon edges
    p0 = pent_start
    prev_slot = 3 * f + (s + 2) % 3
    next_slot = 3 * f + (s + 1) % 3
    twin[p0 + 0] = pent_start[prev_slot] + 4
    twin[p0 + 4] = pent_start[next_slot] + 0
    # edge 1 ↔ u's cyclic edge T → M of the entry of corner ku
    eu = entry_of_corner[ku]
    has_u = has_polygon[cv[ku]]
    loc_u = eu - topo.flower_ptr[cv[ku]]
    twin[p0[has_u] + 1] = cyc_start_of_v[cv[ku][has_u]] + 2 * loc_u[has_u]
    shift[p0[has_u] + 1] = fs[ku[has_u]]
    # edge 3 ↔ v's cyclic edge M → T of the entry of corner kv
    evv = entry_of_corner[kv]
    has_v = has_polygon[cv[kv]]
    loc_v = evv - topo.flower_ptr[cv[kv]]
    twin[p0[has_v] + 3] = cyc_start_of_v[cv[kv][has_v]] + 2 * loc_v[has_v] + 1
    shift[p0[has_v] + 3] = fs[kv[has_v]]
    # edge 2 ↔ edge 2 of the pentagon across the edge (the face's corner at v whose next is u)
    across = _corner_across(faces, nv)
    g = across[k]
    ok = g >= 0
    twin[p0[ok] + 2] = pent_start[g[ok]] + 2
    # u's position in frame f minus in frame g
    ug = 3 * (g[ok] // 3) + (g[ok] % 3 + 1) % 3  # in g = (v, u, x) u is the next of v's corner
    shift[p0[ok] + 2] = fs[ku[ok]] - fs[ug]

    sizes = np.concatenate([cyc_sizes, np.full(n_pent, 5)])
    poly_ptr = np.concatenate([[0], np.cumsum(sizes)])
    poly_of = np.repeat(np.arange(n_cyc + n_pent), sizes)
    start = poly_ptr[poly_of]
    idx = np.arange(n_inst)
    nxt = np.where(idx + 1 == poly_ptr[poly_of + 1], start, idx + 1)
    prv = np.where(idx == start, poly_ptr[poly_of + 1] - 1, idx - 1)

    kind = np.concatenate([np.full(n_cyc, CYCLIC, np.int8), np.full(n_pent, PENTAGON, np.int8)])
    centre = np.concatenate([pk.z[cyc_v], np.full(n_pent, np.nan + 0j)])
    radius = np.concatenate([r[cyc_v], np.full(n_pent, np.nan)])
    return Patch(
        poly_ptr=frozen(poly_ptr, np.int64),
        kind=frozen(kind),
        vertex=frozen(np.concatenate([cyc_v, np.full(n_pent, -1)]), np.int64),
        face=frozen(np.concatenate([np.full(n_cyc, -1), f]), np.int64),
        anchor=frozen(np.concatenate([anchor_c, pent_anchor.ravel()])),
        spoke=frozen(np.concatenate([spoke_c, pent_spoke.ravel()])),
        owner=frozen(np.concatenate([owner_c, pent_owner.ravel()]), np.int64),
        poly_of=frozen(poly_of, np.int64),
        nxt=frozen(nxt, np.int64),
        prv=frozen(prv, np.int64),
        twin=frozen(twin),
        twin_shift=frozen(shift),
        centre=frozen(centre),
        radius=frozen(radius),
        cyclic_of_vertex=frozen(cyclic_of_vertex),
    )


def _corner_across(faces: np.ndarray, nv: int) -> np.ndarray:
    """For corner k = (u in f, next v): the corner of v in the face across edge uv (whose next
    is u), or -1 on the boundary. (3F,) int64."""
    cv = faces.ravel()
    cn = np.roll(faces, -1, axis=1).ravel()
    key = cv * nv + cn
    order = np.argsort(key)
    want = cn * nv + cv
    pos = np.minimum(np.searchsorted(key[order], want), len(key) - 1)
    hit = key[order][pos] == want
    return np.where(hit, order[pos], -1)


def _ranges(starts: np.ndarray, lengths: np.ndarray) -> np.ndarray:
    """Concatenation of arange(s, s + n) for each (s, n), vectorised."""
    total = int(lengths.sum())
    offs = np.repeat(np.cumsum(lengths) - lengths, lengths)
    return np.arange(total) - offs + np.repeat(starts, lengths)
