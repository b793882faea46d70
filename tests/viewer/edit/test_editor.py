"""The editor under Xvfb: a scripted session (``drive.edit``) adds, moves and
deletes points, drops a rosette, marks a square gadget (and is refused one where none fits),
undoes, tunes a rosette and saves; the saved file loads to the design that was on screen."""

from __future__ import annotations

import numpy as np
import pytest
from viewer_support import drive_scenario

from freeform.engine.complex import edits
from freeform.engine.design.planar import build_design
from freeform.engine.io.encode import params_from_dict
from freeform.engine.tolerances import GEOM_TOL

ARGS = ["--complex", "square", "--grid", "8x8", "--size", "900x600", "--frames", "2000"]
ARGS += ["--no-vsync", "--dt", "0.05"]
#: how far (pixels) an injected click may land from where it was aimed (pixel centres)
CLICK_PX = 2.0


@pytest.fixture(scope="module")
def session(display, tmp_path_factory):
    folder = tmp_path_factory.mktemp("edit")
    _, rec = drive_scenario(display, folder, "edit", *ARGS)
    return folder, rec


def test_view_edit_starts_in_edit_mode_and_a_torus_is_refused(display, tmp_path):
    _, rec = drive_scenario(display, tmp_path, "edit_flag", *ARGS, "--edit")
    assert rec["editing"] is True and rec["history"] == 1
    _, rec = drive_scenario(
        display, tmp_path, "edit_flag", "--complex", "torus-hex", "--grid", "6x6", "--edit"
    )
    assert rec["editing"] is False and rec["history"] is None
    assert "torus cannot be edited" in rec["message"]


def test_the_session_ran_without_a_frame_error(session):
    _, rec = session
    assert rec["status"] == 0 and rec["frame_errors"] == 0 and rec["editing"] is True


def test_a_click_adds_a_circle_where_it_was_clicked(session):
    _, rec = session
    assert rec["n1"] == rec["n0"] + 1
    assert rec["add_px_off"] <= rec["spacing_px"]  # within one spacing of the click


def test_a_drag_moves_the_point_with_the_cursor_in_one_undo_step(session):
    _, rec = session
    assert np.allclose(rec["drag_px"], [24, 12], atol=CLICK_PX)  # under the cursor
    assert np.hypot(*np.subtract(rec["move_to"], rec["move_from"])) > 0  # the drawing moved
    assert rec["undo_after_move"] == 2  # the add, then the whole drag


def test_right_click_deletes_and_a_click_drops_a_rosette(session):
    _, rec = session
    assert rec["n2"] == rec["n1"] - 1 == rec["n_vertices_shown"]
    assert rec["kept_before"] is True and rec["kept_after"] is False
    assert rec["keep_mask"] is False


def test_a_gadget_where_none_fits_is_refused_with_a_message(session):
    _, rec = session
    assert rec["refused_error"] is True
    msg = rec["refused_message"]
    assert msg.startswith(f"refused: square gadget at vertex {rec['bad_square']}: "), msg
    assert "\n" not in rec["refused_message"]
    assert rec["squares_after_refusal"] == []


def test_a_bowtie_where_none_fits_is_refused_and_delete_removes_the_hovered_point(session):
    _, rec = session
    a, b = rec["bowtie_edge"]
    msg = rec["bowtie_message"]
    assert msg.startswith("refused: bowtie gadget ("), msg
    assert {str(a), str(b)} <= set(
        msg.replace("(", " ").replace(")", " ").replace(",", " ").split()
    )
    assert rec["undo_after_bowtie"] == rec["undo_before_bowtie"]  # nothing pushed
    assert rec["n_after_delete_key"] == rec["n_before_delete_key"] - 1
    assert rec["n_after_undo"] == rec["n_before_delete_key"]


def test_a_square_gadget_is_marked_and_undone(session):
    _, rec = session
    assert rec["squares"] == [rec["square_target"]] == rec["gadgets_shown"]
    assert rec["squares_undone"] == [] == rec["gadgets_undone"]
    assert rec["redo_steps"] == 1


def test_a_picked_rosette_is_tuned(session):
    _, rec = session
    assert rec["tune_selected"] == rec["tune_target"]
    want = {"tau": 0.95, "alpha": 0.6, "color": "#aa3322"}
    assert rec["tuned_entry"] == want == rec["shown_tuning"]


def test_the_saved_file_loads_to_the_design_on_screen(session):
    folder, rec = session
    assert rec["save_message"] == "wrote edited.json"
    back, params = edits.read_edited(folder / "edited.json")
    assert back.n == rec["n2"]
    assert back.tuning.entry(rec["tune_target"]) == rec["tuned_entry"]
    d = build_design(edits.to_complex(back), params_from_dict(params))
    assert np.flatnonzero(d.kept).tolist() == rec["shown_kept"]
    assert np.allclose(d.segments, rec["shown_segments"], atol=GEOM_TOL)
