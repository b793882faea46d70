"""Patch invariants: cyclic polygons on their circles, pentagons through tangencies, a tiling."""

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay, hex_lattice
from freeform.engine.packing.plane import pack
from freeform.engine.pattern.patch import CYCLIC, PENTAGON, build_patch
from freeform.engine.tolerances import GEOM_TOL

from helpers import polygon_area

CASES = {"delaunay": lambda: delaunay(250, seed=21), "hex": lambda: hex_lattice((7, 6))}


@pytest.fixture(params=sorted(CASES), scope="module")
def case(request):
    cx = CASES[request.param]()
    pk = pack(cx)
    return cx, pk, build_patch(cx, pk)


@pytest.mark.parametrize("tau", [0.6, 0.8, 0.95])
def test_cyclic_polygons_have_two_degree_vertices_on_the_scaled_circle(case, tau):
    cx, pk, patch = case
    pts = patch.points(tau)
    cyc = np.flatnonzero(patch.kind == CYCLIC)
    assert set(patch.vertex[cyc].tolist()) == set(np.flatnonzero(cx.topology.interior).tolist())
    for g in cyc:
        v = patch.vertex[g]
        q = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        assert len(q) == 2 * cx.topology.degree[v]
        d = np.abs(q - pk.z[v])
        assert np.abs(d / (tau * pk.radii[v]) - 1).max() < GEOM_TOL
        # T vertices point at the neighbours' centres, in counter-clockwise order
        nb = cx.topology.neighbours(v)
        toward = (pk.z[nb] - pk.z[v]) / np.abs(pk.z[nb] - pk.z[v])
        assert np.abs((q[0::2] - pk.z[v]) / (tau * pk.radii[v]) - toward).max() < GEOM_TOL
        # M vertices bisect the arcs between consecutive tangencies
        t0, t1, m = q[0::2], np.roll(q[0::2], -1), q[1::2]
        assert np.allclose(np.abs(m - t0), np.abs(m - t1), rtol=GEOM_TOL, atol=0)


def test_pentagon_sides_pass_through_the_tangency_points(case):
    cx, pk, patch = case
    pts = patch.points(0.8)
    for g in np.flatnonzero(patch.kind == PENTAGON)[:300]:
        f, s = divmod(int(g - (patch.kind == CYCLIC).sum()), 3)
        u, v = cx.faces[f, s], cx.faces[f, (s + 1) % 3]
        a, b = pts[patch.poly_ptr[g] + 2], pts[patch.poly_ptr[g] + 3]  # T[u,v], T[v,u]
        tp = pk.z[u] + pk.radii[u] * (pk.z[v] - pk.z[u]) / abs(pk.z[v] - pk.z[u])
        scale = pk.radii[u] + pk.radii[v]
        assert abs(abs(a - tp) + abs(tp - b) - abs(a - b)) < GEOM_TOL * scale


@pytest.mark.parametrize("tau", [0.7, 0.8, 0.9])
def test_the_patch_is_a_tiling(case, tau):
    """Counter-clockwise polygons, every inner edge shared with its twin (reversed), and the
    areas add up to the area inside the outline: the polygons tile a disk without overlap."""
    _, _, patch = case
    pts = patch.points(tau)
    areas = np.array(
        [
            polygon_area(pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]])
            for g in range(patch.n_polygons)
        ]
    )
    assert (areas > 0).all()
    e = np.flatnonzero(patch.twin >= 0)
    t = patch.twin[e]
    assert (patch.twin[t] == e).all()
    assert np.abs(pts[e] - pts[patch.nxt[t]]).max() < 1e-12
    assert np.abs(pts[patch.nxt[e]] - pts[t]).max() < 1e-12
    outline = np.flatnonzero(patch.twin < 0)
    a, b = pts[outline], pts[patch.nxt[outline]]
    outline_area = 0.5 * float((a.conjugate() * b).imag.sum())  # shoelace over the outline
    assert abs(areas.sum() - outline_area) < 1e-9 * areas.sum()


def test_every_cyclic_edge_borders_exactly_one_pentagon(case):
    _, _, patch = case
    cyc_edges = np.flatnonzero(patch.kind[patch.poly_of] == CYCLIC)
    tw = patch.twin[cyc_edges]
    assert (tw >= 0).all()
    assert (patch.kind[patch.poly_of[tw]] == PENTAGON).all()
    assert len(np.unique(tw)) == len(tw)
