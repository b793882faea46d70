"""The ``viewer`` section of ``freeform bench``: rows with a display, a note without one."""

from __future__ import annotations

import math

from freeform.bench.run import report, sections
from freeform.viewer.bench.frames import bench_viewer
from freeform.viewer.bench.sections import SECTIONS


def printed(res: dict) -> str:
    """What ``freeform bench`` prints of the viewer's sections for these results."""
    chosen = [s for s in sections(SECTIONS) if s.name in res]
    return report(chosen, res)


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
    table = printed({"viewer": rows})
    assert "live viewer" in table and "update+upload" in table


def test_live_rows_cover_every_style_auto_tau_and_gadgets():
    from freeform.viewer.bench.live import CASES, auto_tau_stall, bench_live, format_live

    rows = bench_live(quick=True, frames=3)
    assert [(r["style"], r["tau_auto"], r["gadgets"]) for r in rows] == list(CASES)
    assert {"lines", "filled", "interlaced", "deviation"} <= {r["style"] for r in rows}
    for r in rows:
        assert set(r) >= {"style", "tau_auto", "gadgets", "rosettes", "ms_median"}
        assert r["rosettes"] > 50 and r["frames"] == 3
        assert 0 < r["ms_median"] <= r["ms_max"] and math.isfinite(r["ms_max"])
    stall = auto_tau_stall(quick=True, seconds=0.5)
    assert stall["frames"] == 30 and stall["tau_auto"]
    assert 0 < stall["ms_median"] <= stall["ms_max"]
    assert stall["fields_adopted"] >= 1  # the background optimisation came back and was used
    assert 0 < stall["ms_median_without_background"] <= stall["ms_max_without_background"]
    table = "\n".join(format_live(rows, stall))
    assert "deviation" in table and "longest frame" in table and "slowest row" in table
    # freeform bench prints the section after the others
    full = printed({"live": rows, "live_stall": stall})
    assert table in full
    note = printed({"live": [], "live_note": "no GL"})
    assert "live: no GL" in note
