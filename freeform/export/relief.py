"""A printed relief: the bands as solid ribbons, woven at the crossings, as STL or 3MF.

The relief stands on the sheet (``export.sheet``: millimetres, x and y on the page, z up). Its
plan is the cut mode's (``export.cut``): the material is what rises. Three solids are united
by manifold3d, whose booleans always give a closed, manifold mesh:

- **ribbons**: an interlaced design's strands, split where they pass under (``export.vector``'s
  pieces, ending on the over band's centre line, so that the two halves of an under band meet
  beneath it), each piece a prism from z = 0 to its top (manifold3d extrudes its outline and
  warps the top's points): ``base + height`` plus the weave, a
  smooth bump along the strand (``cos²`` over ``WEAVE_REACH`` band half-widths either side of
  a crossing) up by half the weave's depth where the strand passes over and down by as much
  where it passes under. Where two pieces overlap, at a crossing, the union keeps the higher:
  the over band, raised, with the under band dipping into it from both sides. A piece's sides
  are cut every half band-width (shapely's segmentize) so that its top follows the bump. With
  a frame the ribbons are cut to its inside and its border joins them, flat; any other style
  rises flat (the material extruded);
- **the base plate** (``base`` > 0): the piece's outline filled, ``base`` thick, under all.

The bumps cancel along a strand (as high over as deep under), so the volume stays close to the
material's area times ``height`` (plus the plate): what ``tests/export/test_relief.py`` checks.

trimesh writes the files (STL binary, 3MF); both trimesh and manifold3d are optional
dependencies (``pip install '.[workshop]'`` in a checkout).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: how far a crossing's bump reaches along the strand, in band half-widths
WEAVE_REACH = 3.0
#: the longest side segment of a ribbon piece, in band half-widths (the weave's bump spans six)
SEGMENT = 1.0


@dataclass(frozen=True)
class Relief:
    """The relief's sizes in millimetres: ``height`` of the bands above the plate, ``base``
    the plate's thickness (0: none) and ``weave`` the depth of the weave (the over band up by
    half of it at a crossing, the under band down by as much)."""

    height: float = 3.0
    base: float = 0.0
    weave: float | None = None  # None: a third of the height

    @property
    def depth(self) -> float:
        return self.height / 3.0 if self.weave is None else self.weave


def relief_mesh(design, style, sheet, relief: Relief, plan=None, window=None):
    """The relief (a ``trimesh.Trimesh`` in millimetres) of a design drawn with ``style``
    (resolved), on ``sheet``; ``plan``: its cut plan when already made."""
    import manifold3d as m3d
    import shapely
    import trimesh

    from freeform.export.cut import cut_plan, drawn_layers, stroke_region

    named, pattern, inside, _ = drawn_layers(design, style, window)
    plan = plan if plan is not None else cut_plan(design, style, window)
    top = relief.base + relief.height
    if pattern.stroke.kind == "bands" and relief.depth > 0:
        solid = _woven(pattern, sheet, relief)
        if "frame" in named:  # the ribbons end at the border's inner edge; it joins them, flat
            inside = shapely.buffer(inside, -named["frame"].stroke.half_width)
        if inside is not None:
            solid = solid ^ _prism(inside, sheet, 0.0, 2 * top)
        if "frame" in named:
            border = shapely.intersection(plan.material, stroke_region(named["frame"]))
            solid = solid + _prism(border, sheet, 0.0, top)
    else:
        solid = _prism(plan.material, sheet, 0.0, top)
    if relief.base > 0:
        outline = shapely.union_all([shapely.Polygon(g.exterior) for g in _parts(plan.material)])
        solid = solid + _prism(outline, sheet, 0.0, relief.base)
    mesh = solid.to_mesh()
    if solid.status() != m3d.Error.NoError:
        raise RuntimeError(f"relief: manifold3d could not build the solid ({solid.status()})")
    return trimesh.Trimesh(
        np.asarray(mesh.vert_properties, np.float64)[:, :3],
        np.asarray(mesh.tri_verts, np.int64),
        process=True,
    )


def _parts(geom) -> list:
    from freeform.export.cut import polygons_of

    return polygons_of(geom)


def _prism(geom, sheet, z0: float, z1: float):
    """A shapely (multi)polygon in world units extruded on the sheet from z0 to z1 (mm)."""
    import manifold3d as m3d
    from shapely.geometry.polygon import orient

    rings = []
    for g in _parts(geom):
        g = orient(g, 1.0)  # manifold3d fills by the positive rule: holes clockwise
        for r in (g.exterior, *g.interiors):
            xy = np.asarray(r.coords)[:-1]
            p = sheet.page(xy[:, 0] + 1j * xy[:, 1])
            rings.append(np.c_[p.real, p.imag])
    if not rings:
        return m3d.Manifold()
    section = m3d.CrossSection(rings)
    return section.extrude(z1 - z0).translate((0.0, 0.0, z0))


# ------------------------------------------------------------------------------ the weave ---


def _woven(layer, sheet, relief: Relief):
    """The union of every ribbon piece of a band layer (see the module docstring)."""
    import manifold3d as m3d

    from freeform.export.vector import strand_pieces
    from freeform.render.plane.runs import split_bent

    st = layer.stroke
    w = st.half_width
    runs = split_bent(layer.net, layer.runs, layer.points)
    pieces = strand_pieces(layer.net, runs, layer.points, w, st.miter_limit, layer.width_scale)
    centres = [_centre_line(pc) for pc in pieces]
    keep = [k for k, line in enumerate(centres) if line is not None]
    pieces, centres = [pieces[k] for k in keep], [centres[k] for k in keep]
    over = _over_positions(layer, pieces, centres, w)
    solids = [
        _piece_solid(pc, line, over.get(k, np.zeros(0)), w, sheet, relief)
        for k, (pc, line) in enumerate(zip(pieces, centres, strict=True))
    ]
    solids = [g for g in solids if g is not None]
    if not solids:
        return m3d.Manifold()
    return m3d.Manifold.batch_boolean(solids, m3d.OpType.Add)


def _centre_line(pc):
    """A piece's centre line (shapely, world), or None when it has no length."""
    import shapely

    line = shapely.LineString(np.c_[np.real(pc.points), np.imag(pc.points)])
    return line if line.length > 0 else None


def _over_positions(layer, pieces: list, centres: list, w: float) -> dict[int, np.ndarray]:
    """Where each piece passes over a crossing, along its centre line: the crossings where its
    strand is over that lie on it (an index of the centre lines finds them all at once)."""
    import shapely

    net, z = layer.net, layer.points
    if not len(net.over) or not len(pieces):
        return {}
    strand = net.over[:, 0]
    c = z[net.ids[net.ptr[strand] + net.over[:, 1]]]
    points = shapely.points(c.real, c.imag)
    lines = np.array(centres, dtype=object)
    i, j = shapely.STRtree(lines).query(points, predicate="dwithin", distance=1e-6 * w)
    same = strand[i] == np.array([pieces[k].strand for k in j], np.int64)
    i, j = i[same], j[same]
    t = shapely.line_locate_point(lines[j], points[i])
    out: dict[int, list] = {}
    for k, tt in zip(j, t, strict=True):
        out.setdefault(int(k), []).append(float(tt))
    return {k: np.asarray(v) for k, v in out.items()}


def _piece_solid(pc, centre, t_over: np.ndarray, w: float, sheet, relief: Relief):
    """The prism of one ribbon piece (a manifold3d Manifold, mm): its band region, its sides
    cut every ``SEGMENT`` half-widths, extruded to the top and its top lifted by the weave
    (``t_over``: where it passes over, along its ``centre`` line)."""
    import manifold3d as m3d
    import shapely

    from freeform.export.cut import flat_ring
    from freeform.export.vector import region_path

    ring = flat_ring(region_path(pc, -w, w, 0.0, half_width=w))
    if len(ring) < 3:
        return None
    dense = shapely.segmentize(shapely.LinearRing(np.c_[ring.real, ring.imag]), SEGMENT * w)
    p = sheet.page(shapely.get_coordinates(dense)[:-1] @ np.array([1.0, 1j]))
    if (p.conjugate() * np.roll(p, -1)).imag.sum() < 0:  # the positive rule: counter-clockwise
        p = p[::-1]
    section = m3d.CrossSection([np.c_[p.real, p.imag]])
    if section.is_empty():
        return None
    top = relief.base + relief.height
    length = centre.length
    cut_start, cut_end = pc.start is not None, pc.end is not None

    def lift(v: np.ndarray) -> np.ndarray:
        v = np.array(v, np.float64)
        up = v[:, 2] > 0.5 * top
        world = (v[up, 0] + 1j * v[up, 1] - sheet.offset) / sheet.scale
        t = shapely.line_locate_point(centre, shapely.points(world.real, world.imag))
        v[up, 2] = top + 0.5 * relief.depth * _bumps(t, length, t_over, cut_start, cut_end, w)
        return v

    return section.extrude(top).warp_batch(lift)


def _bumps(t: np.ndarray, length: float, t_over: np.ndarray, dip_start: bool, dip_end, w):
    """The weave's lift along a piece, in [−1, 1] (times half the depth): up about the over
    crossings on it, down about the under crossings at its cut ends."""
    reach = WEAVE_REACH * w

    def bump(d):
        u = np.clip(np.abs(d) / reach, 0.0, 1.0)
        return np.cos(0.5 * np.pi * u) ** 2

    lift = np.zeros_like(t)
    for to in t_over:
        lift += bump(t - to)
    if dip_start:
        lift -= bump(t)
    if dip_end:
        lift -= bump(length - t)
    return np.clip(lift, -1.0, 1.0)


# ------------------------------------------------------------------------------ the files ---


def relief_bytes(mesh, suffix: str) -> bytes:
    """The mesh as the bytes of an STL (binary) or a 3MF file."""
    kind = {".stl": "stl", ".3mf": "3mf"}[suffix.lower()]
    data = mesh.export(file_type=kind)
    return data if isinstance(data, bytes) else data.encode()


__all__ = ["SEGMENT", "WEAVE_REACH", "Relief", "relief_bytes", "relief_mesh"]
