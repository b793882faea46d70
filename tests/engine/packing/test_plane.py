"""Circle packing invariants: angle sums, tangency, no overlap, boundary radii, solvers agree."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.sparse import coo_matrix
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay, hex_lattice, square_lattice
from freeform.engine.complex.torus import torus_random
from freeform.engine.errors import PackingError
from freeform.engine.packing import plane as P
from freeform.engine.packing.settle import settle_layout
from freeform.engine.tolerances import ANGLE_SUM_TOL, SOLVER_AGREEMENT_TOL, TANGENCY_TOL


def _jacobian(r, i, j, k, slot, n):
    """∂(angle sums)/∂(log r) restricted to the free vertices, a sparse (n, n) matrix from
    per-corner triplets: the plain formulation, to check P.negative_jacobian against."""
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


def assert_valid_packing(cx, pk):
    t = cx.topology
    sums = P.angle_sums(pk.radii, t.faces, t.n_vertices)
    assert np.abs(sums - 2 * np.pi)[t.interior].max() <= ANGLE_SUM_TOL
    z = pk.z
    assert P.tangency_errors(z, pk.radii, t.edges).max() <= TANGENCY_TOL
    assert_no_overlap(z, pk.radii, t.edges)


def assert_no_overlap(z, r, edges):
    """Circles of non-adjacent vertices do not overlap (they may touch only if adjacent)."""
    pts = np.stack([z.real, z.imag], 1)
    tree = cKDTree(pts)
    pairs = tree.query_pairs(2 * r.max(), output_type="ndarray")
    adjacent = set(map(tuple, np.sort(edges, 1).tolist()))
    keep = np.array([tuple(p) not in adjacent for p in np.sort(pairs, 1).tolist()], bool)
    i, j = pairs[keep].T
    gap = np.abs(z[i] - z[j]) - (r[i] + r[j])
    assert (gap >= -TANGENCY_TOL * (r[i] + r[j])).all()


@given(
    n=st.integers(20, 400),
    seed=st.integers(0, 10_000),
    sampler=st.sampled_from(["blue", "uniform"]),
)
def test_delaunay_packings_are_valid(n, seed, sampler):
    cx = delaunay(n, seed, sampler)
    assert_valid_packing(cx, P.pack(cx))


@pytest.mark.parametrize("cx", [hex_lattice((9, 7)), square_lattice((8, 8))], ids=["hex", "square"])
def test_lattice_packings_are_valid(cx):
    assert_valid_packing(cx, P.pack(cx))


def test_two_hundred_thousand_circles():
    # past spd.DIRECT_UP_TO: multigrid Newton, and a walk whose seams need settling
    cx = delaunay(200_000, seed=7)
    t = cx.topology
    pk = P.pack(cx)
    assert pk.angle_error <= ANGLE_SUM_TOL
    assert pk.tangency_error <= TANGENCY_TOL
    # the recorded errors are the real ones
    assert pk.tangency_error == P.tangency_errors(pk.z, pk.radii, t.edges).max()
    assert_valid_packing(cx, pk)
    walk, _, _ = P._walk(t, pk.radii, int(np.argmax(t.depth)))
    assert P.tangency_errors(walk, pk.radii, t.edges).max() > P.REFINE_ABOVE  # it did settle


def test_boundary_radii_follow_the_paper_formula():
    cx = delaunay(300, seed=2)
    pk = P.pack(cx)
    t = cx.topology
    n = t.degree[t.boundary]
    phi = np.pi / (2 * n - 2)
    expected = (1 - np.sin(phi)) / np.sin(phi)
    ears = n == 2  # the formula gives 0 there; the degree-3 radius is used instead
    assert np.allclose(pk.radii[t.boundary][~ears], expected[~ears], rtol=0, atol=1e-15)
    assert np.allclose(pk.radii[t.boundary][ears], np.sqrt(2) - 1)


def test_boundary_radius_is_the_radius_surrounded_by_unit_circles():
    # a circle of radius r surrounded by m unit circles: sin(π/m) = 1 / (1 + r)
    for n in range(3, 12):
        r = P.boundary_radius(np.array([n]))[0]
        assert np.isclose(np.sin(np.pi / (2 * n - 2)), 1 / (1 + r))


def test_newton_and_collins_stephenson_agree():
    cx = delaunay(500, seed=4)
    rn, _ = P.solve_radii(cx.topology, "newton")
    rc, sweeps = P.solve_radii(cx.topology, "cs")
    assert sweeps > 100  # it really is the slow linear method
    assert np.abs(rc / rn - 1).max() <= SOLVER_AGREEMENT_TOL


def test_jacobian_matches_finite_differences():
    cx = delaunay(60, seed=5)
    t = cx.topology
    rng = np.random.default_rng(0)
    r = np.exp(rng.normal(0, 0.3, t.n_vertices))
    free = np.flatnonzero(t.interior)
    slot = np.full(t.n_vertices, -1)
    slot[free] = np.arange(len(free))
    i, j, k = P._corners(t.faces)
    jac = _jacobian(r, i, j, k, slot, len(free)).toarray()
    h = 1e-6
    for c, v in enumerate(free[:10]):
        up, dn = np.log(r), np.log(r)
        up[v] += h
        dn[v] -= h
        fd = (
            P.angle_sums(np.exp(up), t.faces, t.n_vertices)
            - P.angle_sums(np.exp(dn), t.faces, t.n_vertices)
        )[free] / (2 * h)
        assert np.abs(fd - jac[:, c]).max() < 1e-7


def test_jacobian_is_symmetric_negative_definite():
    cx = delaunay(80, seed=6)
    t = cx.topology
    free = np.flatnonzero(t.interior)
    slot = np.full(t.n_vertices, -1)
    slot[free] = np.arange(len(free))
    i, j, k = P._corners(t.faces)
    jac = _jacobian(np.ones(t.n_vertices), i, j, k, slot, len(free)).toarray()
    assert np.abs(jac - jac.T).max() < 1e-14
    assert np.linalg.eigvalsh(jac).max() < 0


@pytest.mark.parametrize("linear", ["direct", "amg"])
def test_settling_repairs_a_perturbed_layout(linear):
    # the walk's frames (base directions) are kept, its positions are spoiled by noise far
    # above the tolerance: settling must bring back tangency from the edge vectors alone
    cx = delaunay(2000, seed=8)
    t = cx.topology
    r, _ = P.solve_radii(t)
    root = int(np.argmax(t.depth))
    z, base, _ = P._walk(t, r, root)
    rng = np.random.default_rng(1)
    noisy = z + 1e-6 * r.mean() * (rng.normal(size=len(z)) + 1j * rng.normal(size=len(z)))
    noisy[root] = z[root]
    before = P.tangency_errors(noisy, r, t.edges).max()
    settled = settle_layout(
        t, r, noisy, base, P.flower_directions(t, r), pin=root, linear=linear, rtol=1e-12
    )
    after = P.tangency_errors(settled, r, t.edges).max()
    assert before > 1e-7 and after < 1e-3 * TANGENCY_TOL
    assert np.abs(settled - z).max() < TANGENCY_TOL * r.min()  # the walk, less its seams


def test_multigrid_newton_equals_the_direct_one():
    t = delaunay(3000, seed=3).topology
    rd, _ = P.solve_radii(t, linear="direct")
    ra, _ = P.solve_radii(t, linear="amg")
    assert P.angle_error(ra, t) <= ANGLE_SUM_TOL
    assert np.abs(ra / rd - 1).max() <= 1e-12


def test_multigrid_newton_on_a_torus():
    t = torus_random(400, seed=2).topology
    rd, _ = P.solve_radii(t, linear="direct")
    ra, _ = P.solve_radii(t, linear="amg")
    assert np.abs(ra / ra[0] - rd / rd[0]).max() <= 1e-12


def test_forcing_is_loose_far_away_and_tight_near_the_solution():
    tol = 1e-14
    assert P._forcing(1.0, tol) == 0.1
    assert P._forcing(1e-3, tol) == pytest.approx(1e-4)
    near = P._forcing(1e-12, tol)
    assert near * 1e-12 < tol  # the step it asks for lands below the stopping tolerance


@pytest.mark.parametrize(
    "cx", [delaunay(200, seed=5), torus_random(150, seed=1)], ids=["disk", "torus"]
)
def test_flower_assembly_is_minus_the_jacobian(cx):
    t = cx.topology
    rng = np.random.default_rng(3)
    r = np.exp(rng.normal(0, 0.3, t.n_vertices))
    free = np.flatnonzero(t.interior)
    slot = np.full(t.n_vertices, -1)
    slot[free] = np.arange(len(free))
    fixed = np.ones(t.n_vertices, bool)
    fixed[free] = False
    i, j, k = P._corners(t.faces)
    a = P.negative_jacobian(t, r, fixed).toarray()
    jac = _jacobian(r, i, j, k, slot, len(free)).toarray()
    assert np.abs(a[np.ix_(free, free)] + jac).max() < 1e-15
    rest = np.flatnonzero(fixed)
    assert np.array_equal(a[np.ix_(rest, rest)], np.eye(len(rest)))
    assert not a[np.ix_(rest, free)].any() and not a[np.ix_(free, rest)].any()


def test_solvers_give_an_error_not_a_hang():
    t = delaunay(300, seed=9).topology
    r = np.ones(t.n_vertices)
    r[t.boundary] = P.boundary_radius(t.degree[t.boundary])
    with pytest.raises(PackingError, match="did not converge"):
        P._newton(t, r.copy(), tol=1e-14, max_iter=1)
    with pytest.raises(PackingError, match="did not converge in 5 sweeps"):
        P._collins_stephenson(t, r.copy(), tol=1e-14, max_sweeps=5)


def test_unknown_solver():
    with pytest.raises(PackingError, match="unknown solver"):
        P.solve_radii(delaunay(30).topology, "magic")
