"""How much of a region a design covers, and the parts it leaves empty.

The drawn design is the union of the faces its finish keeps (``engine.pattern.finish``: whole
rosettes and what they enclose; every face without a finish), at the design's own τ and θ.
Coverage is that union's area inside the region over the region's area. A *lost part* is a
piece of the region, outside the drawing grown by a band's width, large enough to matter
(:data:`LOST_SHARE` of the area): it is where the region holds no rosette.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon

#: A part of the region left empty counts as lost from this share of its area.
LOST_SHARE = 0.02


@dataclass(frozen=True)
class LostPart:
    """A piece of the region with no rosette: where it is, its share of the region's area,
    and its widest place (twice the radius of the largest disk inside it)."""

    at: tuple[float, float]
    share: float
    width: float


def drawn_area(design, face_keep: np.ndarray | None = None):
    """The union (shapely geometry) of the design's faces, or of those ``face_keep`` marks."""
    st = design.structure.strands
    z = design.geometry.points[st.face_ids] + st.face_shift
    ptr = st.face_ptr
    keep = np.ones(st.n_faces, bool) if face_keep is None else np.asarray(face_keep, bool)
    polys = []
    for i in np.flatnonzero(keep):
        f = z[ptr[i] : ptr[i + 1]]
        if len(f) >= 3:
            polys.append(Polygon(np.stack([f.real, f.imag], 1)).buffer(0))
    return shapely.union_all(polys) if polys else Polygon()


def coverage(region, drawn) -> float:
    """The share of the region's area the drawn geometry covers."""
    poly = region.polygon
    return float(shapely.intersection(poly, drawn).area / poly.area) if poly.area else 0.0


def lost_parts(region, drawn, band: float) -> list[LostPart]:
    """The pieces of the region further than ``band`` from the drawing, largest first, each at
    least LOST_SHARE of the region's area."""
    poly = region.polygon
    rest = shapely.difference(poly, shapely.buffer(drawn, band))
    parts = list(getattr(rest, "geoms", [rest]))
    out = []
    for p in parts:
        if p.is_empty or p.area < LOST_SHARE * poly.area:
            continue
        c = p.representative_point()
        r = shapely.maximum_inscribed_circle(p, tolerance=max(band, 1e-9) * 0.1).length
        out.append(LostPart((float(c.x), float(c.y)), float(p.area / poly.area), 2 * float(r)))
    return sorted(out, key=lambda q: -q.share)
