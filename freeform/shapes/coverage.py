"""How much of a region a design covers, and the parts of it that hold no rosette.

The drawn design is the union of the faces its finish keeps (``engine.pattern.finish``: whole
rosettes and what they enclose; every face without a finish), at the design's own τ and θ.
Coverage is that union's area inside the region over the region's area.

A *lost part* is a piece of the region farther than :data:`REACH` spacings from every whole
rosette's circle, with at least :data:`LOST_SHARE` of the region's area: a neck or an arm too
narrow for a rosette at the spacing used. :func:`lost_warning` names the largest in one line,
with the spacing that would keep it (the room a region needs for one rosette, as
``shapes.triangulate`` checks it: its widest place MIN_ROOM spacings from the outline).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon

from freeform.engine.pattern.finish.rosettes import pare_to_rosettes
from freeform.shapes.fill import OUTLINE_STEP
from freeform.shapes.region import Region
from freeform.shapes.triangulate import MIN_ROOM

#: The spacings across a narrow part, beyond 2 · MIN_ROOM, that the advice asks for.
ACROSS_MARGIN = 0.5
#: A part of the region left empty counts as lost from this share of its area.
LOST_SHARE = 0.02
#: ... and when it lies this many spacings beyond every whole rosette's circle (the strip
#: whole rosettes leave along an outline is about one spacing wide).
REACH = 1.5


@dataclass(frozen=True)
class LostPart:
    """A piece of the region with no rosette: a point in it, its share of the region's area,
    and its widest place (twice the radius of the largest disk inside it)."""

    at: tuple[float, float]
    share: float
    width: float


def drawn_area(design, face_keep: np.ndarray | None = None):
    """The union (a shapely geometry) of the design's faces, or of those ``face_keep`` marks."""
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


def coverage(region: Region, drawn) -> float:
    """The share of the region's area the drawn geometry covers."""
    poly = region.polygon
    return float(shapely.intersection(poly, drawn).area / poly.area) if poly.area else 0.0


def design_spacing(design) -> float:
    """The spacing the design's complex was made at: its median edge over OUTLINE_STEP (blue
    noise at spacing s has Delaunay edges of median length about 1.3 s)."""
    cx = design.structure.complex
    e = cx.topology.edges
    v = cx.vertices if cx.vertices is not None else design.structure.packing.centers
    return float(np.median(np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1)) / OUTLINE_STEP)


def lost_parts(design, region: Region, spacing: float) -> list[LostPart]:
    """The pieces of the region farther than REACH spacings from every whole rosette's circle
    (the circles of ``pare_to_rosettes``), largest first, each at least LOST_SHARE of the area."""
    s = design.structure
    p = pare_to_rosettes(s)
    v = p.rosettes if not p.empty else np.flatnonzero(s.kept)
    c, r = s.packing.centers[v], s.packing.radii[v]
    disks = shapely.buffer(shapely.points(c), r + REACH * spacing, quad_segs=8)
    poly = region.polygon
    rest = shapely.difference(poly, shapely.union_all(disks))
    out = []
    for part in getattr(rest, "geoms", [rest]):
        if part.is_empty or part.area < LOST_SHARE * poly.area:
            continue
        at = part.representative_point()
        width = 2 * shapely.maximum_inscribed_circle(part, tolerance=0.05 * spacing).length
        out.append(LostPart((at.x, at.y), part.area / poly.area, float(width)))
    return sorted(out, key=lambda q: -q.share)


def lost_warning(design, region: Region, source: str = "") -> str | None:
    """One line naming the parts of the region that hold no rosette (None if there are none):
    the largest, where it is, its share of the area, and the spacing that would keep it."""
    s = design_spacing(design)
    parts = lost_parts(design, region, s)
    if not parts:
        return None
    big = parts[0]
    # a rosette needs its widest place MIN_ROOM spacings from the outline, and a strip of
    # boundary circles and one of rosettes across: measured on a thin arm, 3.2 spacings across
    # still lost part of it, 4.5 kept it
    keep = big.width / (2 * MIN_ROOM + ACROSS_MARGIN)
    more = ""
    if len(parts) > 1:
        total = sum(q.share for q in parts)
        n = len(parts) - 1
        more = f" and {n} more part{'s' if n > 1 else ''} ({total:.0%} in all)"
    if keep < s:
        advice = f"--spacing {float(f'{keep:.2g}'):g} would keep it"
    else:  # wide enough: the packing itself strays from the outline there
        advice = (
            "it is wide enough, but the packing does not reach it (parts beyond a narrow neck "
            "pack at another scale); a wider neck, or smaller --spacing, brings it closer"
        )
    where = f"{source}: " if source else ""
    return (
        f"{where}{big.share:.0%} of the region holds no rosette at spacing {s:.3g}: the part "
        f"near ({big.at[0]:.4g}, {big.at[1]:.4g}), {big.width:.3g} across{more}; {advice}"
    )
