"""Triangulated spheres and their circle packings. The invariants are checked
with vector geometry of their own (angles between great circles from cross products), not with
the packing's half-angle formulas."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.sphere import (
    icosahedron,
    icosphere,
    make_sphere_complex,
    sphere,
    sphere_from_dict,
    sphere_to_dict,
)
from freeform.engine.complex.torus import torus_hex
from freeform.engine.errors import ComplexError
from freeform.engine.packing.sphere import BALANCE_TOL, pack_sphere
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL

TWO_PI = 2 * np.pi

SPHERES = {
    "icosphere-1": lambda: icosphere(1),
    "icosphere-2": lambda: icosphere(2),
    "sphere-90": lambda: sphere(90, seed=4),
    "sphere-777": lambda: sphere(777, seed=9),
}


@pytest.fixture(scope="module", params=sorted(SPHERES))
def packed(request):
    sc = SPHERES[request.param]()
    return sc, pack_sphere(sc)


def _angle(a, b):
    """Angle between unit vectors (rows), accurate for small angles too."""
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...i,...i", a, b))


def _euler(faces):
    e = {tuple(sorted(p)) for f in faces for p in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0]))}
    return len({int(v) for f in faces for v in f}) - len(e) + len(faces)


@pytest.mark.parametrize("k", [0, 1, 2, 3])
def test_icosphere_has_ten_four_to_the_k_plus_two_vertices_on_the_sphere(k):
    sc = icosphere(k)
    assert sc.n_vertices == 10 * 4**k + 2
    assert _euler(sc.faces) == 2
    assert np.abs(np.linalg.norm(sc.vertices, axis=1) - 1).max() < 1e-15


def test_blue_noise_sphere_is_a_sphere_with_every_point_a_vertex():
    sc = sphere(200, seed=3)
    assert sc.n_vertices == 200 and _euler(sc.faces) == 2
    # blue noise: no two points much closer than the mean spacing
    v = sc.vertices
    d = _angle(v[:, None], v[None, :]) + 10 * np.eye(len(v))
    assert d.min() > 0.3 * np.sqrt(4 * np.pi / len(v))


def test_faces_run_counter_clockwise_seen_from_outside():
    for sc in (icosphere(2), sphere(150, seed=1)):
        a, b, c = (sc.vertices[sc.faces[:, s]] for s in range(3))
        assert (np.einsum("ij,ij->i", np.cross(b - a, c - a), a + b + c) > 0).all()


def test_a_few_points_on_one_side_of_the_sphere_still_make_a_sphere():
    # four points whose hull does not contain the origin: faces judged from the origin would
    # turn one face the wrong way and the complex would refuse its own output
    for seed in (219, 1, 2, 3, 4, 5):
        sc = sphere(4, seed=seed)
        assert _euler(sc.faces) == 2
        a, b, c = (sc.vertices[sc.faces[:, s]] - sc.vertices.mean(0) for s in range(3))
        assert (np.einsum("ij,ij->i", np.cross(a, b), c) > 0).all()


def test_centres_and_tangency_points_lie_on_the_unit_sphere(packed):
    sc, sp = packed
    c, rho = sp.centers, sp.radii
    assert np.abs(np.linalg.norm(c, axis=1) - 1).max() < 1e-12
    i, j = sc.edges.T
    u = c[j] - np.einsum("ij,ij->i", c[i], c[j])[:, None] * c[i]
    u /= np.linalg.norm(u, axis=1)[:, None]
    t = np.cos(rho[i])[:, None] * c[i] + np.sin(rho[i])[:, None] * u
    assert np.abs(np.linalg.norm(t, axis=1) - 1).max() < 1e-12
    # the point where circle i meets the great circle to j lies on circle j too
    assert np.abs(_angle(t, c[j]) - rho[j]).max() < TANGENCY_TOL


def test_adjacent_circles_are_tangent_on_the_sphere(packed):
    sc, sp = packed
    i, j = sc.edges.T
    gap = _angle(sp.centers[i], sp.centers[j]) - sp.radii[i] - sp.radii[j]
    assert np.abs(gap).max() < TANGENCY_TOL


def test_no_two_circles_overlap(packed):
    sc, sp = packed
    c, r = sp.centers, sp.radii
    gap = _angle(c[:, None], c[None, :]) - (r[:, None] + r[None, :])
    np.fill_diagonal(gap, np.inf)
    assert gap.min() > -TANGENCY_TOL


def test_spherical_angle_sums_are_two_pi(packed):
    """The angle at centre i between the great circles to j and k, from the tangent vectors."""
    sc, sp = packed
    c = sp.centers
    sums = np.zeros(sc.n_vertices)
    f = sc.faces
    for s in range(3):
        i, j, k = f[:, s], f[:, (s + 1) % 3], f[:, (s + 2) % 3]
        tj = np.cross(np.cross(c[i], c[j]), c[i])
        tk = np.cross(np.cross(c[i], c[k]), c[i])
        ang = np.arctan2(
            np.einsum("ij,ij->i", np.cross(tj, tk), c[i]), np.einsum("ij,ij->i", tj, tk)
        )
        assert (ang > 0).all()  # counter-clockwise from outside, as the faces
        np.add.at(sums, i, ang)
    assert np.abs(sums - TWO_PI).max() < ANGLE_SUM_TOL


def test_the_packing_is_balanced(packed):
    sc, sp = packed
    assert np.linalg.norm(sp.centers.mean(axis=0)) < 10 * BALANCE_TOL


def test_a_regular_icosahedron_packs_into_twelve_equal_circles_at_its_vertices():
    v, f = icosahedron()
    sp = pack_sphere(make_sphere_complex(f, v))
    # adjacent icosahedron vertices are arctan 2 apart (cos = 1/√5): half of it each
    assert np.abs(sp.radii - np.arctan(2) / 2).max() < TANGENCY_TOL
    assert np.abs(sp.centers - v).max() < 1e-9


def test_the_balanced_packing_does_not_depend_on_the_punctured_vertex():
    """Unique up to Möbius maps (Koebe–Andreev–Thurston); balanced, up to rotations: the
    radii, as a multiset, are the same whichever vertex was punctured."""
    sc = sphere(120, seed=6)
    a = pack_sphere(make_sphere_complex(sc.faces, sc.vertices, pole=0))
    b = pack_sphere(make_sphere_complex(sc.faces, sc.vertices, pole=77))
    assert np.abs(a.radii - b.radii).max() < 1e-8


def test_a_sphere_file_round_trips(tmp_path):
    import json

    from freeform.engine.complex.sphere import read_sphere

    sc = icosphere(1)
    path = tmp_path / "ico.json"
    path.write_text(json.dumps({"complex": sphere_to_dict(sc)}))
    back = read_sphere(path)
    assert (back.faces == sc.faces).all() and np.allclose(back.vertices, sc.vertices)
    assert np.abs(pack_sphere(back).radii - pack_sphere(sc).radii).max() < 1e-12


def _open_faces():
    sc = icosphere(1)
    return sc.faces[1:].tolist()


@pytest.mark.parametrize(
    "faces, words",
    [
        (_open_faces, "no face across it"),
        (lambda: torus_hex((5, 6)).faces.tolist(), "Euler characteristic"),
        (lambda: icosphere(0).faces.tolist() + [icosphere(0).faces[3].tolist()], "face 20"),
        (lambda: [[0, 1, 1], [0, 1, 2]], "degenerate"),
        (lambda: [[0, 1, 2], [0, 2.5, 1]], "face 1 names a vertex that is not an integer"),
        (lambda: [[0, 1, 2], [0, "a", 1]], "integers"),
    ],
)
def test_a_file_that_is_not_a_sphere_is_refused_naming_what_is_wrong(faces, words):
    with pytest.raises(ComplexError, match=words) as e:
        sphere_from_dict({"sphere": True, "faces": faces()}, source="bad.json")
    msg = str(e.value)
    assert msg.startswith("bad.json: ") and "\n" not in msg


def test_a_file_without_sphere_true_is_not_read_as_a_sphere():
    with pytest.raises(ComplexError, match="sphere is not true"):
        sphere_from_dict({"faces": icosphere(0).faces.tolist()}, source="x.json")


def test_sphere_generators_load_by_name_and_the_drawing_commands_refuse_them_in_one_line():
    from freeform.engine.errors import ParameterError
    from freeform.sources import Source, load, load_sphere

    assert load_sphere(Source(complex="icosphere", subdivisions=1)).n_vertices == 42
    assert load_sphere(Source(complex="sphere", points=64, seed=2)).n_vertices == 64
    with pytest.raises(ParameterError, match="makes a globe") as e:  # render, view, video
        load(Source(complex="sphere"))
    assert "\n" not in str(e.value)


def test_the_bench_rows_report_packings_within_the_tolerances():
    from freeform.bench.sphere import bench_sphere

    rows = bench_sphere(quick=True)
    assert {r["geometry"] for r in rows} == {"disk", "sphere"}
    assert all(r["angle_error"] <= ANGLE_SUM_TOL for r in rows)
    assert all(r["tangency_error"] <= TANGENCY_TOL for r in rows)


@pytest.mark.parametrize(
    "points, edge_angle",
    [
        # tetrahedron: vertices at cos = −1/3 from each other; octahedron: at right angles
        (np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / np.sqrt(3), None),
        (np.concatenate([np.eye(3), -np.eye(3)]), np.pi / 2),
    ],
    ids=["tetrahedron", "octahedron"],
)
def test_platonic_solids_pack_into_equal_circles_at_their_vertices(points, edge_angle):
    from scipy.spatial import ConvexHull

    edge_angle = np.arccos(-1 / 3) if edge_angle is None else edge_angle
    f = ConvexHull(points).simplices
    sp = pack_sphere(make_sphere_complex(f, points))
    assert np.abs(sp.radii - edge_angle / 2).max() < TANGENCY_TOL
    assert np.abs(sp.centers - points).max() < 1e-9
