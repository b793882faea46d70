"""``--show complex,packing,patch`` (issue 11 item 6): the stages drawn over the motifs, in PNG,
SVG and the live path (the patch follows τ)."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.design import build_design, evaluate
from freeform.engine.errors import ParameterError
from freeform.engine.generators import delaunay
from freeform.engine.params import Params
from freeform.export.png import render_image
from freeform.export.svg import design_svg
from freeform.look import Look
from freeform.render.compose import composition_for, drawing_bounds, image_margin
from freeform.render.overlays import COLORS
from freeform.render.view import fit_view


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
    with pytest.raises(ParameterError, match="--show"):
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
    near = [np.abs(img[max(y - 1, 0) : y + 2, max(x - 1, 0) : x + 2] - blue).sum(-1).min()
            for x, y in px[inside]]  # fmt: skip
    # on the circle the blue shows (translucent over whatever lies beneath), on most samples
    assert np.mean(np.array(near) < 160) > 0.7


def test_the_svg_has_a_layer_per_stage(design) -> None:
    svg = design_svg(design, Look(show="complex,packing,patch"))
    for st in ("complex", "packing", "patch"):
        assert f'inkscape:label="show-{st}"' in svg
    assert 'vector-effect="non-scaling-stroke"' in svg
