"""Strokes on the globe are foreshortened (globe_stroke.glsl's globe_width_k): their widths
follow the square root of the projection's area scale, so the rim carries about the ink of the
centre instead of piling its strokes into a dark ring (the widths kept in pixels gave the rim
1.9 times the centre's ink for lines and 1.5 times for bands, measured on ``sphere --points
300`` at 1280×720)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freeform.engine.params import Params
from freeform.render.globe.draw import globe_straight, render_globe
from freeform.render.globe.view import GlobeView
from freeform.render.style.look import Look
from freeform.sources import Source, load_globe

SIZE = (480, 480)


@pytest.fixture(scope="module")
def sphere():
    from freeform.engine.design.sphere import sphere_design

    return sphere_design(load_globe(Source(complex="sphere", points=300)), Params())


def _lum(sphere, look, view, p3=None) -> np.ndarray:
    st = sphere.structure
    p3 = sphere.geometry.points3 if p3 is None else p3
    img = render_globe(st.strands, p3, look, view, straight=globe_straight(st))
    return img[..., :3].astype(float).mean(axis=2)


@pytest.mark.parametrize("style", ["lines", "interlaced"])
def test_the_rim_carries_about_the_ink_of_the_centre(ctx, sphere, style) -> None:
    view = GlobeView.looking_at(SIZE, 30.0, 20.0)
    look = Look(style=style, globe_back="hide", fill_faces=False)
    far = np.zeros_like(sphere.geometry.points3) - view.rotation[2]  # all at the far pole
    ink = np.abs(_lum(sphere, look, view, far) - _lum(sphere, look, view))
    h, w = ink.shape
    y, x = np.mgrid[0:h, 0:w] + 0.5
    r = np.hypot(x - view.center_px[0], y - (h - view.center_px[1])) / view.radius_px
    centre = ink[r < 0.5].mean()
    rim = ink[(r > 0.9) & (r < 0.98)].mean()
    assert centre > 5.0  # the pattern is drawn
    assert 0.7 < rim / centre < 1.3


def test_the_width_factor_is_the_square_root_of_the_area_scale() -> None:
    # globe_stroke.glsl's formula against the projection's own area scale, measured by finite
    # differences of GlobeView.project on the tangent plane
    for dist in (4.0, 1.5, math.inf):
        view = GlobeView.looking_at((400, 300), 20.0, 10.0, distance=dist)
        rng = np.random.default_rng(1)
        p = rng.normal(size=(50, 3))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        p = p[view.facing(p) > 0.05]
        e1 = np.cross(p, [0.0, 0.0, 1.0])
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        e2 = np.cross(p, e1)
        h = 1e-6
        j0, j1, j2 = (view.project(v)[0] for v in (p, p + h * e1, p + h * e2))
        a, b = j1 - j0, j2 - j0
        area = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]) / h**2  # px² per unit area
        q = p @ view.rotation.T
        if math.isinf(dist):
            k = np.sqrt(q[:, 2])
        else:
            z = dist - q[:, 2]
            k = view.focal_px * np.sqrt((dist * q[:, 2] - 1.0) / z**3) / view.radius_px
        assert np.allclose(k, np.sqrt(area) / view.radius_px, rtol=1e-4)
