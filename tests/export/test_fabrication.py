"""Can the piece be made (``export.fabrication``): the kerf measured, the smallest feature found
and repaired on a piece of known sizes, and the report's numbers against the outlines.

- kerf K: every outline lies K/2 off the material, on the waste's side (the distance measured
  from the tool's path to the drawn piece), and what the tool leaves is the drawn piece;
- --min-feature W on a plate with a band 1 mm wide and a hole 0.6 mm across: both found, their
  sizes and places given; the repair leaves neither;
- the report: areas, lengths in mm, pierces and time from the outlines themselves.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export import fabrication as fab
from freeform.export.cut import CutPlan, cut_plan, polygons_of
from freeform.export.linework import cut_linework
from freeform.export.sheet import Sheet
from freeform.export.workshop import Physical, linework_sheet
from freeform.render.style.look import Look


@pytest.fixture(scope="module")
def framed():
    """A framed screen's plan on a 400 mm sheet."""
    d = build_design(delaunay(60, 8, "blue"))
    look = Look(style="interlaced", finish="frame", frame="rect")
    plan = cut_plan(d, look)
    return plan, linework_sheet(cut_linework(plan), look, physical=Physical((400.0, 400.0)))


def _boundary_points(geom) -> np.ndarray:
    """Every vertex of a polygonal geometry's outlines, ``(n, 2)``."""
    return np.concatenate(
        [np.asarray(r.coords) for g in polygons_of(geom) for r in (g.exterior, *g.interiors)]
    )


@pytest.mark.parametrize("kerf_mm", [0.1, 0.3])
def test_kerf_offset_measured(framed, kerf_mm) -> None:
    plan, sheet = framed
    cut = fab.kerf_plan(plan, kerf_mm, sheet.scale)
    # the tool's path, every vertex of it, runs K/2 from the drawn piece (the buffer's arcs are
    # chords: within 1.5 % of K/2 inside)
    path = _boundary_points(cut.material)
    off = shapely.distance(plan.material, shapely.points(path)) * sheet.scale
    assert np.allclose(off, kerf_mm / 2, rtol=0.015), (off.min(), off.max())
    # on the waste's side: the holes shrink (the path is inside them), the outline grows
    assert shapely.contains(cut.material, shapely.buffer(plan.material, -1e-9))
    holes = [len(g.interiors) for g in polygons_of(cut.material)]
    assert sum(holes) == sum(len(g.interiors) for g in polygons_of(plan.material))
    # no point of the drawn piece's outline is nearer to the path than K/2 (the beam's edge
    # grazes it): K/2 along its edges, more at a hole's corners, which the path rounds
    drawn = shapely.points(_boundary_points(plan.material))
    back = shapely.distance(shapely.boundary(cut.material), drawn) * sheet.scale
    assert back.min() > kerf_mm / 2 * (1 - 0.015)
    # what a beam K wide leaves along the path is the drawn piece: the bands keep their width
    left = shapely.buffer(cut.material, -0.5 * kerf_mm / sheet.scale)
    assert abs(left.area - plan.material.area) < 2e-3 * plan.material.area


def test_no_kerf_is_the_drawn_piece(framed) -> None:
    plan, sheet = framed
    assert fab.kerf_plan(plan, 0.0, sheet.scale) is plan


def _plate() -> CutPlan:
    """A 100 × 100 mm plate (a sheet of scale 1) with two 10 mm holes 1 mm apart, a hole
    0.6 mm across and a hole 20 mm across far from the others."""
    plate = shapely.box(0, 0, 100, 100)
    holes = [
        shapely.box(20, 20, 30, 30),
        shapely.box(31, 20, 41, 30),
        shapely.box(70, 70, 70.6, 70.6),
        shapely.box(60, 10, 80, 30),
    ]
    return CutPlan(
        shapely.difference(plate, shapely.union_all(holes)), True, None, np.zeros((0, 2))
    )


def test_min_feature_finds_and_repairs() -> None:
    sheet = Sheet(100.0, 100.0, 1.0, 0j)
    plan = _plate()
    check = fab.feature_check(plan, 2.0, sheet)
    assert len(check.narrow) == 1 and len(check.small) == 1
    band, hole = check.narrow[0], check.small[0]
    assert abs(band.value - 1.0) < 1e-9 and abs(band.at - complex(30.5, 25.0)) < 5.01
    assert abs(hole.value - 0.6) < 0.02 * 2.0 and abs(hole.at - complex(70.3, 70.3)) < 0.05
    line = check.line("mm")
    assert "1 bands narrower (worst 1 mm)" in line and "1 holes smaller (worst 0.6" in line
    fixed = fab.repair(plan, 2.0, 1.0)
    assert fab.feature_check(fixed, 2.0, sheet).ok
    assert fab.islands(fixed) == 0
    # the small hole is filled; the two close holes stay holes, 2 mm apart or more; the far
    # hole is untouched
    (piece,) = polygons_of(fixed.material)
    kept = [shapely.Polygon(r) for r in piece.interiors]
    assert len(kept) == 3
    assert any(abs(h.area - 400.0) < 1e-6 for h in kept)
    close = [h for h in kept if h.area < 400.0]
    assert shapely.distance(close[0], close[1]) >= 2.0 - 1e-9


def test_a_kerf_wider_than_a_hole_closes_it_and_says_so() -> None:
    """The plate's 0.6 mm hole is not cut by a 1 mm beam (its path inside is empty); a 0.3 mm
    beam cuts every hole, and the 10 mm ones close only under a kerf over 10 mm."""
    plan = _plate()
    assert fab.closed_by_kerf(plan, 1.0, 1.0) == 1
    assert fab.closed_by_kerf(plan, 0.3, 1.0) == 0
    assert fab.closed_by_kerf(plan, 0.0, 1.0) == 0
    assert fab.closed_by_kerf(plan, 9.5, 1.0) == 1
    assert fab.closed_by_kerf(plan, 10.5, 1.0) == 3  # the 20 mm hole is still cut


def test_min_feature_passes_a_clean_plate() -> None:
    sheet = Sheet(100.0, 100.0, 1.0, 0j)
    plan = CutPlan(
        shapely.difference(shapely.box(0, 0, 100, 100), shapely.box(40, 40, 60, 60)),
        True,
        None,
        np.zeros((0, 2)),
    )
    check = fab.feature_check(plan, 2.0, sheet)
    assert check.ok and "no band narrower, no hole smaller" in check.line()


def test_report_numbers_from_the_outlines(framed) -> None:
    plan, sheet = framed
    lw = cut_linework(plan)
    data = fab.report(plan, lw, sheet, 0.0, 25.0, None)
    s = sheet.scale
    assert data["unit"] == "mm" and data["islands"] == 0
    # lengths: the material's boundary (holes and outline) is what is cut through
    assert np.isclose(data["length"]["through"], plan.material.boundary.length * s, rtol=1e-6)
    holes = sum(r.length for g in polygons_of(plan.material) for r in g.interiors)
    assert np.isclose(data["length"]["cut"], holes * s, rtol=1e-6)
    marks = float(np.abs(plan.engrave[:, 1] - plan.engrave[:, 0]).sum()) * s
    assert np.isclose(data["length"]["engrave"], marks, rtol=1e-6)
    total = data["length"]["through"] + data["length"]["engrave"]
    assert np.isclose(data["time_s"], total / 25.0, atol=0.06)
    # areas: what stays and what falls out make the piece's outline
    a = data["areas"]
    assert np.isclose(a["material"], plan.material.area * s * s)
    assert np.isclose(a["material"] + a["holes"], a["outline"])
    assert data["pierces"] == data["outlines"]["cut"] + data["outlines"]["frame"]
