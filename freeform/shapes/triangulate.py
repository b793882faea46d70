"""Complexes from regions and from points.

The triangulation is Shewchuk's Triangle (the ``triangle`` package): a constrained Delaunay
triangulation of the outline points, the centrepieces' outlines and the inside points, with
every ring's edges as segments. Triangle removes the triangles outside the outer ring itself
(it eats inward from the convex hull up to the segments), and the inside of each centrepiece's
outline (a hole marker at its centre), which the centrepiece's own faces then fill. With ``p``
and no quality flag Triangle adds a point only where two segments cross; that is refused here
as an error (outlines too close together).

Holes. A triangulation with holes is not a disk, and a Euclidean packing of an annulus only
closes up if its holonomy around the hole is the identity. Instead, holes are *filled*: their
outline points are segments (so their edges follow the hole), a few points far apart are
placed inside them (:func:`~freeform.shapes.fill.hole_points`: large circles that hold the
hole's ring of circles in place), and the hole's circles and its ring are left out of the
keep mask (:mod:`.design`). So the complex is always a disk.
"""

from __future__ import annotations

import numpy as np
import shapely
import triangle
from shapely.geometry import Point, Polygon

from freeform.engine.complex.points import check_points, delaunay_complex
from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import ComplexError
from freeform.engine.records import frozen
from freeform.shapes.centres import Centre, Construction, construct
from freeform.shapes.fill import (
    SpacingField,
    hole_points,
    inner_row,
    inside_points,
    outline_points,
)
from freeform.shapes.region import Region, RegionError, inradius


def _ring_segments(start: int, n: int) -> np.ndarray:
    i = np.arange(n)
    return np.stack([start + i, start + (i + 1) % n], 1)


def place_centres(
    region: Region | None, centres, field: SpacingField, source: str
) -> list[Construction]:
    """The constructions of the requested centres, checked to lie well inside and apart."""
    out: list[Construction] = []
    poly = None if region is None else region.polygon
    for c in centres:
        s = float(field(np.array([[c.x, c.y]]))[0])
        k = construct(c, s)
        where = f"{source}: --centre {c}" if source else f"--centre {c}"
        if poly is not None:
            if not poly.contains(Point(c.x, c.y)):
                inside_hole = region.filled.contains(Point(c.x, c.y))
                raise RegionError(
                    f"{where}: the point lies {'in a hole of' if inside_hole else 'outside'} "
                    "the region"
                )
            clear = k.reach + 2.0 * s  # the ring, one more ring and the boundary ring
            room = poly.boundary.distance(Point(c.x, c.y))
            if room < clear:
                raise RegionError(
                    f"{where}: too close to the region's edge: a {c.order}-fold rosette needs "
                    f"{clear:.3g} of room around its centre at this spacing, there is {room:.3g}"
                )
        for o in out:
            d = np.hypot(o.centre.x - c.x, o.centre.y - c.y)
            if d < o.reach + k.reach + 1.5 * s:
                raise RegionError(f"{where}: overlaps --centre {o.centre} (centres {d:.3g} apart)")
        out.append(k)
    return out


def constrained_complex(
    fixed_rings: list[np.ndarray],
    loose: np.ndarray,
    constructions: list[Construction],
    source: str,
    hull: bool = False,
    chains: np.ndarray | None = None,
) -> Complex:
    """Triangulate: ``fixed_rings`` (closed point rings whose edges are segments; the first is
    the outer boundary unless ``hull``), ``loose`` points, and the centrepieces.

    ``hull``: the outer boundary is the convex hull of all points (Triangle's ``c``).
    ``chains``: (k, 2, 2) more segments, each between two of the points given (a symmetric
    design's mirrors, :mod:`.symmetric`).
    """
    data, outline_ids = _triangle_input(fixed_rings, loose, constructions)
    if chains is not None and len(chains):
        data["segments"] = np.concatenate([data["segments"], _segment_ids(data, chains)])
    v = data["vertices"]
    faces = _triangulate(data, hull, source)
    v, f, bowties = _with_centrepieces(v, faces, constructions, outline_ids)
    used = np.zeros(len(v), bool)
    used[f.ravel()] = True
    if not used.all():
        p = v[np.argmin(used)]
        raise RegionError(f"{source}: point ({p[0]:.6g}, {p[1]:.6g}) lies in no triangle")
    new = _z_order(v)
    f = new[f]
    f = f[np.argsort(_z_key(v[np.argsort(new)][f].mean(axis=1), v), kind="stable")]
    v = v[np.argsort(new)]
    gad = Gadgets(  # centrepieces are made of bowties (paper §5)
        square=frozen(np.zeros(0, np.int64)),
        bowtie=frozen(new[np.asarray(bowties, np.int64).reshape(-1, 2)]),
    )
    try:
        return make_complex(f, v, gadgets=gad, source=source)
    except ComplexError as e:
        raise RegionError(str(e)) from None


def _triangle_input(
    fixed_rings: list[np.ndarray], loose: np.ndarray, constructions: list[Construction]
) -> tuple[dict, list[np.ndarray]]:
    """Triangle's input: the rings' points and segments, then each centrepiece's outline (its
    inside a hole), then the loose points; and the vertex ids of each centrepiece's outline."""
    verts, segs = [], []
    n = 0
    for ring in fixed_rings:
        verts.append(ring)
        segs.append(_ring_segments(n, len(ring)))
        n += len(ring)
    outline_ids = []
    for k in constructions:
        verts.append(k.points[k.outline])
        segs.append(_ring_segments(n, len(k.outline)))
        outline_ids.append(n + np.arange(len(k.outline)))
        n += len(k.outline)
    verts.append(np.asarray(loose, float).reshape(-1, 2))
    data = {"vertices": np.concatenate(verts)}
    if segs:
        data["segments"] = np.concatenate(segs).astype(np.int32)
    if constructions:
        data["holes"] = np.array([k.points[0] for k in constructions])
    return data, outline_ids


def _segment_ids(data: dict, chains: np.ndarray) -> np.ndarray:
    """(k, 2) int32: the input vertices at the ends of segments given by their points."""
    from scipy.spatial import cKDTree

    v = data["vertices"]
    size = float(np.abs(v).max()) or 1.0
    d, idx = cKDTree(v).query(np.asarray(chains, np.float64).reshape(-1, 2))
    if (d > 1e-12 * size).any():
        raise ComplexError("a segment's end is none of the points triangulated")
    return idx.reshape(-1, 2).astype(np.int32)


def _triangulate(data: dict, hull: bool, source: str) -> np.ndarray:
    """Triangle's constrained Delaunay triangulation: (F, 3) int64 faces on the input vertices;
    refused where Triangle adds a vertex (outlines that cross or touch)."""
    v = data["vertices"]
    flags = "pQ" + ("c" if hull else "") if "segments" in data else "Q"
    try:
        tri = triangle.triangulate(data, flags)
    except Exception as e:  # Triangle reports a crash in its input as a generic error
        raise RegionError(f"{source}: the triangulation failed ({e})") from None
    tv = np.asarray(tri.get("vertices", np.zeros((0, 2))))
    if len(tv) != len(v):
        extra = tv[len(v)] if len(tv) > len(v) else v[0]
        raise RegionError(
            f"{source}: outlines cross or touch near ({extra[0]:.6g}, {extra[1]:.6g}); "
            "use a smaller spacing or move the centrepiece"
        )
    return np.asarray(tri.get("triangles", np.zeros((0, 3))), np.int64)


def _with_centrepieces(
    v: np.ndarray, faces: np.ndarray, constructions: list[Construction], outline_ids
) -> tuple[np.ndarray, np.ndarray, list]:
    """Each centrepiece's own faces set into its hole: its inner points appended to ``v``, its
    outline on the triangulation's vertices. Returns (vertices, faces, bowtie edges)."""
    all_faces, bowties = [faces], []
    total = len(v)
    for k, ids in zip(constructions, outline_ids, strict=True):
        local = np.full(len(k.points), -1, np.int64)
        local[k.outline] = ids
        inner = np.flatnonzero(local < 0)
        local[inner] = total + np.arange(len(inner))
        total += len(inner)
        v = np.concatenate([v, k.points[inner]])
        all_faces.append(local[k.faces])
        bowties += local[k.bowties].tolist()
    return v, np.concatenate(all_faces), bowties


def region_complex(
    region: Region,
    field: SpacingField,
    centres: list[Centre] = (),
    seed: int = 1,
    source: str = "",
) -> Complex:
    """A disk complex that fills the region (holes filled in, see the module docstring)."""
    source = source or region.source or "region"
    _check_room(region, field, source)
    cons = place_centres(region, centres, field, source)
    rings = [outline_points(r, field) for r in region.rings]
    excl = _exclusion(cons, field)
    for r in rings:
        if excl is not None and shapely.contains_xy(excl, r[:, 0], r[:, 1]).any():
            raise RegionError(f"{source}: a centrepiece reaches the region's outline")
    rng = np.random.default_rng(seed)
    # a row of points just inside every outline (the outer ring's and each hole's: a hole
    # ring is clockwise, so the region lies to its left as well)
    row = np.concatenate([inner_row(r, region, field, excl) for r in rings])
    fixed = np.concatenate(rings + [row] + [k.points[k.outline] for k in cons])
    holes = [Polygon(h) for h in region.holes]
    fine = shapely.union_all([g for g in [excl, *holes] if g is not None]) if holes else excl
    loose = inside_points(region, field, fixed, rng, exclude=fine)
    in_holes = [hole_points(h, rng) for h in region.holes]  # a few large circles each
    return constrained_complex(rings, np.concatenate([row, loose, *in_holes]), cons, source)


def _z_key(p: np.ndarray, frame: np.ndarray, bits: int = 16) -> np.ndarray:
    """Z-order (Morton) key of points p in the bounding box of ``frame``, (n,) uint64."""
    lo, size = frame.min(axis=0), max(np.ptp(frame, axis=0).max(), 1e-300)
    q = np.clip(((p - lo) / size * (1 << bits)).astype(np.uint64), 0, (1 << bits) - 1)
    key = np.zeros(len(p), np.uint64)
    for b in range(bits):
        for axis in range(2):
            key |= ((q[:, axis] >> np.uint64(b)) & np.uint64(1)) << np.uint64(2 * b + axis)
    return key


def _z_order(v: np.ndarray) -> np.ndarray:
    """new[old]: vertex numbers along the Z curve, so that neighbours in the plane are
    neighbours in memory (as the generators number theirs; every later pass gathers faster)."""
    order = np.argsort(_z_key(v, v), kind="stable")
    new = np.empty(len(v), np.int64)
    new[order] = np.arange(len(v))
    return new


#: A rosette needs a vertex two rings from the boundary whose circle stays inside: the widest
#: place inside the region must be at least this many spacings from the outline.
MIN_ROOM = 2.0


def _check_room(region: Region, field: SpacingField, source: str) -> None:
    r = inradius(region)
    s = float(field(np.array(region.polygon.representative_point().coords))[0])
    if r < MIN_ROOM * s:
        raise RegionError(
            f"{source}: the region is too small for one rosette at spacing {s:.3g}: its widest "
            f"place is {2 * r:.3g} across, it needs about {2 * MIN_ROOM * s:.3g}; use a smaller "
            "--spacing or more --points"
        )


def _exclusion(cons: list[Construction], field: SpacingField):
    """Where no sample point may go: each centrepiece's outline, grown by half a spacing."""
    if not cons:
        return None
    polys = []
    for k in cons:
        s = float(field(k.points[:1])[0])
        polys.append(Polygon(k.points[k.outline]).buffer(0.6 * s))
    return shapely.union_all(polys)


def points_complex(points, centres: list[Centre] = (), source: str = "points") -> Complex:
    """Delaunay triangulation of the user's points (n, 2); centrepieces replace the points
    around them. Duplicate points and points all on one line are refused."""
    p = check_points(points, source)
    if not centres:
        return delaunay_complex(p, source)
    # spacing: the median nearest-neighbour distance of the user's points
    from scipy.spatial import cKDTree

    d, _ = cKDTree(p).query(p, k=2)
    field = SpacingField(float(np.median(d[:, 1])))
    hull = shapely.convex_hull(shapely.multipoints(p))
    region = Region(np.asarray(hull.exterior.coords)[:-1], (), source)
    cons = place_centres(region, centres, field, source)
    excl = _exclusion(cons, field)
    keep = ~shapely.contains_xy(excl, p[:, 0], p[:, 1])
    return constrained_complex([], p[keep], cons, source, hull=True)
