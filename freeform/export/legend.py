"""The legend of ``--color-by order|size`` (``--legend``): a swatch and a label per colour, in
the top-left corner of a PNG (drawn with Pillow over the rendered image) or of an SVG (a group
of rectangles and text, its own layer).

Its entries come from ``render.style.per_rosette.rosette_legend``: every order, or a few radii
from the smallest rosette's to the largest's. The box is the background colour, its text the
palette's line colour (the colour drawn over the background, legible by the palette's own
contrast rule), sized to a fortieth of the picture's smaller side.
"""

from __future__ import annotations

import numpy as np

from freeform.render.scene.records import rgba
from freeform.render.style.resolved import ResolvedStyle

#: the largest image (pixels) a legend is drawn on: it is drawn on the image in memory
MAX_LEGEND_PIXELS = 8192 * 8192


def legend_entries(structure, style: ResolvedStyle) -> list[tuple[str, str]]:
    """(label, "#rrggbb") per swatch, or [] when the look asks for no legend."""
    look = style.look
    if not look.legend or look.color_by not in ("order", "size"):
        return []
    from freeform.render.style.per_rosette import rosette_legend

    return rosette_legend(structure, style.palette, look.color_by)


def _layout(entries, side: float):
    """(swatch, pad, row height, box width, box height) in the units of ``side`` (the
    picture's smaller side): text about a fortieth of it."""
    swatch = max(side / 40.0, 1.0)
    pad = 0.5 * swatch
    row = 1.5 * swatch
    width = pad * 3 + swatch + 0.62 * swatch * max(len(t) for t, _ in entries)
    height = pad * 2 + row * len(entries) - (row - swatch)
    return swatch, pad, row, width, height


def draw_legend(img: np.ndarray, entries, style: ResolvedStyle) -> np.ndarray:
    """``img`` (H, W, 3|4) uint8 with the legend drawn in its top-left corner (a copy)."""
    if not entries:
        return img
    from PIL import Image, ImageDraw, ImageFont

    h, w = img.shape[:2]
    swatch, pad, row, bw, bh = _layout(entries, min(w, h))
    pil = Image.fromarray(np.ascontiguousarray(img))
    draw = ImageDraw.Draw(pil)
    font = ImageFont.load_default(size=max(int(swatch), 8))
    bg, ink = _rgb(style.background), _rgb(style.palette.line)
    x0 = y0 = pad
    draw.rectangle([x0, y0, x0 + bw, y0 + bh], fill=bg, outline=ink, width=max(1, int(swatch / 12)))
    for i, (label, color) in enumerate(entries):
        y = y0 + pad + i * row
        draw.rectangle(
            [x0 + pad, y, x0 + pad + swatch, y + swatch], fill=_rgb(color), outline=ink, width=1
        )
        draw.text(
            (x0 + 2 * pad + swatch, y + 0.5 * swatch), label, fill=ink, font=font, anchor="lm"
        )
    return np.asarray(pil)


def legend_svg(entries, style: ResolvedStyle, box, f) -> list[str]:
    """The legend as an SVG layer in the top-left corner of the viewBox ``box`` (x, y, w, h),
    numbers through ``f``."""
    if not entries:
        return []
    bx, by, bw, bh = box
    swatch, pad, row, lw, lh = _layout(entries, min(bw, bh))
    bg, ink = style.background, style.palette.line
    x0, y0 = bx + pad, by + pad
    out = [
        '<g id="legend" inkscape:groupmode="layer" inkscape:label="legend">',
        f'<rect x="{f(x0)}" y="{f(y0)}" width="{f(lw)}" height="{f(lh)}" fill="{bg}" '
        f'stroke="{ink}" stroke-width="{f(swatch / 12)}"/>',
    ]
    for i, (label, color) in enumerate(entries):
        y = y0 + pad + i * row
        out.append(
            f'<rect x="{f(x0 + pad)}" y="{f(y)}" width="{f(swatch)}" height="{f(swatch)}" '
            f'fill="{color}" stroke="{ink}" stroke-width="{f(swatch / 24)}"/>'
        )
        out.append(
            f'<text x="{f(x0 + 2 * pad + swatch)}" y="{f(y + 0.5 * swatch)}" '
            f'font-family="sans-serif" font-size="{f(swatch)}" dominant-baseline="central" '
            f'fill="{ink}">{label}</text>'
        )
    out.append("</g>")
    return out


def _rgb(color: str) -> tuple[int, int, int]:
    r, g, b, _ = rgba(color)
    return round(r * 255), round(g * 255), round(b * 255)
