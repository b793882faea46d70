"""A GL failure is logged and recovered; the frame goes on (``drive.py fault``)."""

from __future__ import annotations

import numpy as np
from viewer_support import SMALL, read

from freeform.render.scene.records import to_uint8
from freeform.render.style.palettes import PALETTES


def test_failed_frames_are_logged_and_recovered(drive, tmp_path):
    args = [*SMALL, "--size", "320x240", "--no-ui", "--frames", "16", "--animate", "--dt", "0.1"]
    r, rec = drive("fault", *args, "--screenshot", "end.png")
    assert rec["status"] == 0 and rec["frames_shown"] == 16
    # a draw that raised, a GL error after a frame, three failures in a row
    assert rec["errors_total"] == 5
    assert rec["recoveries"] == 1  # the window and context were made again once
    assert len(r.lines("injected draw failure.*recovering")) == 1
    assert len(r.lines("GL_INVALID_OPERATION.*recovering")) == 1
    assert len(r.lines("recreating the window")) == 1
    shot = read(tmp_path / "end.png").astype(int)
    bg = to_uint8(PALETTES["ivory-indigo"].background)[:3].astype(int)
    assert (np.abs(shot - bg).max(axis=2) > 40).mean() > 0.1  # the pattern is back
