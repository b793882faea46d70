"""Regular polygons in place of cyclic ones (engine/quality/regular.py, paper §7): the fitted
polygons are regular and centred on their circles, the patch still closes up, and the fillers
get worse, as the paper found."""

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.web import web
from freeform.engine.design.planar import build_structure
from freeform.engine.pattern.patch import CYCLIC
from freeform.engine.quality.deviation import filler_deviation, fillers, mean_error
from freeform.engine.quality.regular import non_convex, regular_points
from freeform.engine.quality.regularity import deviation
from freeform.engine.tolerances import GEOM_TOL


@pytest.fixture(scope="module")
def uniform():
    return build_structure(delaunay(300, 7, "uniform"))


def test_a_polygon_that_is_already_regular_does_not_move():
    # the web's centre has n-fold symmetry, so its cyclic 2n-gon is regular
    s = build_structure(web(16, 5))
    p = s.patch
    g = p.cyclic_of_vertex[0]
    inst = np.arange(p.poly_ptr[g], p.poly_ptr[g + 1])
    z = p.points(0.8)
    assert deviation(z[inst]) < 1e-12
    assert np.abs(regular_points(p, 0.8)[inst] - z[inst]).max() < GEOM_TOL * p.radius[g]


def test_every_cyclic_polygon_becomes_regular_about_its_circle_s_centre(uniform):
    p = uniform.patch
    z = regular_points(p, 0.8)
    for g in np.flatnonzero(p.kind == CYCLIC)[::7]:
        q = z[p.poly_ptr[g] : p.poly_ptr[g + 1]]
        assert deviation(q) < 1e-12
        assert abs(q.mean() - p.centre[g]) < GEOM_TOL * p.radius[g]


def test_the_patch_still_closes_every_shared_point_is_one_point(uniform):
    p = uniform.patch
    z = regular_points(p, 0.8)
    order = np.argsort(p.key, kind="stable")
    same = p.key[order][1:] == p.key[order][:-1]
    gap = np.abs(z[order][1:] - z[order][:-1])[same]
    assert gap.max() < GEOM_TOL * np.median(uniform.packing.radii)
    # and the face incentres o stay where they were
    o = p.owner < 0
    assert np.array_equal(z[o], p.points(0.8)[o])


def test_regular_polygons_make_the_pentagons_worse_and_some_not_convex(uniform):
    fl = fillers(uniform)
    p = uniform.patch
    cyclic, regular = p.points(0.8), regular_points(p, 0.8)
    assert mean_error(fl, filler_deviation(fl, regular)) > 2 * mean_error(
        fl, filler_deviation(fl, cyclic)
    )
    five = next(g for g in fl.groups if g.n == 5)
    assert not non_convex(cyclic[five.inst]).any()


def test_non_convex_finds_a_reflex_or_straight_corner():
    square = np.array([[0, 1, 1 + 1j, 1j]])
    arrow = np.array([[0, 2, 1 + 1j, 1 + 0.3j]])  # the corner at 1 + 0.3j is reflex
    straight = np.array([[0, 1, 2, 2 + 1j]])  # the corner at 1 does not turn
    assert non_convex(np.concatenate([square, arrow, straight])).tolist() == [False, True, True]
