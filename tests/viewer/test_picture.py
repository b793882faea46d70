"""The viewer's per-frame path, in-process on the headless context: a frame only evaluates and
uploads; a bowtie barrel's X/PIC flip and auto τ for a new start are handed on, the old
structure stays drawn until the work is back, and then the picture is a fresh build's."""

from __future__ import annotations

import collections

import numpy as np
import pytest

from freeform.engine import model as model_mod
from freeform.engine.complex.generators import grid_gadgets
from freeform.engine.design.planar import build_design
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.engine.quality import autotau
from freeform.export.png import render_image
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.viewer.camera import Camera
from freeform.viewer.drawing import Picture

SIZE = (96, 72)


@pytest.fixture
def calls(monkeypatch):
    n = collections.Counter()
    for name in ("restructure", "build_structure", "pack"):
        real = getattr(model_mod, name)

        def f(*a, _real=real, _name=name, **k):
            n[_name] += 1
            return _real(*a, **k)

        monkeypatch.setattr(model_mod, name, f)
    real_opt = autotau.optimise_tau

    def opt(*a, **k):
        n["optimise"] += 1
        return real_opt(*a, **k)

    monkeypatch.setattr(autotau, "optimise_tau", opt)
    return n


def frame(picture, ctx, model, live, camera, asked):
    return picture.update(ctx, model, Look(), live, camera, SIZE, after_live=asked)


def test_a_flip_is_handed_on_and_the_old_structure_stays_drawn_until_it_is_back(ctx, calls):
    cx = grid_gadgets((7, 6), seed=5, probs=(0, 0, 1))
    m = Model(cx)
    picture = Picture()
    picture.ensure_textures(ctx, SIZE, 0)
    v = fit_view(m.design.bounds(), SIZE, 0.05)
    camera = Camera(v.scale, v.center, True, v.scale)
    asked = []
    try:
        frame(picture, ctx, m, m.params, camera, lambda: asked.append(m.wanted()))
        first, old = picture.drawing, m.structure
        assert asked == [None]
        built = dict(calls)
        p = Params(tau=0.7, theta_deg=65.0)
        for live in (p, p.with_(theta_deg=65.2)):  # two frames past the threshold
            upd, drw = frame(picture, ctx, m, live, camera, lambda: asked.append(m.wanted()))
            assert upd is not None and drw is not None
        assert dict(calls) == built  # nothing rebuilt in a frame
        assert picture.drawing is first and m.structure is old
        assert asked[-1] is not None and asked[-1].restructure
        assert m.adopt(asked[-1].run())  # what the builder thread does
        assert calls["restructure"] == 1
        frame(picture, ctx, m, p.with_(theta_deg=65.2), camera, lambda: None)
        assert picture.drawing is not first and m.structure is not old
        got = picture.textures[0].target.read()
    finally:
        picture.release()
    # the picture is a fresh build's at these parameters (drawn the headless way)
    fresh = build_design(cx, p.with_(theta_deg=65.2))
    want = render_image(fresh, Look(), SIZE, view=camera.view(SIZE), samples=0, ctx=ctx)
    assert np.abs(got[..., :3].astype(int) - want[..., :3].astype(int)).max() <= 2


def test_tau_animated_with_auto_tau_never_optimises_in_a_frame(ctx, calls):
    from freeform.engine.complex.generators import delaunay

    m = Model(delaunay(100, seed=4), Params(tau_auto=True))
    assert calls["optimise"] == 1
    picture = Picture()
    picture.ensure_textures(ctx, SIZE, 0)
    v = fit_view(m.design.bounds(), SIZE, 0.05)
    camera = Camera(v.scale, v.center, True, v.scale)
    asked = []
    try:
        for t in np.linspace(0.8, 0.84, 6):
            live = Params(tau=float(t), tau_auto=True)
            frame(picture, ctx, m, live, camera, lambda: asked.append(m.wanted()))
    finally:
        picture.release()
    assert calls["optimise"] == 1
    assert all(job.optimise for job in asked[1:]) and asked[-1].params.tau == pytest.approx(0.84)
    assert m.design.auto_tau.options.start == pytest.approx(0.84)  # the shifted field


def test_a_change_of_samples_keeps_the_picture_a_cross_fade_fades_out(ctx):
    # an exhibition going from a plane (filled: 4× MSAA) to a globe (none)
    picture = Picture()
    try:
        assert picture.ensure_textures(ctx, SIZE, 4)
        cur = picture.textures[0]
        cur.target.fbo.use()
        cur.target.fbo.clear(0.2, 0.4, 0.6, 1.0)
        cur.resolve()
        cur.valid = True
        before = cur.fbo.read(components=4)
        picture.fade_in()
        assert picture.fading and picture.textures[1] is cur
        assert picture.ensure_textures(ctx, SIZE, 0)
        assert picture.textures[1] is cur and cur.valid and picture.fading
        assert cur.fbo.read(components=4) == before  # the faded-out picture is intact
        assert picture.textures[0].samples == 0 and cur.samples == 4
        assert not picture.ensure_textures(ctx, SIZE, 0)  # nothing more to remake
        picture.textures[0].valid = True  # the globe was drawn
        picture.fade_in()  # the next design: the old previous texture is drawn into
        assert picture.samples == 4 and picture.ensure_textures(ctx, SIZE, 0)
        assert picture.textures[1].samples == 0
    finally:
        picture.release()
