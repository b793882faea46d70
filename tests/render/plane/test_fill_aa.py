"""Anti-aliased face fills: a face's edge is smoothed where the picture is multisampled (PNGs;
the viewer with ``--samples``, tests/viewer/test_drawing_samples.py).

A lone face (no strands over its edges) of a tilted square: pixels along its edges take
intermediate colours, and the image's ink equals the square's area to within a small fraction
of a pixel per unit of edge; without multisampling (the control) every pixel is one of two
colours."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.render.gl.offscreen import render
from freeform.render.plane.layer import pattern_layer
from freeform.render.plane.runs import StrandNet
from freeform.render.scene.faces import FaceFill
from freeform.render.scene.records import Background, Scene
from freeform.render.scene.view import View

SIDE = 40.0  # pixels


def _square_scene():
    c = SIDE / 2 * np.exp(1j * (np.radians(20) + np.pi / 2 * np.arange(4))) * np.sqrt(2)
    empty = StrandNet([0], [], [], np.zeros((0, 2)), np.zeros((0, 2)), [])
    faces = FaceFill([0, 4], np.arange(4), [[0.0, 0.0, 0.0, 1.0]])
    layer = pattern_layer(empty, c, None, faces)
    return Scene((layer,), Background("#ffffff"))


@pytest.mark.parametrize("samples", [None, 0])
def test_face_edges_are_smoothed(ctx, samples) -> None:
    scene = _square_scene()
    view = View(96, 96, 1.0, (0.0, 0.0))
    img = render(scene, (96, 96), view=view, samples=samples, ctx=ctx)[..., 0].astype(float)
    ink = (255 - img) / 255
    mid = ((ink > 0.05) & (ink < 0.95)).sum()
    if samples == 0:  # the control: no smoothing without multisampling
        assert mid == 0
        return
    assert scene.needs_msaa()
    assert mid > 0.6 * 4 * SIDE  # about one intermediate pixel per pixel of edge
    # coverage is right on average: ink = area to a twentieth of a pixel per unit of edge
    assert abs(ink.sum() - SIDE**2) < 0.05 * 4 * SIDE
