"""Generated complexes: sizes, samplers, lattice degrees."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay, hex_lattice, square_lattice
from freeform.engine.complex.sampling import _FILL, blue_noise_points
from freeform.engine.errors import ParameterError


@given(
    n=st.integers(4, 3000), seed=st.integers(0, 2**31), sampler=st.sampled_from(["blue", "uniform"])
)
def test_delaunay_has_exactly_n_points(n, seed, sampler):
    cx = delaunay(n, seed, sampler)
    assert cx.n_vertices == n and cx.vertices.shape == (n, 2)


def test_blue_noise_keeps_its_minimum_distance():
    n = 5000
    p = blue_noise_points(n, np.random.default_rng(3))
    d, _ = cKDTree(p).query(p, 2)
    assert d[:, 1].min() >= np.sqrt(_FILL / n) * (1 - 1e-12)
    assert p.min() >= 0 and p.max() <= 1


def test_blue_noise_is_more_even_than_uniform():
    a, b = delaunay(2000, 5, "blue"), delaunay(2000, 5, "uniform")
    spread = lambda cx: cx.topology.degree[cx.topology.interior].std()  # noqa: E731
    assert spread(a) < spread(b)


def test_same_seed_same_complex_other_seed_other_complex():
    a, b, c = delaunay(300, 11), delaunay(300, 11), delaunay(300, 12)
    assert np.array_equal(a.faces, b.faces) and np.array_equal(a.vertices, b.vertices)
    assert not np.array_equal(a.vertices, c.vertices)


def test_hex_lattice_interior_degree_six():
    t = hex_lattice((8, 6)).topology
    assert (t.degree[t.interior] == 6).all() and t.n_vertices == 9 * 7


def test_square_lattice_alternating_degrees_four_and_eight():
    t = square_lattice((8, 8)).topology
    assert set(t.degree[t.interior].tolist()) == {4, 8}
    t2 = square_lattice((8, 8), "same").topology
    assert set(t2.degree[t2.interior].tolist()) == {6}


@pytest.mark.parametrize(
    "call,msg",
    [
        (lambda: delaunay(3), "at least 4"),
        (lambda: delaunay(10, sampler="grid"), "unknown sampler"),
        (lambda: hex_lattice((0, 3)), "at least 1x1"),
        (lambda: square_lattice((3, 3), "crossed"), "diagonals"),
    ],
)
def test_bad_generator_parameters(call, msg):
    with pytest.raises(ParameterError, match=msg):
        call()
