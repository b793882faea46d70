"""The sphere's compiled filler pass (engine/pattern/sphere/kernels.py and the planar apex pass
it runs in each filler's gnomonic chart) against the filler geometry worked out on the sphere
itself (tests/engine/sphere_motifs_reference.py: great circles, no chart), chunk by chunk, at
three (τ, θ): one where every apex is where its rays meet, one where some rays miss each other,
one where some fillers' motifs would cross themselves."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sphere_motifs_reference import filler_points, motif_crosses_itself

from freeform.engine.geometry import unit3
from freeform.engine.params import Params
from freeform.engine.pattern.sphere import motifs
from freeform.engine.tolerances import GEOM_TOL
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


def _rings(nxt: np.ndarray) -> list[np.ndarray]:
    """The fillers of a chunk as rings of local edge indices, in order (from ``nxt``)."""
    seen = np.zeros(len(nxt), bool)
    rings = []
    for k0 in range(len(nxt)):
        if seen[k0]:
            continue
        ring = [k0]
        while nxt[ring[-1]] != k0:
            ring.append(int(nxt[ring[-1]]))
        seen[ring] = True
        rings.append(np.array(ring))
    return rings


@pytest.mark.parametrize(
    "tau,theta_deg,falls_back",
    [(0.8, 72.0, None), (0.62, 55.0, "rays miss"), (0.95, 80.0, "motif crosses")],
)
def test_the_compiled_fillers_are_where_the_rays_meet_on_the_sphere(
    structure, tau, theta_deg, falls_back
) -> None:
    sp, tables = structure.sphere_patch, structure.tables
    mt = sp.motifs
    inst = sp.points(tau)
    a, b = mt.star_edge, sp.patch.nxt[mt.star_edge]
    sm = unit3(inst[a] + inst[b])
    theta = math.radians(theta_deg)
    x, _, _ = motifs._stars(mt, tables.star_centre, tau * sp.rho[a], sm, theta)
    compared, missed, crossed = 0, 0, 0
    for c in tables.chunks:
        fm, apex, ok = motifs._fillers(c, mt, tables.chart[c.lo : c.hi], inst, sm, x, theta)
        corner_b = inst[mt.patch.nxt[mt.fill_edge[c.lo : c.hi]]]
        corner_a = corner_b[c.prv]  # the previous edge of the filler ends where this one starts
        twin = mt.fill_twin_star[c.lo : c.hi]
        rows = np.flatnonzero(twin >= 0)
        star = (rows, x[mt.s_next[twin[rows]]], x[mt.s_prev[twin[rows]]])
        m, want, met = filler_points(corner_a, corner_b, c.nxt, theta, star)
        size = np.linalg.norm(corner_b - corner_a, axis=1)
        assert np.abs(fm - m).max() < GEOM_TOL * size.min()
        # an apex the pass keeps is where its two rays meet, inside its filler; where they do
        # not meet it falls back
        assert met[ok].all() and not ok[~met].any()
        assert np.linalg.norm(apex - want, axis=1)[ok].max() < GEOM_TOL * size.min()
        normal = np.cross(corner_a, corner_b)  # inside the filler: on the left of every edge
        for ring in _rings(c.nxt):
            kept = ring[ok[ring]]
            assert (apex[kept] @ normal[ring].T > 0).all()
            if not met[ring].all():
                missed += 1
                continue
            # a filler whose rays all meet keeps every apex unless its motif crosses itself
            crosses = motif_crosses_itself(m[ring][None], want[ring][None])[0]
            assert ok[ring].all() != crosses, ring
            crossed += crosses
        compared += c.hi - c.lo
    assert compared == mt.n_fill > 0
    assert (missed > 0, crossed > 0) == (falls_back == "rays miss", falls_back == "motif crosses")
