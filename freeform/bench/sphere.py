"""`freeform bench`, packings beyond the plane: the maximal packing of 10k circles in the unit disk
(a blue-noise Delaunay complex) and the balanced packing of 10k circles on the sphere (the hull
of blue-noise points), with the accuracy each reached. ``quick``: 300 circles (smoke tests)."""

from __future__ import annotations

import time

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.sphere import sphere
from freeform.engine.packing.disk import pack_disk
from freeform.engine.packing.sphere import pack_sphere


def _timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def bench_sphere(quick: bool = False) -> list[dict]:
    """Rows: geometry, circles, generate and pack seconds, Newton steps, worst angle-sum and
    tangency errors (radians on the sphere; relative in the disk), balancing steps."""
    n = 300 if quick else 10_000
    rows = []
    gen, cx = _timed(lambda: delaunay(n, seed=1))
    secs, pk = _timed(lambda: pack_disk(cx))
    rows.append(
        {
            "geometry": "disk",
            "circles": cx.n_vertices,
            "generate_s": gen,
            "pack_s": secs,
            "iterations": pk.iterations,
            "angle_error": pk.angle_error,
            "tangency_error": pk.tangency_error,
            "balance_steps": 0,
        }
    )
    gen, sc = _timed(lambda: sphere(n, seed=1))
    secs, sp = _timed(lambda: pack_sphere(sc))
    rows.append(
        {
            "geometry": "sphere",
            "circles": sc.n_vertices,
            "generate_s": gen,
            "pack_s": secs,
            "iterations": sp.iterations,
            "angle_error": sp.angle_error,
            "tangency_error": sp.tangency_error,
            "balance_steps": sp.balance_steps,
        }
    )
    return rows


def format_sphere(rows: list[dict]) -> str:
    lines = [
        "",
        "packing beyond the plane",
        f"  {'geometry':>8} {'circles':>8} {'generate s':>10} {'pack s':>8} {'iters':>6} "
        f"{'balance':>7} {'angle err':>10} {'tangency':>10}",
    ]
    for r in rows:
        lines.append(
            f"  {r['geometry']:>8} {r['circles']:>8} {r['generate_s']:>10.3f} "
            f"{r['pack_s']:>8.3f} {r['iterations']:>6} {r['balance_steps']:>7} "
            f"{r['angle_error']:>10.1e} {r['tangency_error']:>10.1e}"
        )
    return "\n".join(lines)
