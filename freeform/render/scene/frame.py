"""``--finish frame``: the design clipped to a rectangle, a circle or a region, bordered by a band.

The frame is fixed per structure (computed at the default τ and θ, like ℓ), so a live τ/θ
animation moves the pattern under a still frame. Its outline is the largest rectangle (the
design's bounding box shrunk about its centre) or circle (shapely's maximum inscribed circle)
inside the union of the design's faces, pulled in by ``INSET`` ℓ so that a moving τ does not
expose its edge.

A region frame (``--frame FILE.svg|FILE.json``, read as ``--region`` reads it, or by default
the region a ``--complex region`` design was made for: ``Complex.region``) may have holes, and
every hole's outline is a ring of the border too, so no strand shows inside a hole. The
design's own region is used where it lies (the design lives in its coordinates): the frame
follows its outline and every hole, each straight stretch of a ring moved into the region by
as much as the pattern stops short of it (:func:`_offset`), so that the band lies inside the
region and the pattern runs into it all along. A region file is used where it lies too when
the design was made from a region (draw the frame on the same canvas); for any other design it
is scaled about its centroid, moved to the faces' centre, to the largest copy inside the faces
(as the rectangle is).

It is drawn as two layers over the pattern, so that the strands *run into* the border rather
than stop at a cut (a cut would need new points every frame):

1. a mask: the plane outside the frame's centre line, in the background colour (faces: four
   rectangles around a rectangular frame, a ring of quads around a circle; for a region the
   constrained triangulation of a large box less the frame, holes included);
2. the border: one closed band along the outline, ``BORDER`` times the band half-width each
   side (its fill and outline in the look's colours), which covers the strands' ends.

Both layers carry their own point table, which no frame changes.
"""

from __future__ import annotations

import numpy as np

#: how far inside the faces' union the frame's outer edge stays (in ℓ)
INSET = 1.0
#: the border band's half-width, in units of the look's band (or line) half-width
BORDER = 2.5
#: vertices of a circular frame
CIRCLE_SIDES = 192


def frame_polygon(structure, kind: str, ell: float, pad: float):
    """The region inside the frame's centre line (a shapely Polygon, or MultiPolygon where a
    region frame splits), for ``kind`` 'auto', 'rect', 'circle' or a region file's name;
    ``pad``: the border's half-width (world), kept inside the faces (and the region) too."""
    union = _faces_inside(structure, ell, pad)
    own = getattr(structure.complex, "region", None)
    if kind == "auto":
        kind = "region" if own is not None else "rect"
    if kind == "circle":
        return _circle_frame(union, ell)
    if kind == "rect":
        return _rect_frame(union)
    return _region_frame(kind, own, union, ell, pad, structure)


def _too_small():
    from freeform.engine.errors import ParameterError

    return ParameterError(
        "--finish frame: the design is too small for a frame inside its faces (use "
        "--finish rosettes or a larger complex)"
    )


def _faces_inside(structure, ell: float, pad: float, holes: bool = True):
    """The union of the design's faces at the default τ and θ, pulled in by ``INSET`` ℓ and
    the border's half-width ``pad``: where the frame's centre line may run. Without ``holes``
    the faces that are a region's holes' empty middles (``hole_faces``) are left out: where
    the pattern itself reaches."""
    import shapely
    from shapely.geometry import Polygon

    from freeform.engine.params import Params
    from freeform.engine.pattern.finish.rosettes import hole_faces
    from freeform.engine.pattern.motifs import evaluate as evaluate_motifs

    geo = evaluate_motifs(structure.motifs, Params().tau, Params().theta, structure.cache)
    st = structure.strands
    z = geo.points
    polys = []
    skip = set() if holes else set(hole_faces(structure).tolist())
    for g in range(st.n_faces):
        if g in skip:
            continue
        q = z[st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]]
        if len(q) >= 3:
            polys.append(Polygon(np.c_[q.real, q.imag]).buffer(0))
    union = shapely.unary_union(polys).buffer(1e-9 * ell).buffer(-(INSET * ell + pad))
    if union.is_empty or union.area <= 0:
        raise _too_small()
    return union


def _reach(structure) -> float:
    """How far in from a region's outline its pattern may stop and the frame still follow the
    outline: the median radius of the drawn rosettes' circles (the boundary circles sit on the
    outline, and the fringe reaches τ of the way across them)."""
    r = structure.packing.radii[structure.kept]
    return float(np.median(r)) if len(r) else 0.0


def _region_frame(kind: str, own, union, ell: float, pad: float, structure):
    """A region frame: the design's own region (``kind`` 'region') or a region file's. Where
    the design was made from a region the frame follows the region's rings (:func:`_offset`);
    otherwise the file's region is fitted into the faces, as the rectangle is, and cut to
    them."""
    import shapely
    from shapely.geometry import Polygon

    if kind == "region":
        rings = [np.asarray(r, np.float64) for r in own]
    else:
        reg = _region_file(kind)
        rings = [np.asarray(r) for r in reg.rings]
    if own is not None:
        pattern = _faces_inside(structure, ell, pad, holes=False)
        shape = _offset(rings, union, pattern, ell, pad, structure)
    else:
        shape = _fitted(Polygon(rings[0], rings[1:]), union)
        shape = shape.buffer(-pad).intersection(union)
    shape = shapely.unary_union(
        [g for g in getattr(shape, "geoms", [shape]) if isinstance(g, Polygon) and g.area > 0]
    )
    if shape.is_empty or shape.area <= 0:
        raise _too_small()
    return shapely.simplify(shape, 1e-3 * ell)


#: The share of a ring's length along which the pattern may stop short of the border band
#: (a region's part that holds no rosette, or a corner the packing rounds off).
REACH_QUANTILE = 0.97
#: The parts of a ring that count for its shift: where a disk of this many circles' radii
#: (:func:`_reach`) fits against it.
WIDE_PART = 2.0
#: The farthest a ring's stretch moves in, in circles' radii: the whole-rosette edge of a design
#: with one layer stops between about 0.6 and 2.1 radii short of its outline, stretch by stretch
#: (measured on a crescent and a hexagram), one made with more layers farther, and its frame
#: stays at its faces.
FARTHEST = 2.5


def _offset(rings, union, pattern, ell: float, pad: float, structure):
    """The frame of a region design: the outer ring moved inward, each hole's ring outward, by
    the distance at which the border band (half-width ``pad``) meets the pattern along the
    stretch of that ring where the pattern stops farthest short (:func:`_ring_shift`): one
    distance for the whole ring, so the band keeps its inset all round, and a straight edge of
    the region stays a straight edge of the band even where the pattern along it stops farther
    short than along the rest. Then cut to all the faces (``union``, holes' middles too) grown
    back by ``pad``: a part with no pattern keeps its band at the pattern's edge."""
    import shapely
    from shapely.geometry import Polygon

    r = _reach(structure)
    reach = pattern.buffer(pad)  # the faces pulled in by INSET ℓ only
    # where a disk of WIDE_PART circles' radii fits against the outline: the tips of horns
    # and sharp points, which hold no rosette, do not pull the whole ring in
    wide = Polygon(rings[0], rings[1:]).buffer(-WIDE_PART * r).buffer(WIDE_PART * r)

    def shift(ring) -> float:
        return _ring_shift(np.asarray(ring, np.float64), reach, wide, r, ell, pad)

    sharp = dict(join_style="mitre", mitre_limit=4.0)  # corners stay corners
    shape = Polygon(rings[0]).buffer(-shift(rings[0]), **sharp)
    holes = [Polygon(h).buffer(shift(h), **sharp) for h in rings[1:]]
    if holes:
        shape = shape.difference(shapely.union_all(holes))
    return shape.intersection(union.buffer(2 * pad))


#: A ring's corner, where one of its straight stretches ends: it turns by more than this (rad).
CORNER = np.radians(20.0)


def _ring_shift(ring, reach, wide, r: float, ell: float, pad: float) -> float:
    """How far a ring (n, 2) moves: the most that any of its stretches between corners
    (:data:`CORNER`; a smooth ring is one stretch) asks. The pattern's faces (``reach``) stop
    short of the ring by g at each point, and along a stretch the band's centre line goes to
    max(pad, quantile(g) − pad + ℓ/4), so that the band lies inside the region and covers the
    pattern's edge along all but 1 − REACH_QUANTILE of it, counting only the ring's wide parts
    (WIDE_PART) where it has them; no farther than FARTHEST radii (a design that stops well
    short of its outline, made with more layers, keeps its frame at its faces as before). A
    quantile over the whole ring instead lets one stretch whose pattern stops farther short
    than the rest fall below it, and the band there follows the pattern's ragged edge."""
    import shapely

    seg = np.roll(ring, -1, axis=0) - ring
    length = np.hypot(seg[:, 0], seg[:, 1])
    start = np.concatenate([[0.0], np.cumsum(length)[:-1]])
    total = float(length.sum())
    n = max(64, int(total / (0.25 * ell)))
    at = np.linspace(0.0, total, n, endpoint=False)
    edge = np.clip(np.searchsorted(start, at, side="right") - 1, 0, len(ring) - 1)
    f = ((at - start[edge]) / np.maximum(length[edge], 1e-300))[:, None]
    q = shapely.points(ring[edge] + f * seg[edge])
    g = shapely.distance(reach, q)
    on = shapely.distance(wide, q) < 0.05 * r
    stretch = _stretches(seg)[edge]
    # a stretch with too few wide points (the tip of a horn) does not count; a ring without
    # any counts all its points
    gaps = [g[(stretch == k) & on] for k in np.unique(stretch)]
    gaps = [x for x in gaps if len(x) >= 8] or [g[on] if on.sum() >= 8 else g]
    gap = max(float(np.quantile(x, REACH_QUANTILE)) for x in gaps)
    return max(pad, min(gap - pad + 0.25 * ell, FARTHEST * r))


def _stretches(seg: np.ndarray) -> np.ndarray:
    """(n,) which straight stretch of its ring each edge (vectors (n, 2)) belongs to: a new one
    starts after every corner (a turn over CORNER)."""
    prev = np.roll(seg, 1, axis=0)
    turn = np.abs(
        np.arctan2(
            prev[:, 0] * seg[:, 1] - prev[:, 1] * seg[:, 0],
            prev[:, 0] * seg[:, 0] + prev[:, 1] * seg[:, 1],
        )
    )
    corner = turn > CORNER
    if not corner.any():
        return np.zeros(len(seg), np.int64)
    first = int(np.flatnonzero(corner)[0])
    ids = np.cumsum(np.roll(corner, -first))  # counted from the first corner on
    return np.roll(ids, first)


def _circle_frame(union, ell: float):
    """The largest circle inside ``union`` (shapely's maximum inscribed circle) as a polygon of
    ``CIRCLE_SIDES`` vertices."""
    import shapely
    from shapely.geometry import Polygon

    line = shapely.maximum_inscribed_circle(union, tolerance=0.01 * ell)
    (cx, cy), (px, py) = np.asarray(line.coords)
    r = float(np.hypot(px - cx, py - cy))
    t = 2 * np.pi * np.arange(CIRCLE_SIDES) / CIRCLE_SIDES
    c = complex(cx, cy) + r * np.exp(1j * t)
    return Polygon(np.c_[c.real, c.imag])


def _rect_frame(union):
    """The largest copy of ``union``'s bounding box, shrunk about its centre (bisection on the
    scale), that ``union`` contains."""
    from shapely.geometry import Polygon, box

    x0, y0, x1, y1 = union.bounds
    c = union.representative_point() if not union.contains(union.centroid) else union.centroid
    cx, cy = c.x, c.y
    lo, hi = 0.0, 1.0  # the box (x0..x1, y0..y1) shrunk about (cx, cy) by s: the largest inside
    for _ in range(40):
        s = 0.5 * (lo + hi)
        b = box(cx + s * (x0 - cx), cy + s * (y0 - cy), cx + s * (x1 - cx), cy + s * (y1 - cy))
        lo, hi = (s, hi) if union.contains(b) else (lo, s)
    bx0, by0 = cx + lo * (x0 - cx), cy + lo * (y0 - cy)
    bx1, by1 = cx + lo * (x1 - cx), cy + lo * (y1 - cy)
    return Polygon([(bx0, by0), (bx1, by0), (bx1, by1), (bx0, by1)])


def _region_file(path: str):
    """``--frame FILE``: the region in it (``freeform.shapes.region``; its errors name the
    file)."""
    from freeform.shapes.region import read_region

    return read_region(path)


def _fitted(shape, inside):
    """``shape`` moved to the centre of ``inside`` and scaled about there to the largest copy
    that ``inside`` contains (bisection on the scale)."""
    from shapely import affinity

    c = inside.centroid if inside.contains(inside.centroid) else inside.representative_point()
    s0 = shape.centroid
    moved = affinity.translate(shape, c.x - s0.x, c.y - s0.y)
    x0, y0, x1, y1 = shape.bounds
    X0, Y0, X1, Y1 = inside.bounds
    lo, hi = 0.0, 2.0 * max(X1 - X0, Y1 - Y0) / max(x1 - x0, y1 - y0)
    for _ in range(40):
        k = 0.5 * (lo + hi)
        lo, hi = (k, hi) if inside.contains(affinity.scale(moved, k, k, origin=c)) else (lo, k)
    return affinity.scale(moved, lo, lo, origin=c)


def frame_rings(poly) -> list[np.ndarray]:
    """The rings of the frame's centre line as (n,) complex arrays: each polygon's exterior
    counter-clockwise, then its holes clockwise (world, y up)."""
    from shapely.geometry.polygon import orient

    out = []
    for g in getattr(poly, "geoms", [poly]):
        g = orient(g, 1.0)
        for ring in (g.exterior, *g.interiors):
            xy = np.asarray(ring.coords)[:-1]
            out.append(xy[:, 0] + 1j * xy[:, 1])
    return out


def frame_outline(structure, kind: str, ell: float, pad: float) -> np.ndarray:
    """(n,) complex: the frame's centre line, counter-clockwise (world), for ``kind`` 'rect' or
    'circle' (one ring); ``pad``: the border's half-width (world), kept inside the faces too."""
    return frame_rings(frame_polygon(structure, kind, ell, pad))[0]


def region_mask_faces(poly, far: float):
    """(points, ptr, ids): triangles covering a box ``far`` beyond ``poly``'s bounds, less
    ``poly`` (its holes covered too): the constrained Delaunay triangulation of the difference."""
    import shapely
    from shapely.geometry import box

    x0, y0, x1, y1 = poly.bounds
    rest = box(x0 - far, y0 - far, x1 + far, y1 + far).difference(poly)
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(rest))
    xy = np.concatenate([np.asarray(t.exterior.coords)[:3] for t in tris])
    pts = xy[:, 0] + 1j * xy[:, 1]
    a, b, c = pts[0::3], pts[1::3], pts[2::3]
    ccw = ((b - a) * np.conj(c - a)).imag < 0  # Im(conj(b-a)(c-a)) > 0: counter-clockwise
    ids = np.arange(len(pts)).reshape(-1, 3)
    ids[~ccw] = ids[~ccw][:, ::-1]
    return pts, np.arange(0, len(pts) + 1, 3), ids.ravel().astype(np.int64)


def mask_faces(outline: np.ndarray, far: float):
    """(points, ptr, ids): convex quads covering the plane from the outline out to ``far``
    beyond it (one quad per outline edge, between the edge and its copy pushed out)."""
    n = len(outline)
    c = outline.mean()
    out = c + (outline - c) * (1.0 + far / np.abs(outline - c).min())
    pts = np.concatenate([outline, out])
    ids = []
    for i in range(n):
        j = (i + 1) % n
        ids += [i, j, n + j, n + i]  # counter-clockwise: the outline runs ccw, out beyond it
    return pts, np.arange(0, 4 * n + 1, 4), np.asarray(ids, np.int64)


def frame_shape(structure, style):
    """The region inside the frame's centre line (:func:`frame_polygon`) for a structure's
    resolved style, kept on ``structure.derived``: what the frame layers outline and the cut
    mode's pattern is clipped to."""
    look, stroke, ell = style.look, style.stroke, style.ell

    def make():
        pad = BORDER * stroke.half_width
        return frame_polygon(structure, look.frame, ell, pad)

    return structure.derived.get(("frame", "polygon", look.frame, float(stroke.half_width)), make)


def frame_layers(structure, style) -> tuple:
    """The mask and border ``PatternLayer``s of a framed drawing and the frame's outline (see
    the module docstring), for a structure's ``render.style.resolved.ResolvedStyle``: the
    border's widths and colours are its stroke's, the mask its background."""
    from dataclasses import replace

    from freeform.render.plane.layer import PatternLayer
    from freeform.render.plane.runs import StrandNet, build_runs
    from freeform.render.scene.faces import FaceFill

    look, stroke = style.look, style.stroke
    poly = frame_shape(structure, style)
    rings = frame_rings(poly)
    outline = np.concatenate(rings)
    x = np.abs(outline - outline.mean()).max()
    if len(rings) == 1 and look.frame in ("rect", "circle"):
        pts, ptr, ids = mask_faces(rings[0], 4.0 * x)
    else:
        pts, ptr, ids = region_mask_faces(poly, 4.0 * x)
    bg = np.asarray(style.background_rgba, np.float64)
    mask = PatternLayer(
        StrandNet([0], [], [], np.zeros((0, 2)), np.zeros((0, 2)), []),
        build_runs(StrandNet([0], [], [], np.zeros((0, 2)), np.zeros((0, 2)), [])),
        pts,
        None,
        FaceFill(ptr, ids, np.tile(bg, (len(ptr) - 1, 1))),
    )
    n = len(outline)
    ptr_b = np.concatenate([[0], np.cumsum([len(r) for r in rings])])
    net = StrandNet(
        ptr_b, np.arange(n), [True] * len(rings), np.zeros((0, 2)), np.zeros((0, 2)), [False] * n
    )
    border_stroke = replace(
        stroke,
        half_width=BORDER * stroke.half_width,
        outline=min(stroke.outline, BORDER * stroke.half_width),
    )
    border = PatternLayer(net, build_runs(net), outline.astype(np.complex128), border_stroke)
    return mask, border, outline


__all__ = [
    "BORDER",
    "INSET",
    "frame_layers",
    "frame_outline",
    "frame_polygon",
    "frame_rings",
    "frame_shape",
    "mask_faces",
    "region_mask_faces",
]
