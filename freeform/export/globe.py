"""A design on the sphere as a picture: the PNG of a view (``--view LON,LAT``, perspective, the
GPU's ``render.globe.draw``) and the SVG of the visible hemisphere (orthographic, CPU).

Which designs: a design on the sphere (``engine.design.sphere``: its point table is
``geometry.points3``, unit vectors), or a plane or disk design *lifted* onto the sphere by
inverse stereographic projection (the unit disk onto a hemisphere; a plane design scaled so its
rosettes' mean distance from their centroid is 1): a conformal picture of any design as a
globe, which is also how the drawing is tested on designs whose geometry the tests know.

The SVG is in pixels (viewBox 0 0 W H, y down) with the groups of ``export.svg``: background,
the globe's body (a circle), faces (one path per colour, a sub-path per face, each clipped to
the front hemisphere), strands (one path per visible stretch of a strand). A strand segment
crossing the horizon is cut where its great-circle arc meets it, so nothing of the back
hemisphere is written. Every width is foreshortened as in the PNG (sqrt of the projection's
area scale: a band narrows toward the rim), in steps of one stroke width per group. Interlaced
bands are two strokes of the strands' centre lines (the band in its outline colour, the core
inside it in its fill), each strand cut short on either side of
the crossings where it is under, by the band's half-width and the gap, measured along it on the
sphere (butt ends, so the gap is square to the under band, not parallel to the over one as in
the plane's band geometry, ``export.vector``).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.params import DISK_GEOMETRIES
from freeform.render.globe.view import GlobeView, stereographic_lift
from freeform.render.style.look import Look


def globe_points(design) -> tuple[object, np.ndarray]:
    """``(strands, points3 (P, 3))`` of a design drawn as a globe: a sphere design's own unit
    vectors, or a plane or disk design lifted (see the module docstring)."""
    geo = design.geometry
    if design.is_globe:
        return design.structure.strands, np.asarray(geo.points3, dtype=np.float64)
    return design.structure.strands, lifted(design)


def lifted(design) -> np.ndarray:
    """``(P, 3)``: a plane or disk design's point table on the sphere (inverse stereographic
    projection of the complex conjugate, so that a design seen from outside is not mirrored)."""
    z = np.asarray(design.geometry.points, dtype=np.complex128)
    if getattr(design.params, "geometry", "plane") not in DISK_GEOMETRIES:
        c = design.structure.packing.centers
        if len(c):
            w = c[:, 0] + 1j * c[:, 1]
            m = w.mean()
            z = (z - m) / max(float(np.abs(w - m).mean()), 1e-12)
    return stereographic_lift(np.conj(z))


def globe_style(design, look):
    """``(strands, points3, style)``: what a still of ``design`` as a globe draws, its look
    resolved once for the globe (``render.style.resolved.resolve_globe_style``: ℓ measured on
    the sphere); a ``ResolvedStyle`` given is used as it is."""
    from freeform.render.globe.draw import globe_ell
    from freeform.render.style.resolved import ResolvedStyle, resolve_globe_style

    strands, p3 = globe_points(design)
    ell = look.ell if isinstance(look, ResolvedStyle) else globe_ell(strands, p3)
    return strands, p3, resolve_globe_style(look, strands, ell)


def globe_image(design, look, view: GlobeView, ctx=None) -> np.ndarray:
    """The globe as ``(H, W, 4) uint8`` (row 0 the top, straight alpha), headless; ``look``: a
    ``Look`` or its globe's resolved style."""
    from freeform.render.globe.deviation import globe_face_colors
    from freeform.render.globe.draw import globe_straight, render_globe

    strands, p3, style = globe_style(design, look)
    return render_globe(
        strands,
        p3,
        style,
        view,
        ctx=ctx,
        straight=globe_straight(design.structure),
        colors=globe_face_colors(design, style),
    )


def write_globe_png(design, look: Look, path, view: GlobeView, ctx=None) -> None:
    """The globe's PNG, written atomically (opaque: RGB)."""
    from freeform.engine.io.atomic import atomic_open
    from freeform.render.png import PngWriter

    img = globe_image(design, look, view, ctx)
    w, h = view.size
    with atomic_open(path) as fh:
        writer = PngWriter(fh, w, h, 3)
        writer.write_rows(np.ascontiguousarray(img[..., :3]))
        writer.close()


# ---------------------------------------------------------------------------------- SVG ---


def strand_polylines(points3, ptr, ids, closed, cuts=(), delta: float = 0.0):
    """Every strand as ``(V, 3)`` unit vectors and its closed flag, cut at the strand vertices
    ``cuts`` (indices into ``ids``: the crossings where a strand is under) with a gap of
    ``delta`` radians along the strand on either side: the pieces between cuts are open."""
    p = np.asarray(points3, dtype=np.float64)
    cut = {int(c) for c in cuts}
    out: list[tuple[np.ndarray, bool]] = []
    for s in range(len(ptr) - 1):
        lo, hi = int(ptr[s]), int(ptr[s + 1])
        v = p[ids[lo:hi]]
        ks = [k for k in range(hi - lo) if lo + k in cut]
        if not ks or len(v) < 2:
            out.append((v, bool(closed[s])))
            continue
        if closed[s]:  # walk from the first cut round to it again
            v = np.vstack([v[ks[0] :], v[: ks[0] + 1]])
            ks = [k - ks[0] for k in ks] + [len(v) - 1]
        else:
            ks = [0, *ks] if ks[0] != 0 else ks
            ks = ks + [len(v) - 1] if ks[-1] != len(v) - 1 else ks
        for a, b in zip(ks[:-1], ks[1:], strict=True):
            start = _along(v[a], v[a + 1], delta) if (a > 0 or closed[s]) else v[a]
            end = _along(v[b], v[b - 1], delta) if (b < len(v) - 1 or closed[s]) else v[b]
            if b - a == 1 and float(np.dot(v[a + 1] - v[a], end - start)) <= 0:
                continue  # a segment shorter than its two gaps: nothing left of it
            out.append((np.vstack([start, v[a + 1 : b], end]), False))
    return out


def _along(a: np.ndarray, b: np.ndarray, d: float) -> np.ndarray:
    """The point ``d`` radians from a toward b on their arc (at most b)."""
    ang = float(np.arccos(np.clip(np.dot(a, b), -1.0, 1.0)))
    if ang <= 1e-15:
        return a.copy()
    t = min(d / ang, 1.0)
    return (np.sin((1 - t) * ang) * a + np.sin(t * ang) * b) / np.sin(ang)


def front_pieces(polylines, rotation: np.ndarray) -> list[np.ndarray]:
    """The visible stretches of polylines ``[(V, 3) unit vectors, closed]`` for an orthographic
    view: ``(m, 3)`` view-coordinate polylines (z >= 0), a segment crossing the horizon cut where
    its great-circle arc meets it (the normalised point of its chord at z = 0)."""
    rot = np.asarray(rotation)
    out: list[np.ndarray] = []
    for world, closed in polylines:
        if len(world) < 2:
            continue
        v = world @ rot.T
        if closed:
            v = np.vstack([v, v[:1]])
        front = v[:, 2] >= 0
        if front.all():
            out.append(v)
            continue
        if closed and front.any():  # start the walk at a hidden vertex: no piece is split
            k = int(np.flatnonzero(~front[:-1])[0])
            v = np.vstack([v[k:-1], v[: k + 1]])
            front = v[:, 2] >= 0
        piece: list[np.ndarray] = []
        for i in range(len(v)):
            if front[i]:
                if not piece and i > 0:  # entering: the horizon point before
                    piece.append(_horizon(v[i - 1], v[i]))
                piece.append(v[i])
            elif piece:  # leaving: the horizon point after, and the piece ends
                piece.append(_horizon(v[i - 1], v[i]))
                out.append(np.array(piece))
                piece = []
        if len(piece) >= 2:
            out.append(np.array(piece))
    return out


def _horizon(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The point where the arc a → b (one in front, one behind) meets z = 0."""
    t = a[2] / (a[2] - b[2])
    p = a + t * (b - a)
    p[2] = 0.0
    return p / max(float(np.linalg.norm(p)), 1e-300)


def clip_front(poly: np.ndarray) -> np.ndarray:
    """A face ``(m, 3)`` (view coordinates) clipped to z >= 0 (Sutherland–Hodgman on its
    chords, new vertices on the horizon); ``(0, 3)`` when nothing is in front."""
    out = []
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if a[2] >= 0:
            out.append(a)
        if (a[2] >= 0) != (b[2] >= 0):
            out.append(_horizon(a, b) if a[2] >= 0 else _horizon(b, a))
    return np.array(out).reshape(-1, 3)


#: the largest sag (px) of an SVG polyline's edge below its great circle
SVG_SAG_PX = 0.25
#: widths an SVG globe's strands are drawn at, from the rim to the centre (``foreshortened``)
FORESHORTENING_LEVELS = 24


def globe_svg(design, look, view: GlobeView) -> str:
    """The visible hemisphere of ``view`` (made orthographic) as SVG text, in pixels; ``look``:
    a ``Look`` (resolved once) or its globe's resolved style."""
    from freeform.export.svg import _fmt
    from freeform.render.globe.dense import chord_arc

    view = GlobeView(view.size, view.rotation, np.inf, view.radius_px, view.center_px)
    strands, p3, style = globe_style(design, look)
    w, h = view.size
    cx, cy = view.center_px[0], h - view.center_px[1]
    R = view.radius_px
    f = _fmt(max(w, h))

    def xy(v: np.ndarray) -> str:
        return "L".join(f"{f(cx + R * p[0])} {f(cy - R * p[1])}" for p in v)

    q = p3 @ view.rotation.T
    # a coarse globe's long edges follow their great circles: no chord sags a quarter pixel
    arc_px = chord_arc(R, SVG_SAG_PX)
    parts = _globe_head_svg(style, view, f)
    if style.look.style in ("filled", "interlaced", "deviation") and style.look.fill_faces:
        parts += _globe_faces_svg(design, style, strands, q, arc_px, xy)
    parts += _globe_strands_svg(style, strands, p3, view, arc_px, xy, f)
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def _globe_head_svg(style, view: GlobeView, f) -> list[str]:
    """The root tag, the title, the background and the globe's body (a circle, rimmed a
    little darker than the background)."""
    from freeform.export.svg import _hex, _layer, _paint

    w, h = view.size
    cx, cy, R = view.center_px[0], h - view.center_px[1], view.radius_px
    bg, look = style.background, style.look
    return [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/'
        f'namespaces/inkscape" viewBox="0 0 {w} {h}" width="{w}" height="{h}">',
        f"<title>freeform rosettes on the sphere: {look.style}, palette {look.palette}</title>",
        _layer("background"),
        f'<rect x="0" y="0" width="{w}" height="{h}" fill="{_paint(bg)}"/>',
        "</g>",
        _layer("globe"),
        f'<circle cx="{f(cx)}" cy="{f(cy)}" r="{f(R)}" fill="{_paint(bg)}" '
        f'stroke="{_hex(tuple(0.82 * c for c in style.background_rgba[:3]) + (1.0,))}" '
        f'stroke-width="{f(0.004 * R)}"/>',
        "</g>",
    ]


def _globe_faces_svg(design, style, strands, q: np.ndarray, arc_px: float, xy) -> list[str]:
    """The faces clipped to the front hemisphere (``q (P, 3)``: view coordinates), one path per
    colour; faces in the background colour are left out, as in the plane."""
    from freeform.export.svg import _hex, _layer
    from freeform.render.globe.dense import follow_arcs
    from freeform.render.globe.deviation import globe_face_colors

    colors = globe_face_colors(design, style, hide_background=True)  # the deviation style's
    if colors is None:
        colors = style.faces_without_background()
    st = strands
    groups: dict[str, list[str]] = {}
    for g in np.flatnonzero(colors[:, 3] > 0):
        ring = follow_arcs(q[st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]], True, arc_px)
        poly = clip_front(ring)
        if len(poly) >= 3:
            groups.setdefault(_hex(colors[g]), []).append("M" + xy(poly) + "Z")
    parts = [_layer("faces", ' stroke="none"')]
    parts += [f'<path fill="{c}" d="{"".join(ds)}"/>' for c, ds in sorted(groups.items())]
    parts.append("</g>")
    return parts


def _globe_strands_svg(style, strands, p3, view: GlobeView, arc_px: float, xy, f) -> list[str]:
    """The strands' visible stretches: lines, or bands as two strokes of their centre lines
    (the band in its outline colour, the core inside it in its fill), each strand stopping short
    of the over band at its unders (see the module docstring)."""
    from freeform.export.svg import _layer, _paint
    from freeform.render.globe.dense import follow_arcs

    st, stroke, R = strands, style.stroke, view.radius_px
    cuts, delta = (), 0.0
    if stroke.kind == "bands":  # each strand stops short of the over band at its unders
        cuts = np.asarray(st.ptr)[np.asarray(st.under)[:, 0]] + np.asarray(st.under)[:, 1]
        hw_px = max(stroke.half_width * R, 0.5 * stroke.min_px)
        delta = (hw_px + stroke.gap * R) / R  # radians: the over band's half-width, the gap
    polys = strand_polylines(p3, st.ptr, st.ids, st.closed, cuts, delta)
    polys = [(follow_arcs(v, c, arc_px), c) for v, c in polys]
    by_k = foreshortened(front_pieces(polys, view.rotation))
    if stroke.kind == "bands":  # the band: its outline colour, the fill inside
        hw = max(stroke.half_width * R, 0.5 * stroke.min_px)
        core = max(hw - max(stroke.outline * R, stroke.min_px), 0.0)
        layers = [
            ("bands-outline", stroke.outline_color, 2 * hw),
            ("bands", stroke.fills[0], 2 * core),
        ]
    else:
        layers = [("strands", stroke.color, max(2 * stroke.half_width * R, stroke.min_px))]
    parts = []
    for name, color, width in layers:
        if width <= 0:
            continue
        parts.append(
            _layer(
                name,
                f' fill="none" stroke="{_paint(color)}" stroke-width="{f(width)}" '
                f'stroke-linejoin="round" stroke-linecap="butt"',
            )
        )
        for k, stretches in by_k:  # each width foreshortened as the PNG's (globe.glsl)
            parts.append(f'<g stroke-width="{f(width * k)}">')
            parts += ['<path d="M' + xy(v) + '"/>' for v in stretches]
            parts.append("</g>")
        parts.append("</g>")
    return parts


def foreshortened(pieces: list[np.ndarray], levels: int = FORESHORTENING_LEVELS):
    """The visible stretches ``(m, 3)`` (view coordinates) grouped by the foreshortening of a
    width drawn there: ``[(k, [(n, 3) stretch, ...]), ...]``, k increasing.

    Orthographically, a width on the unit sphere at a point whose view coordinate is z is drawn
    sqrt(z) times as wide (the square root of the projection's area scale, as the PNG's
    ``globe_k``). An SVG stroke has one width, so each stretch is split into runs of segments
    whose midpoint's k rounds to one of ``levels`` values; consecutive runs share their boundary
    segment, so that the strokes overlap there instead of leaving a notch at a turn."""
    groups: dict[int, list[np.ndarray]] = {}
    for v in pieces:
        mid = 0.5 * (v[1:] + v[:-1])
        z = np.clip(mid[:, 2] / np.maximum(np.linalg.norm(mid, axis=1), 1e-12), 0.0, 1.0)
        level = np.maximum(np.ceil(np.sqrt(z) * levels), 1).astype(int)
        starts = np.flatnonzero(np.r_[True, level[1:] != level[:-1]])
        ends = np.r_[starts[1:], len(level)]
        for a, b in zip(starts, ends, strict=True):
            lo = max(a - 1, 0)  # the previous run's last segment too
            groups.setdefault(int(level[a]), []).append(v[lo : b + 1])
    return [(lv / levels, groups[lv]) for lv in sorted(groups)]


__all__ = [
    "clip_front",
    "front_pieces",
    "strand_polylines",
    "globe_image",
    "globe_points",
    "globe_style",
    "globe_svg",
    "lifted",
    "write_globe_png",
]
