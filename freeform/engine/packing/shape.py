"""Packings that keep their shape (boundary angle sums: docs/architecture.md).

The paper fixes boundary radii by a formula, which packs every complex into a roundish blob.
Here each boundary vertex instead gets a prescribed *angle sum* β_v read off the complex's own
drawing: the interior angle of the boundary polygon there, β_v = π − (turning angle at v)
(CirclePack's "boundary angle" condition). Interior vertices still need 2π. A convex corner of
angle β < π gets a small sum, a reflex one a large sum, a straight run exactly π, so the boundary
centres of the packing form a polygon with the drawing's angles.

Existence. For a disk with V_i interior and V_b boundary vertices, F = 2V_i + V_b − 2, and the
face angles of a Euclidean packing add up to πF, so the prescribed sums must satisfy
Σ_b β_v = π(V_b − 2), i.e. Σ_b (π − β_v) = 2π: the turning of a simple closed polygon. A drawing
that is not simple (or rounding) is corrected by scaling the turning angles proportionally.
A vertex with m faces can reach at most mπ (each face angle is below π), so sums are clamped
into (0, mπ) first. Under those conditions the solution is unique up to scale (Colin de
Verdière: the angle sums are the gradient of a strictly convex functional of u = log r, and
with *all* sums prescribed the functional is invariant under u → u + c).

Newton. ∂(angle sum at i)/∂u_j is the same weighted Laplacian as in
:mod:`freeform.engine.packing.radii` (weights h / (ri + rj) per face), now with boundary rows too;
its rows sum to zero (the scale), so one vertex's u is pinned and the remaining block is symmetric
negative definite. The damped Newton of every packing (:mod:`freeform.engine.packing.newton`).

Placement. The packing's scale is free, so the layout is fitted to the drawing by a similarity
(scale, rotation, translation; never a reflection) in least squares: a design made for a region
then lives in the region's own coordinates.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import splu

from freeform.engine.complex.triangulation import Complex, Topology
from freeform.engine.errors import PackingError
from freeform.engine.packing import newton
from freeform.engine.packing.layout import Packing, finite_packing, layout
from freeform.engine.packing.radii import angle_sums, corners
from freeform.engine.packing.symmetry import symmetrised
from freeform.engine.tolerances import ANGLE_SUM_TOL

BOUNDARY_MODES = ("formula", "shape")
TWO_PI = 2.0 * np.pi
#: The smallest prescribed boundary angle, and the margin below m·π for a vertex with m faces.
MIN_ANGLE = np.radians(2.0)


def boundary_angles(cx: Complex) -> np.ndarray:
    """Prescribed angle sums (b,) for ``cx.topology.boundary_cycle``, from the drawing.

    β_v = π − turning(v), the turning angle of the (counter-clockwise) boundary polygon at v,
    clamped into [MIN_ANGLE, mπ − MIN_ANGLE] for a vertex in m faces, then the turning angles of
    the unclamped vertices are scaled so that the turning adds up to exactly 2π.

    >>> from freeform.engine.complex.triangulation import make_complex
    >>> sq = make_complex([[0, 1, 2], [0, 2, 3]], [[0, 0], [1, 0], [1, 1], [0, 1]])
    >>> np.degrees(boundary_angles(sq)).round(6).tolist()
    [90.0, 90.0, 90.0, 90.0]
    """
    if cx.vertices is None:
        raise PackingError(
            "--boundary shape needs the complex's own drawing (vertex coordinates); "
            "this complex has none: use --boundary formula"
        )
    topo = cx.topology
    cyc = topo.boundary_cycle
    z = cx.vertices[cyc, 0] + 1j * cx.vertices[cyc, 1]
    d_in = z - np.roll(z, 1)
    d_out = np.roll(z, -1) - z
    if (np.abs(d_in) == 0).any():
        v = int(cyc[np.argmax(np.abs(d_in) == 0)])
        raise PackingError(f"--boundary shape: boundary vertex {v} lies on top of its neighbour")
    turn = np.angle(d_out / d_in)
    faces_at = topo.degree[cyc] - 1
    lo = np.full(len(cyc), MIN_ANGLE)
    hi = faces_at * np.pi - MIN_ANGLE
    if turn.sum() <= 0:
        raise PackingError(
            "--boundary shape: the drawn boundary turns by "
            f"{np.degrees(turn.sum()):.0f} degrees in all, not 360: it is not a simple outline"
        )
    # π − β = turning: clamp β into range, then rescale the unclamped turning to total 2π
    free = np.ones(len(cyc), bool)
    for _ in range(20):
        b = np.pi - turn
        t = np.pi - np.clip(b, lo, hi)
        free &= (b >= lo) & (b <= hi)  # (not t == turn: π − (π − x) need not be x in floats)
        have = turn[free].sum()
        if have <= 0:
            break
        turn = np.where(free, turn * ((TWO_PI - t[~free].sum()) / have), t)
        inside = ((np.pi - turn) >= lo - 1e-12).all() and ((np.pi - turn) <= hi + 1e-12).all()
        if inside and abs(turn.sum() - TWO_PI) < 1e-12:
            break
    beta = np.pi - turn
    if abs(turn.sum() - TWO_PI) > 1e-9 or (beta < lo - 1e-9).any() or (beta > hi + 1e-9).any():
        raise PackingError(
            "--boundary shape: the drawing's boundary angles cannot be met "
            "(too many sharp corners for the faces there); use --boundary formula"
        )
    return beta


def solve_shape_radii(topo: Topology, beta: np.ndarray, tol: float = ANGLE_SUM_TOL * 1e-4):
    """Radii (V,) with interior sums 2π and boundary sums ``beta``. Returns (r, iterations).

    The scale is fixed by pinning the deepest vertex's radius to 1; damped Newton
    (:mod:`freeform.engine.packing.newton`) on u = log r of the others, from u = 0.
    """
    nv, faces = topo.n_vertices, topo.faces
    target = np.full(nv, TWO_PI)
    target[topo.boundary_cycle] = beta
    pin = int(np.argmax(topo.depth))
    free = np.delete(np.arange(nv), pin)
    slot = np.full(nv, -1, np.int64)
    slot[free] = np.arange(len(free))
    i, j, k = corners(faces)

    def residual(u):
        return (angle_sums(np.exp(u), faces, nv) - target)[free]

    def linearise(u):
        jac = _jacobian(np.exp(u), i, j, k, slot, len(free))
        lu = splu(jac, permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})

        def step(_u, res, _rtol):
            du = np.zeros(nv)
            du[free] = lu.solve(-res)
            return du

        return step

    settings = newton.Settings(
        tol=tol,
        accept=ANGLE_SUM_TOL,
        max_steps=79,
        what="--boundary shape",
        hint="; the drawing's angles may be impossible for this triangulation",
    )
    sol = newton.solve(residual, linearise, np.zeros(nv), settings, lambda i: f"vertex {free[i]}")
    return np.exp(sol.x), sol.steps


def _jacobian(r, i, j, k, slot, n):
    """∂(angle sums)/∂(log r) on the free vertices, (n, n) sparse (see
    :mod:`freeform.engine.packing.radii`)."""
    ri, rj, rk = r[i], r[j], r[k]
    h = np.sqrt(ri * rj * rk / (ri + rj + rk))
    wij, wik = h / (ri + rj), h / (ri + rk)
    rows = np.concatenate([i, i, i])
    cols = np.concatenate([j, k, i])
    vals = np.concatenate([wij, wik, -(wij + wik)])
    si, sj = slot[rows], slot[cols]
    keep = (si >= 0) & (sj >= 0)
    return coo_matrix((vals[keep], (si[keep], sj[keep])), shape=(n, n)).tocsc()


def fit_similarity(a: np.ndarray, b: np.ndarray) -> tuple[complex, complex]:
    """(s, t) minimising Σ |s·a + t − b|² over complex s (scale and rotation) and t.

    a, b : (n,) complex128. A similarity never reflects: s is a single complex number.

    >>> s, t = fit_similarity(np.array([0, 1, 1j]), np.array([1, 1 + 2j, -1]))
    >>> bool(abs(s - 2j) < 1e-12 and abs(t - 1) < 1e-12)
    True
    """
    ca, cb = a - a.mean(), b - b.mean()
    s = np.sum(np.conj(ca) * cb) / max(np.sum(np.abs(ca) ** 2), 1e-300)
    return complex(s), complex(b.mean() - s * a.mean())


def pack_shape(cx: Complex) -> Packing:
    """The boundary-angle packing of a planar complex with coordinates, in the drawing's frame."""
    if cx.torus:
        raise PackingError("--boundary shape is for disks; a torus has no boundary")
    topo = cx.topology
    beta = boundary_angles(cx)
    r, iters = solve_shape_radii(topo, beta)
    z = layout(topo, r)
    s, t = fit_similarity(z, cx.vertices[:, 0] + 1j * cx.vertices[:, 1])
    z, r = s * z + t, r * abs(s)
    if cx.symmetry is not None:
        r, z = symmetrised(cx.symmetry, r, z)
    sums = angle_sums(r, topo.faces, topo.n_vertices)
    target = np.full(topo.n_vertices, TWO_PI)
    target[topo.boundary_cycle] = beta
    try:
        return finite_packing(topo, r, z, float(np.abs(sums - target).max()), "newton", iters)
    except PackingError as e:
        raise PackingError(_far_from_origin(cx) or str(e)) from None


def _far_from_origin(cx: Complex) -> str | None:
    """Why a layout in the drawing's frame missed its tangencies, when the drawing lies many
    times its size from the origin: its centres keep too few digits of their radii."""
    v = cx.vertices
    lo, hi = v.min(axis=0), v.max(axis=0)
    span, far = float(np.max(hi - lo)), float(np.max(np.abs(lo / 2 + hi / 2)))
    if not far > 1e3 * span:
        return None
    where = f"{cx.source}: " if cx.source else ""
    return (
        f"{where}the drawing is {span:.3g} across but {far:.3g} from the origin: its "
        "coordinates keep too few digits to lay out the circles; move it nearer the origin "
        "or scale it up"
    )


def pack_by_boundary(cx: Complex, boundary: str = "formula", solver: str = "newton") -> Packing:
    """The packing by a boundary rule: ``formula`` (the paper's radii, :func:`.plane.pack`
    with ``solver``) or ``shape`` (boundary angle sums from the drawing, Newton)."""
    from freeform.engine.packing.plane import pack

    if boundary not in BOUNDARY_MODES:
        raise PackingError(
            f"--boundary: unknown rule {boundary!r}; choose from {', '.join(BOUNDARY_MODES)}"
        )
    return pack_shape(cx) if boundary == "shape" else pack(cx, solver)
