"""`freeform bench`: motifs on the sphere at 1,000 rosettes (the hull of 1,000
blue-noise points): the structure (patch, motifs, strands, faces: built once) and the τ/θ
update (:func:`~freeform.engine.design.sphere.evaluate_sphere`, the per-frame path), median of
a sweep of τ and θ as the viewer animates them. ``quick``: 150 rosettes (smoke tests)."""

from __future__ import annotations

import time

import numpy as np

from freeform.engine.complex.sphere import sphere
from freeform.engine.design.sphere import evaluate_sphere, sphere_structure
from freeform.engine.packing.sphere import pack_sphere


def bench_sphere_motifs(quick: bool = False) -> dict:
    n = 150 if quick else 1000
    sc = sphere(n, seed=1)
    sp = pack_sphere(sc)
    t = time.perf_counter()
    s = sphere_structure(sc, sp)
    structure_s = time.perf_counter() - t
    times = []
    steps = 5 if quick else 40
    for k in range(steps):  # a sweep inside the range without fallbacks
        tau = 0.75 + 0.1 * k / steps
        theta = np.radians(64.0 + 10.0 * k / steps)
        t = time.perf_counter()
        g = evaluate_sphere(s, tau, theta)
        times.append(time.perf_counter() - t)
    return {
        "rosettes": int(s.kept.sum()),
        "segments": len(g.seg_index),
        "structure_s": structure_s,
        "update_ms": 1000 * float(np.median(times)),
        "update_max_ms": 1000 * float(np.max(times)),
        "broken_fillers": g.broken_fillers,
        "conflicts": s.strands.conflicts,
    }


def format_sphere_motifs(r: dict) -> str:
    return (
        "\nmotifs on the sphere\n"
        f"  {r['rosettes']} rosettes, {r['segments']} segments: "
        f"structure {r['structure_s']:.3f} s, "
        f"τ/θ update {r['update_ms']:.1f} ms median ({r['update_max_ms']:.1f} ms slowest), "
        f"{r['broken_fillers']} fallbacks, {r['conflicts']} alternation conflicts"
    )
