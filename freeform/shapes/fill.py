"""Points that fill a region at a (possibly varying) spacing.

The spacing field s(x, y) is constant (``spacing``) or read from a density image: the image is
stretched over the region's bounding box, grey level g in [0, 1] (0 black), and
s = s_min · grade^g, so black gets the smallest circles and white ones ``grade`` times larger.

Why the boundary layer matters. With ``--boundary shape`` the packing is a discrete conformal
map of the complex onto a polygon with the outline's angles; it reproduces the outline only if
the complex is, conformally, the region. A long arm or a deep bay amplifies any bias in how
"thick" the boundary strip of the triangulation is (its modulus error times the arm's aspect
ratio): with blue noise right up to the outline an E-shaped region packed 6 % off its outline.
So the outline gets a second, hexagon-like row of points at the apexes of equilateral
triangles on its edges, and the blue noise starts beyond it: 2-3 % on the same E (measured on
an E, a 12-pointed star, an L and a 5-pointed star, two seeds each; constants below).

Outline points come first: every ring (outer and holes) is cut at its corners (turning more than
``CORNER_DEG``) and each piece between corners is divided evenly at the local spacing, so that
corners are vertices and the packing's boundary can follow the outline. Inside points are blue noise
(random sequential adsorption, as in engine/complex/sampling.py, with a variable radius): a
candidate is accepted when it is at least the mean of the two local spacings from every accepted
point and at least ``EDGE_CLEARANCE`` of its spacing from every outline. Randomness only through the
Generator passed in.
"""

from __future__ import annotations

import bisect
import io
import re
from dataclasses import dataclass

import numpy as np
import shapely
from scipy.spatial import cKDTree

from freeform.engine.errors import FreeformError
from freeform.engine.io.inputs import read_input
from freeform.engine.limits import check, limit
from freeform.shapes.region import Region, RegionError

#: A ring vertex turning by more than this is a corner and is kept as a vertex.
CORNER_DEG = 25.0
#: Outline points are this many local spacings apart: blue noise with minimum distance s has
#: Delaunay edges of median length about 1.3 s, the same as here.
OUTLINE_STEP = 1.3
#: Inside points keep at least this fraction of their spacing from every outline.
EDGE_CLEARANCE = 1.2
#: The row of points just inside the outer outline: one per outline edge, at the apex of the
#: equilateral triangle on it, kept only if this many spacings from the others in the row.
ROW_SEPARATION = 0.9
#: Points per unit area per 1/s² that random sequential adsorption reaches with these rules
#: (measured: about 0.68 for a constant spacing); used to turn --points N into a spacing.
RSA_DENSITY = 0.68
#: A region given neither --spacing nor --points: about this many points, or more where the
#: region is thin (:func:`auto_spacing`), and never more than AUTO_MOST.
AUTO_POINTS = 300
AUTO_MOST = 6000
#: The strip along the outline that whole rosettes leave empty, in spacings (the boundary
#: circles and the scallops of the outermost rosettes; measured 0.5-0.8 on a crescent, a
#: heart, an S-shaped band, a hexagram with a hole, a 10:1 rectangle and a ring), and the
#: share of the area the automatic spacing lets it take.
EDGE_STRIP = 0.8
EDGE_SHARE = 0.12


@dataclass(frozen=True)
class SpacingField:
    """s(x, y) = base · grade^g(x, y); g from a grey image over ``box`` (or 0 everywhere)."""

    base: float
    grade: float = 1.0
    grey: np.ndarray | None = None  # (h, w) float64 in [0, 1], row 0 at the top
    box: tuple[float, float, float, float] = (0.0, 0.0, 1.0, 1.0)  # xmin, ymin, xmax, ymax

    def __call__(self, p: np.ndarray) -> np.ndarray:
        p = np.atleast_2d(p)
        if self.grey is None or self.grade == 1.0:
            return np.full(len(p), self.base)
        h, w = self.grey.shape
        x0, y0, x1, y1 = self.box
        u = np.clip((p[:, 0] - x0) / max(x1 - x0, 1e-300), 0, 1) * (w - 1)
        v = np.clip((y1 - p[:, 1]) / max(y1 - y0, 1e-300), 0, 1) * (h - 1)
        g = self.grey[np.rint(v).astype(np.int64), np.rint(u).astype(np.int64)]
        return self.base * self.grade**g

    def scaled(self, f: float) -> SpacingField:
        return SpacingField(self.base * f, self.grade, self.grey, self.box)


def read_density(path, name: str = "--density") -> np.ndarray:
    """A grey image (h, w) in [0, 1] from a PNG (or any format Pillow reads), 0 black.

    Its pixels are counted from the header before anything is decoded (the density limit).
    Every depth maps to the same scale: 1-bit, 8-bit grey, palette and RGB(A) through
    Pillow's luma (alpha ignored), 16-bit grey (and 32-bit integer images within 16 bits) by
    65535, float images as they are when they lie in [0, 1]; anything else is refused.
    """
    from PIL import Image

    where = f"{name} {path}"
    raw = read_input(path, "density image", error=RegionError, name=where)
    try:
        with Image.open(io.BytesIO(raw)) as im:
            check("density_pixels", im.width * im.height, where)
            if im.width * im.height == 0:
                raise RegionError(f"{where}: the image is empty")
            grey = _grey_levels(im, where)
    except Image.DecompressionBombError as e:  # a header over Pillow's own bound
        m = re.search(r"\((\d+) pixels\)", str(e))
        check("density_pixels", int(m.group(1)) if m else limit("density_pixels") + 1, where)
        raise RegionError(f"{where}: the image is too large") from None
    except FreeformError:
        raise
    except Exception as e:  # noqa: BLE001 - a decoder's many kinds of error on a broken file
        raise RegionError(f"{where}: not a readable image ({type(e).__name__})") from None
    return grey


def _grey_levels(im, where: str) -> np.ndarray:
    """(h, w) float64 grey levels in [0, 1] of a Pillow image (first frame), by its mode."""
    mode = im.mode
    if mode.startswith("I;16"):
        return np.asarray(im, np.float64) / 65535.0
    if mode == "I":  # 32-bit integers: 16-bit grey as older Pillows read it, else refused
        a = np.asarray(im, np.float64)
        if a.min() < 0 or a.max() > 65535:
            raise RegionError(f"{where}: a 32-bit integer image whose levels are beyond 16 bits")
        return a / 65535.0
    if mode == "F":
        a = np.asarray(im, np.float64)
        if not (np.isfinite(a).all() and a.min() >= 0 and a.max() <= 1):
            raise RegionError(f"{where}: a float image's grey levels must lie in [0, 1]")
        return a
    return np.asarray(im.convert("L"), np.float64) / 255.0


def spacing_field(
    region: Region,
    spacing: float | None = None,
    points: int | None = None,
    grey: np.ndarray | None = None,
    grade: float = 1.0,
) -> SpacingField:
    """The spacing field from ``spacing`` (the smallest spacing) or about ``points`` points."""
    if not np.isfinite(grade) or grade < 1:
        raise RegionError(f"--grade must be at least 1 (largest / smallest spacing), got {grade:g}")
    x0, y0, x1, y1 = region.polygon.bounds
    field = SpacingField(1.0, float(grade), grey, (x0, y0, x1, y1))
    if spacing is not None:
        if not np.isfinite(spacing) or spacing <= 0:
            raise RegionError(f"--spacing must be a positive number, got {spacing:g}")
        return field.scaled(float(spacing))
    if points is None or points < 4:
        raise RegionError(f"--points must be at least 4 (got {points})")
    # N ≈ RSA_DENSITY · ∫ 1/s² dA over the filled outer ring: estimate the integral on a grid
    filled = region.filled
    gx, gy = np.meshgrid(np.linspace(x0, x1, 96), np.linspace(y0, y1, 96))
    q = np.stack([gx.ravel(), gy.ravel()], 1)
    inside = shapely.contains_xy(filled, q[:, 0], q[:, 1])
    mean_inv = float(np.mean(1.0 / field(q[inside]) ** 2)) if inside.any() else 1.0
    base = np.sqrt(RSA_DENSITY * filled.area * mean_inv / points)
    return field.scaled(base)


def auto_spacing(region: Region, grey=None, grade: float = 1.0) -> SpacingField:
    """The spacing of a region given neither --spacing nor --points.

    That of AUTO_POINTS points, made smaller where the outline is long for the area (a band, a
    ring, a crescent's horns) so that the strip whole rosettes leave along it, about EDGE_STRIP
    spacings wide, takes at most EDGE_SHARE of the area: s ≤ EDGE_SHARE · A / (EDGE_STRIP · P)
    for area A and outline length P (holes included). Then, without a density image, smaller
    again wherever the region is narrower than ACROSS such spacings (a neck, an arm: see
    :func:`width_field`). At most about AUTO_MOST points."""
    field = spacing_field(region, points=AUTO_POINTS, grey=grey, grade=grade)
    poly = region.polygon
    thin = EDGE_SHARE * poly.area / (EDGE_STRIP * poly.length)
    base = min(field.base, thin)
    if grey is None:
        field = width_field(region, base)
    else:
        field = field.scaled(base / field.base)
    most = estimated_points(region, field)
    if most > AUTO_MOST:
        field = field.scaled(np.sqrt(most / AUTO_MOST))
    return field


#: Where a region is narrow, the automatic spacing puts about this many spacings across it (a
#: packing of a strip fewer rows wide drifts from the strip's shape: its two ends come out at
#: different scales), but never below WIDTH_FLOOR of the spacing elsewhere; it grows back by
#: at most WIDTH_SLOPE per unit of distance (so rosettes change size gradually).
ACROSS = 7.0
WIDTH_FLOOR = 0.25
WIDTH_SLOPE = 0.25
#: the grid the width field is tabulated on: cells along the longer side
WIDTH_GRID = 160


def width_field(region: Region, base: float) -> SpacingField:
    """A spacing field that is ``base`` where the region is at least ACROSS · base wide and
    smaller where it is narrower: width(x) / ACROSS, tabulated on a grid, then held to grow at
    most WIDTH_SLOPE per unit of distance.

    width(x) is twice the largest distance to the outline within ACROSS · base of x (a square
    window on the grid): in a neck or an arm that is the neck's width; near a convex corner it
    is the room just inside the corner, so corners do not count as narrow (an opening by a
    disk, which cuts every corner off, would)."""
    from scipy.ndimage import distance_transform_edt, maximum_filter

    poly = region.polygon
    x0, y0, x1, y1 = poly.bounds
    cell = max(x1 - x0, y1 - y0) / WIDTH_GRID
    nx, ny = int(np.ceil((x1 - x0) / cell)) + 1, int(np.ceil((y1 - y0) / cell)) + 1
    gx, gy = np.meshgrid(x0 + cell * np.arange(nx), y1 - cell * np.arange(ny))  # row 0 on top
    pts = shapely.points(gx, gy)
    inside = shapely.contains_xy(poly, gx, gy)
    depth = np.where(inside, shapely.distance(poly.boundary, pts), 0.0)
    reach = ACROSS * base
    window = 2 * int(np.ceil(reach / cell)) + 1
    width = 2 * maximum_filter(depth, size=window, mode="constant")
    s = np.clip(width / ACROSS, WIDTH_FLOOR * base, base)
    s = np.where(inside | shapely.dwithin(poly, pts, cell), s, base)
    # grow back gradually: s(x) ≤ s(y) + WIDTH_SLOPE · |x − y|, by levels
    for level in np.unique(np.round(s / base, 2) * base)[:-1]:
        d = distance_transform_edt(s > level) * cell
        s = np.minimum(s, level + WIDTH_SLOPE * d)
    lo, hi = float(s.min()), float(s.max())
    if hi <= lo * (1 + 1e-9):
        return SpacingField(lo)
    g = np.log(s / lo) / np.log(hi / lo)
    return SpacingField(lo, hi / lo, g, (x0, y1 - cell * (ny - 1), x0 + cell * (nx - 1), y1))


def estimated_points(region: Region, field: SpacingField) -> int:
    """About how many points the field puts in the region (checked against the limits before
    any is placed): RSA_DENSITY · ∫ 1/s² dA, on a 96 × 96 grid."""
    x0, y0, x1, y1 = region.polygon.bounds
    gx, gy = np.meshgrid(np.linspace(x0, x1, 96), np.linspace(y0, y1, 96))
    q = np.stack([gx.ravel(), gy.ravel()], 1)
    inside = shapely.contains_xy(region.filled, q[:, 0], q[:, 1])
    if not inside.any():
        return 0
    return int(RSA_DENSITY * region.filled.area * np.mean(1.0 / field(q[inside]) ** 2))


def outline_points(ring: np.ndarray, field: SpacingField) -> np.ndarray:
    """Points along a closed ring (n, 2): its corners, and even steps of OUTLINE_STEP local
    spacings between them.

    Corners closer than 3/4 of a step (along the ring) to a sharper corner are not kept (a
    hand-drawn outline has many small jags); a ring shorter than three steps gets three points.
    """
    z = ring[:, 0] + 1j * ring[:, 1]
    turn = np.degrees(np.abs(np.angle((np.roll(z, -1) - z) / (z - np.roll(z, 1)))))
    arc_at = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(np.append(z, z[0]))))])
    total = arc_at[-1]
    step = OUTLINE_STEP * field(ring)
    corners = np.asarray(_corners(turn, arc_at[:-1], total, 0.75 * step) or [0], np.int64)
    if total < 3 * step.min():  # too short to follow: three points evenly round it
        at = np.arange(3) * total / 3
        pos = np.interp(at, arc_at, np.append(z, z[0]).real)
        pos = pos + 1j * np.interp(at, arc_at, np.append(z, z[0]).imag)
        return np.stack([pos.real, pos.imag], 1)
    out = []
    for a, b in zip(corners, np.roll(corners, -1), strict=True):
        idx = np.arange(a, b + (len(z) if b <= a else 0) + 1) % len(z)
        piece = z[idx]
        seg = np.abs(np.diff(piece))
        mids = (piece[1:] + piece[:-1]) / 2
        s = OUTLINE_STEP * field(np.stack([mids.real, mids.imag], 1))
        units = np.concatenate([[0.0], np.cumsum(seg / s)])  # arc length in local spacings
        k = max(1, int(np.rint(units[-1])))
        t = np.linspace(0.0, units[-1], k + 1)[:-1]
        arc = np.concatenate([[0.0], np.cumsum(seg)])
        at = np.interp(t, units, arc)
        pos = np.interp(at, arc, piece.real) + 1j * np.interp(at, arc, piece.imag)
        out.append(pos)
    p = np.concatenate(out)
    return np.stack([p.real, p.imag], 1)


def _corners(turn: np.ndarray, arc: np.ndarray, total: float, room: np.ndarray) -> list[int]:
    """The ring's corners, sorted: vertices turning more than CORNER_DEG, sharpest first, each
    kept if no kept one lies within ``room[i]`` of it along the ring (either way round). The
    kept ones are a sorted list, so each test looks at the kept neighbours either side (and
    the first and last, round the end): O(n log n) in the ring's vertices."""
    kept: list[float] = []  # arc positions of the kept corners, sorted
    out: list[int] = []
    for i in sorted(np.flatnonzero(turn > CORNER_DEG).tolist(), key=lambda i: -turn[i]):
        a = float(arc[i])
        at = bisect.bisect_left(kept, a)
        near = {kept[k] for k in (at - 1, at, 0, len(kept) - 1) if 0 <= k < len(kept)}
        if all(min(abs(c - a), total - abs(c - a)) >= room[i] for c in near):
            kept.insert(at, a)
            out.append(i)
    return sorted(out)


def inner_row(outline: np.ndarray, region: Region, field: SpacingField, exclude=None):
    """Points (k, 2) one row inside an outline's points (the outer ring counter-clockwise, a hole
    clockwise: the region to the left either way): the
    apex of the equilateral triangle on each outline edge, dropped where they crowd (at convex
    corners) or fall outside, near another outline or in ``exclude``."""
    z = outline[:, 0] + 1j * outline[:, 1]
    d = np.roll(z, -1) - z
    q = z + d / 2 + 1j * d * (np.sqrt(3) / 2)  # the interior lies to the left of the ring
    q = np.stack([q.real, q.imag], 1)
    s = field(q)
    ok = shapely.contains_xy(region.filled, q[:, 0], q[:, 1])
    ok &= ~(region.boundary_distance(q) <= 0.75 * ROW_SEPARATION * s)
    if exclude is not None:
        ok &= ~shapely.contains_xy(exclude, q[:, 0], q[:, 1])
    q, s = q[ok], s[ok]
    keep: list[int] = []
    for i in range(len(q)):  # walk along the row; near points are the last and first kept
        near = keep[-8:] + keep[:8]
        if not near or (np.linalg.norm(q[near] - q[i], axis=1) >= ROW_SEPARATION * s[i]).all():
            keep.append(i)
    return q[keep]


def inside_points(
    region: Region,
    field: SpacingField,
    fixed: np.ndarray,
    rng: np.random.Generator,
    lines=None,
    exclude=None,
) -> np.ndarray:
    """Blue-noise points (k, 2) inside the filled outer ring, clear of ``fixed`` points and of
    ``lines`` (the outline as a shapely geometry), and outside ``exclude`` (a shapely geometry
    or None)."""
    filled = region.filled
    own_lines = lines is None
    lines = region.polygon.boundary if lines is None else lines
    for g in (filled, lines, exclude):
        if g is not None:
            shapely.prepare(g)
    x0, y0, x1, y1 = filled.bounds
    pts = np.asarray(fixed, float).reshape(-1, 2)
    s_min = field.base
    batch = int(np.clip(4 * filled.area / s_min**2, 256, 20000))
    stale = 0
    accepted = np.zeros((0, 2))
    for _ in range(400):
        cand = rng.random((batch, 2)) * [x1 - x0, y1 - y0] + [x0, y0]
        sc = field(cand)
        thin = rng.random(len(cand)) < (s_min / sc) ** 2  # density ∝ 1/s²
        cand, sc = cand[thin], sc[thin]
        ok = shapely.contains_xy(filled, cand[:, 0], cand[:, 1])
        if exclude is not None:
            ok &= ~shapely.contains_xy(exclude, cand[:, 0], cand[:, 1])
        cand, sc = cand[ok], sc[ok]
        allp = np.concatenate([pts, accepted])
        if len(allp) and len(cand):
            s_all = field(allp)
            k = min(16, len(allp))
            d, nb = cKDTree(allp).query(cand, k=k, distance_upper_bound=sc.max() * field.grade)
            d, nb = d.reshape(len(cand), k), nb.reshape(len(cand), k)
            hit = nb < len(allp)
            s_nb = np.where(hit, s_all[np.minimum(nb, len(allp) - 1)], 0.0)
            bad = (hit & (d < 0.5 * (sc[:, None] + s_nb))).any(axis=1)
            cand, sc = cand[~bad], sc[~bad]
        # the outline test is the dearest: only for the candidates that are left
        if own_lines:  # the region's outline: through its edges' STRtree
            far = ~(region.boundary_distance(cand) <= EDGE_CLEARANCE * sc)
        else:
            far = ~shapely.dwithin(lines, shapely.points(cand), EDGE_CLEARANCE * sc)
        cand, sc = cand[far], sc[far]
        if len(cand) > 1:
            pairs = cKDTree(cand).query_pairs(sc.max(), output_type="ndarray")
            if len(pairs):
                d = np.linalg.norm(cand[pairs[:, 0]] - cand[pairs[:, 1]], axis=1)
                clash = pairs[d < 0.5 * (sc[pairs[:, 0]] + sc[pairs[:, 1]])]
                drop = np.zeros(len(cand), bool)
                drop[clash.max(axis=1)] = True  # of each clashing pair keep the first
                cand = cand[~drop]
        accepted = np.concatenate([accepted, cand])
        stale = stale + 1 if len(cand) < max(4, batch // 1000) else 0
        if stale >= 4:
            break
    return accepted


#: A hole is filled with a few large circles (:func:`hole_points`): points this many of the
#: hole's inradius apart, and at least HOLE_CLEARANCE of that from its outline.
HOLE_STEP = 0.8
HOLE_CLEARANCE = 0.55


def hole_points(hole: np.ndarray, rng: np.random.Generator, tries: int = 400) -> np.ndarray:
    """Points (k, 2) inside a hole (its ring (n, 2)): the centre of its largest inscribed disk,
    then points about HOLE_STEP of its inradius apart, clear of its outline.

    Why few and large. A hole is filled in the complex (the packing must be of a disk), but
    its circles are not drawn. Filled at the design's spacing, the packing of those circles
    drifts from the drawing like any blue noise does (by about a radius after a few dozen
    circles), and the ring of circles round the hole, which the rosettes beside it rest
    against, drifted with it: the hole's edge came out lumpy. One large circle per hole (a
    round hole: its centre alone, a fan of triangles to the ring) holds the ring on its
    own circle, as the outline's angle sums hold the outer ring.
    """
    poly = shapely.geometry.Polygon(hole)
    mic = shapely.maximum_inscribed_circle(poly, tolerance=poly.length * 1e-4)
    c = np.asarray(mic.coords[0])
    r = float(mic.length)
    step, clear = HOLE_STEP * r, HOLE_CLEARANCE * HOLE_STEP * r
    pts = [c]
    x0, y0, x1, y1 = poly.bounds
    cand = rng.random((tries, 2)) * [x1 - x0, y1 - y0] + [x0, y0]
    inside = shapely.contains_xy(poly, cand[:, 0], cand[:, 1])
    room = shapely.distance(shapely.points(cand), poly.boundary)
    for q in cand[inside & (room >= clear)]:
        if (np.linalg.norm(np.asarray(pts) - q, axis=1) >= step).all():
            pts.append(q)
    return np.asarray(pts)
