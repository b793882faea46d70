"""Packings that keep their shape: boundary angle sums from the drawing."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.triangulation import make_complex
from freeform.engine.errors import PackingError
from freeform.engine.packing.layout import tangency_errors
from freeform.engine.packing.radii import angle_sums
from freeform.engine.packing.shape import boundary_angles, pack_shape
from freeform.engine.tolerances import ANGLE_SUM_TOL, GEOM_TOL, TANGENCY_TOL


def _interior_angles(xy: np.ndarray) -> np.ndarray:
    """Interior angles of a counter-clockwise polygon, by the dot and cross products."""
    prev, nxt = np.roll(xy, 1, axis=0) - xy, np.roll(xy, -1, axis=0) - xy
    dot = (prev * nxt).sum(1)
    cross = nxt[:, 0] * prev[:, 1] - nxt[:, 1] * prev[:, 0]
    return np.mod(np.arctan2(cross, dot), 2 * np.pi)


def test_boundary_angles_are_the_drawings_interior_angles():
    cx = delaunay(300, seed=2)
    cyc = cx.topology.boundary_cycle
    assert np.allclose(boundary_angles(cx), _interior_angles(cx.vertices[cyc]), atol=1e-12)
    assert np.isclose((np.pi - boundary_angles(cx)).sum(), 2 * np.pi, atol=1e-12)


def test_the_packing_meets_every_prescribed_angle_sum():
    cx = delaunay(500, seed=5)
    pk = pack_shape(cx)
    s = angle_sums(pk.radii, cx.topology.faces, cx.n_vertices)
    cyc = cx.topology.boundary_cycle
    assert np.abs(s[cyc] - boundary_angles(cx)).max() < ANGLE_SUM_TOL
    assert np.abs(s[cx.topology.interior] - 2 * np.pi).max() < ANGLE_SUM_TOL
    z = pk.centers[:, 0] + 1j * pk.centers[:, 1]
    assert tangency_errors(z, pk.radii, cx.topology.edges).max() < TANGENCY_TOL


def _equilateral_triangle(n: int):
    """A big equilateral triangle of side n cut into unit equilateral triangles."""
    idx, xy = {}, []
    for j in range(n + 1):
        for i in range(n + 1 - j):
            idx[i, j] = len(xy)
            xy.append([i + 0.5 * j, j * np.sqrt(3) / 2])
    faces = []
    for j in range(n):
        for i in range(n - j):
            faces.append([idx[i, j], idx[i + 1, j], idx[i, j + 1]])
            if i + 1 + j < n:
                faces.append([idx[i + 1, j], idx[i + 1, j + 1], idx[i, j + 1]])
    return make_complex(faces, xy)


def test_an_equilateral_drawing_packs_into_itself():
    """Unit equilateral triangles are already a packing of circles of radius 1/2 whose boundary
    has the drawn angles, so (unique up to scale) the shape packing is the drawing itself."""
    cx = _equilateral_triangle(9)
    pk = pack_shape(cx)
    assert np.ptp(pk.radii) < GEOM_TOL * pk.radii.mean()
    assert np.abs(pk.centers - cx.vertices).max() < 1e-8
    assert pk.radii.mean() == pytest.approx(0.5, rel=1e-9)


def test_the_paper_formula_does_not_pack_it_into_itself():
    """Control for the test above: the formula's boundary radii differ from the interior's."""
    from freeform.engine.packing.plane import pack

    pk = pack(_equilateral_triangle(9))
    assert np.ptp(pk.radii) > 0.1 * pk.radii.mean()


def test_scaling_the_drawing_scales_the_packing():
    cx = delaunay(200, seed=1)
    big = make_complex(cx.faces, 3.0 * cx.vertices + [5.0, -2.0])
    a, b = pack_shape(cx), pack_shape(big)
    assert np.allclose(b.radii, 3.0 * a.radii, rtol=1e-8)
    assert np.allclose(b.centers, 3.0 * a.centers + [5.0, -2.0], atol=1e-8)


def test_a_sharp_corner_in_one_face_gets_its_angle():
    """An ear (a boundary vertex in one face) at 30 degrees."""
    t = np.radians(30)
    xy = [[0, 0], [1, 0], [np.cos(t), np.sin(t)], [0.5, -0.6], [1.2, 0.7]]
    cx = make_complex([[0, 3, 1], [0, 1, 2], [1, 4, 2]], xy)
    pk = pack_shape(cx)
    s = angle_sums(pk.radii, cx.topology.faces, cx.n_vertices)
    assert s[0] == pytest.approx(
        _interior_angles(np.array(xy)[cx.topology.boundary_cycle])[
            list(cx.topology.boundary_cycle).index(0)
        ],
        abs=1e-9,
    )


def test_a_complex_without_a_drawing_is_refused():
    cx = make_complex([[0, 1, 2], [0, 2, 3]])
    with pytest.raises(PackingError, match="needs the complex's own drawing"):
        pack_shape(cx)


def test_the_boundary_rule_is_chosen_by_name():
    from freeform.engine.packing.plane import pack
    from freeform.engine.packing.shape import pack_by_boundary

    cx = delaunay(100, seed=1)
    assert np.array_equal(pack_by_boundary(cx, "formula").radii, pack(cx).radii)
    assert np.array_equal(pack_by_boundary(cx, "shape").radii, pack_shape(cx).radii)
    with pytest.raises(PackingError, match="--boundary: unknown rule 'round'"):
        pack_by_boundary(cx, "round")


def test_a_drawing_far_from_the_origin_is_named_when_its_layout_fails():
    """A drawing a unit across moved 1e9 from the origin: its centres keep about 7 digits of
    their radii, too few for the tangencies; the error names the file and says why."""
    cx = delaunay(200, seed=1)
    far = make_complex(cx.faces, cx.vertices / np.ptp(cx.vertices) + 1e9, source="far.json")
    with pytest.raises(PackingError, match=r"^far\.json: the drawing is 1 across but 1e\+09 from"):
        pack_shape(far)
