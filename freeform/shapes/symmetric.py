"""Complexes with exact rosette symmetry (``--symmetry cN|dN``): regions that have it, and the
``delaunay`` generator's disk.

Points are made in a fundamental domain F of the group (the wedge 0 ≤ arg w ≤ 2π/|G| in the
group's frame, engine/complex/symmetry.py) and copied by every element: the outline's points, the
row inside it, the holes' few large circles, then blue noise (or uniform points) inside. A point
whose copies would crowd it (beside a mirror, beside the line a rotation carries F's edge to, near
the centre) is moved onto the mirror when it is that close to one, else dropped; so every orbit is
either whole (|G| points) or lies on mirrors (N points), and one point sits exactly at the centre,
which every element fixes. The symmetric points are triangulated as any region's are
(:func:`~freeform.shapes.triangulate.constrained_complex`), then the co-circular ties are resolved
the same way in every copy (:func:`~freeform.engine.complex.symmetry.symmetric_faces`).

A region has the symmetry when the group maps it onto itself to SYMMETRY_TOL of its area, about
its centroid (the only point a rotation of the region can fix); dN's mirror axis is searched
among the directions of its outline's vertices and edge midpoints. A centrepiece of even order
2M at the centre has the symmetry of dM, so it is accepted when N divides M.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import shapely
from scipy.spatial import cKDTree
from shapely import affinity
from shapely.geometry import LinearRing, Polygon

from freeform.engine.complex.symmetry import (
    Group,
    Symmetry,
    counter_clockwise,
    from_frame,
    invariant,
    make_symmetry,
    symmetric_faces,
    symmetric_keep,
    to_frame,
)
from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ComplexError
from freeform.shapes.centres import Centre, Construction, construct
from freeform.shapes.fill import (
    OUTLINE_STEP,
    ROW_SEPARATION,
    SpacingField,
    hole_points,
    inner_row,
    inside_points,
    outline_points,
)
from freeform.shapes.region import Region, RegionError
from freeform.shapes.triangulate import _check_room, _exclusion, constrained_complex

#: a region has a group's symmetry when each generator's image differs from it by at most
#: this fraction of its area (an outline typed to three or four digits passes)
SYMMETRY_TOL = 1e-3
#: copies of a point closer than these fractions of the spacing crowd it: outline points,
#: points inside
OUTLINE_GAP = 0.5 * OUTLINE_STEP
INSIDE_GAP = 0.8
#: the disk the ``delaunay`` generator fills with --symmetry: the unit square's inscribed
#: circle, drawn as a polygon of this many sides
DISK_SIDES = 720


@dataclasses.dataclass(frozen=True)
class Frame:
    """Where a group acts: about ``centre`` (x, y), its first mirror at angle ``axis``."""

    group: Group
    centre: tuple[float, float]
    axis: float

    def to(self, p: np.ndarray) -> np.ndarray:
        """Points (n, 2) → frame coordinates (n,) complex."""
        return to_frame(p[:, 0] + 1j * p[:, 1], self.centre, self.axis)

    def back(self, w: np.ndarray) -> np.ndarray:
        z = from_frame(w, self.centre, self.axis)
        return np.stack([z.real, z.imag], 1)

    def copies(self, p: np.ndarray) -> np.ndarray:
        """(G, n, 2): every element's image of points (n, 2), the identity first."""
        w = self.to(p)
        return np.stack([self.back(self.group.act(g, w)) for g in range(self.group.size)])


# ----------------------------------------------------------------------------- the region


def region_frame(region: Region, group: Group, source: str) -> Frame:
    """The frame in which ``group`` maps the region onto itself, or a RegionError naming the
    region and the group."""
    poly = region.polygon
    c = poly.centroid
    centre = (float(c.x), float(c.y))
    axes = [0.0] if group.kind == "c" else _axis_candidates(region, centre, group)
    best = min(axes, key=lambda a: _mismatch(poly, Frame(group, centre, a)))
    worst = _mismatch(poly, Frame(group, centre, best))
    if worst > SYMMETRY_TOL:
        kind = "rotations" if group.kind == "c" else "rotations and mirrors"
        raise RegionError(
            f"{source}: the region does not have {group} symmetry ({kind} about its centre "
            f"({centre[0]:.6g}, {centre[1]:.6g}) leave {100 * worst:.3g}% of its area unmatched; "
            f"at most {100 * SYMMETRY_TOL:g}% may be)"
        )
    return Frame(group, centre, best)


def _axis_candidates(region: Region, centre, group: Group) -> list[float]:
    """Directions a mirror may take (modulo π/N): through an outline vertex, or through an
    edge's midpoint, of the outer ring (its 64 farthest and nearest vertices)."""
    z = region.outer[:, 0] + 1j * region.outer[:, 1] - complex(*centre)
    mids = (z + np.roll(z, -1)) / 2
    cand = np.concatenate([z, mids])
    order = np.argsort(np.abs(cand))
    cand = cand[np.concatenate([order[:64], order[-64:]])]
    step = np.pi / group.n
    a = np.mod(np.angle(cand), step)
    return sorted(set(np.round(a, 12).tolist()))


def _mismatch(poly: Polygon, frame: Frame) -> float:
    """The largest share of the area that the group's generators move off the region."""
    cx, cy = frame.centre
    deg = np.degrees(frame.axis)
    out = []
    turned = affinity.rotate(poly, 360.0 / frame.group.n, origin=(cx, cy))
    out.append(poly.symmetric_difference(turned).area)
    if frame.group.kind == "d":  # the mirror through the centre at the axis' angle
        m = affinity.rotate(poly, -deg, origin=(cx, cy))
        m = affinity.scale(m, 1.0, -1.0, origin=(cx, cy))
        m = affinity.rotate(m, deg, origin=(cx, cy))
        out.append(poly.symmetric_difference(m).area)
    return max(out) / poly.area


def symmetric_region_complex(
    region: Region,
    field: SpacingField,
    group: Group,
    centres: list[Centre] = (),
    seed: int = 1,
    source: str = "",
    sampler: str = "blue",
    frame: Frame | None = None,
) -> Complex:
    """A disk complex filling the region that the group maps onto itself (module docstring),
    with its :class:`~freeform.engine.complex.symmetry.Symmetry`; ``frame``: the group's frame
    when it is known (else found from the region)."""
    source = source or region.source or "region"
    _check_room(region, field, source)
    frame = frame or region_frame(region, group, source)
    cons = _centrepiece(centres, frame, field, source)
    rng = np.random.default_rng(seed)
    s = field.base
    fixed = np.zeros((0, 2)) if cons else np.array([frame.centre])
    if cons:  # the centrepiece's outline is fixed; nothing may crowd it
        fixed = cons[0].points[cons[0].outline]
    rings = _symmetric_rings(region, field, frame, fixed, _crossings(region, frame))
    ring_pts = np.concatenate(rings)
    excl = _exclusion(cons, field)
    mirror = _mirror_points(region, field, frame, np.concatenate([fixed, ring_pts]), excl)
    taken = np.concatenate([fixed, ring_pts, mirror])
    row = np.concatenate([inner_row(r, region, field, excl) for r in rings])
    row = _orbits(row, frame, taken, ROW_SEPARATION * s)
    holes = np.concatenate([hole_points(h, rng) for h in region.holes] or [np.zeros((0, 2))])
    taken = np.concatenate([taken, row])
    holes = _orbits(holes, frame, taken, INSIDE_GAP * s)
    taken = np.concatenate([taken, holes])
    fine = excl
    if region.holes:
        hole_polys = [Polygon(h) for h in region.holes]
        fine = shapely.union_all([g for g in [excl, *hole_polys] if g is not None])
    inside = _inside(region, field, taken, rng, fine, sampler)
    loose = _orbits(inside, frame, taken, INSIDE_GAP * s, tiny=sampler == "uniform")
    centre = np.zeros((0, 2)) if cons else fixed
    pts = np.concatenate([centre, mirror, row, holes, loose])
    chains = _mirror_chains(frame, np.concatenate([fixed, ring_pts, pts]), region, cons)
    cx = constrained_complex(rings, pts, cons, source, chains=chains)
    return symmetric_complex(cx, frame, source)


def _inside(region, field, taken, rng, exclude, sampler: str) -> np.ndarray:
    """Candidate points inside: blue noise clear of ``taken``, or as many uniform points."""
    blue = inside_points(region, field, taken, rng, exclude=exclude)
    if sampler != "uniform":
        return blue
    x0, y0, x1, y1 = region.filled.bounds
    cand = rng.random((4 * len(blue) + 16, 2)) * [x1 - x0, y1 - y0] + [x0, y0]
    ok = shapely.contains_xy(region.filled, cand[:, 0], cand[:, 1])
    if exclude is not None:
        ok &= ~shapely.contains_xy(exclude, cand[:, 0], cand[:, 1])
    ok &= region.boundary_distance(cand) > 0.5 * field(cand)
    return cand[ok][: len(blue)]


def symmetric_complex(cx: Complex, frame: Frame, source: str) -> Complex:
    """A complex of symmetric points with its ties resolved symmetrically and its Symmetry."""
    pts = np.asarray(cx.vertices)
    sym = make_symmetry(pts, frame.group, frame.centre, frame.axis, source)
    copied = _copied_domain(cx, frame, sym)
    if copied is not None:
        return dataclasses.replace(copied, symmetry=sym)
    try:
        pts, faces, perms = symmetric_faces(pts, cx.faces, sym)
    except ComplexError as e:
        raise RegionError(f"{source}: {e}") from None
    if len(pts) != len(cx.vertices) or not np.array_equal(faces, cx.faces):
        cx = make_complex(faces, pts, gadgets=cx.gadgets, source=source)
        sym = dataclasses.replace(sym, perms=perms)
    return dataclasses.replace(cx, symmetry=sym)


def _copied_domain(cx: Complex, frame: Frame, sym: Symmetry) -> Complex | None:
    """dN, whose mirrors are chains of edges: F's faces (their centroids inside F) copied by
    every element, the whole triangulation exactly invariant; None when that is not a
    triangulation of the same points (a mirror not wholly a chain, beside a centrepiece), or
    for cN (then the ties are resolved instead)."""
    if frame.group.kind == "c":
        return None
    f = np.asarray(cx.faces)
    w = frame.to(np.asarray(cx.vertices)[f].mean(axis=1))
    a = np.angle(w)
    mine = f[(a > 0) & (a < frame.group.wedge)]
    copies = counter_clockwise(cx.vertices, np.concatenate([p[mine] for p in sym.perms]))
    if len(copies) != len(f):
        return None
    try:
        out = make_complex(copies, cx.vertices, gadgets=cx.gadgets, source=cx.source)
    except ComplexError:
        return None
    return out if invariant(out.faces, sym.perms).all() else None


def with_symmetric_keep(cx: Complex) -> Complex:
    """The complex with its keep mask kept only where a whole orbit is kept."""
    if cx.symmetry is None or cx.keep is None:
        return cx
    return dataclasses.replace(cx, keep=symmetric_keep(cx.keep, cx.symmetry))


def _centrepiece(centres, frame: Frame, field: SpacingField, source: str) -> list[Construction]:
    """The one centrepiece a symmetric design may have: at the centre, of an even order 2M
    with N dividing M, turned to the frame's axis."""
    if not centres:
        return []
    g = frame.group
    where = f"{source}: " if source else ""
    if len(centres) > 1:
        raise RegionError(f"{where}--symmetry {g} takes one --centre, at the centre")
    c = centres[0]
    s = float(field(np.array([frame.centre]))[0])
    if np.hypot(c.x - frame.centre[0], c.y - frame.centre[1]) > 0.5 * s:
        raise RegionError(
            f"{where}--centre {c}: with --symmetry {g} the centrepiece sits at the centre "
            f"({frame.centre[0]:.6g}, {frame.centre[1]:.6g})"
        )
    if c.order % 2 or (c.order // 2) % g.n:
        raise RegionError(
            f"{where}--centre {c}: with --symmetry {g} the order must be a multiple of "
            f"{2 * g.n} (a rosette of order 2M has the symmetry of dM)"
        )
    k = construct(Centre(frame.centre[0], frame.centre[1], c.order, str(c)), s)
    w = to_frame(k.points[:, 0] + 1j * k.points[:, 1], frame.centre, 0.0)
    z = from_frame(w, frame.centre, frame.axis)
    return [dataclasses.replace(k, points=np.stack([z.real, z.imag], 1))]


def _symmetric_rings(
    region: Region, field: SpacingField, frame: Frame, fixed, first: np.ndarray
) -> list[np.ndarray]:
    """Every ring's outline points, made in F and copied, in the ring's own order (each copy
    sorted by where it falls along the ring nearest to it); ``first``: points kept before
    the others (where the mirrors cross the rings)."""
    cand = np.concatenate([first, *[outline_points(r, field) for r in region.rings]])
    pts = _orbits(cand, frame, fixed, OUTLINE_GAP * field.base)
    lines = [LinearRing(r) for r in region.rings]
    gp = shapely.points(pts)
    dist = np.stack([shapely.distance(line, gp) for line in lines])
    nearest = np.argmin(dist, axis=0)
    out = []
    for k, line in enumerate(lines):
        mine = pts[nearest == k]
        if len(mine) < 3:
            raise RegionError(f"{region.source}: ring {k} is too small for its symmetric copies")
        at = shapely.line_locate_point(line, shapely.points(mine))
        out.append(mine[np.argsort(at, kind="stable")])
    return out


# ----------------------------------------------------------------------------- mirrors
# In dN every mirror is a chain of edges: its points are placed along it (as an outline's
# are) and its edges are segments of the triangulation. Then no face, and no filler of the
# patch, is its own mirror image: a filler on a mirror would have to choose between two
# mirror-image motifs (motifs/turn.py turns one line of a pair first), and the choice would
# break the symmetry.


def _rays(frame: Frame) -> list[complex]:
    """dN: the directions (frame coordinates) of F's two mirrors; cN has none."""
    return [] if frame.group.kind == "c" else [1.0 + 0j, complex(np.exp(1j * frame.group.wedge))]


def _ray_line(region: Region, frame: Frame, u: complex) -> shapely.LineString:
    far = 4.0 * region.diameter + 1.0
    return shapely.LineString(frame.back(np.array([0j, far * u])))


def _on_ray(frame: Frame, p: np.ndarray, u: complex) -> np.ndarray:
    """Points (n, 2) moved exactly onto the mirror of direction u (frame coordinates)."""
    w = frame.to(np.asarray(p, np.float64).reshape(-1, 2))
    return frame.back((w * np.conj(u)).real * u)


def _crossings(region: Region, frame: Frame) -> np.ndarray:
    """(k, 2): where F's mirrors cross the region's rings."""
    out = [np.zeros((0, 2))]
    for u in _rays(frame):
        line = _ray_line(region, frame, u)
        for ring in region.rings:
            hit = shapely.get_coordinates(line.intersection(LinearRing(ring)))
            out.append(_on_ray(frame, hit, u))
    return np.concatenate(out)


def _mirror_points(region: Region, field: SpacingField, frame: Frame, taken, excl) -> np.ndarray:
    """Points along the mirrors inside the region, OUTLINE_STEP spacings apart, copied."""
    cand = [np.zeros((0, 2))]
    step = OUTLINE_STEP * field.base
    for u in _rays(frame):
        pieces = _ray_line(region, frame, u).intersection(region.filled)
        for piece in getattr(pieces, "geoms", [pieces]):
            ends = shapely.get_coordinates(piece)
            if len(ends) < 2:
                continue
            rho = np.sort(np.abs(frame.to(ends[[0, -1]])))
            k = max(1, int(np.rint((rho[1] - rho[0]) / step)))
            at = rho[0] + (rho[1] - rho[0]) * np.arange(1, k) / k
            cand.append(frame.back(at * u))
    cand = np.concatenate(cand)
    if excl is not None and len(cand):
        cand = cand[~shapely.contains_xy(excl, cand[:, 0], cand[:, 1])]
    return _orbits(cand, frame, taken, OUTLINE_GAP * field.base)


def _mirror_chains(frame: Frame, pts: np.ndarray, region: Region, cons) -> np.ndarray:
    """(k, 2, 2): the segments between consecutive points on every mirror, inside the region
    and outside the centrepiece's outline."""
    if frame.group.kind == "c":
        return np.zeros((0, 2, 2))
    pts = np.unique(pts, axis=0)  # the centre may be given twice
    w = frame.to(pts)
    size = float(np.abs(w).max())
    inner = [Polygon(k.points[k.outline]) for k in cons]
    segs = []
    for u in _rays(frame):
        along, off = (w * np.conj(u)).real, (w * np.conj(u)).imag
        on = np.flatnonzero((np.abs(off) <= 1e-9 * size) & (along >= -1e-12 * size))
        on = on[np.argsort(along[on])]
        for i, j in zip(on[:-1], on[1:], strict=True):
            mid = (pts[i] + pts[j]) / 2
            if not shapely.contains_xy(region.filled, *mid):
                continue
            if any(shapely.contains_xy(q, *mid) for q in inner):
                continue
            segs.append((w[i], w[j]))
    if not segs:
        return np.zeros((0, 2, 2))
    seg = np.array(segs)  # (k, 2) frame points
    out = [
        np.stack(
            [frame.back(frame.group.act(g, seg[:, 0])), frame.back(frame.group.act(g, seg[:, 1]))],
            1,
        )
        for g in range(frame.group.size)
    ]
    allseg = np.concatenate(out)  # (k, 2, 2); a mirror's own copies of its edges repeat
    q = np.round(allseg / (size * 1e-9)).reshape(-1, 2, 2)
    swap = (q[:, 0, 0] > q[:, 1, 0]) | ((q[:, 0, 0] == q[:, 1, 0]) & (q[:, 0, 1] > q[:, 1, 1]))
    q[swap] = q[swap][:, ::-1]
    _, first = np.unique(q.reshape(-1, 4), axis=0, return_index=True)
    return allseg[np.sort(first)]


# ----------------------------------------------------------------------------- orbits


def _orbits(cand: np.ndarray, frame: Frame, taken: np.ndarray, gap: float, tiny: bool = False):
    """The whole orbits (copies by every element) of the candidates that lie in F, each moved
    onto a mirror where its reflection in it is nearer than ``gap``, and dropped where a copy
    would lie nearer than ``gap`` to another point, to one of ``taken`` (n, 2) or to itself.
    ``tiny``: uniform points, only copies on top of one another are dropped. Returns (m, 2)."""
    if tiny:
        gap = 0.05 * gap
    g = frame.group
    w = frame.to(np.asarray(cand, np.float64).reshape(-1, 2))
    a = np.angle(w)
    a = np.where(a < -1e-12, a + 2 * np.pi, a)
    w = w[a <= g.wedge + 1e-12]
    w = _onto_mirrors(w, g, gap)
    w = w[_clear_of_itself(w, g, gap)]
    copies = np.stack([g.act(k, w) for k in range(g.size)])  # (G, m)
    xy = np.stack([copies.real.ravel(), copies.imag.ravel()], 1)
    tag = np.tile(np.arange(len(w)), g.size)
    same = _same_points(xy, tag)
    xy, tag = xy[~same], tag[~same]
    drop = np.zeros(len(w), bool)
    if len(taken):
        t = frame.to(np.asarray(taken, np.float64).reshape(-1, 2))
        d, _ = cKDTree(np.stack([t.real, t.imag], 1)).query(xy)
        drop[tag[d < gap]] = True
    pairs = cKDTree(xy).query_pairs(gap, output_type="ndarray")
    pairs = pairs[tag[pairs[:, 0]] != tag[pairs[:, 1]]]
    drop[np.maximum(tag[pairs[:, 0]], tag[pairs[:, 1]])] = True
    keep = ~drop[tag]
    return frame.back(xy[keep, 0] + 1j * xy[keep, 1])


def _onto_mirrors(w: np.ndarray, g: Group, gap: float) -> np.ndarray:
    """dN: points nearer than gap / 2 to F's mirrors (angles 0 and π/N) moved onto them."""
    if g.kind == "c":
        return w
    for angle in (0.0, g.wedge):
        u = np.exp(1j * angle)
        along = (w * np.conj(u)).real
        off = (w * np.conj(u)).imag
        near = (np.abs(off) < gap / 2) & (along > 0)
        w = np.where(near, along * u, w)
    return w


def _clear_of_itself(w: np.ndarray, g: Group, gap: float) -> np.ndarray:
    """(m,) bool: no copy of the point lies within gap of it, unless on it (a mirror point)."""
    ok = np.ones(len(w), bool)
    scale = np.maximum(np.abs(w), 1e-300)
    for k in range(1, g.size):
        d = np.abs(g.act(k, w) - w)
        ok &= (d >= gap) | (d <= 1e-12 * scale)
    return ok


def _same_points(xy: np.ndarray, tag: np.ndarray) -> np.ndarray:
    """(n,) bool: copies of one point that fall on an earlier copy of it (a point on a mirror
    is its own reflection); the first copy of each stays."""
    scale = float(np.abs(xy).max()) if len(xy) else 1.0
    pairs = cKDTree(xy).query_pairs(1e-12 * scale, output_type="ndarray")
    out = np.zeros(len(xy), bool)
    if len(pairs):
        pairs = pairs[tag[pairs[:, 0]] == tag[pairs[:, 1]]]
        out[pairs.max(axis=1)] = True
    return out


# ----------------------------------------------------------------------------- the disk


def disk_region() -> Region:
    """The ``delaunay`` generator's domain with --symmetry: the unit square's inscribed disk."""
    t = 2 * np.pi * np.arange(DISK_SIDES) / DISK_SIDES
    ring = np.stack([0.5 + 0.5 * np.cos(t), 0.5 + 0.5 * np.sin(t)], 1)
    return Region(ring, (), "delaunay")


def symmetric_delaunay(
    points: int, seed: int, sampler: str, group: Group, centres: list[Centre] = ()
) -> Complex:
    """``delaunay --symmetry G``: about ``points`` points in the unit square's inscribed disk,
    symmetric about its centre (its first mirror along +x)."""
    from freeform.shapes.fill import spacing_field

    reg = disk_region()
    field = spacing_field(reg, points=points)
    src = f"delaunay(points={points}, seed={seed}, symmetry={group})"
    frame = Frame(group, (0.5, 0.5), 0.0)
    return symmetric_region_complex(reg, field, group, centres, seed, src, sampler, frame)


__all__ = [
    "Frame",
    "Symmetry",
    "region_frame",
    "symmetric_delaunay",
    "symmetric_region_complex",
    "with_symmetric_keep",
]
