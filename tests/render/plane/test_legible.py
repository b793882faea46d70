"""Legible bands: outlines never thinner than about a device pixel.

At the README's first command (300 points, 1600 px) the 0.05 ℓ outline is under half a pixel;
drawn at its world width it fades to a grey that never reaches the palette's outline colour.
With ``Look.min_outline_px`` it is drawn at least a pixel wide, so its darkest pixels are the
outline colour, in every palette and at any size; the control (``min_outline_px=0``) shows the
thin grey line that results without it.
"""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.png import render_image
from freeform.render.scene.compose import drawing_bounds, image_margin, stroke_style
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import PALETTES, palette

#: levels (of 255) within which a pixel counts as the outline colour
NEAR = 6


@pytest.fixture(scope="module")
def readme():
    return build_design(delaunay(300, 0, "blue"))


def _outline_fraction(img, look) -> float:
    want = to_uint8(palette(look.palette).band_outline)[:3].astype(int)
    d = np.abs(img[..., :3].astype(int) - want).max(axis=-1)
    return float((d <= NEAR).mean())


@pytest.mark.parametrize("name", sorted(PALETTES))
def test_outlines_reach_the_palette_colour_at_1600_px(ctx, readme, name) -> None:
    look = Look(style="interlaced", palette=name, fill_faces=False)
    img = render_image(readme, look, (1600, 1600), ctx=ctx)
    assert _outline_fraction(img, look) > 0.003


def test_the_control_thin_outline_fades(ctx, readme) -> None:
    look = Look(style="interlaced", fill_faces=False, min_outline_px=0.0)
    img = render_image(readme, look, (1600, 1600), ctx=ctx)
    assert _outline_fraction(img, look) < 0.0005


@pytest.mark.parametrize("size", [600, 3000])
def test_outline_width_in_pixels_holds_at_any_size(ctx, readme, size) -> None:
    """At a small size the outline is a pixel; at a large one its world width (several px)."""
    look = Look(style="interlaced", fill_faces=False)
    st = stroke_style(readme, look)
    view = fit_view(drawing_bounds(readme, look), (size, size), image_margin(readme, look))
    hw, o, _ = st.band_px(view.scale)
    # a pixel on each side of a ribbon, or a line all outline at least a pixel wide
    assert (o >= look.min_outline_px and hw >= o) or (o == hw and 2 * hw >= look.min_outline_px)
    img = render_image(readme, look, (size, size), ctx=ctx)
    assert _outline_fraction(img, look) > 0.002
