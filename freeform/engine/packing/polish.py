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

from freeform.engine.complex.topology import Topology
from freeform.engine.errors import PackingError
from freeform.engine.geometry import unit
from freeform.engine.packing import newton
from freeform.engine.tolerances import TANGENCY_TOL

#: The walk is polished until its worst relative error is below this.
POLISH_BELOW = 1e-3 * TANGENCY_TOL


def polish(topo: Topology, z: np.ndarray, rad: np.ndarray, root: int, steps: int = 3):
    """Centres (V,) complex and radii (V,) after up to ``steps`` Newton steps on the tangency
    equations (:func:`tangency_residual`), by :mod:`freeform.engine.packing.newton` with full
    steps only and a fresh Jacobian each time: it stops once below POLISH_BELOW, when a step
    would not improve, or when one no longer gains a factor of ten (rounding: a rim circle's
    |c| + r − 1 is ~1e-16 / r relative). It never fails: what it cannot improve, it keeps."""
    first = int(topo.neighbours(root)[0])

    def residual(x):
        return tangency_residual(topo, *_unpack(x), root)

    def linearise(x):  # unknowns scaled by the radius: the step is r times the solution
        lu = _factor(topo, *_unpack(x), root, first)
        return lambda x_, res, _rtol: lu.solve(-res).reshape(-1, 3) * x_[:, 2:]

    settings = newton.Settings(
        tol=POLISH_BELOW,
        accept=np.inf,
        max_steps=steps,
        trials=1,
        refactor_ratio=0.0,
        stall_below=np.inf,
        stall_ratio=0.1,
        stage=None,
        what="disk packing",
    )
    x0 = np.stack([z.real, z.imag, rad], 1)
    sol = newton.solve(residual, linearise, x0, settings)
    return _unpack(sol.x)


def _unpack(x):
    return x[:, 0] + 1j * x[:, 1], x[:, 2]


def tangency_residual(topo: Topology, z, r, root: int) -> np.ndarray:
    """The equations of a disk layout (centres z (V,) complex, radii r (V,)), each relative to
    its circles, (3V,): per edge (|ci − cj| − ri − rj)/(ri + rj), per horocycle (|c| + r − 1)/r,
    then three gauge rows: the root's centre over its radius (it stays at 0), and a 0 for the
    rotation, which each step fixes instead (its first neighbour moves only along its own
    direction, :func:`_factor`).

    With E + B = 3V − 3 for a triangulated disk the system is square, and regular because the
    maximal packing is unique up to the disk's Möbius maps (rigidity)."""
    i, j = topo.edges.T
    b = topo.boundary
    edge = (np.abs(z[i] - z[j]) - r[i] - r[j]) / (r[i] + r[j])
    horo = (np.abs(z[b]) + r[b] - 1) / r[b]
    gauge = np.array([z[root].real / r[root], z[root].imag / r[root], 0.0])
    return np.concatenate([edge, horo, gauge])


def _factor(topo: Topology, z, r, root: int, first: int):
    """Sparse LU of the Jacobian of :func:`tangency_residual` in the unknowns (x, y, r) of each
    circle, each scaled by its radius (column 3v + c)."""
    nv = topo.n_vertices
    i, j = topo.edges.T
    d = z[i] - z[j]
    u = d / np.abs(d)
    s = r[i] + r[j]
    rows, cols, vals = [], [], []
    ne = len(i)
    er = np.arange(ne)
    for v, sign in ((i, 1.0), (j, -1.0)):
        for comp, val in ((0, u.real), (1, u.imag)):
            rows.append(er)
            cols.append(3 * v + comp)
            vals.append(sign * val * r[v] / s)
        rows.append(er)
        cols.append(3 * v + 2)
        vals.append(-r[v] / s)
    b = np.flatnonzero(topo.boundary)
    rb = ne + np.arange(len(b))
    ub = unit(z[b])
    for comp, val in ((0, ub.real), (1, ub.imag)):
        rows.append(rb)
        cols.append(3 * b + comp)
        vals.append(val)
    rows.append(rb)
    cols.append(3 * b + 2)
    vals.append(np.ones(len(b)))
    g = ne + len(b)
    uf = unit(z[first])
    rows.append(np.array([g, g + 1, g + 2, g + 2]))
    cols.append(np.array([3 * root, 3 * root + 1, 3 * first, 3 * first + 1]))
    vals.append(np.array([1.0, 1.0, -uf.imag, uf.real]))
    n_eq = g + 3
    if n_eq != 3 * nv:
        raise PackingError(f"disk packing: {n_eq} tangency equations for {3 * nv} unknowns")
    a = coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n_eq, 3 * nv)
    ).tocsc()
    try:
        return splu(a)
    except RuntimeError as e:
        raise PackingError(f"disk packing: the tangency system is singular ({e})") from None
