"""The workshop's files of a design: what a mode makes of it, on which sheet.

``--svg-mode`` (also ``--mode``) chooses what a vector file holds:

- ``paint``: the drawing as painted (``export.svg``), the PNG's picture;
- ``cut``: the piece to cut (``export.cut``) as linework, hairlines by role;
- ``plot``: what a pen draws (``export.plotter``), few long strokes in a short order.

A physical size (``Physical``) puts it on a sheet in millimetres (``export.sheet``); without,
the sheet is ``--size`` in pixels. The cut and plot modes fit the linework itself (the piece's
outline is the sheet less ``Physical.margin``, 0 by default: a 400 mm panel is 400 mm); the
paint mode fits the picture with the look's margin, a fraction of the smaller side.
"""

from __future__ import annotations

from dataclasses import dataclass

#: what a vector output holds
MODES = ("paint", "cut", "plot")


@dataclass(frozen=True)
class Physical:
    """A sheet's physical size: ``size`` (W, H) in millimetres, ``margin`` in millimetres on
    every side (None: none for linework, the look's fraction for a picture) and ``dpi``, the
    pixels per inch of a PNG (and of the nominal pixels the paint mode's widths are kept
    legible at)."""

    size: tuple[float, float]
    margin: float | None = None
    dpi: float = 96.0


def design_linework(design, style, mode: str, window=None, plan=None):
    """The linework (``export.linework.Linework``) of ``mode`` 'cut' or 'plot' for a design
    drawn with ``style`` (a look or its resolved style); ``plan``: a cut plan already made (and
    perhaps changed: kerf, repairs) to write instead of the design's own."""
    from freeform.export.cut import cut_plan
    from freeform.export.linework import cut_linework

    if mode == "cut":
        return cut_linework(plan if plan is not None else cut_plan(design, style, window))
    if mode == "plot":
        from freeform.export.plotter import plot_linework

        return plot_linework(design, style, window)
    raise ValueError(f"linework is made in mode 'cut' or 'plot', not {mode!r}")


def linework_sheet(lw, look, size_px=None, physical: Physical | None = None):
    """The sheet linework is written on: the physical size less its margin (0 by default), or
    ``size_px`` pixels (1600 × 1600 without) less the look's margin."""
    from freeform.export.sheet import fit_sheet

    bounds = lw.bounds()
    if physical is not None:
        return fit_sheet(bounds, physical.size, physical.margin or 0.0)
    W, H = size_px or (1600, 1600)
    return fit_sheet(bounds, (W, H), look.margin * min(W, H), unit="px")


def machine_svg(
    design, look, mode: str, size_px=None, physical: Physical | None = None, window=None, plan=None
) -> str:
    """The SVG text of ``mode`` 'cut' or 'plot' (see ``design_linework``)."""
    from freeform.export.linework import linework_svg
    from freeform.render.style.resolved import resolve_style

    style = resolve_style(look, design.structure)
    lw = design_linework(design, style, mode, window, plan)
    sheet = linework_sheet(lw, style.look, size_px, physical)
    return linework_svg(lw, sheet, f"freeform rosettes: {style.look.style}, {mode}")


__all__ = ["MODES", "Physical", "design_linework", "linework_sheet", "machine_svg"]
