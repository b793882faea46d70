"""A wallpaper drawn as GL instances of one period (render.stamped) equals the one-window
render, and holds one period's buffers however many periods the window has."""

import numpy as np
import pytest

from freeform.engine.design import build_design
from freeform.engine.torus import period_window, torus_hex
from freeform.look import Look
from freeform.render.compose import scene_for, wallpaper_topology
from freeform.render.offscreen import render, renderer_for, resolve_view
from freeform.render.stamped import (
    STAMP_FRACTION,
    STAMP_TOLERANCE,
    StampedScene,
    period_wallpaper,
)
from freeform.render.view import Tile


@pytest.fixture(scope="module")
def design():
    return build_design(torus_hex((3, 4)))


@pytest.mark.parametrize("style", ["interlaced", "filled", "lines"])
def test_stamped_pixels_equal_the_one_window_render(ctx, design, style):
    look = Look(style=style, periods=(3, 2))
    plain = render(scene_for(design, look), (240, 180), margin=0.0, ctx=ctx)
    # tiles of 64 pixels: a dozen tiles, each with its own composition
    stamped = render(StampedScene(design, look, scene_for(design, look).bounds), (240, 180),
                     margin=0.0, tile=64, ctx=ctx)  # fmt: skip
    diff = np.abs(plain.astype(int) - stamped.astype(int)).max(axis=-1)
    assert plain.std() > 10  # the image is not blank
    assert np.mean(diff > STAMP_TOLERANCE) <= STAMP_FRACTION


def test_the_gpu_holds_one_period_whatever_the_window(ctx, design):
    """4×4 and 64×64 periods upload the same buffers (one period's runs and triangles); a
    tile's copies are those ``build_wallpaper`` stamps for the tile's rectangle."""
    sizes = []
    for periods in ((4, 4), (64, 64)):
        look = Look(style="interlaced", periods=periods)
        window = period_window(design.structure.packing.lattice, periods)
        scene = StampedScene(design, look, window)
        with renderer_for(ctx).prepare(scene.period_scene()) as prepared:
            layer = prepared.layers[0]
            sizes.append((layer.run_buf.size, layer.fill_pos.size, layer.count))
            view = resolve_view(scene, (1600, 1600), None, 0.0)
            t = Tile(800, 800, 200, 200)
            assert scene.use_tile(prepared, view, t) == len(layer.copies)
        wp = wallpaper_topology(design.structure, scene.tile_window(view, t), keep=False)[0]
        np.testing.assert_array_equal(scene.tile_copies(view, t), wp.translations)
    assert sizes[0] == sizes[1]
    one = period_wallpaper(design.structure)[0]
    assert len(one.translations) == 1 and one.translations[0] == 0


def test_the_wallpaper_bench_row_names_a_failed_render():
    from freeform.bench.wallpaper import _run

    row = _run((0, 0), __import__("pathlib").Path("/nonexistent-dir/x.png"))
    assert row["periods"] == 0 and "--periods" in row["error"]


def test_png_wallpapers_have_the_larger_circle_limit(tmp_path, capsys):
    """An SVG holds every circle at once (200,000); a PNG is drawn tile by tile (1,000,000):
    each refusal names its format's limit, before anything is drawn."""
    from freeform.cli import main
    from freeform.engine.limits import limit

    assert limit("tiled_circles") > limit("periodic_circles")
    svg, png = tmp_path / "w.svg", tmp_path / "w.png"
    # 12x12 = 144 circles a period, 40x40 periods: 230,400 circles (over the SVG's limit only)
    assert main(["render", "--complex", "torus-hex", "--grid", "12x12", "--periods", "40x40",
                 "-o", str(svg)]) == 2  # fmt: skip
    assert "in an SVG" in capsys.readouterr().err and not svg.exists()
    # 20x20 = 400 circles a period, 64x64 periods: 1,638,400 circles (over the PNG's too)
    assert main(["render", "--complex", "torus-hex", "--grid", "20x20", "--periods", "64x64",
                 "-o", str(png)]) == 2  # fmt: skip
    assert "in a PNG" in capsys.readouterr().err and not png.exists()


def test_a_stamped_render_reports_its_tiles(ctx, design):
    """The tile loop reports ``wallpaper: k/N tiles`` to the listener: N once per tile drawn
    and a last report at N/N (what ``--progress`` prints)."""
    from freeform.engine.progress import listening

    look = Look(style="lines", periods=(3, 2))
    seen = []
    with listening(lambda stage, done, total, unit: seen.append((stage, done, total, unit))):
        render(StampedScene(design, look, scene_for(design, look).bounds), (240, 180),
               margin=0.0, tile=64, ctx=ctx)  # fmt: skip
    n = 4 * 3  # 240×180 in tiles of 64: 4 columns, 3 rows
    assert [s[1] for s in seen] == list(range(n + 1))
    assert {(s[0], s[2], s[3]) for s in seen} == {("wallpaper", n, "tiles")}


def test_the_progress_flags_reach_the_printer(tmp_path, capsys, monkeypatch):
    """``--progress`` prints progress lines on a stderr that is no terminal; ``--quiet`` none.
    (The printer's one-second delay is set to zero here, so a quick render shows its lines.)"""
    from freeform.cli import main
    from freeform.progress import Printer

    made = Printer.for_flags.__func__

    def for_flags(cls, quiet=False, progress=False):
        p = made(cls, quiet, progress)
        if p is not None:
            p.min_seconds = 0.0
        return p

    monkeypatch.setattr(Printer, "for_flags", classmethod(for_flags))
    base = ["render", "--complex", "torus-hex", "--grid", "6x6", "--periods", "4x4", "--style",
            "lines", "--size", "300x300", "-o", str(tmp_path / "w.png")]  # fmt: skip
    assert main(base + ["--progress"]) == 0
    err = capsys.readouterr().err
    assert "wallpaper: " in err and " tiles" in err
    assert main(base + ["--quiet"]) == 0
    assert "wallpaper" not in capsys.readouterr().err
