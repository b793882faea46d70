"""Euclidean radii: the boundary formula, the Jacobian, Newton and Collins–Stephenson agree."""

import numpy as np
import pytest
from scipy.sparse import coo_matrix

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.torus import torus_random
from freeform.engine.errors import PackingError
from freeform.engine.packing import radii as R
from freeform.engine.tolerances import ANGLE_SUM_TOL, SOLVER_AGREEMENT_TOL


def _jacobian(r, i, j, k, slot, n):
    """∂(angle sums)/∂(log r) restricted to the free vertices, a sparse (n, n) matrix from
    per-corner triplets: the plain formulation, to check R.negative_jacobian against."""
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


def test_boundary_radius_is_the_radius_surrounded_by_unit_circles():
    # a circle of radius r surrounded by m unit circles: sin(π/m) = 1 / (1 + r)
    for n in range(3, 12):
        r = R.boundary_radius(np.array([n]))[0]
        assert np.isclose(np.sin(np.pi / (2 * n - 2)), 1 / (1 + r))


def test_newton_and_collins_stephenson_agree():
    cx = delaunay(500, seed=4)
    rn, _ = R.solve_radii(cx.topology, "newton")
    rc, sweeps = R.solve_radii(cx.topology, "cs")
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
    i, j, k = R.corners(t.faces)
    jac = _jacobian(r, i, j, k, slot, len(free)).toarray()
    h = 1e-6
    for c, v in enumerate(free[:10]):
        up, dn = np.log(r), np.log(r)
        up[v] += h
        dn[v] -= h
        fd = (
            R.angle_sums(np.exp(up), t.faces, t.n_vertices)
            - R.angle_sums(np.exp(dn), t.faces, t.n_vertices)
        )[free] / (2 * h)
        assert np.abs(fd - jac[:, c]).max() < 1e-7


def test_jacobian_is_symmetric_negative_definite():
    cx = delaunay(80, seed=6)
    t = cx.topology
    free = np.flatnonzero(t.interior)
    slot = np.full(t.n_vertices, -1)
    slot[free] = np.arange(len(free))
    i, j, k = R.corners(t.faces)
    jac = _jacobian(np.ones(t.n_vertices), i, j, k, slot, len(free)).toarray()
    assert np.abs(jac - jac.T).max() < 1e-14
    assert np.linalg.eigvalsh(jac).max() < 0


def test_multigrid_newton_equals_the_direct_one():
    t = delaunay(3000, seed=3).topology
    rd, _ = R.solve_radii(t, linear="direct")
    ra, _ = R.solve_radii(t, linear="amg")
    assert R.angle_error(ra, t) <= ANGLE_SUM_TOL
    assert np.abs(ra / rd - 1).max() <= 1e-12


def test_multigrid_newton_on_a_torus():
    t = torus_random(400, seed=2).topology
    rd, _ = R.solve_radii(t, linear="direct")
    ra, _ = R.solve_radii(t, linear="amg")
    assert np.abs(ra / ra[0] - rd / rd[0]).max() <= 1e-12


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
    i, j, k = R.corners(t.faces)
    a = R.negative_jacobian(t, r, fixed).toarray()
    jac = _jacobian(r, i, j, k, slot, len(free)).toarray()
    assert np.abs(a[np.ix_(free, free)] + jac).max() < 1e-15
    rest = np.flatnonzero(fixed)
    assert np.array_equal(a[np.ix_(rest, rest)], np.eye(len(rest)))
    assert not a[np.ix_(rest, free)].any() and not a[np.ix_(free, rest)].any()


def test_solvers_give_an_error_not_a_hang():
    t = delaunay(300, seed=9).topology
    r = np.ones(t.n_vertices)
    r[t.boundary] = R.boundary_radius(t.degree[t.boundary])
    with pytest.raises(PackingError, match="did not converge"):
        R.newton_radii(t, r.copy(), tol=1e-14, max_steps=1)
    with pytest.raises(PackingError, match="did not converge in 5 sweeps"):
        R.collins_stephenson(t, r.copy(), tol=1e-14, max_sweeps=5)


def test_unknown_solver():
    with pytest.raises(PackingError, match="unknown solver"):
        R.solve_radii(delaunay(30).topology, "magic")
