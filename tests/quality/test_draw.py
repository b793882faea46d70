"""The deviation style without GL: colours, faces, SVG (the pixels: tests/render)."""

import re

import numpy as np
import pytest

from freeform.draw import Look, scene_for
from freeform.engine.design import build_structure, evaluate
from freeform.engine.generators import delaunay
from freeform.engine.params import Params
from freeform.engine.patch import CYCLIC
from freeform.engine.quality import design_deviation
from freeform.quality.draw import (
    DEVIATION_MAX,
    NEUTRAL,
    RAMP,
    deviation_colors,
    deviation_faces,
    deviation_svg,
)
from freeform.render.interlace import FillLayer
from freeform.render.scene import LineLayer


@pytest.fixture(scope="module")
def structure():
    return build_structure(delaunay(150, seed=8))


def test_ramp_runs_green_yellow_red_and_clips():
    c = deviation_colors(np.array([0, DEVIATION_MAX / 2, DEVIATION_MAX, 1.0, np.nan]))
    assert np.allclose(c[:3, :3], RAMP) and np.allclose(c[3, :3], RAMP[2])
    assert np.allclose(c[4, :3], RAMP[2])  # a degenerate filler is drawn red
    assert (c[:, 3] == 1).all()


@pytest.mark.parametrize("auto", [False, True])
def test_faces_are_the_drawn_polygons_coloured_by_deviation(structure, auto):
    d = evaluate(structure, Params(tau=0.72, tau_auto=auto))
    faces, colors = deviation_faces(d)
    drawn = structure.motifs.drawn_polys
    assert faces.count == len(drawn)
    poly, dev = design_deviation(d)
    where = {int(g): i for i, g in enumerate(drawn)}
    rows = [where[int(g)] for g in poly]
    assert np.allclose(colors[rows], deviation_colors(dev))
    cyc = np.flatnonzero(structure.patch.kind[drawn] == CYCLIC)
    assert np.allclose(colors[cyc], NEUTRAL)
    # the faces are the design file's polygons, in the same order, at the design's τ
    file_polys = d.polygons()
    for g in (0, len(drawn) // 2, len(drawn) - 1):
        q = faces.points[faces.ptr[g] : faces.ptr[g + 1]]
        assert np.allclose(q, file_polys[g]["points"], atol=1e-12)


def test_scene_for_dispatches_the_style(structure):
    scene = scene_for(evaluate(structure, Params()), Look(style="deviation"))
    kinds = [type(layer) for layer in scene.layers]
    assert kinds == [FillLayer, LineLayer, LineLayer]


def test_svg_has_one_coloured_polygon_per_drawn_polygon(structure):
    d = evaluate(structure, Params(tau=0.7))
    svg = deviation_svg(d, Look(style="deviation"))
    fills = re.findall(r'<polygon points="[^"]+" fill="(#[0-9a-f]{6})"/>', svg)
    assert len(fills) == len(structure.motifs.drawn_polys)
    assert svg.count("<path ") == 1 and svg.rstrip().endswith("</svg>")


def test_triangles_are_cached_per_structure_and_cover_every_polygon(structure):
    from freeform.quality.draw import deviation_layers, structure_triangles

    a = deviation_layers(evaluate(structure, Params(tau=0.7)), Look())[0]
    b = deviation_layers(evaluate(structure, Params(tau=0.85)), Look())[0]
    assert a.triangles is b.triangles is structure_triangles(structure)
    sizes = np.diff(a.faces.ptr)
    assert len(a.triangles) == int((sizes - 2).sum())
