"""The shaped complex sources in one place: ``region``, ``points``, and centrepieces and
gadgets added to generated complexes. Each returns a :class:`Made`: the complex (with its keep
mask) and, when the source chose it, the packing the pipeline must use
(``build_structure(cx, packing=made.packing)``).
"""

from __future__ import annotations

import csv
import dataclasses
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from freeform.engine.complex.random_gadgets import place_gadgets
from freeform.engine.complex.sampling import (
    blue_noise_points,
    box_of,
    check_aspect,
    uniform_points,
)
from freeform.engine.complex.symmetry import Group, parse_group
from freeform.engine.complex.triangulation import Complex
from freeform.engine.errors import ComplexError, FreeformError, cut, show
from freeform.engine.io.bounded_json import loads_text
from freeform.engine.io.inputs import read_input
from freeform.engine.limits import check
from freeform.engine.packing.layout import Packing
from freeform.engine.records import frozen
from freeform.shapes.centres import Centre, parse_centre
from freeform.shapes.design import pack_boundary, region_keep
from freeform.shapes.errors import RegionError
from freeform.shapes.fill import auto_spacing, estimated_points, read_density, spacing_field
from freeform.shapes.region import COORD_MAX, read_region
from freeform.shapes.symmetric import (
    symmetric_delaunay,
    symmetric_region_complex,
    with_symmetric_keep,
)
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
    symmetry: str = "",
) -> Made:
    """``--complex region --region FILE``: the complex, packed by ``boundary``, kept inside.
    The spacing is ``spacing``, else that of about ``points`` points, else chosen from the
    region's shape (:func:`~freeform.shapes.fill.auto_spacing`). ``symmetry`` (``d8``): the
    region must have that rosette symmetry, and the design gets it exactly
    (:mod:`freeform.shapes.symmetric`)."""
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
    if symmetry:
        group = _symmetry_group(symmetry, gadgets)
        cx = symmetric_region_complex(reg, field, group, cs, seed=seed, source=str(region))
    else:
        cx = region_complex(reg, field, cs, seed=seed, source=str(region))
        cx = _with_gadgets(cx, gadgets, seed, cs)
    pk = pack_boundary(cx, boundary)
    cx = dataclasses.replace(cx, region=tuple(frozen(np.asarray(r, np.float64)) for r in reg.rings))
    return Made(with_symmetric_keep(region_keep(cx, pk, reg)), pk)


def _symmetry_group(symmetry: str, gadgets) -> Group:
    """The group of ``--symmetry``; random gadgets would break it, so they are refused."""
    group = parse_group(symmetry)
    if gadgets:
        raise RegionError(
            f"--gadgets places gadgets at random, which --symmetry {group} cannot keep; "
            "give one or the other"
        )
    return group


def make_symmetric_delaunay(
    points: int,
    seed: int,
    sampler: str,
    symmetry: str,
    centres=(),
    gadgets=None,
    aspect: float | None = None,
) -> Complex:
    """``delaunay --symmetry cN|dN``: the unit square's inscribed disk, symmetric about its
    centre (:func:`~freeform.shapes.symmetric.symmetric_delaunay`). A rosette group's design is
    round, so a rectangle's ``aspect`` is refused rather than ignored."""
    group = _symmetry_group(symmetry, gadgets)
    if aspect is not None:
        raise RegionError(
            f"--aspect {aspect:g} asks for a rectangle, but a --symmetry {group} design fills a "
            "disk; give one or the other"
        )
    if sampler not in SAMPLERS:
        raise RegionError(f"unknown sampler {sampler!r}; choose from {sorted(SAMPLERS)}")
    if points < 4:
        raise RegionError(f"--points must be at least 4 (got {points})")
    return symmetric_delaunay(points, seed, sampler, group, centres_of(centres))


def read_points(path) -> np.ndarray:
    """Points (n, 2) from CSV (x,y per row; a header row is skipped) or JSON
    (``[[x, y], ...]`` or ``{"points": [[x, y], ...]}``), bounded before they are parsed (the
    file's bytes, its rows, its points). A UTF-8 byte-order mark is skipped. Messages name
    the file and the row, never what the row holds (the file may not be a points file)."""
    name = str(path)
    raw = read_input(path, "points file", error=RegionError, name=name)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise RegionError(f"{name}: cannot read: not UTF-8 text (byte {e.start})") from None
    if Path(path).suffix.lower() == ".json":
        return _json_points(text, name)
    return _csv_points(text, name)


def _json_points(text: str, name: str) -> np.ndarray:
    check("file_points", text.count("[") - 2, f"{name}: points")  # a point opens one bracket
    try:
        data = loads_text(text, name)
    except FreeformError as e:
        raise RegionError(str(e)) from None
    form = '[[x, y], ...] or {"points": [[x, y], ...]}'
    if isinstance(data, dict):
        extra = sorted(set(data) - {"points"}, key=str)
        if extra:
            raise RegionError(
                f"{name}: {show(extra[0], 40)} is not a key of a points file ({form})"
            )
        data = data.get("points")
    if not isinstance(data, list):
        raise RegionError(f"{name}: expected {form}")
    check("file_points", len(data), name)
    bad = next((i for i, q in enumerate(data) if not _is_xy(q)), None)
    if bad is not None:
        raise RegionError(f"{name}: point {bad} is not an [x, y] pair of numbers")
    return np.asarray(data, np.float64).reshape(-1, 2)


def _is_xy(q) -> bool:
    """An [x, y] pair of JSON numbers (booleans are not numbers here)."""
    return type(q) is list and len(q) == 2 and all(type(v) in (int, float) for v in q)


def _csv_points(text: str, name: str) -> np.ndarray:
    check("text_rows", text.count("\n") + 1, f"{name}: rows")
    out = []
    rows = csv.reader(io.StringIO(text))
    i = 0
    while True:
        try:
            row = next(rows, None)
        except csv.Error as e:  # a field over csv's size limit, a NUL
            raise RegionError(
                f"{name}: row {rows.line_num} is not x,y ({cut(str(e), 60)})"
            ) from None
        if row is None:
            break
        i += 1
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
            n = len(cells)
            why = f"{n} field{'s' if n != 1 else ''}" if n != 2 else "not two numbers"
            raise RegionError(f"{name}: row {rows.line_num} is not x,y ({why})") from None
        check("file_points", len(out), name)
    return np.asarray(out, np.float64).reshape(-1, 2)


def _drawable(p: np.ndarray, name: str) -> np.ndarray:
    """The points, refused when a design at their scale cannot be drawn: coordinates beyond
    ±COORD_MAX (lengths and areas overflow) or a spread under 1/COORD_MAX (they vanish); the
    packing is fitted to the points' own units."""
    big = ~(np.abs(p) <= COORD_MAX).all(axis=1)  # NaN and inf too (named by the triangulation)
    if big.any() and np.isfinite(p).all():
        i = int(np.argmax(big))
        raise RegionError(
            f"{name}: point {i} ({p[i, 0]:.6g}, {p[i, 1]:.6g}) is beyond ±{COORD_MAX:.0e}"
        )
    if len(p) and np.isfinite(p).all() and np.ptp(p, axis=0).max() < 1 / COORD_MAX:
        raise RegionError(
            f"{name}: the points span only {np.ptp(p, axis=0).max():.3g}; a design needs at "
            f"least {1 / COORD_MAX:.0e}"
        )
    return p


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
    pts = _drawable(read_points(points_file), str(points_file))
    try:
        cx = points_complex(pts, cs, source=str(points_file))
    except ComplexError as e:
        raise RegionError(str(e)) from None
    cx = _with_gadgets(cx, gadgets, seed, cs)
    return Made(cx, pack_boundary(cx, boundary))


def make_delaunay(
    points: int,
    seed: int = 1,
    sampler: str = "blue",
    centres=(),
    gadgets=None,
    aspect: float | None = None,
) -> Made | None:
    """``delaunay`` with centrepieces or gadgets (None when it has neither: use the generator);
    ``aspect`` as the generator's (a rectangle of area 1, or the unit square)."""
    cs = centres_of(centres)
    if not cs and not gadgets:
        return None
    if sampler not in SAMPLERS:
        raise RegionError(f"unknown sampler {sampler!r}; choose from {sorted(SAMPLERS)}")
    if points < 4:
        raise RegionError(f"--points must be at least 4 (got {points})")
    check_aspect(aspect)
    p = SAMPLERS[sampler](points, np.random.default_rng(seed), box_of(aspect))
    shape = "" if aspect is None else f", aspect={aspect:g}"
    src = f"delaunay(points={points}, seed={seed}{shape})"
    try:
        cx = points_complex(p, cs, source=src)
    except ComplexError as e:
        raise RegionError(str(e)) from None
    return Made(_with_gadgets(cx, gadgets, seed, cs))


__all__ = [
    "FreeformError",
    "Made",
    "make_delaunay",
    "make_points",
    "make_region",
    "make_symmetric_delaunay",
    "read_points",
]
