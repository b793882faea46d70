"""The globe's per-view cull (render/globe/cull.py): a pass is sent exactly the runs and face
triangles with a pixel on its hemisphere, and culling changes no pixel of the picture."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as hs

from freeform.render.gl.target import Target
from freeform.render.globe import draw, fill
from freeform.render.globe.cull import EPS, front_triangles, run_sides
from freeform.render.globe.draw import GlobeDrawing, globe_straight
from freeform.render.globe.view import GlobeView
from freeform.render.style.look import Look
from freeform.sources import Source, load_globe

SIZE = (240, 200)


def _unit(rng, n):
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


@settings(max_examples=25, deadline=None)
@given(
    seed=hs.integers(0, 2**31),
    lon=hs.floats(-180, 180),
    lat=hs.floats(-90, 90),
    ortho=hs.booleans(),
)
def test_a_run_is_sent_to_a_pass_iff_a_point_of_its_chord_lies_on_its_side(seed, lon, lat, ortho):
    rng = np.random.default_rng(seed)
    a = _unit(rng, 300)
    b = a + 0.3 * rng.normal(size=a.shape)  # chords of every length, some across the horizon
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    view = GlobeView.looking_at(SIZE, lon, lat, distance=np.inf if ortho else 4.0)
    front, back = run_sides(view.facing(a), view.facing(b))
    t = np.linspace(0.0, 1.0, 65)[:, None, None]
    f = view.facing((a + t * (b - a)).reshape(-1, 3)).reshape(len(t), -1)  # along each chord
    shows_front = (f >= EPS).any(axis=0)
    shows_back = (f < -EPS).any(axis=0)
    assert set(np.flatnonzero(shows_front)) <= set(front.tolist())
    assert set(np.flatnonzero(shows_back)) <= set(back.tolist())
    # and nothing wholly on the other side is sent
    assert not (f[:, front] < -EPS).all(axis=0).any()
    assert not (f[:, back] >= EPS).all(axis=0).any()


def test_front_triangles_keeps_the_triangles_with_a_vertex_facing_the_eye() -> None:
    facing = np.array([-1.0, -0.5, 0.2, -2e-6, 0.0])
    tri = np.array([[0, 1, 2], [0, 1, 3], [0, 1, 0], [1, 4, 0]])
    assert front_triangles(tri, facing).tolist() == [[0, 1, 2], [0, 1, 3], [1, 4, 0]]


@pytest.fixture(scope="module")
def sphere():
    from freeform.engine.design.sphere import sphere_design
    from freeform.engine.params import Params

    return sphere_design(load_globe(Source(complex="sphere", points=60)), Params())


def _draw(ctx, sphere, look, view) -> np.ndarray:
    target = Target.offscreen(ctx, SIZE, 0)
    st = sphere.structure
    try:
        with GlobeDrawing(ctx, st.strands, look, straight=globe_straight(st)) as drawing:
            drawing.update(sphere.geometry.points3)
            drawing.draw(view, target)
            return target.read().astype(int)
    finally:
        target.release()


@pytest.mark.parametrize("style", ["lines", "interlaced", "filled"])
def test_culling_changes_no_pixel(ctx, sphere, style, monkeypatch) -> None:
    view = GlobeView.looking_at(SIZE, 40.0, 25.0)
    look = Look(style=style)
    culled = _draw(ctx, sphere, look, view)
    n = len(sphere.structure.strands.ids)
    monkeypatch.setattr(draw, "run_sides", lambda fa, fb: (np.arange(len(fa)),) * 2)
    monkeypatch.setattr(fill, "front_triangles", lambda tri, facing: tri)
    everything = _draw(ctx, sphere, look, view)
    assert n > 0 and np.abs(culled - everything).max() == 0
    # a control: sending the front pass nothing does change the picture
    monkeypatch.setattr(draw, "run_sides", lambda fa, fb: (np.zeros(0, np.int64),) * 2)
    assert np.abs(_draw(ctx, sphere, look, view) - everything).max() > 40
