"""The sheet a drawing is made on: its physical size, and the map from world units onto it.

``--physical-size 400x400mm`` (mm, cm or in) is the size of the page of every vector output
(SVG ``width``/``height`` with units and a viewBox in millimetres, the PDF's page, the extents
of a DXF, the footprint of a relief) and, with ``--dpi``, of a PNG. The drawing's bounds are
fitted inside it, less a margin on every side, at one scale (millimetres per world unit) and
centred: a 40 × 40 cm panel is drawn 400 mm wide, nothing to rescale by hand. Page coordinates
are millimetres with y up from the page's lower left corner (DXF's, a relief's); SVG and PDF
flip y where they write.

Without a physical size the sheet is ``--size`` in CSS pixels (``Sheet.unit`` 'px'), the
drawing fitted with the look's margin (a fraction of the smaller side), as the PNG is.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from freeform.engine.errors import ParameterError, show

#: millimetres per unit of length
UNITS = {"mm": 1.0, "cm": 10.0, "in": 25.4}
#: the largest physical side accepted, in millimetres (a 100 m wall)
MAX_SIDE_MM = 100_000.0
#: the default resolution of a nominal pixel (CSS's px: 96 per inch)
CSS_DPI = 96.0

_NUMBER = r"(\d+(?:\.\d*)?|\.\d+)(?:e[-+]?\d+)?"
_LENGTH = re.compile(rf"^\s*({_NUMBER})\s*(mm|cm|in)?\s*$", re.IGNORECASE)
_SIZE = re.compile(rf"^\s*({_NUMBER})\s*(mm|cm|in)?\s*x\s*({_NUMBER})\s*(mm|cm|in)\s*$", re.I)


def parse_length(text: str, flag: str, default_unit: str = "mm") -> float:
    """A length such as ``0.2``, ``0.2mm``, ``1.5cm`` or ``0.01in`` in millimetres (a bare
    number is in ``default_unit``); negative or non-finite lengths are refused naming ``flag``.

    >>> parse_length("1.5cm", "--kerf"), parse_length("0.2", "--kerf")
    (15.0, 0.2)
    """
    m = _LENGTH.match(str(text))
    if m is None:
        raise ParameterError(
            f"{flag}: expected a length such as 0.2mm, 1.5cm or 0.01in (got {show(text)})"
        )
    value = float(m.group(1)) * UNITS[(m.group(3) or default_unit).lower()]
    if not np.isfinite(value) or value > MAX_SIDE_MM:
        raise ParameterError(f"{flag}: {show(text)} is out of range (0 to {MAX_SIDE_MM:g} mm)")
    return value


def parse_physical_size(text: str, flag: str = "--physical-size") -> tuple[float, float]:
    """``WxH`` with a unit (``400x400mm``, ``40cmx30cm``, ``16x12in``) as millimetres.

    >>> parse_physical_size("40x30cm")
    (400.0, 300.0)
    """
    m = _SIZE.match(str(text))
    if m is None:
        raise ParameterError(
            f"{flag}: expected WxH with a unit, such as 400x400mm, 40x30cm or 16x12in "
            f"(got {show(text)})"
        )
    unit_h = m.group(6).lower()
    unit_w = (m.group(3) or unit_h).lower()
    w, h = float(m.group(1)) * UNITS[unit_w], float(m.group(4)) * UNITS[unit_h]
    if not (0 < w <= MAX_SIDE_MM and 0 < h <= MAX_SIDE_MM):
        raise ParameterError(
            f"{flag}: {show(text)} is out of range (above 0, at most {MAX_SIDE_MM:g} mm a side)"
        )
    return w, h


@dataclass(frozen=True)
class Sheet:
    """A page and the map onto it: ``page = scale · z + offset`` (complex, y up).

    width, height : the page, in ``unit`` ('mm', or 'px': CSS pixels, no physical size)
    scale : page units per world unit
    offset : complex, the page point of the world origin
    """

    width: float
    height: float
    scale: float
    offset: complex
    unit: str = "mm"

    def page(self, z: np.ndarray) -> np.ndarray:
        """World points ``(n,) complex`` on the page (y up)."""
        return self.scale * np.asarray(z) + self.offset

    def svg_matrix(self) -> tuple[float, float, float, float, float, float]:
        """SVG's ``matrix(a b c d e f)`` from world units (SVG's y: ``−y``) to the page in SVG
        (y down): x' = s·x + ox, y' = s·(−y) + (H − oy)."""
        s = self.scale
        return (s, 0.0, 0.0, s, self.offset.real, self.height - self.offset.imag)

    def world_length(self, mm: float) -> float:
        """A page length (in the sheet's unit) in world units."""
        return mm / self.scale


def fit_sheet(bounds, size: tuple[float, float], margin: float = 0.0, unit: str = "mm") -> Sheet:
    """The sheet of ``size`` (W, H) in ``unit`` ('mm', or 'px' for a drawing without a physical
    size) with world ``bounds`` (xmin, ymin, xmax, ymax) fitted inside, less ``margin`` a side,
    centred."""
    x0, y0, x1, y1 = (float(v) for v in bounds)
    bw, bh = max(x1 - x0, 1e-12), max(y1 - y0, 1e-12)
    W, H = (float(v) for v in size)
    m = min(max(margin, 0.0), 0.49 * min(W, H))
    s = min((W - 2 * m) / bw, (H - 2 * m) / bh)
    cx, cy = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    return Sheet(W, H, s, complex(0.5 * W - s * cx, 0.5 * H - s * cy), unit)


def svg_size_attrs(sheet: Sheet, fmt, per: float = 1.0) -> str:
    """The root ``<svg>``'s ``viewBox`` (the page, ``per`` user units per sheet unit) and
    ``width``/``height`` (with the unit on a physical sheet; plain numbers, CSS pixels,
    otherwise)."""
    W, H = sheet.width, sheet.height
    unit = "" if sheet.unit == "px" else sheet.unit
    return (
        f'viewBox="0 0 {fmt(per * W)} {fmt(per * H)}" width="{fmt(W)}{unit}" '
        f'height="{fmt(H)}{unit}"'
    )


__all__ = [
    "CSS_DPI",
    "MAX_SIDE_MM",
    "UNITS",
    "Sheet",
    "fit_sheet",
    "parse_length",
    "parse_physical_size",
    "svg_size_attrs",
]
