"""Circle packing (paper §4.2): radii by Newton or Collins–Stephenson, then layout.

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

Newton's linear solves (:mod:`freeform.engine.packing.spd`): sparse LU up to some 10⁴ unknowns;
above that conjugate gradients preconditioned by smoothed-aggregation multigrid, solved inexactly
(inexact Newton), because LU's fill-in on a planar graph made each factorisation cost 18 s at 3·10⁵
circles.

Layout. Circles are placed breadth-first from the most interior vertex, one BFS level at a time
(vectorised), each new centre from its parent along the direction that the angle sums give. Where
the walk's seams exceed a thousandth of the tangency tolerance (beyond ~10⁴ circles) the centres are
settled: a least-squares fit of every edge vector of the walk's frames, one weighted Laplacian solve
(:mod:`freeform.engine.packing.settle`), instead of Gauss–Newton with LSQR on the lengths.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra

from freeform.engine.complex.torus import lattice_basis, lattice_coords
from freeform.engine.complex.triangulation import Complex, Topology
from freeform.engine.errors import PackingError
from freeform.engine.packing import spd
from freeform.engine.packing.settle import settle_layout
from freeform.engine.progress import report
from freeform.engine.records import frozen
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL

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
    #: "plane" (and tori), or "disk": the Euclidean circles of the Poincaré disk (.hyperbolic)
    geometry: str = "plane"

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


def solve_radii(
    topo: Topology,
    solver: str = "newton",
    tol: float = ANGLE_SUM_TOL * 1e-4,
    linear: str = "auto",
):
    """Radii with interior angle sums of 2π. Returns (r, iterations).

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
        return _newton(topo, r, tol, linear=linear)
    return _collins_stephenson(topo, r, tol)


def _newton(topo: Topology, r: np.ndarray, tol: float, max_iter: int = 60, linear: str = "auto"):
    """Newton on u = log r with backtracking; the linear solves by
    :mod:`freeform.engine.packing.spd`.

    Direct (small complexes): the sparse LU of the Jacobian is the expensive part, a solve with
    it is cheap, so the factorisation is kept while each step still contracts the residual by
    at least ``_REFACTOR_RATIO`` (chord steps); typically two factorisations carry Newton from
    the initial radii to rounding level.

    AMG (large complexes): every step uses the current Jacobian (assembled into a fixed CSR
    pattern, cheap) and solves it inexactly by preconditioned CG: relative accuracy
    ``_forcing(err)``, loose while far from the solution, tight near it (inexact Newton, Dembo,
    Eisenstat & Steihaug 1982), so convergence stays quadratic without paying for accuracy
    that the next step discards.
    """
    faces, nv = topo.faces, topo.n_vertices
    inner = np.flatnonzero(topo.interior)
    torus = not topo.boundary.any()
    # On a torus the radii are fixed only up to scale: pin u of one vertex (rows sum to zero).
    free = inner[1:] if torus else inner
    u = np.log(r)
    method = spd.pick(linear, len(free))
    fixed = np.ones(nv, bool)
    fixed[free] = False

    def residual(u):
        s = angle_sums(np.exp(u), faces, nv)
        return s[free] - TWO_PI

    res = residual(u)
    err = np.abs(res).max()
    lin, fresh = None, False
    for it in range(1, max_iter + 1):
        report("radii", it - 1, None, "Newton steps")
        if err < tol:
            return np.exp(u), it - 1
        a = None
        if lin is None or method == "amg":
            a = negative_jacobian(topo, np.exp(u), fixed)  # SPD
        if lin is None:
            lin = spd.solver(a, method)
            fresh = True
        rhs = np.zeros(nv)
        rhs[free] = res
        du = lin.solve(a, rhs, rtol=_forcing(err, tol))
        du[fixed] = 0.0
        trial, terr, tres = _backtrack(u, du, err, tol, residual)
        if trial is None:
            if fresh:
                break  # a fresh Jacobian cannot reduce the residual: give up
            lin = None  # the stale factorisation (or preconditioner) misled us: start afresh
            continue
        if method == "direct" and terr > _REFACTOR_RATIO * err:
            lin = None
        fresh = False
        u, res, err = trial, tres, terr
    if err < ANGLE_SUM_TOL:
        return np.exp(u), max_iter
    worst = int(free[np.argmax(np.abs(res))]) if np.isfinite(res).all() else -1
    raise PackingError(
        f"Newton did not converge: worst angle-sum error {err:.3g} rad at vertex {worst}"
    )


_REFACTOR_RATIO = 0.05


def _forcing(err: float, tol: float) -> float:
    """Relative accuracy of an inexact Newton step: a tenth of the error the exact step would
    leave (quadratic convergence: about err², never below the stopping tolerance)."""
    return float(np.clip(0.1 * max(err * err, tol) / err, 1e-13, 0.1))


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


def negative_jacobian(topo: Topology, r: np.ndarray, fixed: np.ndarray):
    """-∂(angle sums)/∂(log r) as a (V, V) SPD matrix, identity on the ``fixed`` vertices.

    Assembled along the flowers: the weight between v and its m-th neighbour w is
    h/(rv + rw) from the face after w (where w is the corner's next vertex) plus the same from
    the face before w (where w is the corner's prev vertex), the corners ``flower_corner[m]``
    and ``flower_corner[m-1]`` (none before the first neighbour of a boundary vertex).
    """
    i, j, k = _corners(topo.faces)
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


def layout(topo: Topology, r: np.ndarray, refine: bool = True, linear: str = "auto") -> np.ndarray:
    """Centres (V,) complex128 for tangent circles of radii r (planar complexes)."""
    root = int(np.argmax(topo.depth))
    report("layout", 0, 2, "passes")
    z, base, _ = _walk(topo, r, root)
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
    (3F,) of the face corners (in any geometry: Euclidean here, hyperbolic in .hyperbolic)."""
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


# ----------------------------------------------------------------------------- entry point


def pack(cx: Complex, solver: str = "newton") -> Packing:
    """Solve radii and lay out the circles of a complex (planar, or a torus: pack_torus; the
    maximal packing in the unit disk is .hyperbolic.pack_disk)."""
    topo = cx.topology
    if cx.torus:
        return pack_torus(cx, solver)
    r, iters = solve_radii(topo, solver)
    err = angle_error(r, topo)
    z = layout(topo, r)
    if cx.drawing is not None:  # normalised: only the drawing's orientation matters
        z = align_to(z, cx.drawing)
    return finite_packing(topo, r, z, err, solver, iters)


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


# ----------------------------------------------------------------------------- tori
# (the layout is described in .torus, which holds the generators and the lattice arithmetic)


def pack_torus(cx: Complex, solver: str = "newton") -> Packing:
    """Radii, layout on the universal cover, lattice and per-face frames of a torus complex."""
    topo = cx.topology
    r, iters = solve_radii(topo, solver)
    r = r / np.exp(np.log(r).mean())
    err = angle_error(r, topo)
    z, base, _ = _walk(topo, r, 0)
    faces = topo.faces
    # place each face from its first corner; the others land on translates of their vertices
    off = flower_directions(topo, r)
    a = faces[:, 0]
    corner_pos = np.empty(faces.shape, np.complex128)
    corner_pos[:, 0] = z[a]
    for s in (1, 2):
        e = topo.flower_entry(a, faces[:, s])
        corner_pos[:, s] = z[a] + (r[a] + r[faces[:, s]]) * np.exp(1j * (base[a] + off[e]))
    raw = corner_pos - z[faces]
    scale = float(np.median(r))
    basis = lattice_basis(raw.ravel(), tol=1e-6 * scale)
    if len(basis) != 2:
        raise PackingError(f"the torus layout gave a lattice of rank {len(basis)}, not 2")
    w1, w2 = basis
    coef = lattice_coords(raw, w1, w2)
    n = np.round(coef)
    if np.abs(coef - n).max() > 1e-6:
        raise PackingError(
            "face translations are not lattice vectors "
            f"(off by {np.abs(coef - n).max():.2g} periods)"
        )
    # turn the picture so the first period vector points along +x, and put every
    # representative centre in the fundamental parallelogram [0,1)·w1 + [0,1)·w2
    rot = np.conj(w1) / abs(w1)
    w1, w2, z = w1 * rot, w2 * rot, (z - z[0]) * rot
    if (np.conj(w1) * w2).imag < 0:
        w2 = -w2
        n[..., 1] = -n[..., 1]
    cz = lattice_coords(z, w1, w2)
    home = np.floor(cz + 1e-9)
    z = z - home[..., 0] * w1 - home[..., 1] * w2
    n = n + home[faces]
    n = n - n[:, :1]  # each face's frame is its first corner's home
    shift = n[..., 0] * w1 + n[..., 1] * w2
    terr = _torus_tangency(z, r, faces, shift)
    if terr > TANGENCY_TOL:
        raise PackingError(f"torus layout tangency error {terr:.3g} exceeds {TANGENCY_TOL:g}")
    return Packing(
        radii=frozen(r),
        centers=frozen(np.stack([z.real, z.imag], 1)),
        lattice=frozen(np.array([[w1.real, w1.imag], [w2.real, w2.imag]])),
        face_shift=frozen(shift),
        angle_error=err,
        tangency_error=terr,
        solver=solver,
        iterations=iters,
    )


def _torus_tangency(z, r, faces, shift) -> float:
    pos = z[faces] + shift
    worst = 0.0
    for s in range(3):
        t = (s + 1) % 3
        i, j = faces[:, s], faces[:, t]
        d = np.abs(pos[:, s] - pos[:, t])
        worst = max(worst, float((np.abs(d - (r[i] + r[j])) / (r[i] + r[j])).max()))
    return worst
