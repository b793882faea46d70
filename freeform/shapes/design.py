"""A region's complex, its packing and its keep mask, ready for the pipeline.

The packing is made here (``shape``: boundary angle sums from the drawing, engine.packing.shape;
``formula``: the paper's boundary radii) and fitted to the region by a similarity, so the design
lives in the region's coordinates. Then the keep mask leaves out every circle that is not
wholly inside the outer ring, and every vertex that is not drawn strictly inside the region: on
the outline, or on or inside a hole (holes are filled in the complex, see :mod:`.triangulate`).
A hole's ring of outline vertices is thus to the rosettes around it what the boundary ring is
at the outer edge: their circles are not drawn, and the rosettes next to them are whole, their
petals against those circles (a test of each circle against the hole's outline instead took
bites out of a hole's edge wherever the packing put a circle a little into it). The pipeline
takes both: ``build_structure(cx, packing=pk)``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import shapely

from freeform.engine.complex.triangulation import Complex
from freeform.engine.packing.layout import Packing
from freeform.engine.packing.shape import fit_similarity, pack_by_boundary
from freeform.engine.records import frozen
from freeform.engine.tolerances import GEOM_TOL
from freeform.shapes.region import Region


def pack_boundary(cx: Complex, boundary: str = "shape") -> Packing:
    """Pack by the boundary rule; ``formula`` packings of complexes with coordinates are also
    fitted to the drawing by a similarity (scale included)."""
    pk = pack_by_boundary(cx, boundary)
    if boundary == "shape" or cx.vertices is None:
        return pk
    z = pk.centers[:, 0] + 1j * pk.centers[:, 1]
    s, t = fit_similarity(z, cx.vertices[:, 0] + 1j * cx.vertices[:, 1])
    z = s * z + t
    return dataclasses.replace(
        pk,
        radii=frozen(pk.radii * abs(s)),
        centers=frozen(np.stack([z.real, z.imag], 1)),
    )


def circles_inside(region: Region, centers: np.ndarray, radii: np.ndarray) -> np.ndarray:
    """(V,) bool: the disk lies inside the region's outer ring (within GEOM_TOL·r): a hole is
    filled by circles of its own, whose faces count as outside for the finish."""
    inside = shapely.contains_xy(region.filled, centers[:, 0], centers[:, 1])
    room = region.boundary_distance(centers, outer_only=True)
    return inside & (room >= radii * (1 - GEOM_TOL))


def region_keep(cx: Complex, pk: Packing, region: Region) -> Complex:
    """The complex with its keep mask: circles wholly inside the region whose vertices were
    also drawn inside it (not the points that fill a hole), and any earlier mask."""
    keep = circles_inside(region, pk.centers, pk.radii)
    if cx.vertices is not None:
        v = cx.vertices
        keep &= shapely.contains_xy(region.polygon, v[:, 0], v[:, 1])
        # and not on a hole's outline (its points are interpolated: a rounding error may put
        # one a hair inside): clear of every outline by a hundredth of the circle
        gap = region.boundary_distance(v)
        keep &= gap > 0.01 * pk.radii
    if cx.keep is not None:
        keep &= cx.keep
    return dataclasses.replace(cx, keep=frozen(keep))
