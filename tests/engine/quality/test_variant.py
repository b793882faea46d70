"""A structure with its patch fixed at given points (engine/quality/variant.py): at the scaled
patch's own points it reproduces the pipeline; it draws the regular and offset alternatives."""

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay, grid_gadgets
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.errors import ParameterError
from freeform.engine.params import Params
from freeform.engine.quality.deviation import median_kept_radius, offset_patch
from freeform.engine.quality.regular import regular_points
from freeform.engine.quality.variant import fixed_structure, offset_star_tau, variant_design
from freeform.engine.tolerances import UPDATE_TOL


@pytest.fixture(scope="module")
def structure():
    return build_structure(delaunay(200, 12, "uniform"))


@pytest.mark.parametrize("tau,theta_deg", [(0.8, 72.0), (0.72, 60.0)])
def test_at_the_patch_s_own_points_it_is_the_pipeline(structure, tau, theta_deg):
    params = Params(tau=tau, theta_deg=theta_deg)
    want = evaluate(structure, params).geometry
    got = variant_design(fixed_structure(structure, structure.patch.points(tau)), params).geometry
    # the same rows, summed in another order (a + τ·b against the points themselves)
    assert np.abs(got.points - want.points).max() <= UPDATE_TOL * 10
    assert got.broken_fillers == want.broken_fillers


def test_the_variant_s_patch_does_not_move_with_tau(structure):
    z = regular_points(structure.patch, 0.8)
    v = fixed_structure(structure, z)
    assert np.array_equal(v.patch.points(0.3), z) and np.array_equal(v.patch.points(0.9), z)


def test_the_offset_s_stars_fit_the_offset_polygons(structure):
    assert (offset_star_tau(structure, 0.0) == 1).all()
    d = 0.2 * median_kept_radius(structure)
    tau = offset_star_tau(structure, d)
    p = structure.patch
    g = p.cyclic_of_vertex[np.flatnonzero(structure.kept)]
    # the offset polygon's edge midpoints lie at about τ_v r cos(π/n) from the centre
    z = offset_patch(p).points(d)
    for poly in g[::9]:
        q = z[p.poly_ptr[poly] : p.poly_ptr[poly + 1]]
        mid = np.abs((q + np.roll(q, -1)) / 2 - p.centre[poly])
        n = len(q)
        want = tau[p.vertex[poly]] * p.radius[poly] * np.cos(np.pi / n)
        assert abs(np.median(mid) - want) < 0.05 * want
    drawn = variant_design(fixed_structure(structure, z), Params(), tau)
    assert np.isfinite(drawn.geometry.points).all()


def test_a_design_with_gadgets_is_refused():
    s = build_structure(grid_gadgets((6, 6), 2))
    with pytest.raises(ParameterError, match="gadgets"):
        fixed_structure(s, s.patch.points(0.8))
