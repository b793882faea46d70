"""The maximal circle packing in the unit disk (Stephenson, *Introduction to
Circle Packing*, ch. 6–8): boundary circles are horocycles, interior angle sums are 2π in
hyperbolic geometry, and the result is drawn as the Euclidean circles of the Poincaré disk.

Radii. With x = e^(−2h) for a hyperbolic radius h (x = 0 for a horocycle, 1 for a point), the
angle at i of the triangle of centres of mutually tangent circles i, j, k satisfies

    tan²(αi/2) = xi (1 − xj)(1 − xk) / ((1 − xi)(1 − xi xj xk)).

It is the hyperbolic half-angle form tan(α/2) = tanh(ρ)/sinh(hi), ρ the inradius of the triangle
(tanh²ρ = sinh hi sinh hj sinh hk / sinh(hi+hj+hk)), with sinh h = (1 − x)/(2√x): every factor
stays finite when a neighbour is a horocycle, so the boundary is exact (x = 0) and never iterated.
In v = log x the derivatives are short: with P = xi xj xk and t = tan²(αi/2),

    ∂αi/∂v = (sin αi / 2) ∂log t/∂v,
    ∂log t/∂vi = 1/(1 − xi) + P/(1 − P),   ∂log t/∂vj = −xj/(1 − xj) + P/(1 − P).

The Jacobian is not symmetric in v (it is in Chow–Luo's log tanh(h/2)), so Newton solves it by
sparse LU, kept for chord steps while they contract well; the angle sums are monotone in each
radius, and damped Newton (:mod:`freeform.engine.packing.newton`: backtracking on the worst
residual) converges in a few steps from the equal-flower guess.

Layout. A breadth-first walk over the interior vertices, as in the plane
(:mod:`freeform.engine.packing.layout`), but each step in the frame of its parent: the Möbius map
z ↦ (z − a)/(1 − āz) moves the parent's hyperbolic centre a to 0 and keeps directions at a (its
derivative there is real), so a child in direction d is the Euclidean circle spanning radii
tanh(hp/2) … tanh((hp + 2hw)/2) along the ray e^(id) (reaching 1 for a horocycle), mapped back by
the inverse map. Horocycles are stored by their ideal point ζ and Euclidean radius r with centre (1
− r)ζ, so |c| + r = 1 holds to rounding. The root is the most interior vertex, at the origin: that
is the Möbius normalisation.

What the walk cannot reach (an ear: a boundary vertex with no interior neighbour; interior vertices
cut off from the root's by the boundary) is placed a face at a time (:func:`_third`). Then one
Newton step on all centres and radii together (:mod:`freeform.engine.packing.polish`) takes the
walk's relative errors, which grow toward the rim where circles are small, to rounding level.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order, dijkstra
from scipy.sparse.linalg import splu

from freeform.engine.complex.triangulation import Complex, Topology
from freeform.engine.errors import PackingError
from freeform.engine.geometry import ccw, unit
from freeform.engine.packing import newton
from freeform.engine.packing.layout import Packing, finite_packing, flower_offsets
from freeform.engine.packing.polish import polish
from freeform.engine.packing.radii import corners
from freeform.engine.packing.symmetry import symmetrised
from freeform.engine.progress import report
from freeform.engine.tolerances import ANGLE_SUM_TOL

TWO_PI = 2.0 * np.pi


# ----------------------------------------------------------------------------- angles


def corner_angles(x: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Hyperbolic angle at each corner (3F,) for x = e^(−2h) per vertex (0: horocycle)."""
    i, j, k = corners(faces)
    xi, xj, xk = x[i], x[j], x[k]
    t = xi * (1 - xj) * (1 - xk) / ((1 - xi) * (1 - xi * xj * xk))
    return 2.0 * np.arctan(np.sqrt(t))


def angle_sums(x: np.ndarray, faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Hyperbolic angle sum at each vertex, (V,) (0 at a horocycle)."""
    return np.bincount(faces.ravel(), weights=corner_angles(x, faces), minlength=n_vertices)


def angle_error(x: np.ndarray, topo: Topology) -> float:
    """Worst |angle sum − 2π| over interior vertices."""
    e = np.abs(angle_sums(x, topo.faces, topo.n_vertices) - TWO_PI)[topo.interior]
    return float(e.max()) if len(e) else 0.0


def _jacobian(x: np.ndarray, faces: np.ndarray, inner: np.ndarray, nv: int):
    """∂(angle sums of ``inner``)/∂(log x of ``inner``), sparse (n, n)."""
    i, j, k = corners(faces)
    xi, xj, xk = x[i], x[j], x[k]
    p = xi * xj * xk
    q = p / (1 - p)
    half_sin = 0.5 * np.sin(corner_angles(x, faces))
    slot = np.full(nv, -1, np.int64)
    slot[inner] = np.arange(len(inner))
    rows, cols, vals = [], [], []
    for col, d in (
        (i, 1 / (1 - xi) + q),
        (j, -xj / (1 - xj) + q),
        (k, -xk / (1 - xk) + q),
    ):
        ok = (slot[i] >= 0) & (slot[col] >= 0)
        rows.append(slot[i][ok])
        cols.append(slot[col][ok])
        vals.append((half_sin * d)[ok])
    n = len(inner)
    return coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    ).tocsc()


def _initial_x(degree: np.ndarray) -> np.ndarray:
    """x for which ``degree`` equal neighbours of the same radius close up (degree > 6), else
    a middling 1/2: tan²(π/k) = x / (1 + x + x²) (the formula above with xi = xj = xk)."""
    k = np.maximum(degree, 7).astype(float)
    t = np.tan(np.pi / k) ** 2
    root = ((1 - t) - np.sqrt((1 - t) ** 2 - 4 * t * t)) / (2 * t)
    return np.where(degree > 6, root, 0.5)


def solve_x(topo: Topology, tol: float = ANGLE_SUM_TOL * 1e-4, max_steps: int = 80):
    """x = e^(−2h) per vertex (0 on the boundary) with hyperbolic angle sums 2π inside, by damped
    Newton on v = log x of the interior vertices (:mod:`freeform.engine.packing.newton`). An
    iterate with some x ≥ 1 (a negative radius) is outside the domain. Returns (x, Newton
    steps)."""
    nv, faces = topo.n_vertices, topo.faces
    inner = np.flatnonzero(topo.interior)
    x = np.zeros(nv)
    if not len(inner):
        return x, 0
    x[inner] = _initial_x(topo.degree[inner])

    def at(v):
        y = x.copy()
        y[inner] = np.exp(v)
        return y

    def residual(v):
        if not (v < 0).all():  # x < 1: every circle keeps a positive radius
            return np.full(len(inner), np.inf)
        return angle_sums(at(v), faces, nv)[inner] - TWO_PI

    def linearise(v):
        lu = splu(_jacobian(at(v), faces, inner, nv))
        return lambda _v, res, _rtol: lu.solve(-res)

    settings = newton.Settings(
        tol=tol,
        accept=ANGLE_SUM_TOL,
        max_steps=max_steps,
        trials=50,
        stall_below=ANGLE_SUM_TOL,  # rounding level: stop once a step gains less than half
        what="disk packing",
    )
    start = np.log(x[inner])
    sol = newton.solve(residual, linearise, start, settings, lambda i: f"vertex {inner[i]}")
    return at(sol.x), sol.steps


# ----------------------------------------------------------------------------- Möbius helpers


def mobius_circle(a: np.ndarray, c: np.ndarray, r: np.ndarray):
    """Image of the circles |z − c| = r under f(z) = (z + a)/(1 + āz) (an isometry of the disk
    taking 0 to a). The image's centre is f of the reflection c* of f's pole −1/ā in the circle,
    c* = c − r² a/(1 + a c̄) (Möbius maps keep symmetric points symmetric); its radius is
    r (1 − |a|²) / | |1 + āc|² − |a|² r² |."""
    star = c - r * r * a / (1 + a * np.conj(c))
    d = np.abs(1 + np.conj(a) * c) ** 2 - np.abs(a) ** 2 * r * r
    return _to(a, star), r * (1 - np.abs(a) ** 2) / np.abs(d)


def _to(a, z):
    return (z + a) / (1 + np.conj(a) * z)


def _tanh_half(e):
    """tanh(H/2) from e = e^(−H)."""
    return (1 - e) / (1 + e)


def _flower_directions(topo: Topology, x: np.ndarray) -> np.ndarray:
    """As :func:`.layout.flower_directions`, with the hyperbolic angles."""
    return flower_offsets(topo, corner_angles(x, topo.faces))


# ----------------------------------------------------------------------------- layout


def layout_disk(topo: Topology, x: np.ndarray, root: int | None = None, polished: bool = True):
    """Euclidean centres (V,) complex128 and radii (V,) of the disk-model circles. ``polished``:
    the last Newton step on centres and radii (which holds the boundary to horocycles); a
    regular packing's given radii are laid out without it."""
    nv = topo.n_vertices
    if not topo.interior.any():
        return _all_horocycles(topo, x)
    if root is None:
        root = int(np.argmax(topo.depth))
    parents, children, e_pw, e_wp, bounds = _interior_tree(topo, root)
    # Extended precision (80-bit on x86, else float64) for the walk's Möbius compositions: it
    # halves the walk's error; the rest comes from the float64 angles and is polished away.
    xl = x.astype(np.longdouble)
    e = np.sqrt(xl)  # e^(−h)
    off = _flower_directions(topo, x).astype(np.longdouble)
    z = np.zeros(nv, np.clongdouble)  # Euclidean centres
    rad = np.zeros(nv, np.longdouble)
    hc = np.zeros(nv, np.clongdouble)  # hyperbolic centres (interior vertices)
    base = np.zeros(nv, np.longdouble)
    placed = np.zeros(nv, bool)
    rad[root] = _tanh_half(e[root])
    placed[root] = True
    for lv in range(len(bounds) - 1):
        sl = slice(bounds[lv], bounds[lv + 1])
        p, w = parents[sl], children[sl]
        a = hc[p]
        d = base[p] + off[e_pw[sl]]
        u = np.cos(d) + 1j * np.sin(d)
        rho = _tanh_half(e[p])
        horo = x[w] == 0
        outer = np.where(horo, 1.0, _tanh_half(e[p] * xl[w]))
        c0, r0 = 0.5 * (rho + outer) * u, 0.5 * (outer - rho)
        cz, cr = mobius_circle(a, c0, r0)
        zeta = unit(_to(a, u))
        z[w] = np.where(horo, (1 - cr) * zeta, cz)
        rad[w] = cr
        b0 = _tanh_half(e[p] * e[w]) * u
        hc[w] = np.where(horo, 0, _to(a, b0))
        q = 1 + np.conj(a) * b0
        back = d + np.pi - 2 * np.arctan2(q.imag, q.real)
        base[w] = np.remainder(back - off[e_wp[sl]], 2 * np.pi)
        placed[w] = True
    z, rad = z.astype(np.complex128), rad.astype(np.float64)
    if not placed.all():
        _place_rest(topo, x, z, rad, placed)
    if polished:
        z, rad = polish(topo, z, rad, root)
    return z, rad


def _interior_tree(topo: Topology, root: int):
    """The breadth-first tree of the walk, which leaves from interior vertices only (a
    horocycle has its centre at infinity): (parents, children, the flower entries parent →
    child and child → parent, level bounds into them), children ordered by level."""
    nv = topo.n_vertices
    owner = topo.flower_owner
    out = topo.interior[owner]
    adj = coo_matrix(
        (np.ones(int(out.sum())), (owner[out], topo.flower[out])), shape=(nv, nv)
    ).tocsr()
    order, pred = breadth_first_order(adj, root, directed=True, return_predecessors=True)
    children = order[1:]
    parents = pred[children]
    # a breadth-first tree's depth is the graph distance from the root (unreached: never used)
    dist = dijkstra(adj, directed=True, indices=root, unweighted=True)
    depth = np.where(np.isfinite(dist), dist, 0).astype(np.int64)
    by = np.argsort(depth[children], kind="stable")
    children, parents = children[by], parents[by]
    e_pw = topo.flower_entry(parents, children)
    e_wp = topo.flower_entry(children, parents)
    bounds = np.searchsorted(depth[children], np.arange(1, depth.max(initial=0) + 2))
    return parents, children, e_pw, e_wp, bounds


def _all_horocycles(topo: Topology, x: np.ndarray):
    """A complex with no interior vertex (a triangulated polygon): all horocycles. The first
    face's three are placed symmetrically (centres (1 − r)·e^(2πik/3), adjacent ones tangent:
    2(1 − r) sin(π/3) = 2r), the rest face by face; the origin is their triangle's centre."""
    nv = topo.n_vertices
    z = np.zeros(nv, np.complex128)
    rad = np.zeros(nv)
    placed = np.zeros(nv, bool)
    s = np.sin(np.pi / 3)
    r = s / (1 + s)
    for k, v in enumerate(topo.faces[0]):
        z[v], rad[v] = (1 - r) * np.exp(2j * np.pi * k / 3), r
    placed[topo.faces[0]] = True
    _place_rest(topo, x, z, rad, placed)
    return z, rad


def _place_rest(topo: Topology, x, z, rad, placed) -> None:
    """Circles the walk did not reach (ears; interior vertices cut off from the root's by the
    boundary), one face at a time from two placed neighbours: see :func:`_third`."""
    faces = topo.faces
    ang = corner_angles(x, faces).reshape(-1, 3)
    while not placed.all():
        progress = False
        for v in np.flatnonzero(~placed):
            for f in np.flatnonzero((faces == v).any(axis=1)):
                s = int(np.flatnonzero(faces[f] == v)[0])
                a, b = int(faces[f][(s + 1) % 3]), int(faces[f][(s + 2) % 3])
                if placed[a] and placed[b]:
                    _third(
                        v, a, b, float(ang[f, (s + 1) % 3]), float(ang[f, (s + 2) % 3]), x, z, rad
                    )
                    placed[v] = progress = True
                    break
        if not progress:
            v = int(np.argmin(placed))
            raise PackingError(f"disk packing: vertex {v} could not be laid out")


def _hyperbolic_centre(c: complex, r: float) -> complex:
    """Hyperbolic centre of the disk-model circle (c, r): the hyperbolic midpoint of the
    diameter on the ray through c, from |c| − r to |c| + r."""
    m = np.tanh(0.5 * (np.arctanh(abs(c) - r) + np.arctanh(abs(c) + r)))
    return 0j if abs(c) == 0 else m * c / abs(c)


def _third(v, a, b, ang_a, ang_b, x, z, rad) -> None:
    """Place v of the counter-clockwise face (v, a, b) tangent to the placed a and b.

    If a (or b) is interior, in its frame (its hyperbolic centre moved to 0) the direction to
    v is the direction to b turned by the face angle at a, counter-clockwise (clockwise from
    b). If both are horocycles, the map w = i (1 + ζ̄z)/(1 − ζ̄z) to the upper half-plane takes
    a's ideal point ζ to ∞ and a to a line y = H; b becomes a circle of diameter H on the real
    axis, and a circle of hyperbolic radius h under the line (tanh h = ρ/y₀, y₀ + ρ = H) touches
    b at horizontal distance √((ρ + H/2)² − (y₀ − H/2)²); the side is the face's orientation."""
    ev = np.sqrt(x[v])
    for p, q, turn in ((a, b, ang_a), (b, a, -ang_b)):
        if x[p] > 0:
            m = _hyperbolic_centre(z[p], rad[p])
            cq, _ = mobius_circle(-m, z[q], rad[q])  # q in p's frame
            u = unit(cq) * np.exp(1j * turn)
            ep = np.sqrt(x[p])
            rho = _tanh_half(ep)
            outer = 1.0 if x[v] == 0 else _tanh_half(ep * x[v])
            cz, cr = mobius_circle(m, 0.5 * (rho + outer) * u, 0.5 * (outer - rho))
            if x[v] == 0:
                zeta = _to(m, u)
                cz = (1 - cr) * zeta / abs(zeta)
            z[v], rad[v] = cz, cr
            return
    zeta = unit(z[a])

    def to_h(q):
        return 1j * (1 + np.conj(zeta) * q) / (1 - np.conj(zeta) * q)

    def from_h(w):
        s = w / 1j
        return zeta * (s - 1) / (s + 1)

    ring = np.exp(1j * np.array([0.0, 2.1, 4.2]))
    pts = to_h(z[b] + rad[b] * ring)
    cb = _circumcentre(pts)
    big = 2 * abs(pts[0] - cb)
    t = 1.0 if x[v] == 0 else (1 - ev * ev) / (1 + ev * ev)  # tanh h
    y0, rho = big / (1 + t), big * t / (1 + t)
    dx = np.sqrt((rho + big / 2) ** 2 - (y0 - big / 2) ** 2)
    for sign in (1.0, -1.0):
        img = from_h(cb.real + sign * dx + 1j * y0 + rho * ring)
        cz = _circumcentre(img)
        if ccw(cz, z[a], z[b]) > 0:
            break
    cr = abs(img[0] - cz)
    if x[v] == 0:
        cz = (1 - cr) * cz / abs(cz)
    z[v], rad[v] = cz, cr


def _circumcentre(p):
    a, b, c = p
    d = 2 * (a.real * (b.imag - c.imag) + b.real * (c.imag - a.imag) + c.real * (a.imag - b.imag))
    ux = (
        abs(a) ** 2 * (b.imag - c.imag)
        + abs(b) ** 2 * (c.imag - a.imag)
        + abs(c) ** 2 * (a.imag - b.imag)
    ) / d
    uy = (
        abs(a) ** 2 * (c.real - b.real)
        + abs(b) ** 2 * (a.real - c.real)
        + abs(c) ** 2 * (b.real - a.real)
    ) / d
    return ux + 1j * uy


# ----------------------------------------------------------------------------- entry point


def regular_packing(cx: Complex) -> Packing:
    """The packing a complex carries (``engine.complex.regular``: radii in ``disk_radii``,
    hyperbolic centres in ``vertices``, or laid out from the radii where it has none), as the
    Euclidean circles of the Poincaré disk: the circle of radius tanh(h/2) about 0 moved to its
    centre by z ↦ (z + a)/(1 + āz). Its angle sums and tangencies are checked as a solved
    packing's are."""
    topo = cx.topology
    h = np.asarray(cx.disk_radii, np.float64)
    x = np.exp(-2 * h)
    if cx.vertices is None:  # no centres given: laid out from the radii (exact angles)
        z, r = layout_disk(topo, x, polished=False)
    else:
        a = cx.vertices[:, 0] + 1j * cx.vertices[:, 1]
        z, r = mobius_circle(a, np.zeros_like(a), np.tanh(h / 2))
    err = angle_error(x, topo)
    return finite_packing(topo, r, z, err, "newton", 0, geometry="disk", what="regular packing")


def pack_disk(cx: Complex, solver: str = "newton") -> Packing:
    """The maximal packing of a disk complex, as the Euclidean circles of the Poincaré disk
    (``geometry == "disk"``); the most interior circle is centred at the origin."""
    if cx.torus:
        raise PackingError("a torus has no maximal packing in the disk (use --geometry plane)")
    if solver != "newton":
        raise PackingError(f"--solver {solver}: the disk packing is solved by newton only")
    topo = cx.topology
    if cx.disk_radii is not None:
        return regular_packing(cx)
    x, iters = solve_x(topo)
    err = angle_error(x, topo)
    report("layout", 0, 1, "passes")
    # a symmetric complex's centre at the origin, where the group acts as rotations and mirrors
    root = None if cx.symmetry is None else cx.symmetry.centre_vertex
    z, r = layout_disk(topo, x, root)
    report("layout", 1, 1, "passes")
    if cx.vertices is not None:
        # a rotation about the origin (2D Kabsch, as align_to), so the root stays centred
        t = cx.vertices[:, 0] + 1j * cx.vertices[:, 1]
        s = np.sum(np.conj(z - z.mean()) * (t - t.mean()))
        if abs(s) > 0:
            z = z * (s / abs(s))
    if cx.symmetry is not None:
        r, z = symmetrised(cx.symmetry, r, z)
    return finite_packing(topo, r, z, err, "newton", iters, geometry="disk", what="disk layout")
