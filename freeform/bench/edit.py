"""`freeform bench` section ``edit``: what one edit in the viewer's editor costs to rebuild.

An edit (here: one point moved by a tenth of the spacing, as a drag does, and one point added)
makes a new :class:`~freeform.engine.complex.edits.Edited` record; the builder thread then makes its
complex (Delaunay, validation), packs it and builds the structure (selection, patch, motifs,
strands) before the new design replaces the old one on screen. The target: complex +
pack + structure ≤ 150 ms at 1,000 points. Medians of several edits after one warm-up.
"""

from __future__ import annotations

import time

import numpy as np

from freeform.engine.complex import edits
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure
from freeform.engine.packing.plane import pack

TARGET_MS = 150.0


def _one(e: edits.Edited) -> tuple[float, float, float]:
    t0 = time.perf_counter()
    cx = edits.to_complex(e)
    t1 = time.perf_counter()
    pk = pack(cx)
    t2 = time.perf_counter()
    build_structure(cx, packing=pk)
    t3 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2


def bench_edit(quick: bool = False, samples: int = 5) -> list[dict]:
    """Rows: points, edit kind, median ms of complex, pack, structure and their total."""
    n = 200 if quick else 1000
    base = edits.from_complex(delaunay(n, seed=1))
    step = 0.1 * edits.spacing(base)
    rng = np.random.default_rng(1)
    rows = []
    for kind in ("move", "add"):
        times = []
        for i in range(samples + 1):
            v = int(rng.integers(base.n))
            if kind == "move":
                e = edits.move_point(base, v, base.points[v] + [step, 0.0])
            else:
                e = edits.add_point(base, base.points[v] + [0.5 * step, 0.5 * step])
            t = _one(e)
            if i:  # the first warms up caches
                times.append(t)
        med = np.median(np.array(times), axis=0) * 1e3
        rows.append(
            {
                "points": n,
                "edit": kind,
                "complex_ms": float(med[0]),
                "pack_ms": float(med[1]),
                "structure_ms": float(med[2]),
                "total_ms": float(med.sum()),
                "target_ms": TARGET_MS,
            }
        )
    return rows


def format_edit(rows: list[dict]) -> list[str]:
    lines = [
        "edit (viewer editor: complex + pack + structure per edit, median)",
        f"  {'points':>7} {'edit':>5} {'complex ms':>11} {'pack ms':>8} {'structure ms':>13} "
        f"{'total ms':>9} {'target':>7}",
    ]
    for r in rows:
        lines.append(
            f"  {r['points']:>7} {r['edit']:>5} {r['complex_ms']:>11.1f} {r['pack_ms']:>8.1f} "
            f"{r['structure_ms']:>13.1f} {r['total_ms']:>9.1f} {r['target_ms']:>7.0f}"
        )
    return lines
