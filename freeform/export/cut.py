"""Cut mode: the design as one piece of material, outlined once for a laser, a router or a knife.

A screen is cut from a sheet: what stays is the material, what falls out are the holes. The
material here is the union of the drawn strokes, whole (the bands of an interlaced design, the
lines of the lines style at their width), with the frame's border where there is one:

- every strand's stroke is the union of one quadrilateral per straight run (between the offsets
  ``±w``, ``w`` the half-width, times the local width factor of ``--band-width local``), one
  patch per joint on its outer side (the mitre's kite, or a disc for a round joint, by the rule
  the shaders use: ``export.vector.joint_modes``) and, for lines with round caps, a disc at each
  open end. Under-crossings are *not* cut back: a gap would cut every band into loose pieces,
  so the weave is engraved instead (below);
- ``--finish frame``: the strokes inside the frame (``render.scene.frame``), united with the
  border band along every ring of the frame (outline and a region's holes); nothing reaches
  beyond the border's outer edge, so the piece's outline *is* the frame's;
- a periodic design: its window of the wallpaper, the strokes cut at the window's edges.

Its boundary is the set of closed outlines, each edge of it once (shapely's union is planar):
the exterior rings (the piece's outline, and the edges of a region frame's holes) have the role
``frame``, cut last so that the piece stays put while its holes are cut; the other rings, the
faces of the pattern as holes, have the role ``cut``. The ``engrave`` segments mark the weave: at
every crossing, the over band's two edges across the under band (a line to score, never cut).

The material is connected when every strand meets the others and the frame; what is not (a band
cut off by the frame's edge) is an *island*, counted by ``export.fabrication``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import unit_and_length

#: segments per quarter turn of a round joint or cap
ARC_STEPS = 6
#: how far a run's quadrilateral reaches past a joint, in units of the half-width: two runs
#: through a vertex where the strand barely turns would otherwise only touch along an edge,
#: and their union could keep a slit of no width between them (it pokes out of the joint's
#: patch by under 1e-8 w)
OVERLAP = 1e-4
#: the outline roles, in the order a cutter takes them (holes first, then the piece's outline)
ROLES = ("cut", "frame")


@dataclass(frozen=True, eq=False)
class Outline:
    """One closed outline: ``ring (n,) complex`` (world, the first point not repeated; the
    material on its left: exteriors counter-clockwise, holes clockwise) and its ``role``
    (``'cut'``: a hole; ``'frame'``: the piece's outline or a frame hole's edge)."""

    role: str
    ring: np.ndarray


@dataclass(frozen=True, eq=False)
class CutPlan:
    """The piece to cut, in world units.

    material : shapely Polygon or MultiPolygon, what stays
    framed : True when a frame holds the pattern (its border is the piece's outline)
    frame_holes : shapely geometry of a region frame's holes (None: none), whose edges are
                  ``frame`` outlines
    engrave : (E, 2) complex, segments to score (the weave at the crossings)
    """

    material: object
    framed: bool
    frame_holes: object | None
    engrave: np.ndarray

    def outlines(self) -> list[Outline]:
        """Every ring of the material's boundary with its role, the holes (``cut``) first."""
        import shapely
        from shapely.geometry.polygon import orient

        holes, outer = [], []
        for g in polygons_of(self.material):
            g = orient(g, 1.0)
            outer.append(Outline("frame", _ring(g.exterior)))
            for r in g.interiors:
                frame_hole = self.frame_holes is not None and shapely.intersects(
                    shapely.Polygon(r).representative_point(), self.frame_holes
                )
                (outer if frame_hole else holes).append(
                    Outline("frame" if frame_hole else "cut", _ring(r))
                )
        return holes + outer


def polygons_of(geom) -> list:
    """The non-empty polygons of a shapely geometry (a Polygon, a MultiPolygon, a collection)."""
    parts = getattr(geom, "geoms", [geom])
    return [g for g in parts if g.geom_type == "Polygon" and not g.is_empty]


def _ring(r) -> np.ndarray:
    xy = np.asarray(r.coords)[:-1]
    return xy[:, 0] + 1j * xy[:, 1]


# ------------------------------------------------------------------------- the strokes ---


def stroke_region(layer, half_width: float | None = None):
    """The union of a stroked layer's strands (shapely geometry, world): a quadrilateral per
    run, the outer patch of every joint, round caps at open ends where the stroke has them.
    ``half_width``: instead of the stroke's."""
    import shapely

    from freeform.export.vector import MITRE, joint_modes
    from freeform.render.plane.runs import split_bent

    st = layer.stroke
    w = st.half_width if half_width is None else half_width
    z = layer.points
    runs = split_bent(layer.net, layer.runs, z)  # where the fallback bent strands
    if not runs.count:
        return shapely.Polygon()
    k = np.ones(len(z)) if layer.width_scale is None else np.asarray(layer.width_scale)
    a, b = z[runs.a], z[runs.b]
    d, length = unit_and_length(b - a)
    n = 1j * d
    wa, wb = w * k[runs.a], w * k[runs.b]
    ok = length > 0
    a0 = a - np.where(runs.prev >= 0, OVERLAP * wa, 0.0) * d
    b1 = b + np.where(runs.next >= 0, OVERLAP * wb, 0.0) * d
    quads = np.stack([a0 + wa * n, b1 + wb * n, b1 - wb * n, a0 - wa * n, a0 + wa * n], axis=1)
    quads = quads[ok]
    parts = [shapely.polygons(np.stack([quads.real, quads.imag], axis=-1))]
    modes, _ = joint_modes(runs, z, w, st.miter_limit, k)
    has = np.flatnonzero(runs.next >= 0)  # every joint once: at the end of the run before it
    j, u = b[has], d[has]
    v, _ = unit_and_length(z[runs.next[has]] - j)
    wj = wb[has]
    mitre = modes[has, 1] == MITRE
    parts.append(_mitre_kites(j[mitre], u[mitre], v[mitre], wj[mitre]))
    parts.append(_discs(j[~mitre], wj[~mitre]))
    if st.kind == "lines" and st.cap == "round":
        start = np.flatnonzero(runs.prev < 0)
        end = np.flatnonzero(runs.next < 0)
        parts.append(_discs(np.r_[a[start], b[end]], np.r_[wa[start], wb[end]]))
    geoms = np.concatenate([p for p in parts if len(p)])
    return shapely.union_all(shapely.make_valid(geoms))


def _mitre_kites(j: np.ndarray, u: np.ndarray, v: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(J,) shapely polygons: at each mitred joint J (run directions u in, v out, half-width
    w), the kite on the outer side between the two runs' edges and the mitre point."""
    import shapely

    turn = (u.conjugate() * v).imag
    s = np.where(turn > 0, -1.0, 1.0)  # the outer side: right of a left turn
    nu, nv = 1j * u, 1j * v
    m, _ = unit_and_length(nu + nv)
    cos_half = np.maximum((m * nu.conjugate()).real, 1e-9)
    q = np.stack([j, j + s * w * nu, j + s * w * m / cos_half, j + s * w * nv, j], axis=1)
    q = q[np.abs(turn) > 1e-12]
    return shapely.polygons(np.stack([q.real, q.imag], axis=-1))


def _discs(c: np.ndarray, r: np.ndarray) -> np.ndarray:
    """(N,) shapely polygons: discs of radius r about c."""
    import shapely

    if not len(c):
        return np.zeros(0, dtype=object)
    return shapely.buffer(shapely.points(c.real, c.imag), r, quad_segs=ARC_STEPS)


def crossing_marks(layer, half_width: float | None = None) -> np.ndarray:
    """(E, 2) complex segments: at every crossing, the over band's two edges across the under
    band (between the under band's sides), for a band layer; none for lines."""
    st = layer.stroke
    if st.kind != "bands":
        return np.zeros((0, 2), np.complex128)
    w = st.half_width if half_width is None else half_width
    z, runs = layer.points, layer.runs
    k = np.ones(len(z)) if layer.width_scale is None else np.asarray(layer.width_scale)
    out = []
    for slot in range(runs.clips.shape[1]):
        rows = np.flatnonzero(runs.clips[:, slot, 0] >= 0)
        o0, o1 = z[runs.clips[rows, slot, 0]], z[runs.clips[rows, slot, 1]]
        e, _ = unit_and_length(o1 - o0)  # the over band's direction
        a = z[runs.a[rows]]
        d, _ = unit_and_length(z[runs.b[rows]] - a)  # the under band's
        nu, nd = 1j * e, 1j * d
        sin_b = (e.conjugate() * d).imag  # the crossing's sine
        rows_ok = np.abs(sin_b) > 1e-9
        # the crossing c on the over line: (a + d t − o0)·nu = 0
        t = -((a - o0) * nu.conjugate()).real / np.where(rows_ok, (d * nu.conjugate()).real, 1)
        c = a + d * t
        wc = w * 0.5 * (k[runs.a[rows]] + k[runs.b[rows]])
        for sigma in (1.0, -1.0):
            ends = []
            for tau in (1.0, -1.0):
                # c + σ w nu + s e = c + τ w nd + r d: solve for s (cross with d)
                p = sigma * wc * nu - tau * wc * nd
                s = -(p.conjugate() * d).imag / np.where(rows_ok, (e.conjugate() * d).imag, 1)
                ends.append(c + sigma * wc * nu + s * e)
            out.append(np.stack(ends, axis=1)[rows_ok])
    if not out:
        return np.zeros((0, 2), np.complex128)
    return np.concatenate(out)


# ----------------------------------------------------------------------- paths as rings ---


def flat_ring(ops: list) -> np.ndarray:
    """The first closed sub-path of a path of ops (``export.vector``) as a ring of points
    ``(n,) complex``, its arcs flattened to ``ARC_STEPS`` segments a quarter turn."""
    pts: list[complex] = []
    for op in ops:
        if op[0] == "M" and pts:
            break
        if op[0] in ("M", "L"):
            pts.append(op[1])
        elif op[0] == "A":
            pts += arc_points(pts[-1], op[3], op[1], op[2])
    return np.asarray(pts, np.complex128)


def arc_points(p0: complex, p1: complex, r: float, sweep: int) -> list[complex]:
    """Points after p0 along the small circular arc of radius r to p1 (sweep 1: counter-
    clockwise), ending at p1."""
    chord = p1 - p0
    c = abs(chord)
    if c < 1e-15 or r <= 0:
        return [p1]
    h = np.sqrt(max(r * r - 0.25 * c * c, 0.0))
    mid = 0.5 * (p0 + p1)
    n = 1j * chord / c  # left of the chord
    centre = mid + (n * h if sweep == 1 else -n * h)
    a0, a1 = np.angle(p0 - centre), np.angle(p1 - centre)
    da = (a1 - a0) % (2 * np.pi) if sweep == 1 else -((a0 - a1) % (2 * np.pi))
    k = max(1, int(np.ceil(abs(da) / (np.pi / 2) * ARC_STEPS)))
    t = a0 + da * np.arange(1, k + 1) / k
    pts = list(centre + r * np.exp(1j * t))
    pts[-1] = p1
    return pts


# ----------------------------------------------------------------------------- the plan ---


def drawn_layers(design, style, window=None) -> tuple[dict, object, object, object]:
    """What a design drawn with ``style`` (resolved) holds for the workshop: its layers by name
    (``render.scene.compose``), the pattern's layer (the deviation style: its lines), the region
    the pattern is kept to (shapely: the frame's inside, a periodic design's window, or None)
    and the window (a periodic design's; default the look's periods)."""
    import shapely

    from freeform.render.scene.compose import composition_for, design_window

    periodic = design.periodic and style.look.style != "deviation"
    if periodic and window is None:
        window = design_window(design, style)
    comp = composition_for(design, style, tuple(window) if periodic else None)
    layers = comp.scene(design).layers
    named = dict(zip(comp.names, layers, strict=True))
    pattern = named.get("pattern", layers[-1])
    inside = None
    if "frame" in named:
        from freeform.render.scene.frame import frame_shape

        inside = frame_shape(design.structure, style)
    elif periodic:
        inside = shapely.box(*window)
    return named, pattern, inside, window if periodic else None


def cut_plan(design, style, window=None) -> CutPlan:
    """The piece a design makes, drawn with ``style`` (a resolved style, or a look): the
    material, whether a frame holds it, its frame holes and the engraved weave. ``window``: a
    periodic design's part of the wallpaper (default: the look's periods)."""
    import shapely

    from freeform.render.style.resolved import resolve_style

    style = resolve_style(style, design.structure)
    named, pattern, inside, _ = drawn_layers(design, style, window)
    material = stroke_region(pattern)
    marks = crossing_marks(pattern)
    frame_holes = None
    if inside is not None:
        material = shapely.intersection(material, inside)
        marks = _inside(marks, inside)
    if "frame" in named:  # the weave shows inside the border, not under it
        border = named["frame"]
        marks = _inside(marks, shapely.buffer(inside, -border.stroke.half_width))
        material = shapely.union(material, stroke_region(border))
        holes = [shapely.Polygon(r) for g in polygons_of(inside) for r in g.interiors]
        frame_holes = shapely.union_all(holes) if holes else None
    material = _polygonal(material)
    return CutPlan(material, "frame" in named, frame_holes, _inside(marks, material))


def _inside(marks: np.ndarray, region) -> np.ndarray:
    """The marks ``(E, 2) complex`` that lie in ``region``: both ends (drawn a hair toward the
    middle: they lie on the material's outline) and the middle inside. A mark at a strand's
    free end may reach past the band that ends there; it is left out."""
    import shapely

    if not len(marks):
        return marks
    shapely.prepare(region)
    mid = marks.mean(axis=1, keepdims=True)
    probe = np.concatenate([marks + 1e-6 * (mid - marks), mid], axis=1)
    keep = shapely.contains_xy(region, probe.real, probe.imag).all(axis=1)
    return marks[keep]


def _polygonal(geom):
    """The polygons of ``geom`` (a union may hold stray lines or points) as one geometry."""
    import shapely

    parts = polygons_of(geom)
    return shapely.MultiPolygon(parts) if len(parts) != 1 else parts[0]


__all__ = [
    "ARC_STEPS",
    "arc_points",
    "flat_ring",
    "ROLES",
    "CutPlan",
    "Outline",
    "crossing_marks",
    "cut_plan",
    "drawn_layers",
    "polygons_of",
    "stroke_region",
]
