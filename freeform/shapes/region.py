"""A region to fill with a design: one outer ring and its holes.

Read from JSON ``{"region": [[[x, y], ...], [[x, y], ...], ...]}`` (the outer ring, then the
holes; rings are implicitly closed) or from an SVG (:mod:`.svgread`). Polygon geometry is
shapely's (GEOS): validity with the reason and place of a failure, point-in-polygon and
distances, vectorised over arrays. The engine itself never sees shapely: this package hands it
plain arrays.

Every problem is a :class:`RegionError` whose message names the file and what is wrong there.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient
from shapely.validation import explain_validity

from freeform.engine.errors import DesignFileError, cut, show
from freeform.engine.io.bounded_json import loads_text
from freeform.engine.io.inputs import read_input
from freeform.engine.limits import check
from freeform.engine.records import frozen
from freeform.shapes.errors import RegionError

__all__ = ["Region", "RegionError", "hull_diameter", "inradius", "make_region", "read_region"]

#: coordinates of a region lie within ±COORD_MAX: its area and lengths then stay finite
COORD_MAX = 1e100


@dataclass(frozen=True, eq=False)
class Region:
    """A valid region.

    outer : (n, 2) float64  counter-clockwise, not repeating its first point
    holes : tuple of (m, 2) float64, each clockwise
    source: str             where it came from (the file name), for messages
    y_down: bool            True for an SVG: the file's y axis points down, and the region
                            is that drawing with y negated (so designs stand upright)
    """

    outer: np.ndarray
    holes: tuple[np.ndarray, ...]
    source: str = ""
    y_down: bool = False  # read from an SVG: y here is minus the file's y (svgread)

    @property
    def polygon(self) -> Polygon:
        return Polygon(self.outer, [h for h in self.holes])

    @property
    def filled(self) -> Polygon:
        """The outer ring with its holes filled in (the domain that is triangulated)."""
        return Polygon(self.outer)

    @property
    def rings(self) -> list[np.ndarray]:
        return [self.outer, *self.holes]

    @property
    def area(self) -> float:
        return float(self.polygon.area)

    @property
    def diameter(self) -> float:
        """Largest distance between two points of the outline: between two corners of its
        convex hull, found by rotating calipers (O(n log n), never an n × n table)."""
        return hull_diameter(self.outer)

    @functools.cached_property
    def _edges(self) -> shapely.STRtree:
        """An STRtree of every ring's edges (made once)."""
        return _edge_tree(self.rings)

    @functools.cached_property
    def _outer_edges(self) -> shapely.STRtree:
        """An STRtree of the outer ring's edges (made once)."""
        return _edge_tree([self.outer])

    def boundary_distance(self, points: np.ndarray, outer_only: bool = False) -> np.ndarray:
        """(n,) float64: the distance of each of ``points`` (n, 2) to the nearest outline (any
        ring, or the outer ring only), the same number as shapely's distance to
        ``polygon.boundary`` (``filled.boundary``) but found through an STRtree of the edges,
        O(log n) a point instead of a pass over every edge."""
        points = np.asarray(points, np.float64).reshape(-1, 2)
        if not len(points):
            return np.zeros(0)
        tree = self._outer_edges if outer_only else self._edges
        idx, dist = tree.query_nearest(shapely.points(points), return_distance=True)
        out = np.full(len(points), np.inf)
        np.minimum.at(out, idx[0], dist)
        return out

    def as_json(self) -> dict:
        return {"region": [r.tolist() for r in self.rings]}


def _edge_tree(rings: list[np.ndarray]) -> shapely.STRtree:
    """An STRtree of the rings' edges, one segment each."""
    segs = [np.stack([r, np.roll(r, -1, axis=0)], axis=1) for r in rings]
    return shapely.STRtree(shapely.linestrings(np.concatenate(segs)))


def _fail(source: str, msg: str):
    raise RegionError(f"{source}: {msg}" if source else msg)


def make_region(rings, source: str = "", y_down: bool = False) -> Region:
    """Validate rings (outer first, then holes) into a :class:`Region`; ``y_down``: the rings
    are an SVG's, y negated (messages then give the file's own coordinates).

    Refused, each with its own message: more holes or points than the limits, fewer than 3
    distinct points in a ring, non-finite or huge coordinates, zero area, a ring that crosses
    or touches itself, holes that cross the outer ring or each other or lie outside it.

    >>> make_region([[[0, 0], [1, 0], [2, 0]]], "flat.json")
    Traceback (most recent call last):
    ...
    freeform.shapes.errors.RegionError: flat.json: ring 0 (the outer ring) has zero area
    """
    if not isinstance(rings, (list, tuple)) or not rings:
        _fail(source, "region must be a list of rings: the outer ring, then any holes")
    check("region_holes", len(rings) - 1, f"{source}: holes" if source else "holes")
    sizes = [len(r) if hasattr(r, "__len__") else 0 for r in rings]
    check("outline_points", sum(sizes), f"{source}: outline points" if source else "points")
    out = [_ring(ring, k, source, y_down) for k, ring in enumerate(rings)]
    poly = Polygon(out[0], out[1:])
    if not poly.is_valid:
        _fail(source, _explain(poly, len(out), y_down))
    return Region(
        outer=frozen(out[0], np.float64),
        holes=tuple(frozen(h, np.float64) for h in out[1:]),
        source=source,
        y_down=y_down,
    )


def _ring(ring, k: int, source: str, y_down: bool) -> np.ndarray:
    """Ring ``k`` as (n, 2) float64, without repeated points, oriented (the outer ring
    counter-clockwise, holes clockwise), or a RegionError naming what is wrong with it."""
    what = "the outer ring" if k == 0 else f"hole {k}"
    try:
        a = np.asarray(ring, dtype=np.float64)
    except (TypeError, ValueError):
        _fail(source, f"ring {k} ({what}) must be a list of [x, y] pairs of numbers")
    if a.ndim != 2 or a.shape[1] != 2:
        _fail(source, f"ring {k} ({what}) must be a list of [x, y] pairs")
    far = ~(np.isfinite(a) & (np.abs(a) <= COORD_MAX)).all(axis=1)
    if far.any():
        i = int(np.argmax(far))
        x, y = a[i] * ([1, -1] if y_down else [1, 1])
        why = "is not finite" if not np.isfinite(a[i]).all() else f"is beyond ±{COORD_MAX:.0e}"
        _fail(source, f"ring {k} ({what}) point {i} {why}: ({x:.6g}, {y:.6g})")
    keep = np.ones(len(a), bool)
    keep[1:] = (np.diff(a, axis=0) != 0).any(axis=1)  # drop repeated points
    a = a[keep]
    if len(a) > 1 and (a[0] == a[-1]).all():
        a = a[:-1]  # the ring was written closed
    if len(a) < 3:
        _fail(source, f"ring {k} ({what}) has {len(a)} distinct points; a ring needs 3")
    ring_poly = Polygon(a)
    c = a - a.mean(axis=0)
    scale = max(np.abs(c).max(), 1e-300)
    flat = np.linalg.svd(c / scale, compute_uv=False)[-1] <= 1e-12
    if not flat and not ring_poly.exterior.is_simple:
        _fail(source, f"ring {k} ({what}) crosses itself{_where(ring_poly, y_down)}")
    if flat or Polygon(c / scale).area <= 1e-12:
        _fail(source, f"ring {k} ({what}) has zero area")
    ccw = ring_poly.exterior.is_ccw
    return a if ccw == (k == 0) else a[::-1].copy()


def _where(poly: Polygon, y_down: bool = False) -> str:
    m = re.search(r"\[([-\d.e+]+) ([-\d.e+]+)\]", explain_validity(poly))
    if not m:
        return ""
    x, y = float(m.group(1)), float(m.group(2))
    return f" near ({x:.6g}, {-y if y_down else y:.6g})"


def _explain(poly: Polygon, n_rings: int, y_down: bool = False) -> str:
    why = explain_validity(poly)
    near = _where(poly, y_down)
    if why.startswith("Hole lies outside shell"):
        return f"a hole lies outside the outer ring{near}"
    if why.startswith("Self-intersection") or why.startswith("Ring Self-intersection"):
        return f"two rings cross or touch{near}"
    if why.startswith("Interior is disconnected"):
        return f"the holes cut the region into pieces{near}"
    if why.startswith("Nested holes"):
        return f"a hole lies inside another hole{near}"
    return f"the region is not a valid polygon: {cut(why, 60)}"


def read_region(path) -> Region:
    """A region from ``FILE.json`` or ``FILE.svg`` (its bytes bounded first: engine.io.inputs)."""
    name = str(path)
    raw = read_input(path, "region file", error=RegionError, name=name)
    suffix = Path(path).suffix.lower()
    if suffix == ".svg":
        from freeform.shapes.svgread import svg_rings

        return make_region(svg_rings(raw, name), name, y_down=True)
    if suffix != ".json":
        _fail(name, "a region file must be .svg or .json")
    return make_region(_json_rings(raw, name), name)


def _json_rings(raw: bytes, name: str) -> list:
    """The rings of a region file's JSON: ``{"region": [outer, hole, ...]}``, each ring a list
    of [x, y] numbers (booleans and strings are not numbers here)."""
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        _fail(name, f"not valid JSON (not UTF-8 text: byte {e.start})")
    # every point opens a bracket: the count bounds the points before anything is parsed
    check("outline_points", text.count("[") - 2, f"{name}: outline points")
    try:
        data = loads_text(text, name)
    except DesignFileError as e:
        raise RegionError(str(e)) from None
    if not isinstance(data, dict) or "region" not in data:
        _fail(name, 'expected an object {"region": [outer ring, hole, ...]}')
    extra = sorted(set(data) - {"region"}, key=str)
    if extra:
        _fail(name, f'{show(extra[0], 40)} is not a key of a region file (it holds "region")')
    rings = data["region"]
    if not isinstance(rings, list) or not rings:
        _fail(name, "region must be a list of rings: the outer ring, then any holes")
    check("region_holes", len(rings) - 1, f"{name}: holes")
    check("outline_points", sum(len(r) if isinstance(r, list) else 0 for r in rings), name)
    for k, ring in enumerate(rings):
        bad = (
            next((i for i, q in enumerate(ring) if not _is_xy(q)), None)
            if isinstance(ring, list)
            else 0
        )
        if bad is not None:
            what = "the outer ring" if k == 0 else f"hole {k}"
            _fail(name, f"ring {k} ({what}) point {bad} is not an [x, y] pair of numbers")
    return rings


def _is_xy(q) -> bool:
    return type(q) is list and len(q) == 2 and all(type(v) in (int, float) for v in q)


def hull_diameter(points: np.ndarray) -> float:
    """The largest distance between two of ``points`` (n, 2): rotating calipers over their
    convex hull (shapely), O(n log n).

    >>> hull_diameter(np.array([[0.0, 0], [3, 0], [3, 4], [1, 1]]))
    5.0
    """
    hull = shapely.convex_hull(shapely.multipoints(points))
    if isinstance(hull, Polygon):
        h = np.asarray(orient(hull, 1.0).exterior.coords)[:-1]  # counter-clockwise
    else:  # a segment or a point
        h = np.asarray(hull.coords) if hasattr(hull, "coords") else np.zeros((1, 2))
    return float(_calipers(h))


def _calipers(h: np.ndarray) -> float:
    """Diameter of a convex polygon (m, 2), counter-clockwise: rotating calipers, vectorised.
    Each edge's antipodal vertex is where the edges' direction (increasing round the hull) has
    turned by π, found by a binary search; the farthest pair is among each edge's two ends and
    the vertices either side of that turn."""
    m = len(h)
    if m < 4:
        return float(np.max(np.linalg.norm(h[:, None] - h[None, :], axis=2))) if m else 0.0
    z = h[:, 0] + 1j * h[:, 1]
    turn = np.unwrap(np.angle(np.roll(z, -1) - z))  # edge k: from z[k] to z[k+1]
    turn = np.concatenate([turn, turn + 2 * np.pi])
    j = np.searchsorted(turn, turn[:m] + np.pi)  # the first edge turned by π or more
    i = np.arange(m)
    d = 0.0
    for a in (i, i + 1):
        for b in (j - 1, j, j + 1):
            d = max(d, float(np.abs(z[a % m] - z[b % m]).max()))
    return d


def inradius(region: Region) -> float:
    """Radius of (about) the largest disk inside the region, by shapely's inscribed circle."""
    line = shapely.maximum_inscribed_circle(region.polygon, tolerance=region.diameter * 1e-3)
    return float(line.length)
