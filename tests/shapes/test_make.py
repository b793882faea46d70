"""The shaped-design sources end to end: region files, points files, delaunay with
centrepieces."""

from __future__ import annotations

import json

import numpy as np
import pytest
from shapes_helpers import L_SHAPE, star

from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.shapes.errors import RegionError
from freeform.shapes.make import make_delaunay, make_points, make_region, read_points


def _rosettes(made):
    return evaluate(build_structure(made.complex, packing=made.packing), Params()).rosettes()


def _order_at(rs, made, x, y):
    v = made.complex.vertices
    hit = [r for r in rs if np.hypot(*(v[r["vertex"]] - [x, y])) < 1e-12]
    return hit[0]["order"] if hit else None


def test_a_region_file_with_centres_and_gadgets(tmp_path):
    p = tmp_path / "star.json"
    p.write_text(json.dumps({"region": [star(outer=2.0, inner=1.0).tolist()]}))
    made = make_region(str(p), points=900, centres=["0,0:15", "0,1.1:10"], gadgets=(0.1, 0.1))
    assert len(made.complex.gadgets.square) > 5
    rs = _rosettes(made)
    assert _order_at(rs, made, 0, 0) == 15 and _order_at(rs, made, 0, 1.1) == 10


def test_points_from_csv_with_a_header_and_json(tmp_path):
    c = tmp_path / "p.csv"
    c.write_text("x,y\n0,0\n1,0\n 1 , 1\n# a comment\n0,1\n")
    assert read_points(c).tolist() == [[0, 0], [1, 0], [1, 1], [0, 1]]
    j = tmp_path / "p.json"
    j.write_text('{"points": [[0, 0], [2, 0], [0, 2]]}')
    assert read_points(j).shape == (3, 2)
    bad = tmp_path / "b.csv"
    bad.write_text("0,0\n1,zero\n")
    with pytest.raises(RegionError, match=r"b.csv: row 2 is not x,y"):
        read_points(bad)


def test_a_points_file_with_a_centrepiece(tmp_path):
    rng = np.random.default_rng(1)
    pts = rng.random((800, 2)) * 4
    f = tmp_path / "p.csv"
    f.write_text("\n".join(f"{x},{y}" for x, y in pts))
    made = make_points(str(f), centres=["2,2:20"], boundary="formula")
    assert _order_at(_rosettes(made), made, 2, 2) == 20


@pytest.mark.parametrize("order", [9, 16])
def test_delaunay_with_a_centrepiece(order):
    made = make_delaunay(800, seed=3, centres=[f"0.5,0.5:{order}"])
    assert _order_at(_rosettes(made), made, 0.5, 0.5) == order


def test_delaunay_without_extras_is_left_to_the_generator():
    assert make_delaunay(300) is None


def test_an_l_region_keeps_its_corners(tmp_path):
    p = tmp_path / "L.json"
    p.write_text(json.dumps({"region": [L_SHAPE.tolist()]}))
    made = make_region(str(p), points=500)
    v = made.complex.vertices
    for corner in L_SHAPE:  # every corner of the outline is a vertex of the complex
        assert np.linalg.norm(v - corner, axis=1).min() < 1e-12


def test_grade_without_density_is_refused(tmp_path):
    p = tmp_path / "L.json"
    p.write_text(json.dumps({"region": [L_SHAPE.tolist()]}))
    with pytest.raises(RegionError, match="--grade needs --density"):
        make_region(str(p), grade=3.0)


def test_svg_centres_are_given_in_the_files_own_coordinates(tmp_path):
    """SVG's y axis points down; the region is flipped upright, the --centre point with it."""
    p = tmp_path / "box.svg"
    p.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">'
        '<rect x="0" y="0" width="100" height="60"/></svg>'
    )
    made = make_region(str(p), points=600, centres=["30,20:16"])
    assert _order_at(_rosettes(made), made, 30, -20) == 16
    with pytest.raises(RegionError, match=r"--centre 30,80:16: the point lies outside"):
        make_region(str(p), points=600, centres=["30,80:16"])
