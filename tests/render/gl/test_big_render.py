"""A design rendered to PNG the way a big one is: in tiles, encoded a few
rows at a time, reporting its stages in order: finish, compose, then draw and png by turns,
once per band of tiles."""

from __future__ import annotations

import numpy as np
import pytest

import freeform.render.gl.offscreen as offscreen
from freeform.engine import progress as EP
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish.rosettes import FINISH_STEPS
from freeform.export.png import render_image, write_png
from freeform.render import png
from freeform.render.png import read_png
from freeform.render.style.look import Look
from freeform.render.wallpaper.stamped import STAMP_FRACTION, STAMP_TOLERANCE

SIZE = (150, 110)


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(150, 7, "blue"))


def _stages(got) -> list[str]:
    order: list[str] = []
    for g in got:
        if not order or order[-1] != g[0]:
            order.append(g[0])
    return order


def test_a_render_reports_finish_compose_draw_png_in_order(design, ctx, tmp_path, monkeypatch):
    monkeypatch.setattr(png, "FILTER_BYTES", 4 * SIZE[0] * 8)  # the writer: 8 rows at once
    monkeypatch.setattr(offscreen, "PNG_ROW_BYTES", 4 * SIZE[0] * 16)  # fed 16 rows at a time
    got = []
    with EP.listening(lambda *a: got.append(a)):
        write_png(design, Look(finish="rosettes"), tmp_path / "a.png", SIZE, tile=64, ctx=ctx)
    # the bands of tiles stream to the encoder: each band drawn, then encoded (two bands)
    assert _stages(got) == ["finish", "compose", "draw", "png", "draw", "png"]
    finish = [(g[1], g[2]) for g in got if g[0] == "finish"]
    assert finish[0] == (0, FINISH_STEPS) and finish[-1] == (FINISH_STEPS, FINISH_STEPS)
    tiles = 3 * 2  # 150×110 in tiles of 64
    assert [g[1] for g in got if g[0] == "draw"] == list(range(tiles + 1))  # 0, then each
    assert all(g[2] == tiles and g[3] == "tiles" for g in got if g[0] == "draw")
    rows = [g[1] for g in got if g[0] == "png"]
    assert rows[-1] == SIZE[1] and len(rows) == -(-SIZE[1] // 16)  # ceil: one per 16 rows


def test_a_tiled_png_written_by_rows_equals_the_untiled_image(design, ctx, tmp_path, monkeypatch):
    look = Look(finish="rosettes")
    whole = render_image(design, look, SIZE, ctx=ctx)  # one tile: the image is smaller
    monkeypatch.setattr(png, "FILTER_BYTES", 4 * SIZE[0] * 3)
    monkeypatch.setattr(offscreen, "PNG_ROW_BYTES", 4 * SIZE[0] * 7)  # two filter chunks
    write_png(design, look, tmp_path / "t.png", SIZE, tile=37, ctx=ctx)
    tiled = read_png(tmp_path / "t.png")
    # the encoder fed a few rows at a time writes the image it was given, exactly
    assert np.array_equal(tiled, render_image(design, look, SIZE, tile=37, ctx=ctx))
    # tiles draw the same view (full-image pixel coordinates); a few anti-aliased edge pixels
    # at tile seams may differ (llvmpipe rasterises each tile's primitives on its own)
    diff = np.abs(tiled.astype(int) - whole).max(axis=-1)
    assert tiled.shape == whole.shape
    assert (diff > STAMP_TOLERANCE).mean() <= STAMP_FRACTION, diff.max()


def test_feeding_the_encoder_by_rows_writes_the_same_bytes(design, ctx, tmp_path, monkeypatch):
    look = Look(finish="rosettes")
    monkeypatch.setattr(png, "FILTER_BYTES", 4 * SIZE[0] * 5)
    monkeypatch.setattr(png, "_CHUNK_BYTES", 256)  # IDAT chunks cut where deflate gives out
    write_png(design, look, tmp_path / "band.png", SIZE, tile=64, ctx=ctx)  # whole bands
    monkeypatch.setattr(offscreen, "PNG_ROW_BYTES", 4 * SIZE[0] * 12)  # 10 rows at a time
    write_png(design, look, tmp_path / "rows.png", SIZE, tile=64, ctx=ctx)
    assert (tmp_path / "band.png").read_bytes() == (tmp_path / "rows.png").read_bytes()


def test_a_layer_prepared_for_one_frame_refuses_another(design, ctx):
    from freeform.render.errors import RenderError
    from freeform.render.scene.compose import scene_for

    scene = scene_for(design, Look(finish="rosettes"))
    with offscreen.renderer_for(ctx).prepare(scene) as prepared:
        layer = prepared.layers[0]
        layer.set_points(scene.layers[0].points)  # still possible: the tables are there
        layer.drop_frame_tables()
        assert layer.strokes.gather is None and layer.faces.triangles is None
        with pytest.raises(RenderError, match="one frame"):
            layer.set_points(scene.layers[0].points)


@pytest.mark.parametrize("style", ["interlaced", "filled", "lines"])
def test_a_layer_prepared_for_one_frame_draws_the_same_pixels(design, ctx, style):
    from freeform.render.gl.renderer import Target
    from freeform.render.scene.compose import scene_for
    from freeform.render.scene.view import fit_view

    scene = scene_for(design, Look(style=style, finish="rosettes"))
    view = fit_view(scene.world_bounds(), SIZE, 0.05, scene.pad_px())
    renderer = offscreen.renderer_for(ctx)
    images = []
    for one_frame in (False, True):
        target = Target.offscreen(ctx, SIZE, 4)
        with renderer.prepare(scene, one_frame=one_frame) as prepared:
            renderer.draw(prepared, view, None, target)
            images.append(target.read(*SIZE))
        target.release()
    assert images[0].any() and np.array_equal(images[0], images[1])
