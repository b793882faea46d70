"""Circle packing in the plane: angle sums, tangency, no overlap, boundary radii, at every size."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay, hex_lattice, square_lattice
from freeform.engine.packing import layout as L
from freeform.engine.packing import plane as P
from freeform.engine.packing import radii as R
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL


def assert_valid_packing(cx, pk):
    t = cx.topology
    sums = R.angle_sums(pk.radii, t.faces, t.n_vertices)
    assert np.abs(sums - 2 * np.pi)[t.interior].max() <= ANGLE_SUM_TOL
    z = pk.z
    assert L.tangency_errors(z, pk.radii, t.edges).max() <= TANGENCY_TOL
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
    assert pk.tangency_error == L.tangency_errors(pk.z, pk.radii, t.edges).max()
    assert_valid_packing(cx, pk)
    walk, _, _ = L.walk(t, pk.radii, int(np.argmax(t.depth)))
    assert L.tangency_errors(walk, pk.radii, t.edges).max() > L.REFINE_ABOVE  # it did settle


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
