"""Motifs on the sphere. The invariants are checked with vector geometry of
their own (determinants of unit vectors, great-circle sides), never with the code's charts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freeform.engine.complex.sphere import icosphere, sphere
from freeform.engine.design.planar import build_design
from freeform.engine.design.sphere import evaluate_sphere, sphere_design, sphere_structure
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.engine.pattern.sphere.motifs import GEODESIC_TOL, INSIDE_TOL, UNIT_TOL
from freeform.engine.tolerances import UPDATE_TOL

SPHERES = {
    "icosphere-1": lambda: icosphere(1),
    "sphere-150": lambda: sphere(150, seed=5),
}
# parameters where no filler falls back on these spheres (asserted below), then one where many do
PARAMS = [Params(), Params(tau=0.7, theta_deg=60.0), Params(tau=0.9, theta_deg=75.0)]
FALLBACK = Params(tau=0.6, theta_deg=85.0)


@pytest.fixture(scope="module", params=sorted(SPHERES))
def complex_(request):
    return SPHERES[request.param]()


@pytest.fixture(scope="module")
def designs(complex_):
    s = sphere_structure(complex_)
    return complex_, s, [evaluate_sphere(s, p.tau, p.theta) for p in PARAMS + [FALLBACK]]


def _det(a, b, c):
    return np.einsum("...i,...i", np.cross(a, b), c)


def test_every_point_is_a_unit_vector(designs):
    _, _, geos = designs
    for g in geos:
        assert np.abs(np.linalg.norm(g.points3, axis=1) - 1).max() < UNIT_TOL


def _midpoint_ids(s):
    mt = s.motifs
    S, Q = mt.n_star, mt.n_fill
    return lambda v: (v < S) | ((v >= 3 * S) & (v < 3 * S + Q))


def test_strands_run_along_one_great_circle_through_every_shared_midpoint(designs):
    _, s, geos = designs
    st = s.strands
    is_mid = _midpoint_ids(s)
    prev_i, mid_i, next_i = [], [], []
    for i in range(st.n_strands):
        ids = st.ids[st.ptr[i] : st.ptr[i + 1]]
        k = np.arange(len(ids))
        if not st.closed[i]:
            k = k[1:-1]
        mid = is_mid(ids[k])
        k = k[mid]
        prev_i.append(ids[(k - 1) % len(ids)])
        mid_i.append(ids[k])
        next_i.append(ids[(k + 1) % len(ids)])
    a, m, b = (np.concatenate(x) for x in (prev_i, mid_i, next_i))
    assert len(m) > 100
    for g in geos[:-1]:
        p = g.points3
        u, v = p[a] - p[m], p[b] - p[m]
        # the normalised det: the sine of the angle between (p_prev, m) and (m, p_next) planes
        det = _det(p[a], p[m], p[b]) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        assert np.abs(det).max() < GEODESIC_TOL
        # and the strand goes on through m, not back: p_prev and p_next on either side
        assert (np.einsum("ij,ij->i", u, v) < 0).all()


def test_motif_segments_lie_inside_their_spherical_polygons(designs):
    _, s, geos = designs
    p = s.patch
    seg_poly = s.motifs.seg_poly
    for prm, g in zip(PARAMS + [FALLBACK], geos, strict=True):
        inst = s.sphere_patch.points(prm.tau)
        ends = g.segments3
        mid = ends.sum(axis=1)
        mid /= np.linalg.norm(mid, axis=1)[:, None]
        worst = np.inf
        for n in np.unique(p.sizes[seg_poly]):
            pick = p.sizes[seg_poly] == n
            verts = inst[p.poly_ptr[seg_poly[pick]][:, None] + np.arange(n)]  # (K, n, 3)
            nxt = np.roll(verts, -1, axis=1)
            for q in (ends[pick, 0], ends[pick, 1], mid[pick]):
                # left of every edge's great circle, seen from outside (polygons are ccw)
                side = _det(verts, nxt, q[:, None, :]) / np.linalg.norm(nxt - verts, axis=2)
                worst = min(worst, side.min())
        assert worst > -INSIDE_TOL


def test_crossings_alternate_along_every_strand(designs):
    _, s, _ = designs
    st = s.strands
    assert st.conflicts == 0
    assert len(st.over) > 0
    # a crossing is one point of two strands, one over and one under
    ov = st.ids[st.ptr[st.over[:, 0]] + st.over[:, 1]]
    un = st.ids[st.ptr[st.under[:, 0]] + st.under[:, 1]]
    assert (ov == st.cross_id).all() and (un == st.cross_id).all()
    over = {(int(a), int(b)) for a, b in st.over}
    passes = sorted(over | {(int(a), int(b)) for a, b in st.under})
    for i in range(st.n_strands):
        mine = [k for t, k in passes if t == i]
        flags = [(i, k) in over for k in mine]
        if st.closed[i] and len(flags) % 2 == 0:
            flags.append(flags[0])
        assert all(x != y for x, y in zip(flags, flags[1:], strict=False))


def test_faces_tile_the_sphere(designs):
    _, s, geos = designs
    st = s.strands
    from freeform.engine.pattern.strands import _segments

    segs = _segments(s.motifs)
    used = np.unique(np.concatenate([segs.a, segs.b]))
    assert len(used) - len(segs.a) + st.n_faces == 2  # Euler: the arrangement is a sphere
    # every face is counter-clockwise seen from outside: its solid angle is positive and all of
    # them together cover the sphere once
    p = geos[0].points3
    total = 0.0
    for i in range(st.n_faces):
        q = p[st.face_ids[st.face_ptr[i] : st.face_ptr[i + 1]]]
        c = q.mean(axis=0)
        c /= np.linalg.norm(c)
        a, b = q, np.roll(q, -1, axis=0)
        # solid angle of the fan of triangles (c, a, b) (Van Oosterom and Strackee)
        num = _det(np.broadcast_to(c, a.shape), a, b)
        den = 1 + a @ c + b @ c + np.einsum("ij,ij->i", a, b)
        omega = 2 * np.arctan2(num, den).sum()
        assert omega > 0
        total += omega
    assert abs(total - 4 * np.pi) < 1e-9


@pytest.mark.parametrize("prm", PARAMS[1:])
def test_a_tau_theta_change_equals_a_fresh_build(complex_, prm):
    s = sphere_structure(complex_)  # reference (τ, θ) = Params()
    fresh = sphere_design(complex_, prm)
    moved = evaluate_sphere(s, prm.tau, prm.theta)
    assert np.abs(moved.points3 - fresh.points3).max() < UPDATE_TOL
    assert (moved.seg_index == fresh.geometry.seg_index).all()
    # the strands and faces do not depend on the reference (τ, θ) they were traced at
    a, b = s.strands, fresh.structure.strands
    for f in ("ids", "ptr", "over", "under", "face_ptr", "face_ids", "face_kind", "face_parity"):
        assert np.array_equal(getattr(a, f), getattr(b, f)), f
    # and through the model's frame path
    m = Model(complex_)
    live = m.live(m.params.with_(tau=prm.tau, theta_deg=prm.theta_deg))
    assert np.abs(live.points3 - fresh.points3).max() < UPDATE_TOL


def _kabsch_residual(a, b):
    """Smallest RMS |R a - b| over rotations R (det +1)."""
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt))
    r = u @ np.diag([1, 1, d]) @ vt
    return float(np.sqrt(((a @ r.T - b) ** 2).sum(axis=1).mean()))


def test_an_icosphere_design_has_icosahedral_symmetry():
    d = sphere_design(icosphere(1), Params(tau=0.7, theta_deg=65.0))
    s = d.structure
    mt = s.motifs
    S = mt.n_star
    deg = np.diff(s.sphere_patch.stand_in.topology.flower_ptr)
    five = np.flatnonzero(deg == 5)
    assert len(five) == 12
    rosettes = []
    for v in five:
        e = np.flatnonzero(mt.star_owner == v)  # in polygon order
        assert len(e) == 10
        rosettes.append(np.concatenate([d.points3[e], d.points3[S + e], d.points3[2 * S + e]]))
    ref = rosettes[0]
    for r in rosettes[1:]:
        # some rotation takes rosette 0 onto this one, star edge j to star edge j + shift
        best = min(
            _kabsch_residual(ref, np.concatenate([np.roll(q, -k, 0) for q in np.split(r, 3)]))
            for k in range(10)
        )
        assert best < 1e-9


def test_segment_counts_equal_the_planar_construction():
    sc = icosphere(2)
    d = sphere_design(sc)
    f = np.asarray(sc.faces)
    n_edges = 3 * len(f) // 2
    # a rosette of degree k: a 2k-gon, two segments per star edge; three pentagons per face,
    # two segments per filler edge
    assert len(d.geometry.seg_index) == 2 * (2 * 2 * n_edges) + 3 * len(f) * 10
    # the punctured disk drawn in the plane: its rosettes have the sphere's segment counts
    plane = build_design(sc.disk, Params(layers=1))
    ps, ss = plane.structure, d.structure
    for v in np.flatnonzero(ps.kept):
        g_plane = ps.patch.cyclic_of_vertex[v]
        g_sphere = ss.patch.cyclic_of_vertex[sc.keep[v]]
        assert (ps.motifs.seg_poly == g_plane).sum() == (ss.motifs.seg_poly == g_sphere).sum()


def test_fallbacks_are_counted_where_the_rays_miss(designs):
    _, s, geos = designs
    for g in geos[:-1]:
        assert g.broken_fillers == 0 and g.broken_stars == 0 and g.apex_ok.all()
    g = geos[-1]  # θ = 85°, τ = 0.6: many rays miss (as in the plane); the motif stays inside
    bad = np.unique(s.motifs.fill_local[~g.apex_ok])
    assert g.broken_fillers == len(bad) > 0


def test_the_bench_row_reports_a_sound_update():
    from freeform.bench.sphere_motifs import bench_sphere_motifs, format_sphere_motifs

    r = bench_sphere_motifs(quick=True)
    assert r["rosettes"] == 150 and r["update_ms"] > 0 and r["structure_s"] > 0
    assert r["broken_fillers"] == 0 and r["conflicts"] == 0
    assert "150 rosettes" in format_sphere_motifs(r)


def test_a_per_circle_tau_equal_everywhere_is_the_global_tau(designs):
    complex_, s, geos = designs
    field = np.full(complex_.n_vertices, PARAMS[1].tau)
    g = evaluate_sphere(s, field, PARAMS[1].theta)
    assert np.abs(g.points3 - geos[1].points3).max() < UPDATE_TOL
    # and one circle's τ moves only the motif points of that circle's star and its fillers
    field[0] = PARAMS[1].tau + 0.05
    moved = np.abs(evaluate_sphere(s, field, PARAMS[1].theta).points3 - geos[1].points3) > 1e-12
    mt = s.motifs
    star = np.flatnonzero(mt.star_owner == 0)
    assert moved[star].any(axis=1).all()  # its star midpoints moved
    assert moved.any(axis=1).sum() < 0.2 * len(moved)


def _tangent(m, p):
    """Unit tangent at m of the geodesic toward p (numpy only)."""
    t = p - np.einsum("ij,ij->i", p, m)[:, None] * m
    return t / np.linalg.norm(t, axis=1)[:, None]


def _angle_between(u, v):
    return np.arccos(np.clip(np.einsum("ij,ij->i", u, v), -1, 1))


@pytest.mark.parametrize("theta_deg", [60.0, 72.0, 80.0])
def test_stars_of_regular_polygons_meet_their_edges_at_theta_on_the_sphere(theta_deg):
    # the icosahedron's 12 equal circles: every cyclic polygon is a regular spherical decagon,
    # where the star's inner circle is exact: each star segment leaves its edge midpoint at θ
    prm = Params(tau=0.8, theta_deg=theta_deg)
    d = sphere_design(icosphere(0), prm)
    s = d.structure
    mt = s.motifs
    inst = s.sphere_patch.points(prm.tau)
    S = mt.n_star
    e = np.arange(S)
    nxt = mt.s_next
    m_next = d.points3[nxt]  # the segment x_e → m_next(e) leaves m_next toward edge e
    x = d.points3[S + e]
    start = inst[mt.star_edge[nxt]]  # the start of edge next(e): the corner shared with e
    ang = _angle_between(_tangent(m_next, x), _tangent(m_next, start))
    assert np.abs(ang - prm.theta).max() < 1e-9


def test_filler_rays_leave_their_edges_at_theta_on_the_sphere(designs):
    _, s, geos = designs
    mt, p = s.motifs, s.patch
    S, Q = mt.n_star, mt.n_fill
    for prm, g in zip(PARAMS, geos, strict=False):
        inst = s.sphere_patch.points(prm.tau)
        own = (mt.fill_twin_star < 0) & g.apex_ok  # rays at θ (no star across), not fallen back
        e = np.flatnonzero(own)
        m = g.points3[3 * S + e]
        apex = g.points3[3 * S + Q + e]  # m_e → apex_e leans toward the end of edge e
        end = inst[p.nxt[mt.fill_edge[e]]]
        ang = _angle_between(_tangent(m, apex), _tangent(m, end))
        assert len(e) > 100 and np.abs(ang - prm.theta).max() < 1e-9
        # and m_e → apex of the edge before leans toward the start of edge e at θ
        e = np.flatnonzero((mt.fill_twin_star < 0) & g.apex_ok[mt.f_prev])
        m = g.points3[3 * S + e]
        apex = g.points3[3 * S + Q + mt.f_prev[e]]
        start = inst[mt.fill_edge[e]]
        ang = _angle_between(_tangent(m, apex), _tangent(m, start))
        assert np.abs(ang - prm.theta).max() < 1e-9


@pytest.mark.parametrize("n, seed", [(4, 1), (6, 2), (9, 3), (23, 4), (61, 5)])
def test_small_and_odd_spheres_keep_the_invariants(n, seed):
    d = sphere_design(sphere(n, seed=seed), Params(tau=0.75, theta_deg=66.0))
    s, g = d.structure, d.geometry
    assert np.abs(np.linalg.norm(g.points3, axis=1) - 1).max() < UNIT_TOL
    assert s.strands.conflicts == 0 and g.broken_stars == 0 and g.broken_fillers == 0
    st = s.strands
    is_mid = _midpoint_ids(s)
    for i in range(st.n_strands):
        ids = st.ids[st.ptr[i] : st.ptr[i + 1]]
        k = np.flatnonzero(is_mid(ids))
        k = k if st.closed[i] else k[(k > 0) & (k < len(ids) - 1)]
        a, m, b = (g.points3[ids[(k + o) % len(ids)]] for o in (-1, 0, 1))
        if len(k):  # with no fallback every strand is straight at every midpoint
            den = np.linalg.norm(a - m, axis=1) * np.linalg.norm(b - m, axis=1)
            assert np.abs(_det(a, m, b) / den).max() < GEODESIC_TOL


def test_the_model_builds_and_moves_a_design_on_the_sphere():
    sc = icosphere(1)
    m = Model(sc)
    structure = m.structure
    d = m.set(tau=0.7, theta_deg=60.0)
    assert m.structure is structure  # τ and θ never rebuild the structure
    fresh = sphere_design(sc, Params(tau=0.7, theta_deg=60.0))
    assert np.abs(d.points3 - fresh.points3).max() < UPDATE_TOL
    assert m.wanted() is None  # nothing in the background on a sphere (no X/PIC, no auto τ)
    other = m.rebuilt(m.params.with_(theta_deg=65.0))
    assert other is not m and other.packing is m.packing
    assert np.abs(other.design.points3 - m.design.points3).max() > 1e-3
    assert m.params.theta_deg == 60.0  # rebuilt leaves the model it was called on alone


@given(
    # from 8: the 4 points of sphere(4, seed=219) leave the origin outside their hull, and the
    # generator (orienting faces by det(a, b, c)) refuses its own complex
    n=st.integers(8, 60),
    seed=st.integers(0, 1000),
    tau=st.floats(0.6, 0.95, exclude_max=True),  # τ's range is open
    theta_deg=st.floats(55.0, 82.0),
)
@settings(max_examples=15, deadline=None)
def test_any_sphere_at_any_parameters_keeps_the_combinatorial_invariants(n, seed, tau, theta_deg):
    from freeform.engine.pattern.strands import _segments

    d = sphere_design(sphere(n, seed=seed), Params(tau=tau, theta_deg=theta_deg))
    s, g = d.structure, d.geometry
    assert np.isfinite(g.points3).all()
    assert np.abs(np.linalg.norm(g.points3, axis=1) - 1).max() < UNIT_TOL
    assert s.strands.conflicts == 0
    segs = _segments(s.motifs)
    used = np.unique(np.concatenate([segs.a, segs.b]))
    assert len(used) - len(segs.a) + s.strands.n_faces == 2
    assert g.broken_fillers == len(np.unique(s.motifs.fill_local[~g.apex_ok]))
