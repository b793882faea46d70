"""`freeform bench` section ``pack``: circle packing and layout time and the worst angle-sum
and tangency errors for blue-noise Delaunay complexes of 1k, 10k and 100k points with Newton,
and Collins–Stephenson at 1k and 3k (the reference, paper §4.2). The large packings (300k, 1M:
:mod:`freeform.bench.scale`) join these rows."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

#: (points, solver) measured; --quick: a 300-point complex with each solver
CASES = (
    (1000, "newton"),
    (10_000, "newton"),
    (100_000, "newton"),
    (1000, "cs"),
    (3000, "cs"),
    (3000, "newton"),
)
QUICK_CASES = ((300, "newton"), (300, "cs"))


def best_time(fn: Callable, repeat: int = 1) -> tuple[float, object]:
    """The least wall time of ``repeat`` calls of ``fn`` and its last result."""
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def bench_pack(quick: bool = False) -> list[dict]:
    """Rows: points, solver, seconds (best of 3 up to 3k points), angle and tangency errors,
    iterations."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.packing.plane import pack

    rows = []
    for n, solver in QUICK_CASES if quick else CASES:
        cx = delaunay(n, seed=1)
        secs, pk = best_time(lambda cx=cx, s=solver: pack(cx, s), repeat=1 if n > 3000 else 3)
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


def format_pack(rows: list[dict]) -> list[str]:
    """The table, and how much faster Newton is at 3k points where both ran."""
    lines = [
        "circle packing (Delaunay, blue noise)",
        f"  {'points':>8} {'solver':>7} {'seconds':>9} {'iters':>6} {'angle err':>10} "
        f"{'tangency':>10}",
    ]
    for r in rows:
        lines.append(
            f"  {r['points']:>8} {r['solver']:>7} {r['seconds']:>9.3f} "
            f"{r['iterations']:>6} {r['angle_error']:>10.1e} {r['tangency_error']:>10.1e}"
        )
    by = {(r["points"], r["solver"]): r["seconds"] for r in rows}
    if (3000, "cs") in by and (3000, "newton") in by:
        lines.append(
            f"  Newton vs Collins–Stephenson at 3k: {by[3000, 'cs'] / by[3000, 'newton']:.0f}×"
            " faster"
        )
    return lines
