"""``--finish frame`` with a region: ``--frame FILE`` and, by
default for a ``--complex region`` design, the region's own outline with its holes; the region
travels with the design in the design file (``complex.region``)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from shapely.geometry import Polygon

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design, build_structure, evaluate
from freeform.engine.errors import ParameterError
from freeform.engine.params import Params
from freeform.export.png import render_image
from freeform.render.scene.compose import drawing_bounds, frame_parts, image_margin
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import palette

SIZE = (800, 800)
OUTER, HOLE, HOLE_AT = 10.0, 3.0, (1.0, 0.0)


@pytest.fixture(scope="module")
def annulus(tmp_path_factory):
    """A disk of radius 10 with a hole of radius 3 off centre, as a region file."""
    t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    outer = np.c_[OUTER * np.cos(t), OUTER * np.sin(t)]
    hole = np.c_[HOLE * np.cos(-t) + HOLE_AT[0], HOLE * np.sin(-t) + HOLE_AT[1]]
    path = tmp_path_factory.mktemp("frame") / "annulus.json"
    path.write_text(json.dumps({"region": [outer.tolist(), hole.tolist()]}))
    return path


@pytest.fixture(scope="module")
def design(annulus):
    from freeform.shapes.make import make_region

    m = make_region(str(annulus), points=150)
    return evaluate(build_structure(m.complex, packing=m.packing), Params())


def _rings(border):
    ptr = border.net.ptr
    return [border.points[ptr[k] : ptr[k + 1]] for k in range(len(ptr) - 1)]


def test_the_region_travels_with_the_complex(design, annulus) -> None:
    cx = design.structure.complex
    want = json.loads(annulus.read_text())["region"]
    assert len(cx.region) == 2
    for got, ring in zip(cx.region, want, strict=True):
        assert np.array_equal(got, np.asarray(ring))


def test_the_default_frame_of_a_region_design_is_its_outline_with_the_hole(ctx, design) -> None:
    look = Look(style="lines", finish="frame", line_width=0.5)  # a border several px wide
    assert look.frame == "auto"
    mask, border, _ = frame_parts(design.structure, look)
    rings = _rings(border)
    assert len(rings) == 2  # the outer ring and the hole's
    B = border.stroke.half_width
    xy = [np.c_[q.real, q.imag] for q in rings]
    region = Polygon(xy[0], xy[1:])  # the frame's centre line
    view = fit_view(drawing_bounds(design, look), SIZE, image_margin(design, look))
    img = render_image(design, look, SIZE, ctx=ctx)[..., :3].astype(int)
    yy, xx = np.mgrid[0 : SIZE[1], 0 : SIZE[0]]
    w = view.pixel_to_world(np.c_[xx.ravel() + 0.5, yy.ravel() + 0.5])
    dist = shapely.distance(region.boundary, shapely.points(w)).reshape(SIZE[::-1])
    inside = shapely.contains_xy(region, w[:, 0], w[:, 1]).reshape(SIZE[::-1])
    pal = palette(look.palette)
    bg = np.abs(img - to_uint8(pal.background)[:3]).max(axis=-1) <= 2
    line = np.abs(img - to_uint8(pal.line)[:3]).max(axis=-1) <= 2
    px = 1.0 / view.scale
    outside = ~inside & (dist > B + 1.5 * px)  # beyond the border band: outside or in the hole
    assert bg[outside].all()
    r = np.hypot(w[:, 0] - HOLE_AT[0], w[:, 1] - HOLE_AT[1]).reshape(SIZE[::-1])
    hole = r < HOLE
    assert (outside & hole).sum() > 1000  # the hole is checked, not only the outside
    assert B > 2 * px  # the band is wide enough to test
    on_band = dist < B - 1.0 * px
    assert line[on_band].mean() > 0.95  # the band is there, around the hole too
    # the hole's ring: around the hole, moved out to meet the pattern by at most the median
    # radius of the drawn circles (render.scene.frame._offset)
    s = design.structure
    most = float(np.median(s.packing.radii[s.kept]))
    assert line[on_band & (r < HOLE + 3 * B + most)].sum() > 100
    assert (~bg[inside & (dist > B + 2 * px)]).mean() > 0.1  # the pattern inside
    # the frame lies in the region: the band's outer edge too (to within the frame's
    # simplification and the buffers' arc polygons, far below a pixel)
    want = Polygon(design.structure.complex.region[0], [design.structure.complex.region[1]])
    assert want.buffer(0.02 * B).contains(region.buffer(B))


def test_the_region_round_trips_through_the_design_file(design, tmp_path) -> None:
    from freeform.engine.io.decode import parse
    from freeform.engine.io.encode import complex_to_dict, encode

    data = json.loads(encode(design))
    assert len(data["complex"]["region"]) == 2
    cx, _ = parse(data, "d.json")
    for a, b in zip(cx.region, design.structure.complex.region, strict=True):
        assert np.array_equal(a, b)
    assert "region" not in complex_to_dict(build_design(delaunay(60, 3, "blue")).structure.complex)
    data["complex"]["region"] = [[[0, 0], [1, 0]]]
    with pytest.raises(Exception, match="d.json: complex.region must be a list of rings"):
        parse(data, "d.json")


def test_a_frame_file_fits_any_design(design, annulus) -> None:
    free = build_design(delaunay(120, 17, "blue"))
    look = Look(style="lines", finish="frame", frame=str(annulus))
    _, border, _ = frame_parts(free.structure, look)
    outer, hole = _rings(border)
    # the annulus scaled into the design: the hole keeps its place and size relative to the disk
    c, R = outer.mean(), np.abs(outer - outer.mean()).mean()
    assert abs(np.abs(hole - hole.mean()).mean() / R - HOLE / OUTER) < 0.1
    assert abs((hole.mean() - c) / R - HOLE_AT[0] / OUTER) < 0.05
    # on a region design, the file is used where it lies (the same canvas)
    _, b2, _ = frame_parts(design.structure, Look(finish="frame", frame=str(annulus)))
    assert len(_rings(b2)) == 2
    assert np.abs(_rings(b2)[1].mean() - complex(*HOLE_AT)) < 0.1


def test_bad_frames_are_one_clear_error(tmp_path) -> None:
    with pytest.raises(ParameterError, match="frame: 'hex' is neither"):
        Look(frame="hex").validated()
    free = build_design(delaunay(60, 3, "blue"))
    from freeform.shapes.errors import RegionError

    with pytest.raises(RegionError, match="no such region file"):
        frame_parts(free.structure, Look(finish="frame", frame=str(tmp_path / "none.json")))
