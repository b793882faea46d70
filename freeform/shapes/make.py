"""The shaped complex sources in one place: ``region``, ``points``, and centrepieces and
gadgets added to generated complexes. Each returns a :class:`Made`: the complex (with its keep
mask) and, when the source chose it, the packing the pipeline must use
(``build_structure(cx, packing=made.packing)``).
"""

from __future__ import annotations

import csv
import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from freeform.engine.complex.random_gadgets import place_gadgets
from freeform.engine.complex.sampling import blue_noise_points, uniform_points
from freeform.engine.complex.triangulation import Complex
from freeform.engine.errors import ComplexError, FreeformError
from freeform.engine.limits import check
from freeform.engine.packing.layout import Packing
from freeform.engine.records import frozen
from freeform.shapes.centres import Centre, parse_centre
from freeform.shapes.design import pack_boundary, region_keep
from freeform.shapes.errors import RegionError
from freeform.shapes.fill import auto_spacing, estimated_points, read_density, spacing_field
from freeform.shapes.region import read_region
from freeform.shapes.triangulate import points_complex, region_complex

SAMPLERS = {"blue": blue_noise_points, "uniform": uniform_points}


@dataclass(frozen=True, eq=False)
class Made:
    complex: Complex
    packing: Packing | None = None


def centres_of(texts) -> list[Centre]:
    return [parse_centre(t) for t in (texts or ())]


def _centre_vertices(cx: Complex, centres: list[Centre]) -> np.ndarray:
    """The vertices drawn exactly at the centrepieces' points (their degree must stay)."""
    if not centres or cx.vertices is None:
        return np.zeros(0, np.int64)
    pts = np.array([[c.x, c.y] for c in centres])
    d = np.linalg.norm(cx.vertices[None, :, :] - pts[:, None, :], axis=2)
    return np.argmin(d, axis=1)


def _with_gadgets(cx: Complex, gadgets, seed: int, centres) -> Complex:
    if not gadgets:
        return cx
    try:
        return place_gadgets(cx, *gadgets, seed=seed, avoid=_centre_vertices(cx, centres))
    except ComplexError as e:
        raise RegionError(str(e)) from None


def make_region(
    region: str,
    *,
    spacing: float | None = None,
    points: int | None = None,
    density: str | None = None,
    grade: float = 1.0,
    centres=(),
    gadgets: tuple[float, float] | None = None,
    boundary: str = "shape",
    seed: int = 1,
) -> Made:
    """``--complex region --region FILE``: the complex, packed by ``boundary``, kept inside.
    The spacing is ``spacing``, else that of about ``points`` points, else chosen from the
    region's shape (:func:`~freeform.shapes.fill.auto_spacing`)."""
    reg = read_region(region)
    grey = read_density(density) if density else None
    if grey is None and grade != 1.0:
        raise RegionError("--grade needs --density FILE.png (the grey levels it grades)")
    if spacing is None and points is None:
        field = auto_spacing(reg, grey, grade)
    else:
        field = spacing_field(
            reg, spacing=spacing, points=None if spacing else points, grey=grey, grade=grade
        )
    check("points", estimated_points(reg, field), f"{region}: --spacing {field.base:g}")
    cs = centres_of(centres)
    if reg.y_down:  # --centre X,Y as the SVG editor shows them
        cs = [c.flipped() for c in cs]
    cx = region_complex(reg, field, cs, seed=seed, source=str(region))
    cx = _with_gadgets(cx, gadgets, seed, cs)
    pk = pack_boundary(cx, boundary)
    cx = dataclasses.replace(cx, region=tuple(frozen(np.asarray(r, np.float64)) for r in reg.rings))
    return Made(region_keep(cx, pk, reg), pk)


def read_points(path) -> np.ndarray:
    """Points (n, 2) from CSV (x,y per row; a header row is skipped) or JSON
    (``[[x, y], ...]`` or ``{"points": [[x, y], ...]}``)."""
    p = Path(path)
    name = str(path)
    if not p.is_file():
        raise RegionError(f"{name}: no such points file")
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as e:
        raise RegionError(f"{name}: cannot read: {e}") from None
    if p.suffix.lower() == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise RegionError(f"{name}: not valid JSON (line {e.lineno}: {e.msg})") from None
        rows = data.get("points") if isinstance(data, dict) else data
        try:
            arr = np.asarray(rows, np.float64)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.ndim != 2 or arr.shape[1] != 2:
            raise RegionError(f'{name}: expected [[x, y], ...] or {{"points": [[x, y], ...]}}')
        check("points", len(arr), name)
        return arr
    out = []
    for i, row in enumerate(csv.reader(text.splitlines()), start=1):
        cells = [c.strip() for c in row if c.strip()]
        if not cells or cells[0].startswith("#"):
            continue
        try:
            if len(cells) != 2:
                raise ValueError
            out.append([float(cells[0]), float(cells[1])])
        except ValueError:
            if not out and i == 1:
                continue  # a header row
            raise RegionError(f"{name}: row {i} is not x,y: {','.join(cells)!r}") from None
        check("points", len(out), name)
    return np.asarray(out, np.float64).reshape(-1, 2)


def make_points(
    points_file: str,
    *,
    centres=(),
    gadgets: tuple[float, float] | None = None,
    boundary: str = "shape",
    seed: int = 1,
) -> Made:
    """``--complex points --points-file FILE``: Delaunay of the points (plus centrepieces)."""
    cs = centres_of(centres)
    try:
        cx = points_complex(read_points(points_file), cs, source=str(points_file))
    except ComplexError as e:
        raise RegionError(str(e)) from None
    cx = _with_gadgets(cx, gadgets, seed, cs)
    return Made(cx, pack_boundary(cx, boundary))


def make_delaunay(
    points: int, seed: int = 1, sampler: str = "blue", centres=(), gadgets=None
) -> Made | None:
    """``delaunay`` with centrepieces or gadgets (None when it has neither: use the generator)."""
    cs = centres_of(centres)
    if not cs and not gadgets:
        return None
    if sampler not in SAMPLERS:
        raise RegionError(f"unknown sampler {sampler!r}; choose from {sorted(SAMPLERS)}")
    if points < 4:
        raise RegionError(f"--points must be at least 4 (got {points})")
    p = SAMPLERS[sampler](points, np.random.default_rng(seed))
    src = f"delaunay(points={points}, seed={seed})"
    try:
        cx = points_complex(p, cs, source=src)
    except ComplexError as e:
        raise RegionError(str(e)) from None
    return Made(_with_gadgets(cx, gadgets, seed, cs))


__all__ = ["FreeformError", "Made", "make_delaunay", "make_points", "make_region", "read_points"]
