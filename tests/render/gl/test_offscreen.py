"""Tiled rendering and PNG output (GL)."""

from __future__ import annotations

import struct
import zlib

import numpy as np
import pytest

from freeform.render import (
    Background,
    LineLayer,
    LineStyle,
    Scene,
    View,
    fit_view,
    iter_bands,
    line_geometry,
    read_png,
    render,
    render_png,
)
from freeform.render.errors import RenderError


def _scene() -> Scene:
    rng = np.random.default_rng(11)
    seg = rng.normal(size=(120, 4)) * 3
    k = np.arange(9)
    star = np.c_[np.cos(4 * np.pi * k / 9), np.sin(4 * np.pi * k / 9)] * 4
    return Scene(
        (
            LineLayer(line_geometry(seg), LineStyle(1.3, "px", (0.6, 0.1, 0.1, 0.7))),
            LineLayer(
                line_geometry(None, [star], closed=True),
                LineStyle(0.35, "world", (0.0, 0.2, 0.5, 0.5), "butt"),
            ),
        ),
        Background("#f6efdd", bottom="#d9c9a3"),
    )


@pytest.mark.parametrize("tile", [7, 16, 33])
@pytest.mark.parametrize("samples", [0, 4])
def test_tiled_equals_untiled(ctx, tile: int, samples: int) -> None:
    scene = _scene()
    size = (83, 61)
    whole = render(scene, size, ctx=ctx, samples=samples)
    tiled = render(scene, size, tile=tile, ctx=ctx, samples=samples)
    assert np.array_equal(whole, tiled), np.abs(whole.astype(int) - tiled).max()


def test_bands_stream_top_to_bottom(ctx) -> None:
    scene = _scene()
    bands = list(iter_bands(scene, (40, 30), tile=8, ctx=ctx))
    assert [b.shape for b in bands] == [(8, 40, 4)] * 3 + [(6, 40, 4)]
    assert np.array_equal(np.concatenate(bands), render(scene, (40, 30), ctx=ctx))


def test_msaa_does_not_change_strokes(ctx) -> None:
    scene = _scene()
    a = render(scene, (50, 40), samples=0, ctx=ctx)
    b = render(scene, (50, 40), samples=4, ctx=ctx)
    assert np.abs(a.astype(int) - b).max() <= 1


def _decode_png_with_zlib(data: bytes) -> np.ndarray:
    """An independent decoder: chunks, zlib, filter types 0-2 (what the writer emits)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat = 8, b""
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        assert struct.unpack(">I", data[pos + 8 + n : pos + 12 + n])[0] == zlib.crc32(kind + body)
        if kind == b"IHDR":
            w, h, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8
            ch = {2: 3, 6: 4}[ctype]
        idat += body if kind == b"IDAT" else b""
        pos += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + w * ch)
    out = np.zeros((h, w * ch), np.uint8)
    for y in range(h):
        f, row = raw[y, 0], raw[y, 1:].astype(np.int64)
        if f == 1:
            row = row.reshape(w, ch).cumsum(axis=0).ravel()
        elif f == 2:
            row = row + (out[y - 1] if y else 0)
        else:
            assert f == 0, f
        out[y] = row % 256
    return out.reshape(h, w, ch)


@pytest.mark.parametrize("rgb", [False, True])
def test_png_round_trip(ctx, tmp_path, rgb: bool) -> None:
    scene = _scene()
    path = tmp_path / "out.png"
    render_png(scene, path, (57, 45), tile=16, rgb=rgb, ctx=ctx)
    expected = render(scene, (57, 45), ctx=ctx)[..., : 3 if rgb else 4]
    decoded = _decode_png_with_zlib(path.read_bytes())
    assert np.array_equal(decoded, expected)
    assert np.array_equal(read_png(path), expected)
    assert [p.name for p in tmp_path.iterdir()] == ["out.png"]  # no temporary left behind


def test_failed_render_leaves_no_file(ctx, tmp_path) -> None:
    path = tmp_path / "never.png"
    with pytest.raises(RenderError):
        render_png(_scene(), path, (20, 20), view=fit_view((0, 0, 1, 1), (30, 30)), ctx=ctx)
    assert list(tmp_path.iterdir()) == []


def test_explicit_view_and_tile_must_fit(ctx) -> None:
    view = View(30, 20, 1.0, (0.0, 0.0))
    img = render(_scene(), (30, 20), view=view, ctx=ctx)
    assert img.shape == (20, 30, 4)
    with pytest.raises(RenderError):
        render(_scene(), (31, 20), view=view, ctx=ctx)


def test_png_opens_in_pillow(ctx, tmp_path) -> None:
    image_mod = pytest.importorskip("PIL.Image")
    scene = _scene()
    render_png(scene, tmp_path / "p.png", (31, 23), ctx=ctx)
    with image_mod.open(tmp_path / "p.png") as im:
        assert im.mode == "RGBA" and im.size == (31, 23)
        assert np.array_equal(np.asarray(im), render(scene, (31, 23), ctx=ctx))


def test_window_target_path_matches_offscreen(ctx) -> None:
    """The viewer's path: a Target wrapping an existing framebuffer, drawn with a View."""
    from freeform.render.gl.offscreen import renderer_for
    from freeform.render.gl.renderer import Target

    scene = _scene()
    fbo = ctx.simple_framebuffer((48, 36))
    try:
        target = Target.window(ctx, fbo)
        renderer = renderer_for(ctx)
        view = fit_view(scene.world_bounds(), (48, 36), 0.05, scene.pad_px())
        with renderer.prepare(scene) as prepared:
            renderer.draw(prepared, view, None, target)
        drawn = target.read()
        target.release()
    finally:
        fbo.release()
    assert np.array_equal(drawn, render(scene, (48, 36), ctx=ctx))
