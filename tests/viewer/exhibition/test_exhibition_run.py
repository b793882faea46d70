"""The exhibition mode in a window: it cycles designs, skips broken files, and its memory stays
flat (peak memory of a short and a long run, as ``/usr/bin/time`` would measure it)."""

from __future__ import annotations

import json

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.triangulation import make_complex
from freeform.engine.design.planar import build_design
from freeform.engine.io.encode import complex_to_dict, dumps

EXHIBIT = ["--exhibition", "--windowed", "--size", "320x240", "--dt", "0.1", "--interval", "0.5"]
DESIGN = ["--complex", "delaunay", "--points", "70"]


def test_exhibition_cycles_designs_with_a_fade(view, tmp_path):
    r = view(*DESIGN, *EXHIBIT, "--fade", "0.3", "--frames", "30", "--screenshot", "x.png")
    assert r.returncode == 0, r.stderr
    shown = r.lines(r"exhibition: showing #\d+ delaunay")
    assert len(shown) >= 3, r.stderr
    seeds = [int(s.split("seed=")[1].split(",")[0]) for s in shown]
    assert seeds[:3] == [1, 2, 3]
    assert (tmp_path / "x.png").is_file()


def test_exhibition_memory_stays_flat(view):
    """A run of hundreds of designs: once the first 200 are shown (first uses of programs,
    glyphs, compiled kernels and the allocator's pools: about 23 MiB over the first ~200
    designs, then 0.5 MiB over the next 450, measured) the resident memory stays flat; a leak
    of one design's arrays per design shown would add megabytes a hundred designs."""
    import re

    args = [*DESIGN, *EXHIBIT, "--interval", "0.3", "--memory-log", "0.5"]
    run = view(*args, "--frames", "2000", timeout=300)
    assert run.returncode == 0, run.stderr
    shown, samples = 0, []  # (designs shown so far, rss MiB), in the order they were logged
    for line in run.stderr.splitlines():
        if m := re.search(r"exhibition: showing #(\d+)", line):
            shown = int(m.group(1))
        elif m := re.search(r"rss ([\d.]+) MiB", line):
            samples.append((shown, float(m.group(1))))
    assert shown >= 350, shown
    warm = next(rss for n, rss in samples if n >= 200)
    assert samples[-1][1] <= 1.02 * warm and run.peak_mb() <= 1.03 * warm, (warm, samples)


def test_a_broken_design_file_in_the_playlist_is_skipped(view, tmp_path):
    folder = tmp_path / "playlist"
    folder.mkdir()
    (folder / "1-good.json").write_text(dumps(build_design(delaunay(70, seed=4))))
    (folder / "2-not-json.json").write_text("{ this is not json")
    bad = {"complex": {"faces": [[0, 1, 2, 3]], "vertices": [[0, 0], [1, 0], [1, 1], [0, 1]]}}
    (folder / "3-bad-complex.json").write_text(json.dumps(bad))
    (folder / "4-good.json").write_text(json.dumps({"complex": complex_to_dict(_small())}))
    r = view(*EXHIBIT, "--playlist", str(folder), "--frames", "40")
    assert r.returncode == 0, r.stderr
    assert len(r.lines(r"skipped .*2-not-json\.json")) >= 2  # once a cycle, with the reason
    assert len(r.lines(r"skipped .*3-bad-complex\.json: .*")) >= 2
    shown = r.lines("exhibition: showing")
    assert sum("1-good" in s for s in shown) >= 2 and sum("4-good" in s for s in shown) >= 2
    assert not any("not-json" in s or "bad-complex" in s for s in shown)


def _small():
    cx = delaunay(70, seed=9)
    return make_complex(cx.faces, cx.vertices)
