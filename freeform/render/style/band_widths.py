"""A band's widths on screen, from its widths in the world and the pixels per world unit.

The rule, shared by ``render/plane/pattern.py`` (``StrokeStyle.band_px``: the thin-band path, the
SVG at its nominal size) and the shaders (``stroke.glsl``'s ``band_widths``, evaluated per
pixel in ``pattern.vert`` / ``pattern.frag``). The constants are the shader's ``#define``s of
the same names (tests/render/style/test_band_widths.py checks that they agree).
"""

from __future__ import annotations

#: the least core of a ribbon, in pixels: two, so that at any sub-pixel position one pixel is
#: the pure fill colour (a core of one pixel half-way between two is two grey half-tones)
CORE_PX = 2.0
#: how much wider than its world width a band may be drawn to stay a ribbon of
#: ``2 min_px + CORE_PX`` pixels (stroke.glsl's RIBBON_GROWTH and CORE_PX)
RIBBON_GROWTH = 2.0


# Band widths on screen ("bands under about 3 px become all outline"). What an
# artist wants of a band is a ribbon: a dark edge, a light core, a dark edge. With an outline of
# ``m = min_px`` device pixels (legible: it reaches the palette's colour) and a core of
# ``C = CORE_PX`` that takes 2m + C pixels across. So, by the band's world width 2H in pixels:
#   2H >= 2m + C        the world widths, the outline at least m (and at most H): a ribbon;
#   2H·G >= 2m + C      too narrow, but close: the band is drawn 2m + C wide (outline m, core
#                       C; the gap scaled with it), up to G = RIBBON_GROWTH times its world
#                       width. A ribbon fatter than the design asks still reads as a band,
#                       over and under included; two dark outlines touching do not;
#   else                too dense for any ribbon (a star's segment is a few pixels long): the
#                       band is drawn as a line of the outline colour, max(2H, m) wide, with the
#                       crossings' gaps, so the piece reads as its star lines over the faces'
#                       colours, as a small drawing of it would, rather than as a dark mass of
#                       outlines touching, or as pale cores that vanish on the faces.
# No outline (or m = 0) keeps the world widths. pattern.frag / pattern.vert evaluate the same
# rule per pixel (local widths: H = u_half_width_px · k there); SVG applies it at its nominal
# size (export/svg.py). The defaults (0.2 ℓ, outline 0.05 ℓ) are a ribbon at world widths from
# 10 px per ℓ (the README's 1600 px), a widened one from 5, a line below.


def band_widths_px(
    hw: float, outline: float, gap: float, min_px: float
) -> tuple[float, float, float]:
    """``(half_width, outline, gap)`` of a band as drawn, in pixels, from its world widths in
    pixels (``hw``, ``outline``, ``gap``) and the outline's minimum ``min_px`` (the rule
    above; stroke.glsl's ``band_widths``).

    >>> band_widths_px(5.0, 0.5, 0.5, 1.0)  # wide: the outline is a pixel
    (5.0, 1.0, 0.5)
    >>> band_widths_px(1.5, 0.375, 0.25, 1.0)  # a 3-px band drawn as a 4-px ribbon
    (2.0, 1.0, 0.3333333333333333)
    >>> band_widths_px(0.75, 0.1875, 0.125, 1.0)  # too dense: a line of the outline colour
    (0.75, 0.75, 0.125)
    """
    if min_px <= 0 or outline <= 0:
        return hw, min(outline, hw), gap
    ribbon = 2.0 * min_px + CORE_PX
    if 2.0 * hw >= ribbon:
        return hw, min(max(outline, min_px), hw), gap
    if 2.0 * hw * RIBBON_GROWTH >= ribbon:
        w = 0.5 * ribbon
        return w, (w if outline >= hw else min_px), gap * w / hw
    w = max(hw, 0.5 * min_px)
    return w, w, gap


def band_line_below_px(min_px: float) -> float:
    """The world half-width in pixels below which a band with an outline is drawn as a line
    (``band_widths_px``'s third case; 0 without a minimum)."""
    return (2.0 * min_px + CORE_PX) / (2.0 * RIBBON_GROWTH) if min_px > 0 else 0.0


__all__ = ["CORE_PX", "RIBBON_GROWTH", "band_line_below_px", "band_widths_px"]
