"""`freeform bench`, section ``region``: designs of any shape.

For a five-pointed star region at about 1,000 and 10,000 points: the time to make the complex
(outline, blue noise, constrained triangulation), the boundary-angle packing (``shape``) and the
paper's packing (``formula``) of the same complex, and how far the shape packing's boundary is
from the outline (Hausdorff distance over the region's diameter).
"""

from __future__ import annotations

import time

import numpy as np


def _star() -> np.ndarray:
    ang = np.arange(10) * np.pi / 5 + np.pi / 2
    rad = np.where(np.arange(10) % 2 == 0, 1.0, 0.45)
    return np.stack([rad * np.cos(ang), rad * np.sin(ang)], 1)


def bench_region(quick: bool = False) -> list[dict]:
    """Rows {points, vertices, complex_s, shape_s, formula_s, hausdorff}."""
    import shapely
    from shapely.geometry import LineString

    from freeform.engine.packing.plane import pack
    from freeform.engine.packing.shape import pack_shape
    from freeform.shapes.fill import spacing_field
    from freeform.shapes.region import make_region
    from freeform.shapes.triangulate import region_complex

    reg = make_region([_star()], "star")
    rows = []
    for n in (300,) if quick else (1000, 10_000):
        t = time.perf_counter()
        cx = region_complex(reg, spacing_field(reg, points=n))
        t1 = time.perf_counter()
        pk = pack_shape(cx)
        t2 = time.perf_counter()
        pack(cx)
        t3 = time.perf_counter()
        b = cx.topology.boundary_cycle
        loop = np.vstack([pk.centers[b], pk.centers[b[:1]]])
        outline = LineString(np.vstack([reg.outer, reg.outer[:1]]))
        h = shapely.hausdorff_distance(LineString(loop), outline, densify=0.02)
        rows.append(
            {
                "points": n,
                "vertices": cx.n_vertices,
                "complex_s": t1 - t,
                "shape_s": t2 - t1,
                "formula_s": t3 - t2,
                "hausdorff": h / reg.diameter,
            }
        )
    return rows


def format_region(rows: list[dict]) -> list[str]:
    lines = [
        "",
        "regions (a five-pointed star): complex, shape and formula packings, outline kept",
        f"  {'points':>8} {'vertices':>9} {'complex s':>10} {'shape s':>8} {'formula s':>10} "
        f"{'Hausdorff':>10}",
    ]
    for r in rows:
        lines.append(
            f"  {r['points']:>8} {r['vertices']:>9} {r['complex_s']:>10.3f} {r['shape_s']:>8.3f} "
            f"{r['formula_s']:>10.3f} {r['hausdorff']:>9.2%}"
        )
    return lines
