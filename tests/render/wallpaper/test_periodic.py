"""Periodic designs drawn as wallpaper: windows fully covered, tiles that repeat without seams."""

import numpy as np
import pytest

from freeform.engine.complex.torus import torus_hex, torus_random
from freeform.engine.design.planar import build_design
from freeform.export.png import render_image
from freeform.export.svg import design_svg
from freeform.render.scene.compose import design_window, wallpaper_for
from freeform.render.scene.records import to_uint8
from freeform.render.style.look import Look
from freeform.render.style.palettes import PALETTES


def crossings_of_line(z, ptr, closed, axis, value):
    """Sorted coordinates (along the other axis) where strand polylines cross a line."""
    out = []
    for s in range(len(ptr) - 1):
        p = z[ptr[s] : ptr[s + 1]]
        a, b = (np.append(p, p[0])[:-1], np.roll(p, -1)) if closed[s] else (p[:-1], p[1:])
        ca, cb = (a.real, b.real) if axis == "x" else (a.imag, b.imag)
        hit = (ca - value) * (cb - value) < 0
        t = (value - ca[hit]) / (cb[hit] - ca[hit])
        q = a[hit] + t * (b[hit] - a[hit])
        out.append(q.imag if axis == "x" else q.real)
    return np.sort(np.concatenate(out)) if out else np.zeros(0)


@pytest.mark.parametrize("make", [lambda: torus_hex((6, 6)), lambda: torus_hex((5, 4))])
def test_the_tile_repeats_without_seams(make):
    """Strands cross the tile's left and right edges at the same heights, and its bottom and
    top edges at the same abscissae: the tile continues into its copies exactly."""
    d = build_design(make())
    look = Look(tile=True)
    x0, y0, x1, y1 = design_window(d, look)
    wp = wallpaper_for(d.structure, (x0, y0, x1, y1))
    z = wp.points(d.geometry.points)[wp.strand_vid]
    # lines just inside each edge of the tile and their copies a period on, just outside the
    # opposite edge (a generic offset: the symmetric lattice has vertices on the edges)
    eps = 0.0137 * (x1 - x0)
    for axis, lo, hi in (("x", x0, x1), ("y", y0, y1)):
        a = crossings_of_line(z, wp.strand_ptr, wp.closed, axis, lo + eps)
        b = crossings_of_line(z, wp.strand_ptr, wp.closed, axis, hi + eps)
        span = (y0, y1) if axis == "x" else (x0, x1)
        a, b = a[(a > span[0]) & (a < span[1])], b[(b > span[0]) & (b < span[1])]
        assert len(a) > 4 and len(a) == len(b)
        assert np.abs(a - b).max() < 1e-9


def test_the_tile_svg_is_one_period_with_its_lattice():
    d = build_design(torus_hex((6, 6)))
    svg = design_svg(d, Look(tile=True))
    w1, w2 = d.structure.packing.lattice
    head = svg.split("\n")[1]
    vb = [float(v) for v in head.split('viewBox="')[1].split('"')[0].split()]
    assert np.allclose(vb[2:], [w1[0], w2[1]])  # one rectangular period
    assert "data-lattice" in head


@pytest.mark.parametrize("make", [lambda: torus_hex((6, 6)), lambda: torus_random(60, 4)])
def test_a_wallpaper_window_is_covered_everywhere(ctx, make):
    """No gap in the wallpaper: every 16×16 block of the image holds pattern colours, and the
    background shows only in small slivers (inside the faces' colours it is never painted)."""
    d = build_design(make())
    img = render_image(d, Look(style="filled", periods=(2, 2)), (256, 256), ctx=ctx)[..., :3]
    bg = to_uint8(PALETTES["ivory-indigo"].background)[:3]
    is_bg = np.all(np.abs(img.astype(int) - bg) <= 2, axis=2)
    blocks = is_bg.reshape(16, 16, 16, 16).mean(axis=(1, 3))
    assert blocks.max() < 0.9  # no block is all background
    assert is_bg.mean() < 0.2
    # the corners of the window are pattern too: the copies reach past every edge
    for corner in (is_bg[:16, :16], is_bg[:16, -16:], is_bg[-16:, :16], is_bg[-16:, -16:]):
        assert corner.mean() < 0.9


def test_a_planar_design_is_not_stamped():
    from freeform.engine.complex.generators import hex_lattice

    d = build_design(hex_lattice((6, 6)))
    assert not d.periodic
    with pytest.raises(ValueError, match="planar .* no lattice"):  # nothing to stamp with
        wallpaper_for(d.structure, (0.0, 0.0, 1.0, 1.0))


def test_wallpapers_are_kept_per_structure_for_the_last_few_windows():
    """The wallpaper of a window is built once and kept on its structure (``derived``), for
    at most ``WALLPAPER_WINDOWS`` windows: panning through many windows holds no more."""
    from freeform.render.scene.compose import WALLPAPER_WINDOWS

    d = build_design(torus_hex((4, 4)))
    x0, y0, x1, y1 = design_window(d, Look())
    first = (x0, y0, x1, y1)
    assert wallpaper_for(d.structure, first) is wallpaper_for(d.structure, first)
    windows = [(x0 + k, y0, x1 + k, y1) for k in range(1, WALLPAPER_WINDOWS + 2)]
    built = [wallpaper_for(d.structure, w) for w in windows]
    kept = d.structure.derived.get(("compose", "wallpapers"), dict).entries
    assert list(kept) == [tuple(map(float, w)) for w in windows[-WALLPAPER_WINDOWS:]]
    assert wallpaper_for(d.structure, windows[-1]) is built[-1]
    assert wallpaper_for(d.structure, first) is not wallpaper_for(d.structure, windows[0])
