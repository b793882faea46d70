"""Circle packing (paper §4.2, DESIGN §2): radii by Newton or Collins–Stephenson, then layout.

Radii. For a corner at vertex i of face (i, j, k) with radii r, the triangle of centres has sides
ri+rj, ri+rk, rj+rk, and its angle at i is

    angle_i = 2 atan(h / ri),   h = sqrt(ri rj rk / (ri + rj + rk)),

(the half-angle form of the law of cosines; h is the inradius of the triangle of centres, the
radius of the circle through the three tangency points). It is accurate at every scale, unlike
arccos of the law of cosines. Interior vertices need angle sums of 2π; boundary radii are fixed by
the paper's formula. In u = log r the Jacobian of the angle sums is a weighted graph Laplacian,
∂angle_i/∂u_j = h / (ri + rj) per face, symmetric negative definite on the interior vertices
(Colin de Verdière: the angle sums are the gradient of a strictly convex functional), so Newton
with backtracking converges in a handful of steps. Collins–Stephenson is the reference solver.

Layout. Faces are placed breadth-first over the dual graph from a face at the most interior
vertex, one BFS level at a time (vectorised), each new centre from the two already placed by the
law of cosines. A few Gauss–Newton steps on the tangency residuals (LSQR) then remove the error
that the walk accumulates far from the start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra
from scipy.sparse.linalg import lsqr, splu

from .complex import Complex, Topology
from .errors import PackingError
from .records import frozen
from .tolerances import ANGLE_SUM_TOL, TANGENCY_TOL

SOLVERS = ("newton", "cs")
TWO_PI = 2.0 * np.pi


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

    @property
    def z(self) -> np.ndarray:
        """Centres as complex numbers, (V,) complex128."""
        return self.centers[:, 0] + 1j * self.centers[:, 1]


# ----------------------------------------------------------------------------- angle sums


def boundary_radius(degree: np.ndarray) -> np.ndarray:
    """Paper §4.2: r = (1 - sin φ) / sin φ, φ = π / (2n - 2), for a boundary vertex of degree n.

    The radius of a circle exactly surrounded by 2n-2 unit circles. For n = 2 (an ear) the
    formula gives 0, which no solver can use; such vertices get the degree-3 radius instead.
    """
    n = np.maximum(np.asarray(degree), 3)
    s = np.sin(np.pi / (2 * n - 2))
    return (1 - s) / s


def _corners(faces: np.ndarray):
    i = faces.ravel()
    j = np.roll(faces, -1, axis=1).ravel()
    k = np.roll(faces, -2, axis=1).ravel()
    return i, j, k


def corner_angles(r: np.ndarray, faces: np.ndarray):
    """Angle at each corner (3F,) and the per-corner h (3F,)."""
    i, j, k = _corners(faces)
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


def solve_radii(topo: Topology, solver: str = "newton", tol: float = ANGLE_SUM_TOL * 1e-4):
    """Radii with interior angle sums of 2π. Returns (r, iterations)."""
    if solver not in SOLVERS:
        raise PackingError(f"unknown solver {solver!r}; choose from {', '.join(SOLVERS)}")
    r = np.ones(topo.n_vertices)
    r[topo.boundary] = boundary_radius(topo.degree[topo.boundary])
    if not topo.interior.any():
        return r, 0
    if solver == "newton":
        return _newton(topo, r, tol)
    return _collins_stephenson(topo, r, tol)


def _newton(topo: Topology, r: np.ndarray, tol: float, max_iter: int = 60):
    """Newton on u = log r with a reused factorisation (chord steps) and backtracking.

    The sparse LU of the Jacobian is the expensive part (about a second at 10^5 circles); a
    solve with it costs a few ms. The factorisation is kept while each step still contracts the
    residual by at least ``_REFACTOR_RATIO``; typically two factorisations then carry Newton
    from the initial radii to rounding level.
    """
    faces, nv = topo.faces, topo.n_vertices
    inner = np.flatnonzero(topo.interior)
    torus = not topo.boundary.any()
    # On a torus the radii are fixed only up to scale: pin u of one vertex (rows sum to zero).
    free = inner[1:] if torus else inner
    slot = np.full(nv, -1, np.int64)
    slot[free] = np.arange(len(free))
    i, j, k = _corners(faces)
    u = np.log(r)

    def residual(u):
        s = angle_sums(np.exp(u), faces, nv)
        return s[free] - TWO_PI

    res = residual(u)
    err = np.abs(res).max()
    lu, fresh = None, False
    for it in range(1, max_iter + 1):
        if err < tol:
            return np.exp(u), it - 1
        if lu is None:
            jac = _jacobian(np.exp(u), i, j, k, slot, len(free))
            lu = splu(jac, permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})
            fresh = True
        du = np.zeros(nv)
        du[free] = lu.solve(-res)
        trial, terr, tres = _backtrack(u, du, err, tol, residual)
        if trial is None:
            if fresh:
                break  # a fresh Jacobian cannot reduce the residual: give up
            lu = None  # the stale factorisation misled us: refactor and retry
            continue
        if terr > _REFACTOR_RATIO * err:
            lu = None
        fresh = False
        u, res, err = trial, tres, terr
    if err < ANGLE_SUM_TOL:
        return np.exp(u), max_iter
    worst = int(free[np.argmax(np.abs(res))]) if np.isfinite(res).all() else -1
    raise PackingError(
        f"Newton did not converge: worst angle-sum error {err:.3g} rad at vertex {worst}"
    )


_REFACTOR_RATIO = 0.05


def _backtrack(u, du, err, tol, residual):
    """Halve the step until the worst residual drops. Returns (u, err, res) or (None, ...)."""
    step = 1.0
    for _ in range(40):
        trial = u + step * du
        tres = residual(trial)
        terr = np.abs(tres).max() if np.isfinite(tres).all() else np.inf
        if terr < err or terr < tol:
            return trial, terr, tres
        step *= 0.5
    return None, err, None


def _jacobian(r, i, j, k, slot, n):
    """∂(angle sums)/∂(log r) restricted to the free vertices, as a sparse (n, n) matrix."""
    ri, rj, rk = r[i], r[j], r[k]
    h = np.sqrt(ri * rj * rk / (ri + rj + rk))
    wij = h / (ri + rj)
    wik = h / (ri + rk)
    rows = np.concatenate([i, i, i])
    cols = np.concatenate([j, k, i])
    vals = np.concatenate([wij, wik, -(wij + wik)])
    si, sj = slot[rows], slot[cols]
    keep = (si >= 0) & (sj >= 0)
    return coo_matrix((vals[keep], (si[keep], sj[keep])), shape=(n, n)).tocsc()


def _collins_stephenson(topo: Topology, r: np.ndarray, tol: float, max_sweeps: int = 200_000):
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


# ----------------------------------------------------------------------------- layout


def layout(topo: Topology, r: np.ndarray, refine: bool = True) -> np.ndarray:
    """Centres (V,) complex128 for tangent circles of radii r (planar complexes)."""
    root = int(np.argmax(topo.depth))
    z, _, tree = _walk(topo, r, root)
    if refine and topo.edges.size:
        err = tangency_errors(z, r, topo.edges).max()
        if err > REFINE_ABOVE:
            z = refine_layout(z, r, topo.edges, pin=root)
    return z


#: The walk's error is rounding-level on most complexes; refine only above this.
REFINE_ABOVE = 0.2 * TANGENCY_TOL


def flower_directions(topo: Topology, r: np.ndarray) -> np.ndarray:
    """Offset of each flower entry's direction from the vertex's first neighbour, (D,).

    The direction from v to its m-th neighbour is base(v) + offset[m], the offset being the sum
    of v's face angles before it (counter-clockwise).
    """
    ang, _ = corner_angles(r, topo.faces)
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


def _walk(topo: Topology, r: np.ndarray, root: int):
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
        base[w] = d + np.pi - off[e_wp[sl]]
    return z, base, (parents, children)


def tangency_errors(z: np.ndarray, r: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """| |ci-cj| - (ri+rj) | / (ri+rj) per edge, (E,)."""
    i, j = edges[:, 0], edges[:, 1]
    s = r[i] + r[j]
    return np.abs(np.abs(z[i] - z[j]) - s) / s


def refine_layout(z, r, edges, pin: int, steps: int = 4) -> np.ndarray:
    """Gauss–Newton on the relative tangency residuals, solved by LSQR.

    The walk's error grows with distance from its start (1e-8 at 10^5 circles); a couple of
    steps bring it to rounding level. Rigid motions are the null space; LSQR's minimum-norm
    step leaves them alone, and the pinned vertex fixes the translation exactly.
    """
    i, j = edges[:, 0], edges[:, 1]
    s = r[i] + r[j]
    ne, nv = len(edges), len(z)
    for _ in range(steps):
        d = z[i] - z[j]
        dist = np.abs(d)
        res = (dist - s) / s
        if np.abs(res).max() < 1e-15:
            break
        u = d / dist / s[:, None].ravel()
        rows = np.repeat(np.arange(ne), 4)
        cols = np.stack([2 * i, 2 * i + 1, 2 * j, 2 * j + 1], axis=1).ravel()
        vals = np.stack([u.real, u.imag, -u.real, -u.imag], axis=1).ravel()
        jac = coo_matrix((vals, (rows, cols)), shape=(ne, 2 * nv)).tocsr()
        step = lsqr(jac, -res, atol=1e-16, btol=1e-16, iter_lim=200)[0]
        z = z + step[0::2] + 1j * step[1::2]
        z = z - z[pin]
    return z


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


# ----------------------------------------------------------------------------- entry point


def pack(cx: Complex, solver: str = "newton") -> Packing:
    """Solve radii and lay out the circles of a complex (planar; tori in :mod:`.torus`)."""
    topo = cx.topology
    if cx.torus:
        from .torus import pack_torus

        return pack_torus(cx, solver)
    r, iters = solve_radii(topo, solver)
    err = angle_error(r, topo)
    z = layout(topo, r)
    if cx.drawing is not None:  # normalised: only the drawing's orientation matters
        z = align_to(z, cx.drawing)
    terr = float(tangency_errors(z, r, topo.edges).max())
    if terr > TANGENCY_TOL:
        raise PackingError(f"layout tangency error {terr:.3g} exceeds {TANGENCY_TOL:g}")
    return Packing(
        radii=frozen(r),
        centers=frozen(np.stack([z.real, z.imag], axis=1)),
        lattice=None,
        face_shift=frozen(np.zeros(topo.faces.shape, np.complex128)),
        angle_error=err,
        tangency_error=terr,
        solver=solver,
        iterations=iters,
    )
