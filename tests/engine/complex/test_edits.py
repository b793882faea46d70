"""Pure edit operations: add, move, delete, keep, mark, tune, undo/redo, and
a saved complex file that loads back to the same record and the same design."""

import numpy as np
import pytest

from freeform.engine.complex import edits
from freeform.engine.complex.edits import EditError, History
from freeform.engine.complex.generators import delaunay, hex_lattice
from freeform.engine.design.planar import build_design
from freeform.engine.errors import ComplexError
from freeform.engine.tolerances import GEOM_TOL


def hand_made():
    """A complex that is not the Delaunay triangulation of its points: a triangular lattice
    stretched three times along x (its triangles turn obtuse, Delaunay would flip them)."""
    from freeform.engine.complex.triangulation import make_complex

    hx = hex_lattice((8, 8))
    cx = make_complex(hx.faces, hx.vertices * [3.0, 1.0])
    assert not edits.is_delaunay(cx.vertices, cx.faces)
    return cx


@pytest.fixture(scope="module")
def base():
    return edits.from_complex(delaunay(120, seed=3))


def test_a_record_of_a_complex_gives_that_complex_back(base):
    cx = delaunay(120, seed=3)
    assert base.faces is None  # a Delaunay complex is edited in Delaunay mode
    back = edits.to_complex(base)
    assert _face_set(back.faces) == _face_set(cx.faces)
    assert np.array_equal(back.vertices, cx.vertices)
    h = hand_made()
    e = edits.from_complex(h)
    assert np.array_equal(e.faces, h.faces)  # a hand-made one keeps its own faces
    assert np.array_equal(edits.to_complex(e).faces, h.faces)


def test_adding_a_point_adds_a_vertex_of_the_delaunay_complex(base):
    xy = base.points[:3].mean(axis=0)
    e = edits.add_point(base, xy)
    cx = edits.to_complex(e)
    assert cx.n_vertices == base.n + 1
    assert np.allclose(cx.vertices[-1], xy)
    # Delaunay: no vertex lies inside the circumcircle of a face
    z = cx.vertices[cx.faces] @ [1, 1j]
    a, b, c = z.T
    d = 2 * (a.real * (b.imag - c.imag) + b.real * (c.imag - a.imag) + c.real * (a.imag - b.imag))
    ux = (abs(a) ** 2 * (b.imag - c.imag) + abs(b) ** 2 * (c.imag - a.imag)) / d
    ux += abs(c) ** 2 * (a.imag - b.imag) / d
    uy = (abs(a) ** 2 * (c.real - b.real) + abs(b) ** 2 * (a.real - c.real)) / d
    uy += abs(c) ** 2 * (b.real - a.real) / d
    centre = ux + 1j * uy
    r = np.abs(a - centre)
    p = cx.vertices @ [1, 1j]
    inside = np.abs(p[None, :] - centre[:, None]) < r[:, None] * (1 - 1e-9)
    assert not inside.any()


def test_a_point_on_top_of_another_is_refused(base):
    with pytest.raises(EditError, match="on top of point 5"):
        edits.add_point(base, base.points[5] + 1e-6)
    with pytest.raises(EditError, match="on top of point 5"):
        edits.move_point(base, 6, base.points[5])


def test_a_small_move_keeps_the_faces_and_a_fold_triangulates_again():
    e = edits.from_complex(hand_made())
    v = int(np.argmax(edits.to_complex(e).topology.depth))
    s = edits.spacing(e)
    small = edits.move_point(e, v, e.points[v] + [0.05 * s, 0])
    assert small.faces is not None and np.array_equal(small.faces, e.faces)
    assert np.allclose(edits.to_complex(small).vertices[v], e.points[v] + [0.05 * s, 0])
    far = edits.move_point(e, v, e.points[v] + [1.7 * s, 0.3 * s])
    assert far.faces is None
    edits.to_complex(far)  # still a valid complex


def test_deleting_a_point_renumbers_and_marks_follow():
    e = edits.from_complex(hand_made())
    cx = edits.to_complex(e)
    deep = np.flatnonzero(cx.topology.depth >= 2)
    v, w = int(deep[0]), int(deep[-1])
    e = edits.toggle_square(e, w)
    e = edits.tune(e, w, {"tau": 0.9})
    e = edits.set_kept(e, w - 1, False)
    d = edits.delete_point(e, v)
    assert d.n == e.n - 1
    assert d.square.tolist() == [w - 1]
    assert d.tuning.entry(w - 1) == {"tau": 0.9}
    assert not d.keep[w - 2] and d.keep.sum() == d.n - 1
    assert np.array_equal(d.points, np.delete(e.points, v, axis=0))


def test_keep_drops_and_restores_a_rosette():
    cx = hex_lattice((8, 8))
    e = edits.from_complex(cx)
    before = build_design(edits.to_complex(e))
    v = int(np.flatnonzero(before.kept)[3])
    dropped = build_design(edits.to_complex(edits.set_kept(e, v, False)))
    assert not dropped.kept[v] and dropped.kept.sum() == before.kept.sum() - 1
    restored = edits.set_kept(edits.set_kept(e, v, False), v, True)
    assert np.array_equal(build_design(edits.to_complex(restored)).kept, before.kept)


def test_marks_toggle_and_a_gadget_where_none_fits_is_refused():
    e = edits.from_complex(hex_lattice((8, 8)))
    cx = edits.to_complex(e)
    b = int(cx.topology.boundary_cycle[0])
    bad = edits.toggle_square(e, b)
    with pytest.raises(ComplexError):
        edits.to_complex(bad)
    assert edits.toggle_square(bad, b) == e
    a, c = (int(x) for x in cx.topology.edges[0])
    on = edits.toggle_bowtie(e, a, c)
    assert on.bowtie.tolist() == [[a, c]]
    assert edits.toggle_bowtie(on, c, a) == e


def test_a_valid_square_gadget_changes_the_complex():
    from freeform.engine.complex.generators import grid_gadgets

    g = grid_gadgets((6, 6), seed=2, probs=(0.0, 1.0, 0.0))
    sq = g.gadgets.square
    assert len(sq)
    e = edits.from_complex(g)
    cleared = edits.toggle_square(e, int(sq[0]))
    assert len(edits.to_complex(cleared).gadgets.square) == len(sq) - 1
    again = edits.toggle_square(cleared, int(sq[0]))
    assert len(edits.to_complex(again).gadgets.square) == len(sq)


def test_tune_checks_its_values():
    e = edits.from_complex(hex_lattice((6, 6)))
    with pytest.raises(EditError, match="rosette 3.tau"):
        edits.tune(e, 3, {"tau": 1.5})
    assert edits.tune(e, 3, {"alpha": 0.5}).tuning.entry(3) == {"alpha": 0.5}
    assert edits.tune(edits.tune(e, 3, {"alpha": 0.5}), 3, {}).tuning is None


def test_undo_and_redo_walk_the_records_for_a_hundred_steps(base):
    h = History((base,))
    states = [base]
    for i in range(120):
        e = edits.move_point(states[-1], i % base.n, states[-1].points[i % base.n] * 0.999)
        h = h.push(e)
        states.append(e)
    for k in range(100):
        h = h.undo()
        assert h.current is states[-2 - k]
    for _ in range(100):
        h = h.redo()
    assert h.current is states[-1]
    with pytest.raises(EditError, match="nothing to redo"):
        h.redo()
    h2 = h.undo().push(base)
    assert not h2.undone


def test_history_has_a_floor():
    e = edits.from_complex(hex_lattice((4, 4)))
    with pytest.raises(EditError, match="nothing to undo"):
        History((e,)).undo()


def test_saved_file_loads_to_the_same_record_and_design(tmp_path, base):
    e = edits.add_point(base, base.points[:3].mean(axis=0))
    cx = edits.to_complex(e)
    deep = int(np.argmax(cx.topology.depth))
    e = edits.tune(e, deep, {"tau": 0.95, "alpha": 0.6, "color": "#123456"})
    e = edits.set_kept(e, int(cx.topology.edges[0, 0]), False)
    path = tmp_path / "edited.json"
    path.write_text(edits.complex_file_text(e, {"layers": 2}))
    back, params = edits.read_edited(path)
    assert params == {"layers": 2}
    assert back == edits.from_complex(edits.to_complex(e))
    d1 = build_design(edits.to_complex(e))
    d2 = build_design(edits.to_complex(back))
    assert np.array_equal(d1.kept, d2.kept)
    assert np.allclose(d1.segments, d2.segments, atol=GEOM_TOL)


def _face_set(f):
    return {tuple(sorted(t)) for t in np.asarray(f).tolist()}


def test_a_point_added_to_a_delaunay_complex_keeps_it_delaunay():
    """Base and step: Bowyer–Watson insertion gives the Delaunay triangulation of the points."""
    from scipy.spatial import Delaunay

    d = edits.from_complex(delaunay(150, seed=5))
    e = edits.Edited(points=d.points, faces=edits.triangulate(d))  # explicit faces
    rng = np.random.default_rng(2)
    for _ in range(5):
        e = edits.add_point(e, rng.uniform(0.3, 0.7, 2))
        assert e.faces is not None  # inserted locally
        assert _face_set(e.faces) == _face_set(Delaunay(e.points).simplices)


def test_a_point_added_to_a_hand_made_complex_changes_only_faces_near_it():
    e = edits.from_complex(hand_made())
    cx = edits.to_complex(e)
    v = int(np.argmax(cx.topology.depth))
    w = int(cx.topology.neighbours(v)[0])
    xy = (2 * e.points[v] + e.points[w]) / 3
    a = edits.add_point(e, xy)
    gone = _face_set(e.faces) - _face_set(a.faces)
    assert 1 <= len(gone) <= 4
    assert all(v in t or w in t for t in gone)
    assert edits.to_complex(a).topology.degree[-1] >= 3


def test_deleting_an_interior_point_fills_its_hole_only():
    e = edits.from_complex(hand_made())
    cx = edits.to_complex(e)
    v = int(np.argmax(cx.topology.depth))
    d = edits.delete_point(e, v)
    assert d.faces is not None
    new = np.arange(e.n) - (np.arange(e.n) > v)
    untouched = {tuple(sorted(new[t])) for t in e.faces.tolist() if v not in t}
    assert untouched <= _face_set(d.faces)
    assert len(d.faces) == len(e.faces) - 2  # Euler: one vertex fewer, two faces fewer
    edits.to_complex(d)


def test_in_delaunay_mode_a_drag_flips_edges():
    e = edits.from_complex(delaunay(150, seed=5))
    cx = edits.to_complex(e)
    v = int(np.argmax(cx.topology.depth))
    w = int(cx.topology.neighbours(v)[0])
    far = edits.move_point(e, v, e.points[w] + 0.6 * (e.points[v] - e.points[w]) + [0, 0.04])
    assert far.faces is None
    assert _face_set(edits.triangulate(far)) != _face_set(cx.faces)
