"""Linework: what a machine follows, as named layers of closed outlines and open polylines.

A laser, a router, a knife or a pen plotter reads paths, not pictures. ``Linework`` holds them in
world units, layer by layer, in the order the machine takes them:

- the cut mode (``export.cut``): ``engrave`` (the weave, scored while the sheet is whole),
  ``cut`` (the holes), ``frame`` (the piece's outline, last, so that the piece stays put);
- the plot mode (``export.plotter``): ``plot``, the strokes of a pen, and ``frame``.

Every writer of the workshop formats takes a ``Linework`` and a ``Sheet`` (``export.sheet``): the
SVG here (one Inkscape layer per layer, each path a hairline: ``vector-effect`` on every path,
so that it stays one device pixel wide at any zoom where the property is honoured, and one user
unit wide where it is not: ``HAIRLINE`` mm on a physical sheet, a pixel of ``--size`` without
one), the DXF (``export.dxf``) and, through the SVG, the PDF (``export.pdf``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

#: a hairline's width on a physical sheet, in millimetres (a thousandth of an inch): the width
#: at or under which the lasers' print drivers take a stroke as a path to cut, not an area to
#: engrave; a physical SVG's user unit. Thinner would vanish from previews that ignore
#: ``vector-effect`` (rsvg draws 0.01 mm at 96 per inch as 4 % of a pixel)
HAIRLINE = 0.0254
#: each layer's colour in the SVG (laser programs assign operations by colour)
COLORS = {
    "engrave": "#00a000",
    "cut": "#ff0000",
    "frame": "#0000ff",
    "plot": "#000000",
    "narrow": "#ff00ff",  # the feature check's overlay (export.fabrication)
    "small": "#ff8000",
}


@dataclass(frozen=True, eq=False)
class LineLayer:
    """One layer: ``paths``, ``(points (n,) complex, closed)`` pairs in the order a machine
    takes them (world; a closed path's first point is not repeated); ``pen`` the drawn width
    in world units (None: a hairline)."""

    name: str
    paths: tuple = ()
    pen: float | None = None

    @property
    def closed(self) -> list[np.ndarray]:
        return [z for z, c in self.paths if c]

    @property
    def open(self) -> list[np.ndarray]:
        return [z for z, c in self.paths if not c]

    def length(self) -> float:
        """The length of every path (world units)."""
        return sum(path_length(z, c) for z, c in self.paths)

    @property
    def count(self) -> int:
        return len(self.paths)


def path_length(z: np.ndarray, closed: bool) -> float:
    """The length of a path of points ``(n,) complex`` (a closed one back to its start)."""
    return float(np.abs(np.diff(np.r_[z, z[:1]] if closed else z)).sum())


@dataclass(frozen=True, eq=False)
class Linework:
    """Layers of paths in the order a machine takes them (see the module docstring)."""

    layers: tuple = field(default_factory=tuple)

    def layer(self, name: str) -> LineLayer | None:
        return next((g for g in self.layers if g.name == name), None)

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) world of every path (a unit box when there is none)."""
        pts = [z for g in self.layers for z, _ in g.paths if len(z)]
        if not pts:
            return (0.0, 0.0, 1.0, 1.0)
        z = np.concatenate(pts)
        return (z.real.min(), z.imag.min(), z.real.max(), z.imag.max())


def cut_linework(plan) -> Linework:
    """The layers of a cut plan (``export.cut.CutPlan``): engrave, cut, frame."""
    outlines = plan.outlines()
    return Linework(
        (
            LineLayer("engrave", tuple((m, False) for m in plan.engrave)),
            LineLayer("cut", tuple((o.ring, True) for o in outlines if o.role == "cut")),
            LineLayer("frame", tuple((o.ring, True) for o in outlines if o.role == "frame")),
        )
    )


def linework_svg(lw: Linework, sheet, title: str) -> str:
    """The linework as SVG text on ``sheet`` (``export.sheet.Sheet``): on a physical sheet its
    ``width``/``height`` in millimetres and one user unit a hairline (``HAIRLINE`` mm), else
    in pixels of ``--size``; one layer group per non-empty layer, in order."""
    from freeform.export.markup import INKSCAPE_NS, number_format
    from freeform.export.sheet import svg_size_attrs

    per = user_units(sheet)
    f = number_format(per * max(sheet.width, sheet.height))
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="{INKSCAPE_NS}" '
        f"{svg_size_attrs(sheet, f, per)}>",
        f"<title>{title}</title>",
    ]
    for g in lw.layers:
        if not g.count:
            continue
        parts += _layer_svg(g, sheet, f, per)
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def user_units(sheet) -> float:
    """SVG user units per sheet unit: a hairline's worth per millimetre on a physical sheet
    (``1 / HAIRLINE``), one per pixel of ``--size`` otherwise."""
    return 1.0 / HAIRLINE if sheet.unit == "mm" else 1.0


def _layer_svg(g: LineLayer, sheet, f, per: float) -> list[str]:
    """A layer's group: its colour and width; a hairline is one user unit wide with its own
    ``vector-effect`` on every path (the property is not inherited from the group): one device
    pixel where the property is honoured (browsers, Inkscape; a PDF's width 0), ``HAIRLINE``
    mm where it is not (rsvg, and the laser programs that read a stroke's width)."""
    color = COLORS.get(g.name, "#000000")
    if g.pen is None:
        width, effect = "1", ' vector-effect="non-scaling-stroke"'
    else:
        width, effect = f(g.pen * sheet.scale * per), ""
    parts = [
        f'<g id="{g.name}" inkscape:groupmode="layer" inkscape:label="{g.name}" fill="none" '
        f'stroke="{color}" stroke-width="{width}" stroke-linejoin="round" '
        'stroke-linecap="round">'
    ]
    for z, closed in g.paths:
        d = _path_data(sheet, z, f, per)
        parts.append(f'<path d="{d}{"Z" if closed else ""}"{effect}/>')
    parts.append("</g>")
    return parts


def _path_data(sheet, z: np.ndarray, f, per: float) -> str:
    """``M x y L x y …`` of world points on the sheet in user units, y down."""
    p = sheet.page(z)
    xs, ys = per * p.real, per * (sheet.height - p.imag)
    return "M" + "L".join(f"{f(x)} {f(y)}" for x, y in zip(xs, ys, strict=True))


__all__ = [
    "COLORS",
    "HAIRLINE",
    "LineLayer",
    "Linework",
    "cut_linework",
    "linework_svg",
    "path_length",
    "user_units",
]
