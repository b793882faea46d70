"""Radii of a Euclidean circle packing (paper §4.2): angle sums, Newton, Collins–Stephenson.

For a corner at vertex i of face (i, j, k) with radii r, the triangle of centres has sides
ri+rj, ri+rk, rj+rk, and its angle at i is

    angle_i = 2 atan(h / ri),   h = sqrt(ri rj rk / (ri + rj + rk)),

(the half-angle form of the law of cosines; h is the inradius of the triangle of centres, the
radius of the circle through the three tangency points). It is accurate at every scale, unlike
arccos of the law of cosines. Interior vertices need angle sums of 2π; boundary radii are fixed by
the paper's formula. In u = log r the Jacobian of the angle sums is a weighted graph Laplacian,
∂angle_i/∂u_j = h / (ri + rj) per face, symmetric negative definite on the interior vertices
(Colin de Verdière: the angle sums are the gradient of a strictly convex functional), so damped
Newton (:mod:`freeform.engine.packing.newton`) converges in a handful of steps. On a torus every
vertex is interior and the radii are fixed only up to scale. Collins–Stephenson is the reference
solver.

Newton's linear solves (:mod:`freeform.engine.packing.spd`): sparse LU up to some 10⁴ unknowns,
kept for chord steps; above that conjugate gradients preconditioned by smoothed-aggregation
multigrid, solved inexactly (inexact Newton) against the current Jacobian, because LU's fill-in on
a planar graph made each factorisation cost 18 s at 3·10⁵ circles.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.topology import Topology
from freeform.engine.errors import PackingError
from freeform.engine.packing import newton, spd
from freeform.engine.tolerances import ANGLE_SUM_TOL

SOLVERS = ("newton", "cs")
TWO_PI = 2.0 * np.pi
#: Chord steps: sparse LU is kept while each step leaves at most this fraction of the residual.
REFACTOR_RATIO = 0.05


# ----------------------------------------------------------------------------- angle sums


def boundary_radius(degree: np.ndarray) -> np.ndarray:
    """Paper §4.2: r = (1 - sin φ) / sin φ, φ = π / (2n - 2), for a boundary vertex of degree n.

    The radius of a circle exactly surrounded by 2n-2 unit circles. For n = 2 (an ear) the
    formula gives 0, which no solver can use; such vertices get the degree-3 radius instead.
    """
    n = np.maximum(np.asarray(degree), 3)
    s = np.sin(np.pi / (2 * n - 2))
    return (1 - s) / s


def corners(faces: np.ndarray):
    """The corners of (F, 3) faces as three (3F,) arrays: each corner's vertex i, the next
    vertex j and the one after, k (counter-clockwise), corner 3f + s being faces[f, s]."""
    i = faces.ravel()
    j = np.roll(faces, -1, axis=1).ravel()
    k = np.roll(faces, -2, axis=1).ravel()
    return i, j, k


def corner_angles(r: np.ndarray, faces: np.ndarray):
    """Angle at each corner (3F,) and the per-corner h (3F,)."""
    i, j, k = corners(faces)
    ri, rj, rk = r[i], r[j], r[k]
    h = np.sqrt(ri * rj * rk / (ri + rj + rk))
    return 2.0 * np.arctan(h / ri), h


def angle_sums(r: np.ndarray, faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Sum of the face angles at each vertex, (V,)."""
    ang, _ = corner_angles(r, faces)
    return np.bincount(faces.ravel(), weights=ang, minlength=n_vertices)


def angle_error(r: np.ndarray, topo: Topology) -> float:
    """Worst |angle sum - 2π| over interior vertices (0 if there are none)."""
    s = angle_sums(r, topo.faces, topo.n_vertices)
    e = np.abs(s - TWO_PI)[topo.interior]
    return float(e.max()) if len(e) else 0.0


# ----------------------------------------------------------------------------- solvers


def solve_radii(
    topo: Topology,
    solver: str = "newton",
    tol: float = ANGLE_SUM_TOL * 1e-4,
    linear: str = "auto",
):
    """Radii (V,) with interior angle sums of 2π. Returns (r, iterations).

    ``linear`` picks Newton's linear solver (:mod:`freeform.engine.packing.spd`): "direct" (sparse
    LU), "amg" (multigrid-preconditioned CG) or "auto" (by size).
    """
    if solver not in SOLVERS:
        raise PackingError(f"unknown solver {solver!r}; choose from {', '.join(SOLVERS)}")
    r = np.ones(topo.n_vertices)
    r[topo.boundary] = boundary_radius(topo.degree[topo.boundary])
    if not topo.interior.any():
        return r, 0
    if solver == "newton":
        return newton_radii(topo, r, tol, linear=linear)
    return collins_stephenson(topo, r, tol)


def newton_radii(
    topo: Topology, r: np.ndarray, tol: float, max_steps: int = 60, linear: str = "auto"
):
    """Newton on u = log r from the radii ``r`` (boundary radii stay). Returns (r, steps).

    Direct (small complexes): the sparse LU of the Jacobian is the expensive part, a solve with
    it is cheap, so the factorisation is kept while each step still contracts the residual by
    at least ``REFACTOR_RATIO`` (chord steps); typically two factorisations carry Newton from
    the initial radii to rounding level.

    AMG (large complexes): every step uses the current Jacobian (assembled into a fixed CSR
    pattern, cheap) and solves it inexactly by preconditioned CG to the relative accuracy
    :func:`.newton.forcing` asks for, with the multigrid hierarchy of the first Jacobian kept as
    the preconditioner until a step fails.
    """
    faces, nv = topo.faces, topo.n_vertices
    inner = np.flatnonzero(topo.interior)
    torus = not topo.boundary.any()
    # On a torus the radii are fixed only up to scale: pin u of one vertex (rows sum to zero).
    free = inner[1:] if torus else inner
    method = spd.pick(linear, len(free))
    fixed = np.ones(nv, bool)
    fixed[free] = False

    def residual(u):
        return angle_sums(np.exp(u), faces, nv)[free] - TWO_PI

    def linearise(u):
        at_u = negative_jacobian(topo, np.exp(u), fixed)  # SPD
        lin = spd.solver(at_u, method)

        def step(v, res, rtol):
            a = at_u if v is u else None  # a direct solver needs no matrix for a chord step
            if a is None and method == "amg":
                a = negative_jacobian(topo, np.exp(v), fixed)
            rhs = np.zeros(nv)
            rhs[free] = res
            du = lin.solve(a, rhs, rtol=rtol)
            du[fixed] = 0.0
            return du

        return step

    settings = newton.Settings(
        tol=tol,
        accept=ANGLE_SUM_TOL,
        max_steps=max_steps,
        refactor_ratio=REFACTOR_RATIO if method == "direct" else None,
    )
    sol = newton.solve(residual, linearise, np.log(r), settings, lambda i: f"vertex {free[i]}")
    return np.exp(sol.x), sol.steps


def negative_jacobian(topo: Topology, r: np.ndarray, fixed: np.ndarray):
    """-∂(angle sums)/∂(log r) as a (V, V) SPD matrix, identity on the ``fixed`` vertices.

    Assembled along the flowers: the weight between v and its m-th neighbour w is
    h/(rv + rw) from the face after w (where w is the corner's next vertex) plus the same from
    the face before w (where w is the corner's prev vertex), the corners ``flower_corner[m]``
    and ``flower_corner[m-1]`` (none before the first neighbour of a boundary vertex).
    """
    i, j, k = corners(topo.faces)
    ri, rj, rk = r[i], r[j], r[k]
    h = np.sqrt(ri * rj * rk / (ri + rj + rk))
    w_next, w_prev = h / (ri + rj), h / (ri + rk)
    fc = topo.flower_corner
    ptr = topo.flower_ptr
    before = np.arange(len(fc)) - 1
    before[ptr[:-1]] = ptr[1:] - 1  # cyclically: a boundary vertex's last slot holds -1
    c1, c0 = fc, fc[before]
    w = np.where(c1 >= 0, w_next[np.maximum(c1, 0)], 0.0)
    w = w + np.where(c0 >= 0, w_prev[np.maximum(c0, 0)], 0.0)
    return spd.laplacian(ptr, topo.flower, w, fixed)


def collins_stephenson(topo: Topology, r: np.ndarray, tol: float, max_sweeps: int = 200_000):
    """Collins & Stephenson (2003) radius updates, all interior vertices at once per sweep.

    For interior v of degree k and angle sum A: β = sin(A/2k), δ = sin(π/k),
    r̂ = r β/(1-β), r ← r̂ (1-δ)/δ: the radius for which k equal neighbours of the "average"
    radius r̂ would close up exactly. Linear convergence; no acceleration (it is the reference).
    """
    faces, nv = topo.faces, topo.n_vertices
    inner = np.flatnonzero(topo.interior)
    k = topo.degree[inner].astype(float)
    delta = np.sin(np.pi / k)
    for sweep in range(1, max_sweeps + 1):  # noqa: B007 (sweep is returned)
        a = angle_sums(r, faces, nv)[inner]
        err = np.abs(a - TWO_PI).max()
        if err < tol:
            break
        beta = np.sin(a / (2 * k))
        rhat = r[inner] * beta / (1 - beta)
        r[inner] = rhat * (1 - delta) / delta
        if not topo.boundary.any():
            r /= np.exp(np.log(r).mean())
    else:
        raise PackingError(
            f"Collins-Stephenson did not converge in {max_sweeps} sweeps "
            f"(angle error {err:.3g} rad)"
        )
    return r, sweep
