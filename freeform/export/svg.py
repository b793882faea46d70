"""SVG output: the same drawing as the PNG, as vectors in world units.

It writes the layers of the same composition (``freeform.render.compose``) that the PNG and the
viewer draw, in the same order.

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
"""

from __future__ import annotations

import numpy as np

from freeform.engine.design import Design
from freeform.export.vector import _reverse, region_path, strand_pieces
from freeform.render.compose import (
    background_color,
    composition_for,
    design_window,
    drawing_bounds,
    image_margin,
)
from freeform.render.runs import split_bent
from freeform.render.scene import rgba


def view_box(bounds, margin: float) -> tuple[float, float, float, float]:
    """(x, y, w, h) in SVG units for world bounds (xmin, ymin, xmax, ymax) and a margin given as
    a fraction of the smaller image side (as ``freeform.render.view.fit_view`` uses it)."""
    x0, y0, x1, y1 = bounds
    m = min(max(margin, 0.0), 0.49)
    pad = m * max(x1 - x0, y1 - y0, 1e-12) / (1.0 - 2.0 * m)
    return (x0 - pad, -y1 - pad, (x1 - x0) + 2 * pad, (y1 - y0) + 2 * pad)


def _fmt(scale: float):
    """A number formatter with about 1e-6 of ``scale`` resolution (deterministic text)."""
    digits = max(0, int(np.ceil(-np.log10(max(scale, 1e-300) * 1e-6))))

    def f(v: float) -> str:
        text = f"{v:.{digits}f}"
        if "." in text:
            text = text.rstrip("0").rstrip(".")
        return "0" if text in ("-0", "") else text

    return f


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


def design_svg(design: Design, look, size: tuple[int, int] | None = None, window=None) -> str:
    """The design drawn with ``look`` as SVG text (the PNG's drawing, as vectors).

    size : optional (W, H) pixels; the SVG's ``width``/``height`` are then the largest box of
    that size with the viewBox's aspect (without it, viewers scale the drawing to fit).
    """
    look = look.validated()
    bg = rgba(background_color(look))
    periodic = design.periodic and look.style != "deviation"
    if not periodic:
        window = drawing_bounds(design, look)
    elif window is None:
        window = design_window(design, look)
    layers = composition_for(design, look, tuple(window) if periodic else None).scene(design).layers
    # the drawing's bounds (bands included), or the part of a periodic design's wallpaper shown,
    # which the root svg's viewport crops
    bx, by, bw, bh = view_box(window, image_margin(design, look))
    f = _fmt(max(bw, bh))
    head = f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{f(bx)} {f(by)} {f(bw)} {f(bh)}"'
    if periodic:
        lat = design.structure.packing.lattice
        head += f' data-lattice="{f(lat[0, 0])} {f(lat[0, 1])} {f(lat[1, 0])} {f(lat[1, 1])}"'
    if size is not None:
        k = min(size[0] / bw, size[1] / bh)
        head += f' width="{f(bw * k)}" height="{f(bh * k)}"'
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        head + ">",
        f"<title>freeform rosettes: {look.style}, palette {look.palette}</title>",
        f'<rect x="{f(bx)}" y="{f(by)}" width="{f(bw)}" height="{f(bh)}" fill="{_hex(bg)}"/>',
    ]
    if look.style == "deviation":
        parts += _deviation_svg(layers, f)
    else:
        (layer,) = layers
        if layer.faces is not None:
            parts += _faces_svg(layer.faces, layer.points, f)
        if layer.stroke.kind == "lines":
            parts += _lines_svg(layer, f)
        else:
            parts += _bands_svg(layer, f)
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def _faces_svg(faces, z, f) -> list[str]:
    vis = faces.visible()
    if not vis.count:
        return []
    cols = [_hex(c) for c in vis.colors]
    by_color: dict[str, list[str]] = {}
    for g in range(vis.count):
        q = z[vis.ids[vis.ptr[g] : vis.ptr[g + 1]]]
        d = "M" + "L".join(f"{f(p.real)} {f(-p.imag)}" for p in q) + "Z"
        by_color.setdefault(cols[g], []).append(d)
    return (
        ['<g id="faces" stroke="none">']
        + [f'<path fill="{c}" d="{"".join(ds)}"/>' for c, ds in sorted(by_color.items())]
        + ["</g>"]
    )


def _strand_paths(layer, f) -> list[str]:
    """Path data of every strand of a stroked layer through its run ends, one per strand."""
    z = layer.points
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
        out.append("M" + "L".join(f"{f(p.real)} {f(-p.imag)}" for p in q) + ("Z" if closed else ""))
    return out


def _lines_svg(layer, f) -> list[str]:
    st = layer.stroke
    width = f(2 * st.half_width)
    parts = [
        f'<g id="strands" fill="none" stroke="{_paint(st.color)}" stroke-width="{width}" '
        f'stroke-linejoin="miter" stroke-miterlimit="{st.miter_limit:g}" '
        f'stroke-linecap="{st.cap}">'
    ]
    parts += [f'<path d="{d}"/>' for d in _strand_paths(layer, f)]
    parts.append("</g>")
    return parts


def _bands_svg(layer, f) -> list[str]:

    st = layer.stroke
    w, o, h = st.half_width, st.outline, st.half_width + st.gap
    runs = split_bent(layer.net, layer.runs, layer.points)  # where the fallback bent strands
    pieces = strand_pieces(layer.net, runs, layer.points, w, st.miter_limit)
    fill = _paint(st.fills[0])
    outline = _paint(st.outline_color)
    body, core, strips = [], [], []
    for pc in pieces:
        if st.gap_fill == "outline" and o > 0:
            body.append(_path_text(_ccw(region_path(pc, -w, w, st.band_cut)), f))
            core.append(_path_text(_ccw(region_path(pc, -(w - o), w - o, h)), f))
        else:
            core.append(_path_text(_ccw(region_path(pc, -(w - 0.5 * o), w - 0.5 * o, h)), f))
            if o > 0:
                strips.append(_path_text(_ccw(region_path(pc, w - o, w, h)), f))
                strips.append(_path_text(_ccw(region_path(pc, -w, -(w - o), h)), f))
    parts = ['<g id="bands" stroke="none">']
    if body:
        parts.append(f'<path fill="{outline}" d="{"".join(body)}"/>')
    parts.append(f'<path fill="{fill}" d="{"".join(core)}"/>')
    if strips:
        parts.append(f'<path fill="{outline}" d="{"".join(strips)}"/>')
    parts.append("</g>")
    return parts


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
    area = sum((pts[i - 1].conjugate() * pts[i]).imag for i in range(len(pts)))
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
