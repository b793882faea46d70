"""The viewer's sections of ``freeform bench``, by the names the report places them under
(``freeform.bench.run.SECTIONS``); the command line passes :data:`SECTIONS` to ``run_bench``."""

from __future__ import annotations

from freeform.bench.section import Section, or_error, rows_section, rows_table
from freeform.viewer.bench.frames import bench_viewer
from freeform.viewer.bench.headless import bench_frame, format_frame
from freeform.viewer.bench.live import format_live, live_section
from freeform.viewer.bench.wallpaper import bench_live_wallpaper, format_live_wallpaper


def _live(quick: bool) -> dict:
    """The live rows, the auto-τ stall row, and the reason where there are none."""
    rows, stall, note = live_section(quick)
    out = {"live": rows, "live_stall": stall}
    return {**out, "live_note": note} if note else out


def _live_lines(res: dict) -> list[str]:
    note = res.get("live_note")
    return [f"live: {note}"] if note else format_live(res["live"], res.get("live_stall"))


#: name → section
SECTIONS: dict[str, Section] = {
    "viewer": rows_section("viewer", bench_viewer, lambda rows: rows_table("live viewer", rows)),
    "frame": rows_section("frame", bench_frame, format_frame),
    "live": Section("live", _live, _live_lines),
    "live_wallpaper": rows_section(
        "live_wallpaper", or_error(bench_live_wallpaper), format_live_wallpaper
    ),
}
