"""Laying out a Euclidean circle packing (paper §4.2), and the record of a laid-out packing.

Circles are placed breadth-first from the most interior vertex, one BFS level at a time
(vectorised), each new centre from its parent along the direction that the angle sums give
(:func:`walk`). Where the walk's seams exceed a thousandth of the tangency tolerance (beyond ~10⁴
circles) the centres are settled: a least-squares fit of every edge vector of the walk's frames,
one weighted Laplacian solve (:mod:`freeform.engine.packing.settle`), instead of Gauss–Newton with
LSQR on the lengths. A torus is laid out by the same walk on its universal cover
(:mod:`freeform.engine.packing.torus`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra

from freeform.engine.complex.topology import Topology
from freeform.engine.errors import PackingError
from freeform.engine.packing.radii import TWO_PI, corner_angles
from freeform.engine.packing.settle import settle_layout
from freeform.engine.progress import report
from freeform.engine.records import frozen
from freeform.engine.tolerances import TANGENCY_TOL


@dataclass(frozen=True, eq=False)
class Packing:
    """A laid-out circle packing.

    radii   : (V,) float64
    centers : (V,2) float64    one representative centre per vertex
    lattice : (2,2) float64 or None   period vectors (torus only)
    face_shift : (F,3) complex128     translation from each corner's representative centre to
                                      its position in the face's own frame (zero in the plane)
    """

    radii: np.ndarray
    centers: np.ndarray
    lattice: np.ndarray | None
    face_shift: np.ndarray
    angle_error: float
    tangency_error: float
    solver: str
    iterations: int
    #: "plane" (and tori), or "disk": the Euclidean circles of the Poincaré disk (.disk)
    geometry: str = "plane"

    @property
    def z(self) -> np.ndarray:
        """Centres as complex numbers, (V,) complex128."""
        return self.centers[:, 0] + 1j * self.centers[:, 1]


def layout(topo: Topology, r: np.ndarray, refine: bool = True, linear: str = "auto") -> np.ndarray:
    """Centres (V,) complex128 for tangent circles of radii r (planar complexes)."""
    root = int(np.argmax(topo.depth))
    report("layout", 0, 2, "passes")
    z, base, _ = walk(topo, r, root)
    report("layout", 1, 2, "passes")
    if refine and topo.edges.size:
        err = tangency_errors(z, r, topo.edges).max()
        if err > REFINE_ABOVE:
            off = flower_directions(topo, r)
            z = settle_layout(topo, r, z, base, off, pin=root, linear=linear)
    report("layout", 2, 2, "passes")
    return z


#: The walk's error is rounding-level on small complexes; it is settled only above this.
REFINE_ABOVE = 1e-3 * TANGENCY_TOL


def flower_directions(topo: Topology, r: np.ndarray) -> np.ndarray:
    """Offset of each flower entry's direction from the vertex's first neighbour, (D,).

    The direction from v to its m-th neighbour is base(v) + offset[m], the offset being the sum
    of v's face angles before it (counter-clockwise).
    """
    ang, _ = corner_angles(r, topo.faces)
    return flower_offsets(topo, ang)


def flower_offsets(topo: Topology, ang: np.ndarray) -> np.ndarray:
    """(D,) the sum of each vertex's face angles before each flower slot, from the angles
    (3F,) of the face corners (in any geometry: Euclidean here, hyperbolic in .disk)."""
    fc = topo.flower_corner
    a = np.where(fc >= 0, ang[np.maximum(fc, 0)], 0.0)
    # Per-row running sums, one column at a time: a global cumsum would reach 2π·V and lose
    # ~1e-10 of precision at 10^5 vertices.
    off = np.zeros(len(a))
    start, deg = topo.flower_ptr[:-1], topo.degree
    for m in range(1, int(deg.max(initial=0))):
        rows = start[deg > m]
        off[rows + m] = off[rows + m - 1] + a[rows + m - 1]
    return off


def walk(topo: Topology, r: np.ndarray, root: int):
    """Lay out circles along a breadth-first vertex tree, one level at a time.

    Each vertex carries the direction of its first neighbour; a tree edge v→w fixes w's centre
    (|zw - zv| = rv + rw exactly) and, since the edge w→v points the opposite way, w's base
    direction. Directions are sums of angles, so the error grows only with rounding and with
    the angle-sum residual along the path (shortest paths from the most interior vertex).
    Returns (z, base, (parent, child)) with the tree's edges.
    """
    nv = topo.n_vertices
    off = flower_directions(topo, r)
    adj = coo_matrix(
        (np.ones(len(topo.flower)), (topo.flower_owner, topo.flower)), shape=(nv, nv)
    ).tocsr()
    order, pred = breadth_first_order(adj, root, directed=True, return_predecessors=True)
    if len(order) != nv:
        missing = int(np.setdiff1d(np.arange(nv), order)[0])
        raise PackingError(f"layout could not reach vertex {missing}")
    # in a breadth-first tree a vertex's depth is its graph distance from the root
    depth = dijkstra(adj, indices=root, unweighted=True).astype(np.int64)
    children = order[1:]
    parents = pred[children]
    e_pw = topo.flower_entry(parents, children)
    e_wp = topo.flower_entry(children, parents)
    by_level = np.argsort(depth[children], kind="stable")
    children, parents, e_pw, e_wp = (a[by_level] for a in (children, parents, e_pw, e_wp))
    bounds = np.searchsorted(depth[children], np.arange(1, depth.max() + 2))
    z = np.zeros(nv, np.complex128)
    base = np.zeros(nv)
    for lv in range(len(bounds) - 1):
        sl = slice(bounds[lv], bounds[lv + 1])
        p, w = parents[sl], children[sl]
        d = base[p] + off[e_pw[sl]]
        z[w] = z[p] + (r[p] + r[w]) * np.exp(1j * d)
        # wrapped: unwrapped directions grow by ~π a level and lose low bits
        base[w] = np.remainder(d + np.pi - off[e_wp[sl]], TWO_PI)
    return z, base, (parents, children)


def tangency_errors(z: np.ndarray, r: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """| |ci-cj| - (ri+rj) | / (ri+rj) per edge, (E,)."""
    i, j = edges[:, 0], edges[:, 1]
    s = r[i] + r[j]
    return np.abs(np.abs(z[i] - z[j]) - s) / s


def align_to(z: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotate and translate the layout (never scale or reflect it) to best match the complex's
    own drawing in least squares: a design then stands the way its complex was drawn.

    In complex numbers the best rotation of centred points a onto centred points b is the
    phase of Σ conj(a)·b (2D Kabsch).
    """
    a = z - z.mean()
    b = target - target.mean()
    s = np.sum(np.conj(a) * b)
    rot = s / abs(s) if abs(s) > 0 else 1.0
    return a * rot + target.mean()


def finite_packing(
    topo, r, z, angle_err: float, solver: str, iters: int, geometry="plane", what="layout"
) -> Packing:
    """The record of a laid-out packing of a disk (no lattice), once its layout is checked:
    every edge's circles tangent to TANGENCY_TOL, else a PackingError naming ``what``."""
    terr = float(tangency_errors(z, r, topo.edges).max()) if len(topo.edges) else 0.0
    if terr > TANGENCY_TOL:
        raise PackingError(f"{what} tangency error {terr:.3g} exceeds {TANGENCY_TOL:g}")
    return Packing(
        radii=frozen(r),
        centers=frozen(np.stack([z.real, z.imag], axis=1)),
        lattice=None,
        face_shift=frozen(np.zeros(topo.faces.shape, np.complex128)),
        angle_error=angle_err,
        tangency_error=terr,
        solver=solver,
        iterations=iters,
        geometry=geometry,
    )
