"""The ``deviation`` style on a globe (render.globe.deviation): the fillers' faces coloured on the
plane's scale, the rest as in ``filled``.

Invariants: every drawn filler has faces of its own and only faces free of star points are
recoloured; the pixels where the deviation globe differs from the filled one carry the scale's
colours (up to the globe's shading, a factor on the colour), and the filled globe's do not
(the control); a globe at τ 0.7 (far from regular) shows more of the scale's red than at 0.8;
recolouring a drawing for a new frame draws what a fresh drawing of that frame does; the SVG
fills the same faces with the same colours.
"""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.sphere import sphere
from freeform.engine.design.sphere import sphere_design, sphere_evaluate
from freeform.engine.params import Params
from freeform.engine.quality.deviation import fillers
from freeform.engine.quality.sphere import sphere_design_deviation
from freeform.export.globe import globe_svg
from freeform.render.gl.target import Target
from freeform.render.globe.deviation import face_fillers, globe_face_colors
from freeform.render.globe.draw import GlobeDrawing, globe_straight, render_globe
from freeform.render.globe.view import GlobeView
from freeform.render.scene.deviation import RAMP, deviation_colors
from freeform.render.style.look import Look

SIZE = (360, 300)
VIEW = GlobeView.looking_at(SIZE, 30.0, 20.0)
#: the largest angle (radians) between a pixel's RGB and its face colour's: 8-bit rounding of
#: a colour scaled by the shading (which keeps its direction)
HUE_TOL = 0.03


@pytest.fixture(scope="module")
def design():
    return sphere_design(sphere(80, 1))


def _disk() -> np.ndarray:
    """(H, W) bool: the pixels well inside the globe's disk (the body is the background's
    colour, which the deviation style makes white)."""
    w, h = VIEW.size
    y, x = np.mgrid[0:h, 0:w] + 0.5
    cx, cy = VIEW.center_px[0], h - VIEW.center_px[1]
    return np.hypot(x - cx, y - cy) <= VIEW.radius_px - 2


def _flat(img: np.ndarray, levels: int = 3) -> np.ndarray:
    """(H, W) bool: pixels within ``levels`` of their four neighbours (inside a face, away
    from the lines, whose antialiased edges mix the line's colour with the face's)."""
    a = img[..., :3].astype(int)
    out = np.zeros(a.shape[:2], bool)
    c = a[1:-1, 1:-1]
    near = [
        np.abs(c - a[1 + dy : a.shape[0] - 1 + dy, 1 + dx : a.shape[1] - 1 + dx]).max(axis=2)
        for dy, dx in ((-1, 0), (1, 0), (0, -1), (0, 1))
    ]
    out[1:-1, 1:-1] = np.max(near, axis=0) <= levels
    return out


def _render(design, look, ctx):
    p3 = design.geometry.points3
    st = design.structure
    colors = globe_face_colors(design, look)
    return render_globe(
        st.strands, p3, look, VIEW, ctx=ctx, samples=0, straight=globe_straight(st), colors=colors
    )


def _direction(rgb: np.ndarray) -> np.ndarray:
    v = np.asarray(rgb, np.float64)
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-9)


def _near(pixels: np.ndarray, colors: np.ndarray) -> np.ndarray:
    """(N,) bool: pixels (N, 3) whose RGB direction is within HUE_TOL of one of ``colors``."""
    cos = _direction(pixels) @ _direction(colors[:, :3]).T
    return np.arccos(np.clip(cos.max(axis=1), -1, 1)) < HUE_TOL


def test_every_filler_has_faces_and_only_faces_free_of_star_points_are_recoloured(design):
    s = design.structure
    faces, weights = face_fillers(s)
    fl = fillers(s)
    assert np.allclose(np.asarray(weights.sum(axis=1)).ravel(), 1.0)
    assert np.all(np.asarray((weights > 0).sum(axis=0)).ravel() >= 1)  # every filler shown
    st, mt = s.strands, s.motifs
    for g in faces:
        ids = st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]
        assert not np.any((ids >= mt.n_star) & (ids < 3 * mt.n_star))
    # the rest keep the filled style's colours exactly; the fillers' faces follow the measure
    look = Look(style="deviation")
    dev_colors = globe_face_colors(design, look)
    from freeform.render.style.palettes import face_colors

    filled = face_colors(look.palette, st.face_kind, st.face_parity, "kind")
    rest = np.setdiff1d(np.arange(st.n_faces), faces)
    assert np.array_equal(dev_colors[rest], filled[rest])
    _, dev = sphere_design_deviation(design)
    assert len(dev) == fl.count
    assert np.allclose(dev_colors[faces], deviation_colors(weights @ dev))
    assert globe_face_colors(design, Look(style="filled")) is None


def test_the_deviation_globe_shows_the_scales_colours_where_it_differs_from_filled(design, ctx):
    dev = _render(design, Look(style="deviation"), ctx)[..., :3]
    filled = _render(design, Look(style="filled"), ctx)[..., :3]
    differs = np.abs(dev.astype(int) - filled.astype(int)).max(axis=2) > 8
    differs &= _disk() & _flat(dev) & _flat(filled)
    assert differs.sum() > 0.03 * _disk().sum()  # a real share of the globe
    faces, _ = face_fillers(design.structure)
    scale = globe_face_colors(design, Look(style="deviation"))[faces]
    assert _near(dev[differs], scale).mean() > 0.97
    assert _near(filled[differs], scale).mean() < 0.05  # control: filled has none of them


def test_a_globe_far_from_regular_shows_more_of_the_scales_red(design, ctx):
    far = sphere_evaluate(design.structure, Params(tau=0.7))
    assert sphere_design_deviation(far)[1].mean() > 4 * sphere_design_deviation(design)[1].mean()
    red = RAMP[2][None]
    share = []
    for d in (design, far):
        img = _render(d, Look(style="deviation"), ctx)[..., :3]
        img = img[_disk() & _flat(img)]
        share.append(_near(img, np.hstack([red, [[1.0]]])).mean())
    assert share[1] > 3 * share[0] and share[1] > 0.02


def test_recolouring_a_drawing_draws_what_a_fresh_drawing_does(design, ctx):
    look = Look(style="deviation")
    far = sphere_evaluate(design.structure, Params(tau=0.7))
    st = design.structure
    target = Target.offscreen(ctx, SIZE, 0)
    try:
        with GlobeDrawing(ctx, st.strands, look, straight=globe_straight(st)) as drawing:
            drawing.update(far.geometry.points3, globe_face_colors(design, look))
            drawing.update(far.geometry.points3, globe_face_colors(far, look))  # recoloured
            drawing.draw(VIEW, target)
            again = target.read(*SIZE)
    finally:
        target.release()
    fresh = _render(far, look, ctx)
    from freeform.render.gl.offscreen import unpremultiply

    assert np.array_equal(unpremultiply(again), fresh)
    assert globe_face_colors(design, look).tolist() != globe_face_colors(far, look).tolist()


def test_the_svg_fills_the_fillers_faces_with_the_scales_colours(design):
    from freeform.export.svg import _hex

    dev = globe_svg(design, Look(style="deviation"), VIEW)
    filled = globe_svg(design, Look(style="filled"), VIEW)
    faces, _ = face_fillers(design.structure)
    colors = {_hex(c) for c in globe_face_colors(design, Look(style="deviation"))[faces]}
    found = {c for c in colors if f'fill="{c}"' in dev}
    assert len(found) > 0.3 * len(colors)  # the visible hemisphere's share of them
    assert not any(f'fill="{c}"' in filled for c in colors)


def test_the_globe_videos_frames_keep_auto_tau_and_are_measured_at_their_own_tau():
    from freeform.engine.model import Model
    from freeform.export.video.globe import design_at

    d = Model(sphere(60, 1), Params(tau_auto=True)).design
    e = design_at(d, d.params.with_(theta_deg=70.0))
    assert e.auto_tau is d.auto_tau and e.params.theta_deg == 70.0
    assert np.array_equal(e.tau, d.tau)
    f = design_at(d, Params(tau=0.7))  # auto τ off: one τ, and other colours
    assert f.auto_tau is None
    look = Look(style="deviation")
    assert not np.allclose(globe_face_colors(f, look), globe_face_colors(d, look))
