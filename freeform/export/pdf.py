"""PDF: any of the SVG writer's documents as a vector PDF page (svgelements reads it, reportlab
draws it).

The PDF is the SVG's drawing, element for element, so that the two never disagree: the SVG text
(``export.svg.design_svg``, any mode) is parsed by svgelements, with every transform applied
and every ``<use>`` expanded, and each shape drawn by reportlab's canvas as a path: moves,
lines, cubic Béziers (an SVG arc becomes cubics), closes; its fill (with the fill rule and the
opacity), its stroke (width, joins, caps, mitre limit). A hairline (``vector-effect``
``non-scaling-stroke``) is drawn at PDF's line width 0, the thinnest line the device can show,
which is what laser drivers read as a cut. The page is the SVG's width and height: millimetres
on a physical sheet (``export.sheet``), CSS pixels (96 per inch) otherwise.

A periodic design's tile (``--tile``, an SVG ``<pattern>``) is not drawn: svgelements does not
expand patterns, so the command line refuses ``--tile`` with a PDF.

reportlab is an optional dependency (``pip install '.[workshop]'`` in a checkout).
"""

from __future__ import annotations

import io

#: points per CSS pixel (svgelements measures in pixels at 96 per inch; PDF in points)
PT_PER_PX = 72.0 / 96.0
JOINS = {"miter": 0, "round": 1, "bevel": 2}
CAPS = {"butt": 0, "round": 1, "square": 2}


def svg_pdf(svg_text: str, title: str = "freeform rosettes") -> bytes:
    """The bytes of a one-page PDF drawing the SVG document ``svg_text``."""
    import svgelements as se
    from reportlab.pdfgen import canvas

    doc = se.SVG.parse(io.StringIO(svg_text), reify=True, ppi=96.0)
    w_px, h_px = float(doc.width), float(doc.height)
    out = io.BytesIO()
    c = canvas.Canvas(out, pagesize=(w_px * PT_PER_PX, h_px * PT_PER_PX), invariant=1)
    c.setTitle(title)
    c.setCreator("freeform rosettes")
    c.transform(PT_PER_PX, 0, 0, -PT_PER_PX, 0, h_px * PT_PER_PX)  # SVG pixels, y down
    for el in doc.elements():
        if isinstance(el, se.Shape) and not isinstance(el, se.Group):
            _draw(c, el)
    c.showPage()
    c.save()
    return out.getvalue()


def _draw(c, el) -> None:
    """One shape: its path, filled and stroked as its attributes say."""
    import svgelements as se
    from reportlab.pdfgen.canvas import FILL_EVEN_ODD, FILL_NON_ZERO

    fill, stroke = el.fill, el.stroke
    has_fill = fill is not None and fill.value is not None and fill.alpha > 0
    has_stroke = stroke is not None and stroke.value is not None and stroke.alpha > 0
    if not (has_fill or has_stroke):
        return
    path = se.Path(el)
    path.approximate_arcs_with_cubics()
    p = c.beginPath()
    empty = True
    for seg in path:
        if isinstance(seg, se.Move):
            p.moveTo(seg.end.x, seg.end.y)
            empty = False
        elif isinstance(seg, se.Close):
            p.close()
        elif isinstance(seg, se.Line):
            p.lineTo(seg.end.x, seg.end.y)
        elif isinstance(seg, se.CubicBezier):
            p.curveTo(seg.control1.x, seg.control1.y, seg.control2.x, seg.control2.y, *seg.end)
        elif isinstance(seg, se.QuadraticBezier):
            s, q, e = seg.start, seg.control, seg.end
            p.curveTo(
                s.x + 2 / 3 * (q.x - s.x),
                s.y + 2 / 3 * (q.y - s.y),
                e.x + 2 / 3 * (q.x - e.x),
                e.y + 2 / 3 * (q.y - e.y),
                e.x,
                e.y,
            )
    if empty:
        return
    if has_fill:
        c.setFillColorRGB(fill.red / 255, fill.green / 255, fill.blue / 255, fill.alpha / 255)
    if has_stroke:
        c.setStrokeColorRGB(
            stroke.red / 255, stroke.green / 255, stroke.blue / 255, stroke.alpha / 255
        )
        hairline = el.values.get("vector-effect") == "non-scaling-stroke"
        c.setLineWidth(0 if hairline else float(el.stroke_width or 0.0))
        c.setLineJoin(JOINS.get(el.values.get("stroke-linejoin", "miter"), 0))
        c.setLineCap(CAPS.get(el.values.get("stroke-linecap", "butt"), 0))
        c.setMiterLimit(float(el.values.get("stroke-miterlimit", 4)))
    mode = FILL_EVEN_ODD if el.values.get("fill-rule") == "evenodd" else FILL_NON_ZERO
    c.drawPath(p, stroke=int(has_stroke), fill=int(has_fill), fillMode=mode)


__all__ = ["svg_pdf"]
