"""How strands are stroked: the ``StrokeStyle`` record, with its widths in world units and the
rule that turns them into the widths drawn at a scale (``band_widths``).

A style is appearance only: ``render.plane.pattern`` sets the stroke programs' uniforms from it
(``stroke_uniforms``), ``export.svg`` writes its widths at the SVG's nominal size
(``StrokeStyle.at_scale``), and ``render.style.resolved`` makes one from a look.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from freeform.render.scene.records import CAPS, Color, rgba
from freeform.render.style.band_widths import band_widths_px

#: fill colours a band layer can hold (pattern.frag's MAX_FILLS)
MAX_FILLS = 64


@dataclass(frozen=True)
class StrokeStyle:
    """How the strands are stroked (all lengths in world units).

    kind : 'lines' (one colour, ``cap`` at open ends) or 'bands' (interlaced bands: a fill
           colour per strand, an outline on both long sides, under-crossings cut back)
    half_width : half the line width / the band half-width w
    color : line colour ('lines')
    cap : open ends of lines: 'butt', 'round' or 'square' (bands are always butt)
    outline : outline width on each long side of a band, inside it
    gap : how far the under band stops short of the over band, perpendicular to it
    gap_fill : 'under' shows what lies beneath in the gap; 'outline' paints it in the outline
               colour (then the outline must be about a pixel wide to hide the overlap)
    fills : band fill colours, chosen per strand by the layer's ``strand_fill`` (cycled)
    outline_color : band outline colour
    miter_limit : SVG's limit on mitre length / half-width; sharper joints are round
    units : 'world' (every length above in world units) or 'px' (lines only: ``half_width`` in
            pixels, the same at every zoom)
    unite : lines only: unite the layer's strokes before colouring them (a coverage pass), as
            for a translucent colour; for strands that overlap one another (lone segments,
            outlines of neighbouring polygons), whose edges would otherwise darken where they
            pile up. Strands of a design meet only at crossings and need not.
    min_px : the thinnest a band's outline or a line is drawn, in device pixels, at any zoom
             (a look's ``min_outline_px``): an outline of 0.05 ℓ is under a pixel at the
             default size and would fade to a grey; it keeps its width in world units above.
             A band narrower than the ribbon this needs is widened or drawn as a line
             (``band_widths_px``).
    """

    kind: Literal["lines", "bands"] = "lines"
    half_width: float = 0.01
    color: Color = "#202020"
    cap: Literal["butt", "round", "square"] = "round"
    outline: float = 0.0
    gap: float = 0.0
    gap_fill: Literal["under", "outline"] = "outline"
    fills: tuple[Color, ...] = ("#f7f1e1",)
    outline_color: Color = "#1b2450"
    miter_limit: float = 4.0
    units: Literal["world", "px"] = "world"
    unite: bool = False
    min_px: float = 0.0

    def __post_init__(self) -> None:
        if self.units not in ("world", "px") or (self.units == "px" and self.kind != "lines"):
            raise ValueError(f"units must be 'world' (or 'px' for lines), not {self.units!r}")
        if self.kind not in ("lines", "bands"):
            raise ValueError(f"stroke kind must be 'lines' or 'bands', not {self.kind!r}")
        if not (np.isfinite(self.half_width) and self.half_width > 0):
            raise ValueError(f"half_width must be positive, got {self.half_width}")
        if not (0 <= self.outline <= self.half_width) or self.gap < 0:
            raise ValueError("outline must be in [0, half_width] and gap >= 0")
        if self.gap_fill not in ("under", "outline"):
            raise ValueError(f"gap_fill must be 'under' or 'outline', got {self.gap_fill!r}")
        if self.cap not in CAPS:
            raise ValueError(f"cap must be one of {list(CAPS)}, got {self.cap!r}")
        if self.miter_limit < 1:
            raise ValueError(f"miter_limit must be >= 1, got {self.miter_limit}")
        if not (np.isfinite(self.min_px) and self.min_px >= 0):
            raise ValueError(f"min_px must be >= 0, got {self.min_px}")
        if not 1 <= len(self.fills) <= MAX_FILLS:
            raise ValueError(f"bands take 1 to {MAX_FILLS} fill colours, got {len(self.fills)}")
        for c in (self.color, self.outline_color, *self.fills):
            rgba(c)

    def half_width_px(self, px_per_world: float) -> float:
        """The half-width in pixels under a view's scale (a line: at least ``min_px / 2``)."""
        hw = self.half_width if self.units == "px" else self.half_width * px_per_world
        return max(hw, 0.5 * self.min_px) if self.kind == "lines" else hw

    def band_px(self, px_per_world: float) -> tuple[float, float, float]:
        """A band's ``(half_width, outline, gap)`` as drawn, in pixels, under a view's scale
        (``band_widths_px``: a ribbon with an outline of at least ``min_px``, or a line)."""
        s = px_per_world
        return band_widths_px(self.half_width * s, self.outline * s, self.gap * s, self.min_px)

    def outline_px(self, px_per_world: float) -> float:
        """A band's outline width in pixels under a view's scale (``band_px``): at least
        ``min_px`` (none stays none), at most the drawn half-width."""
        return self.band_px(px_per_world)[1]

    def band_cut_px(self, px_per_world: float) -> float:
        """``band_cut`` in pixels, at the drawn widths (``band_px``)."""
        w, o, gap = self.band_px(px_per_world)
        if self.gap_fill == "under":
            return w + gap
        return w - 0.5 * o if o > 0 else w

    def at_scale(self, px_per_world: float) -> StrokeStyle:
        """The style with the widths drawn at this scale, in world units (an SVG at its nominal
        size: the same widths as a PNG of that size); lines: at least ``min_px`` wide."""
        s = px_per_world
        if self.units == "px" or s <= 0 or not np.isfinite(s):
            return self
        if self.kind == "lines":
            return replace(self, half_width=self.half_width_px(s) / s)
        w, o, gap = self.band_px(s)
        return replace(self, half_width=w / s, outline=min(o / s, w / s), gap=gap / s)

    @property
    def united(self) -> bool:
        """Whether the strokes are united before they are coloured: lines with ``unite`` or in a
        colour with alpha < 1 (crossings of different strands would otherwise blend twice)."""
        return self.kind == "lines" and (self.unite or rgba(self.color)[3] < 1.0)

    @property
    def band_cut(self) -> float:
        """Half-width of the strip cut from the *band* (not its core) at an under-crossing."""
        w = self.half_width
        if self.gap_fill == "under":
            return w + self.gap
        # inside the over band's outline: hidden whichever band is drawn first
        return w - 0.5 * self.outline if self.outline > 0 else w


__all__ = ["MAX_FILLS", "StrokeStyle"]
