"""Seamless tiles for any lattice: the tile repeated 3×3 by its own lattice
equals a direct render of that window, to within anti-aliasing; its size is one period cell;
the SVG's pattern tiles by the lattice."""

from __future__ import annotations

import re

import numpy as np
import pytest

from freeform.engine.complex.torus import torus_hex, torus_random
from freeform.engine.design.planar import build_design
from freeform.export.png import render_image, tile_view, write_png
from freeform.export.svg import design_svg
from freeform.export.tile import inverse_matrix, pattern_matrix, repeat_image, tile_layout
from freeform.render.png import read_png
from freeform.render.scene.view import View
from freeform.render.style.look import Look


@pytest.fixture(scope="module", params=["sheared", "hex"])
def periodic(request):
    if request.param == "sheared":
        return build_design(torus_random(40, 4, "blue"))
    return build_design(torus_hex((4, 4)))


def test_the_tile_is_one_period_cell(periodic) -> None:
    lat = periodic.structure.packing.lattice
    lay = tile_layout(lat, 400)
    w1, w2 = lat
    assert lay.a == pytest.approx(np.hypot(*w1)) and lay.h == pytest.approx(abs(w2[1]))
    W, H = lay.size
    assert abs(W - 400) <= 40
    # the same scale both ways, and the height a whole number of pixels to 0.01 px
    assert W / lay.a == pytest.approx(lay.scale)
    assert abs(lay.h * lay.scale - H) <= 0.1
    assert abs(lay.offset_px - round(lay.offset_px)) <= 0.1
    # the row offset is the lattice's: w2 = (offset, h) modulo w1
    assert (w2[0] - lay.offset) / lay.a == pytest.approx(round((w2[0] - lay.offset) / lay.a))


def test_tile_repeated_by_its_lattice_equals_a_direct_render(ctx, periodic) -> None:
    look = Look(style="interlaced", tile=True)
    tile = render_image(periodic, look, (160, 160), ctx=ctx)
    lay, _, _ = tile_view(periodic, look, (160, 160))
    assert tile.shape[:2] == (lay.size[1], lay.size[0])
    big = repeat_image(tile, lay, 3, 3).astype(int)
    W, H = lay.size
    s = lay.scale
    view = View(3 * W, 3 * H, s, (1.5 * W / s, 1.5 * H / s))
    window = (0.0, 0.0, 3 * W / s, 3 * H / s)
    direct = render_image(
        periodic, Look(style="interlaced"), (3 * W, 3 * H), window=window, view=view, ctx=ctx
    ).astype(int)
    diff = np.abs(big - direct).max(axis=-1)
    # a row offset rounds to a whole pixel: edges move by at most half a pixel
    assert diff.mean() < 3 and (diff > 100).mean() < 0.01, (diff.mean(), (diff > 100).mean())
    # the control: a tile repeated without the lattice's row offset does not match (sheared)
    if lay.offset:
        plain = np.concatenate([np.concatenate([tile] * 3, axis=1)] * 3, axis=0).astype(int)
        assert np.abs(plain - direct).max(axis=-1).mean() > 3 * diff.mean()


def test_the_png_records_the_offset_and_a_rectangular_repeat(ctx, periodic, tmp_path) -> None:
    from PIL import Image

    look = Look(tile=True)
    out = write_png(periodic, look, tmp_path / "t.png", (160, 160), ctx=ctx)
    lay = tile_layout(periodic.structure.packing.lattice, 160)
    img = Image.open(out[0])
    assert img.size == lay.size
    text = img.text["freeform:tile"]
    assert f"row offset {lay.offset:.9g}" in text
    if lay.offset and lay.rect_rows:
        assert len(out) == 2
        rep = read_png(out[1])
        assert rep.shape[:2] == (lay.rect_rows * lay.size[1], lay.size[0])
    else:
        assert len(out) == 1


def test_svg_pattern_maps_the_unit_cell_onto_the_lattice(periodic) -> None:
    svg = design_svg(periodic, Look(tile=True))
    m = re.search(r'<pattern id="tile"[^>]*patternTransform="matrix\(([^)]*)\)"', svg)
    assert m, "no tiling pattern"
    a, b, c, d, e, f = (float(v) for v in m.group(1).replace(",", " ").split())
    (ax, ay), (bx, by) = periodic.structure.packing.lattice
    # (1, 0) and (0, 1) in pattern space are the lattice vectors in SVG space (y down)
    assert (a, b) == pytest.approx((ax, -ay), abs=1e-5)
    assert (c, d) == pytest.approx((bx, -by), abs=1e-5)
    assert 'width="1" height="1"' in m.group(0)
    assert 'fill="url(#tile)"' in svg
    mt = pattern_matrix(periodic.structure.packing.lattice, (e, -f))
    inv = inverse_matrix(mt)
    # the inverse takes the lattice vectors back to the unit square's sides
    u = (inv[0] * ax + inv[2] * -ay, inv[1] * ax + inv[3] * -ay)
    assert u == pytest.approx((1.0, 0.0), abs=1e-9)


def test_svg_pattern_content_covers_its_cell(periodic) -> None:
    """The drawing inside the pattern, taken to lattice coordinates by the content's transform,
    reaches past every side of the unit cell (the pattern clips it to the cell)."""
    svg = design_svg(periodic, Look(tile=True))
    body = svg.split("<pattern", 1)[1].split("</pattern>", 1)[0]
    inv = [float(v) for v in re.search(r'<g transform="matrix\(([^)]*)\)"', body).group(1).split()]
    nums = [
        float(v)
        for d in re.findall(r' d="([^"]+)"', body)
        for v in re.findall(r"[-+]?\d*\.?\d+(?:e[-+]?\d+)?", d)
    ]
    xy = np.array(nums[: len(nums) // 2 * 2]).reshape(-1, 2)
    u = inv[0] * xy[:, 0] + inv[2] * xy[:, 1] + inv[4]
    v = inv[1] * xy[:, 0] + inv[3] * xy[:, 1] + inv[5]
    assert u.min() < 0 < 1 < u.max() and v.min() < 0 < 1 < v.max()
    # and most of it lies near the cell (the window is the cell's bounding box, grown a little)
    assert np.mean((u > -1) & (u < 2) & (v > -1) & (v < 2)) > 0.95


def test_the_design_file_records_the_tile(periodic) -> None:
    import json

    from freeform.engine.io.encode import encode

    tile = json.loads(encode(periodic, with_geometry=True))["packing"]["tile"]
    lay = tile_layout(periodic.structure.packing.lattice, 400)
    assert tile["width"] == pytest.approx(lay.a) and tile["height"] == pytest.approx(lay.h)
    assert tile["row_offset"] == pytest.approx(lay.offset, abs=1e-9 * lay.a)
    assert (tile["rect_rows"] == 1) == (lay.offset == 0)
