"""The ``viewer`` and ``live`` sections of ``freeform bench``: rows with a display, a note
without one. What the rows mean is checked (their keys, the design they measured, how many
frames, milliseconds of what interval, that a changed setting shows in the row), never how fast
anything is."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest
from viewer_support import env_for

from freeform.bench.run import report, sections
from freeform.engine.complex.generators import delaunay, grid_gadgets
from freeform.engine.model import Model
from freeform.viewer.bench import frames
from freeform.viewer.bench.frames import bench_viewer
from freeform.viewer.bench.sections import SECTIONS

FRAME_KEYS = {
    "part",
    "rosettes",
    "size",
    "frames",
    "ms_median",
    "ms_p99",
    "drawing",
    "msaa",
    "samples",
}
LIVE_KEYS = {"style", "tau_auto", "gadgets", "rosettes", "ms_median", "ms_max", "frames"}


def printed(res: dict) -> str:
    """What ``freeform bench`` prints of the viewer's sections for these results."""
    chosen = [s for s in sections(SECTIONS) if s.name in res]
    return report(chosen, res)


def _rosettes(cx) -> int:
    """The rosettes (kept circles) of a complex's design at the default parameters."""
    return int(Model(cx).structure.kept.sum())


def test_without_a_display_the_section_is_a_note(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    note = bench_viewer(quick=True)
    assert isinstance(note, str) and "no display" in note and "xvfb-run" in note


def test_a_row_is_the_median_and_99th_percentile_of_its_frames_in_milliseconds():
    row = frames._stats("full frame", [0.030, 0.010, 0.040, 0.020], 98, (640, 360), "D", 4)
    assert set(row) == FRAME_KEYS
    assert row["frames"] == 4 and row["size"] == "640x360" and row["rosettes"] == 98
    assert row["ms_median"] == pytest.approx(25.0)  # seconds in, milliseconds out
    assert row["ms_p99"] == pytest.approx(39.7)  # 30 + 0.97 × 10, linear between samples
    assert (row["part"], row["drawing"], row["msaa"], row["samples"]) == ("full frame", "D", 4, 4)
    empty = frames._stats("pattern draw", [], 98, (640, 360), "D", 4)
    assert empty["frames"] == 0 and math.isnan(empty["ms_median"]) and math.isnan(empty["ms_p99"])


def test_with_a_display_it_measures_the_live_viewer(monkeypatch, display):
    from freeform.viewer.drawing import DRAWING

    monkeypatch.setenv("DISPLAY", display)
    rows = bench_viewer(quick=True)
    assert isinstance(rows, list), rows
    assert [r["part"] for r in rows] == ["update+upload", "pattern draw", "full frame"]
    want = _rosettes(delaunay(frames.POINTS[True], seed=1))
    for r in rows:
        assert set(r) == FRAME_KEYS, r
        assert r["rosettes"] == want and r["size"] == "1280x720"
        # the quick run times 8 frames after its warm-up, and while τ and θ animate every
        # frame updates and draws the pattern
        assert r["frames"] == 8, r
        # the default look is drawn single-sampled (the strokes' own coverage)
        assert r["drawing"] == DRAWING.__name__ and r["samples"] == r["msaa"] == 0
    # a frame contains its update and its draw, frame by frame, so its median does too
    update, draw, frame = (r["ms_median"] for r in rows)
    assert frame >= update and frame >= draw
    table = printed({"viewer": rows})
    assert "live viewer" in table and "update+upload" in table


def test_the_rows_follow_the_window_size_and_frame_count_asked_for(display, tmp_path):
    """The measurement in its child process (as ``bench_viewer`` runs it), with other settings:
    the rows report the window and the number of frames of this run."""
    code = (
        "import json; from freeform.viewer.bench.frames import measure; "
        "print(json.dumps(measure(quick=True, frames=5, size=(640, 360))))"
    )
    p = subprocess.run(
        [sys.executable, "-c", code],
        env=env_for(display),
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert p.returncode == 0, p.stderr[-2000:]
    rows = json.loads(p.stdout.strip().splitlines()[-1])
    assert isinstance(rows, list), rows
    assert [(r["size"], r["frames"]) for r in rows] == [("640x360", 5)] * 3


class _Clock:
    """A stand-in for the ``time`` module whose clock moves one tick per reading."""

    def __init__(self, tick: float) -> None:
        self.now, self.tick = 0.0, tick

    def perf_counter(self) -> float:
        self.now += self.tick
        return self.now

    def sleep(self, seconds: float) -> None:
        pass


def test_live_rows_cover_every_style_auto_tau_and_gadgets(monkeypatch):
    """The rows' times are milliseconds of one frame each: with a clock that moves 2.5 ms per
    reading, every frame (read before and after) takes exactly 2.5 ms."""
    from freeform.viewer.bench import live
    from freeform.viewer.bench.live import CASES, auto_tau_stall, bench_live, format_live

    with monkeypatch.context() as m:
        m.setattr(live, "time", _Clock(0.0025))
        rows = bench_live(quick=True, frames=2)
    points, grid = live.SIZES[True]
    plain, gadgets = _rosettes(delaunay(points, seed=1)), _rosettes(grid_gadgets(grid, seed=1))
    assert [(r["style"], r["tau_auto"], r["gadgets"]) for r in rows] == list(CASES)
    assert {"lines", "filled", "interlaced", "deviation"} <= {r["style"] for r in rows}
    for r in rows:
        assert set(r) == LIVE_KEYS, r
        assert r["frames"] == 2
        assert r["ms_median"] == pytest.approx(2.5) and r["ms_max"] == pytest.approx(2.5)
        if not r["gadgets"]:
            assert r["rosettes"] == plain, r
    assert gadgets != plain and [r["rosettes"] for r in rows if r["gadgets"]] == [gadgets]
    stall = auto_tau_stall(quick=True, seconds=0.5)
    assert stall["frames"] == 30 and stall["tau_auto"]  # 0.5 s at 60 Hz
    assert stall["rosettes"] == plain
    assert stall["fields_adopted"] >= 1  # the background optimisation came back and was used
    for key in ("ms_median", "ms_max", "ms_median_without_background"):
        assert math.isfinite(stall[key]) and stall[key] > 0, stall
    table = "\n".join(format_live(rows, stall))
    assert "deviation" in table and "longest frame" in table and "slowest row" in table
    # freeform bench prints the section after the others
    full = printed({"live": rows, "live_stall": stall})
    assert table in full
    note = printed({"live": [], "live_note": "no GL"})
    assert "live: no GL" in note
