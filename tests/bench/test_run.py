"""The report of ``freeform bench`` (freeform/bench/run.py): sections in the table's order, the
ones passed in put in their places, rows under one key from two sections joined, one blank line
between tables."""

from __future__ import annotations

from freeform.bench.run import SECTIONS, measure, report, sections
from freeform.bench.section import Section, or_error, rows_section, rows_table


def test_named_sections_go_where_the_table_names_them_and_are_left_out_otherwise():
    names = [s if isinstance(s, str) else s.name for s in SECTIONS]
    assert [s.name for s in sections({})] == [
        n for n in names if n not in ("viewer", "frame", "live", "live_wallpaper")
    ]
    mine = Section("live", lambda quick: {}, lambda res: [])
    got = [s.name for s in sections({"live": mine, "nowhere": mine})]
    assert got.index("live") == got.index("render") + 1 and "nowhere" not in got


def test_rows_under_a_key_already_there_are_appended():
    a = rows_section("pack", lambda quick: [{"n": 1}], lambda rows: rows_table("t", rows))
    b = Section("big", lambda quick: {"pack": [{"n": 2}], "other": 3}, lambda res: [])
    res = measure([a, b], quick=True)
    assert res["pack"] == [{"n": 1}, {"n": 2}] and res["other"] == 3
    assert {"machine", "tolerances"} <= set(res)


def test_tables_are_one_blank_line_apart_and_empty_ones_are_dropped():
    one = Section("one", lambda q: {}, lambda res: ["", "first", "  1", ""])
    empty = Section("empty", lambda q: {}, lambda res: [])
    two = Section("two", lambda q: {}, lambda res: "\nsecond\n  2")
    assert report([one, empty, two], {}) == "first\n  1\n\nsecond\n  2"


def test_a_section_that_cannot_run_is_a_reason_not_a_failure():
    def no_gl(quick):
        raise RuntimeError("no GL context")

    assert or_error(no_gl)(True) == {"error": "RuntimeError: no GL context"}
    assert rows_table("rendering", "skipped: no GL") == ["rendering: skipped: no GL"]


def test_the_video_line_gives_a_small_file_in_kilobytes():
    from freeform.bench.video import format_video

    row = dict(what="video", rosettes=3, seconds=1.0, fps=5.0, render_s=0.8, encode_s=0.2)
    assert format_video({**row, "bytes": 42_000}).endswith("encode 0.2 s), 42 kB")
    assert format_video({**row, "bytes": 7_100_000}).endswith("7.1 MB")
