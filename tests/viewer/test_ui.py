"""Driving the panel and the keyboard with injected input events (``drive.py``)."""

from __future__ import annotations

import json
from dataclasses import fields

import numpy as np
import pytest
from viewer_support import SMALL, drive_scenario, read

from freeform.engine.animation import Motion
from freeform.engine.params import Params
from freeform.render.style.look import Look
from freeform.viewer.keys import THETA_STEP_DEG

ARGS = [*SMALL, "--size", "640x400", "--frames", "400", "--no-vsync", "--dt", "0.05"]


@pytest.fixture(scope="module")
def ui(display, tmp_path_factory):
    """One scripted session (see ``drive.ui``) for all the tests of this module."""
    folder = tmp_path_factory.mktemp("ui")
    _, rec = drive_scenario(display, folder, "ui", *ARGS)
    return folder, rec


def test_dragging_the_tau_slider_changes_tau_and_the_picture(ui):
    folder, rec = ui
    assert rec["status"] == 0 and rec["frames_shown"] >= 73
    # the slider was generated from the Params metadata, like every other parameter
    assert {f"p.{f.name}" for f in fields(Params)} <= set(rec["rects"])
    assert rec["tau0"] == 0.8 and rec["tau1"] > 0.9
    before, after = (read(folder / n).astype(int) for n in ("before.png", "after.png"))
    picture = np.s_[:, 360:]  # right of the panel
    moved = (np.abs(before[picture] - after[picture]).max(axis=2) > 16).mean()
    assert moved > 0.02, f"τ changed but only {moved:.2%} of the picture did"


def test_keys_and_mouse(ui):
    _, rec = ui
    assert rec["theta1"] - rec["theta0"] == THETA_STEP_DEG  # Right arrow
    assert rec["paused"] is True  # Space
    assert rec["help"] is True  # F1
    assert rec["show_ui"] is False  # H
    # the wheel zoomed about the cursor, the drag panned
    assert rec["fitted0"] and not rec["fitted1"]
    assert rec["scale1"] > rec["scale0"] * 1.2
    assert rec["center2"] != rec["center1"]


def test_next_design_key_builds_the_next_seed(ui):
    _, rec = ui
    assert "seed=3" in rec["label0"]
    assert rec["seed2"] == 4 and "seed=4" in rec["label2"]


def test_the_window_resizes_and_goes_full_screen(ui):
    folder, rec = ui
    assert rec["fb_resized"] == [480, 320] and rec["texture_resized"] == [480, 320]
    assert read(folder / "resized.png").shape == (320, 480, 3)
    assert rec["fullscreen"] is True
    assert rec["fb_full"] == [1280, 720]  # the whole (virtual) monitor
    assert rec["fb_back"] == [480, 320]


def test_every_parameter_of_the_records_has_a_widget(ui):
    _, rec = ui
    rects = set(rec["rects"])
    assert {f"p.{f.name}" for f in fields(Params)} <= rects
    assert {f"l.{f.name}" for f in fields(Look)} <= rects
    for name in ("tau", "theta_deg"):
        motion = {f"a.{name}.{f.name}" for f in fields(Motion) if f.name not in ("lo", "hi")}
        assert motion | {f"a.{name}.range"} <= rects


def test_save_png_svg_and_design_and_load_it_back(ui):
    folder, rec = ui
    img = read(folder / "big.png")
    assert img.shape[:2] == (700, 900)  # any size, not the window's
    assert (folder / "d.svg").read_text().startswith("<?xml")
    saved = json.loads((folder / "d.json").read_text())
    assert saved["format"] == "freeform-design"
    assert saved["params"]["tau"] == pytest.approx(rec["saved_tau"])
    assert rec["loaded_label"].endswith("d.json"), rec["message"]
    assert rec["loaded_tau"] == pytest.approx(rec["saved_tau"])  # the file's parameters
