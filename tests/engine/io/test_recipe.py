"""The design file is a recipe (docs/formats.md, version 2): it holds what determines the
design, reading it rebuilds the same design (segments within 1e-9 of its size), the derived
geometry is there only when asked for, and version-1 files still read."""

from __future__ import annotations

import json

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay, grid_gadgets, hex_lattice
from freeform.engine.complex.regular import regular_tessellation
from freeform.engine.complex.torus import torus_hex
from freeform.engine.io import decode
from freeform.engine.io import encode as DF
from freeform.engine.model import design_for
from freeform.engine.params import Params
from freeform.engine.tolerances import TANGENCY_TOL

CASES = {
    "delaunay": lambda: (delaunay(300, seed=2), Params(tau=0.75)),
    "gadgets": lambda: (grid_gadgets((4, 4), seed=3), Params()),
    "torus": lambda: (torus_hex((6, 6)), Params(theta_deg=60.0)),
    "disk": lambda: (hex_lattice((8, 8)), Params(geometry="disk")),
    "regular": lambda: (regular_tessellation(4, 5, 3), Params(geometry="disk")),
    "regular-3": lambda: (regular_tessellation(3, 7, 3), Params(geometry="disk", layers=1)),
}


@pytest.fixture(scope="module", params=list(CASES))
def design(request):
    cx, params = CASES[request.param]()
    return design_for(cx, params)


def size_of(d) -> float:
    c, r = d.structure.packing.centers, d.structure.packing.radii
    return float(((c + r[:, None]).max(0) - (c - r[:, None]).min(0)).max())


def rebuilt(path):
    cx, stored = DF.read_file(path)
    return design_for(cx, DF.params_from_dict(stored, Params()))


def test_a_recipe_rebuilds_the_same_design(design, tmp_path):
    path = tmp_path / "d.json"
    path.write_bytes(DF.encode(design))
    again = rebuilt(path)
    assert again.segments.shape == design.segments.shape
    # the tolerance of the layout itself (engine/tolerances.py), relative to the design's size
    assert np.abs(again.segments - design.segments).max() <= TANGENCY_TOL * size_of(design)
    assert again.params == design.params
    assert decode.rebuilt_check(path, again) is None


def test_the_recipe_holds_what_determines_the_design_and_the_radii_as_a_check(design):
    data = json.loads(DF.encode(design, source={"generator": "x", "options": {}}))
    assert data["version"] == 2
    assert set(data) <= {
        "format",
        "version",
        "params",
        "complex",
        "geometry",
        "source",
        "packing",
        "stats",
    }
    assert set(data["packing"]) == {"radii"} and len(data["packing"]["radii"]) == len(
        design.structure.packing.radii
    )
    assert data["source"] == {"generator": "x", "options": {}}


def test_the_derived_geometry_is_written_in_columns_when_asked(design):
    data = json.loads(DF.encode(design, with_geometry=True))
    st = data["strands"]
    assert st["ptr"][0] == 0 and st["ptr"][-1] == len(st["points"]) == len(st["ptr"]) - 1 + sum(
        b - a - 1 for a, b in zip(st["ptr"][:-1], st["ptr"][1:], strict=True)
    )
    assert len(st["closed"]) == len(st["ptr"]) - 1 == data["stats"]["strands"] or design.periodic
    cr = data["crossings"]
    pts = np.asarray(st["points"])
    over = np.asarray(cr["over"])
    if len(over):
        at = pts[np.asarray(st["ptr"])[over[:, 0]] + over[:, 1]]
        assert np.abs(at - np.asarray(cr["point"])).max() <= 1e-9 * size_of(design)
    assert len(data["segments"]) == data["stats"]["segments"]
    pg = data["polygons"]
    assert len(pg["kind"]) == len(pg["vertex"]) == len(pg["ptr"]) - 1
    assert set(data["rosettes"]) == {"vertex", "order", "center", "radius"}


def test_a_changed_packing_is_noticed(design, tmp_path):
    data = json.loads(DF.encode(design))
    data["packing"]["radii"][0] *= 1.01
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(data))
    note = decode.rebuilt_check(path, rebuilt(path))
    assert note is not None and "differs from the file's" in note and "circle 0" in note


def test_a_version_1_file_still_reads(design, tmp_path):
    """Version 1 wrote every derived coordinate as lists of objects; the reader took the head
    (params, complex) and recomputed the rest, as it does now."""
    head = json.loads(DF.encode(design))
    v1 = {
        "format": "freeform-design",
        "version": 1,
        "params": head["params"],
        "complex": head["complex"],
        **({"geometry": head["geometry"]} if "geometry" in head else {}),
        "packing": {
            "centers": design.structure.packing.centers.tolist(),
            "radii": design.structure.packing.radii.tolist(),
        },
        "polygons": design.polygons(),
        "rosettes": design.rosettes(),
        "segments": design.segments.tolist(),
        "strands": design.strands(),
        "crossings": design.crossings(),
    }
    path = tmp_path / "v1.json"
    path.write_text(json.dumps(v1))
    again = rebuilt(path)
    assert np.abs(again.segments - design.segments).max() <= TANGENCY_TOL * size_of(design)


def test_an_unknown_version_is_refused(tmp_path):
    path = tmp_path / "v3.json"
    path.write_text(json.dumps({"format": "freeform-design", "version": 3, "complex": {}}))
    with pytest.raises(decode.DesignFileError, match="reads versions 1 and 2"):
        DF.read_file(path)
