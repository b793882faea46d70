"""Interlaced bands and filled faces against hand-made strands, crossings and faces (GL)."""

from __future__ import annotations

import numpy as np
import pytest
from render_synthetic import square_weave, two_strands

from freeform.render import Background, Scene, View, render
from freeform.render.plane.interlace import (
    BandLayer,
    BandStyle,
    Faces,
    FillLayer,
    band_geometry,
    triangulate_faces,
)
from freeform.render.scene.records import rgba, to_uint8
from freeform.render.style.palettes import PALETTES, palette

BG, FILL, OUTLINE = "#ffffff", "#e0c890", "#202040"


def _bands_image(ctx, angle: float, gap_fill: str = "under", size: int = 120) -> tuple:
    strands, crossings = two_strands(angle, over=0)
    view = View(size, size, 10.0, (0.0, 0.0))  # 10 px per world unit
    style = BandStyle(0.6, 0.4, 0.15, fills=(FILL,), outline_color=OUTLINE, gap_fill=gap_fill)
    layer = BandLayer(band_geometry(strands, crossings, style), style)
    img = render(Scene((layer,), Background(BG)), (size, size), view=view, ctx=ctx)
    return img, view, style


def _colour_at(img: np.ndarray, view: View, pts: np.ndarray) -> np.ndarray:
    px = np.floor(view.world_to_pixel(pts)).astype(int)
    return img[px[:, 1], px[:, 0]]


@pytest.mark.parametrize("angle", [90.0, 60.0, 35.0, 125.0])
@pytest.mark.parametrize("gap_fill", ["under", "outline"])
def test_gap_is_cut_perpendicular_to_the_over_band(ctx, angle: float, gap_fill: str) -> None:
    """Along the under strand, by perpendicular distance d from the over strand's centre line:
    the over band's fill for |d| < w − outline, the gap (background, or outline colour) for
    w < |d| < w + gap·sin β, the under band's fill beyond: a shallow crossing's gap is
    narrowed by sin β (pattern.frag), so that it stays a thin line along the over band."""
    img, view, st = _bands_image(ctx, angle, gap_fill)
    w, gap, o = st.half_width, st.gap, st.outline
    px = 1.0 / view.scale
    a = np.radians(angle)
    along = np.array([np.cos(a), np.sin(a)])

    def on_under(d: np.ndarray) -> np.ndarray:  # points of the under centre line at height d
        return (d / np.sin(a))[:, None] * along

    for sign in (+1, -1):
        core = sign * np.linspace(0, w - o - 1.5 * px, 6)
        g = gap * abs(np.sin(a))  # the gap at this angle
        in_gap = sign * np.linspace(w + 1.0 * px, w + g - 1.0 * px, 4)
        beyond = sign * np.linspace(w + g + 1.5 * px, 4.5 * np.sin(a), 6)  # strands end at 5
        assert np.all(_colour_at(img, view, on_under(core)) == to_uint8(FILL))
        gap_colour = to_uint8(BG if gap_fill == "under" else OUTLINE)
        assert np.all(_colour_at(img, view, on_under(in_gap)) == gap_colour)
        assert np.all(_colour_at(img, view, on_under(beyond)) == to_uint8(FILL))
    # the under band keeps its outline on its long sides, away from the crossing
    side = np.array([-along[1], along[0]])
    far = 3.0 * along + (w - o / 2) * side
    assert np.abs(_colour_at(img, view, far[None]).astype(int) - to_uint8(OUTLINE)).max() <= 2


def test_over_band_is_whole_through_the_crossing(ctx) -> None:
    img, view, st = _bands_image(ctx, 60.0)
    # the strands end (butt, the outline across the end) at ±5
    lim = 5 - st.outline - 1.5 / view.scale
    xs = np.linspace(-lim, lim, 60)
    row = _colour_at(img, view, np.c_[xs, np.zeros_like(xs)])
    assert np.all(row == to_uint8(FILL))


@pytest.mark.parametrize("angle", [90.0])
def test_symmetric_crossing_renders_mirror_symmetric(ctx, angle: float) -> None:
    img, _, _ = _bands_image(ctx, angle, size=100)
    for flipped in (img[:, ::-1], img[::-1]):
        diff = np.abs(img.astype(int) - flipped)
        assert diff.max() <= 1 and (diff > 0).mean() < 0.01


def _weave_scene(
    pal_name: str = "zellige", fills: bool = True, distinct: bool = False, gap_fill: str = "outline"
) -> Scene:
    strands, crossings, faces = square_weave()
    pal = palette(pal_name)
    style = BandStyle.from_palette(pal, 0.07, 0.03, 0.015, per_strand=True, gap_fill=gap_fill)
    if distinct:
        style = BandStyle(
            0.07,
            0.03,
            0.015,
            fills=("#c03020", "#2050c0"),
            outline_color=pal.band_outline,
            gap_fill=gap_fill,
        )
    layers = [BandLayer(band_geometry(strands, crossings, style), style)]
    if fills:
        layers.insert(0, FillLayer.from_palette(faces, pal, by="kind"))
    return Scene(tuple(layers), Background(pal.background), bounds=(-1.6, -1.6, 1.6, 1.6))


def test_over_strand_is_on_top_at_every_crossing(ctx) -> None:
    strands, crossings, _ = square_weave()
    scene = _weave_scene(distinct=True)
    view = View(160, 160, 50.0, (0.0, 0.0))
    img = render(scene, (160, 160), view=view, ctx=ctx)
    fills = [to_uint8("#c03020"), to_uint8("#2050c0")]
    got = _colour_at(img, view, crossings.point)
    for j in range(crossings.count):
        assert np.array_equal(got[j], fills[crossings.over[j, 0]]), j


def _flat_neighbourhood(img: np.ndarray, r: int = 2) -> np.ndarray:
    """Pixels whose (2r+1)² neighbourhood has one colour (far from every edge)."""
    h, w = img.shape[:2]
    flat = np.ones((h - 2 * r, w - 2 * r), dtype=bool)
    centre = img[r : h - r, r : w - r]
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            flat &= np.all(img[r + dy : h - r + dy, r + dx : w - r + dx] == centre, axis=-1)
    out = np.zeros((h, w), dtype=bool)
    out[r : h - r, r : w - r] = flat
    return out


@pytest.mark.parametrize("name", sorted(PALETTES))
def test_filled_image_uses_only_palette_colours_away_from_edges(ctx, name: str) -> None:
    scene = _weave_scene(name)
    img = render(scene, (150, 150), ctx=ctx)
    flat = _flat_neighbourhood(img)
    assert flat.mean() > 0.6
    allowed = {tuple(to_uint8(c)) for c in palette(name).all_colors()}
    seen = {tuple(c) for c in np.unique(img[flat], axis=0)}
    assert seen <= allowed, seen - allowed
    assert len(seen) >= 3


def test_weave_is_symmetric_under_a_quarter_turn(ctx) -> None:
    img = render(_weave_scene(), (128, 128), view=View(128, 128, 37.0, (0.0, 0.0)), ctx=ctx)
    diff = np.abs(img.astype(int) - np.rot90(img))
    assert diff.max() <= 1 and (diff > 0).mean() < 0.01


def test_faces_alone_are_mirror_symmetric_away_from_edges(ctx) -> None:
    _, _, faces = square_weave()
    scene = Scene(
        (FillLayer.from_palette(faces, "ivory-indigo", by="parity"),), Background("#ffffff")
    )
    img = render(scene, (96, 96), view=View(96, 96, 30.0, (0.0, 0.0)), ctx=ctx)
    flat = _flat_neighbourhood(img, 1)
    mirrored = img[:, ::-1]
    both = flat & flat[:, ::-1]
    assert both.mean() > 0.8 and np.array_equal(img[both], mirrored[both])
    # MSAA's sample pattern is not mirror-symmetric, so edges may differ by a quarter pixel
    assert np.abs(img.astype(int) - mirrored).max() <= 64 + 1


@pytest.mark.parametrize("tile", [13, 40])
def test_tiled_weave_equals_untiled(ctx, tile: int) -> None:
    scene = _weave_scene()
    whole = render(scene, (90, 70), ctx=ctx)
    tiled = render(scene, (90, 70), tile=tile, ctx=ctx)
    diff = np.abs(whole.astype(int) - tiled)
    assert diff.max() <= 1, diff.max()


def test_shared_face_edges_show_no_background(ctx) -> None:
    """Two faces sharing an edge: MSAA splits the edge's samples, no background between."""
    faces = Faces.from_list(
        [[[-1, -1], [0, -1], [0.3, 1], [-1, 1]], [[0, -1], [1, -1], [1, 1], [0.3, 1]]],
        kind=[0, 1],
        parity=[0, 1],
    )
    scene = Scene(
        (FillLayer(faces, triangulate_faces(faces), np.array([rgba("#ff0000"), rgba("#0000ff")])),),
        Background("#00ff00"),
    )
    img = render(scene, (60, 60), view=View(60, 60, 25.0, (0.0, 0.0)), ctx=ctx)
    inner = img[12:48, 12:48]
    assert inner[..., 1].max() == 0  # not a trace of the green background inside


def test_triangulation_preserves_area() -> None:
    _, _, faces = square_weave()
    tris = triangulate_faces(faces)
    p = faces.points
    a, b, c = p[tris[:, 0]], p[tris[:, 1]], p[tris[:, 2]]
    area = 0.5 * np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]).sum()
    x, y = p[:, 0], p[:, 1]
    expected = 0.0
    for g in range(faces.count):
        s = slice(faces.ptr[g], faces.ptr[g + 1])
        expected += 0.5 * np.sum(x[s] * np.roll(y[s], -1) - np.roll(x[s], -1) * y[s])
    assert area == pytest.approx(expected, rel=1e-12)


def test_clips_are_on_the_under_strand_only() -> None:
    strands, crossings = two_strands(70.0, over=1)
    style = BandStyle(0.5, 0.2, 0.1)
    geo = band_geometry(strands, crossings, style)
    cut = geo.clip_hw > 0
    assert np.all(~cut[geo.strokes.line == 1]) and cut[geo.strokes.line == 0].sum() == 2
    np.testing.assert_allclose(geo.clip_hw[cut], 0.7)
    normal = geo.clip[cut][:, 2:]
    np.testing.assert_allclose(
        np.abs(normal @ [np.cos(np.radians(70)), np.sin(np.radians(70))]), 0.0, atol=1e-12
    )


def test_palettes_are_valid() -> None:
    for pal in PALETTES.values():
        for c in pal.all_colors():
            rgba(c)
        assert len(pal.parity) == 2 and len(pal.kind) == 3 and pal.band_fills
    with pytest.raises(KeyError, match="ivory-indigo"):
        palette("no-such")


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced"])
def test_composed_styles_paint_star_faces_by_kind(ctx, style: str) -> None:
    """The one design → scene path (``render.scene.compose``): the background at the image corner,
    and inside a star face (kind 0) the palette's star colour, unless lines only."""
    from freeform.engine.complex.generators import hex_lattice
    from freeform.engine.design.planar import build_structure, evaluate
    from freeform.engine.errors import ParameterError
    from freeform.engine.params import Params
    from freeform.render.scene.compose import scene_for
    from freeform.render.scene.view import fit_view
    from freeform.render.style.look import Look

    d = evaluate(build_structure(hex_lattice((4, 4))), Params())
    look = Look(style=style, palette="terracotta-turquoise")
    scene = scene_for(d, look)
    view = fit_view(scene.world_bounds(), (96, 96), look.margin)
    img = render(scene, (96, 96), view=view, ctx=ctx)
    pal = palette("terracotta-turquoise")
    assert np.array_equal(img[0, 0], to_uint8(pal.background))
    st = d.structure.strands
    stars = np.flatnonzero(np.asarray(st.face_kind) == 0)
    sizes = np.diff(st.face_ptr)[stars]
    g = stars[np.argmax(sizes)]  # the largest star: its centroid lies well inside it
    z = d.geometry.points[st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]].mean()
    u, v = np.floor(view.world_to_pixel(np.array([[z.real, z.imag]]))[0]).astype(int)
    expected = pal.background if style == "lines" else pal.kind[0]
    assert np.array_equal(img[v, u], to_uint8(expected))
    with pytest.raises(ParameterError):
        scene_for(d, Look(style="nope"))
