"""SVG output: the same drawing as the PNG, as vectors in world units.

It writes the layers of the same composition (``freeform.render.scene.compose``) that the PNG and
the viewer draw, in the same order.

The viewBox fits the design (its bounds grown by the band half-width) with the look's margin,
framed as ``fit_view`` frames the PNG: a margin m of the image's smaller side is a pad of
``m · L / (1 − 2m)`` world units around a design whose larger side is L. SVG's y axis points
down and world y up, so every y is negated. Widths are world units, the numbers the PNG uses.

What is drawn, in order (the PNG's order):

- the background, one rectangle;
- faces (filled and interlaced styles): one ``<path>`` per colour, a sub-path per face; faces
  in the background colour are left out, as in the PNG;
- lines: one ``<path>`` per strand through its run ends (a plotter draws each strand in one
  stroke), mitred joints (``stroke-miterlimit`` as in the PNG), round caps;
- interlaced bands, as real geometry (``freeform.export.vector``): every strand split at the
  crossings where it is under, each piece's band body a filled polygon whose ends lie on the
  lines at ``w + gap`` from the over band's centre line, and the outlines on the long sides as
  filled paths between the offsets ``w − o`` and ``w`` (gap showing what lies beneath); or, when
  the gap takes the outline colour, the body in the outline colour cut at ``w − o/2`` (hidden
  under the over band's outline) with the core on top cut at ``w + gap``;
- the ``deviation`` style: one ``<polygon>`` per drawn patch polygon in its colour, outlined,
  and the motif lines as one ``<path>`` on top.

A periodic design's window (``--periods``, ``--window``; not ``--tile``, not ``cut``) holds one
period in ``<defs>``: its faces (``period-faces``) and its strands (``period-strands``), each as
above, and then one ``<use>`` of each per period, at the period's lattice translation (the copies
``render.wallpaper.stamped`` draws), all faces' uses before all strands' (as in the PNG: a face of
one period must not cover a band of its neighbour). The file grows by about a hundred bytes a
period.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.design.planar import Design
from freeform.engine.geometry import cross
from freeform.export.geodesic_arcs import geodesic_ops
from freeform.export.legend import legend_entries, legend_svg
from freeform.export.markup import INKSCAPE_NS, XLINK_NS, number_format
from freeform.export.vector import _reverse, region_path, strand_pieces
from freeform.render.plane.runs import split_bent
from freeform.render.scene.compose import (
    composition_for,
    design_window,
    drawing_bounds,
    image_margin,
)
from freeform.render.scene.records import rgba
from freeform.render.scene.view import fit_view
from freeform.render.style.resolved import resolve_style

#: the number formatter (``export.markup``) by the name this module and its callers use
_fmt = number_format
#: face classes by palette role (``engine.pattern.strands``: STAR, PETAL, OTHER), the SVG group
#: names
FACE_CLASSES = ("star", "petal", "other")


def _layer(name: str, extra: str = "") -> str:
    """The opening tag of a group that Inkscape shows as a layer named ``name``."""
    return f'<g id="{name}" inkscape:groupmode="layer" inkscape:label="{name}"{extra}>'


def view_box(bounds, margin: float) -> tuple[float, float, float, float]:
    """(x, y, w, h) in SVG units for world bounds (xmin, ymin, xmax, ymax) and a margin given as
    a fraction of the smaller image side (as ``freeform.render.scene.view.fit_view`` uses it)."""
    x0, y0, x1, y1 = bounds
    m = min(max(margin, 0.0), 0.49)
    pad = m * max(x1 - x0, y1 - y0, 1e-12) / (1.0 - 2.0 * m)
    return (x0 - pad, -y1 - pad, (x1 - x0) + 2 * pad, (y1 - y0) + 2 * pad)


def _hex(rgba) -> str:
    r, g, b, a = (int(round(255 * float(v))) for v in rgba)
    return f"#{r:02x}{g:02x}{b:02x}" + (f"{a:02x}" if a < 255 else "")


def _paint(color) -> str:
    return _hex(rgba(color))


def _path_text(ops: list, f) -> str:
    """SVG path data for ops (see ``freeform.export.vector``), y negated."""
    out = []
    for op in ops:
        kind = op[0]
        if kind == "Z":
            out.append("Z")
            continue
        p = op[-1]
        xy = f"{f(p.real)} {f(-p.imag)}"
        if kind == "A":
            # world counter-clockwise is clockwise once y is flipped: SVG sweep-flag = 1 − sweep
            r = f(op[1])
            out.append(f"A{r} {r} 0 0 {1 - op[2]} {xy}")
        else:
            out.append(f"{kind}{xy}")
    return "".join(out)


#: what an SVG holds: the drawing as painted (the PNG's), the piece to cut, or a pen's strokes
SVG_MODES = ("paint", "cut", "plot")


def design_svg(
    design: Design,
    look,
    size: tuple[int, int] | None = None,
    window=None,
    mode: str = "paint",
    physical=None,
) -> str:
    """The design drawn with ``look`` (a ``Look``, resolved here once, or its
    ``render.style.resolved.ResolvedStyle``) as SVG text (the PNG's drawing, as vectors).

    size : optional (W, H) pixels; the SVG's ``width``/``height`` are then that size and its
    viewBox the PNG's frame of it (the drawing centred, the margin as the PNG's); a periodic
    design's window keeps its own aspect, the largest box of that size (without a size,
    viewers scale the drawing to fit).
    mode : 'paint' (the drawing), 'cut' (closed outlines, each edge once: ``export.cut``) or
    'plot' (a pen's strokes: ``export.plotter``); the last two are written by
    ``export.workshop``.
    physical : an ``export.workshop.Physical``: the page in millimetres (``export.sheet``),
    the drawing fitted inside.
    """
    if mode not in SVG_MODES:
        raise ValueError(f"svg mode must be one of {', '.join(SVG_MODES)}, not {mode!r}")
    style = resolve_style(look, design.structure)
    periodic = design.periodic and style.look.style != "deviation"
    if not periodic:
        window = drawing_bounds(design, style)
    elif window is None:
        window = design_window(design, style)
    if mode != "paint":
        from freeform.export.workshop import machine_svg

        return machine_svg(design, style, mode, size, physical, window if periodic else None)
    return _paint_svg(design, style, window, size, physical, periodic)


def _paint_svg(design: Design, style, window, size, physical, periodic: bool) -> str:
    """Paint mode's document: the head (world units, or a physical sheet in millimetres that
    the drawing is mapped onto), the background and the painted drawing."""
    look = style.look
    # a periodic design's tile is a pattern; any other window of a wallpaper in paint mode
    # draws one period and its uses (no composition of every copy)
    tile = periodic and look.tile and window == design_window(design, style)
    uses = periodic and not tile
    # the drawing's bounds (bands included), or the part of a periodic design's wallpaper shown,
    # which the root svg's viewport crops
    margin = image_margin(design, style)
    if physical is not None and physical.margin is not None:
        margin = 0.0  # the margin is the sheet's, in millimetres
    box = view_box(window, margin)
    if size is not None and physical is None and not periodic:
        box = _fitted_box(window, size, margin)  # the PNG's frame: its size, the drawing centred
    f = _fmt(max(box[2], box[3]))
    k = None  # pixels of the nominal size per world unit (paint mode: widths as the PNG's)
    if size is not None:
        k = min(size[0] / box[2], size[1] / box[3])
    if physical is None:
        head = _svg_head(design, box, f, k, periodic)
        background = _background_svg(style, box, f)
        drawing = _painted_svg(design, style, window, f, k, box, uses, tile)
        return _document(head, look, background, drawing + _legend(design, style, box, f))
    sheet = _physical_sheet(box, physical)
    k = sheet.scale * physical.dpi / 25.4  # the widths a PNG at the sheet's dpi draws
    page = (0.0, 0.0, sheet.width, sheet.height)  # the background covers the page
    background = _background_svg(style, page, _fmt(max(sheet.width, sheet.height)))
    matrix = " ".join(f"{v:.12g}" for v in sheet.svg_matrix())
    drawing = [
        f'<g transform="matrix({matrix})">',
        *_painted_svg(design, style, window, f, k, box, uses, tile),
        *_legend(design, style, box, f),
        "</g>",
    ]
    return _document(_physical_head(design, sheet, f, periodic), look, background, drawing)


def _document(head: str, look, background: list[str], drawing: list[str]) -> str:
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        head + ">",
        f"<title>freeform rosettes: {look.style}, palette {look.palette}</title>",
        *background,
        *drawing,
        "</svg>",
    ]
    return "\n".join(parts) + "\n"


def _legend(design: Design, style, box, f) -> list[str]:
    """The names of ``--color-by``'s colours in the drawing's corner (``export.legend``), or
    nothing."""
    return legend_svg(legend_entries(design.structure, style), style, box, f)


def _physical_sheet(box, physical):
    """The sheet (``export.sheet``) of a physical size, the viewBox ``box`` (SVG's y) fitted
    inside less the physical margin."""
    from freeform.export.sheet import fit_sheet

    bx, by, bw, bh = box
    return fit_sheet((bx, -(by + bh), bx + bw, -by), physical.size, physical.margin or 0.0)


def _physical_head(design: Design, sheet, f, periodic: bool) -> str:
    """The root ``<svg`` tag (unclosed) of a physical sheet: its size in millimetres and a
    viewBox of the same numbers (one user unit is a millimetre); a periodic design's lattice
    (``data-lattice``, world units)."""
    from freeform.export.sheet import svg_size_attrs

    head = (
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="{INKSCAPE_NS}" '
        f'xmlns:xlink="{XLINK_NS}" {svg_size_attrs(sheet, _fmt(max(sheet.width, sheet.height)))}'
    )
    if periodic:
        lat = design.structure.packing.lattice
        head += f' data-lattice="{f(lat[0, 0])} {f(lat[0, 1])} {f(lat[1, 0])} {f(lat[1, 1])}"'
    return head


def _fitted_box(window, size: tuple[int, int], margin: float) -> tuple[float, ...]:
    """The viewBox (x, y, w, h) that a PNG of ``size`` shows of a drawing with bounds ``window``
    (``render.scene.view.fit_view``: the margin a fraction of the smaller side, the drawing
    centred), so that an SVG written at a size is that size exactly, framed as the PNG."""
    v = fit_view(window, size, margin)
    w, h = size[0] / v.scale, size[1] / v.scale
    cx, cy = v.center
    return (cx - 0.5 * w, -cy - 0.5 * h, w, h)


def _svg_head(design: Design, box, f, k: float | None, periodic: bool) -> str:
    """The root ``<svg`` tag (unclosed): namespaces, the viewBox, a periodic design's lattice
    (``data-lattice``) and, at a nominal size (``k`` pixels per world unit), its width and
    height."""
    bx, by, bw, bh = box
    head = (
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="{INKSCAPE_NS}" '
        f'xmlns:xlink="{XLINK_NS}" '
        f'viewBox="{f(bx)} {f(by)} {f(bw)} {f(bh)}"'
    )
    if periodic:
        lat = design.structure.packing.lattice
        head += f' data-lattice="{f(lat[0, 0])} {f(lat[0, 1])} {f(lat[1, 0])} {f(lat[1, 1])}"'
    if k is not None:
        head += f' width="{f(bw * k)}" height="{f(bh * k)}"'
    return head


def _background_svg(style, box, f) -> list[str]:
    """The background: one rectangle over the viewBox in the style's colour."""
    bx, by, bw, bh = box
    return [
        _layer("background"),
        f'<rect x="{f(bx)}" y="{f(by)}" width="{f(bw)}" height="{f(bh)}" '
        f'fill="{_hex(style.background_rgba)}"/>',
        "</g>",
    ]


def _painted_svg(design: Design, style, window, f, k, box, uses: bool, tile: bool) -> list[str]:
    """What paint mode draws over the background: a wallpaper as one period and its uses, a
    periodic design's tile as a pattern, or the composition's layers (at the widths a PNG of
    the nominal size draws, ``at_nominal``)."""
    if uses:
        return wallpaper_svg(design, style, tuple(window), f, k)
    if tile:
        return _tile_pattern_svg(design, style, f, box, k)
    comp = composition_for(design, style, tuple(window) if design.periodic else None)
    layers = at_nominal(comp.scene(design).layers, k)
    return _drawing_svg(design, style, layers, f, comp.names)


def _drawing_svg(design: Design, style, layers, f, names=None) -> list[str]:
    """The layers' faces and strokes (or the deviation style's polygons and lines), in the
    composition's order, by name: ``pattern`` (faces and strands), ``faces`` (``--show-mode under``:
    the faces apart, beneath the stages), ``show-STAGE`` overlays (``render.scene.overlays``), the
    frame's mask and border (``render.scene.frame``). Colours and widths are the layers' own
    (the composition's, from the resolved ``style``)."""
    if style.look.style == "deviation":
        return _deviation_svg(layers, f)
    names = names or ("pattern",)
    parts = []
    # a hyperbolic design: faces and centre lines as exact arcs (bands keep their pieces)
    hyperbolic = getattr(design.structure, "hyperbolic", False)
    poincare = style.look.model == "poincare"  # (other models: the subdivided pieces)
    geo = len(design.geometry.points) if hyperbolic and poincare else None
    for name, layer in zip(names, layers, strict=True):
        if name in ("pattern", "faces"):  # the motifs (under --show-mode under: faces apart)
            if layer.faces is not None:
                classes = _face_classes(design, layer.faces)
                parts += _faces_svg(layer.faces, layer.points, f, classes, geodesic=geo)
            if layer.stroke is None:
                continue
            if layer.stroke.kind == "lines":
                parts += _lines_svg(layer, f, geodesic=geo)
            else:
                parts += _bands_svg(layer, f)
        elif name == "frame-mask":
            parts += _faces_svg(layer.faces, layer.points, f, None, name="frame-mask")
        elif layer.stroke.kind == "lines":
            parts += _lines_svg(layer, f, name=name, prefix=name)
        else:
            parts += _bands_svg(layer, f, name=name, prefix=name)
    return parts


def wallpaper_svg(design: Design, look, window, f, px_per_world=None) -> list[str]:
    """A periodic design's window as one period in ``<defs>`` (faces, strands) and a
    ``<use>`` of each per period that reaches the window (``render.wallpaper.stamped``'s copies);
    the strokes at the widths of the nominal size's pixels when there is one
    (:func:`at_nominal`). ``look``: a look or its resolved style."""
    from dataclasses import replace

    from freeform.render.wallpaper.stamped import StampedScene

    scene = StampedScene(design, look, window)
    style = scene.style
    layer = scene.period_layer
    copies = svg_copies(scene, window)
    parts = ["<defs>"]
    groups = []
    for name, part in (
        ("faces", replace(layer, stroke=None)),
        ("strands", replace(layer, faces=None)),
    ):
        drawn = _drawing_svg(design, style, list(at_nominal([part], px_per_world)), f)
        if drawn:
            parts += [f'<g id="period-{name}">', *drawn, "</g>"]
            groups.append(name)
    parts.append("</defs>")
    for name in groups:
        parts.append(_layer(f"wallpaper-{name}"))
        parts += [
            f'<use xlink:href="#period-{name}" x="{f(t.real)}" y="{f(-t.imag)}"/>' for t in copies
        ]
        parts.append("</g>")
    return parts


def svg_copies(scene, window) -> np.ndarray:
    """(K,) complex the translations of the periods an SVG of ``window`` draws: those whose
    pieces and faces, grown by the stroke's half-width, reach the window (a still drawing
    needs no margin for τ and θ to move in)."""
    from freeform.engine.packing.torus import translations

    st = scene.period_layer.stroke
    d = st.half_width if st is not None and st.units == "world" else 0.0
    x0, y0, x1, y1 = scene.cell
    return translations(scene.lattice, window, (x0 - d, y0 - d, x1 + d, y1 + d))


def at_nominal(layers, px_per_world: float | None) -> tuple:
    """The layers with their strokes at the widths a PNG of the SVG's nominal size draws
    (``StrokeStyle.at_scale``: lines and outlines at least ``min_px`` of its pixels, a band
    widened to a ribbon or drawn as a line, as ``render.style.band_widths`` says), so that the SVG
    shown at its ``width``/``height`` looks as the PNG does.

    Not for bands with local widths (``--band-width local``): the PNG applies the rule per
    pixel to the local width, but an SVG piece scales its width, outline and gap by one
    factor per point, and the rule at the global width would turn wide local bands (the
    disk's centre) into lines. Those keep their world widths (a doubt: their thinnest
    outlines may then be under a nominal pixel)."""
    from dataclasses import replace

    if px_per_world is None:
        return tuple(layers)
    out = []
    for layer in layers:
        st = getattr(layer, "stroke", None)
        local = (
            st is not None
            and st.kind == "bands"
            and getattr(layer, "width_scale", None) is not None
        )
        out.append(
            layer if st is None or local else replace(layer, stroke=st.at_scale(px_per_world))
        )
    return tuple(out)


def _tile_pattern_svg(design: Design, style, f, box, px_per_world=None) -> list[str]:
    """A periodic design's tile as a ``<pattern>`` (``export.tile``): pattern space is lattice
    coordinates, its tile the unit square, ``patternTransform`` the lattice (y flipped); the
    content is the wallpaper around the cell drawn through the inverse map, clipped by the
    pattern to one cell. A rectangle the size of the viewBox is filled with it; filling any
    other rectangle with ``url(#tile)`` repeats the design without seams."""
    from freeform.export.tile import inverse_matrix, pattern_matrix

    lat = design.structure.packing.lattice
    w1, w2 = complex(*lat[0]), complex(*lat[1])
    corners = np.array([0, w1, w2, w1 + w2])
    grow = 2.0 * drawing_pad(design, style)
    window = (
        corners.real.min() - grow,
        corners.imag.min() - grow,
        corners.real.max() + grow,
        corners.imag.max() + grow,
    )
    layers = at_nominal(composition_for(design, style, window).scene(design).layers, px_per_world)
    m = pattern_matrix(lat)
    inv = inverse_matrix(m)
    mat = lambda v: " ".join(f"{x:.12g}" for v_ in [v] for x in v_)  # noqa: E731
    x, y, w, h = box
    return [
        "<defs>",
        f'<pattern id="tile" patternUnits="userSpaceOnUse" x="0" y="0" width="1" height="1" '
        f'patternTransform="matrix({mat(m)})">',
        f'<rect x="0" y="0" width="1" height="1" fill="{_hex(style.background_rgba)}"/>',
        f'<g transform="matrix({mat(inv)})">',
        *_drawing_svg(design, style, layers, f),
        "</g>",
        "</pattern>",
        "</defs>",
        _layer("tile"),
        f'<rect x="{f(x)}" y="{f(y)}" width="{f(w)}" height="{f(h)}" fill="url(#tile)"/>',
        "</g>",
    ]


def drawing_pad(design: Design, look) -> float:
    """How far (world) the drawing reaches beyond its strands: the band or line half-width
    (``look``: a look or its resolved style)."""
    return resolve_style(look, design.structure).stroke.half_width


def _face_classes(design: Design, faces) -> list[str] | None:
    """The class name (star, petal, other) of each face of the layer: the structure's faces,
    repeated once per stamped period of a wallpaper."""
    kind = design.structure.strands.face_kind
    n = faces.count
    if not len(kind) or n % len(kind):
        return None
    return [FACE_CLASSES[k] for k in np.tile(kind, n // len(kind))]


def _faces_svg(faces, z, f, classes=None, name: str = "faces", geodesic=None) -> list[str]:
    """The faces, one group per face class (``classes (G,)`` names, or by colour when None),
    one ``<path>`` per colour in it, a sub-path per face. ``geodesic``: the design's point count
    T of a hyperbolic design drawn over its subdivided segments (ids ≥ T: points inside
    segments): the faces' sides are written as exact geodesic arcs (``export.geodesic_arcs``)."""
    keep = faces.visible_mask()
    if not keep.any():
        return []
    groups: dict[str, dict[str, list[str]]] = {}
    for g in np.flatnonzero(keep):
        ids = faces.ids[faces.ptr[g] : faces.ptr[g + 1]]
        if geodesic is not None:
            d = _path_text(geodesic_ops(z[ids[ids < geodesic]], True), f)
        else:
            d = "M" + "L".join(f"{f(p.real)} {f(-p.imag)}" for p in z[ids]) + "Z"
        col = _hex(faces.colors[g])
        cls = classes[g] if classes is not None else "all"
        groups.setdefault(cls, {}).setdefault(col, []).append(d)
    parts = [_layer(name, ' stroke="none"')]
    for cls in sorted(groups, key=_class_order):
        parts.append(f'<g id="{name}-{cls}" class="{cls}">')
        parts += [f'<path fill="{c}" d="{"".join(ds)}"/>' for c, ds in sorted(groups[cls].items())]
        parts.append("</g>")
    return parts + ["</g>"]


def _class_order(name: str) -> tuple:
    return (FACE_CLASSES.index(name), "") if name in FACE_CLASSES else (len(FACE_CLASSES), name)


def _strand_paths(layer, f, with_strand: bool = False, geodesic=None) -> list:
    """Path data of every strand of a stroked layer through its run ends, one per strand
    (``with_strand``: ``(strand, data)`` pairs). ``geodesic``: as :func:`_faces_svg`'s, the
    strands written as exact geodesic arcs between the design's points."""
    z = layer.points
    if geodesic is not None:
        return _geodesic_paths(layer, f, with_strand, geodesic)
    runs = split_bent(layer.net, layer.runs, z)  # where the fallback bent strands
    if not runs.count:
        return []
    starts = np.flatnonzero(np.r_[True, runs.strand[1:] != runs.strand[:-1]])
    ends = np.r_[starts[1:], runs.count]
    out = []
    for s0, s1 in zip(starts, ends, strict=True):
        closed = bool(layer.net.closed[runs.strand[s0]])
        ids = list(runs.a[s0:s1]) + ([] if closed else [runs.b[s1 - 1]])
        q = z[np.asarray(ids)]
        d = "M" + "L".join(f"{f(p.real)} {f(-p.imag)}" for p in q) + ("Z" if closed else "")
        out.append((int(runs.strand[s0]), d) if with_strand else d)
    return out


def _geodesic_paths(layer, f, with_strand: bool, n_points: int) -> list:
    """The strands of a hyperbolic design's layer through the design's own points (ids below
    ``n_points``), each step an exact geodesic arc."""
    net, z = layer.net, layer.points
    out = []
    for s in range(net.count):
        ids = net.ids[net.ptr[s] : net.ptr[s + 1]]
        d = _path_text(geodesic_ops(z[ids[ids < n_points]], bool(net.closed[s])), f)
        out.append((s, d) if with_strand else d)
    return out


def _lines_svg(layer, f, name: str = "strands", prefix: str = "strand", geodesic=None) -> list[str]:
    st = layer.stroke
    width = f(2 * st.half_width)
    # a width in pixels (overlays) stays that wide at any zoom
    px = ' vector-effect="non-scaling-stroke"' if st.units == "px" else ""
    parts = [
        _layer(
            name,
            f' fill="none" stroke="{_paint(st.color)}" stroke-width="{width}" '
            f'stroke-linejoin="miter" stroke-miterlimit="{st.miter_limit:g}" '
            f'stroke-linecap="{st.cap}"{px}',
        )
    ]
    parts += [
        f'<path id="{prefix}-{s}" d="{d}"/>'
        for s, d in _strand_paths(layer, f, with_strand=True, geodesic=geodesic)
    ]
    parts.append("</g>")
    return parts


def _bands_svg(layer, f, name: str = "bands", prefix: str = "strand") -> list[str]:
    """Interlaced bands: one group per strand (``id="strand-S"``), holding its band body in the
    outline colour and its core in the fill colour on top; the core is ``o`` inside the body
    on the long sides and across open ends, and stops ``gap`` beyond the over band at a cut
    (the body there: inside the over band's outline, or at the gap with ``gap_fill under``).
    No strand's body reaches another strand's core, so the groups may be drawn in any order
    and each can be selected and recoloured on its own."""
    st = layer.stroke
    w, o, h = st.half_width, st.outline, st.half_width + st.gap
    runs = split_bent(layer.net, layer.runs, layer.points)  # where the fallback bent strands
    pieces = strand_pieces(layer.net, runs, layer.points, w, st.miter_limit, layer.width_scale)
    fill = _paint(st.fills[0])
    outline = _paint(st.outline_color)
    by_strand: dict[int, tuple[list, list]] = {}
    for pc in pieces:
        body, core = by_strand.setdefault(pc.strand, ([], []))
        inset = -_seam_overlap(pc, w) if layer.net.seams else o
        if o >= w:  # all outline (a band too dense for a ribbon at the nominal size): a line
            body.append(_path_text(_ccw(region_path(pc, -w, w, st.band_cut, half_width=w)), f))
        elif o > 0:
            body.append(_path_text(_ccw(region_path(pc, -w, w, st.band_cut, half_width=w)), f))
            core.append(
                _path_text(_ccw(region_path(pc, -(w - o), w - o, h, inset=inset, half_width=w)), f)
            )
        else:
            core.append(_path_text(_ccw(region_path(pc, -w, w, h, half_width=w)), f))
    parts = [_layer(name, ' stroke="none"')]
    for s in sorted(by_strand):
        body, core = by_strand[s]
        parts.append(f'<g id="{prefix}-{s}" class="{prefix}">')
        if body:
            parts.append(f'<path class="outline" fill="{outline}" d="{"".join(body)}"/>')
        if core:
            parts.append(f'<path class="band" fill="{fill}" d="{"".join(core)}"/>')
        parts.append("</g>")
    parts.append("</g>")
    return parts


def _seam_overlap(piece, half_width: float) -> float:
    """How far a band's core runs on past a seam (a wallpaper's piece, which the next copy's
    piece continues, straight): an open end is closed by the outline, a seam is not, and the two
    cores overlap there so that a rasteriser's anti-aliasing leaves no line between them (two
    abutting edges each half covering a pixel let a quarter of what lies beneath through). A
    half-width, at most half the way to the strand's next vertex, where a crossing's gap may
    begin."""
    pts = piece.points
    if piece.ring or len(pts) < 2:
        return 0.0
    half = min(abs(pts[1] - pts[0]), abs(pts[-1] - pts[-2]))
    return min(half_width, 0.5 * half)


def _ccw(ops: list) -> list:
    """The path with its first sub-path counter-clockwise (world), so that overlapping pieces of
    one colour unite under the nonzero rule (a ring's hole keeps the opposite orientation)."""
    sub, cur = [], []
    for op in ops:
        cur.append(op)
        if op[0] == "Z":
            sub.append(cur)
            cur = []
    if cur:
        sub.append(cur)
    if not sub:
        return ops
    pts = [op[-1] for op in sub[0] if op[0] != "Z"]
    area = sum(cross(pts[i - 1], pts[i]) for i in range(len(pts)))
    if area >= 0:
        return ops
    out = []
    for s in sub:
        body = [op for op in s if op[0] != "Z"]
        out += [("M", body[-1][-1]), *_reverse(body), ("Z",)]
    return out


def _deviation_svg(layers, f) -> list[str]:
    """The deviation style's layers: polygons (filled, outlined) and the motif lines."""
    polygons, lines = layers
    faces, z, st = polygons.faces, polygons.points, polygons.stroke
    parts = [
        f'<g stroke="{_paint(st.color)}" stroke-width="{f(2 * st.half_width)}" '
        'stroke-linejoin="round">'
    ]
    for g in range(faces.count):
        q = z[faces.ids[faces.ptr[g] : faces.ptr[g + 1]]]
        pts = " ".join(f"{f(p.real)},{f(-p.imag)}" for p in q)
        parts.append(f'<polygon points="{pts}" fill="{_hex(faces.colors[g])}"/>')
    parts.append("</g>")
    d = "".join(_strand_paths(lines, f))
    st = lines.stroke
    parts.append(
        f'<path d="{d}" fill="none" stroke="{_paint(st.color)}" '
        f'stroke-width="{f(2 * st.half_width)}" stroke-linecap="round" stroke-linejoin="round"/>'
    )
    return parts
