"""Complex validation (one test per kind of bad complex) and derived topology."""

import json

import numpy as np
import pytest

from freeform.cli.main import main
from freeform.engine.complex.generators import delaunay, hex_lattice
from freeform.engine.complex.triangulation import make_complex
from freeform.engine.errors import ComplexError
from freeform.engine.geometry import cross2


def torus_grid(w, h):
    """Faces of a triangulated w×h torus (every vertex of degree 6)."""
    vid = lambda i, j: (i % w) + w * (j % h)  # noqa: E731
    faces = []
    for j in range(h):
        for i in range(w):
            a, b, c, d = vid(i, j), vid(i + 1, j), vid(i, j + 1), vid(i + 1, j + 1)
            faces += [[a, b, d], [a, d, c]]
    return faces


def annulus(n=8):
    """A ring of 2n triangles around a hole."""
    faces = []
    for i in range(n):
        a, b = i, (i + 1) % n
        c, d = n + i, n + (i + 1) % n
        faces += [[a, b, d], [a, d, c]]
    return faces


BAD = {
    "not a triangle": ([[0, 1, 2, 3]], None, "face 0 has 4 vertices"),
    "non-integer index": ([[0, 1, "x"]], None, "not an integer"),
    "negative index": ([[0, 1, -2]], None, "negative vertex index"),
    "index out of range": ([[0, 1, 5]], [[0, 0], [1, 0], [0, 1]], "names vertex 5"),
    "degenerate": ([[0, 1, 2], [0, 0, 2]], None, "face 1 [0, 0, 2] is degenerate"),
    "repeated face": ([[0, 1, 2], [2, 1, 0]], None, "faces 0 and 1 are the same triangle"),
    "edge in three faces": ([[0, 1, 2], [1, 0, 3], [0, 1, 4]], None, "edge (0, 1) is in 3 faces"),
    "inconsistent orientation": ([[0, 1, 2], [0, 1, 3]], None, "oriented inconsistently"),
    "unused vertex": ([[0, 1, 2]], [[0, 0], [1, 0], [0, 1], [5, 5]], "vertex 3 is in no face"),
    "two components": ([[0, 1, 2], [3, 4, 5]], None, "2 components"),
    "non-manifold vertex": ([[0, 1, 2], [0, 3, 4]], None, "vertex 0 is not manifold"),
    "hole": (annulus(), None, "hole"),
    "sphere": ([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]], None, "it is a sphere"),
    "handle": (torus_grid(4, 4)[1:], None, "handles"),
    "non-finite coordinate": (
        [[0, 1, 2]],
        [[0, 0], [1, np.nan], [0, 1]],
        "vertex 1 has a non-finite",
    ),
    "no faces": ([], None, "no faces"),
}


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_complex_is_rejected_with_its_message(kind):
    faces, verts, message = BAD[kind]
    with pytest.raises(ComplexError) as err:
        make_complex(faces, verts, source="bad.json")
    assert message in str(err.value) and str(err.value).startswith("bad.json: ")


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_complex_file_gives_one_line_error_and_writes_nothing(kind, tmp_path, capsys):
    faces, verts, message = BAD[kind]
    src = tmp_path / "bad.json"
    verts_json = None if verts is None else [[float(x) for x in v] for v in verts]
    text = json.dumps({"complex": {"faces": faces, "vertices": verts_json}})
    src.write_text(text)  # json writes the NaN of the non-finite case as NaN
    out = tmp_path / "out.json"
    assert main(["export", "--complex", str(src), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err and str(src) in err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists() and list(tmp_path.iterdir()) == [src]


def test_torus_flag_on_a_disk_is_rejected():
    with pytest.raises(ComplexError, match="a torus has no boundary"):
        make_complex([[0, 1, 2]], torus=True)


def test_torus_grid_is_accepted_as_torus_and_rejected_as_disk():
    cx = make_complex(torus_grid(4, 3), torus=True)
    assert not cx.topology.boundary.any() and (cx.topology.degree == 6).all()
    with pytest.raises(ComplexError, match="no boundary"):
        make_complex(torus_grid(4, 3))


def test_keep_mask_must_match_vertices():
    with pytest.raises(ComplexError, match="keep mask"):
        make_complex([[0, 1, 2]], keep=[True, False])


def test_clockwise_complex_is_flipped_to_counter_clockwise():
    cx = make_complex([[0, 2, 1]], [[0, 0], [1, 0], [0, 1]])
    p = cx.vertices[cx.faces[0]]
    assert cross2(p[1] - p[0], p[2] - p[0]) > 0


@pytest.mark.parametrize("make", [lambda: delaunay(400, seed=3), lambda: hex_lattice((7, 5))])
def test_flowers_are_counter_clockwise_and_complete(make):
    cx = make()
    t = cx.topology
    deg_from_edges = np.bincount(t.edges.ravel(), minlength=t.n_vertices)
    assert (t.degree == deg_from_edges).all()
    # every face as its three counter-clockwise rotations (v, a, b)
    faces = {tuple(int(x) for x in np.roll(f, -i)) for f in cx.faces for i in range(3)}
    faces_at = np.bincount(cx.faces.ravel(), minlength=t.n_vertices)
    for v in range(t.n_vertices):
        nb = t.neighbours(v)
        d = cx.vertices[nb] - cx.vertices[v]
        turn = np.diff(np.unwrap(np.arctan2(d[:, 1], d[:, 0])))
        assert (turn > 0).all(), v  # strictly counter-clockwise
        # complete: consecutive neighbours span a face of v, around the whole flower when v
        # is interior (the last neighbour back to the first), and these are all of v's faces
        pairs = list(zip(nb[:-1], nb[1:], strict=True))
        if t.boundary[v]:
            assert t.flower_corner[t.flower_ptr[v + 1] - 1] == -1
        else:
            pairs.append((nb[-1], nb[0]))
        assert all((v, int(a), int(b)) in faces for a, b in pairs), v
        assert len(pairs) == faces_at[v]


def test_boundary_cycle_and_depth():
    cx = hex_lattice((6, 6))
    t = cx.topology
    cyc = t.boundary_cycle
    assert set(cyc.tolist()) == set(np.flatnonzero(t.boundary).tolist())
    e = {tuple(sorted(x)) for x in t.edges.tolist()}
    assert all(tuple(sorted((cyc[i], cyc[(i + 1) % len(cyc)]))) in e for i in range(len(cyc)))
    # depth: 0 on the boundary, and neighbours differ by at most one
    assert (t.depth[t.boundary] == 0).all() and (t.depth[~t.boundary] > 0).all()
    assert (np.abs(t.depth[t.edges[:, 0]] - t.depth[t.edges[:, 1]]) <= 1).all()


@pytest.mark.parametrize("offset, scale", [(1e9, 1.0), (-1e12, 1.0), (0.0, 1e150), (0.0, 1e-150)])
def test_a_drawing_at_any_offset_or_scale_packs_the_same(offset, scale):
    """Coordinates only orient the layout (they are normalised first): the packing of a
    complex drawn far away or huge is the packing of the same complex drawn near 0."""
    from freeform.engine.packing.plane import pack
    from freeform.engine.tolerances import TANGENCY_TOL

    cx = hex_lattice((5, 4))
    moved = make_complex(cx.faces, cx.vertices * scale + offset)
    a, b = pack(cx), pack(moved)
    assert np.array_equal(moved.faces, cx.faces)
    assert np.allclose(a.radii, b.radii, rtol=1e-12)
    assert b.tangency_error <= TANGENCY_TOL
    # the same layout, up to the rotation the drawing gives (at an offset of 1e12 the drawing
    # itself only holds 1e-4 of its shape, so its orientation may differ by that much)
    za, zb = a.centers @ [1, 1j], b.centers @ [1, 1j]
    assert np.allclose(np.abs(za - za.mean()), np.abs(zb - zb.mean()), atol=1e-9)
    turn = np.angle(np.sum(np.conj(za - za.mean()) * (zb - zb.mean())))
    assert abs(turn) < (1e-3 if abs(offset) > 1e10 else 1e-9)


def test_a_vertex_count_beyond_the_faces_is_refused_before_allocating():
    with pytest.raises(ComplexError, match="1 faces have at most 3 vertices"):
        make_complex([[0, 1, 2]], n_vertices=10**12)
    with pytest.raises(ComplexError, match=r"faces\[0\]\[2\]: face 0 names vertex 1e\+30"):
        make_complex([[0, 1, 1e30]])


def test_size_limits_bound_what_users_ask_for_not_the_engine(monkeypatch, tmp_path, capsys):
    """The limits table guards the command line and files; the engine's generators and
    make_complex take any size (the benchmarks pack a million circles): with the limits shrunk
    far below a small design, the engine still builds it while the same request through the
    command line, or the same faces from a file, are refused in one line."""
    from freeform.engine import limits
    from freeform.engine.io.encode import complex_to_dict

    small = dict(limits.LIMITS)
    small["faces"] = limits.Limit(10, "faces of a complex", "`complex.faces` of a file")
    small["points"] = limits.Limit(10, "random points", "`--points`")
    monkeypatch.setattr(limits, "LIMITS", small)
    cx = delaunay(60, seed=2)  # the engine: no limit
    assert len(make_complex(cx.faces, cx.vertices).faces) > 10
    assert main(["export", "--points", "60", "-o", str(tmp_path / "a.json")]) == 2
    assert "--points" in capsys.readouterr().err
    f = tmp_path / "c.json"
    f.write_text(json.dumps({"complex": complex_to_dict(cx)}))
    assert main(["export", "--complex", str(f), "-o", str(tmp_path / "b.json")]) == 2
    err = capsys.readouterr().err
    assert "faces" in err and "limit" in err and err.count("\n") == 1
    assert not (tmp_path / "a.json").exists() and not (tmp_path / "b.json").exists()
