"""Explicit-geometry layers as pattern layers: the one form the GPU draws.

A scene may hold, besides ``PatternLayer`` (what ``render.scene.compose`` makes of a design), layers
of explicit geometry for notebooks, figures and tests: ``records.LineLayer`` (segments and
polylines), ``interlace.BandLayer`` (interlaced bands cut at given crossings) and
``interlace.FillLayer`` (faces). :func:`as_pattern` turns each into a ``PatternLayer`` over a
point table of its own, so one prepared-layer class and one stroke program family draw them all.

How. Every stroke instance becomes one run of a strand (instances of one polyline in a row form
one strand, closed where the first instance has a joint at its start); the run ends are the
instances' points. Joints are recomputed on the GPU by the rule ``strokes.py`` uses (mitre while
the miter limit and both run lengths allow), so the result is the same. A band instance's cut
(centre c and unit normal n of the over strand there, ``band_geometry``) becomes two more
points of the table, c and c + n⊥, the line the shader cuts along; an instance carries one cut
(``runs.CLIP_SLOTS``), the nearer, if ``band_geometry`` gave it two (two under-crossings on one
segment within a band width of each other, which the interlace tests' strands never have).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from freeform.render.plane.interlace import BandLayer, FillLayer
from freeform.render.plane.layer import PatternLayer
from freeform.render.plane.runs import StrandNet, build_runs
from freeform.render.plane.strokes import StrokeGeometry
from freeform.render.scene.faces import FaceFill
from freeform.render.scene.records import LineLayer
from freeform.render.style.stroke import StrokeStyle

_NONE = np.zeros((0, 2), np.int64)


def strands_of(g: StrokeGeometry):
    """The instances of ``g`` as strands over a point table.

    Returns ``(net, points (T,) complex128, run_instance (R,) int64, strand_first (S,))``: the
    ``StrandNet``, its points, the instance each run of ``build_runs(net)`` draws, and the first
    instance of each strand.

    >>> from freeform.render.plane.strokes import segment_strokes
    >>> net, z, _, _ = strands_of(segment_strokes(np.array([[0.0, 0, 1, 0], [0, 1, 1, 1]])))
    >>> net.ptr.tolist(), z.tolist()
    ([0, 2, 4], [0j, (1+0j), 1j, (1+1j)])
    """
    n = g.count
    line, k0, join = g.line, g.k0, g.join
    start = np.ones(n, dtype=bool)
    if n > 1:
        start[1:] = (line[1:] != line[:-1]) | (k0[1:] < 0) | (k0[:-1] < 0) | (join[1:, 0] < 0)
    sid = np.cumsum(start) - 1
    first = np.flatnonzero(start)
    ninst = np.diff(np.r_[first, n])
    closed = join[first, 0] >= 0 if n else np.zeros(0, bool)
    counts = ninst + ~closed
    ptr = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
    pos = ptr[sid] + (np.arange(n) - first[sid])  # where each instance's p0 goes
    z = np.zeros(int(ptr[-1]), np.complex128)
    z[pos] = g.p0[:, 0] + 1j * g.p0[:, 1]
    last = first + ninst - 1
    opened = np.flatnonzero(~closed)
    z[ptr[opened] + ninst[opened]] = g.p1[last[opened], 0] + 1j * g.p1[last[opened], 1]
    inst_of = np.full(len(z), -1, np.int64)
    inst_of[pos] = np.arange(n)
    net = StrandNet(ptr, np.arange(len(z)), closed, _NONE, _NONE, np.zeros(len(z), bool))
    return net, z, inst_of, first


def line_pattern(layer: LineLayer) -> PatternLayer:
    """A ``LineLayer`` as a pattern layer (same widths, units, colour, cap, mitre limit)."""
    st = layer.style
    net, z, _, _ = strands_of(layer.geometry)
    stroke = StrokeStyle(
        kind="lines",
        half_width=0.5 * st.width,
        color=st.color,
        cap=st.cap,
        miter_limit=st.miter_limit,
        units=st.units,
        unite=True,  # a line layer is united (LineLayer's contract): lone segments overlap
    )
    return PatternLayer(net, build_runs(net), z, stroke)


def band_pattern(layer) -> PatternLayer:
    """An ``interlace.BandLayer`` as a pattern layer: its instances as runs, its cuts as pairs
    of extra points (see the module docstring)."""
    geo, st = layer.geometry, layer.style
    net, z, inst_of, first = strands_of(geo.strokes)
    runs = build_runs(net)
    inst = inst_of[net.ids[runs.v0]] if runs.count else np.zeros(0, np.int64)
    hw = geo.clip_hw[inst] if len(inst) else np.zeros((0, 2))
    slot = np.where(hw[:, 0] > 0, 0, 1)
    has = hw[np.arange(len(inst)), slot] > 0
    rows = np.flatnonzero(has)
    c = geo.clip[inst[rows], slot[rows]]
    o0 = c[:, 0] + 1j * c[:, 1]
    o1 = o0 + (c[:, 3] - 1j * c[:, 2])  # along the over strand: the normal turned a right angle
    base = len(z)
    z = np.concatenate([z, np.stack([o0, o1], axis=1).reshape(-1)])
    clips = np.full((runs.count, 1, 2), -1, np.int64)
    clips[rows, 0, 0] = base + 2 * np.arange(len(rows))
    clips[rows, 0, 1] = base + 2 * np.arange(len(rows)) + 1
    runs = replace(runs, clips=clips)
    stroke = StrokeStyle(
        kind="bands",
        half_width=st.half_width,
        outline=min(st.outline, st.half_width),
        gap=st.gap,
        gap_fill=st.gap_fill,
        fills=tuple(st.fills),
        outline_color=st.outline_color,
        miter_limit=st.miter_limit,
    )
    strand_fill = geo.fill[first] if len(first) else None
    return PatternLayer(net, runs, z, stroke, None, strand_fill)


def fill_pattern(layer) -> PatternLayer:
    """An ``interlace.FillLayer`` as a pattern layer of faces only (over the faces' points)."""
    faces = layer.faces
    z = faces.points[:, 0] + 1j * faces.points[:, 1]
    ids = np.arange(len(z), dtype=np.int64)
    empty = StrandNet([0], [], [], _NONE, _NONE, [])
    fill = FaceFill(faces.ptr, ids, layer.colors)
    return PatternLayer(empty, build_runs(empty), z, None, fill)


def as_pattern(layer) -> PatternLayer:
    """Any scene layer as the ``PatternLayer`` the renderer draws."""
    if isinstance(layer, PatternLayer):
        return layer
    if isinstance(layer, LineLayer):
        return line_pattern(layer)
    if isinstance(layer, BandLayer):
        return band_pattern(layer)
    if isinstance(layer, FillLayer):
        return fill_pattern(layer)
    raise TypeError(f"no pattern form for layer type {type(layer).__name__}")


__all__ = ["as_pattern", "band_pattern", "fill_pattern", "line_pattern", "strands_of"]
