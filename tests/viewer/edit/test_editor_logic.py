"""The editor's logic without a window: edits become builds, refused edits change nothing,
undo rebuilds, a save loads back, and an edit's build may show while newer ones wait."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from freeform.engine.complex import edits
from freeform.engine.complex.generators import hex_lattice
from freeform.engine.model import Model
from freeform.viewer.edit.editor import Editor, EditTag
from freeform.viewer.state import AppState


def fake_app():
    requests = []
    app = SimpleNamespace(state=AppState(), model=Model(hex_lattice((6, 6))), requests=requests)
    app.request = requests.append
    return app


def test_an_edit_is_pushed_and_built_and_a_refused_one_changes_nothing():
    app, ed = fake_app(), Editor()
    assert ed.start(app) and app.state.editing
    first = ed.record
    xy = first.points[app.model.complex.faces[0]].mean(axis=0)
    assert ed.apply(app, edits.add_point, xy, what="added")
    assert ed.record.n == first.n + 1 and len(ed.history.done) == 2
    req = app.requests[-1]
    assert isinstance(req.tag, EditTag) and req.tag.record is ed.record
    assert req.complex.n_vertices == first.n + 1
    b = int(req.complex.topology.boundary_cycle[0])
    n_req = len(app.requests)
    assert not ed.apply(app, edits.toggle_square, b, what="square")
    assert app.state.message_error and f"vertex {b}" in app.state.message
    assert len(ed.history.done) == 2 and len(app.requests) == n_req


def test_undo_builds_the_previous_record_and_redo_the_next():
    app, ed = fake_app(), Editor()
    ed.start(app)
    first = ed.record
    ed.apply(app, edits.set_kept, 20, False, what="drop")
    ed.undo(app)
    assert ed.record is first and app.requests[-1].tag.record is first
    ed.redo(app)
    assert not ed.record.keep[20] and app.requests[-1].tag.record is ed.record
    ed.redo(app)  # nothing left: a message, no crash
    assert app.state.message_error and "nothing to redo" in app.state.message


def test_save_writes_a_file_that_loads_to_the_current_record(tmp_path):
    app, ed = fake_app(), Editor()
    ed.start(app)
    ed.apply(app, edits.tune, 20, {"tau": 0.9}, what="tune")
    path = tmp_path / "e.json"
    ed.save(app, str(path))
    back, params = edits.read_edited(path)
    assert back == ed.record and params["tau"] == app.state.params.tau


def test_a_newer_edit_build_shows_while_the_latest_waits():
    ed = Editor()
    rec = edits.from_complex(hex_lattice((4, 4)))
    result = lambda n, tag: SimpleNamespace(number=n, request=SimpleNamespace(tag=tag))  # noqa: E731
    ed.number = 5
    assert ed.shows(result(6, EditTag(rec, preview=True)))
    assert not ed.shows(result(4, EditTag(rec)))  # older than what is on screen
    assert not ed.shows(result(6, None))  # not an edit: only the latest request shows


def test_the_drawing_maps_onto_the_circles():
    """Every point is shown on its circle's centre, and a point inside a face maps into the
    triangle of its centres and back."""
    from freeform.viewer.edit.carrier import to_drawing, to_picture

    app, ed = fake_app(), Editor()
    ed.start(app)
    pk = app.model.packing
    assert np.allclose(ed.to_picture(ed.record.points), pk.centers)
    f = app.model.complex.faces[7]
    q = ed.record.points[f].T @ [0.2, 0.3, 0.5]
    w = to_picture(ed.carrier, q)
    assert np.allclose(w, pk.centers[f].T @ [0.2, 0.3, 0.5])
    assert np.allclose(to_drawing(ed.carrier, w), q)
