"""Adopting a bowtie barrel's X/PIC flip costs the render thread an upload only: the builder
thread (``Builder.refresh`` given the look, ``builder.run_refresh``) prepares the new
structure's drawing on the CPU (composition, runs, faces, triangles), and the picture drawn
after adoption is a fresh build's."""

from __future__ import annotations

import collections
import threading

import numpy as np
import pytest

from freeform.engine.complex.generators import grid_gadgets
from freeform.engine.design.planar import build_design
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.export.png import render_image
from freeform.render.plane import live, pattern, tables
from freeform.render.scene import compose
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.viewer.builder import Builder
from freeform.viewer.camera import Camera
from freeform.viewer.drawing import Picture

SIZE = (96, 72)
#: the largest channel difference (of 255) between the live picture and a fresh render
#: (the same tolerance as test_picture's: float32 rounding at a few edge pixels)
PIXEL_TOLERANCE = 2
#: past the (7, 6) grid's X/PIC threshold (test_picture's parameters)
FLIPPED = Params(tau=0.7, theta_deg=65.2)


@pytest.fixture
def preparation(monkeypatch):
    """Counts the CPU preparation (``layer_tables``, compositions made) per thread."""
    n = collections.Counter()
    real_tables, real_comp = tables.layer_tables, compose.Composition

    def counted_tables(*a, **k):
        n[("tables", threading.current_thread().name)] += 1
        return real_tables(*a, **k)

    class Counted(real_comp):
        def __init__(self, *a, **k):
            n[("composition", threading.current_thread().name)] += 1
            super().__init__(*a, **k)

    monkeypatch.setattr(tables, "layer_tables", counted_tables)
    monkeypatch.setattr(pattern, "layer_tables", counted_tables)
    monkeypatch.setattr(live, "layer_tables", counted_tables)
    monkeypatch.setattr(compose, "Composition", Counted)
    return n


def _flip(ctx, look: Look, warm: bool, preparation):
    """Draw the grid, animate past the threshold, run the flip on the builder thread, adopt
    it and draw again; (picture, camera, preparation on the render thread)."""
    cx = grid_gadgets((7, 6), seed=5, probs=(0, 0, 1))
    m = Model(cx)
    picture = Picture()
    picture.ensure_textures(ctx, SIZE, 0)
    v = fit_view(m.design.bounds(), SIZE, 0.05)
    camera = Camera(v.scale, v.center, True, v.scale)
    main = threading.current_thread().name
    try:
        picture.update(ctx, m, look, m.params, camera, SIZE)
        picture.update(ctx, m, look, FLIPPED, camera, SIZE)
        job = m.wanted()
        assert job is not None and job.restructure
        b = Builder()  # the viewer's builder thread runs the flip (and, given the look, warms)
        try:
            b.refresh(job, look if warm else None)
            assert b.wait(60)
            (result,) = b.poll()
        finally:
            b.close()
        assert result.ok
        before = {k: v for k, v in preparation.items() if k[1] == main}
        assert m.adopt(result.done, evaluate=False)
        first = picture.drawing
        picture.update(ctx, m, look, FLIPPED.with_(theta_deg=65.21), camera, SIZE)
        picture.update(ctx, m, look, FLIPPED, camera, SIZE)
        assert picture.drawing is not first  # a new drawing for the new structure
        got = picture.textures[0].target.read()
    finally:
        picture.release()
    on_render = {k[0]: v - before.get(k, 0) for k, v in preparation.items() if k[1] == main}
    return got, camera, on_render, cx


@pytest.mark.parametrize("style", ["interlaced", "filled"])
def test_adopting_a_warmed_flip_prepares_nothing_on_the_render_thread(ctx, preparation, style):
    look = Look(style=style)
    got, camera, on_render, cx = _flip(ctx, look, True, preparation)
    assert on_render.get("tables", 0) == 0 and on_render.get("composition", 0) == 0
    assert preparation[("tables", "freeform-builder")] >= 1  # the builder did it instead
    fresh = build_design(cx, FLIPPED)
    want = render_image(fresh, look, SIZE, view=camera.view(SIZE), samples=0, ctx=ctx)
    diff = np.abs(got[..., :3].astype(int) - want[..., :3].astype(int)).max()
    assert diff <= PIXEL_TOLERANCE


def test_without_the_look_the_render_thread_prepares_the_flip_itself(ctx, preparation):
    """The counter sees the preparation where it happens (the check above can fail)."""
    _, _, on_render, _ = _flip(ctx, Look(style="interlaced"), False, preparation)
    assert on_render.get("tables", 0) >= 1 and on_render.get("composition", 0) >= 1
