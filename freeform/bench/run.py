"""``freeform bench``: every section in the order of the report, run and printed.

:data:`SECTIONS` is the report's layout: a section of this package, or the name of one that the
caller passes in (``more``: the viewer's, ``freeform.viewer.bench.SECTIONS``, given by the
command line). A named section nobody passes in is left out. Every section is measured first,
then every table printed (one blank line between tables), then the JSON written.
"""

from __future__ import annotations

import json
import platform
import sys
from collections.abc import Mapping, Sequence

from freeform.bench.edit import bench_edit, format_edit
from freeform.bench.globe import bench_globe, format_globe
from freeform.bench.hyperbolic import bench_hyperbolic, format_hyperbolic
from freeform.bench.pack import bench_pack, format_pack
from freeform.bench.region import bench_region, format_region
from freeform.bench.render import format_render, render_rows
from freeform.bench.scale import format_scale, scale_rows
from freeform.bench.section import Section, or_error, rows_section, text_of
from freeform.bench.sphere import bench_sphere, format_sphere
from freeform.bench.sphere_motifs import bench_sphere_motifs, format_sphere_motifs
from freeform.bench.update import bench_update, format_update
from freeform.bench.video import bench_video, format_video
from freeform.bench.wallpaper import bench_wallpaper, format_wallpaper

#: the report, top to bottom: a Section, or the name of a section passed in by the caller
SECTIONS: tuple[Section | str, ...] = (
    rows_section("pack", bench_pack, format_pack),
    rows_section("update", bench_update, format_update),
    Section("render", render_rows, format_render),
    "viewer",  # the live viewer's frame times (freeform.viewer.bench.frames)
    "frame",  # its GPU work per frame, headless, per size and samples (viewer.bench.headless)
    "live",  # its per-frame update and upload, every style (freeform.viewer.bench.live)
    rows_section("edit", bench_edit, format_edit),
    Section("scale", scale_rows, format_scale),
    rows_section("sphere", bench_sphere, format_sphere),
    rows_section("region", bench_region, format_region),
    rows_section("video", or_error(bench_video), format_video),
    rows_section("sphere_motifs", bench_sphere_motifs, format_sphere_motifs),
    rows_section("hyperbolic", bench_hyperbolic, format_hyperbolic),
    rows_section("wallpaper", bench_wallpaper, format_wallpaper),
    "live_wallpaper",  # the viewer's drawing of a torus (freeform.viewer.bench.wallpaper)
    rows_section("globe", or_error(bench_globe), format_globe),
)


def machine() -> dict:
    """The Python, the processor and its cores, numpy's version."""
    import os

    import numpy as np

    return {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "numpy": np.__version__,
    }


def sections(more: Mapping[str, Section]) -> list[Section]:
    """The report's sections, the named ones taken from ``more`` (left out where absent)."""
    named = {s: more[s] for s in SECTIONS if isinstance(s, str) and s in more}
    return [
        named[s] if isinstance(s, str) else s
        for s in SECTIONS
        if not isinstance(s, str) or s in named
    ]


def measure(chosen: list[Section], quick: bool) -> dict:
    """Every section's keys, in order (rows under a key already there are appended)."""
    from freeform.engine.compiled import compile_ahead
    from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL

    compile_ahead()  # the timings measure machine code, never a compile
    res: dict = {
        "machine": machine(),
        "tolerances": {"angle": ANGLE_SUM_TOL, "tangency": TANGENCY_TOL},
    }
    for section in chosen:
        for key, value in section.measure(quick).items():
            if isinstance(res.get(key), list) and isinstance(value, list):
                res[key] = res[key] + value
            else:
                res[key] = value
    return res


def report(chosen: list[Section], res: dict) -> str:
    """The tables of the sections, one blank line between them."""
    tables = (text_of(section.lines(res)) for section in chosen)
    return "\n\n".join(t for t in tables if t)


def run_bench(
    quick: bool = False,
    json_path: str | None = None,
    more: Mapping[str, Section] | None = None,
    only: Sequence[str] | None = None,
) -> int:
    """Measure, print the tables, write the JSON (``json_path``); ``more``: the sections passed
    in (the viewer's); ``only``: these sections' names alone (``freeform bench --gpu``)."""
    chosen = sections(more or {})
    if only is not None:
        chosen = [s for s in chosen if s.name in only]
    res = measure(chosen, quick)
    print(report(chosen, res))
    if json_path:
        from freeform.engine.io.atomic import atomic_write

        atomic_write(json_path, json.dumps(res, indent=1))
        print(f"wrote {json_path}", file=sys.stderr)
    return 0
