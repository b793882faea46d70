"""The deviation style without GL: colours, faces, its composition, SVG (the pixels:
tests/render)."""

import re

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.engine.pattern.patch import CYCLIC
from freeform.engine.quality.deviation import design_deviation
from freeform.export.svg import design_svg
from freeform.render.scene.compose import Composition, scene_for
from freeform.render.scene.deviation import (
    DEVIATION_MAX,
    EDGE,
    LINE,
    NEUTRAL,
    RAMP,
    deviation_colors,
    deviation_faces,
)
from freeform.render.style.look import Look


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
    """The style's scene: the drawn polygons as faces with their outlines, then the strands as
    lines on top, in the style's colours."""
    d = evaluate(structure, Params(tau=0.72))
    polygons, lines = scene_for(d, Look(style="deviation")).layers
    faces, colors = deviation_faces(d)
    assert polygons.faces.count == faces.count == len(structure.motifs.drawn_polys)
    assert np.allclose(polygons.faces.colors, colors)
    z = polygons.points[polygons.faces.ids]
    assert np.allclose(np.c_[z.real, z.imag], faces.points, atol=1e-12)
    assert polygons.stroke.color == EDGE and polygons.net.closed.all()
    assert lines.faces is None and lines.stroke.color == LINE
    assert lines.net.count == len(d.segments) and not lines.net.closed.any()
    a, b = lines.points[lines.net.ids[0::2]], lines.points[lines.net.ids[1::2]]
    assert np.allclose(np.c_[a.real, a.imag, b.real, b.imag], d.segments)


def test_svg_has_one_coloured_polygon_per_drawn_polygon(structure):
    d = evaluate(structure, Params(tau=0.7))
    svg = design_svg(d, Look(style="deviation"))
    fills = re.findall(r'<polygon points="[^"]+" fill="(#[0-9a-f]{6})"/>', svg)
    assert len(fills) == len(structure.motifs.drawn_polys)
    assert svg.count("<path ") == 1 and svg.rstrip().endswith("</svg>")


def test_static_layers_are_made_once_per_structure(structure):
    """Two τ of one structure share the index data (on ``structure.derived``); only the
    coordinates and colours differ."""
    a = Composition(structure, Look(style="deviation"))
    b = Composition(structure, Look(style="deviation"))
    assert a.layers[0].net is b.layers[0].net and a.layers[0].runs is b.layers[0].runs
    fa = a.frame(evaluate(structure, Params(tau=0.7)))
    fb = a.frame(evaluate(structure, Params(tau=0.85)))
    assert len(fa[0].points) == len(fb[0].points) and not np.allclose(fa[0].points, fb[0].points)
    assert not np.allclose(fa[0].colors, fb[0].colors)
    sizes = np.diff(a.layers[0].faces.ptr)
    assert (sizes >= 3).all() and len(a.layers[0].faces.ids) == int(sizes.sum())
