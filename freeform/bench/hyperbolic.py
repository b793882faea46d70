"""`freeform bench`: motifs in the hyperbolic plane, the heptagonal complex in the Poincaré disk
(6 rings: 232 rosettes): the τ/θ update (``Model.live``: the hyperbolic construction) and the
frame's virtual point table along the geodesics (``Composition.frame``), beside the Euclidean
construction of the same packing (``disk-euclidean``), medians of a sweep of τ and θ as the
viewer animates them. ``quick``: 3 rings (smoke tests)."""

from __future__ import annotations

import time

import numpy as np

from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
from freeform.engine.model import Model
from freeform.engine.params import Params
from freeform.render.scene.compose import composition_of
from freeform.render.style.look import Look


def bench_hyperbolic(quick: bool = False) -> list[dict]:
    """Rows per construction: rosettes, design points, the frame's table, the update and the
    frame's table in ms (medians), fallbacks."""
    cx = hyperbolic_triangulation(3 if quick else 6)
    steps = 5 if quick else 30
    rows = []
    for geometry in ("disk", "disk-euclidean"):
        m = Model(cx, Params(geometry=geometry))
        m.settle()
        comp = composition_of(m.structure, Look())
        live, frame = [], []
        for k in range(steps):
            p = Params(geometry=geometry, tau=0.7 + 0.2 * k / steps, theta_deg=62 + 12 * k / steps)
            t = time.perf_counter()
            d = m.live(p)
            live.append(time.perf_counter() - t)
            t = time.perf_counter()
            table = comp.frame(d)[0].points
            frame.append(time.perf_counter() - t)
        rows.append(
            {
                "geometry": geometry,
                "rosettes": int(m.structure.kept.sum()),
                "points": len(d.geometry.points),
                "table": len(table),
                "update_ms": 1000 * float(np.median(live)),
                "frame_ms": 1000 * float(np.median(frame)),
                "broken_fillers": d.broken_fillers,
            }
        )
    return rows


def format_hyperbolic(rows: list[dict]) -> str:
    lines = ["", "motifs in the hyperbolic plane (heptagonal, Poincaré disk)"]
    for r in rows:
        lines.append(
            f"  {r['geometry']:<15} {r['rosettes']} rosettes, {r['points']} points "
            f"({r['table']} drawn): τ/θ update {r['update_ms']:.1f} ms, "
            f"frame table {r['frame_ms']:.1f} ms, {r['broken_fillers']} fallbacks"
        )
    return "\n".join(lines)
