"""Designs with exact rosette symmetry (``--symmetry cN|dN``): the drawn pattern is mapped onto
itself by every element of the group, to 1e-9 of its size."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shapes_helpers import circle, star

from freeform.engine.complex.symmetry import invariant
from freeform.engine.io.encode import complex_to_dict, parse
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.engine.tolerances import TANGENCY_TOL
from freeform.shapes.errors import RegionError
from freeform.sources import Source
from freeform.sources.load import load_any

from helpers import symmetry_mismatch as worst_mismatch

#: the pattern maps onto itself to this fraction of its size
EXACT = 1e-9


def _model(boundary="formula", **source) -> Model:
    cx, _ = load_any(Source(**source))
    return Model(cx, Params(boundary=boundary))


def _check_invariants(m: Model) -> None:
    cx = m.complex
    sym = cx.symmetry
    assert invariant(cx.faces, sym.perms).all()
    kept = np.asarray(m.structure.kept)
    assert (kept[sym.perms] == kept).all()  # the rosettes drawn: whole orbits
    assert m.packing.tangency_error <= TANGENCY_TOL
    assert worst_mismatch(m) <= EXACT


# the held-out orders: one of each kind, small and large
@pytest.mark.parametrize("group", ["c5", "d8", "d12", "c24"])
def test_a_delaunay_design_has_exact_symmetry(group):
    m = _model(symmetry=group, points=300)
    _check_invariants(m)
    assert m.structure.kept.sum() > 100


def test_uniform_points_too():
    m = _model(symmetry="d3", points=300, sampler="uniform", seed=4)
    _check_invariants(m)


@pytest.fixture
def hexagram(tmp_path):
    """A six-pointed star with coordinates typed to three decimals, off the origin."""
    p = tmp_path / "hexagram.json"
    ring = np.round(star(6, 100.0, 100.0 / np.sqrt(3)) + [300.0, 200.0], 3)
    p.write_text(json.dumps({"region": [ring.tolist()]}))
    return str(p)


@pytest.mark.parametrize("group", ["d6", "c3"])
def test_a_region_with_the_symmetry(hexagram, group):
    m = _model("shape", complex="region", region=hexagram, points=600, symmetry=group)
    _check_invariants(m)
    assert m.complex.keep is not None


def test_a_region_with_a_hole(tmp_path):
    """An eight-lobed flower with a round hole at the centre: the centre vertex is in the hole's
    filling, not drawn; the rosettes round the hole are."""
    t = np.linspace(0, 2 * np.pi, 320, endpoint=False)
    outer = np.stack(
        [(1 + 0.15 * np.cos(8 * t)) * np.cos(t), (1 + 0.15 * np.cos(8 * t)) * np.sin(t)], 1
    )
    p = tmp_path / "flower.json"
    p.write_text(json.dumps({"region": [outer.tolist(), circle(0.35, 64)[::-1].tolist()]}))
    m = _model("shape", complex="region", region=str(p), points=800, symmetry="d8")
    _check_invariants(m)
    assert not m.structure.kept[m.complex.symmetry.centre_vertex]


def test_a_region_without_the_symmetry_is_refused(hexagram):
    with pytest.raises(RegionError, match=r"hexagram.json: the region does not have d8 symmetry"):
        load_any(Source(complex="region", region=hexagram, symmetry="d8"))
    with pytest.raises(RegionError, match="does not have c5 symmetry"):
        load_any(Source(complex="region", region=hexagram, symmetry="c5"))


@pytest.mark.parametrize(("group", "order"), [("d8", 32), ("d6", 24)])
def test_a_medallion_with_a_centrepiece(group, order):
    m = _model("shape", symmetry=group, points=500, centres=(f"0.5,0.5:{order}",))
    _check_invariants(m)
    s = m.structure
    v = m.complex.symmetry.centre_vertex
    assert s.kept[v]
    assert s.patch.sizes[s.patch.cyclic_of_vertex[v]] == order
    assert np.allclose(m.complex.vertices[v], [0.5, 0.5], atol=1e-12)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        (dict(centres=("0.5,0.5:12",)), "the order must be a multiple of 16"),
        (dict(centres=("0.3,0.5:16",)), "the centrepiece sits at the centre"),
        (dict(gadgets=(0.1, 0.1)), "--gadgets places gadgets at random"),
        (dict(aspect=1.6), "a --symmetry d8 design fills a disk"),
    ],
)
def test_what_would_break_the_symmetry_is_refused(options, message):
    with pytest.raises(RegionError, match=message):
        load_any(Source(symmetry="d8", **options))


def test_the_design_file_keeps_the_symmetry():
    m = _model(symmetry="d5", points=200)
    data = {"format": "freeform-design", "version": 2, "complex": complex_to_dict(m.complex)}
    cx, _ = parse(json.loads(json.dumps(data)), "d5.json")
    assert str(cx.symmetry.group) == "d5"
    assert np.array_equal(cx.symmetry.perms, m.complex.symmetry.perms)
    again = Model(cx, Params())
    assert worst_mismatch(again) <= EXACT
    assert np.array_equal(np.asarray(again.design.segments), np.asarray(m.design.segments))


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (
            lambda c: c["vertices"][5].__setitem__(0, c["vertices"][5][0] + 1e-3),
            "does not have d5 symmetry: the image of vertex",
        ),
        (lambda c: c["symmetry"].__setitem__("group", "q5"), r"complex.symmetry.group: expected"),
        (lambda c: c["symmetry"].__setitem__("centre", [0.5]), "needs centre"),
        (lambda c: c["symmetry"].__setitem__("twist", 1), "twist is not a key"),
    ],
)
def test_a_file_whose_symmetry_does_not_hold_is_refused(change, message):
    from freeform.engine.errors import FreeformError

    m = _model(symmetry="d5", points=200)
    c = json.loads(json.dumps(complex_to_dict(m.complex)))
    change(c)
    with pytest.raises(FreeformError, match=message):
        parse({"format": "freeform-design", "version": 2, "complex": c}, "d5.json")


@pytest.mark.parametrize(("group", "tau", "theta"), [("d8", 0.75, 45), ("c5", 0.55, 60)])
def test_the_symmetry_holds_where_crossing_points_slide(group, tau, theta):
    """At low θ the crossing point on a short edge across a tangency slides (motifs/turn.py);
    every copy of the edge must slide alike, or the group would act only up to that slide."""
    cx, _ = load_any(Source(symmetry=group, points=400, sampler="uniform"))
    m = Model(cx, Params(tau=tau, theta_deg=theta))
    assert worst_mismatch(m) <= EXACT
