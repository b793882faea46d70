"""Explicit-geometry layers as pattern layers (``render.scene.layers``): the strands, points and
cuts the one GPU path draws them with (no GL here; the pixels: test_lines, test_interlace)."""

from __future__ import annotations

import numpy as np
import pytest
from render_synthetic import square_weave, two_strands

from freeform.render import LineLayer, LineStyle, line_geometry
from freeform.render.plane.interlace import BandLayer, BandStyle, FillLayer, band_geometry
from freeform.render.scene.layers import as_pattern, strands_of


def test_polylines_and_segments_become_strands_over_their_points() -> None:
    zig = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    seg = np.array([[5.0, 5.0, 6.0, 5.0]])
    g = line_geometry(seg, [zig, square], closed=[False, True])
    net, z, run_instance, first = strands_of(g)
    # one strand per lone segment and per polyline; an open one lists its last point too
    assert net.ptr.tolist() == [0, 2, 5, 9]
    assert net.closed.tolist() == [False, False, True]
    want = np.concatenate([seg.reshape(2, 2), zig, square])
    assert np.allclose(np.c_[z.real, z.imag], want)
    assert first.tolist() == [0, 1, 3]
    # every instance is drawn by exactly one table point, the one at its start
    assert sorted(run_instance[run_instance >= 0].tolist()) == list(range(g.count))


def test_a_line_layer_keeps_its_style() -> None:
    style = LineStyle(3.0, "px", (0.2, 0.3, 0.4, 0.5), "square", 2.5)
    layer = as_pattern(LineLayer(line_geometry(np.array([[0.0, 0, 1, 1]])), style))
    st = layer.stroke
    assert (st.half_width, st.units, st.cap, st.miter_limit) == (1.5, "px", "square", 2.5)
    assert st.color == style.color and st.united and layer.pad_px() == 1.5


def test_band_cuts_lie_on_the_over_strands_centre_line() -> None:
    """Each cut is on a run of the under strand, and its two points lie on the over strand's
    centre line through the crossing (the line the shader cuts along)."""
    strands, crossings = two_strands(70.0, over=1)
    style = BandStyle(0.5, 0.2, 0.1)
    layer = as_pattern(BandLayer(band_geometry(strands, crossings, style), style))
    runs = layer.runs
    cut = runs.clips[:, 0, 0] >= 0
    assert cut.sum() == 2 and set(runs.strand[cut].tolist()) == {0}  # strand 1 is over
    d = np.exp(1j * np.radians(70.0))
    for r in np.flatnonzero(cut):
        o0, o1 = layer.points[runs.clips[r, 0]]
        assert abs(o0) < 1e-12  # the crossing
        assert abs(((o1 - o0) / d).imag) < 1e-12  # along the over strand
    assert layer.stroke.kind == "bands" and layer.stroke.gap == 0.2


def test_a_weave_has_one_cut_per_under_crossing_and_fills_per_strand() -> None:
    strands, crossings, faces = square_weave()
    style = BandStyle(0.07, 0.03, 0.015, fills=("#c03020", "#2050c0"))
    layer = as_pattern(BandLayer(band_geometry(strands, crossings, style), style))
    cut_points = layer.points[layer.runs.clips[layer.runs.clips[:, 0, 0] >= 0, 0, 0]]
    cross = crossings.point[:, 0] + 1j * crossings.point[:, 1]
    # every crossing cuts its under band on both sides of it (two runs meet there)
    hits = np.abs(cut_points[:, None] - cross[None]).min(axis=0)
    assert len(cut_points) == 2 * crossings.count and hits.max() < 1e-12
    assert layer.strand_fill.tolist() == [0, 1]
    fills = as_pattern(FillLayer.from_palette(faces, "zellige"))
    assert fills.stroke is None and fills.faces.count == faces.count
    assert np.allclose(fills.points[fills.faces.ids], faces.points @ [1, 1j])


def test_an_unknown_layer_is_refused_by_name() -> None:
    class Sprite:
        pass

    with pytest.raises(TypeError, match="Sprite"):
        as_pattern(Sprite())
