"""The exhibition mode in a window: it cycles designs, skips broken files, and its memory stays
flat (the trend of the resident memory against the designs shown, from the viewer's memory
lines)."""

from __future__ import annotations

import json
import re

import numpy as np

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


#: designs shown before the memory is judged: first uses of programs, glyphs, compiled kernels
#: and the allocator's pools take about 25 MiB over the first ~200 designs (measured)
WARM_DESIGNS = 200
#: the most the resident memory may grow per design shown after those, KiB: the least-squares
#: slope of rss against designs shown. Measured on these 70-point designs (about 540 shown, 340
#: after the warm-up): 11 and 14 KiB a design as it is; with the builder keeping each design's
#: geometry (54 KiB of arrays) 92 KiB a design, keeping each whole build 927 KiB. The bound is
#: half the smaller leak
LEAK_KIB_PER_DESIGN = 48


def rss_by_designs(stderr: str) -> np.ndarray:
    """(k, 2) float64: designs shown so far and rss (MiB) of each memory line of a run."""
    lines = re.findall(
        r"memory \(\w+\): \d+ frames, (\d+) designs? shown, rss ([\d.]+) MiB", stderr
    )
    return np.array(lines, dtype=np.float64).reshape(-1, 2)


def test_exhibition_memory_stays_flat(view):
    """A run of hundreds of designs: once the first WARM_DESIGNS are shown, the resident memory
    grows by less than LEAK_KIB_PER_DESIGN a design, fitted over every memory line after them
    (a slope, not a ratio of two samples: how busy the machine is moves single samples by a
    few MiB but not the trend)."""
    args = [*DESIGN, *EXHIBIT, "--interval", "0.3", "--memory-log", "0.5"]
    run = view(*args, "--frames", "2000", timeout=300)
    assert run.returncode == 0, run.stderr
    samples = rss_by_designs(run.stderr)
    assert samples[-1, 0] >= 350, samples[-1]
    after = samples[samples[:, 0] >= WARM_DESIGNS]
    assert len(after) >= 20, samples
    slope = np.polyfit(after[:, 0], after[:, 1], 1)[0] * 1024
    assert slope < LEAK_KIB_PER_DESIGN, f"{slope:.0f} KiB a design: {after.tolist()}"


def test_the_memory_lines_are_read_as_designs_and_rss():
    text = (
        "freeform: memory (running): 40 frames, 12 designs shown, rss 301.5 MiB, peak 302.0 MiB\n"
        "freeform: exhibition: showing #13 delaunay\n"
        "freeform: memory (exit): 80 frames, 25 designs shown, rss 310.0 MiB, peak 311.0 MiB\n"
    )
    assert rss_by_designs(text).tolist() == [[12.0, 301.5], [25.0, 310.0]]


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


def test_the_exhibition_takes_the_symmetry_like_any_design_option(view):
    r = view(*DESIGN, "--symmetry", "d5", *EXHIBIT, "--frames", "12")
    assert r.returncode == 0, r.stderr
    shown = r.lines(r"exhibition: showing #\d+ delaunay")
    assert len(shown) >= 2 and all("symmetry=d5" in s for s in shown), r.stderr
