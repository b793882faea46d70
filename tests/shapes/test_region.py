"""Shaped regions: the invariants on the whole pipeline.

Every kept circle lies inside the region and outside its holes; with the ``shape`` boundary the
packing's boundary follows the outline (Hausdorff distance after a similarity fit ≤ 3 % of the
region's diameter); a convex region is ≥ 75 % covered; centrepieces have their exact orders
within one spacing of the request. The checks here are written independently of the code under
test (shapely disks and buffers, a least-squares fit of their own).
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, Point, Polygon
from shapes_helpers import SHAPES, circle

from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.shapes.centres import Centre
from freeform.shapes.design import pack_boundary, region_keep
from freeform.shapes.fill import spacing_field
from freeform.shapes.region import make_region
from freeform.shapes.triangulate import region_complex

#: the packed boundary stays within this fraction of the region's diameter
HAUSDORFF_FRACTION = 0.03
#: a convex region is at least this much covered by the design
MIN_COVER = 0.75


def _design(rings, points=700, centres=(), boundary="shape", seed=1):
    reg = make_region(rings, "test")
    field = spacing_field(reg, points=points)
    cx = region_complex(reg, field, list(centres), seed=seed)
    pk = pack_boundary(cx, boundary)
    cx = region_keep(cx, pk, reg)
    d = evaluate(build_structure(cx, packing=pk), Params())
    return reg, field, d


@pytest.fixture(scope="module", params=sorted(SHAPES))
def shaped(request):
    return request.param, *_design(SHAPES[request.param])


def _fit(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a (n, 2) moved onto b by the least-squares similarity (solved as a linear system)."""
    n = len(a)
    m = np.zeros((2 * n, 4))
    m[0::2] = np.stack([a[:, 0], -a[:, 1], np.ones(n), np.zeros(n)], 1)
    m[1::2] = np.stack([a[:, 1], a[:, 0], np.zeros(n), np.ones(n)], 1)
    p, q, tx, ty = np.linalg.lstsq(m, b.ravel(), rcond=None)[0]
    return np.stack([p * a[:, 0] - q * a[:, 1] + tx, q * a[:, 0] + p * a[:, 1] + ty], 1)


def test_the_packed_boundary_follows_the_outline(shaped):
    name, reg, _, d = shaped
    cx, pk = d.structure.complex, d.structure.packing
    b = cx.topology.boundary_cycle
    moved = _fit(pk.centers[b], cx.vertices[b])
    packed = LineString(np.vstack([moved, moved[:1]]))
    outline = LineString(np.vstack([reg.outer, reg.outer[:1]]))
    diam = max(np.linalg.norm(reg.outer[:, None] - reg.outer[None], axis=2).ravel())
    h = shapely.hausdorff_distance(packed, outline, densify=0.02)
    assert h <= HAUSDORFF_FRACTION * diam, f"{name}: Hausdorff {h / diam:.3%} of the diameter"


def test_the_formula_boundary_does_not_keep_the_l():
    """Control: the paper's boundary rule packs a blob, so the test above can fail."""
    reg, _, d = _design(SHAPES["L"], points=500, boundary="formula")
    cx, pk = d.structure.complex, d.structure.packing
    b = cx.topology.boundary_cycle
    moved = _fit(pk.centers[b], cx.vertices[b])
    h = shapely.hausdorff_distance(
        LineString(np.vstack([moved, moved[:1]])),
        LineString(np.vstack([reg.outer, reg.outer[:1]])),
        densify=0.02,
    )
    diam = max(np.linalg.norm(reg.outer[:, None] - reg.outer[None], axis=2).ravel())
    assert h > HAUSDORFF_FRACTION * diam


def test_every_kept_circle_is_inside_the_region_and_outside_its_holes(shaped):
    name, reg, _, d = shaped
    poly = Polygon(reg.outer, list(reg.holes))
    pk = d.structure.packing
    kept = np.flatnonzero(d.kept)
    assert len(kept) > 50
    for v in kept:
        disk = Point(*pk.centers[v]).buffer(pk.radii[v] * (1 - 1e-6), quad_segs=16)
        assert poly.contains(disk), f"{name}: kept circle {v} leaves the region"
    for hole in reg.holes:
        hp = Polygon(hole)
        reach = [Point(*pk.centers[v]).distance(hp) - pk.radii[v] for v in kept]
        assert min(reach) >= -1e-9 * pk.radii.max()


def test_the_hole_is_filled_in_the_complex_and_left_out_of_the_design():
    reg, _, d = _design(SHAPES["annulus"])
    cx = d.structure.complex
    inside_hole = shapely.contains_xy(Polygon(reg.holes[0]), cx.vertices[:, 0], cx.vertices[:, 1])
    assert inside_hole.sum() > 5  # the hole was filled with points
    assert not d.kept[inside_hole].any()
    assert len(cx.topology.boundary_cycle) > 0  # and the complex is one disk (make_complex)


def test_a_convex_region_is_mostly_covered():
    reg, _, d = _design([circle(1.0)], points=600)
    cover = shapely.union_all([Polygon(p["points"]) for p in d.polygons()])
    frac = cover.intersection(reg.polygon).area / reg.area
    assert frac >= MIN_COVER, f"covered {frac:.1%}"


@pytest.mark.parametrize("order", [5, 7, 9, 11, 15, 21, 8, 12, 16, 24, 48])
def test_a_centrepiece_has_its_order_near_its_point(order):
    rings = [circle(1.0)]
    c = Centre(0.1, -0.05, order)
    reg, field, d = _design(rings, points=600, centres=[c])
    _check_centres(d, [c], field.base)


def _check_centres(d, centres, spacing):
    """A rosette of each requested order lies within one spacing of its point, and it is the
    centrepiece's own vertex (the one drawn exactly at the point)."""
    rs = d.rosettes()
    xy = np.array([r["center"] for r in rs])
    drawn = d.structure.complex.vertices
    for c in centres:
        dist = np.hypot(xy[:, 0] - c.x, xy[:, 1] - c.y)
        near = [r for r, t in zip(rs, dist, strict=True) if t <= spacing]
        ours = [r for r in near if np.hypot(*(drawn[r["vertex"]] - [c.x, c.y])) < 1e-12]
        assert len(ours) == 1, f"{c}: its vertex has no rosette within one spacing"
        assert ours[0]["order"] == c.order, f"{c}: order {ours[0]['order']}"


def test_several_centrepieces_in_a_shaped_region():
    cs = [Centre(0.45, 0.45, 16), Centre(1.5, 0.5, 9), Centre(0.5, 1.5, 12)]
    reg, field, d = _design(SHAPES["L"], points=1500, centres=cs)
    _check_centres(d, cs, field.base)


def test_a_design_is_made_from_the_same_seed_the_same_way():
    a = _design(SHAPES["L"], points=300, seed=4)[2]
    b = _design(SHAPES["L"], points=300, seed=4)[2]
    assert np.array_equal(a.segments, b.segments)


def test_about_the_requested_number_of_points():
    reg = make_region(SHAPES["star"], "star")
    cx = region_complex(reg, spacing_field(reg, points=800))
    assert 0.8 * 800 <= cx.n_vertices <= 1.25 * 800


def test_a_density_image_makes_dark_parts_finer():
    grey = np.ones((4, 8))
    grey[:, :4] = 0.0  # left half dark
    reg = make_region([[[0, 0], [2, 0], [2, 1], [0, 1]]], "box")
    field = spacing_field(reg, points=1200, grey=grey, grade=3.0)
    cx = region_complex(reg, field)
    from scipy.spatial import cKDTree

    v = cx.vertices
    dist = cKDTree(v).query(v, k=2)[0][:, 1]
    left = (v[:, 0] < 0.8) & (v[:, 1] > 0.2) & (v[:, 1] < 0.8)
    right = (v[:, 0] > 1.2) & (v[:, 1] > 0.2) & (v[:, 1] < 0.8)
    assert np.median(dist[right]) > 2.2 * np.median(dist[left])
