"""`freeform bench` section ``update``: the per-frame τ/θ re-evaluation of the motifs (median
and 99th percentile of 60 updates after 10 of warm-up) for designs of about 1,000 and 10,000
rosettes: what the live viewer does every frame."""

from __future__ import annotations

import time

import numpy as np

from freeform.bench.sizes import ROSETTE_POINTS


def bench_update(quick: bool = False, samples: int = 60) -> list[dict]:
    """Rows: rosettes, segments, ms_median, ms_p99, updates."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.pattern.motifs import evaluate as evaluate_motifs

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


def format_update(rows: list[dict]) -> list[str]:
    lines = [
        "τ/θ update (per frame)",
        f"  {'rosettes':>8} {'segments':>9} {'median ms':>10} {'p99 ms':>8}",
    ]
    for r in rows:
        lines.append(
            f"  {r['rosettes']:>8} {r['segments']:>9} {r['ms_median']:>10.2f} {r['ms_p99']:>8.2f}"
        )
    return lines
