"""Settling a circle layout (paper §4.2): centres that fit every edge vector of the breadth-first
walk's frames in least squares (:func:`settle_layout`), for packings past some 10⁴ circles.

``off`` is :func:`.layout.flower_directions` (each flower entry's direction from its vertex's
first neighbour) and ``base`` the walk's per-vertex direction of that first neighbour.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.triangulation import Topology
from freeform.engine.packing import spd


def edge_vectors(topo: Topology, r: np.ndarray, base: np.ndarray, off: np.ndarray) -> np.ndarray:
    """The vector from each vertex to each flower neighbour, (D,) complex128, as seen from the
    vertex's own frame: length r_v + r_w, direction base(v) + offset."""
    owner = topo.flower_owner
    return (r[owner] + r[topo.flower]) * np.exp(1j * (base[owner] + off))


def settle_layout(topo, r, z, base, off, pin: int, linear: str = "auto", rtol: float = 1e-4):
    """Centres that fit every edge vector of the walk's frames in least squares.

    Why the walk alone is not enough at 10⁶ circles: each vertex's frame is exact along its
    tree path, but the angle sums are 2π only to rounding (~10⁻¹⁵ each), and a non-tree edge
    closes a loop whose holonomy is the sum of the defects it encloses, turned about their
    centres: an error that grows like the number of enclosed vertices times the lever arm,
    about n·10⁻¹⁵ (1e-10 at 10⁵, 1e-9 at 10⁶), concentrated on the seams where two branches
    of the tree meet. The *directions* of the edges, though, are right to rounding everywhere
    (they are local). So: keep every directed edge's vector t_vw from v's frame, and solve

        min_z  Σ_(v→w)  |z_w - z_v - t_vw|² / (r_v + r_w)²

    (relative residuals; each undirected edge counted from both ends, which averages the two
    frames). Its normal equations are a weighted graph Laplacian (SPD once ``pin`` is fixed), solved
    for the correction to the walk by :mod:`freeform.engine.packing.spd`; the misfit that remains is
    local rounding, not an accumulated rotation. No Gauss–Newton on the lengths (and no global
    least-squares on a 2V-column rigidity matrix) is needed.
    """
    t = edge_vectors(topo, r, base, off)
    v, w = topo.flower_owner, topo.flower
    wt = 1.0 / (r[v] + r[w]) ** 2
    resid = wt * (t - (z[w] - z[v]))
    nv = topo.n_vertices
    rhs = np.bincount(w, resid.real, nv) - np.bincount(v, resid.real, nv)
    rhs = rhs + 1j * (np.bincount(w, resid.imag, nv) - np.bincount(v, resid.imag, nv))
    # L = Σ wt (e_w - e_v)(e_w - e_v)ᵀ over directed entries: each edge twice, weight 2·wt
    fixed = np.zeros(nv, bool)
    fixed[pin] = True
    rhs[pin] = 0.0
    dz = np.zeros(nv, np.complex128)
    if np.abs(rhs).max() > 0:
        a = spd.laplacian(topo.flower_ptr, w, 2.0 * wt, fixed)
        lin = spd.solver(a, linear)
        dz = lin.solve(a, rhs.real, rtol=rtol) + 1j * lin.solve(a, rhs.imag, rtol=rtol)
        dz[pin] = 0.0
    return z + dz
