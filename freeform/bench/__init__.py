"""`freeform bench`: measured numbers, never assumed (the --json layout in the README).

Sections (each a function returning rows and a table):

- pack: circle packing + layout time and worst angle-sum error for Delaunay complexes of 1k,
  10k, 100k points with Newton, and Collins–Stephenson at 1k and 3k (the reference);
- update: the per-frame τ/θ re-evaluation (median of ≥ 50 updates after a warm-up) for designs
  of about 1,000 and 10,000 rosettes;
- render / viewer: frame rates, added by those packages (skipped, with the reason, when no GL);
- live: the viewer's per-frame update+upload for every style, auto τ and a gadget design at
  about 1,000 rosettes, and the longest frame while τ animates with auto τ
  (:mod:`freeform.viewer.bench.live`);
- large inputs (:mod:`.scale`, a subprocess per case with its peak memory): packing at
  300k and 1M circles (more ``pack`` rows), ``structure`` at 10k and 100k rosettes,
  ``designfile`` size and write/read times at 20k points;
- edit: the viewer editor's rebuild per edit at 1,000 points (:mod:`.edit`);
- sphere (:mod:`.sphere`): packing 10k circles in the unit disk and on the sphere; motifs on
  the sphere (:mod:`.sphere_motifs`): structure and τ/θ update at 1,000 rosettes;
- region (:mod:`.region`): a star region's complex and its shape and formula packings;
- video (:mod:`.video`): a 10 s loop at 1080p30 of 300 rosettes, rendered and encoded;
- wallpaper (:mod:`.wallpaper`): 8×8 to 64×64 periods and ``--window 0,0,2000,2000`` at
  1600², time and peak memory; live wallpaper (:mod:`freeform.viewer.bench.wallpaper`): the viewer's
  drawing of a torus at 1280×720 and four zooms, composed (every copy) and instanced (one period);
- globe (:mod:`.globe`): frame time of a turning 300- and 1,000-rosette globe at 1280×720.

``--quick`` shrinks every size (for smoke tests); the numbers are then not the targets'.
"""

from __future__ import annotations

import json
import platform
import sys
import time
from collections.abc import Callable

import numpy as np

from freeform.bench.sizes import ROSETTE_POINTS
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure
from freeform.engine.packing.plane import pack
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL


def _time(fn: Callable, repeat: int = 1) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def bench_pack(quick: bool = False) -> list[dict]:
    rows = []
    cases = [
        (1000, "newton"),
        (10_000, "newton"),
        (100_000, "newton"),
        (1000, "cs"),
        (3000, "cs"),
        (3000, "newton"),
    ]
    if quick:
        cases = [(300, "newton"), (300, "cs")]
    for n, solver in cases:
        cx = delaunay(n, seed=1)
        secs, pk = _time(lambda cx=cx, s=solver: pack(cx, s), repeat=1 if n > 3000 else 3)
        rows.append(
            {
                "points": n,
                "solver": solver,
                "seconds": secs,
                "angle_error": pk.angle_error,
                "tangency_error": pk.tangency_error,
                "iterations": pk.iterations,
            }
        )
    return rows


def bench_update(quick: bool = False, samples: int = 60) -> list[dict]:
    rows = []
    for target in (100, 300) if quick else (1000, 10_000):
        s = build_structure(delaunay(ROSETTE_POINTS[target], seed=1))
        mt, cache = s.motifs, s.cache
        times = []
        for i in range(samples + 10):  # the first 10 warm up caches and the allocator
            tau = 0.8 + 0.08 * np.sin(i / 7)
            theta = np.radians(72 + 6 * np.cos(i / 5))
            t = time.perf_counter()
            evaluate_motifs(mt, tau, theta, cache)
            if i >= 10:
                times.append(time.perf_counter() - t)
        rows.append(
            {
                "rosettes": int(s.kept.sum()),
                "segments": len(mt.seg),
                "ms_median": float(np.median(times) * 1e3),
                "ms_p99": float(np.percentile(times, 99) * 1e3),
                "updates": len(times),
            }
        )
    return rows


def _render_rows(quick: bool) -> list[dict] | str:
    try:
        from freeform.bench.render import bench_designs
    except ImportError as e:  # pragma: no cover - the render package ships with us
        return f"render benchmark unavailable: {e}"
    try:
        return bench_designs(quick=quick)
    except Exception as e:  # noqa: BLE001 - a missing GL is reported, not fatal
        return f"render benchmark skipped: {e}"


def _or_note(fn, quick: bool):
    """A section's rows, or its one-line reason where it cannot run here (no GL, no encoder)."""
    try:
        return fn(quick)
    except Exception as e:  # a missing GL context or encoder is reported, not fatal
        return {"error": f"{type(e).__name__}: {e}"}


def machine() -> dict:
    import os

    return {
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
        "numpy": np.__version__,
    }


def format_tables(res: dict) -> str:
    lines = [
        "circle packing (Delaunay, blue noise)",
        f"  {'points':>8} {'solver':>7} {'seconds':>9} {'iters':>6} {'angle err':>10} "
        f"{'tangency':>10}",
    ]
    for r in res["pack"]:
        lines.append(
            f"  {r['points']:>8} {r['solver']:>7} {r['seconds']:>9.3f} "
            f"{r['iterations']:>6} {r['angle_error']:>10.1e} {r['tangency_error']:>10.1e}"
        )
    by = {(r["points"], r["solver"]): r["seconds"] for r in res["pack"]}
    if (3000, "cs") in by and (3000, "newton") in by:
        lines.append(
            f"  Newton vs Collins–Stephenson at 3k: {by[3000, 'cs'] / by[3000, 'newton']:.0f}×"
            " faster"
        )
    lines += [
        "",
        "τ/θ update (per frame)",
        f"  {'rosettes':>8} {'segments':>9} {'median ms':>10} {'p99 ms':>8}",
    ]
    for r in res["update"]:
        lines.append(
            f"  {r['rosettes']:>8} {r['segments']:>9} {r['ms_median']:>10.2f} {r['ms_p99']:>8.2f}"
        )
    for key, title in (("render", "rendering"), ("viewer", "live viewer")):
        rows = res.get(key)
        if isinstance(rows, str):
            lines += ["", f"{title}: {rows}"]
        elif rows:
            lines += ["", title]
            cols = list(rows[0])
            lines.append("  " + " ".join(f"{c:>12}" for c in cols))
            for r in rows:
                lines.append(
                    "  "
                    + " ".join(
                        f"{v:>12.2f}" if isinstance(v, float) else f"{v!s:>12}" for v in r.values()
                    )
                )
    if "live" in res:
        from freeform.viewer.bench.live import format_live

        note = res.get("live_note")
        live = format_live(res["live"], res.get("live_stall"))
        lines += ["", f"live: {note}"] if note else ["", *live]
    if "edit" in res:
        from freeform.bench.edit import format_edit

        lines += ["", *format_edit(res["edit"])]
    return "\n".join(lines)


def run_bench(args) -> int:
    quick = getattr(args, "quick", False)
    res: dict = {
        "machine": machine(),
        "tolerances": {"angle": ANGLE_SUM_TOL, "tangency": TANGENCY_TOL},
    }
    res["pack"] = bench_pack(quick)
    res["update"] = bench_update(quick)
    rr = _render_rows(quick)
    res["render"] = rr if isinstance(rr, list) else []
    if isinstance(rr, str):
        res["render_note"] = rr
    from freeform.viewer.bench.frames import bench_viewer

    res["viewer"] = bench_viewer(quick)
    from freeform.viewer.bench.live import live_section

    res["live"], res["live_stall"], note = live_section(quick)
    from freeform.bench.edit import bench_edit

    res["edit"] = bench_edit(quick)
    if note:
        res["live_note"] = note
    from freeform.bench.scale import bench_scale, format_scale

    big = bench_scale(quick)
    # large packings join the pack rows (errors only in the table: rows keep their keys)
    res["pack"] += [r for r in big["pack"] if "error" not in r]
    res["structure"] = big["structure"]
    res["designfile"] = big["designfile"]
    from freeform.bench.sphere import (  # disk and sphere packings
        bench_sphere,
        format_sphere,
    )

    res["sphere"] = bench_sphere(quick)
    from freeform.bench.sphere_motifs import bench_sphere_motifs, format_sphere_motifs

    res["sphere_motifs"] = bench_sphere_motifs(quick)  # τ/θ on the sphere
    from freeform.bench.video import bench_video, format_video

    res["video"] = _or_note(bench_video, quick)
    from freeform.bench.region import bench_region, format_region  # shaped regions

    res["region"] = bench_region(quick)
    from freeform.bench.wallpaper import bench_wallpaper, format_wallpaper

    res["wallpaper"] = bench_wallpaper(quick)
    out = dict(res)
    if isinstance(rr, str):
        out["render"] = rr
    scale = "\n".join(format_scale({**out, "pack": big["pack"]}))
    region = "\n".join(format_region(res["region"]))
    print(format_tables(out) + "\n" + scale + format_sphere(res["sphere"]) + "\n" + region)
    print(format_video(res["video"]))
    print(format_sphere_motifs(res["sphere_motifs"]))
    print("\n".join(format_wallpaper(res["wallpaper"])))
    from freeform.viewer.bench.wallpaper import bench_live_wallpaper, format_live_wallpaper

    res["live_wallpaper"] = _or_note(bench_live_wallpaper, quick)
    print("\n".join(format_live_wallpaper(res["live_wallpaper"])))
    res["globe"] = __import__("freeform.bench.globe").bench.globe.globe_section(quick)
    if getattr(args, "json", None):
        from freeform.engine.io.atomic import atomic_write

        atomic_write(args.json, json.dumps(res, indent=1))
        print(f"wrote {args.json}", file=sys.stderr)
    return 0
