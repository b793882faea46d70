"""The sphere's compiled filler pass (engine/pattern/sphere/kernels.py) equals the numpy formulation
it replaced (tests/engine/sphere_motifs_reference.py), chunk by chunk, at several τ and θ."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sphere_motifs_reference import _fillers as reference_fillers

from freeform.engine.geometry import unit3
from freeform.engine.params import Params
from freeform.engine.pattern.sphere import motifs
from freeform.sources import Source, load_globe


@pytest.fixture(scope="module", params=[("sphere", 80), ("icosphere", 1)])
def structure(request):
    from freeform.engine.design.sphere import sphere_design

    kind, size = request.param
    if kind == "sphere":
        src = Source(complex=kind, points=size)
    else:
        src = Source(complex=kind, subdivisions=size)
    return sphere_design(load_globe(src), Params()).structure


@pytest.mark.parametrize("tau,theta_deg", [(0.8, 72.0), (0.62, 55.0), (0.95, 80.0)])
def test_the_compiled_fillers_equal_the_numpy_ones(structure, tau, theta_deg) -> None:
    sp, tables = structure.sphere_patch, structure.tables
    mt = sp.motifs
    inst = sp.points(tau)
    a, b = mt.star_edge, sp.patch.nxt[mt.star_edge]
    sm = unit3(inst[a] + inst[b])
    theta = math.radians(theta_deg)
    x, _, _ = motifs._stars(mt, tables.star_centre, tau * sp.rho[a], sm, theta)
    compared = 0
    for c in tables.chunks:
        chart = tables.chart[c.lo : c.hi]
        got = motifs._fillers(c, mt, chart, inst, sm, x, theta)
        want = reference_fillers(c, mt, chart, inst, sm, x, theta)
        for g, w in zip(got, want, strict=True):
            assert g.shape == w.shape
            if g.dtype == bool:
                assert np.array_equal(g, w)
            else:
                assert np.allclose(g, w, rtol=0, atol=1e-15, equal_nan=True)
        compared += c.hi - c.lo
    assert compared == mt.n_fill > 0
