"""Reading regions and points: what is accepted, and one clear line
naming the problem for what is not."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shapes_helpers import circle

from freeform.engine.errors import FreeformError
from freeform.shapes.centres import Centre, odd_plan, parse_centre
from freeform.shapes.fill import spacing_field
from freeform.shapes.region import RegionError, inradius, make_region, read_region
from freeform.shapes.triangulate import place_centres, points_complex, region_complex

SQUARE = [[0, 0], [4, 0], [4, 4], [0, 4]]


def _svg(tmp_path, body: str, name="r.svg"):
    p = tmp_path / name
    p.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100" '
        f'viewBox="0 0 100 100">{body}</svg>'
    )
    return p


# ---------------------------------------------------------------- JSON


def test_a_json_region_reads_its_outer_ring_and_holes(tmp_path):
    p = tmp_path / "r.json"
    hole = [[1, 1], [1, 2], [2, 2], [2, 1]]
    p.write_text(json.dumps({"region": [SQUARE, hole]}))
    r = read_region(p)
    assert r.area == pytest.approx(16 - 1)
    assert len(r.holes) == 1
    # counter-clockwise outer ring, clockwise holes, whatever order they were written in
    signed = lambda a: 0.5 * np.sum(a[:, 0] * np.roll(a[:, 1], -1) - np.roll(a[:, 0], -1) * a[:, 1])  # noqa: E731
    assert signed(r.outer) > 0 and signed(r.holes[0]) < 0


@pytest.mark.parametrize(
    ("rings", "words"),
    [
        ([[[0, 0], [1, 0], [2, 0]]], "zero area"),
        ([[[0, 0], [2, 2], [2, 0], [0, 2]]], "crosses itself near (1, 1)"),
        ([[[0, 0], [1, 0]]], "has 2 distinct points"),
        ([SQUARE, [[5, 5], [6, 5], [6, 6]]], "hole lies outside the outer ring"),
        ([SQUARE, [[3, 3], [5, 3], [5, 5], [3, 5]]], "two rings cross or touch"),
        ([[[0, 0], [1, "a"], [1, 1]]], "pairs of numbers"),
        ([[[0, 0], [1, float("nan")], [1, 1]]], "point 1 is not finite"),
    ],
)
def test_a_bad_region_is_named(rings, words):
    with pytest.raises(RegionError) as e:
        make_region(rings, "bad.json")
    msg = str(e.value)
    assert msg.startswith("bad.json: ") and words in msg and "\n" not in msg


def test_a_json_file_without_a_region_key_is_named(tmp_path):
    p = tmp_path / "x.json"
    p.write_text('{"vertices": []}')
    with pytest.raises(RegionError, match=r'x.json: expected an object \{"region"'):
        read_region(p)


# ---------------------------------------------------------------- SVG


def test_svg_transforms_and_evenodd_holes(tmp_path):
    p = _svg(
        tmp_path,
        '<g transform="translate(10,0) scale(2)"><path fill-rule="evenodd" '
        'd="M0 0 L40 0 L40 40 L0 40 Z M10 10 L30 10 L30 30 L10 30 Z"/></g>',
    )
    r = read_region(p)
    assert r.area == pytest.approx(80 * 80 - 40 * 40)
    assert len(r.holes) == 1
    x0, y0, x1, y1 = r.polygon.bounds
    assert (x0, x1) == pytest.approx((10, 90)) and (y0, y1) == pytest.approx((-80, 0))  # y up


def test_svg_nonzero_fills_a_same_direction_inner_path(tmp_path):
    """Under nonzero an inner subpath drawn the same way round is no hole; reversed, it is."""
    same = "M0 0 L40 0 L40 40 L0 40 Z M10 10 L30 10 L30 30 L10 30 Z"
    rev = "M0 0 L40 0 L40 40 L0 40 Z M10 10 L10 30 L30 30 L30 10 Z"
    assert read_region(_svg(tmp_path, f'<path d="{same}"/>', "a.svg")).area == pytest.approx(1600)
    assert read_region(_svg(tmp_path, f'<path d="{rev}"/>', "b.svg")).area == pytest.approx(1200)


def test_a_hand_drawn_outline_that_nearly_meets_its_start_is_closed(tmp_path):
    r = read_region(_svg(tmp_path, '<path d="M 10 10 L 90 10 L 90 90 L 10 90 L 10.5 10.6"/>'))
    assert r.area == pytest.approx(80 * 80, rel=0.01)


def test_svg_curves_are_flattened_closely(tmp_path):
    r = read_region(_svg(tmp_path, '<circle cx="50" cy="50" r="40"/>'))
    assert r.area == pytest.approx(np.pi * 40**2, rel=1e-3)


@pytest.mark.parametrize(
    ("body", "words"),
    [
        ('<path id="wave" d="M0 0 L50 50 L90 10"/>', "path 'wave', subpath 0, is open"),
        ('<path d="M0 0 L40 40 L40 0 L0 40 Z"/>', "crosses itself near (20, 20)"),
        ('<text x="10" y="10">Hi</text>', "convert text to paths first"),
        (
            '<rect x="0" y="0" width="10" height="10"/><rect x="50" y="50" width="9" height="9"/>',
            "fill 2 separate pieces",
        ),
        ("", "no closed path"),
    ],
)
def test_a_bad_svg_is_named(tmp_path, body, words):
    p = _svg(tmp_path, body)
    with pytest.raises(RegionError) as e:
        read_region(p)
    assert str(e.value).startswith(f"{p}: ") and words in str(e.value)


def test_a_missing_or_unknown_file_is_named(tmp_path):
    with pytest.raises(RegionError, match="no such region file"):
        read_region(tmp_path / "nope.svg")
    (tmp_path / "r.txt").write_text("x")
    with pytest.raises(RegionError, match="must be .svg or .json"):
        read_region(tmp_path / "r.txt")


# ---------------------------------------------------------------- sizes and centres


def test_a_region_too_small_for_one_rosette_is_refused():
    r = make_region([SQUARE], "tiny.json")
    with pytest.raises(RegionError, match="too small for one rosette"):
        region_complex(r, spacing_field(r, spacing=3.0))


def test_the_inscribed_radius():
    assert inradius(make_region([SQUARE])) == pytest.approx(2.0, rel=1e-2)


@pytest.mark.parametrize(
    ("centre", "words"),
    [
        (Centre(9, 9, 16), "lies outside the region"),
        (Centre(0, 0, 16), "lies in a hole of the region"),
        (Centre(1.9, 0, 16), "too close to the region's edge"),
    ],
)
def test_a_bad_centre_is_named(centre, words):
    r = make_region([circle(2.0), circle(0.5)[::-1]], "ring.json")
    with pytest.raises(RegionError, match=words):
        place_centres(r, [centre], spacing_field(r, spacing=0.1), "ring.json")


def test_overlapping_centres_are_refused():
    r = make_region([circle(2.0)], "disk.json")
    with pytest.raises(RegionError, match="overlaps --centre 0,0:16"):
        place_centres(r, [Centre(0, 0, 16), Centre(0.2, 0, 9)], spacing_field(r, spacing=0.1), "")


@pytest.mark.parametrize("text", ["1,2", "a,b:8", "1,2:6", "1,2:50", "1,2:47"])
def test_a_bad_centre_request_is_named(text):
    with pytest.raises(RegionError, match="--centre"):
        parse_centre(text)


@pytest.mark.parametrize("order", range(5, 46, 2))
def test_every_odd_order_has_a_bowtie_plan(order):
    k, gaps = odd_plan(order)
    assert k % 2 == 1 and 3 * k + 2 * int(gaps.sum()) == order


# ---------------------------------------------------------------- points in


def test_points_are_triangulated_by_delaunay():
    rng = np.random.default_rng(3)
    p = rng.random((200, 2))
    cx = points_complex(p, source="pts.csv")
    assert cx.n_vertices == 200
    q = cx.vertices[cx.topology.faces]
    # empty circumcircles: no point strictly inside any face's circumcircle
    a, b, c = q[:, 0], q[:, 1], q[:, 2]
    d = 2 * (
        a[:, 0] * (b[:, 1] - c[:, 1])
        + b[:, 0] * (c[:, 1] - a[:, 1])
        + c[:, 0] * (a[:, 1] - b[:, 1])
    )
    sq = lambda v: (v**2).sum(1)  # noqa: E731
    ux = (
        sq(a) * (b[:, 1] - c[:, 1]) + sq(b) * (c[:, 1] - a[:, 1]) + sq(c) * (a[:, 1] - b[:, 1])
    ) / d
    uy = (
        sq(a) * (c[:, 0] - b[:, 0]) + sq(b) * (a[:, 0] - c[:, 0]) + sq(c) * (b[:, 0] - a[:, 0])
    ) / d
    rr = (a[:, 0] - ux) ** 2 + (a[:, 1] - uy) ** 2
    dist = (p[None, :, 0] - ux[:, None]) ** 2 + (p[None, :, 1] - uy[:, None]) ** 2
    assert (dist >= rr[:, None] * (1 - 1e-9)).all()


@pytest.mark.parametrize(
    ("pts", "words"),
    [
        ([[0, 0], [1, 0]], "2 points; a triangulation needs at least 3"),
        ([[0, 0], [1, 0], [0, 1], [1, 0]], "point 3 is on top of point 1"),
        ([[0, 0], [1, 1], [2, 2], [3, 3]], "all points lie on one line"),
        ([[0, 0], [1, 0], [0, float("inf")]], "point 2 is not finite"),
    ],
)
def test_bad_points_are_named(pts, words):
    with pytest.raises(FreeformError, match=words):
        points_complex(np.array(pts, float), source="pts.csv")


def test_a_jagged_outline_keeps_only_corners_a_step_apart():
    from freeform.shapes.fill import OUTLINE_STEP, outline_points

    t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
    r = 1 + 0.002 * (np.arange(2000) % 2)  # a jag at every point, far finer than the spacing
    ring = np.stack([r * np.cos(t), r * np.sin(t)], 1)
    reg = make_region([ring])
    field = spacing_field(reg, spacing=0.1)
    p = outline_points(reg.outer, field)
    gaps = np.linalg.norm(np.diff(np.vstack([p, p[:1]]), axis=0), axis=1)
    assert gaps.min() >= 0.5 * OUTLINE_STEP * 0.1
    want = 2 * np.pi / (OUTLINE_STEP * 0.1)
    assert 0.8 * want <= len(p) <= 1.25 * want


def test_a_tiny_hole_gets_three_outline_points():
    from freeform.shapes.fill import outline_points

    reg = make_region([circle(1.0), circle(0.01)[::-1]])
    assert len(outline_points(reg.holes[0], spacing_field(reg, spacing=0.1))) == 3
    cx = region_complex(reg, spacing_field(reg, spacing=0.1))
    assert cx.n_vertices > 100


def test_svg_coordinates_are_the_files_user_units(tmp_path):
    """An editor's file in mm with a viewBox: the region is in viewBox units, not pixels."""
    p = tmp_path / "mm.svg"
    p.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="210mm" height="297mm" '
        'viewBox="0 0 210 297"><g transform="translate(10,5)">'
        '<rect x="20" y="30" width="100" height="50" style="fill:none;stroke:#000"/>'
        "</g></svg>"
    )
    r = read_region(p)
    assert r.polygon.bounds == pytest.approx((30, -85, 130, -35))


def test_every_corner_of_a_polygon_is_an_outline_point():
    from freeform.shapes.fill import outline_points

    reg = make_region([[[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]])
    p = outline_points(reg.outer, spacing_field(reg, spacing=0.05))
    for corner in reg.outer:
        assert np.linalg.norm(p - corner, axis=1).min() < 1e-12


def test_an_svg_outline_of_exactly_the_limit_is_read(tmp_path, monkeypatch):
    """A closed path of as many points as the outline limit is read (its closing point repeats
    the first and is not counted), one more point is refused by the limit's name."""
    from freeform.engine import limits

    small = dict(limits.LIMITS)
    small["outline_points"] = limits.Limit(40, "points of a region's outlines", "`--region`")
    monkeypatch.setattr(limits, "LIMITS", small)
    for n, ok in ((40, True), (41, False)):
        t = np.linspace(0, 2 * np.pi, n, endpoint=False)
        d = "M" + " L".join(f"{50 + 40 * np.cos(a):.4f} {50 + 40 * np.sin(a):.4f}" for a in t)
        path = _svg(tmp_path, f'<path d="{d} Z"/>')
        if ok:
            assert len(read_region(path).outer) == n
        else:
            with pytest.raises(FreeformError, match="limit of 40 points of a region's outlines"):
                read_region(path)


def test_a_far_outlier_that_leaves_a_point_in_no_triangle_is_named():
    """Points in a unit square and one at 10⁶: the hull triangles beside the outlier are
    slivers, peeled, and a point of the square is left in none; the error names that point."""
    p = np.random.default_rng(1).random((50, 2))
    p[0] = [1e6, 1e6]
    with pytest.raises(FreeformError, match=r"p\.csv: point \d+ \(.*\) is in no triangle"):
        points_complex(p, source="p.csv")
