"""--gadgets S,B: square and bowtie gadgets at valid places of any complex."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.random_gadgets import parse_gadget_probs, place_gadgets
from freeform.engine.design.planar import build_design
from freeform.engine.errors import ParameterError


@pytest.fixture(scope="module")
def base():
    return delaunay(600, seed=2)


def test_placed_gadgets_are_valid_and_about_as_many_as_asked(base):
    g = place_gadgets(base, 0.3, 0.2, seed=1)
    n_s, n_b = len(g.gadgets.square), len(g.gadgets.bowtie)
    assert 1.1 < n_s / n_b < 2.2  # the chances' ratio is 1.5
    more = place_gadgets(base, 0.6, 0.4, seed=1)  # twice the chances, same quads drawn
    assert 1.6 < more.gadgets.count / g.gadgets.count < 2.4
    # make_complex checked every gadget (degree 4, two common neighbours, no shared face);
    # the new vertices are exactly the gadgets' own
    new = np.arange(base.n_vertices, g.n_vertices)
    own = np.concatenate([g.gadgets.square, g.gadgets.bowtie.ravel()])
    assert np.array_equal(np.sort(own), new)
    assert (g.topology.degree[new] == 4).all()


def test_the_drawing_stays_a_valid_triangulation(base):
    g = place_gadgets(base, 0.4, 0.4, seed=5)
    q = g.vertices[g.topology.faces]
    area2 = (q[:, 1, 0] - q[:, 0, 0]) * (q[:, 2, 1] - q[:, 0, 1]) - (q[:, 1, 1] - q[:, 0, 1]) * (
        q[:, 2, 0] - q[:, 0, 0]
    )
    assert (area2 > 0).all()
    total = np.abs(area2).sum() / 2
    b = base.vertices[base.topology.faces]
    before = (
        np.abs(
            (b[:, 1, 0] - b[:, 0, 0]) * (b[:, 2, 1] - b[:, 0, 1])
            - (b[:, 1, 1] - b[:, 0, 1]) * (b[:, 2, 0] - b[:, 0, 0])
        ).sum()
        / 2
    )
    assert total == pytest.approx(before, rel=1e-12)  # the same area, tiled without overlap


def test_a_design_with_placed_gadgets_has_odd_rosettes(base):
    d = build_design(place_gadgets(base, 0.0, 0.4, seed=3))
    assert any(r["order"] % 2 for r in d.rosettes())
    plain = build_design(base)
    assert not any(r["order"] % 2 for r in plain.rosettes())  # control: none without bowties


def test_avoided_vertices_keep_their_faces(base):
    v = int(np.argmax(base.topology.depth))
    g = place_gadgets(base, 0.5, 0.5, seed=1, avoid=[v])
    assert np.array_equal(np.sort(g.topology.neighbours(v)), np.sort(base.topology.neighbours(v)))


def test_no_chances_change_nothing(base):
    assert place_gadgets(base, 0.0, 0.0) is base


@pytest.mark.parametrize("text", ["0.5", "a,b", "0.7,0.6", "-0.1,0.2"])
def test_bad_chances_are_named(text):
    with pytest.raises(ParameterError, match="--gadgets"):
        parse_gadget_probs(text)
