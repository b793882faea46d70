"""SVG for editors and machines.

- paint mode: Inkscape layers; one group per strand, each the design file's strand (its band
  geometry lies along that strand's polyline and nowhere else); faces grouped by class;
- cut mode: closed outlines (the cut and frame layers; the engrave layer scores the weave), no
  edge drawn twice, enclosing the bands' area (the PNG's band pixels, rasterised independently).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.cut import cut_plan
from freeform.export.linework import cut_linework
from freeform.export.png import render_image
from freeform.export.svg import INKSCAPE_NS, design_svg
from freeform.export.workshop import linework_sheet
from freeform.render.scene.compose import drawing_bounds, image_margin, stroke_style
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import palette

SVG_NS = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(50, 8, "blue"))


def _points(d: str) -> np.ndarray:
    """Every coordinate pair of a path's data (M/L only: arcs' radii are not points), world y."""
    out = []
    for cmd, body in re.findall(r"([MLAZ])([^MLAZ]*)", d):
        v = [float(t) for t in re.findall(r"[-+]?\d*\.?\d+(?:e[-+]?\d+)?", body)]
        if cmd in "ML":
            out += [complex(v[i], -v[i + 1]) for i in range(0, len(v) - 1, 2)]
        elif cmd == "A":
            out.append(complex(v[5], -v[6]))
    return np.array(out)


def test_layers_and_one_group_per_strand(design) -> None:
    look = Look(style="interlaced", finish="none")
    root = ET.fromstring(design_svg(design, look))
    layers = [g for g in root.iter(f"{SVG_NS}g") if g.get(f"{{{INKSCAPE_NS}}}groupmode") == "layer"]
    assert [g.get(f"{{{INKSCAPE_NS}}}label") for g in layers] == ["background", "faces", "bands"]
    groups = {g.get("id"): g for g in root.iter(f"{SVG_NS}g") if g.get("class") == "strand"}
    pieces, _ = design.strand_listing()
    assert len(groups) == len(pieces)  # the design file's strands, one group each
    w = stroke_style(design, look).half_width
    for s, (pts, closed) in enumerate(pieces):
        g = groups[f"strand-{s}"]
        z = np.concatenate([_points(p.get("d")) for p in g.iter(f"{SVG_NS}path")])
        # every point of the group lies within the band of strand s (mitre tips: up to 4w)
        seg = np.r_[pts, pts[:1]] if closed else pts
        t = np.linspace(0, 1, 20)
        dense = (seg[:-1, None] * (1 - t) + seg[1:, None] * t).ravel()
        dist, _ = cKDTree(np.c_[dense.real, dense.imag]).query(np.c_[z.real, z.imag])
        assert dist.max() < 4.5 * w, (s, dist.max() / w)
    # faces by class
    classes = {
        g.get("class") for g in root.iter(f"{SVG_NS}g") if g.get("id", "").startswith("faces-")
    }
    assert classes <= {"star", "petal", "other"} and "star" in classes


def _outline_paths(svg: str) -> list[str]:
    """The path data of the cut mode's cut and frame layers (what is cut through)."""
    root = ET.fromstring(svg)
    layers = [g for g in root.iter(f"{SVG_NS}g") if g.get("id") in ("cut", "frame")]
    assert {g.get("id") for g in layers} >= {"cut", "frame"}
    return [p.get("d") for g in layers for p in g.iter(f"{SVG_NS}path")]


def _edges(svg: str) -> list[tuple[complex, complex]]:
    out = []
    for d in _outline_paths(svg):
        for sub in d.split("M")[1:]:
            assert sub.endswith("Z")  # every outline is closed
            z = _points("M" + sub)
            out += list(zip(z, np.roll(z, -1), strict=True))
    return out


def test_cut_mode_outlines_are_closed_and_never_overlap(design) -> None:
    svg = design_svg(design, Look(style="interlaced"), mode="cut")
    assert "<rect" not in svg and 'fill="none"' in svg
    edges = _edges(svg)
    a = np.array([e[0] for e in edges])
    b = np.array([e[1] for e in edges])
    t = np.array([0.23, 0.5, 0.77])
    samples = (a[:, None] * (1 - t) + b[:, None] * t).ravel()
    owner = np.repeat(np.arange(len(edges)), len(t))
    tree = cKDTree(np.c_[samples.real, samples.imag])
    pairs = tree.query_pairs(1e-5, output_type="ndarray")
    shared = pairs[owner[pairs[:, 0]] != owner[pairs[:, 1]]]
    assert len(shared) == 0, f"{len(shared)} samples of one edge lie on another"


def test_cut_mode_encloses_the_band_area(ctx, design) -> None:
    # the piece keeps its bands whole where they pass under (no gap is cut: it would cut every
    # band into loose pieces), so the picture it is measured against is drawn without gaps
    look = Look(
        style="interlaced",
        fill_faces=False,
        gap_fill="under",
        gap=0.0,
        outline=0.0,
        min_outline_px=0.0,
    )
    svg = design_svg(design, look, mode="cut")
    area = 0.0
    for d in _outline_paths(svg):
        z = _points(d)
        area += 0.5 * float((z.conjugate() * np.roll(z, -1)).imag.sum())
    # the outlines lie on a sheet of --size pixels: back to world units
    sheet = linework_sheet(cut_linework(cut_plan(design, look)), look)
    area = abs(area) / sheet.scale**2
    size = (500, 500)
    view = fit_view(drawing_bounds(design, look), size, image_margin(design, look))
    img = render_image(design, look, size, ctx=ctx)[..., :3].astype(float)
    bg = to_uint8(palette(look.palette).background)[:3].astype(float)
    fill = to_uint8(palette(look.palette).band_fills[0])[:3].astype(float)
    v = fill - bg
    cover = np.clip(((img - bg) @ v) / (v @ v), 0, 1).sum() / view.scale**2
    # exteriors counter-clockwise, holes clockwise: the signed sum is the bands' area
    assert abs(area - cover) < 0.01 * cover, (abs(area), cover)
