"""Designs made for the screen: an exhibition's generated designs take the window's shape and a
density at which the look's bands (or lines) stay legible at the window's resolution.

The rule, in one place. Widths are in units of ℓ, the median strand segment
(``render.style.resolved.structure_ell``). On screen an interlaced band must be at least
:data:`MIN_BAND_PX` wide at its world width (a line :data:`MIN_LINE_PX`), so ℓ must be at least
``least_ell_px(look)`` pixels: 10 px for the default look (bands 0.4 ℓ across). A design's ℓ
is about a tenth of the distance between neighbouring rosettes' centres,
:data:`ELL_PER_SPACING` (measured ℓ over the root of the area per point: 0.101 to 0.109 for
blue-noise Delaunay designs of 300 to 3,000 points; ℓ over the cell: 0.097 for the triangular
lattice, 0.103 for the square grid, 0.104 to 0.107 for the gadget grid; the rule takes less, so
that ℓ comes out at least as long as it must). So neighbouring rosettes are
``s = least_ell_px / ELL_PER_SPACING`` pixels apart (111 px by default), and a window of W × H
pixels shows about ``(W / s) × (H / s)`` of them. The design is made larger by
:data:`MARGIN_SPACINGS` spacings on every side: the circles near its boundary are not rosettes
(paper §7) and its outline is ragged (measured: 3.6 to 4.5 spacings for Delaunay designs, 2.2 to
3 for the lattices). The viewer then shows the largest rectangle of the window's shape that the
pattern covers (``exhibition.cover``), zoomed in to ``least_scale`` where the design came out
denser than the rule asks (measured at 640×400 to 1920×1080: ℓ at 0.92 to 1.25 times its least
before that zoom).

Per generator: ``delaunay`` gets ``aspect`` and ``points``; ``hex``, ``square`` and
``grid-gadgets`` a ``grid`` of cells shaped like the window. What the user set on the command
line (``--points``, ``--grid``, ``--aspect``) stays as given. Other generators keep their shape
and spacing (a centrepiece, a region, a file: covering the screen as ``cover.Coverage.rectangle``
says, else shown whole; a design in the disk whole); periodic designs are drawn over the whole
window already, at the scale of the same rule (:func:`least_scale`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

from freeform.engine.complex.sampling import ASPECTS
from freeform.engine.limits import limit
from freeform.render.style.band_widths import CORE_PX
from freeform.render.style.look import Look
from freeform.render.style.resolved import structure_ell
from freeform.sources import Source
from freeform.viewer.exhibition.playlist import Item

#: the narrowest interlaced band an exhibition's design is drawn with, in pixels at its world
#: width: the narrowest ribbon drawn at its own widths (``render.style.band_widths``: an
#: outline of a pixel each side, a core of CORE_PX), for the default look's one-pixel outline
MIN_BAND_PX = 2.0 * 1.0 + CORE_PX
#: the narrowest line (lines, filled) an exhibition's design is drawn with, in pixels
MIN_LINE_PX = 1.2
#: ℓ over the distance between neighbouring rosettes (see the module docstring)
ELL_PER_SPACING = 0.09
#: rosette spacings the design reaches beyond the screen on every side (module docstring):
#: random points', lattices'
MARGIN_SPACINGS = {"random": 4.0, "lattice": 2.5}
#: the fewest random points and lattice cells across a design made for a screen
LEAST_POINTS, LEAST_CELLS = 20, 4
#: the triangular lattice's rows are this far apart, in cells
HEX_ROW = math.sqrt(3.0) / 2.0


@dataclass(frozen=True)
class Chosen:
    """Which of a generated design's options the screen chooses (False: the user gave it)."""

    aspect: bool = True
    density: bool = True  # --points, --grid


def least_ell_px(look: Look) -> float:
    """The least ℓ on screen, in pixels, at which ``look``'s bands are :data:`MIN_BAND_PX`
    wide (its lines :data:`MIN_LINE_PX`) at their world widths.

    >>> least_ell_px(Look())  # bands 0.2 ℓ each side of the centre line
    10.0
    """
    if look.style == "interlaced":
        ribbon = max(MIN_BAND_PX, 2.0 * look.min_outline_px + CORE_PX)
        return ribbon / (2.0 * look.band_width)
    return max(MIN_LINE_PX, look.min_outline_px) / look.line_width


def least_scale(design, look: Look) -> float:
    """The least scale (pixels per world unit) at which ``design``'s ℓ is
    ``least_ell_px(look)`` pixels: the viewer's exhibition camera zooms in to it where the
    screen's rectangle would show the design smaller (0 for a globe, and for a design in the
    Poincaré disk: its ℓ is the rim's, and its bands are each rosette's own width)."""
    if getattr(design, "is_globe", False) or design.structure.packing.geometry == "disk":
        return 0.0
    return least_ell_px(look) / structure_ell(design.structure)


def made_for(size: tuple[int, int], look: Look, chosen: Chosen) -> Callable[[Item], Item]:
    """What makes a playlist's item for a window of ``size`` pixels: a generated design's
    source made for it (:func:`for_screen`); a design file as it is."""

    def make(item: Item) -> Item:
        if item.file_params:
            return item
        return replace(item, source=for_screen(item.source, size, look, chosen))

    return make


def spacing_px(look: Look) -> float:
    """The distance between neighbouring rosettes' centres on screen, in pixels, that gives ℓ
    ``least_ell_px(look)``."""
    return least_ell_px(look) / ELL_PER_SPACING


def across(size: tuple[int, int], look: Look) -> tuple[float, float]:
    """Rosette spacings across the window (W, H) and down it, margins not included."""
    s = spacing_px(look)
    return max(size[0], 1) / s, max(size[1], 1) / s


def for_screen(source: Source, size: tuple[int, int], look: Look, chosen: Chosen) -> Source:
    """``source`` made for a window of ``size = (W, H)`` pixels (see the module docstring);
    unchanged for a generator without a shape or density to choose, or a file."""
    if source.is_file:
        return source
    nx, ny = across(size, look)
    if source.complex == "delaunay":
        m = 2.0 * MARGIN_SPACINGS["random"]
        return _random(source, nx + m, ny + m, chosen)
    m = 2.0 * MARGIN_SPACINGS["lattice"]
    if source.complex in ("hex", "square", "grid-gadgets") and chosen.density:
        rows = (ny / HEX_ROW if source.complex == "hex" else ny) + m
        cols, rows = max(round(nx + m), LEAST_CELLS), max(round(rows), LEAST_CELLS)
        most = limit("grid_cells")
        if cols * rows > most:  # a screen of many megapixels: the largest grid of its shape
            k = math.sqrt(most / (cols * rows))
            cols, rows = max(int(cols * k), 1), max(int(rows * k), 1)
        return replace(source, grid=(cols, rows))
    return source


def _random(source: Source, cols: float, rows: float, chosen: Chosen) -> Source:
    """A random design covering ``cols × rows`` spacings: that shape (unless the user gave
    ``--aspect``: then the least rectangle of theirs that holds it) and its number of points
    (unless they gave ``--points``). A symmetric design stays round (its group fixes a disk):
    the screen's camera then fits the largest rectangle inside it."""
    if chosen.aspect and not source.symmetry:
        lo, hi = ASPECTS
        source = replace(source, aspect=round(min(max(cols / rows, lo), hi), 4))
    if chosen.density:
        a = source.aspect or 1.0
        cols = max(cols, rows * a)
        points = round(cols * cols / a)
        source = replace(source, points=_clip(points, LEAST_POINTS, limit("points")))
    return source


def _clip(v: int, lo: float, hi: float) -> int:
    return int(min(max(v, lo), hi))
