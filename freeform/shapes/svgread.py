"""Rings of a region from an SVG file: every closed path, transforms applied, holes by fill rule.

svgelements parses the file (it applies every transform, viewBox and unit, and turns rect,
circle, ellipse, polygon and `use` into paths); curves are flattened here. Each element is
filled by its own ``fill-rule`` (nonzero by default, or evenodd): the closed subpaths' outlines
cut the plane into faces (shapely's polygonize), a face is filled when the winding number of a
point inside it is nonzero (or odd), and all elements' filled faces are united. One connected
piece with holes must remain.

Coordinates are the file's user units (its viewBox, as an editor shows them), whatever its
width and height in mm or px. SVG's y axis points down; the region is flipped (y → −y) so
that a design stands the way the drawing does. Text is not outlined here: it must be
converted to paths first.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import shapely
import svgelements as se
from shapely.geometry import LineString, MultiPolygon, Polygon
from shapely.ops import polygonize, unary_union

from freeform.shapes.errors import RegionError

#: A curve is flattened into pieces no longer than this fraction of the drawing's size.
FLATTEN = 1.0 / 400
#: Points closer than this fraction of the drawing's size count as the same point.
SNAP = 1e-9
#: A subpath without Z whose end is this close to its start (a fraction of the drawing's size)
#: is closed: a hand-drawn outline rarely meets its start exactly.
CLOSE_GAP = 0.01


def svg_rings(path: Path) -> list[np.ndarray]:
    """[outer ring, hole, ...] as (n, 2) arrays, y pointing up. Raises :class:`RegionError`."""
    name = str(path)
    try:
        svg = se.SVG.parse(str(path))
    except Exception as e:  # svgelements raises many kinds on a broken file
        raise RegionError(f"{name}: not a readable SVG ({type(e).__name__}: {e})") from None
    elements = list(svg.elements())
    for e in elements:
        if isinstance(e, se.Text):
            text = (getattr(e, "text", "") or "").strip()[:20]
            raise RegionError(
                f"{name}: the SVG has text {text!r}; convert text to paths first "
                "(Inkscape: Path > Object to Path)"
            )
    shapes = [e for e in elements if isinstance(e, se.Shape)]
    pieces = []
    size = _size(shapes)
    for n, e in enumerate(shapes):
        label = (
            f"{type(e).__name__.lower()} {e.id!r}" if e.id else f"{type(e).__name__.lower()} {n}"
        )
        rings = _element_rings(e, label, name, size)
        if rings:
            rule = str(e.values.get("fill-rule", "nonzero")).strip().lower()
            pieces.append(_fill(rings, rule))
    if not pieces:
        raise RegionError(f"{name}: the SVG has no closed path")
    filled = unary_union(pieces)
    if filled.is_empty or filled.area <= 0:
        raise RegionError(f"{name}: the SVG's closed paths enclose zero area")
    if isinstance(filled, MultiPolygon):
        parts = sorted(filled.geoms, key=lambda g: -g.area)
        c = parts[1].representative_point()
        raise RegionError(
            f"{name}: the paths fill {len(parts)} separate pieces (another piece lies near "
            f"({c.x:.6g}, {-c.y:.6g})); one design needs one connected region"
        )
    if not isinstance(filled, Polygon):
        raise RegionError(f"{name}: the paths do not enclose a region")
    # back from svgelements' pixels to the file's user units (its viewBox), then y up
    to_user = _user_units(svg)
    flip = np.array([1.0, -1.0])
    rings = [to_user(np.asarray(filled.exterior.coords)[:-1]) * flip]
    rings += [to_user(np.asarray(h.coords)[:-1]) * flip for h in filled.interiors]
    return rings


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
    boxes = [b for b in (s.bbox() for s in shapes) if b is not None]
    if not boxes:
        return 1.0
    b = np.asarray(boxes, np.float64)
    return float(max(b[:, 2].max() - b[:, 0].min(), b[:, 3].max() - b[:, 1].min(), 1e-300))


def _element_rings(e, label: str, name: str, size: float) -> list[np.ndarray]:
    path = se.Path(e)
    if len(path) == 0:
        return []
    out = []
    for j, sub in enumerate(path.as_subpaths()):
        sub = se.Path(sub)
        pts, closed = _flatten(sub, size)
        if len(pts) < 2:
            continue
        if not closed and np.abs(pts[0] - pts[-1]).max() > CLOSE_GAP * size:
            x, y = pts[-1]
            raise RegionError(
                f"{name}: {label}, subpath {j}, is open (it ends at ({x:.6g}, {-y:.6g}), not "
                "where it starts); close it (Z) or delete it"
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
            cross = _self_crossing(ring)
            raise RegionError(
                f"{name}: {label}, subpath {j}, crosses itself near "
                f"({cross[0]:.6g}, {-cross[1]:.6g})"
            )
        out.append(pts)
    return out


def _flatten(sub: se.Path, size: float) -> tuple[np.ndarray, bool]:
    pts, closed = [], False
    for seg in sub:
        if isinstance(seg, se.Move):
            pts.append(np.array([seg.end.x, seg.end.y], float))
        elif isinstance(seg, se.Close):
            closed = True
            if seg.end is not None:
                pts.append(np.array([seg.end.x, seg.end.y], float))
        elif isinstance(seg, se.Line):
            pts.append(np.array([seg.end.x, seg.end.y], float))
        else:  # curves: Bezier, arc
            n = int(np.clip(np.ceil(seg.length(error=1e-4) / (FLATTEN * size)), 4, 400))
            q = np.asarray(seg.npoint(np.linspace(0, 1, n + 1)[1:]), float)
            pts.extend(q)
    return (np.asarray(pts, float).reshape(-1, 2), closed)


def _self_crossing(ring: LineString) -> tuple[float, float]:
    """A point where a closed polyline meets itself (for the message)."""
    c = np.asarray(ring.coords)
    segs = [LineString(c[i : i + 2]) for i in range(len(c) - 1)]
    n = len(segs)
    for i in range(n):
        for k in range(i + 2, n):
            if i == 0 and k == n - 1:
                continue
            x = segs[i].intersection(segs[k])
            if not x.is_empty:
                p = x.representative_point()
                return (p.x, p.y)
    return tuple(c[0])


def _fill(rings: list[np.ndarray], rule: str):
    """The filled area of one element's closed rings under its fill rule."""
    lines = unary_union([LineString(np.vstack([r, r[:1]])) for r in rings])
    faces = list(polygonize(lines))
    if not faces:
        return Polygon()
    probe = np.array([[f.representative_point().x, f.representative_point().y] for f in faces])
    wind = sum(_winding(probe, r) for r in rings)
    fill = (wind % 2 == 1) if rule == "evenodd" else (wind != 0)
    kept = [f for f, k in zip(faces, fill, strict=True) if k]
    return shapely.union_all(kept) if kept else Polygon()


def _winding(p: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Winding numbers (n,) int of points p (n, 2) around a closed ring (m, 2)."""
    z = (ring[:, 0] + 1j * ring[:, 1])[None, :] - (p[:, 0] + 1j * p[:, 1])[:, None]
    turn = np.angle(np.roll(z, -1, axis=1) / z).sum(axis=1)
    return np.rint(turn / (2 * np.pi)).astype(np.int64)
