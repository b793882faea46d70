"""Generated complexes: sizes, samplers, lattice degrees."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay, hex_lattice, square_lattice
from freeform.engine.complex.sampling import _FILL, blue_noise_points, box_of, uniform_points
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


@pytest.mark.parametrize("aspect", [0.25, 1.6, 16 / 9, 7.0])
def test_points_fill_a_rectangle_of_the_aspect_with_the_square_s_spacing(aspect):
    """Points in a box of area 1: inside it, up to its four sides (its border points), the blue
    noise's minimum distance that of n points in the unit square."""
    n = 3000
    w, h = box_of(aspect)
    assert w / h == pytest.approx(aspect, rel=1e-12) and w * h == pytest.approx(1.0, rel=1e-12)
    for sampler in (uniform_points, blue_noise_points):
        p = sampler(n, np.random.default_rng(2), (w, h))
        assert p.shape == (n, 2)
        assert p.min(axis=0).tolist() == [0.0, 0.0]
        assert p.max(axis=0) == pytest.approx([w, h], abs=1e-9)
        assert (p[:, 0] <= w).all() and (p[:, 1] <= h).all()
    d, _ = cKDTree(p).query(p, 2)  # the blue noise's
    assert d[:, 1].min() >= np.sqrt(_FILL / n) * (1 - 1e-12)
    # spread over the whole box: every tenth of its width and of its height holds points
    for axis, side in ((0, w), (1, h)):
        counts = np.histogram(p[:, axis], bins=10, range=(0, side))[0]
        assert counts.min() > 0.5 * n / 10


def test_a_delaunay_of_aspect_one_is_the_square_s():
    a, b = delaunay(400, 3), delaunay(400, 3, aspect=1.0)
    assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
    wide = delaunay(400, 3, aspect=2.0)
    span = np.ptp(wide.vertices, axis=0)
    assert span[0] / span[1] == pytest.approx(2.0, rel=1e-9)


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
        (lambda: delaunay(10, aspect=0.0), "--aspect must be .* between 1:10 and 10:1"),
        (lambda: delaunay(10, aspect=float("nan")), "--aspect must be"),
        (lambda: hex_lattice((0, 3)), "at least 1x1"),
        (lambda: square_lattice((3, 3), "crossed"), "diagonals"),
    ],
)
def test_bad_generator_parameters(call, msg):
    with pytest.raises(ParameterError, match=msg):
        call()
