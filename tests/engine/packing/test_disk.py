"""The maximal packing in the unit disk: invariants checked from the Euclidean
circles of the Poincaré disk, with formulas of their own (hyperbolic radii from the Euclidean
circles, angles by the hyperbolic law of cosines), not the solver's."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex import generators
from freeform.engine.complex.torus import torus_hex
from freeform.engine.complex.triangulation import make_complex
from freeform.engine.errors import PackingError, ParameterError
from freeform.engine.model import Model, design_for
from freeform.engine.packing.disk import mobius_circle, pack_disk
from freeform.engine.params import Params
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL

from helpers import point_in_polygon, seg_cross, wheel

TWO_PI = 2 * np.pi


def _ear_complex():
    """A hexagonal wheel with an extra triangle on one rim edge: vertex 7 is an ear (a boundary
    vertex with no interior neighbour)."""
    ang = 2 * np.pi * np.arange(6) / 6
    v = [[0.0, 0.0]] + [[np.cos(a), np.sin(a)] for a in ang] + [[1.2, 0.7]]
    faces = [[0, 1 + i, 1 + (i + 1) % 6] for i in range(6)] + [[1, 7, 2]]
    return make_complex(faces, v)


def _polygon(n: int):
    """A convex n-gon triangulated as a fan from vertex 0: every vertex on the boundary."""
    ang = 2 * np.pi * np.arange(n) / n
    return make_complex(
        [[0, i, i + 1] for i in range(1, n - 1)], np.stack([np.cos(ang), np.sin(ang)], 1)
    )


COMPLEXES = {
    "fan-7": lambda: _polygon(7),
    "delaunay-150": lambda: generators.delaunay(150, seed=3),
    "delaunay-700": lambda: generators.delaunay(700, seed=5, sampler="uniform"),
    "hex-7x5": lambda: generators.hex_lattice((7, 5)),
    "square-6x6": lambda: generators.square_lattice((6, 6)),
    "ear": _ear_complex,
}


@pytest.fixture(scope="module", params=sorted(COMPLEXES))
def packed(request):
    cx = COMPLEXES[request.param]()
    return cx, pack_disk(cx)


def _hyperbolic_radius(c: np.ndarray, r: np.ndarray) -> np.ndarray:
    """h of Euclidean circles of the disk: along the ray through the centre the circle spans
    p = |c| − r … q = |c| + r, and h = atanh(q) − atanh(p), i.e. tanh h = 2r / (1 − |c|² + r²).
    Infinite (a horocycle) where that is 1."""
    t = 2 * r / (1 - np.abs(c) ** 2 + r * r)
    return np.where(t >= 1 - 1e-12, np.inf, np.arctanh(np.minimum(t, 1 - 1e-12)))


def _corner_angle(hi, hj, hk):
    """Hyperbolic angle at i of the triangle with sides hi+hj, hi+hk, hj+hk (law of cosines),
    with its limits when j and/or k is a horocycle (h = ∞)."""
    ij, ik = np.isinf(hj), np.isinf(hk)
    if ij and ik:
        return np.arccos(1 - 2 * np.exp(-2 * hi))
    if ij or ik:
        h = hk if ij else hj  # the finite neighbour
        return np.arccos((np.cosh(hi + h) - np.exp(h - hi)) / np.sinh(hi + h))
    b, c, a = hi + hj, hi + hk, hj + hk
    return np.arccos((np.cosh(b) * np.cosh(c) - np.cosh(a)) / (np.sinh(b) * np.sinh(c)))


def test_mobius_circle_maps_every_point_of_a_circle_onto_the_image():
    rng = np.random.default_rng(4)
    for _ in range(20):
        a = 0.9 * rng.random() * np.exp(2j * np.pi * rng.random())
        c = 0.5 * rng.random() * np.exp(2j * np.pi * rng.random())
        r = 0.4 * rng.random()
        z = c + r * np.exp(1j * np.linspace(0, TWO_PI, 9))
        w = (z + a) / (1 + np.conj(a) * z)
        cc, rr = mobius_circle(a, c, r)
        assert np.abs(np.abs(w - cc) - rr).max() < 1e-14


def test_boundary_circles_are_horocycles(packed):
    cx, pk = packed
    b = cx.topology.boundary
    assert np.abs(np.abs(pk.z[b]) + pk.radii[b] - 1).max() < TANGENCY_TOL


def test_all_circles_lie_inside_the_unit_disk(packed):
    cx, pk = packed
    assert (np.abs(pk.z) + pk.radii).max() <= 1 + 1e-12
    assert (pk.radii > 0).all()


def test_adjacent_disk_model_circles_are_tangent(packed):
    cx, pk = packed
    i, j = cx.topology.edges.T
    s = pk.radii[i] + pk.radii[j]
    assert (np.abs(np.abs(pk.z[i] - pk.z[j]) - s) / s).max() < TANGENCY_TOL


def test_no_two_circles_overlap(packed):
    cx, pk = packed
    z, r = pk.z, pk.radii
    gap = np.abs(z[:, None] - z[None, :]) - (r[:, None] + r[None, :])
    np.fill_diagonal(gap, np.inf)
    scale = np.minimum(r[:, None], r[None, :])
    assert (gap / scale).min() > -TANGENCY_TOL


def test_hyperbolic_angle_sums_are_two_pi(packed):
    cx, pk = packed
    topo = cx.topology
    h = _hyperbolic_radius(pk.z, pk.radii)
    assert np.isinf(h[topo.boundary]).all() and np.isfinite(h[topo.interior]).all()
    sums = np.zeros(topo.n_vertices)
    for f in topo.faces:
        for s in range(3):
            i, j, k = f[s], f[(s + 1) % 3], f[(s + 2) % 3]
            if np.isfinite(h[i]):
                sums[i] += _corner_angle(h[i], h[j], h[k])
    worst = np.abs(sums - TWO_PI)[topo.interior].max(initial=0)
    assert worst < ANGLE_SUM_TOL
    assert pk.angle_error < ANGLE_SUM_TOL


def test_the_most_interior_circle_is_centred(packed):
    cx, pk = packed
    topo = cx.topology
    if topo.interior.any():
        assert abs(pk.z[int(np.argmax(topo.depth))]) < 1e-12
    else:  # all horocycles: the first face's three sit symmetrically about the origin
        f = topo.faces[0]
        assert abs(pk.z[f].sum()) < 1e-12 and np.ptp(pk.radii[f]) < 1e-12


def test_circles_shrink_toward_the_rim():
    cx = generators.delaunay(400, seed=2)
    pk = pack_disk(cx)
    d = cx.topology.depth
    # (a Delaunay complex is nearly Euclidean inside, so the effect is strongest at the rim)
    deep, rim = pk.radii[d >= d.max() - 1].mean(), pk.radii[d == 0].mean()
    assert rim < 0.8 * deep


def test_a_disk_design_builds_and_its_segments_stay_inside_their_polygons():
    # the plane's construction in the circles' Euclidean images (the hyperbolic one:
    # tests/engine/pattern/test_hyperbolic.py)
    cx = generators.delaunay(250, seed=7)
    design = design_for(cx, Params(geometry="disk-euclidean", layers=1))
    assert design.structure.packing.geometry == "disk"
    mt, patch = design.structure.motifs, design.structure.patch
    pts = patch.points(design.params.tau)
    seg = design.segments
    assert len(seg)
    p0, p1 = seg[:, 0] + 1j * seg[:, 1], seg[:, 2] + 1j * seg[:, 3]
    for g in np.unique(mt.seg_poly):
        poly = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        size = np.abs(poly - poly.mean()).max()
        for i in np.flatnonzero(mt.seg_poly == g):
            assert point_in_polygon((p0[i] + p1[i]) / 2, poly)
            assert not seg_cross(p0[i], p1[i], poly, np.roll(poly, -1), eps=1e-12 * size**2).any()


def test_changing_the_geometry_repacks():
    m = Model(generators.delaunay(120, seed=1))
    assert m.packing.geometry == "plane"
    m.set(geometry="disk")
    assert m.packing.geometry == "disk"
    b = m.complex.topology.boundary
    assert np.abs(np.abs(m.packing.z[b]) + m.packing.radii[b] - 1).max() < TANGENCY_TOL


@pytest.mark.parametrize(
    "cx, solver, words",
    [
        (lambda: torus_hex((6, 6)), "newton", "torus"),
        (lambda: generators.delaunay(60), "cs", "newton only"),
    ],
)
def test_what_the_disk_cannot_pack_is_refused_in_one_line(cx, solver, words):
    with pytest.raises(PackingError, match=words) as e:
        pack_disk(cx(), solver)
    assert "\n" not in str(e.value)


def test_the_design_file_keeps_the_disk_packings_invariants_and_its_geometry(tmp_path):
    import json

    from freeform.engine.io.encode import encode, params_from_dict, read_file

    cx = generators.delaunay(500, seed=11)
    path = tmp_path / "disk.json"
    path.write_bytes(encode(design_for(cx, Params(geometry="disk")), with_geometry=True))
    data = json.loads(path.read_text())
    assert data["geometry"] == "disk"
    back, params = read_file(str(path))
    assert params_from_dict(params).geometry == "disk"
    c = np.array(data["packing"]["centers"])
    z, r = c[:, 0] + 1j * c[:, 1], np.array(data["packing"]["radii"])
    b = back.topology.boundary
    assert np.abs(np.abs(z[b]) + r[b] - 1).max() < TANGENCY_TOL
    i, j = back.topology.edges.T
    s = r[i] + r[j]
    assert (np.abs(np.abs(z[i] - z[j]) - s) / s).max() < TANGENCY_TOL


@pytest.mark.parametrize("rings", [1, 2, 4])
def test_the_heptagonal_complex_has_degree_seven_everywhere_inside(rings):
    from freeform.engine.complex.hyperbolic import hyperbolic_triangulation

    topo = hyperbolic_triangulation(rings).topology
    assert (topo.degree[topo.interior] == 7).all()
    # the centre is the one vertex at depth `rings`; each ring is one step further out
    assert topo.depth.max() == rings and (topo.depth == rings).sum() == 1


def test_heptagonal_rosettes_shrink_ring_by_ring_toward_the_rim():
    from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
    from freeform.sources import Source, load

    cx, _ = load(Source(complex="heptagonal", rings=5))
    pk = pack_disk(cx)
    d = cx.topology.depth
    means = [pk.radii[d == k].mean() for k in range(d.max(), -1, -1)]  # centre outward
    assert all(b < 0.6 * a for a, b in zip(means[1:], means[2:], strict=False))
    design = design_for(cx, Params(geometry="disk", layers=1))
    orders = {r["order"] for r in design.rosettes()}
    assert orders == {14}
    with pytest.raises(ParameterError, match="--rings must be between 1 and") as e:
        hyperbolic_triangulation(0)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize("k", [3, 4, 5, 6, 8, 11])
def test_a_wheel_packs_into_its_exact_symmetric_maximal_packing(k):
    """k horocycles around a centred circle: adjacent horocycles of radius r centred at
    (1 − r)·e^(iφ) touch when 2(1 − r) sin(π/k) = 2r, so r = sin(π/k) / (1 + sin(π/k)), and
    the centre circle touching them all has radius 1 − 2r."""
    pk = pack_disk(wheel(k))
    s = np.sin(np.pi / k)
    r = s / (1 + s)
    assert abs(pk.radii[0] - (1 - 2 * r)) < 1e-12 and abs(pk.z[0]) < 1e-12
    assert np.abs(pk.radii[1:] - r).max() < 1e-12


def test_the_hyperbolic_radii_do_not_depend_on_which_circle_is_centred():
    """The maximal packing is unique up to the disk's Möbius maps, which keep hyperbolic radii:
    laid out from another root, every circle has the same hyperbolic radius."""
    from freeform.engine.packing.disk import layout_disk, solve_x

    cx = generators.delaunay(200, seed=8)
    topo = cx.topology
    x, _ = solve_x(topo)
    inner = np.flatnonzero(topo.interior)
    hs = []
    for root in (int(np.argmax(topo.depth)), int(inner[0]), int(inner[-1])):
        z, r = layout_disk(topo, x, root=root)
        assert abs(z[root]) < 1e-12
        hs.append(_hyperbolic_radius(z, r)[inner])
    assert np.abs(hs[1] - hs[0]).max() < 1e-9 and np.abs(hs[2] - hs[0]).max() < 1e-9


def test_a_file_with_an_unknown_geometry_is_refused_naming_the_key(tmp_path):
    import json

    from freeform.engine.errors import DesignFileError
    from freeform.engine.io.encode import read_file

    path = tmp_path / "g.json"
    faces = generators.delaunay(30).faces.tolist()
    path.write_text(json.dumps({"geometry": "saddle", "complex": {"faces": faces}}))
    with pytest.raises(DesignFileError, match="g.json: geometry must be one of plane, disk"):
        read_file(str(path))
