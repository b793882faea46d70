"""The globe's back hemisphere (render/globe/back.py): thin lines go as GL lines, wide ones as
the anti-aliased strokes, and both carry the ink of the line's width."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.params import Params
from freeform.render.gl.target import Target
from freeform.render.globe import back
from freeform.render.globe.back import LINE_PX
from freeform.render.globe.draw import GlobeDrawing, globe_straight
from freeform.render.globe.view import GlobeView
from freeform.render.style.look import Look
from freeform.sources import Source, load_globe

SIZE = (320, 320)


@pytest.fixture(scope="module")
def sphere():
    from freeform.engine.design.sphere import sphere_design

    return sphere_design(load_globe(Source(complex="sphere", points=60)), Params())


def _back_ink(ctx, sphere, line_width: float, monkeypatch) -> tuple[float, float, str]:
    """(mean ink of the back texture, the line's width in px, the way it was drawn)."""
    st = sphere.structure
    view = GlobeView.looking_at(SIZE, 10.0, 15.0)
    target = Target.offscreen(ctx, SIZE, 0)
    ways = []
    real = back.GlobeBack.draw

    def spy(self, *a):
        ways.append(real(self, *a))
        return ways[-1]

    monkeypatch.setattr(back.GlobeBack, "draw", spy)
    try:
        with GlobeDrawing(
            ctx, st.strands, Look(style="lines", line_width=line_width), straight=globe_straight(st)
        ) as d:
            d.update(sphere.geometry.points3)
            d.draw(view, target)
            tex = np.frombuffer(d.back.tex.read(), np.uint8).reshape(-1, 4)
            width = 2.0 * d.back_stroke.half_width_px(float(view.radius_px))
    finally:
        target.release()
    return float(tex[:, 3].astype(float).mean()), width, ways[-1]


def _line_width_for(sphere, px: float) -> float:
    """The look's line width (in ℓ) whose lines are ``px`` image pixels wide in the test view
    (above the lines' one-pixel floor, width is linear in it)."""
    from freeform.render.globe.draw import globe_ell
    from freeform.render.scene.compose import look_stroke

    ell = globe_ell(sphere.structure.strands, sphere.geometry.points3)
    r = GlobeView.looking_at(SIZE, 10.0, 15.0).radius_px
    hw = look_stroke(Look(style="lines", line_width=0.5), ell).half_width_px(r)
    return 0.5 * px / (2.0 * hw)


def test_both_ways_carry_the_ink_of_the_width(ctx, sphere, monkeypatch) -> None:
    # line widths just under and just over the switch (2 LINE_PX image pixels)
    thin = _back_ink(ctx, sphere, _line_width_for(sphere, 0.93 * 2 * LINE_PX), monkeypatch)
    wide = _back_ink(ctx, sphere, _line_width_for(sphere, 1.07 * 2 * LINE_PX), monkeypatch)
    assert thin[2] == "lines" and wide[2] == "strokes"
    per_px_thin, per_px_wide = thin[0] / thin[1], wide[0] / wide[1]
    assert per_px_wide == pytest.approx(per_px_thin, rel=0.2)
    # a control: the ink follows the width (about twice the width, more ink)
    double = _back_ink(ctx, sphere, _line_width_for(sphere, 4.0 * LINE_PX), monkeypatch)
    assert double[0] > 1.4 * wide[0]  # measured 1.65: overlaps saturate
