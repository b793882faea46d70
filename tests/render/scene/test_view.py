"""World → pixel transform and tiling (no GL)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from freeform.render.scene.view import View, fit_view

finite = st.floats(-1e3, 1e3, allow_nan=False)


@given(st.integers(1, 500), st.integers(1, 500), st.floats(0.01, 100), finite, finite)
def test_world_pixel_round_trip(w: int, h: int, scale: float, cx: float, cy: float) -> None:
    view = View(w, h, scale, (cx, cy))
    pts = np.random.default_rng(0).normal(size=(20, 2)) * 50 + (cx, cy)
    back = view.pixel_to_world(view.world_to_pixel(pts))
    np.testing.assert_allclose(back, pts, rtol=1e-9, atol=1e-9 * (1 + abs(cx) + abs(cy)))


def test_y_up_in_world_is_rows_down_in_image() -> None:
    view = View(10, 10, 1.0, (0.0, 0.0))
    top, bottom = view.world_to_pixel(np.array([[0.0, 4.0], [0.0, -4.0]]))
    assert top[1] < bottom[1]
    assert view.world_to_pixel(np.array([[0.0, 0.0]]))[0].tolist() == [5.0, 5.0]


@given(
    finite,
    finite,
    st.floats(0.0, 100),
    st.floats(0.0, 100),
    st.integers(2, 400),
    st.integers(2, 400),
    st.floats(0.0, 0.45),
)
def test_fit_keeps_aspect_and_fits_inside_margin(x0, y0, ww, wh, w, h, margin) -> None:
    view = fit_view((x0, y0, x0 + ww, y0 + wh), (w, h), margin)
    corners = view.world_to_pixel(np.array([[x0, y0], [x0 + ww, y0 + wh]]))
    pad = margin * min(w, h)
    tol = 1e-6 * (1 + view.scale * (abs(x0) + abs(y0) + ww + wh))
    assert corners[:, 0].min() >= pad - tol and corners[:, 0].max() <= w - pad + tol
    assert corners[:, 1].min() >= pad - tol and corners[:, 1].max() <= h - pad + tol
    ww, wh = (x0 + ww) - x0, (y0 + wh) - y0  # the extents as floats actually see them
    if ww > 1e-9 and wh > 1e-9:  # the rectangle touches the margin on one axis (it is maximal)
        used = max(view.scale * ww / (w - 2 * pad), view.scale * wh / (h - 2 * pad))
        assert used == pytest.approx(1.0, rel=1e-9)


def test_fit_centres_the_rectangle() -> None:
    view = fit_view((2.0, 1.0, 4.0, 2.0), (300, 100), margin=0.1)
    centre = view.world_to_pixel(np.array([[3.0, 1.5]]))[0]
    assert centre.tolist() == [150.0, 50.0]
    assert view.scale == pytest.approx(80.0)  # 100 px high minus 2 × 10 px for 1 world unit


def test_degenerate_bounds_and_bad_input() -> None:
    assert fit_view((1.0, 1.0, 1.0, 1.0), (10, 10)).scale == 1.0
    assert fit_view((0.0, 0.0, 2.0, 0.0), (100, 10), margin=0.0).scale == 50.0
    with pytest.raises(ValueError):
        fit_view((1.0, 0.0, 0.0, 1.0), (10, 10))
    with pytest.raises(ValueError):
        fit_view((0.0, 0.0, 1.0, 1.0), (10, 10), margin=0.5)
    with pytest.raises(ValueError):
        View(0, 10, 1.0, (0.0, 0.0))


@given(st.integers(1, 60), st.integers(1, 60), st.integers(1, 25), st.integers(1, 25))
def test_tiles_cover_every_pixel_once(w: int, h: int, tw: int, th: int) -> None:
    view = View(w, h, 1.0, (0.0, 0.0))
    count = np.zeros((h, w), dtype=int)
    for t in view.tiles((tw, th)):
        assert 1 <= t.w <= tw and 1 <= t.h <= th
        count[t.y0 : t.y0 + t.h, t.x0 : t.x0 + t.w] += 1
        gx, gy = view.gl_origin(t)
        assert gx == t.x0 and gy + t.h == h - t.y0  # bottom-left corner in y-up pixels
    assert np.all(count == 1)
