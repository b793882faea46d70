"""Periodic designs with exact wallpaper symmetry (``torus-random --symmetry p4|p6|...``): the
pattern of one period, mapped by each element of the group modulo the lattice, is the pattern
again, to 1e-9 of the period's size."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.symmetry import invariant
from freeform.engine.complex.torus import torus_random
from freeform.engine.errors import ParameterError
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.engine.tolerances import TANGENCY_TOL

from helpers import wallpaper_mismatch

#: the pattern maps onto itself to this fraction of the period
EXACT = 1e-9

#: the lattice each family needs: w2 / w1
SQUARE, HEX = 1j, np.exp(1j * np.pi / 3)
ROTATIONS = {"p2": None, "p3": HEX, "p4": SQUARE, "p6": HEX}


def _model(group: str, points: int = 300, seed: int = 1, sampler: str = "blue") -> Model:
    return Model(torus_random(points, seed, sampler, group), Params())


def _check(m: Model, group: str, lattice) -> None:
    cx = m.complex
    sym = cx.symmetry
    assert str(sym.group) == group
    assert invariant(cx.faces, sym.perms).all()
    assert (np.sort(sym.perms, axis=1) == np.arange(cx.n_vertices)).all()  # permutations
    assert m.packing.tangency_error <= TANGENCY_TOL
    w1, w2 = (complex(*v) for v in m.packing.lattice)
    if lattice is not None:  # exactly the group's lattice (either hexagonal basis)
        q = w2 / w1
        assert min(abs(q - lattice), abs(q - lattice**2)) <= 1e-12
    assert wallpaper_mismatch(m, group) <= EXACT


@pytest.mark.parametrize("group", ["p6", "p4", "p3", "p2"])
def test_a_rotation_group_is_exact(group):
    m = _model(group)
    _check(m, group, ROTATIONS[group])


#: the mirror forms and the lattice each needs
MIRRORS = {"p6m": HEX, "p31m": HEX, "p3m1": HEX, "p4m": SQUARE, "p4g": SQUARE}


@pytest.mark.parametrize("group", list(MIRRORS))
def test_a_group_with_mirrors_is_exact(group):
    m = _model(group)
    _check(m, group, MIRRORS[group])
    cx, sym = m.complex, m.complex.symmetry
    faces = np.sort(cx.faces, axis=1)
    for g in range(sym.group.n, sym.group.size):  # no face is its own mirror image
        assert not (np.sort(sym.perms[g][faces], axis=1) == faces).all(axis=1).any()


@pytest.mark.parametrize(
    ("group", "points", "seed"),
    [("p4g", 60, 3), ("p4m", 1000, 2), ("p3m1", 100, 1), ("p4m", 100, 2), ("p6m", 40, 5)],
)
def test_mirror_forms_where_fillers_fall_back(group, points, seed):
    """Held-out sizes and seeds: where some filler corner falls back onto one of its rays (the
    ray is chosen alike in a corner and its mirror image), and few points (the nine copies of
    the periodic triangulation split their ties alike)."""
    _check(_model(group, points, seed), group, MIRRORS[group])


def test_uniform_points_and_another_seed():
    _check(_model("p4", 250, seed=7, sampler="uniform"), "p4", SQUARE)


def test_the_mismatch_test_can_fail():
    """A p3 design is no p6 design (its half-turn moves segments off the pattern), a p4 design
    no p4m design."""
    assert wallpaper_mismatch(_model("p3"), "p6") > 1e-3
    assert wallpaper_mismatch(_model("p4"), "p4m") > 1e-3


@pytest.mark.parametrize(
    ("group", "message"),
    [
        ("d6", r"--symmetry d6: a torus takes a wallpaper group; a rosette group cN\|dN"),
        ("p5", "--symmetry p5: a torus takes a wallpaper group; choose one of p1, p2"),
    ],
)
def test_a_group_that_does_not_fit_is_refused(group, message):
    with pytest.raises(ParameterError, match=message):
        torus_random(200, 1, "blue", group)


@pytest.mark.parametrize("group", ["p6m", "p4"])
def test_the_design_file_keeps_the_symmetry(group):
    import json

    from freeform.engine.io.encode import complex_to_dict, parse

    m = _model(group, 200)
    data = {"format": "freeform-design", "version": 2, "complex": complex_to_dict(m.complex)}
    cx, _ = parse(json.loads(json.dumps(data)), f"{group}.json")
    assert str(cx.symmetry.group) == group
    assert np.array_equal(cx.symmetry.perms, m.complex.symmetry.perms)
    again = Model(cx, Params())
    assert wallpaper_mismatch(again, group) <= EXACT
    assert np.array_equal(np.asarray(again.design.segments), np.asarray(m.design.segments))


def test_a_file_whose_wallpaper_symmetry_does_not_hold_is_refused():
    import json

    from freeform.engine.errors import FreeformError
    from freeform.engine.io.encode import complex_to_dict, parse

    c = json.loads(json.dumps(complex_to_dict(_model("p4", 200).complex)))
    c["vertices"][7][0] += 1e-3
    with pytest.raises(FreeformError, match="the torus does not have p4 symmetry: the image of"):
        parse({"format": "freeform-design", "version": 2, "complex": c}, "p4.json")
    c = json.loads(json.dumps(complex_to_dict(_model("p4", 200).complex)))
    c["symmetry"]["group"] = "d4"
    with pytest.raises(FreeformError, match="complex.symmetry.group d4: a torus takes a wallpaper"):
        parse({"format": "freeform-design", "version": 2, "complex": c}, "p4.json")
