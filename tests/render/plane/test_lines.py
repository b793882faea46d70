"""Line rendering invariants on tiny framebuffers (GL)."""

from __future__ import annotations

import numpy as np
import pytest
from render_imagecheck import butt_distance, flat_core, over, pixel_centres, seg_distance

from freeform.render import (
    Background,
    LineLayer,
    LineStyle,
    Scene,
    View,
    line_geometry,
    render,
    render_lines,
)
from freeform.render.scene.records import to_uint8

WHITE = np.array([255, 255, 255, 255], dtype=np.uint8)


def horizontal(
    ctx, width_px: float, y_world: float, cap: str = "butt", background: str = "#ffffff"
) -> np.ndarray:
    """A black horizontal line through world y = y_world, wider than the image, in a 40×24
    image where one world unit is one pixel and world (0, 0) is the image centre."""
    view = View(40, 24, 1.0, (0.0, 0.0))
    return render_lines(
        np.array([[-100.0, y_world, 100.0, y_world]]),
        view=view,
        size=(40, 24),
        width_px=width_px,
        color="#000000",
        background=background,
        cap=cap,
        ctx=ctx,
    )


@pytest.mark.parametrize("width", [1.0, 2.0, 2.5, 3.0, 4.0, 5.25, 7.7])
@pytest.mark.parametrize("y_world", [0.0, 0.5, 0.3, -2.85])
def test_horizontal_line_coverage_profile(ctx, width: float, y_world: float) -> None:
    img = horizontal(ctx, width, y_world)
    # world y → array v: the image centre row boundary is v = 12, y up means v down
    v_centre = 12.0 - y_world
    lo, hi = v_centre - width / 2, v_centre + width / 2
    rows = np.arange(24)
    cover = np.clip(np.minimum(rows + 1, hi) - np.maximum(rows, lo), 0.0, 1.0)
    expected = np.round(255.0 * (1.0 - cover))
    got = img[:, :, 0].astype(float)
    assert np.all(got == got[:, :1]), "a horizontal line must be constant along each row"
    assert np.abs(got[:, 0] - expected).max() <= 1.0, (got[:, 0], expected)
    assert np.all(img[..., 3] == 255)
    assert np.all(img[..., 0] == img[..., 1]) and np.all(img[..., 1] == img[..., 2])


def test_background_is_exact_away_from_the_lines(ctx) -> None:
    bg = "#1d3a5f"
    seg = np.array([[-5.0, -3.0, 6.0, 4.0], [-6.0, 5.0, 5.0, 5.0]])
    view = View(64, 48, 3.0, (0.0, 0.0))
    img = render_lines(
        seg, view=view, size=(64, 48), width_px=3.0, color="#f0c020", background=bg, ctx=ctx
    )
    centres = pixel_centres(64, 48)
    px = [view.world_to_pixel(seg[:, :2]), view.world_to_pixel(seg[:, 2:])]
    dist = np.min([seg_distance(centres, px[0][i], px[1][i]) for i in range(2)], axis=0)
    far = dist > 1.5 + 0.5 + 1e-6
    assert far.sum() > 2000
    assert np.all(img[far] == to_uint8(bg))
    assert np.any(img[dist < 1.0] != to_uint8(bg))


def test_antialiasing_only_at_edges(ctx) -> None:
    """Intermediate values occur exactly where the 1-px coverage ramp is: within half a
    pixel of the stroke's edge; inside the stroke is full colour, outside pure background."""
    a, b = np.array([-9.3, -5.1]), np.array([8.2, 6.7])
    view = View(48, 40, 2.0, (0.0, 0.0))
    hw = 2.5
    img = render_lines(
        np.r_[a, b][None],
        view=view,
        size=(48, 40),
        width_px=2 * hw,
        color="#000000",
        background="#ffffff",
        cap="round",
        ctx=ctx,
    )
    pa, pb = view.world_to_pixel(np.array([a, b]))
    d = seg_distance(pixel_centres(48, 40), pa, pb) - hw  # signed distance to the edge
    value = img[..., 0]
    assert np.all(value[d < -0.5 - 1e-3] == 0)
    assert np.all(value[d > 0.5 + 1e-3] == 255)
    mid = (value > 0) & (value < 255)
    assert mid.sum() > 50 and np.all(np.abs(d[mid]) <= 0.5 + 1e-3)
    # and the grey level follows the ramp: coverage = 0.5 − d
    expected = 255 * np.clip(0.5 + d, 0, 1)
    assert np.abs(value[mid] - expected[mid]).max() <= 8  # ramp vs. true box filter at curves


def _strand_scene(color, layers: int = 1) -> Scene:
    """A zig-zag polyline (mitred joints) and a segment across it: one layer, or split into
    ``layers`` layers (the broken control)."""
    zig = np.array([[-8, -4], [-3, 4], [2, -4], [7, 4]], dtype=float)
    cross = np.array([[-9.0, 0.5, 9.0, 0.3]])
    style = LineStyle(2.0, "world", color, "butt")
    if layers == 1:
        return Scene((LineLayer(line_geometry(cross, [zig]), style),), Background("#ffffff"))
    return Scene(
        (LineLayer(line_geometry(None, [zig]), style), LineLayer(line_geometry(cross), style)),
        Background("#ffffff"),
    )


def _eroded_core(scene: Scene, view: View, erode: float) -> np.ndarray:
    """Pixels at least ``erode`` px inside the (butt-capped) strokes of the test scene (open
    ends trimmed too; this also trims the inside of mitred joints, which is harmless)."""
    geos = [layer.geometry for layer in scene.layers]
    centres = pixel_centres(view.width, view.height)
    d = np.full(centres.shape[:2], np.inf)
    for g in geos:
        for p0, p1 in zip(view.world_to_pixel(g.p0), view.world_to_pixel(g.p1), strict=True):
            d = np.minimum(d, butt_distance(centres, p0, p1, erode))
        for k in np.flatnonzero(g.join[:, 1] >= 0):  # discs at joints lie inside any join
            d = np.minimum(
                d, np.linalg.norm(centres - view.world_to_pixel(g.p1[k : k + 1])[0], axis=-1)
            )
    hw = 0.5 * scene.layers[0].style.width * view.scale
    return d < hw - erode


def test_translucent_strokes_composite_to_one_value(ctx) -> None:
    view = View(96, 48, 4.5, (0.0, 0.0))
    scene = _strand_scene((0.1, 0.3, 0.7, 0.5))
    img = render(scene, (96, 48), view=view, ctx=ctx)
    core = _eroded_core(scene, view, 1.0)
    ok, dev = flat_core(img[..., :3], core, tol=1)
    assert ok, f"joins or crossings blended twice: deviation {dev} levels"
    expected = over([255, 255, 255], [0.1 * 255, 0.3 * 255, 0.7 * 255], 0.5)
    assert np.abs(np.median(img[core][:, :3], axis=0) - expected).max() <= 1


def test_control_two_layers_do_blend_twice(ctx) -> None:
    """The harness works: the same strokes in two layers overlap at the crossings, and the
    flat-core check notices."""
    view = View(96, 48, 4.5, (0.0, 0.0))
    scene = _strand_scene((0.1, 0.3, 0.7, 0.5), layers=2)
    img = render(scene, (96, 48), view=view, ctx=ctx)
    ok, dev = flat_core(img[..., :3], _eroded_core(scene, view, 1.0), tol=4)
    assert not ok and dev > 20


def test_mitred_joint_has_no_seam(ctx) -> None:
    """Along the mitre line of a joint the stroke is as solid as anywhere else, and the outer
    corner reaches the mitre tip."""
    pts = np.array([[-6.0, -3.0], [0.0, 3.0], [6.0, -3.0]])
    view = View(80, 60, 5.0, (0.0, 0.0))
    img = render_lines(
        polylines=[pts],
        view=view,
        size=(80, 60),
        width_world=2.0,
        color="#000000",
        cap="butt",
        ctx=ctx,
    )
    u, v = view.world_to_pixel(np.array([[0.0, 3.0]]))[0]
    column = img[:, int(u), 0]  # the mitre line is vertical through the joint
    inside = column < 128
    tip_v = v - 5.0 * np.sqrt(2.0)  # outer corner: 1/cos(45°) half-widths above the joint
    rows = np.flatnonzero(inside)
    assert rows.min() == pytest.approx(tip_v, abs=1.0)
    assert np.all(column[rows.min() + 1 : rows.max()] == 0)


def test_renders_are_deterministic(ctx) -> None:
    rng = np.random.default_rng(3)
    seg = rng.normal(size=(200, 4))
    kw = dict(size=(70, 50), width_px=1.7, color=(0.2, 0.1, 0.0, 0.6), ctx=ctx)
    assert np.array_equal(render_lines(seg, **kw), render_lines(seg, **kw))


def _star(n: int = 7, step: int = 3) -> np.ndarray:
    ang = np.pi / 2 + 2 * np.pi * step * np.arange(n) / n
    return np.c_[np.cos(ang), np.sin(ang)]


def test_mirror_symmetric_input_renders_mirror_symmetric(ctx) -> None:
    star = _star()  # symmetric about the y axis (a point at the top)
    view = View(64, 60, 28.0, (0.0, 0.0))
    img = render_lines(
        polylines=[star],
        closed=True,
        view=view,
        size=(64, 60),
        width_px=2.3,
        color=(0.0, 0.2, 0.5, 0.8),
        background="#f8f2e4",
        ctx=ctx,
    )
    diff = np.abs(img.astype(int) - img[:, ::-1].astype(int))
    assert diff.max() <= 1, diff.max()
    assert (diff > 0).mean() < 0.01
    # and an x-axis mirror of the input gives the image upside down
    flipped = render_lines(
        polylines=[star * (1, -1)],
        closed=True,
        view=view,
        size=(64, 60),
        width_px=2.3,
        color=(0.0, 0.2, 0.5, 0.8),
        background="#f8f2e4",
        ctx=ctx,
    )
    assert np.abs(flipped.astype(int) - img[::-1].astype(int)).max() <= 1


def test_transparent_background_gives_straight_alpha(ctx) -> None:
    img = horizontal(ctx, 4.0, 0.0, background="#00000000")
    inside = img[12, 5]
    assert inside[3] == 255 and inside[:3].tolist() == [0, 0, 0]
    assert img[0, 0].tolist() == [0, 0, 0, 0]


def test_empty_input_is_background(ctx) -> None:
    img = render_lines(np.zeros((0, 4)), size=(9, 5), background="#102030", ctx=ctx)
    assert np.all(img == to_uint8("#102030"))
