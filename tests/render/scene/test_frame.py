"""``--finish frame``: the design clipped to a rectangle or circle inside its
faces, with a border band the strands run into."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.png import render_image
from freeform.export.svg import design_svg
from freeform.render.scene.compose import drawing_bounds, frame_parts, image_margin
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import palette

SIZE = (600, 600)


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(120, 17, "blue"))


def _distance_to_polygon(p: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Signed distance (negative inside) of points (N,) complex to a convex ccw polygon."""
    a, b = poly, np.roll(poly, -1)
    e = (b - a) / np.abs(b - a)
    # outward normal of a ccw polygon's edge: −i · e
    side = ((p[:, None] - a[None]) * np.conj(-1j * e)[None]).real
    return side.max(axis=1)


@pytest.mark.parametrize("shape", ["rect", "circle"])
def test_nothing_outside_the_frame_and_its_border_is_drawn(ctx, design, shape) -> None:
    look = Look(style="lines", finish="frame", frame=shape)
    mask, border, outline = frame_parts(design.structure, look)
    B = border.stroke.half_width
    view = fit_view(drawing_bounds(design, look), SIZE, image_margin(design, look))
    img = render_image(design, look, SIZE, ctx=ctx)[..., :3].astype(int)
    yy, xx = np.mgrid[0 : SIZE[1], 0 : SIZE[0]]
    w = view.pixel_to_world(np.c_[xx.ravel() + 0.5, yy.ravel() + 0.5])
    dist = _distance_to_polygon(w[:, 0] + 1j * w[:, 1], outline).reshape(SIZE[::-1])
    pal = palette(look.palette)
    bg = np.abs(img - to_uint8(pal.background)[:3]).max(axis=-1) <= 2
    px = 1.0 / view.scale
    assert bg[dist > B + 1.5 * px].all()  # outside the border: the ground only
    on_border = np.abs(dist) < B - 1.5 * px
    line = np.abs(img - to_uint8(pal.line)[:3]).max(axis=-1) <= 2
    assert line[on_border].mean() > 0.95  # the border band is drawn there
    # inside, the strands run up to the border: lines just inside its inner edge
    rim = (dist > -(B + 3 * px)) & (dist < -(B + 1.5 * px))
    assert (~bg[rim]).mean() > 0.1
    inner = dist < -(B + 2 * px)
    assert (~bg[inner]).mean() > 0.2  # and the pattern fills the frame


def test_the_frame_stays_inside_the_faces(design) -> None:
    """The frame's outer edge lies inside the union of the design's faces (no ragged edge)."""
    import shapely
    from shapely.geometry import Polygon

    st = design.structure.strands
    z = design.geometry.points
    faces = shapely.unary_union(
        [
            Polygon(np.c_[q.real, q.imag]).buffer(0)
            for g in range(st.n_faces)
            if len(q := z[st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]]) >= 3
        ]
    )
    for shape in ("rect", "circle"):
        _, border, outline = frame_parts(design.structure, Look(finish="frame", frame=shape))
        ring = Polygon(np.c_[outline.real, outline.imag]).buffer(border.stroke.half_width)
        assert faces.buffer(1e-9).contains(ring)
        assert ring.area > 0.3 * faces.area  # and it is not a token


def test_the_svg_has_the_frame_layers(design) -> None:
    svg = design_svg(design, Look(finish="frame", frame="circle"))
    assert 'inkscape:label="frame-mask"' in svg and 'inkscape:label="frame"' in svg
    assert svg.index('inkscape:label="bands"') < svg.index('inkscape:label="frame"')


def test_the_live_path_draws_the_frame(ctx, design) -> None:
    """LiveDrawing (the viewer's path) draws what a fresh render draws, frame layers included,
    after a new τ (the pattern moves, the frame does not)."""
    from freeform.engine.design.planar import evaluate
    from freeform.engine.params import Params
    from freeform.render.gl.target import Target
    from freeform.render.plane.live import LiveDrawing

    look = Look(style="interlaced", finish="frame", frame="circle", show="patch")
    other = evaluate(design.structure, Params(tau=0.74))
    size = (120, 120)
    view = fit_view(drawing_bounds(other, look), size, image_margin(other, look))
    target = Target.offscreen(ctx, size, 0)
    try:
        with LiveDrawing(ctx, design.structure, look) as live:
            live.update(design)
            live.update(other)
            live.draw(view, target)
            got = target.read()
    finally:
        target.release()
    want = render_image(other, look, size, view=view, samples=0, ctx=ctx)
    assert np.array_equal(got, want)


def test_a_design_too_small_for_its_frame_is_one_clear_error(design, monkeypatch) -> None:
    import freeform.render.scene.frame as frame
    from freeform.engine.errors import ParameterError

    monkeypatch.setattr(frame, "INSET", 1e4)  # no room left inside the faces
    s = build_design(delaunay(120, 17, "blue")).structure  # a fresh structure: no cached frame
    with pytest.raises(ParameterError, match="--finish frame: the design is too small"):
        frame_parts(s, Look(finish="frame"))
