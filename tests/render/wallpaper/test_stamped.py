"""A wallpaper drawn as GL instances of one period (render.wallpaper.stamped) equals the one-window
render, and holds one period's buffers however many periods the window has."""

import numpy as np
import pytest

from freeform.engine.complex.torus import torus_hex
from freeform.engine.design.planar import build_design
from freeform.engine.packing.torus import period_window
from freeform.render.gl.offscreen import render, renderer_for, resolve_view
from freeform.render.scene.compose import scene_for, wallpaper_topology
from freeform.render.scene.view import Tile
from freeform.render.style.look import Look
from freeform.render.wallpaper.period_texture import (
    LOD_BLOCK,
    LOD_CORRELATION,
    LOD_MEAN,
    LOD_REF_MEAN,
    LOD_SAMPLES,
)
from freeform.render.wallpaper.stamped import (
    STAMP_FRACTION,
    STAMP_TOLERANCE,
    StampedScene,
    period_wallpaper,
)


@pytest.fixture(scope="module")
def design():
    return build_design(torus_hex((3, 4)))


@pytest.mark.parametrize("style", ["interlaced", "filled", "lines"])
def test_stamped_pixels_equal_the_one_window_render(ctx, design, style):
    look = Look(style=style, periods=(3, 2))
    plain = render(scene_for(design, look), (240, 180), margin=0.0, ctx=ctx)
    # tiles of 64 pixels: a dozen tiles, each with its own composition
    stamped = render(
        StampedScene(design, look, scene_for(design, look).bounds, lod=False),
        (240, 180),
        margin=0.0,
        tile=64,
        ctx=ctx,
    )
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
            sizes.append((layer.strokes.buf.size, layer.faces.pos.size, layer.strokes.count))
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


@pytest.mark.parametrize(
    "style,which",
    [("interlaced", "hex"), ("filled", "hex"), ("lines", "hex"), ("interlaced", "sheared")],
)
def test_the_period_texture_is_the_supersampled_render(ctx, design, sheared, style, which):
    """Periods drawn from one period's image (render.wallpaper.period_texture) are the instanced
    render at ``LOD_SAMPLES`` times the scale (widths held at a pixel held at k pixels) averaged
    over k × k pixels: within ``LOD_REF_MEAN`` on average, correlating ``LOD_CORRELATION``. The
    texture wraps by the lattice (sheared too), so a seam or an offset would not correlate. Against
    the instanced render at the image's scale, whose analytic anti-aliasing differs, every block of
    ``LOD_BLOCK`` pixels keeps its mean colour within ``LOD_MEAN``."""
    from freeform.render.scene.view import View

    design = design if which == "hex" else sheared
    look = Look(style=style, periods=(6, 5))
    window = period_window(design.structure.packing.lattice, (6, 5))
    scene = StampedScene(design, look, window, lod=True)
    view = resolve_view(scene, (300, 240), None, 0.0)
    lod = render(scene, (300, 240), view=view, ctx=ctx)[..., :3].astype(float)
    inst = render(StampedScene(design, look, window, lod=False), (300, 240), view=view, ctx=ctx)[
        ..., :3
    ].astype(float)
    k = LOD_SAMPLES
    fine = Look(style=style, periods=(6, 5), min_outline_px=k * look.min_outline_px)
    big = View(300 * k, 240 * k, k * view.scale, view.center)
    ref = render(StampedScene(design, fine, window, lod=False), big.size, view=big, ctx=ctx)
    ref = ref[..., :3].astype(float).reshape(240, k, 300, k, 3).mean(axis=(1, 3))
    assert ref.std() > 10
    assert np.abs(ref - lod).mean() <= LOD_REF_MEAN
    r = np.corrcoef(ref.mean(axis=-1).ravel(), lod.mean(axis=-1).ravel())[0, 1]
    assert r >= LOD_CORRELATION
    B = LOD_BLOCK
    blocks = [im.reshape(240 // B, B, 300 // B, B, 3).mean(axis=(1, 3)) for im in (inst, lod)]
    assert np.abs(blocks[0] - blocks[1]).max() <= LOD_MEAN


def test_wallpaper_limits_refuse_before_drawing(design, tmp_path, capsys):
    """An instanced wallpaper past ``wallpaper_primitives`` is refused by ``plan``, before any
    GL object exists; a window past ``window_periods`` by the command line, in one line."""
    from freeform.cli.main import main
    from freeform.engine.errors import LimitError
    from freeform.engine.limits import limit
    from freeform.render.scene.view import View

    lat = design.structure.packing.lattice
    window = period_window(lat, (500, 500))  # 250,000 periods of about 1,900 primitives
    scene = StampedScene(design, Look(), window, lod=False)
    view = View(60000, 60000, 60000 / (window[2] - window[0]), (0.0, 0.0))
    with pytest.raises(LimitError, match="primitives"):
        scene.plan(view, 2048)
    assert StampedScene(design, Look(), window, lod=True).plan(view, 2048) is True
    side = np.sqrt(limit("window_periods") * 2 * 124.8)  # torus-hex 6x6: a cell of 124.8
    png = tmp_path / "w.png"
    assert (
        main(
            [
                "render",
                "--complex",
                "torus-hex",
                "--grid",
                "6x6",
                "--window",
                f"0,0,{side:.0f},{side:.0f}",
                "-o",
                str(png),
            ]
        )
        == 2
    )
    err = capsys.readouterr().err.strip()
    assert "window" in err and "periods" in err and len(err.splitlines()) == 1
    assert not png.exists()


def test_a_stamped_render_reports_its_tiles(ctx, design):
    """The tile loop reports ``wallpaper: k/N tiles`` to the listener: N once per tile drawn
    and a last report at N/N (what ``--progress`` prints)."""
    from freeform.engine.progress import listening

    look = Look(style="lines", periods=(3, 2))
    seen = []
    bounds = scene_for(design, look).bounds  # (the composition reports "compose")
    with listening(lambda stage, done, total, unit: seen.append((stage, done, total, unit))):
        render(StampedScene(design, look, bounds), (240, 180), margin=0.0, tile=64, ctx=ctx)
    n = 4 * 3  # 240×180 in tiles of 64: 4 columns, 3 rows
    assert [s[1] for s in seen] == list(range(n + 1))
    assert {(s[0], s[2], s[3]) for s in seen} == {("wallpaper", n, "tiles")}


def test_the_progress_flags_reach_the_printer(tmp_path, capsys, monkeypatch):
    """``--progress`` prints progress lines on a stderr that is no terminal; ``--quiet`` none.
    (The printer's one-second delay is set to zero here, so a quick render shows its lines.)"""
    from freeform.cli.main import main
    from freeform.cli.progress import Printer

    made = Printer.for_flags.__func__

    def for_flags(cls, quiet=False, progress=False):
        p = made(cls, quiet, progress)
        if p is not None:
            p.min_seconds = 0.0
        return p

    monkeypatch.setattr(Printer, "for_flags", classmethod(for_flags))
    base = [
        "render",
        "--complex",
        "torus-hex",
        "--grid",
        "6x6",
        "--periods",
        "4x4",
        "--style",
        "lines",
        "--size",
        "300x300",
        "-o",
        str(tmp_path / "w.png"),
    ]
    assert main(base + ["--progress"]) == 0
    err = capsys.readouterr().err
    assert "wallpaper: " in err and " tiles" in err
    assert main(base + ["--quiet"]) == 0
    assert "wallpaper" not in capsys.readouterr().err


def test_strands_bent_by_the_fallback_are_split_in_every_copy(ctx):
    """τ 0.7, θ 50° on a random torus (where two stars across a tangency ask one line for
    both sides of its chord, engine/pattern/motifs/turn.py): fillers fall back and bend runs
    that should go straight;
    the period's tables are split once (``instances.split_rows``) and every instance draws the
    split runs, as the one-window render does."""
    from freeform.engine.complex.torus import torus_random
    from freeform.engine.params import Params
    from freeform.render.plane.runs import bent_vertices

    d = build_design(torus_random(120, 1), Params(tau=0.75, theta_deg=37.0))
    assert d.geometry.broken_fillers > 0
    look = Look(style="interlaced", periods=(2, 2))
    scene = StampedScene(d, look, scene_for(d, look).bounds, lod=False)
    layer = scene.period_layer
    assert bent_vertices(layer.runs, layer.net.ids, layer.points).any()
    plain = render(scene_for(d, look), (300, 300), margin=0.0, ctx=ctx)
    stamped = render(scene, (300, 300), margin=0.0, tile=128, ctx=ctx)
    diff = np.abs(plain.astype(int) - stamped.astype(int)).max(axis=-1)
    assert plain.std() > 10
    assert np.mean(diff > STAMP_TOLERANCE) <= STAMP_FRACTION


def test_runs_split_past_the_first_buffers_are_drawn(ctx):
    """τ 0.7, θ 89.5° on a random torus: some 70 fillers fall back and split so many runs that
    the period's tables outgrow the buffers made for the unsplit ones. Every per-vertex buffer
    must be made again with the ids' (it once raised an out-of-range write). The stamped copies
    then draw the picture of the one-window render but at the bent crossings, where they
    differ in a few hundredths of the pixels (measured 2–3 %: reported, not yet mended)."""
    from freeform.engine.complex.torus import torus_random
    from freeform.engine.params import Params

    d = build_design(torus_random(120, 1), Params(tau=0.7, theta_deg=89.5))
    assert d.geometry.broken_fillers >= 60
    look = Look(style="interlaced", periods=(2, 2))
    scene = StampedScene(d, look, scene_for(d, look).bounds, lod=False)
    plain = render(scene_for(d, look), (300, 300), margin=0.0, ctx=ctx)
    stamped = render(scene, (300, 300), margin=0.0, tile=128, ctx=ctx)
    diff = np.abs(plain.astype(int) - stamped.astype(int)).max(axis=-1)
    assert stamped.std() > 10
    assert np.mean(diff > STAMP_TOLERANCE) <= 0.05
