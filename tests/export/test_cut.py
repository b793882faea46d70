"""The cut mode's piece (``export.cut``): one set of closed outlines with the pattern in it.

- every face of the pattern is one hole: unframed, the design's faces one for one; framed
  (rect, circle, a region file with a hole), each piece of a face (shrunk by the band's
  half-width) inside the border's inner edge is one hole, and the frame's rings are the
  ``frame`` outlines;
- a framed screen is one piece of material (no island); a loose piece is counted;
- rasterised by rsvg, the cut file shows the pattern as hairlines (thin lines, not a black
  area), on a sheet of pixels and on a physical sheet.
"""

from __future__ import annotations

import io
import json
import shutil
import subprocess

import numpy as np
import pytest
import shapely

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.cut import cut_plan, drawn_layers, polygons_of
from freeform.export.fabrication import islands
from freeform.export.svg import design_svg
from freeform.export.workshop import Physical
from freeform.render.scene.compose import stroke_style
from freeform.render.style.look import Look
from freeform.render.style.resolved import resolve_style

SVG_NS = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(80, 8, "blue"))


@pytest.fixture(scope="module")
def ring_frame(tmp_path_factory) -> str:
    """A region file: a square with a square hole (fitted into the design's faces)."""
    path = tmp_path_factory.mktemp("frame") / "ring.json"
    outer = [[0, 0], [1, 0], [1, 1], [0, 1]]
    hole = [[0.35, 0.35], [0.35, 0.65], [0.65, 0.65], [0.65, 0.35]]
    path.write_text(json.dumps({"region": [outer, hole]}))
    return str(path)


def _roles(plan) -> dict[str, int]:
    roles = [o.role for o in plan.outlines()]
    return {r: roles.count(r) for r in ("cut", "frame")}


def _face_pieces(design, look) -> int:
    """The pieces of the design's faces, each shrunk by the band's half-width, that lie inside
    the frame's border: the holes a framed screen has (computed from the faces, not the plan)."""
    style = resolve_style(look, design.structure)
    w = stroke_style(design, style).half_width
    named, _, inside, _ = drawn_layers(design, style)
    inner = shapely.buffer(inside, -named["frame"].stroke.half_width, join_style="mitre")
    n = 0
    for f in design.faces():
        shrunk = shapely.buffer(shapely.Polygon(f["points"]), -w, join_style="mitre")
        n += len(polygons_of(shapely.intersection(shrunk, inner)))
    return n


@pytest.mark.parametrize("style", ["interlaced", "lines"])
def test_unframed_every_face_is_one_hole(design, style) -> None:
    plan = cut_plan(design, Look(style=style, finish="none"))
    assert _roles(plan) == {"cut": len(design.faces()), "frame": 1}
    assert islands(plan) == 0


@pytest.mark.parametrize(
    "frame, style, rings",
    [("rect", "interlaced", 1), ("circle", "interlaced", 1), ("circle", "lines", 1)],
)
def test_framed_the_pattern_stays(design, frame, style, rings) -> None:
    look = Look(style=style, finish="frame", frame=frame)
    plan = cut_plan(design, look)
    holes = _face_pieces(design, look)
    assert holes > 20  # the pattern, not only the frame's rings
    assert _roles(plan) == {"cut": holes, "frame": rings}
    assert plan.framed and islands(plan) == 0


def test_region_frame_with_a_hole(design, ring_frame) -> None:
    look = Look(style="interlaced", finish="frame", frame=ring_frame)
    plan = cut_plan(design, look)
    # the frame's outline and its hole's edge are both frame outlines, cut last
    assert _roles(plan) == {"cut": _face_pieces(design, look), "frame": 2}
    assert plan.frame_holes is not None and islands(plan) == 0


def test_a_loose_piece_is_an_island(design) -> None:
    from dataclasses import replace

    plan = cut_plan(design, Look(style="interlaced", finish="frame", frame="rect"))
    x0, y0, x1, y1 = plan.material.bounds
    loose = shapely.Point(x1 + 1.0, y1 + 1.0).buffer(0.1)  # a disc beside the frame
    assert islands(replace(plan, material=shapely.union(plan.material, loose))) == 1


# ------------------------------------------------------------------ rasterised by rsvg ---


def _rasterised(svg: str, width: int) -> np.ndarray:
    """rsvg's picture of ``svg`` at ``width`` pixels on white: True where anything is drawn."""
    from PIL import Image

    png = subprocess.run(
        ["rsvg-convert", "-w", str(width), "-b", "white"],
        input=svg.encode(),
        capture_output=True,
        check=True,
    ).stdout
    return np.asarray(Image.open(io.BytesIO(png)).convert("L")) < 250


@pytest.mark.skipif(shutil.which("rsvg-convert") is None, reason="needs rsvg-convert")
@pytest.mark.parametrize(
    "physical, frame, width",
    [
        (None, "rect", 4000),
        (Physical((400.0, 400.0)), "rect", 6000),
        (Physical((400.0, 400.0)), "rect", 1500),  # about its size at 96 pixels an inch
        (Physical((300.0, 300.0)), "circle", 3000),
    ],
)
def test_rsvg_shows_hairlines(design, physical, frame, width) -> None:
    import xml.etree.ElementTree as ET

    from scipy.ndimage import binary_erosion

    look = Look(style="interlaced", finish="frame", frame=frame)
    svg = design_svg(design, look, mode="cut", physical=physical)
    ink = _rasterised(svg, width)
    # a hairline is one user unit wide in rsvg (it ignores vector-effect): a pixel of --size
    # on a sheet of pixels, 0.0254 mm on a physical one
    unit_px = width / float(ET.fromstring(svg).get("viewBox").split()[2])
    # the pattern shows (not only the frame's ring: a ring of the sheet's size inks under
    # 0.1 % of it at 6000 pixels), as lines, never as an area: inked all over a box two pixels
    # wider than a hairline only where lines meet (a black file would be, almost everywhere)
    assert 0.003 < ink.mean() < 0.1, ink.mean()
    k = 2 * int(np.ceil(unit_px / 2)) + 3
    core = binary_erosion(ink, np.ones((k, k), bool))
    assert core.sum() < 0.01 * ink.sum(), (unit_px, core.sum(), ink.sum())
