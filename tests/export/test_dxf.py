"""The DXF writer (``export.dxf``), read back by ezdxf: closed LWPOLYLINEs in millimetres on the
layers CUT, FRAME and ENGRAVE, units in the header, the piece at the size asked for."""

from __future__ import annotations

import io

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.workshop import Physical, design_linework, linework_sheet
from freeform.render.style.look import Look
from freeform.render.style.resolved import resolve_style

ezdxf = pytest.importorskip("ezdxf")


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(60, 8, "blue"))


def _read(design, look, size, mode="cut"):
    from freeform.export.dxf import linework_dxf

    style = resolve_style(look, design.structure)
    lw = design_linework(design, style, mode)
    sheet = linework_sheet(lw, style.look, physical=Physical(size))
    doc = ezdxf.read(io.StringIO(linework_dxf(lw, sheet).decode("utf-8")))
    return lw, doc


def _points(e) -> np.ndarray:
    return np.array([(x, y) for x, y, *_ in e.get_points("xy")])


@pytest.mark.parametrize("frame, size", [("rect", (400.0, 400.0)), ("circle", (300.0, 200.0))])
def test_closed_polylines_in_mm_on_their_layers(design, frame, size) -> None:
    lw, doc = _read(design, Look(style="interlaced", finish="frame", frame=frame), size)
    assert doc.header["$INSUNITS"] == 4  # millimetres
    assert doc.units == 4
    assert {"CUT", "FRAME", "ENGRAVE"} <= {layer.dxf.name for layer in doc.layers}
    msp = doc.modelspace()
    assert {e.dxftype() for e in msp} == {"LWPOLYLINE"}
    by_layer = {name: msp.query(f'LWPOLYLINE[layer=="{name}"]') for name in ("CUT", "FRAME")}
    assert len(by_layer["CUT"]) == lw.layer("cut").count > 20
    assert len(by_layer["FRAME"]) == 1
    assert all(e.closed for name in ("CUT", "FRAME") for e in by_layer[name])
    engrave = msp.query('LWPOLYLINE[layer=="ENGRAVE"]')
    assert len(engrave) == lw.layer("engrave").count > 0
    assert not any(e.closed for e in engrave)  # lines to score
    # the piece's outline is the page, less no margin, on its constraining side
    outline = _points(by_layer["FRAME"][0])
    span = outline.max(axis=0) - outline.min(axis=0)
    assert np.isclose(span, size, rtol=1e-6).any(), span
    assert (span <= np.array(size) * (1 + 1e-9)).all()
    every = np.concatenate([_points(e) for e in msp])
    assert every.min() >= -1e-9 and (every.max(axis=0) <= np.array(size) + 1e-9).all()


def test_plot_mode_strokes_are_engraved_polylines(design) -> None:
    lw, doc = _read(design, Look(style="lines", finish="none"), (200.0, 200.0), mode="plot")
    msp = doc.modelspace()
    assert len(msp.query('LWPOLYLINE[layer=="ENGRAVE"]')) == lw.layer("plot").count
