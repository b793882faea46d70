"""Polishing a disk-model layout (:mod:`freeform.engine.packing.disk`): Newton on every tangency at
once.

The walk places each circle from its parent, so its relative errors grow toward the rim, where
the circles are ~1e-4 of the origin's (≈1e-9 at 10⁴ circles, from the float64 angles it sums).
One or two Newton steps on all centres and radii together take them to rounding level.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import splu

from freeform.engine.complex.triangulation import Topology
from freeform.engine.errors import PackingError
from freeform.engine.tolerances import TANGENCY_TOL


def polish(topo: Topology, z: np.ndarray, rad: np.ndarray, root: int, steps: int = 3):
    """Centres (V,) complex and radii (V,) after up to ``steps`` Newton steps (:func:`_polish`),
    stopping once below POLISH_BELOW or when a step no longer gains a factor of ten (rounding:
    a rim circle's |c| + r − 1 is ~1e-16 / r relative)."""
    worst = _worst(topo, z, rad)
    for _ in range(steps):
        if worst < POLISH_BELOW:
            break
        pz, prad = _polish(topo, z, rad, root)
        now = _worst(topo, pz, prad)
        if now >= worst:
            break
        z, rad, improved, worst = pz, prad, now < 0.1 * worst, now
        if not improved:
            break
    return z, rad


#: The walk is polished (:func:`_polish`) until its worst relative error is below this.
POLISH_BELOW = 1e-3 * TANGENCY_TOL


def _worst(topo: Topology, z, r) -> float:
    i, j = topo.edges.T
    e = np.abs(np.abs(z[i] - z[j]) - r[i] - r[j]) / (r[i] + r[j])
    b = topo.boundary
    eb = np.abs(np.abs(z[b]) + r[b] - 1) / r[b]
    return float(max(e.max(initial=0), eb.max(initial=0)))


def _polish(topo: Topology, z, r, root: int):
    """One Newton step on all centres and radii at once, each equation relative to its circles:
    (|ci − cj| − ri − rj)/(ri + rj) = 0 per edge, (|c| + r − 1)/r = 0 per horocycle, and three
    gauge equations (the root's centre stays 0, its first neighbour's direction stays): with
    E + B = 3V − 3 for a triangulated disk the system is square, and regular because the maximal
    packing is unique up to the disk's Möbius maps (rigidity). Unknowns are scaled by the radius.

    """
    nv = topo.n_vertices
    i, j = topo.edges.T
    d = z[i] - z[j]
    dist = np.abs(d)
    u = d / dist
    s = r[i] + r[j]
    rows, cols, vals, rhs = [], [], [], []
    ne = len(i)
    er = np.arange(ne)
    # columns: 3v (x), 3v+1 (y), 3v+2 (r); unknown scaled by r[v]
    for v, sign in ((i, 1.0), (j, -1.0)):
        for comp, val in ((0, u.real), (1, u.imag)):
            rows.append(er)
            cols.append(3 * v + comp)
            vals.append(sign * val * r[v] / s)
        rows.append(er)
        cols.append(3 * v + 2)
        vals.append(-r[v] / s)
    rhs.append(-(dist - s) / s)
    b = np.flatnonzero(topo.boundary)
    rb = ne + np.arange(len(b))
    ub = z[b] / np.abs(z[b])
    for comp, val in ((0, ub.real), (1, ub.imag)):
        rows.append(rb)
        cols.append(3 * b + comp)
        vals.append(val)
    rows.append(rb)
    cols.append(3 * b + 2)
    vals.append(np.ones(len(b)))
    rhs.append(-(np.abs(z[b]) + r[b] - 1) / r[b])
    g = ne + len(b)
    first = int(topo.neighbours(root)[0])
    uf = z[first] / abs(z[first])
    rows.append(np.array([g, g + 1, g + 2, g + 2]))
    cols.append(np.array([3 * root, 3 * root + 1, 3 * first, 3 * first + 1]))
    vals.append(np.array([1.0, 1.0, -uf.imag, uf.real]))
    rhs.append(np.array([-z[root].real / r[root], -z[root].imag / r[root], 0.0]))
    n_eq = g + 3
    if n_eq != 3 * nv:
        raise PackingError(f"disk packing: {n_eq} tangency equations for {3 * nv} unknowns")
    a = coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_eq, 3 * nv)
    ).tocsc()
    try:
        step = splu(a).solve(np.concatenate(rhs)).reshape(nv, 3) * r[:, None]
    except RuntimeError as e:
        raise PackingError(f"disk packing: the tangency system is singular ({e})") from None
    return z + step[:, 0] + 1j * step[:, 1], r + step[:, 2]
