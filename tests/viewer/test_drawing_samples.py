"""The viewer draws its default picture without multisampling: the strokes' own exact coverage
anti-aliases it, and the picture is the multisampled one's to within a few levels.

Two live renders of the same frame (the viewer's drawing class into an off-screen target of
the window's kind), the reference with 4× multisampling (what the viewer drew by default
before), the other with the viewer's default samples: a Delaunay design of about 220 rosettes
interlaced with faces (the default look) at 640×360, as the viewer first shows it and zoomed
in 4×. Measured: mean absolute difference 0.9 and 0.4 levels of 255, 99th percentile of the
pixels' largest channel difference 17 and 14 levels (1,001 rosettes at 1280×720: 1.1 and 17),
the differences single pixels along band edges and where a thin band lets a face edge show."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.render.gl.renderer import Target
from freeform.render.scene.view import View
from freeform.render.style.look import Look
from freeform.viewer.drawing import DRAWING, samples_for

SIZE = (640, 360)
#: the thresholds (levels of 255): mean absolute difference, 99th percentile of the pixels'
#: largest channel difference
MEAN_LEVELS, P99_LEVELS = 2.0, 24.0


@pytest.fixture(scope="module")
def model():
    m = Model(delaunay(300, seed=1), Params())
    m.settle()
    return m


def _frame(ctx, drawing, view, samples: int) -> np.ndarray:
    target = Target.offscreen(ctx, SIZE, samples)
    try:
        drawing.draw(view, target)
        return target.read().astype(np.int16)
    finally:
        target.release()


@pytest.mark.parametrize("zoom", [1.0, 4.0])
def test_the_default_picture_is_the_multisampled_one(ctx, model, zoom) -> None:
    look = Look()
    assert samples_for(look) == 0
    with DRAWING(ctx, model.structure, look) as drawing:
        drawing.update(model.design)
        fit = drawing.view(SIZE)
        view = View(SIZE[0], SIZE[1], fit.scale * zoom, fit.center)
        reference = _frame(ctx, drawing, view, 4)
        default = _frame(ctx, drawing, view, samples_for(look))
    diff = np.abs(reference - default)[..., :3]
    assert diff.mean() < MEAN_LEVELS
    assert np.percentile(diff.max(axis=2), 99) < P99_LEVELS
    # not a blank comparison: the pattern covers much of the frame in several colours
    assert len(np.unique(reference.reshape(-1, 4)[::97], axis=0)) > 20


def test_the_viewer_multisamples_only_faces_no_strand_covers() -> None:
    assert samples_for(Look(style="interlaced")) == 0
    assert samples_for(Look(style="filled")) == 0
    assert samples_for(Look(style="lines")) == 0
    assert samples_for(Look(style="deviation")) == 4
    assert samples_for(Look(), 4) == 4  # --samples 4: the multisampled picture, as before
