"""The pattern layer (lines, fills, interlaced bands) on synthetic strands and real designs (GL).

Invariants first: the gap is cut perpendicular to the over band, real crossings show the gap,
fills use only palette colours, a mirror-symmetric design renders symmetric, PNG and SVG agree,
renders repeat exactly, tiles and the live path change nothing. Goldens last.
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from render_imagecheck import flat_core, pixel_centres
from svg_raster import rasterise

from freeform.engine.complex.generators import delaunay, square_lattice
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.export.png import render_image, write_png
from freeform.export.svg import design_svg
from freeform.render import Background, Scene, View, read_png, render
from freeform.render.gl.renderer import Target
from freeform.render.plane.layer import pattern_layer
from freeform.render.plane.live import LiveDrawing
from freeform.render.plane.runs import StrandNet
from freeform.render.scene.compose import scene_for, stroke_style, warm
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import PALETTES, palette
from freeform.render.style.stroke import StrokeStyle

from helpers import REPO

BG, FILL, OUTLINE = "#ffffff", "#e0c890", "#202040"
GOLDENS = REPO / "tests" / "render" / "goldens"


@pytest.fixture(scope="module")
def free():
    """A small freeform design (about ten rosettes)."""
    return evaluate(build_structure(delaunay(60, seed=1)), Params())


@pytest.fixture(scope="module")
def single():
    """One rosette of the square lattice (goldens)."""
    return evaluate(build_structure(square_lattice((4, 4))), Params())


@pytest.fixture(scope="module")
def square():
    """A square-lattice design: mirror symmetric about both axes through its centre."""
    return evaluate(build_structure(square_lattice((6, 6))), Params())


# --------------------------------------------------------------------- synthetic strands ---


def _two_strands(angle_deg: float):
    """Strand 0 along x through the origin (over), strand 1 at ``angle_deg`` (under)."""
    e = np.exp(1j * np.radians(angle_deg))
    pts = np.array([-5, 0, 5, -5 * e, 0, 5 * e], complex)
    net = StrandNet([0, 3, 6], np.arange(6), [False, False], [[0, 1]], [[1, 1]], [0, 1, 0, 0, 1, 0])
    return net, pts


def _bands(ctx, angle, gap_fill, size=120, scale=10.0):
    net, pts = _two_strands(angle)
    st = StrokeStyle(
        "bands", 0.6, outline=0.15, gap=0.4, gap_fill=gap_fill, fills=(FILL,), outline_color=OUTLINE
    )
    view = View(size, size, scale, (0.0, 0.0))
    img = render(
        Scene((pattern_layer(net, pts, st),), Background(BG)), (size, size), view=view, ctx=ctx
    )
    return img, view, st


def _at(img, view, pts) -> np.ndarray:
    px = np.floor(view.world_to_pixel(np.atleast_2d(pts))).astype(int)
    assert px.min() >= 0 and np.all(px < [img.shape[1], img.shape[0]]), "probe off the image"
    return img[px[:, 1], px[:, 0]]


@pytest.mark.parametrize("angle", [90.0, 60.0, 35.0, 125.0])
@pytest.mark.parametrize("gap_fill", ["under", "outline"])
def test_gap_is_cut_perpendicular_to_the_over_band(ctx, angle, gap_fill) -> None:
    """Along the under strand, by perpendicular distance d from the over strand's centre line:
    the over band's fill for |d| < w − outline, the gap (background or outline colour) for
    w < |d| < w + gap·sin β, the under band's fill beyond: a shallow crossing's gap is
    narrowed by sin β (pattern.frag), so that it stays a thin line along the over band."""
    img, view, st = _bands(ctx, angle, gap_fill)
    w, gap, o, px = st.half_width, st.gap, st.outline, 1.0 / view.scale
    a = np.radians(angle)
    along = np.array([np.cos(a), np.sin(a)])
    for sign in (+1, -1):
        core = sign * np.linspace(0, w - o - 1.5 * px, 6)
        g = gap * abs(np.sin(a))  # the gap at this angle
        in_gap = sign * np.linspace(w + 1.0 * px, w + g - 1.0 * px, 4)
        beyond = sign * np.linspace(w + g + 1.5 * px, 4.5 * np.sin(a), 6)
        on_under = lambda d: (d / np.sin(a))[:, None] * along  # noqa: E731
        assert np.all(_at(img, view, on_under(core)) == to_uint8(FILL))
        gap_colour = to_uint8(BG if gap_fill == "under" else OUTLINE)
        assert np.all(_at(img, view, on_under(in_gap)) == gap_colour)
        assert np.all(_at(img, view, on_under(beyond)) == to_uint8(FILL))
    # the over band is whole through the crossing (its ends, at ±5, carry the outline across),
    # and the under band keeps its outlines
    xs = np.linspace(-(5 - o - 1.5 * px), 5 - o - 1.5 * px, 50)
    assert np.all(_at(img, view, np.c_[xs, 0 * xs]) == to_uint8(FILL))
    for end in (-(5 - o / 2), 5 - o / 2):
        assert np.abs(_at(img, view, [end, 0.0]).astype(int) - to_uint8(OUTLINE)).max() <= 2
    side = np.array([-along[1], along[0]])
    far = 3.0 * along + (w - o / 2) * side
    assert np.abs(_at(img, view, far).astype(int) - to_uint8(OUTLINE)).max() <= 2


def test_translucent_strand_composites_once_at_its_joints(ctx) -> None:
    """A zig-zag strand in a translucent colour: the joints are split exactly between the two
    runs, so the eroded stroke is one flat colour (a seam or an overlap would show)."""
    z = np.array([-8 - 4j, -3 + 4j, 2 - 4j, 7 + 4j])
    net = StrandNet([0, 4], np.arange(4), [False], np.zeros((0, 2)), np.zeros((0, 2)), [0] * 4)
    st = StrokeStyle("lines", 1.0, color=(0.1, 0.3, 0.7, 0.5), cap="butt")
    view = View(96, 48, 4.5, (0.0, 0.0))
    img = render(
        Scene((pattern_layer(net, z, st),), Background("#ffffff")), (96, 48), view=view, ctx=ctx
    )
    centres = pixel_centres(96, 48)
    pts = view.world_to_pixel(np.stack([z.real, z.imag], 1))
    d = np.full(centres.shape[:2], np.inf)
    for p, q in zip(pts[:-1], pts[1:], strict=True):
        ab = q - p
        t = ((centres - p) @ ab) / (ab @ ab)
        off = np.abs((centres - p) @ np.array([-ab[1], ab[0]])) / np.hypot(*ab)
        d = np.minimum(d, np.where((t > 0.05) & (t < 0.95), off, np.inf))
    core = d < 4.5 - 1.0
    ok, dev = flat_core(img[..., :3], core, tol=1)
    assert core.sum() > 300 and ok, f"a joint blended twice or left a crack: {dev} levels"
    # the mitre tips are there: the stroke reaches above the joints' centre lines
    assert img[int(pts[1, 1]) - 3, int(pts[1, 0]), 0] < 200


# ------------------------------------------------------------------------- real designs ---


def _straight_reach(z, ids, k, step):
    """How far the strand runs straight from vertex k (direction ``step`` = ±1)."""
    j = k
    while 0 <= j + step < len(ids):
        a, b, c = z[ids[k]], z[ids[j]], z[ids[j + step]]
        if abs(((c - a).conjugate() * (b - a + (c - b))).imag) > 1e-9 * abs(c - a) ** 2:
            break
        if j != k and abs((((b - a).conjugate()) * (c - b)).imag) > 1e-9 * abs(c - a) ** 2:
            break
        j += step
    return abs(z[ids[j]] - z[ids[k]])


def _crossing_probes(design, n=40):
    """For up to n crossings: the crossing point, the under and over strands' unit directions
    there (complex), and how far the under strand runs straight on each side."""
    st = design.structure.strands
    z = design.geometry.points
    out = []
    rng = np.random.default_rng(0)
    for c in rng.permutation(len(st.cross_id))[:n]:
        dirs, reach = [], None
        for s, k in (st.under[c], st.over[c]):
            ids = st.ids[st.ptr[s] : st.ptr[s + 1]]
            if not (0 < k < len(ids) - 1):
                break
            v = z[ids[k + 1]] - z[ids[k - 1]]
            dirs.append(v / abs(v))
            if reach is None:
                reach = min(_straight_reach(z, ids, k, +1), _straight_reach(z, ids, k, -1))
        if len(dirs) == 2:
            out.append((z[st.cross_id[c]], dirs[0], dirs[1], reach))
    return out


@pytest.mark.parametrize("gap_fill", ["under", "outline"])
def test_real_crossings_show_the_gap(ctx, free, gap_fill) -> None:
    """At crossings of a real design, along the under strand, just beyond the over band: the
    background (gap 'under', no fills) or the outline colour (gap 'outline'); the over band's
    fill at the crossing; the under band's fill beyond the gap."""
    # finish none: every crossing of the structure
    look = Look(
        style="interlaced",
        band_width=0.2,
        outline=0.05,
        gap=0.1,
        gap_fill=gap_fill,
        fill_faces=False,
        finish="none",
    )
    st = stroke_style(free, look)
    pal = palette(look.palette)
    w, h = st.half_width, st.half_width + st.gap
    scale = 8.0 / st.gap  # the gap is 8 px wide
    probes = _crossing_probes(free)
    n = 128
    target = Target.offscreen(ctx, (n, n), 0)
    live = LiveDrawing(ctx, free.structure, look)
    checked = 0
    try:
        live.update(free)
        for c, u, o, reach in probes:
            sin_b = abs((u.conjugate() * o).imag)
            far = (h + 0.3 * st.gap) / sin_b
            if far + w / sin_b > reach or far * scale > 0.45 * n or sin_b < 0.5:
                # the under strand turns before the probes, they leave the view, or the gap
                # (narrowed by sin β) is under 4 px
                continue
            view = View(n, n, scale, (c.real, c.imag))
            live.draw(view, target)
            img = target.read()

            def colour(p, img=img, view=view):
                return _at(img, view, [[p.real, p.imag]])[0].astype(int)

            hb = w + st.gap * sin_b  # the gap narrowed by sin β
            for sign in (1, -1):
                mid_gap = c + sign * u * (0.5 * (w + hb)) / sin_b
                past_gap = c + sign * u * (hb + 0.3 * st.gap) / sin_b
                want = to_uint8(pal.background if gap_fill == "under" else pal.band_outline)
                assert np.abs(colour(mid_gap) - want).max() <= 2, (c, colour(mid_gap))
                assert np.abs(colour(past_gap) - to_uint8(pal.band_fills[0])).max() <= 2
            assert np.abs(colour(c) - to_uint8(pal.band_fills[0])).max() <= 2
            checked += 1
        assert checked >= 10
    finally:
        live.release()
        target.release()


def _flat(img: np.ndarray, r: int = 2) -> np.ndarray:
    """Pixels whose (2r+1)² neighbourhood has one colour (far from every edge)."""
    h, w = img.shape[:2]
    centre = img[r : h - r, r : w - r]
    flat = np.ones(centre.shape[:2], bool)
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            flat &= np.all(img[r + dy : h - r + dy, r + dx : w - r + dx] == centre, axis=-1)
    out = np.zeros((h, w), bool)
    out[r : h - r, r : w - r] = flat
    return out


@pytest.mark.parametrize("name", sorted(PALETTES))
@pytest.mark.parametrize("style", ["filled", "interlaced"])
def test_filled_image_uses_only_palette_colours(ctx, free, name, style) -> None:
    img = render_image(free, Look(style=style, palette=name), (200, 200), ctx=ctx)
    flat = _flat(img)
    assert flat.mean() > 0.35  # (the pared drawing fills less of the image than a square)
    allowed = {tuple(to_uint8(c)) for c in palette(name).all_colors()}
    seen = {tuple(c) for c in np.unique(img[flat], axis=0)}
    assert seen <= allowed, seen - allowed
    assert len(seen) >= 3


def test_square_lattice_packing_is_mirror_symmetric(square) -> None:
    from scipy.spatial import cKDTree

    s = square.structure
    x0, y0, x1, y1 = square.bounds()
    c = s.packing.centers[s.kept]
    seg = square.segments
    pts = np.concatenate([seg[:, :2], seg[:, 2:]])
    for flip in ((-1, 1), (1, -1)):
        centre = np.array([0.5 * (x0 + x1), 0.5 * (y0 + y1)])
        mc = (c - centre) * flip + centre
        assert cKDTree(c).query(mc)[0].max() < 1e-9
        mp = (pts - centre) * flip + centre
        assert cKDTree(pts).query(mp)[0].max() < 1e-9


@pytest.mark.parametrize("style", ["lines", "filled"])
def test_mirror_symmetric_design_renders_symmetric(ctx, square, style) -> None:
    """Left-right and up-down mirrors of the image agree (an interlaced drawing is not
    symmetric: a mirror swaps over and under)."""
    x0, y0, x1, y1 = square.bounds()
    view = View(120, 120, 110 / (x1 - x0), (0.5 * (x0 + x1), 0.5 * (y0 + y1)))
    # single-sampled: the geometry is symmetric, a 4× MSAA sample pattern is not
    img = render_image(square, Look(style=style), (120, 120), view=view, samples=0, ctx=ctx).astype(
        int
    )
    for mirrored in (img[:, ::-1], img[::-1]):
        diff = np.abs(img - mirrored)
        assert diff.max() <= 3 and (diff > 1).mean() < 0.01, (diff.max(), (diff > 1).mean())


@pytest.mark.parametrize(
    "style, extra",
    [
        ("lines", {}),
        ("filled", {}),
        ("interlaced", {}),
        ("interlaced", {"gap_fill": "under"}),
        ("interlaced", {"band_local": True}),
        ("interlaced", {"finish": "frame", "frame": "circle"}),
    ],
)
def test_png_and_svg_agree(ctx, free, style, extra) -> None:
    """The SVG, rasterised independently (tests/render/svg_raster.py) onto the PNG's pixel grid,
    matches the PNG except along anti-aliased edges."""
    look = Look(style=style, min_outline_px=0.0, **extra)  # world widths, as the SVG's
    size = (180, 180)
    fit = fit_view(scene_for(free, look).world_bounds(), size, look.margin)
    view = View(*size, 2.5 * fit.scale, fit.center)  # bands 2 px wide each side of the centre
    png = render_image(free, look, size, view=view, ctx=ctx)[..., :3].astype(float)
    ras = rasterise(design_svg(free, look), view, ss=3)
    rows = np.flatnonzero(ras.sum(axis=(1, 2)) > 0)  # inside the SVG's (tighter) viewBox
    png, ras = png[rows[1] : rows[-1]], ras[rows[1] : rows[-1]]
    diff = np.abs(png - ras).max(axis=-1)
    assert diff.mean() < 6 and (diff > 60).mean() < 0.02, (diff.mean(), (diff > 60).mean())
    # and so does the ink of each colour over the background (anti-aliased pixels count by
    # their coverage)
    pal = palette(look.palette)
    # over what the colours are drawn on: bands (and their outlines) lie on the band fill, which
    # differs from the background since the palettes' contrast checks (test_palettes.py)
    ground = pal.band_fills[0] if style == "interlaced" else pal.background
    bg = to_uint8(ground)[:3].astype(float)
    for col in (pal.line, pal.kind[0], pal.band_outline):
        a, b = _ink(png, bg, to_uint8(col)[:3]), _ink(ras, bg, to_uint8(col)[:3])
        assert abs(a - b) <= 0.05 * max(a, b) + 0.002, (col, a, b)


def _ink(img: np.ndarray, bg: np.ndarray, col: np.ndarray) -> float:
    """Mean coverage of colour ``col`` over ``bg``: pixels on the segment bg–col in RGB (within 20
    levels) count by where they lie on it."""
    v = col.astype(float) - bg
    alpha = np.clip(((img - bg) @ v) / (v @ v), 0.0, 1.0)
    off = np.linalg.norm(img - bg - alpha[..., None] * v, axis=-1)
    return float(np.where(off < 20, alpha, 0.0).mean())


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced", "deviation"])
def test_identical_input_gives_identical_output(ctx, free, style, tmp_path) -> None:
    look = Look(style=style)
    a = render_image(free, look, (90, 70), ctx=ctx)
    b = render_image(free, look, (90, 70), ctx=ctx)
    assert np.array_equal(a, b)
    write_png(free, look, tmp_path / "a.png", (90, 70), ctx=ctx)
    write_png(free, look, tmp_path / "b.png", (90, 70), ctx=ctx)
    assert (tmp_path / "a.png").read_bytes() == (tmp_path / "b.png").read_bytes()
    assert np.array_equal(read_png(tmp_path / "a.png"), a)
    assert design_svg(free, look) == design_svg(free, look)


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced", "deviation"])
def test_tiles_leave_no_seam(ctx, free, style) -> None:
    """Tiles draw the same full-image pixel coordinates. Interpolation is set up per tile, so a
    value may round the other way (one level, in a few pixels), and a pixel centre exactly on a
    face edge may fall to the other face; nothing more, and nothing along the tile borders."""
    look = Look(style=style)
    whole = render_image(free, look, (130, 97), ctx=ctx).astype(int)
    for tile in (16, 45):
        tiled = render_image(free, look, (130, 97), tile=tile, ctx=ctx)
        diff = np.abs(whole - tiled).max(axis=-1)
        # (faces are multisampled: a sample exactly on a face edge may fall either way too)
        assert (diff > 0).mean() < 2e-3 and (diff > 1).mean() < 6e-4, (diff.max(), tile)
        border = np.zeros_like(diff, bool)
        border[tile - 1 :: tile] = border[tile::tile] = True
        border[:, tile - 1 :: tile] = border[:, tile::tile] = True
        assert (diff[border] > 1).sum() <= 4  # a few edge samples, no seam line (~3000 px)


def test_live_drawing_follows_the_design(ctx, free) -> None:
    """LiveDrawing: after update(B) it draws what a fresh render of B gives, into an offscreen
    target and into a wrapped framebuffer (the viewer's window path)."""
    s = free.structure
    other = evaluate(s, Params(tau=0.72, theta_deg=66.0))
    look = Look(style="interlaced")
    size = (96, 80)
    with LiveDrawing(ctx, s, look) as live:
        live.update(free)
        live.update(other)
        view = fit_view(scene_for(other, look).world_bounds(), size, look.margin)
        target = Target.offscreen(ctx, size, 0)
        fbo = ctx.simple_framebuffer(size)
        try:
            live.draw(view, target)
            got = target.read()
            window = Target.window(ctx, fbo)
            live.draw(view, window)
            got_window = window.read()
        finally:
            target.release()
            fbo.release()
        assert live.bounds() == scene_for(other, look).world_bounds()
    want = render_image(other, look, size, view=view, samples=0, ctx=ctx)  # the targets': none
    assert np.array_equal(got, want) and np.array_equal(got_window, want)
    with pytest.raises(ValueError):
        LiveDrawing(ctx, s, look).update(evaluate(build_structure(delaunay(60, seed=2)), Params()))


def _buffers(layer) -> tuple:
    """The run and face-vertex buffers of a prepared layer (None where it has none)."""
    return (
        None if layer.strokes is None else layer.strokes.buf,
        None if layer.faces is None else layer.faces.pos,
    )


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced", "deviation"])
def test_live_update_uploads_coordinates_only(ctx, free, style, monkeypatch) -> None:
    """Every style, ``deviation`` included: after the first frame, ``update`` prepares nothing
    (the prepared scene and its buffers stay the same objects; ``Renderer.prepare`` is not
    called again) and the picture equals a fresh render of the new design."""
    s = free.structure
    other = evaluate(s, Params(tau=0.72, theta_deg=66.0))
    look = Look(style=style)
    size = (96, 80)
    view = fit_view(scene_for(other, look).world_bounds(), size, look.margin)
    target = Target.offscreen(ctx, size, 0)
    try:
        with LiveDrawing(ctx, s, look) as live:
            live.update(free)
            prepared = live.prepared
            buffers = [_buffers(layer) for layer in prepared.layers]
            live.draw(view, target)
            before = target.read()

            def no_prepare(scene):
                raise AssertionError("update prepared the scene anew")

            monkeypatch.setattr(live.renderer, "prepare", no_prepare)
            live.update(other)
            live.draw(view, target)
            got = target.read()
            assert live.prepared is prepared
            assert [_buffers(layer) for layer in prepared.layers] == buffers
    finally:
        target.release()
    monkeypatch.undo()
    want = render_image(other, look, size, view=view, samples=0, ctx=ctx)  # the targets': none
    assert np.array_equal(got, want)
    assert not np.array_equal(before, want)  # the frame did change


@pytest.mark.parametrize("style", ["interlaced", "deviation"])
def test_warm_leaves_the_first_frame_nothing_to_compute(style, monkeypatch) -> None:
    """``compose.warm`` (for the viewer's builder thread) computes the per-structure data; a
    composition made afterwards, and its first frame, build no runs and measure no ℓ."""
    import freeform.render.plane.runs as runs_module
    import freeform.render.scene.compose as compose

    s = build_structure(delaunay(60, seed=4))
    d = evaluate(s, Params())
    look = Look(style=style)
    warm(s, look)

    def refuse(*args, **kw):
        raise AssertionError("computed again after warm")

    monkeypatch.setattr(compose, "build_runs", refuse)
    monkeypatch.setattr(runs_module, "build_runs", refuse)
    monkeypatch.setattr(compose, "evaluate_motifs", refuse)
    layers = compose.Composition(s, look).pattern_layers(d)
    assert layers[0].runs.count > 0
    assert compose.structure_ell(s) == s.derived.get(("compose", "ell"), refuse)


def test_live_drawing_follows_strands_that_bend(ctx, free) -> None:
    """Frames where the filler fallback bends strands at midpoints: the live path splits the
    runs there and draws what a fresh render draws."""
    s = free.structure
    bent = next(
        d
        for d in (evaluate(s, Params(tau=t, theta_deg=a)) for t in (0.7, 0.6) for a in (80, 89))
        if d.geometry.broken_fillers
    )
    look = Look(style="lines")
    size = (96, 96)
    view = fit_view(scene_for(bent, look).world_bounds(), size, look.margin)
    target = Target.offscreen(ctx, size, 0)
    try:
        with LiveDrawing(ctx, s, look) as live:
            live.update(free)
            live.update(bent)
            live.draw(view, target)
            got = target.read()
    finally:
        target.release()
    assert np.array_equal(got, render_image(bent, look, size, view=view, samples=0, ctx=ctx))


# ------------------------------------------------------------------------------ goldens ---


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced", "deviation"])
def test_golden_images(ctx, single, style, tmp_path) -> None:
    """Small reference renders, compared with a tolerance on the one renderer they were made
    with (Mesa llvmpipe); FREEFORM_REGEN_GOLDENS=1 rewrites them. A diff image is written on
    failure."""
    from freeform.render.png import write_png as write_rgba

    img = render_image(single, Look(style=style), (128, 128), ctx=ctx)
    path = GOLDENS / f"rosette-{style}.png"
    if os.environ.get("FREEFORM_REGEN_GOLDENS") == "1":
        GOLDENS.mkdir(exist_ok=True)
        write_rgba(path, img)
        pytest.skip(f"regenerated {path.name}")
    if "llvmpipe" not in str(ctx.info["GL_RENDERER"]):
        pytest.skip(f"goldens are compared on llvmpipe only, not {ctx.info['GL_RENDERER']}")
    want = read_png(path)
    diff = np.abs(img.astype(int) - want.astype(int)).max(axis=-1)
    if diff.max() > 8 or (diff > 2).mean() > 0.005:
        out = tmp_path / f"diff-{style}.png"
        grey = np.repeat(np.clip(diff * 8, 0, 255).astype(np.uint8)[..., None], 4, axis=-1)
        grey[..., 3] = 255
        write_rgba(out, np.concatenate([img, want, grey], axis=1))
        frac = (diff > 2).mean()
        pytest.fail(
            f"{style}: {frac:.2%} of pixels differ (max {diff.max()}); got | want | diff: {out}"
        )


def test_thin_bands_keep_their_mean_colour(ctx, free, monkeypatch) -> None:
    """Bands thinner than a pixel and a half are drawn as lines in their mean colour: the image
    keeps the exact drawing's mean colour and ink."""
    import freeform.render.plane.thin_bands as thin_bands

    # world widths (the pixel minimum of the outline changes the exact drawing's mean colour;
    # the thin path then draws the outline's share at that width: test_legible.py)
    look = Look(style="interlaced", fill_faces=False, min_outline_px=0.0)
    size = (100, 100)
    assert (
        stroke_style(free, look).half_width
        * fit_view(scene_for(free, look).world_bounds(), size, look.margin).scale
        < thin_bands.LOD_BAND_PX
    )
    thin = render_image(free, look, size, ctx=ctx).astype(float)
    monkeypatch.setattr(thin_bands.ThinBands, "thin_px", 0.0)  # the exact path
    exact = render_image(free, look, size, ctx=ctx).astype(float)
    assert np.abs(thin.mean(axis=(0, 1)) - exact.mean(axis=(0, 1))).max() < 1.5
    ink = lambda im: (np.abs(im - im[0, 0]).max(-1) > 8).mean()  # noqa: E731
    # (0.15: the band fill now differs from the ground, as the palettes' contrast checks ask,
    # so the exact bands' anti-aliased edges add a little ink that a mean-colour line has not)
    assert abs(ink(thin) - ink(exact)) < 0.15 * ink(exact)


def test_a_shallow_crossing_keeps_a_thin_gap(ctx) -> None:
    """The gap's area (outline-coloured pixels it adds, gap 'outline') at a 20° crossing is
    about that of a right-angled one: it is narrowed by sin β, not a long dark wedge."""

    def gap_area(angle, gap):
        net, pts = _two_strands(angle)
        st = StrokeStyle(
            "bands",
            0.6,
            outline=0.15,
            gap=gap,
            gap_fill="outline",
            fills=(FILL,),
            outline_color=OUTLINE,
        )
        view = View(200, 200, 10.0, (0.0, 0.0))
        img = render(
            Scene((pattern_layer(net, pts, st),), Background(BG)), (200, 200), view=view, ctx=ctx
        )[..., :3].astype(int)
        return np.abs(img - to_uint8(OUTLINE)[:3]).max(axis=-1).__le__(40).sum()

    right = gap_area(90.0, 0.4) - gap_area(90.0, 0.0)
    shallow = gap_area(20.0, 0.4) - gap_area(20.0, 0.0)
    assert right > 20  # the control: the gap shows
    assert shallow < 1.3 * right, (shallow, right)
