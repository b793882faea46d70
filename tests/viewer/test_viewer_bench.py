"""The ``viewer`` section of ``freeform bench``: rows with a display, a note without one."""

from __future__ import annotations

import math

from freeform.bench import format_tables
from freeform.viewer.bench import bench_viewer


def test_without_a_display_the_section_is_a_note(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    note = bench_viewer(quick=True)
    assert isinstance(note, str) and "no display" in note and "xvfb-run" in note


def test_with_a_display_it_measures_the_live_viewer(monkeypatch, display):
    monkeypatch.setenv("DISPLAY", display)
    rows = bench_viewer(quick=True)
    assert isinstance(rows, list), rows
    assert [r["part"] for r in rows] == ["update+upload", "pattern draw", "full frame"]
    for r in rows:
        assert r["rosettes"] > 20 and r["size"] == "1280x720" and r["frames"] >= 5
        assert 0 < r["ms_median"] <= r["ms_p99"] and math.isfinite(r["ms_p99"])
    update, draw, frame = (r["ms_median"] for r in rows)
    assert frame >= update and frame >= draw
    table = format_tables({"pack": [], "update": [], "viewer": rows})
    assert "live viewer" in table and "update+upload" in table
