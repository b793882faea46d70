"""Seamless tiles of a periodic design, for any lattice.

The lattice of a torus design is ``w1 = (a, 0)`` (reduced so that it points along +x) and
``w2 = (bx, h)``. The rectangle ``[0, a) × [0, h)`` is a fundamental domain: it tiles the plane
in rows, each row shifted by ``bx`` (mod ``a``) against the one below (a "brick" layout). So
the tile PNG is that rectangle, exactly ``a`` by ``h`` in the right aspect, with its row offset
recorded (a PNG text chunk ``freeform:tile``, and the lattice in the design file). Where the
rows realign after ``n`` rows (``n · bx ≡ 0 mod a`` within a fraction of a pixel, for some
``n ≤ MAX_ROWS``) there is also a rectangular repeat, ``a`` by ``n · h``, that tiles with plain
translations (``rect_rows``).

Pixels. A tile that repeats without seams must span a whole number of pixels in both
directions with one scale, and its rows shift by whole pixels: we pick the width ``W`` within
``WIDTH_SLACK`` of the one asked for whose height ``W · h / a`` and row offset
``W · offset / a`` are closest to integers (a few hundred candidates leave a residue of a few
hundredths of a pixel, under anti-aliasing's resolution); the image then shows ``W / s`` by
``H / s`` world units at ``s = W / a`` px per unit.

SVG: a ``<pattern>`` whose tile is the lattice cell: pattern space is lattice coordinates (the
unit square is one cell), ``patternTransform`` maps it onto the world (y flipped), and the
content, the drawing of a window around the cell, is drawn through the inverse map. Filling any
rectangle with the pattern is seamless for a sheared lattice too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import cross, dot

#: most rows a rectangular repeat of a sheared tile may take
MAX_ROWS = 16
#: how close (pixels) n rows must realign for a rectangular repeat
REALIGN_PX = 0.25
#: how close to whole pixels the tile's height must come (pixels)
HEIGHT_PX = 0.01
#: how far (fraction) the tile's width may move from the one asked for, to make its height whole
WIDTH_SLACK = 0.1


@dataclass(frozen=True)
class TileLayout:
    """One period cell of a lattice as a pixel tile.

    a, h : cell width and height (world); offset : row shift bx mod a (world, in [0, a))
    size : (W, H) pixels; scale : px per world unit; rect_rows : rows after which the rows
    realign (a rectangular repeat a × rect_rows·h), 1 for a rectangular lattice, 0 for none
    within ``MAX_ROWS``
    """

    a: float
    h: float
    offset: float
    size: tuple[int, int]
    scale: float
    rect_rows: int

    @property
    def offset_px(self) -> float:
        return self.offset * self.scale

    @property
    def window(self) -> tuple[float, float, float, float]:
        """World window the tile image shows: [0, W/s) × [0, H/s)."""
        return (0.0, 0.0, self.size[0] / self.scale, self.size[1] / self.scale)

    def text(self) -> dict[str, str]:
        """The PNG text chunk recording the repeat."""
        return {
            "freeform:tile": (
                f"cell {self.a:.9g} x {self.h:.9g}; row offset {self.offset:.9g} "
                f"({self.offset_px:.4f} px); rectangular repeat "
                + (f"every {self.rect_rows} rows" if self.rect_rows else "none")
            )
        }


def tile_layout(lattice: np.ndarray, width_px: int) -> TileLayout:
    """The tile of ``lattice`` ((2, 2): w1, w2; w1 along +x) about ``width_px`` wide."""
    w1, w2 = complex(*lattice[0]), complex(*lattice[1])
    a = abs(w1)
    h = abs(cross(w1, w2)) / a
    bx = float(dot(w1, w2) / a) * np.sign(cross(w1, w2))
    offset = float(bx % a)
    if min(offset, a - offset) <= 1e-9 * a:
        offset = 0.0
    lo = max(1, int(width_px * (1 - WIDTH_SLACK)))
    hi = max(lo, int(width_px * (1 + WIDTH_SLACK)))
    cand = np.arange(lo, hi + 1)
    heights = cand * h / a
    shifts = cand * offset / a
    # the height and the row offset both whole pixels (the offset matters where rows shift)
    err = np.maximum(np.abs(heights - np.round(heights)), np.abs(shifts - np.round(shifts)))
    err[np.round(heights) < 1] = np.inf
    # the width nearest the one asked for that is whole to HEIGHT_PX, else the best
    good = np.flatnonzero(err <= HEIGHT_PX)
    pick = good[np.argmin(np.abs(cand[good] - width_px))] if len(good) else np.argmin(err)
    W = int(cand[int(pick)])
    H = int(round(W * h / a))
    scale = W / a
    rows = 0
    for n in range(1, MAX_ROWS + 1):
        r = (n * offset) % a
        if min(r, a - r) * scale <= REALIGN_PX:
            rows = n
            break
    return TileLayout(a, h, offset, (W, H), scale, rows)


def repeat_image(tile: np.ndarray, layout: TileLayout, cols: int, rows: int) -> np.ndarray:
    """``rows × cols`` copies of a tile image laid out by its lattice (row k shifted right by
    ``k · offset``, whole pixels: the offset rounded), row 0 at the bottom as in the world; the
    result is ``cols · W`` wide (each row wraps around)."""
    H, W = tile.shape[:2]
    row = np.concatenate([tile] * cols, axis=1)
    out = []
    for k in range(rows):
        shift = int(round(k * layout.offset_px)) % (W * cols)
        out.append(np.roll(row, shift, axis=1))
    return np.concatenate(out[::-1], axis=0)  # image rows run top to bottom


def pattern_matrix(lattice: np.ndarray, origin=(0.0, 0.0)) -> tuple[float, ...]:
    """SVG ``matrix(a b c d e f)`` taking lattice coordinates (u, v) to SVG user space
    (x, −y): u·w1 + v·w2 + origin, y negated."""
    (ax, ay), (bx, by) = lattice
    return (float(ax), float(-ay), float(bx), float(-by), float(origin[0]), float(-origin[1]))


def inverse_matrix(m: tuple[float, ...]) -> tuple[float, ...]:
    """The inverse of an SVG matrix (a b c d e f)."""
    a, b, c, d, e, f = m
    det = a * d - b * c
    ia, ib, ic, id_ = d / det, -b / det, -c / det, a / det
    return (ia, ib, ic, id_, -(ia * e + ic * f), -(ib * e + id_ * f))


__all__ = [
    "MAX_ROWS",
    "TileLayout",
    "inverse_matrix",
    "pattern_matrix",
    "repeat_image",
    "tile_layout",
]
