"""Wallpapers are seamless to the pixel: where a strand leaves the period cell its piece ends
and the next copy's piece begins (``engine.pattern.wallpaper``), and there the band runs on
with no mark across it: in the PNG tile, in a ``--periods`` PNG, and in the SVG tile's
``<pattern>`` as rsvg draws it; a tile repeated 2×2 is as smooth across its edges as inside."""

from __future__ import annotations

import re
import shutil
import subprocess

import numpy as np
import pytest

from freeform.engine.complex.torus import torus_hex, torus_random
from freeform.engine.design.planar import build_design
from freeform.export.png import render_image, tile_view
from freeform.export.svg import design_svg
from freeform.export.tile import repeat_image
from freeform.render.scene.compose import design_window, wallpaper_topology
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look

#: a band's colour at a seam against the mean of the band a few pixels either side, 0..255,
#: beyond the same measure on the plain band: an outline across the band (the defect) was about
#: 220, two abutting anti-aliased ends in rsvg about 20; now at most 1
TICK = 8
#: pixels either side of a seam where the band is sampled
STEP = 3.0


@pytest.fixture(scope="module", params=["hex", "sheared"])
def periodic(request):
    if request.param == "sheared":
        return build_design(torus_random(40, 4, "blue"))
    return build_design(torus_hex((4, 4)))


def _seams(design, window) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(N,) complex seams of the wallpaper over ``window`` (every end of a piece cut where it
    leaves the period cell), (N,) unit directions into their piece and (N,) the distance
    along it to the strand's next vertex (the seam halves its segment: as far on the other
    side)."""
    wp, _, _ = wallpaper_topology(design.structure, window)
    z = wp.points(design.geometry.points)
    ptr, ids = wp.strand_ptr, wp.strand_vid
    open_ = np.flatnonzero(~wp.closed)
    ends = np.concatenate([ptr[open_], ptr[open_ + 1] - 1])
    inward = np.concatenate([ptr[open_] + 1, ptr[open_ + 1] - 2])
    p, q = z[ids[ends]], z[ids[inward]]
    return p, (q - p) / np.abs(q - p), np.abs(q - p)


def _ticks(img: np.ndarray, view, seams, dirs, reach) -> np.ndarray:
    """At each seam inside the image whose strand runs straight for STEP + 2 pixels either side
    and looks the same STEP pixels before and after it (no crossing there): the largest channel
    difference between the seam's pixel and the mean of those two."""
    h, w = img.shape[:2]
    cx, cy = view.center

    def px(z):
        return np.stack([(z.real - cx) * view.scale + w / 2, h / 2 - (z.imag - cy) * view.scale], 1)

    c, u = px(seams), np.stack([dirs.real, -dirs.imag], 1)

    def at(q):
        q = np.floor(q).astype(int)
        inside = (q >= 1).all(1) & (q[:, 0] < w - 1) & (q[:, 1] < h - 1)
        q = np.clip(q, 0, [w - 1, h - 1])
        return img[q[:, 1], q[:, 0], :3].astype(float), inside

    mid, i0 = at(c)
    ahead, i1 = at(c + STEP * u)
    behind, i2 = at(c - STEP * u)
    runs_on = np.abs(ahead - behind).max(1) < 8
    # and the seam lies in a band's flat middle: the same colour a pixel to either side, ahead
    # and behind (a narrow band's anti-aliased edges change along it with the pixel grid)
    across = np.stack([-u[:, 1], u[:, 0]], 1)
    for q in (c + STEP * u, c - STEP * u):
        for side in (-1.0, 1.0):
            other, inside = at(q + side * across)
            runs_on &= inside & (np.abs(other - ahead).max(1) < 8)
    ok = i0 & i1 & i2 & runs_on & (reach * view.scale >= STEP + 2)
    return np.abs(mid - 0.5 * (ahead + behind)).max(1)[ok]


def _check(img, view, seams, dirs, reach, what: str) -> None:
    """No seam's mark exceeds the same measure taken halfway to the strand's next vertex (the
    plain band: the rasteriser's own anti-aliasing) by more than TICK."""
    at_seams = _ticks(img, view, seams, dirs, reach)
    plain = _ticks(img, view, seams + 0.5 * reach * dirs, dirs, 0.5 * reach)
    assert len(at_seams) >= 10, (what, len(at_seams))  # control: the seams were measured
    base = plain.max() if len(plain) else 0.0  # segments too short to measure halfway: none
    assert at_seams.max() <= base + TICK, (what, np.sort(at_seams)[-5:], base)


def test_the_png_tile_has_no_mark_at_its_seams(ctx, periodic) -> None:
    look = Look(style="interlaced", tile=True)
    img = render_image(periodic, look, (1000, 1000), ctx=ctx)
    _, window, view = tile_view(periodic, look, (1000, 1000))
    _check(img, view, *_seams(periodic, window), "tile")


@pytest.mark.parametrize("style", ["interlaced", "lines"])
def test_a_periods_png_has_no_mark_at_its_seams(ctx, periodic, style) -> None:
    look = Look(style=style, periods=(1, 1), line_width=0.3)
    size = (1400, 1400)
    window = design_window(periodic, look)
    view = fit_view(window, size, 0.0)
    img = render_image(periodic, look, size, window=window, view=view, ctx=ctx)
    _check(img, view, *_seams(periodic, window), f"periods, {style}")


def _rsvg(svg: str, size: tuple[int, int], tmp_path) -> np.ndarray:
    from PIL import Image

    src, out = tmp_path / "t.svg", tmp_path / "t.png"
    src.write_text(svg)
    w, h = size
    subprocess.run(
        ["rsvg-convert", "-w", str(w), "-h", str(h), str(src), "-o", str(out)], check=True
    )
    return np.asarray(Image.open(out).convert("RGB"))


@pytest.mark.skipif(shutil.which("rsvg-convert") is None, reason="rsvg-convert not installed")
def test_the_svg_pattern_repeated_2x2_has_no_mark_at_its_seams(periodic, tmp_path) -> None:
    # the README's use of the tile: any rectangle filled with url(#tile), here two periods each
    # way, so that the pattern's own edges lie inside the picture
    look = Look(style="interlaced", tile=True)
    lay, window, _ = tile_view(periodic, look, (800, 800))
    svg = design_svg(periodic, look)
    a, h = window[2], window[3]
    filled = re.compile(
        r'<rect x="[^"]*" y="[^"]*" width="[^"]*" height="[^"]*" fill="url\(#tile\)"/>'
    )
    assert filled.search(svg)
    svg = filled.sub(
        f'<rect x="0" y="{-2 * h}" width="{2 * a}" height="{2 * h}" fill="url(#tile)"/>', svg
    )
    svg = re.sub(r'viewBox="[^"]*"', f'viewBox="0 {-2 * h} {2 * a} {2 * h}"', svg, count=1)
    w_px, h_px = 2 * lay.size[0], 2 * lay.size[1]
    img = _rsvg(svg, (w_px, h_px), tmp_path)
    big = (0.0, 0.0, 2 * a, 2 * h)
    view = fit_view(big, (w_px, h_px), 0.0)
    _check(img, view, *_seams(periodic, big), "svg pattern")


def _edge_step(img: np.ndarray, at: int, axis: int) -> tuple[float, float]:
    """Mean colour step between neighbouring pixel columns (axis 1) or rows (axis 0): across
    index ``at`` (between at − 1 and at), and the median of all the others."""
    x = img[..., :3].astype(float)
    steps = np.abs(np.diff(x, axis=axis)).sum(-1).mean(axis=1 - axis)
    return float(steps[at - 1]), float(np.median(np.delete(steps, at - 1)))


def test_a_tile_repeated_2x2_is_as_smooth_across_its_edges_as_inside(ctx, periodic) -> None:
    look = Look(style="interlaced", tile=True)
    tile = render_image(periodic, look, (500, 500), ctx=ctx)
    lay, _, _ = tile_view(periodic, look, (500, 500))
    big = repeat_image(tile, lay, 2, 2)
    w, h = lay.size
    for at, axis in ((w, 1), (h, 0)):
        seam, inside = _edge_step(big, at, axis)
        assert seam <= 1.5 * inside + 4, (axis, seam, inside)
