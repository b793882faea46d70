"""Pan and zoom keep the picture under the cursor; the fitted camera is the headless renderer's."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from freeform.render.scene.view import fit_view
from freeform.viewer import camera
from freeform.viewer.camera import MAX_ZOOM, Camera, fit, pan, zoom_about

SIZE = (640, 400)
pixels = st.tuples(st.floats(0, SIZE[0]), st.floats(0, SIZE[1]))


@given(pixel=pixels, factor=st.floats(0.2, 5.0))
def test_zoom_keeps_the_world_point_under_the_cursor(pixel, factor):
    c = Camera(30.0, (1.5, -2.0), True, 30.0)
    before = c.view(SIZE).pixel_to_world([pixel])[0]
    z = zoom_about(c, SIZE, pixel, factor)
    after = z.view(SIZE).pixel_to_world([pixel])[0]
    np.testing.assert_allclose(after, before, atol=1e-9)
    assert z.scale == pytest.approx(30.0 * factor) and not z.fitted


@given(pixel=pixels, delta=st.tuples(st.floats(-300, 300), st.floats(-300, 300)))
def test_pan_moves_the_picture_with_the_cursor(pixel, delta):
    c = Camera(12.0, (0.0, 3.0), True, 12.0)
    world = c.view(SIZE).pixel_to_world([pixel])[0]
    p = pan(c, delta)
    moved = (pixel[0] + delta[0], pixel[1] + delta[1])
    np.testing.assert_allclose(p.view(SIZE).pixel_to_world([moved])[0], world, atol=1e-9)
    assert not p.fitted


def test_zoom_is_clamped_relative_to_the_fitted_scale():
    c = Camera(10.0, (0.0, 0.0), True, 10.0)
    for _ in range(200):
        c = zoom_about(c, SIZE, (10.0, 10.0), 2.0)
    assert c.scale == pytest.approx(10.0 * MAX_ZOOM)


def test_fit_without_a_panel_is_the_headless_renderers_view():
    bounds, margin = (-3.0, -1.0, 5.0, 2.5), 0.04
    c = fit(bounds, SIZE, margin)
    v = fit_view(bounds, SIZE, margin)
    assert (c.scale, c.center, c.fitted) == (v.scale, v.center, True)


def test_fit_beside_a_panel_centres_the_design_in_the_free_part():
    bounds = (0.0, 0.0, 2.0, 2.0)
    c = fit(bounds, SIZE, 0.0, left_px=240.0)
    u = c.view(SIZE).world_to_pixel([[1.0, 1.0]])[0]
    assert u[0] == pytest.approx(240.0 + (SIZE[0] - 240.0) / 2)
    assert c.scale == pytest.approx(min(SIZE[0] - 240.0, SIZE[1]) / 2.0)


def test_the_fit_zooms_in_to_where_bands_read_as_bands() -> None:
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_design
    from freeform.render.scene.compose import drawing_bounds
    from freeform.render.style.band_widths import band_widths_px
    from freeform.render.style.look import Look
    from freeform.render.style.resolved import resolve_style

    design, look = build_design(delaunay(300, seed=1)), Look()
    bounds = drawing_bounds(design, look)
    least = camera.legible_scale(design, look)
    plain = camera.fit(bounds, (1280, 720), look.margin, 340.0)
    shown = camera.fit(bounds, (1280, 720), look.margin, 340.0, least)
    assert shown.scale == pytest.approx(least) and least > plain.scale  # zoomed in ...
    assert shown.fit_scale == plain.scale and shown.fitted  # ... from the true fit
    assert shown.center[1] == pytest.approx(plain.center[1])  # about the same centre
    st = resolve_style(look, design.structure).stroke

    def drawn(scale):
        return band_widths_px(st.half_width * scale, st.outline * scale, 0.0, st.min_px)

    hw, o, _ = drawn(shown.scale)
    assert o < hw and 2 * hw >= 4.0  # a ribbon: outline, a core, outline
    hw, o, _ = drawn(plain.scale)
    assert o == hw  # control: at the plain fit, a line of the outline colour
    assert camera.legible_scale(design, Look(style="lines")) == 0.0
