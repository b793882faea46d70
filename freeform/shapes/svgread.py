"""Rings of a region from an SVG file: every closed path, transforms applied, holes by fill rule.

svgelements parses the file (it applies every transform, viewBox and unit, and turns rect,
circle, ellipse, polygon and `use` into paths); curves are flattened here. Each element is
filled by its own ``fill-rule`` (nonzero by default, or evenodd): the closed subpaths' outlines
cut the plane into faces (shapely's polygonize), a face is filled when the winding number of a
point inside it is nonzero (or odd), and all elements' filled faces are united. One connected
piece with holes must remain.

Coordinates are the file's user units (its viewBox, as an editor shows them), whatever its
width and height in mm or px. SVG's y axis points down; the region is flipped (y → −y) so
that a design stands the way the drawing does; messages give points as the file has them (user
units, y down). Text is not outlined here: it must be converted to paths first.

Sizes are bounded before svgelements parses the file (:mod:`.svgscan`: elements and points,
``<use>`` copies counted) and while curves are flattened (the outline points limit), and the
geometry on the outlines is O(n log n): self-crossings and the winding of each face come from
shapely's STRtree, never from all pairs.
"""

from __future__ import annotations

import io

import numpy as np
import shapely
import svgelements as se
from shapely.geometry import LineString, MultiPolygon, Polygon
from shapely.ops import polygonize, unary_union

from freeform.engine.errors import cut
from freeform.engine.limits import check, limit, over
from freeform.shapes.errors import RegionError
from freeform.shapes.svgscan import check_svg_size

#: A curve is flattened into pieces no longer than this fraction of the drawing's size.
FLATTEN = 1.0 / 400
#: Points closer than this fraction of the drawing's size count as the same point.
SNAP = 1e-9
#: A subpath without Z whose end is this close to its start (a fraction of the drawing's size)
#: is closed: a hand-drawn outline rarely meets its start exactly.
CLOSE_GAP = 0.01
#: Coordinates (svgelements' pixels) beyond this are refused: areas and lengths of larger
#: ones overflow a float.
COORD_MAX = 1e100


def svg_rings(raw: bytes, name: str) -> list[np.ndarray]:
    """[outer ring, hole, ...] as (n, 2) arrays, y pointing up, of an SVG file's bytes; ``name``
    names the file in messages. Raises :class:`RegionError`."""
    check_svg_size(raw, name)
    try:
        svg = se.SVG.parse(io.BytesIO(raw))
    except Exception as e:  # svgelements raises many kinds on a broken file
        raise RegionError(
            f"{name}: not a readable SVG ({type(e).__name__}: {cut(str(e), 60)})"
        ) from None
    if not isinstance(svg, se.SVG):
        raise RegionError(f"{name}: not an SVG (no <svg> element at its root)")
    elements = list(svg.elements())
    for e in elements:
        if isinstance(e, se.Text):
            text = (getattr(e, "text", "") or "").strip()[:20]
            raise RegionError(
                f"{name}: the SVG has text {text!r}; convert text to paths first "
                "(Inkscape: Path > Object to Path)"
            )
    to_user = _user_units(svg)
    filled = unary_union(_pieces([e for e in elements if isinstance(e, se.Shape)], name, to_user))
    if filled.is_empty or filled.area <= 0:
        raise RegionError(f"{name}: the SVG's closed paths enclose zero area")
    if isinstance(filled, MultiPolygon):
        parts = sorted(filled.geoms, key=lambda g: -g.area)
        c = parts[1].representative_point()
        raise RegionError(
            f"{name}: the paths fill {len(parts)} separate pieces (another piece lies near "
            f"{_at(to_user, (c.x, c.y))}); one design needs one connected region"
        )
    if not isinstance(filled, Polygon):
        raise RegionError(f"{name}: the paths do not enclose a region")
    check("region_holes", len(filled.interiors), f"{name}: holes")
    # back from svgelements' pixels to the file's user units (its viewBox), then y up
    flip = np.array([1.0, -1.0])
    rings = [to_user(np.asarray(filled.exterior.coords)[:-1]) * flip]
    rings += [to_user(np.asarray(h.coords)[:-1]) * flip for h in filled.interiors]
    return rings


def _pieces(shapes, name: str, to_user) -> list:
    """Each shape's filled area (under its fill rule), its outline points counted against the
    limit as its curves are flattened."""
    pieces = []
    size = _size(shapes)
    budget = [int(limit("outline_points"))]
    for n, e in enumerate(shapes):
        label = (
            f"{type(e).__name__.lower()} {cut(e.id, 40)!r}"
            if e.id
            else f"{type(e).__name__.lower()} {n}"
        )
        rings = _element_rings(e, label, name, size, to_user, budget)
        if rings:
            rule = str(e.values.get("fill-rule", "nonzero")).strip().lower()
            pieces.append(_fill(rings, rule))
    if not pieces:
        raise RegionError(f"{name}: the SVG has no closed path")
    return pieces


def _at(to_user, xy) -> str:
    """A point of svgelements' pixels as the file's user units, for a message."""
    u = to_user(np.asarray(xy, float).reshape(1, 2))[0]
    return f"({u[0]:.6g}, {u[1]:.6g})"


def _user_units(svg):
    """points (n, 2) in svgelements' output (pixels) → the root viewBox's user units, which
    are what an SVG editor shows (and what --centre is given in)."""
    vt = getattr(svg, "viewbox_transform", None)
    if not vt:
        return lambda p: p
    m = ~se.Matrix(vt)
    a, b, c, d, e, f = m.a, m.b, m.c, m.d, m.e, m.f
    return lambda p: np.stack([a * p[:, 0] + c * p[:, 1] + e, b * p[:, 0] + d * p[:, 1] + f], 1)


def _size(shapes) -> float:
    """The drawing's size: the larger side of the union of the shapes' bounding boxes.

    svgelements' exact box of an arc costs milliseconds (a file of 10⁴ circles: tens of
    seconds), so a shape's exact box is asked for only where a cheap box that surely holds it
    (its segments' end and control points, an arc's centre ± its larger radius, widened by
    1e-9) is not already inside the union so far; the largest shapes come first. The union,
    and so the size, is the one that every shape's exact box gives."""
    cheap = [(_cheap_box(e), e) for e in shapes]
    cheap.sort(key=lambda be: -_area(be[0]))
    union = None
    for box, e in cheap:
        if box is not None and union is not None and _inside(box, union):
            continue
        b = e.bbox()
        if b is not None:
            b = tuple(float(v) for v in b)
            union = (
                b
                if union is None
                else (*np.minimum(union[:2], b[:2]), *np.maximum(union[2:], b[2:]))
            )
    if union is None:
        return 1.0
    with np.errstate(all="ignore"):
        size = max(union[2] - union[0], union[3] - union[1], 1e-300)
    return float(size) if np.isfinite(size) else 1.0  # huge coordinates: refused by name later


def _cheap_box(e) -> tuple[float, float, float, float] | None:
    """A box that holds the shape ``e`` (None when a segment is of a kind not known here)."""
    xs, ys = [], []
    for seg in e.segments():
        for attr in ("start", "end", "control", "control1", "control2"):
            q = getattr(seg, attr, None)
            if q is not None:
                xs.append(float(q.x))
                ys.append(float(q.y))
        if isinstance(seg, se.Arc):
            r = max(abs(float(seg.rx)), abs(float(seg.ry)))
            xs += [float(seg.center.x) - r, float(seg.center.x) + r]
            ys += [float(seg.center.y) - r, float(seg.center.y) + r]
        elif not isinstance(seg, (se.Move, se.Close, se.Line, se.QuadraticBezier, se.CubicBezier)):
            return None
    if not xs:
        return None
    box = np.array([min(xs), min(ys), max(xs), max(ys)])
    pad = 1e-9 * max(np.abs(box).max(), box[2] - box[0], box[3] - box[1])
    return (box[0] - pad, box[1] - pad, box[2] + pad, box[3] + pad)


def _area(box) -> float:
    return -1.0 if box is None else float((box[2] - box[0]) * (box[3] - box[1]))


def _inside(box, union) -> bool:
    return bool(
        box[0] >= union[0] and box[1] >= union[1] and box[2] <= union[2] and box[3] <= union[3]
    )


def _element_rings(e, label: str, name: str, size: float, to_user, budget) -> list[np.ndarray]:
    path = se.Path(e)
    if len(path) == 0:
        return []
    out = []
    for j, sub in enumerate(path.as_subpaths()):
        where = f"{name}: {label}, subpath {j}"
        pts, closed = _flatten(se.Path(sub), size, where, to_user, budget)
        if len(pts) < 2:
            continue
        if not closed and np.abs(pts[0] - pts[-1]).max() > CLOSE_GAP * size:
            raise RegionError(
                f"{where}, is open (it ends at {_at(to_user, pts[-1])}, not where it starts); "
                "close it (Z) or delete it"
            )
        keep = np.ones(len(pts), bool)
        keep[1:] = np.abs(np.diff(pts, axis=0)).max(axis=1) > SNAP * size
        pts = pts[keep]
        if np.abs(pts[0] - pts[-1]).max() <= SNAP * size:
            pts = pts[:-1]
        if len(pts) < 3:
            continue
        ring = LineString(np.vstack([pts, pts[:1]]))
        if not ring.is_simple:
            raise RegionError(f"{where}, crosses itself near {_at(to_user, self_crossing(pts))}")
        out.append(pts)
    return out


def _flatten(sub: se.Path, size: float, where: str, to_user, budget) -> tuple[np.ndarray, bool]:
    """A subpath's points (n, 2) and whether it is closed; curves are cut into pieces of about
    FLATTEN·size, each point counted against ``budget`` (a one-item list: points left)."""
    pts, closed = [], False
    for seg in sub:
        if isinstance(seg, se.Move):
            pts.append(_point(seg.end, where, to_user))
        elif isinstance(seg, se.Close):
            closed = True
            if seg.end is not None:
                pts.append(_point(seg.end, where, to_user))
        elif isinstance(seg, se.Line):
            pts.append(_point(seg.end, where, to_user))
        else:  # curves: Bezier, arc
            for attr in ("start", "end", "control", "control1", "control2", "center"):
                if getattr(seg, attr, None) is not None:
                    _point(getattr(seg, attr), where, to_user)
            for attr in ("rx", "ry"):
                r = getattr(seg, attr, None)
                if r is not None and not abs(float(r)) <= COORD_MAX:
                    _point(se.Point(r, r), where, to_user)
            with np.errstate(all="ignore"):
                length = seg.length(error=1e-4)
            if not np.isfinite(length) or length > COORD_MAX:
                raise RegionError(
                    f"{where}: a curve near {_at(to_user, _xy(seg.start))} has "
                    "coordinates too large to draw"
                )
            n = int(np.clip(np.ceil(length / (FLATTEN * size)), 4, 400))
            budget[0] -= n
            if budget[0] < 0:
                raise over("outline_points", f"{where}: outline points (the file's)")
            with np.errstate(all="ignore"):
                q = np.asarray(seg.npoint(np.linspace(0, 1, n + 1)[1:]), float)
            if not (np.isfinite(q).all() and np.abs(q).max() <= COORD_MAX):
                raise RegionError(
                    f"{where}: a curve near {_at(to_user, _xy(seg.start))} has "
                    "coordinates too large to draw"
                )
            pts.extend(q)
        if isinstance(seg, (se.Move, se.Line)):  # a closing point repeats the first
            budget[0] -= 1
            if budget[0] < 0:
                raise over("outline_points", f"{where}: outline points (the file's)")
    return (np.asarray(pts, float).reshape(-1, 2), closed)


def _xy(p) -> tuple[float, float]:
    return (float(p.x), float(p.y)) if p is not None else (0.0, 0.0)


def _point(p, where: str, to_user) -> np.ndarray:
    """A path point (svgelements' pixels), refused when it is not finite or beyond COORD_MAX."""
    xy = np.array(_xy(p), float)
    if not (np.isfinite(xy).all() and np.abs(xy).max() <= COORD_MAX):
        raise RegionError(
            f"{where}: a point with coordinates too large to draw (beyond ±{COORD_MAX:.0e})"
        )
    return xy


def self_crossing(pts: np.ndarray) -> tuple[float, float]:
    """A point where the closed polyline through ``pts`` (n, 2) meets itself, by an STRtree of
    its edges (O(n log n)); its first point if it does not."""
    n = len(pts)
    a, b = pts, np.roll(pts, -1, axis=0)
    edges = shapely.linestrings(np.stack([a, b], axis=1))
    tree = shapely.STRtree(edges)
    i, k = tree.query(edges, predicate="intersects")
    gap = (k - i) % n
    far = (i < k) & (gap != 1) & (gap != n - 1)  # neighbours share an end: not a crossing
    if not far.any():
        return tuple(pts[0])
    i, k = i[far], k[far]
    j = int(np.lexsort((k, i))[0])  # the first pair along the ring
    p = shapely.intersection(edges[i[j]], edges[k[j]]).representative_point()
    return (p.x, p.y)


def _fill(rings: list[np.ndarray], rule: str):
    """The filled area of one element's closed rings under its fill rule."""
    lines = unary_union([LineString(np.vstack([r, r[:1]])) for r in rings])
    faces = np.asarray(list(polygonize(lines)), dtype=object)
    if not len(faces):
        return Polygon()
    wind = winding(shapely.point_on_surface(faces), rings)
    fill = (wind % 2 == 1) if rule == "evenodd" else (wind != 0)
    return shapely.union_all(faces[fill]) if fill.any() else Polygon()


def winding(points, rings: list[np.ndarray]) -> np.ndarray:
    """Winding numbers (n,) int of shapely points (n,) around simple closed rings (each (m, 2)):
    a ring adds ±1 (its orientation) to each point inside it, found by an STRtree query."""
    polys = np.array([Polygon(r) for r in rings], dtype=object)
    sign = np.where(shapely.is_ccw(shapely.get_exterior_ring(polys)), 1, -1)
    pt, ring = shapely.STRtree(polys).query(points, predicate="within")
    wind = np.zeros(len(points), np.int64)
    np.add.at(wind, pt, sign[ring])
    return wind
