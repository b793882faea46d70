"""Motif invariants: exact wheel stars, contact angles, straight strands, containment, orders,
and the fast (τ, θ) update against an independent reference."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from freeform.engine.complex.generators import delaunay, hex_lattice, square_lattice
from freeform.engine.design.planar import build_design, build_structure, evaluate
from freeform.engine.params import Params
from freeform.engine.pattern.motifs import alpha
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.pattern.patch import CYCLIC
from freeform.engine.tolerances import GEOM_TOL, UPDATE_TOL

from helpers import plain_pic, point_in_polygon, seg_cross, wheel
from reference import MATCH_TOL, match_segments, reference_segments


def star_of(design, v):
    """Midpoints m and star points x of circle v's cyclic polygon, in order."""
    mt, geo = design.structure.motifs, design.geometry
    g = design.structure.patch.cyclic_of_vertex[v]
    e = np.flatnonzero(mt.star_poly == g)
    return geo.points[e], geo.points[mt.off_x + e]


def pic_kth_star(poly, theta, k):
    """PIC in a polygon: the ray from m_{j-k/2}... leaning ccw meets the one from m_{j+k/2}
    leaning cw; for k = 2 the meeting point over m_j is the rays' second intersection."""
    n = len(poly)
    m = (poly + np.roll(poly, -1)) / 2
    e = np.roll(poly, -1) - poly
    u = e / np.abs(e)
    ccw = u * np.exp(1j * theta)  # ray toward the edge's end
    cw = -u * np.exp(-1j * theta)  # ray toward the edge's start
    pts = []
    for j in range(n):
        a, b = (j - k // 2) % n, (j + k // 2) % n
        d1, d2 = ccw[a], cw[b]
        rel = m[b] - m[a]
        s = (rel.conjugate() * d2).imag / (d1.conjugate() * d2).imag
        pts.append(m[a] + s * d1)
    return np.array(pts)


REGULAR = [
    (k, t)
    for k in (3, 4, 5, 6, 7, 8, 10)
    for t in (50.0, 60.0, 72.0, 80.0)
    if abs(t - 180.0 / k) > 1e-9
]  # θ = 2π/n: see the next test


@pytest.mark.parametrize("k,theta_deg", REGULAR)
def test_wheel_star_equals_pic_second_intersection_in_a_regular_polygon(k, theta_deg):
    d = build_design(wheel(k), Params(theta_deg=theta_deg, layers=1))
    m, x = star_of(d, 0)
    pts = d.structure.patch.points(d.params.tau)
    g = d.structure.patch.cyclic_of_vertex[0]
    poly = pts[d.structure.patch.poly_ptr[g] : d.structure.patch.poly_ptr[g + 1]]
    assert np.ptp(np.abs(poly)) < 1e-12  # the wheel's centre polygon is regular
    pic = pic_kth_star(poly, np.radians(theta_deg), 2)
    assert np.abs(pic - x).max() < 1e-12
    # contact angle at every star point: the line m_{j+1} → x_j meets the edge at θ
    n = len(poly)
    for j in range(n):
        edge = poly[(j + 2) % n] - poly[(j + 1) % n]  # edge j+1, whose midpoint is m_{j+1}
        line = x[j] - m[(j + 1) % n]
        ang = np.degrees(abs(np.angle(line / -edge)))
        assert abs(ang - theta_deg) < 1e-9


def test_at_theta_two_pi_over_n_the_star_lines_are_straight():
    """In a regular hexagon with θ = 60° the two PIC rays are collinear: x_j is the midpoint of
    the chord m_{j-1} m_{j+1} and the star is a hexagram of straight lines."""
    d = build_design(wheel(3), Params(theta_deg=60.0, layers=1))
    m, x = star_of(d, 0)
    n = len(m)
    for j in range(n):
        assert abs(x[j] - (m[j - 1] + m[(j + 1) % n]) / 2) < 1e-12


def test_exact_alpha_and_the_printed_equation_two_differ():
    """paper §4.4: for n = 10, θ = 72° the paper's Eqn 2 gives 0.412; the exact value is 0.382,
    the second intersection of PIC (contact angle 72°, not the 70° Eqn 2 gives)."""
    n, th = 10, np.radians(72)
    eqn2 = 1 - (
        2
        * np.sin(np.pi / n)
        * np.sin(np.pi * (n - 2) / (2 * n))
        * np.sin(th - np.pi / n)
        / np.sin(np.pi / 2 + 2 * np.pi / n - th)
    )
    assert abs(eqn2 - 0.412) < 1e-3
    assert abs(alpha(th, n) - 0.382) < 1e-3
    assert abs(alpha(th, n) - (3 - np.sqrt(5)) / 2) < 1e-12  # 1/φ², the golden decagon star


DESIGNS = {
    "delaunay": lambda: delaunay(300, seed=5),
    "uniform": lambda: delaunay(300, seed=6, sampler="uniform"),
    "hex": lambda: hex_lattice((8, 8)),
    "square": lambda: square_lattice((8, 8)),
}


@pytest.fixture(params=sorted(DESIGNS), scope="module")
def design(request):
    return build_design(DESIGNS[request.param]())


def test_rosette_order_is_twice_the_degree(design):
    t = design.structure.complex.topology
    for r in design.rosettes():
        assert r["order"] == 2 * t.degree[r["vertex"]]


def test_strands_run_straight_through_every_shared_edge_midpoint(design):
    """At an edge midpoint the four segment ends pair up into two straight lines (except
    beside a filler corner that needed the fallback, which is counted)."""
    seg = design.segments
    a, b = seg[:, :2], seg[:, 2:]
    ends = np.concatenate([a, b])
    other = np.concatenate([b, a])
    key = np.round(ends / np.abs(ends).max() * 1e9).astype(np.int64)
    _, inv, cnt = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    mid_groups = np.flatnonzero(cnt == 4)  # where two polygons' motifs meet
    assert len(mid_groups) > 0
    bent = bent_midpoint_keys(design, np.abs(ends).max())
    assert len(bent) <= 4 * design.geometry.broken_fillers
    checked = 0
    for gid in mid_groups:
        if tuple(key[np.flatnonzero(inv == gid)[0]]) in bent:
            continue
        idx = np.flatnonzero(inv == gid)
        d = other[idx] - ends[idx]
        d = d[:, 0] + 1j * d[:, 1]
        d /= np.abs(d)
        # every direction has exactly one partner pointing the opposite way
        for i in range(4):
            opp = np.abs(d + d[i]) < 1e-9
            assert opp.sum() == 1
        checked += 1
    assert checked > 0
    if design.geometry.broken_fillers == 0:  # nothing bent: every meeting point was checked
        assert checked == len(mid_groups)


def bent_midpoint_keys(design, scale):
    """Keys of the filler edge midpoints next to a fallback apex."""
    mt, geo = design.structure.motifs, design.geometry
    ok = geo.apex_ok
    bent = ~(ok & ok[mt.f_prev])  # edge e's rays end at apexes e and prev(e)
    z = geo.points[mt.off_fm + np.flatnonzero(bent)]
    k = np.round(np.stack([z.real, z.imag], 1) / scale * 1e9).astype(np.int64)
    return {tuple(r) for r in k}


def test_no_motif_segment_leaves_its_polygon(design):
    mt = design.structure.motifs
    patch = design.structure.patch
    pts = patch.points(design.params.tau)
    seg = design.segments
    p0 = seg[:, 0] + 1j * seg[:, 1]
    p1 = seg[:, 2] + 1j * seg[:, 3]
    scale = float(np.median(design.structure.packing.radii))
    for g in np.unique(mt.seg_poly):
        poly = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        k = np.flatnonzero(mt.seg_poly == g)
        edges_a, edges_b = poly, np.roll(poly, -1)
        for i in k:
            mid = (p0[i] + p1[i]) / 2
            assert point_in_polygon(mid, poly)
            assert not seg_cross(p0[i], p1[i], edges_a, edges_b, eps=1e-12 * scale**2).any()


def test_fast_update_matches_an_independent_evaluation(design):
    """The structure is built once at the default (τ, θ); evaluating it at other parameters
    (the per-frame path) gives the segments the loop-by-loop reference computes from the
    packing alone (plain PIC: no line turning), and the same point table as the per-circle
    path given the same τ."""
    s = design.structure
    pk = s.packing
    for tau, th in [(0.7, 65.0), (0.85, 77.0), (0.8, 72.0)]:
        with plain_pic():
            fast = evaluate(s, Params(tau=tau, theta_deg=th))
        ref = reference_segments(
            s.complex.faces,
            pk.z,
            pk.radii,
            s.complex.topology.interior,
            s.kept,
            tau,
            np.radians(th),
        )
        assert match_segments(fast.segments, ref) < MATCH_TOL
        with plain_pic():
            per_circle = evaluate_motifs(s.motifs, np.full(len(pk.radii), tau), np.radians(th))
        assert np.abs(fast.geometry.points - per_circle.points).max() <= UPDATE_TOL


@given(tau=st.floats(0.65, 0.95, exclude_max=True), theta=st.floats(55.0, 85.0))
def test_vectorised_motifs_match_the_reference(tau, theta):
    s = _ref_structure()
    with plain_pic():
        des = evaluate(s, Params(tau=tau, theta_deg=theta))
    pk = s.packing
    ref = reference_segments(
        s.complex.faces, pk.z, pk.radii, s.complex.topology.interior, s.kept, tau, np.radians(theta)
    )
    assert match_segments(des.segments, ref) < MATCH_TOL


_CACHE = {}


def _ref_structure():
    if "s" not in _CACHE:
        _CACHE["s"] = build_structure(delaunay(120, seed=33))
    return _CACHE["s"]


def test_per_circle_tau_equal_everywhere_is_the_global_tau():
    s = build_structure(delaunay(200, seed=3))
    g1 = evaluate_motifs(s.motifs, 0.8, np.radians(72), s.cache)
    g2 = evaluate_motifs(s.motifs, np.full(s.complex.n_vertices, 0.8), np.radians(72))
    assert np.abs(g1.points - g2.points).max() < 1e-12


def test_stars_scale_exactly_with_tau():
    """Every point of a star is c + τ·(something): the star at τ is the star at 1 scaled."""
    s = build_structure(hex_lattice((6, 6)))
    a = evaluate(s, Params(tau=0.6, theta_deg=70))
    b = evaluate(s, Params(tau=0.9, theta_deg=70))
    mt = s.motifs
    S = mt.n_star
    c = mt.star_c
    for off in (0, mt.off_x, mt.off_y):
        pa, pb = a.geometry.points[off : off + S], b.geometry.points[off : off + S]
        assert np.abs((pa - c) / 0.6 - (pb - c) / 0.9).max() < GEOM_TOL


def test_cyclic_polygons_are_drawn_only_for_kept_circles(design):
    mt = design.structure.motifs
    patch = design.structure.patch
    drawn_cyc = mt.drawn_polys[patch.kind[mt.drawn_polys] == CYCLIC]
    assert set(patch.vertex[drawn_cyc].tolist()) == set(np.flatnonzero(design.kept).tolist())


def test_the_reference_matcher_needs_a_one_to_one_match():
    """The harness itself: endpoint order is free, but a segment drawn twice in place of
    another one, or one moved, does not match."""
    s = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0], [2.0, 2.0, 3.0, 3.0]])
    assert match_segments(s, s[::-1, [2, 3, 0, 1]]) == 0.0
    assert match_segments(s, s[[0, 0, 2]]) == np.inf  # the second segment is missed
    assert match_segments(s[[0, 0, 2]], s) == np.inf
    moved = s.copy()
    moved[2, 0] += 1e-6
    assert 0.5e-6 < match_segments(s, moved) < MATCH_TOL + 2e-6
    assert match_segments(s, s[:2]) == np.inf
