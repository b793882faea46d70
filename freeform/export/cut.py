"""``--svg-mode cut``: the drawing as closed outlines for laser cutters and plotters.

A cutter or a plotter follows every stroke once; two strokes over each other burn or ink twice.
So the outlines are those of one planar set, each edge of it once:

- interlaced: the bands as they show (every strand's pieces, cut back ``gap`` beyond the over
  band at each crossing where it is under: ``export.vector.region_path`` between ``±w``) are
  united (shapely ``unary_union``); the union's boundary rings are the output. Its exterior
  rings are the outer edges of the band network, its interior rings the holes, which are the
  face regions (a face joins its neighbour through the gap at an under crossing: they are one
  piece of material). Each ring is closed, no two share an edge;
- lines and filled: the strands' centre lines, each strand one polyline (they meet only where
  they cross, at points), which are also the faces' edges.

Round joints' arcs are flattened to ``ARC_STEPS`` segments per quarter turn. Shapely (≥ 2) is a
dependency of the package for this mode only.
"""

from __future__ import annotations

import numpy as np

#: segments per quarter turn of a flattened arc
ARC_STEPS = 6


def _flatten(ops: list) -> list[list[complex]]:
    """Closed rings (lists of points) of a path of ops (``export.vector``), arcs flattened."""
    rings, cur = [], []
    for op in ops:
        kind = op[0]
        if kind == "M":
            if len(cur) >= 3:
                rings.append(cur)
            cur = [op[1]]
        elif kind == "L":
            cur.append(op[1])
        elif kind == "A":
            cur += _arc_points(cur[-1], op[3], op[1], op[2])
        elif kind == "Z":
            if len(cur) >= 3:
                rings.append(cur)
            cur = []
    if len(cur) >= 3:
        rings.append(cur)
    return rings


def _arc_points(p0: complex, p1: complex, r: float, sweep: int) -> list[complex]:
    """Points after p0 along the small circular arc of radius r to p1 (sweep 1: counter-
    clockwise), ending at p1."""
    chord = p1 - p0
    c = abs(chord)
    if c < 1e-15 or r <= 0:
        return [p1]
    h = np.sqrt(max(r * r - 0.25 * c * c, 0.0))
    mid = 0.5 * (p0 + p1)
    n = 1j * chord / c  # left of the chord
    centre = mid + (n * h if sweep == 1 else -n * h)
    a0, a1 = np.angle(p0 - centre), np.angle(p1 - centre)
    da = (a1 - a0) % (2 * np.pi) if sweep == 1 else -((a0 - a1) % (2 * np.pi))
    k = max(1, int(np.ceil(abs(da) / (np.pi / 2) * ARC_STEPS)))
    t = a0 + da * np.arange(1, k + 1) / k
    pts = list(centre + r * np.exp(1j * t))
    pts[-1] = p1
    return pts


def band_outlines(layer) -> list[np.ndarray]:
    """Closed rings ((n,) complex, world) outlining the union of an interlaced layer's visible
    bands: exteriors first (counter-clockwise), then the holes, the face regions (clockwise),
    so that the signed areas add up to the bands' area."""
    import shapely
    from shapely.geometry import Polygon
    from shapely.geometry.polygon import orient

    from freeform.export.vector import region_path, strand_pieces
    from freeform.render.plane.runs import split_bent

    st = layer.stroke
    w, h = st.half_width, st.half_width + st.gap
    runs = split_bent(layer.net, layer.runs, layer.points)
    polys = []
    for pc in strand_pieces(layer.net, runs, layer.points, w, st.miter_limit, layer.width_scale):
        rings = _flatten(region_path(pc, -w, w, h, half_width=w))
        if not rings:
            continue
        ring = [np.array(r) for r in rings]
        outer, holes = ring[0], ring[1:]
        p = Polygon(np.c_[outer.real, outer.imag], [np.c_[q.real, q.imag] for q in holes])
        if not p.is_valid:
            p = shapely.make_valid(p)
        polys.append(p)
    union = shapely.unary_union(polys)
    parts = getattr(union, "geoms", [union])
    ext, ints = [], []
    for g in parts:
        if g.geom_type != "Polygon" or g.is_empty:
            continue
        g = orient(g, 1.0)  # exteriors counter-clockwise, holes clockwise (world)
        ext.append(_ring(g.exterior))
        ints += [_ring(r) for r in g.interiors]
    return ext + ints


def _ring(r) -> np.ndarray:
    xy = np.asarray(r.coords)[:-1]
    return xy[:, 0] + 1j * xy[:, 1]


__all__ = ["ARC_STEPS", "band_outlines"]
