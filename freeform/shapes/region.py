"""A region to fill with a design: one outer ring and its holes.

Read from JSON ``{"region": [[[x, y], ...], [[x, y], ...], ...]}`` (the outer ring, then the
holes; rings are implicitly closed) or from an SVG (:mod:`.svgread`). Polygon geometry is
shapely's (GEOS): validity with the reason and place of a failure, point-in-polygon and
distances, vectorised over arrays. The engine itself never sees shapely: this package hands it
plain arrays.

Every problem is a :class:`RegionError` whose message names the file and what is wrong there.
"""

from __future__ import annotations

import dataclasses
import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.validation import explain_validity

from freeform.engine.records import frozen
from freeform.shapes.errors import RegionError

__all__ = ["Region", "RegionError", "inradius", "make_region", "read_region"]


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
        """Largest distance between two points of the outline."""
        p = self.outer
        d = np.abs((p[:, None, 0] + 1j * p[:, None, 1]) - (p[None, :, 0] + 1j * p[None, :, 1]))
        return float(d.max())

    def as_json(self) -> dict:
        return {"region": [r.tolist() for r in self.rings]}


def _fail(source: str, msg: str):
    raise RegionError(f"{source}: {msg}" if source else msg)


def make_region(rings, source: str = "") -> Region:
    """Validate rings (outer first, then holes) into a :class:`Region`.

    Refused, each with its own message: fewer than 3 distinct points in a ring, non-finite
    coordinates, zero area, a ring that crosses or touches itself, holes that cross the outer
    ring or each other or lie outside it.

    >>> make_region([[[0, 0], [1, 0], [2, 0]]], "flat.json")
    Traceback (most recent call last):
    ...
    freeform.shapes.errors.RegionError: flat.json: ring 0 (the outer ring) has zero area
    """
    if not isinstance(rings, (list, tuple)) or not rings:
        _fail(source, "region must be a list of rings: the outer ring, then any holes")
    out = []
    for k, ring in enumerate(rings):
        what = "the outer ring" if k == 0 else f"hole {k}"
        try:
            a = np.asarray(ring, dtype=np.float64)
        except (TypeError, ValueError):
            _fail(source, f"ring {k} ({what}) must be a list of [x, y] pairs of numbers")
        if a.ndim != 2 or a.shape[1] != 2:
            _fail(source, f"ring {k} ({what}) must be a list of [x, y] pairs")
        if not np.isfinite(a).all():
            i = int(np.argmax(~np.isfinite(a).all(axis=1)))
            _fail(source, f"ring {k} ({what}) point {i} is not finite: {a[i].tolist()}")
        keep = np.ones(len(a), bool)
        keep[1:] = (np.diff(a, axis=0) != 0).any(axis=1)  # drop repeated points
        a = a[keep]
        if len(a) > 1 and (a[0] == a[-1]).all():
            a = a[:-1]  # the ring was written closed
        if len(a) < 3:
            _fail(source, f"ring {k} ({what}) has {len(a)} distinct points; a ring needs 3")
        ring_poly = Polygon(a)
        c = a - a.mean(axis=0)
        flat = np.linalg.svd(c, compute_uv=False)[-1] <= 1e-12 * max(np.abs(c).max(), 1e-300)
        if not flat and not ring_poly.exterior.is_simple:
            _fail(source, f"ring {k} ({what}) crosses itself{_where(ring_poly)}")
        if flat or ring_poly.area <= 1e-12 * np.abs(c).max() ** 2:
            _fail(source, f"ring {k} ({what}) has zero area")
        ccw = ring_poly.exterior.is_ccw
        want_ccw = k == 0
        out.append(a if ccw == want_ccw else a[::-1].copy())
    poly = Polygon(out[0], out[1:])
    if not poly.is_valid:
        _fail(source, _explain(poly, len(out)))
    return Region(
        outer=frozen(out[0], np.float64),
        holes=tuple(frozen(h, np.float64) for h in out[1:]),
        source=source,
    )


def _where(poly: Polygon) -> str:
    m = re.search(r"\[([-\d.e+]+) ([-\d.e+]+)\]", explain_validity(poly))
    return f" near ({float(m.group(1)):.6g}, {float(m.group(2)):.6g})" if m else ""


def _explain(poly: Polygon, n_rings: int) -> str:
    why = explain_validity(poly)
    near = _where(poly)
    if why.startswith("Hole lies outside shell"):
        return f"a hole lies outside the outer ring{near}"
    if why.startswith("Self-intersection") or why.startswith("Ring Self-intersection"):
        return f"two rings cross or touch{near}"
    if why.startswith("Interior is disconnected"):
        return f"the holes cut the region into pieces{near}"
    if why.startswith("Nested holes"):
        return f"a hole lies inside another hole{near}"
    return f"the region is not a valid polygon: {why}"


def read_region(path) -> Region:
    """A region from ``FILE.json`` or ``FILE.svg``."""
    p = Path(path)
    name = str(path)
    if p.is_dir():
        _fail(name, "is a directory, not a region file (FILE.svg or FILE.json)")
    if not p.is_file():
        _fail(name, "no such region file")
    suffix = p.suffix.lower()
    if suffix == ".svg":
        from freeform.shapes.svgread import svg_rings

        return dataclasses.replace(make_region(svg_rings(p), name), y_down=True)
    if suffix != ".json":
        _fail(name, "a region file must be .svg or .json")
    try:
        data = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        _fail(name, f"not valid JSON ({e})")
    if not isinstance(data, dict) or "region" not in data:
        _fail(name, 'expected an object {"region": [outer ring, hole, ...]}')
    return make_region(data["region"], name)


def inradius(region: Region) -> float:
    """Radius of (about) the largest disk inside the region, by shapely's inscribed circle."""
    line = shapely.maximum_inscribed_circle(region.polygon, tolerance=region.diameter * 1e-3)
    return float(line.length)
