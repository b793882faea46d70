"""SVG output: the viewBox fits the design (plus a margin), strokes are in the same user units.

SVG's y axis points down; world y points up, so y is negated on output.
"""

from __future__ import annotations

import numpy as np

from .engine.design import Design


def view_box(bounds, margin: float) -> tuple[float, float, float, float]:
    """(x, y, w, h) in SVG units for world bounds (xmin, ymin, xmax, ymax) and a margin
    given as a fraction of the larger side."""
    x0, y0, x1, y1 = bounds
    pad = margin * max(x1 - x0, y1 - y0, 1e-12)
    return (x0 - pad, -y1 - pad, (x1 - x0) + 2 * pad, (y1 - y0) + 2 * pad)


def _fmt(scale: float):
    digits = max(0, int(np.ceil(-np.log10(scale * 1e-5))))
    return lambda v: f"{v:.{digits}f}".rstrip("0").rstrip(".") if digits else f"{v:.0f}"


def stroke_width(design: Design, fraction: float = 0.03) -> float:
    """A line width that reads well at any zoom: a fraction of the median rosette radius."""
    s = design.structure
    r = s.packing.radii[s.kept]
    return float(fraction * np.median(r)) if len(r) else 1.0


def lines_svg(
    design: Design,
    *,
    width: float | None = None,
    color: str = "#1b1b3a",
    background: str | None = "#f7f1e3",
    margin: float = 0.03,
) -> str:
    """The line drawing as SVG text: one path of segments (or polylines, when given)."""
    bx, by, bw, bh = view_box(design.bounds(), margin)
    w = width if width is not None else stroke_width(design)
    f = _fmt(max(bw, bh))
    seg = design.segments
    d = " ".join(f"M{f(a)} {f(-b)}L{f(c)} {f(-e)}" for a, b, c, e in seg)
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{f(bx)} {f(by)} {f(bw)} {f(bh)}">',
    ]
    if background:
        parts.append(
            f'<rect x="{f(bx)}" y="{f(by)}" width="{f(bw)}" height="{f(bh)}" fill="{background}"/>'
        )
    parts.append(
        f'<path d="{d}" fill="none" stroke="{color}" stroke-width="{f(w)}" '
        'stroke-linecap="round" stroke-linejoin="round"/>'
    )
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def design_svg(design: Design, look) -> str:  # placeholder until the styled writer lands
    # --- quality branch: the deviation style has its own writer
    if getattr(look, "style", None) == "deviation":
        from .quality.draw import deviation_svg

        return deviation_svg(design, look)
    # --- end quality branch
    return lines_svg(design)
