"""The construction in the hyperbolic plane (``--geometry disk``). The invariants are measured in
the Poincaré disk with formulas of their own (the disk's distance, angles through the Möbius map
that takes a point to the origin, Klein chords), never with the code's hyperboloid."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex import generators
from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
from freeform.engine.design.hyperbolic import hyperbolic_parts
from freeform.engine.model import Model, design_for
from freeform.engine.params import Params
from freeform.engine.pattern.hyperbolic.motifs import ANGLE_TOL, GEODESIC_TOL
from freeform.engine.tolerances import UPDATE_TOL

from helpers import point_in_polygon, seg_cross

PARAMS = [Params(geometry="disk"), Params(geometry="disk", tau=0.7, theta_deg=60.0)]


def dist(p, q):
    """The Poincaré disk's distance."""
    a = np.abs(p - q) ** 2
    return np.arccosh(1 + 2 * a / ((1 - np.abs(p) ** 2) * (1 - np.abs(q) ** 2)))


def toward(m, p):
    """The direction at m of the geodesic from m to p: the disk's isometry z ↦ (z − m)/(1 − m̄z)
    takes m to 0 with a positive real derivative there, and geodesics from 0 are rays."""
    return (p - m) / (1 - np.conj(m) * p)


def angle_at(m, a, b):
    """The hyperbolic angle at m between the geodesics to a and to b (the disk is conformal)."""
    return np.abs(np.angle(toward(m, a) / toward(m, b)))


def klein(z):
    return 2 * z / (1 + np.abs(z) ** 2)


@pytest.fixture(scope="module")
def heptagonal():
    return [design_for(hyperbolic_triangulation(4), p) for p in PARAMS]


@pytest.fixture(scope="module")
def delaunay():
    return design_for(generators.delaunay(250, seed=7), Params(geometry="disk", layers=1))


def test_a_disk_design_is_built_hyperbolically_and_the_euclidean_one_stays_available():
    cx = hyperbolic_triangulation(3)
    hyp = design_for(cx, Params(geometry="disk"))
    euc = design_for(cx, Params(geometry="disk-euclidean"))
    assert hyp.structure.hyperbolic and not euc.structure.hyperbolic
    assert hyp.geometry_kind == euc.geometry_kind == "disk"
    assert np.allclose(hyp.structure.packing.radii, euc.structure.packing.radii)
    moved = np.abs(hyp.geometry.points - euc.geometry.points)
    assert moved.max() > 1e-3  # the constructions differ ...
    assert np.array_equal(hyp.structure.strands.ids, euc.structure.strands.ids)  # ... not the net


def test_instances_are_scaled_by_tau_along_geodesics_from_the_hyperbolic_centres(heptagonal):
    s = heptagonal[0].structure
    hp, _ = hyperbolic_parts(s)
    own = hp.owner
    used = hp.owned
    # at τ = 1 every tangency is the packing's (the arc points are moved along their circles)
    at_one = hp.points(1.0)
    is_t = used & (s.patch.key < len(s.complex.topology.flower))
    assert np.abs(at_one[is_t] - s.patch.points(1.0)[is_t]).max() < 1e-12
    centre = hp.circle_centre[own[used]]
    rho = hp.circle_rho[own[used]]
    # every point of a circle lies at its hyperbolic radius from its hyperbolic centre
    assert np.abs(dist(centre, at_one[used]) - rho).max() < 1e-9 * rho.max()
    for tau in (0.3, 0.8):
        p = hp.points(tau)[used]
        assert np.abs(dist(centre, p) - tau * rho).max() < 1e-9 * rho.max()
        # on the geodesic from the centre through the point at τ = 1
        turn = np.angle(toward(centre, p) / toward(centre, at_one[used]))
        assert np.abs(turn).max() < 1e-9


def _central_star(design):
    """The star edges of the heptagonal complex's centre (a regular hyperbolic 14-gon)."""
    mt = design.structure.motifs
    return np.flatnonzero(mt.star_owner == 0)


def test_the_central_rosette_is_a_regular_hyperbolic_star_with_contact_angle_theta(heptagonal):
    for d in heptagonal:
        mt = d.structure.motifs
        hp, _ = hyperbolic_parts(d.structure)
        S = mt.n_star
        pts = d.geometry.points
        inst = hp.points(d.params.tau)
        sel = _central_star(d)
        m, b = pts[sel], inst[d.structure.patch.nxt[mt.star_edge[sel]]]
        x = pts[S + mt.s_next[sel]]
        assert np.abs(angle_at(m, x, b) - d.params.theta).max() < ANGLE_TOL
        # the star points are equidistant from the centre, the edges equal
        c = hp.circle_centre[0]
        r = dist(c, pts[S + sel])
        assert np.ptp(r) < 1e-9 and np.ptp(dist(m, x)) < 1e-9


def test_contact_angles_elsewhere_stay_near_theta(heptagonal):
    """Irregular polygons give the wheel star's contact angles a spread about θ, as in the
    plane (the star is exact only for regular polygons); here within 3° of θ."""
    d = heptagonal[0]
    mt = d.structure.motifs
    hp, _ = hyperbolic_parts(d.structure)
    S = mt.n_star
    inst = hp.points(d.params.tau)
    m, b = d.geometry.points[:S], inst[d.structure.patch.nxt[mt.star_edge]]
    a = angle_at(m, d.geometry.points[S + mt.s_next], b)
    assert np.median(np.abs(a - d.params.theta)) < np.radians(1.0)
    assert np.abs(a - d.params.theta).max() < np.radians(3.0)


def test_filler_rays_meet_their_edges_at_theta(heptagonal, delaunay):
    for d in [*heptagonal, delaunay]:
        mt = d.structure.motifs
        hp, _ = hyperbolic_parts(d.structure)
        S, Q = mt.n_star, mt.n_fill
        pts = d.geometry.points
        inst = hp.points(d.params.tau)
        fm, apex = pts[3 * S : 3 * S + Q], pts[3 * S + Q :]
        end = inst[d.structure.patch.nxt[mt.fill_edge]]
        free = (mt.fill_twin_star < 0) & d.geometry.apex_ok
        a = angle_at(fm[free], apex[free], end[free])
        assert free.sum() > 10
        assert np.abs(a - d.params.theta).max() < ANGLE_TOL


def test_strands_run_along_one_geodesic_through_every_midpoint(heptagonal, delaunay):
    for d in [*heptagonal, delaunay]:
        st, mt = d.structure.strands, d.structure.motifs
        S, Q = mt.n_star, mt.n_fill
        z = d.geometry.points
        straight = (st.ids < S) | ((st.ids >= 2 * S) & (st.ids < 3 * S + Q))
        for i in range(st.n_strands):
            ids = st.ids[st.ptr[i] : st.ptr[i + 1]]
            k = np.flatnonzero(straight[st.ptr[i] : st.ptr[i + 1]])
            if not st.closed[i]:
                k = k[(k > 0) & (k < len(ids) - 1)]
            m, a, b = z[ids[k]], z[ids[k - 1]], z[ids[(k + 1) % len(ids)]]
            sine = np.abs(np.sin(angle_at(m, a, b)))
            assert sine.max(initial=0) < GEODESIC_TOL


def test_segments_stay_inside_their_hyperbolic_polygons(delaunay):
    """In the Klein model geodesics are chords: a segment inside its polygon there is inside it
    in the hyperbolic plane."""
    d = delaunay
    mt, patch = d.structure.motifs, d.structure.patch
    hp, _ = hyperbolic_parts(d.structure)
    pts = klein(hp.points(d.params.tau))
    seg = klein(d.geometry.points[d.geometry.seg_index])
    for g in np.unique(mt.seg_poly):
        poly = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        size = np.abs(poly - poly.mean()).max()
        for i in np.flatnonzero(mt.seg_poly == g):
            p0, p1 = seg[i]
            assert point_in_polygon((p0 + p1) / 2, poly)
            assert not seg_cross(p0, p1, poly, np.roll(poly, -1), eps=1e-12 * size**2).any()


def test_the_live_update_equals_a_fresh_design():
    cx = hyperbolic_triangulation(3)
    m = Model(cx, Params(geometry="disk"))
    live = m.live(Params(geometry="disk", tau=0.65, theta_deg=63.0))
    fresh = design_for(cx, Params(geometry="disk", tau=0.65, theta_deg=63.0))
    assert np.abs(live.geometry.points - fresh.geometry.points).max() < UPDATE_TOL


def test_gadgets_keep_the_plane_construction_in_the_disk():
    d = design_for(generators.bowtie_star(), Params(geometry="disk"))
    assert not d.structure.hyperbolic and d.geometry_kind == "disk"
    assert d.broken_fillers == design_for(d.structure.complex, d.params).broken_fillers
