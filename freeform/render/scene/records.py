"""What to draw, as plain data: geometry + appearance, joined only in
``render.gl.renderer.Renderer``.

A ``Scene`` is a background and an ordered tuple of layers, drawn first to last, plus the world
rectangle that views fit by default. Layers:

- ``LineLayer``: strokes (lone segments or polylines) in one colour. The whole layer is united
  before it is coloured, so a translucent colour never doubles where strokes overlap or join.
- ``BandLayer`` / ``FillLayer`` (``freeform.render.plane.interlace``): interlaced bands, filled
faces.

Colours are ``'#rrggbb'`` / ``'#rrggbbaa'`` strings or 3/4 floats in [0, 1], straight (not
premultiplied) alpha, sRGB-encoded values blended as they are (no linearisation), which is what
2D drawing programs do.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from freeform.render.plane.strokes import StrokeGeometry

Color = str | Sequence[float]
RGBA = tuple[float, float, float, float]


def rgba(color: Color) -> RGBA:
    """A colour as straight-alpha floats in [0, 1].

    >>> rgba('#ff8000')
    (1.0, 0.5019607843137255, 0.0, 1.0)
    >>> rgba((0.0, 0.0, 1.0, 0.5))
    (0.0, 0.0, 1.0, 0.5)
    """
    if isinstance(color, str):
        text = color.strip().lstrip("#")
        if len(text) not in (6, 8) or any(ch not in "0123456789abcdefABCDEF" for ch in text):
            raise ValueError(f"colour {color!r} is not '#rrggbb' or '#rrggbbaa'")
        values = [int(text[i : i + 2], 16) / 255.0 for i in range(0, len(text), 2)]
    else:
        values = [float(v) for v in color]
    if len(values) == 3:
        values.append(1.0)
    if len(values) != 4 or not all(0.0 <= v <= 1.0 for v in values):
        raise ValueError(f"colour {color!r} must have 3 or 4 components in [0, 1]")
    return (values[0], values[1], values[2], values[3])


def premultiplied(color: Color) -> RGBA:
    """``rgba(color)`` with r, g, b multiplied by alpha (what the shaders and blending use)."""
    r, g, b, a = rgba(color)
    return (r * a, g * a, b * a, a)


def to_uint8(color: Color) -> np.ndarray:
    """The ``(4,) uint8`` straight-alpha value an opaque render should contain for ``color``."""
    return np.round(np.array(rgba(color)) * 255.0).astype(np.uint8)


@dataclass(frozen=True)
class Background:
    """A flat colour, or a vertical gradient from ``bottom`` (image bottom) to ``color`` (top)."""

    color: Color = "#ffffff"
    bottom: Color | None = None


@dataclass(frozen=True)
class LineStyle:
    """Appearance of a line layer.

    width : full line width, in ``units`` ('px' pixels or 'world' units)
    color : line colour (alpha allowed: the united layer is composited once)
    cap : finish of open ends ('butt', 'round', 'square'); joints are mitred or round
    miter_limit : SVG-style limit on mitre length / half-width; sharper joints are round
    """

    width: float = 2.0
    units: Literal["px", "world"] = "px"
    color: Color = "#202020"
    cap: Literal["butt", "round", "square"] = "round"
    miter_limit: float = 4.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.width) and self.width > 0):
            raise ValueError(f"line width must be positive, got {self.width}")
        if self.units not in ("px", "world"):
            raise ValueError(f"line width units must be 'px' or 'world', got {self.units!r}")
        if self.cap not in CAPS:
            raise ValueError(f"cap must be one of {list(CAPS)}, got {self.cap!r}")
        rgba(self.color)

    def half_widths(self, px_per_world: float) -> tuple[float, float]:
        """``(half-width in px, half-width in world units)`` under a view's scale."""
        if self.units == "px":
            return 0.5 * self.width, 0.5 * self.width / px_per_world
        return 0.5 * self.width * px_per_world, 0.5 * self.width


CAPS = {"butt": 0, "round": 1, "square": 2}


@dataclass(frozen=True, eq=False)
class LineLayer:
    """Strokes drawn with one ``LineStyle``."""

    #: strokes compute exact coverage; MSAA would not change them
    needs_msaa = False

    geometry: StrokeGeometry
    style: LineStyle = field(default_factory=LineStyle)

    def bounds(self) -> tuple[float, float, float, float] | None:
        """World bounds of the geometry, grown by a world-unit half-width (None when empty)."""
        if not self.geometry.count:
            return None
        grow = 0.5 * self.style.width if self.style.units == "world" else 0.0
        x0, y0, x1, y1 = self.geometry.bounds()
        return (x0 - grow, y0 - grow, x1 + grow, y1 + grow)

    def pad_px(self) -> float:
        """Pixels to keep free around the bounds: half a width given in pixels."""
        return 0.5 * self.style.width if self.style.units == "px" else 0.0


@dataclass(frozen=True, eq=False)
class Scene:
    """Layers over a background; ``bounds`` (xmin, ymin, xmax, ymax) is what views fit.

    With ``bounds=None`` the union of the layers' bounds is used; ``anchor_point`` see
    ``anchor``.
    """

    layers: tuple = ()
    background: Background = field(default_factory=Background)
    bounds: tuple[float, float, float, float] | None = None
    anchor_point: tuple[float, float] | None = None

    def world_bounds(self) -> tuple[float, float, float, float]:
        """The rectangle to fit: ``bounds``, or the union of the layers' bounds."""
        if self.bounds is not None:
            return tuple(float(b) for b in self.bounds)  # type: ignore[return-value]
        boxes = [b for layer in self.layers if (b := layer.bounds()) is not None]
        if not boxes:
            return (0.0, 0.0, 0.0, 0.0)
        arr = np.array(boxes, dtype=np.float64)
        return (
            float(arr[:, 0].min()),
            float(arr[:, 1].min()),
            float(arr[:, 2].max()),
            float(arr[:, 3].max()),
        )

    def needs_msaa(self) -> bool:
        """Whether any layer has polygon edges that only multisampling smooths (fills)."""
        return any(getattr(layer, "needs_msaa", False) for layer in self.layers)

    def pad_px(self) -> float:
        """The largest ``pad_px`` of the layers (pixels views keep free around the bounds)."""
        return max((layer.pad_px() for layer in self.layers), default=0.0)

    def anchor(self) -> tuple[float, float]:
        """World point subtracted from every vertex before float32 packing: ``anchor_point``
        if given (a fixed point keeps per-frame uploads of a changing design bit-identical to
        fresh renders), else the bounds' centre."""
        if self.anchor_point is not None:
            return (float(self.anchor_point[0]), float(self.anchor_point[1]))
        x0, y0, x1, y1 = self.world_bounds()
        return (0.5 * (x0 + x1), 0.5 * (y0 + y1))
