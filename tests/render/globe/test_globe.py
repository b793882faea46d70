"""The globe: a design on the sphere projected on the GPU.

Invariants: a view at longitude L equals the design turned by −L seen at longitude 0; the back
hemisphere is dimmed by the body (by its alpha) or hidden; nothing is drawn outside the
projected disk; the SVG holds only the visible hemisphere; the video loop closes.
Designs: a small sphere design (engine.design.sphere) and, where the test needs to know which
hemisphere holds the pattern, a disk design lifted onto the southern hemisphere
(export.globe.lifted).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from freeform.engine.model import design_for
from freeform.engine.params import Params
from freeform.export.globe import globe_points, globe_svg, lifted
from freeform.render.globe.draw import BODY_ALPHA, globe_straight
from freeform.render.globe.draw import render_globe as _render_globe
from freeform.render.globe.view import GlobeView, axis_rotation, view_rotation
from freeform.render.scene.compose import background_color
from freeform.render.scene.records import rgba
from freeform.render.style.look import Look
from freeform.sources import Source, load, load_globe

SIZE = (240, 200)


@pytest.fixture(scope="module")
def disk_design():
    cx, _ = load(Source(complex="heptagonal", rings=3))
    _DESIGNS.append(design_for(cx, Params().with_(geometry="disk")))
    return _DESIGNS[-1]


@pytest.fixture(scope="module")
def sphere():
    from freeform.engine.design.sphere import sphere_design

    _DESIGNS.append(sphere_design(load_globe(Source(complex="sphere", points=60)), Params()))
    return _DESIGNS[-1]


def render_globe(strands, p3, look, view, ctx):
    """The globe drawn as the commands draw it: runs straight through midpoints and crossings
    (the strands' own, identified by the number of vertices)."""
    straight = None
    for d in _DESIGNS:
        if len(d.structure.strands.ids) == len(strands.ids):
            straight = globe_straight(d.structure)
    return _render_globe(strands, p3, look, view, ctx=ctx, straight=straight)


_DESIGNS: list = []


def _differs(a: np.ndarray, b: np.ndarray, levels: int = 24) -> float:
    """Share of pixels whose colours differ by more than ``levels`` in some channel."""
    d = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=2)
    return float((d > levels).mean())


def test_a_view_at_longitude_l_equals_the_design_turned_by_minus_l(ctx, sphere) -> None:
    strands, p3 = globe_points(sphere)
    L = 47.0
    look = Look(style="interlaced")
    a = render_globe(strands, p3, look, GlobeView.looking_at(SIZE, L, 0.0), ctx=ctx)
    turned = p3 @ axis_rotation(np.array([0.0, 0.0, 1.0]), math.radians(-L)).T
    b = render_globe(strands, turned, look, GlobeView.looking_at(SIZE, 0.0, 0.0), ctx=ctx)
    other = render_globe(strands, p3, look, GlobeView.looking_at(SIZE, 0.0, 0.0), ctx=ctx)
    assert _differs(a, b) < 0.002  # float32 rounding moves an edge pixel here and there
    assert _differs(a, other) > 0.05  # control: another view is another picture


def test_view_rotation_puts_lon_lat_in_front_with_north_up() -> None:
    lon, lat = math.radians(120.0), math.radians(-35.0)
    p = np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    R = view_rotation(lon, lat)
    assert np.allclose(R @ R.T, np.eye(3), atol=1e-12) and np.isclose(np.linalg.det(R), 1.0)
    assert np.allclose(R @ p, [0.0, 0.0, 1.0], atol=1e-12)
    assert (R @ np.array([0.0, 0.0, 1.0]))[1] > 0  # the north pole is up


def _inside(view: GlobeView, grow: float) -> np.ndarray:
    w, h = view.size
    y, x = np.mgrid[0:h, 0:w] + 0.5
    cx, cy = view.center_px[0], h - view.center_px[1]
    return np.hypot(x - cx, y - cy) <= view.radius_px + grow


def _contrast(img: np.ndarray, view: GlobeView, ref: np.ndarray) -> float:
    """Mean colour distance from ``ref`` of the pixels well inside the disk."""
    inner = _inside(view, -0.1 * view.radius_px)
    return float(np.abs(img[inner][:, :3].astype(float) - ref[inner][:, :3]).mean())


def test_the_back_hemisphere_is_dimmer_than_the_front_and_can_be_hidden(ctx, disk_design):
    # the lifted disk design covers the southern hemisphere: seen from the south pole it is in
    # front, from the north pole it lies behind the body
    strands, p3 = globe_points(disk_design)
    south, north = GlobeView.looking_at(SIZE, 0, -90), GlobeView.looking_at(SIZE, 0, 90)
    look = Look(style="lines")
    pole = np.zeros_like(p3) + [0.0, 0.0, 1.0]  # every point at the north pole: a bare globe
    bare = render_globe(strands, pole, look, south, ctx=ctx)
    front = _contrast(render_globe(strands, p3, look, south, ctx=ctx), south, bare)
    back = _contrast(render_globe(strands, p3, look, north, ctx=ctx), north, bare)
    assert front > 5.0  # the pattern shows
    assert 0.0 < back < 1.5 * (1.0 - BODY_ALPHA) * front  # seen through the body
    hidden = render_globe(strands, p3, Look(style="lines", globe_back="hide"), north, ctx=ctx)
    bare_hidden = render_globe(
        strands, pole, Look(style="lines", globe_back="hide"), south, ctx=ctx
    )
    assert _contrast(hidden, north, bare_hidden) < 0.05 * front


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced"])
def test_nothing_is_drawn_outside_the_projected_disk(ctx, sphere, style) -> None:
    strands, p3 = globe_points(sphere)
    look = Look(style=style)
    view = GlobeView.looking_at(SIZE, 10.0, 30.0, zoom=0.8)
    img = render_globe(strands, p3, look, view, ctx=ctx)
    bg = np.round(255 * np.array(rgba(background_color(look))[:3]))
    outside = ~_inside(view, 1.0)
    assert np.all(img[outside][:, :3] == bg)
    assert np.abs(img[~outside][:, :3].astype(float) - bg).max() > 40  # the globe is drawn


def test_the_svg_holds_only_the_visible_hemisphere(sphere) -> None:
    import io

    import svgelements

    look = Look(style="lines")
    view = GlobeView.looking_at(SIZE, 40.0, 10.0)
    svg = svgelements.SVG.parse(io.StringIO(globe_svg(sphere, look, view)))
    strands, p3 = globe_points(sphere)
    q = p3 @ view.rotation.T
    w, h = view.size
    cx, cy, R = view.center_px[0], h - view.center_px[1], view.radius_px
    front = np.stack([cx + R * q[:, 0], cy - R * q[:, 1]], axis=1)[q[:, 2] >= 0]
    back = np.stack([cx + R * q[:, 0], cy - R * q[:, 1]], axis=1)[q[:, 2] < -0.05]
    pts = []
    for el in svg.elements():
        if isinstance(el, svgelements.Path) and el.fill.value is None:  # strands, not faces
            pts += [(seg.end.x, seg.end.y) for seg in el if seg.end is not None]
    pts = np.array(pts)
    assert len(pts) > 50
    r = np.hypot(pts[:, 0] - cx, pts[:, 1] - cy)
    assert np.all(r <= R * (1 + 1e-6))
    d_front = np.min(np.hypot(*(pts[:, None, :] - front[None]).transpose(2, 0, 1)), axis=1)
    on_horizon = np.abs(r - R) < 1e-3 * R
    assert np.all((d_front < 1e-3) | on_horizon)  # design points in front, or horizon cuts
    d_back = np.min(np.hypot(*(pts[:, None, :] - back[None]).transpose(2, 0, 1)), axis=1)
    assert np.all(d_back[~on_horizon] > 1e-3) or len(back) == 0


def test_lifting_keeps_the_disk_on_the_southern_hemisphere(disk_design) -> None:
    p3 = lifted(disk_design)
    assert np.allclose(np.linalg.norm(p3, axis=1), 1.0, atol=1e-12)
    assert np.all(p3[:, 2] < 0)  # |z| < 1: the southern hemisphere


def test_svg_bands_stop_short_of_the_over_band_at_every_under_crossing(sphere) -> None:
    from freeform.export.globe import strand_polylines

    st = sphere.structure.strands
    p3 = sphere.geometry.points3
    cuts = np.asarray(st.ptr)[st.under[:, 0]] + st.under[:, 1]
    delta = 1e-4  # shorter than every segment
    polys = strand_polylines(p3, st.ptr, st.ids, st.closed, cuts, delta)
    pts = np.vstack([v for v, _ in polys])
    owner = np.concatenate([np.full(len(v), i) for i, (v, _) in enumerate(polys)])
    assert np.allclose(np.linalg.norm(pts, axis=1), 1.0, atol=1e-12)
    assert len(polys) >= len(st.cross_id)  # every closed strand is cut at its unders
    for c in range(len(st.cross_id)):
        ang = np.arccos(np.clip(pts @ p3[st.cross_id[c]], -1.0, 1.0))
        through = np.flatnonzero(ang < 1e-7)
        assert len(set(owner[through])) == 1  # the over strand's piece only
        ends = np.abs(ang - delta) < 1e-7
        assert ends.sum() == 2  # the under strand's pieces end delta before and after it
        assert not ((ang > 1e-7) & (ang < delta - 1e-7)).any()


@pytest.mark.parametrize("style", ["filled", "interlaced"])
def test_skipping_the_back_behind_opaque_faces_changes_no_pixel(ctx, sphere, style) -> None:
    from freeform.render.gl.target import Target
    from freeform.render.globe.draw import GlobeDrawing, globe_samples

    view = GlobeView.looking_at(SIZE, 25.0, -10.0)
    look = Look(style=style)
    target = Target.offscreen(ctx, SIZE, globe_samples(look))
    imgs = []
    try:
        for skip in (True, False):
            st = sphere.structure
            with GlobeDrawing(ctx, st.strands, look, straight=globe_straight(st)) as drawing:
                drawing.update(sphere.geometry.points3)
                assert drawing.covered
                drawing.covered = skip  # False: the back drawn anyway, under the faces
                drawing.draw(view, target)
                imgs.append(target.read().astype(int))
    finally:
        target.release()
    # but on the silhouette's anti-aliased edge, where the back showed through a partly covered
    # pixel (and now the body does)
    edge = _inside(view, 1.0) & ~_inside(view, -1.0)
    assert np.abs(imgs[0] - imgs[1])[~edge].max() <= 1


def test_parse_view_names_what_is_wrong_and_wraps_the_longitude():
    from freeform.render.globe.view import parse_view

    assert parse_view("400,-20") == pytest.approx((40.0, -20.0))
    assert parse_view("-190,0") == pytest.approx((170.0, 0.0))
    for text, words in (
        ("abc", "expected LON,LAT"),
        ("nan,0", "finite"),
        ("0,inf", "finite"),
        ("0,100", "latitude"),
    ):
        with pytest.raises(ValueError, match=words):
            parse_view(text)
