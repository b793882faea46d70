"""``--show complex,packing,patch``: the stages drawn over the motifs, in PNG,
SVG and the live path (the patch follows τ)."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design, evaluate
from freeform.engine.errors import ParameterError
from freeform.engine.params import Params
from freeform.export.png import render_image
from freeform.export.svg import design_svg
from freeform.render.scene.compose import composition_for, drawing_bounds, image_margin
from freeform.render.scene.overlays import COLORS
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(60, 3, "blue"))


def test_the_stages_are_layers_in_order(design) -> None:
    comp = composition_for(design, Look(show="complex,patch"))
    assert comp.names == ("pattern", "show-complex", "show-patch")
    cx = design.structure.complex
    edges = {frozenset(e) for f in cx.faces for e in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    assert len(comp.layers[1].net.closed) == len(edges)
    # the patch layer follows τ frame by frame; the complex does not move
    other = evaluate(design.structure, Params(tau=0.7))
    f0, f1 = comp.frame(design), comp.frame(other)
    assert np.array_equal(f0[1].points, f1[1].points)
    assert np.allclose(f1[2].points, design.structure.patch.points(0.7))
    assert not np.allclose(f0[2].points, f1[2].points)
    with pytest.raises(
        ParameterError, match="^show: no stage .nope."
    ):  # the field; the CLI: --show
        Look(show="complex,nope").validated()


def test_circles_are_drawn_where_the_packing_is(ctx, design) -> None:
    look = Look(style="lines", show="packing")
    size = (500, 500)
    img = render_image(design, look, size, ctx=ctx)[..., :3].astype(float)
    view = fit_view(drawing_bounds(design, look), size, image_margin(design, look))
    pk = design.structure.packing
    v = np.flatnonzero(design.structure.kept)[0]
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    ring = pk.centers[v] + pk.radii[v] * np.c_[np.cos(t), np.sin(t)]
    px = np.floor(view.world_to_pixel(ring)).astype(int)
    inside = (px >= 0).all(axis=1) & (px < 500).all(axis=1)
    blue = np.array(COLORS["packing"][:3]) * 255
    near = [
        np.abs(img[max(y - 1, 0) : y + 2, max(x - 1, 0) : x + 2] - blue).sum(-1).min()
        for x, y in px[inside]
    ]
    # on the circle the blue shows (translucent over whatever lies beneath), on most samples
    assert np.mean(np.array(near) < 160) > 0.7


def test_the_svg_has_a_layer_per_stage(design) -> None:
    svg = design_svg(design, Look(show="complex,packing,patch"))
    for st in ("complex", "packing", "patch"):
        assert f'inkscape:label="show-{st}"' in svg
    assert 'vector-effect="non-scaling-stroke"' in svg


# ---- --show-mode over|under|instead and --show in any order ----


def _rgb(c) -> np.ndarray:
    from freeform.render.scene.records import rgba

    return np.asarray(rgba(c)[:3], float) * 255


def _solid(img: np.ndarray, color: np.ndarray, tol: float = 6.0) -> np.ndarray:
    """Pixels whose whole 3x3 neighbourhood is ``color`` (inside a region, away from edges)."""
    near = np.abs(img - color).max(-1) <= tol
    core = near.copy()
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            core &= np.roll(np.roll(near, dy, 0), dx, 1)
    return core


def test_show_takes_any_order_and_subset() -> None:
    from freeform.cli.args import look_from_args
    from freeform.cli.main import build_parser

    assert Look(show="patch, complex").validated().show == "complex,patch"
    assert Look(show="none").validated().show == "none"
    a = build_parser().parse_args(
        ["render", "-o", "x.png", "--show", "patch,packing", "--show-mode", "instead"]
    )
    look = look_from_args(a)
    assert (look.show, look.show_mode) == ("packing,patch", "instead")
    with pytest.raises(ParameterError, match="--show: no stage 'circles'"):
        look_from_args(build_parser().parse_args(["render", "-o", "x.png", "--show", "circles"]))


def test_the_modes_order_the_layers(design) -> None:
    names = lambda **k: composition_for(design, Look(show="complex", **k)).names  # noqa: E731
    assert names(show_mode="over") == ("pattern", "show-complex")
    assert names(show_mode="under") == ("faces", "show-complex", "pattern")
    assert names(show_mode="instead") == ("show-complex",)
    assert names(show_mode="under", fill_faces=False) == ("show-complex", "pattern")
    comp = composition_for(design, Look(show="complex", show_mode="under"))
    assert comp.layers[0].stroke is None and comp.layers[2].faces is None
    svg = design_svg(design, Look(show="complex", show_mode="instead"))
    assert 'inkscape:label="show-complex"' in svg and 'inkscape:label="strands"' not in svg


def test_instead_draws_no_motif(ctx, design) -> None:
    size = (400, 400)
    over = render_image(design, Look(show="complex"), size, ctx=ctx)[..., :3].astype(float)
    alone = Look(show="complex", show_mode="instead")
    instead = render_image(design, alone, size, ctx=ctx)[..., :3].astype(float)
    comp = composition_for(design, Look(show="complex"))
    shown = comp.layers[0].faces.colors
    colors = {tuple(np.round(c[:3] * 255)) for c in shown[shown[:, 3] > 0]}
    colors.add(tuple(_rgb(comp.layers[0].stroke.fills[0])))  # the band fill
    bg = _rgb(comp.scene(design).background.color)
    colors = [np.array(c) for c in colors if np.abs(np.array(c) - bg).max() > 12]
    assert colors
    for c in colors:  # every motif colour shows in the over render, none with instead
        assert _solid(over, c).sum() > 0
        assert _solid(instead, c).sum() == 0
    red = np.array(COLORS["complex"][:3]) * 255
    assert (np.abs(instead - red).sum(-1) < 160).sum() > 100  # the complex is drawn


def test_under_puts_the_stages_beneath_the_bands(ctx, design) -> None:
    size = (900, 900)  # bands several pixels wide
    plain = render_image(design, Look(), size, ctx=ctx)[..., :3].astype(float)
    under = render_image(design, Look(show="complex", show_mode="under"), size, ctx=ctx)
    over = render_image(design, Look(show="complex"), size, ctx=ctx)
    under, over = under[..., :3].astype(float), over[..., :3].astype(float)
    fill = _rgb(composition_for(design, Look()).layers[0].stroke.fills[0])
    band = _solid(plain, fill)  # inside the bands of the plain drawing
    assert band.sum() > 500
    # over: the complex's lines cross the bands; under: the bands hide them
    assert (np.abs(over - plain).max(-1)[band] > 40).sum() > 20
    assert (np.abs(under - plain).max(-1)[band] > 40).sum() == 0
    # and under still shows the complex, over the faces between the bands
    assert (np.abs(under - plain).max(-1)[~band] > 40).sum() > 100
