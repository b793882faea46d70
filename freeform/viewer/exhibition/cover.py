"""The part of the screen a design covers: the largest rectangle of the window's shape that lies
inside the pattern, so that an exhibition shows its designs edge to edge, with no background.

A design's drawing is its kept rosettes (paper §7, "Selecting interior circles") with their
petals: its outline is ragged, one rosette deep, and a region's is the region's shape. The
pattern certainly covers the kept circles' discs and the triangles of centres of the faces whose
three circles are all kept (the three cyclic polygons and the three fillers between them are all
drawn there, paper §4.3); a gadget's removed circles count as kept in those triangles, their
hole re-tiled by fillers (paper §5). :func:`coverage` rasterises that union on a grid, and
:meth:`Coverage.rectangle` finds the largest rectangle of a given aspect inside it (a binary
search on its size over the grid's summed-area table), the one nearest the pattern's centre.
The viewer fits the screen to that rectangle (``camera.fit`` with no margin) instead of fitting
the whole drawing into the screen.

Periodic designs need none of this (the wallpaper is drawn over any window), nor do globes;
a design in the Poincaré disk is shown whole, its rosettes shrinking toward the rim.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: cells of the coverage grid along the design's longer side: a rosette of a 2,000-point design
#: is about 10 cells across, and the rectangle loses at most a cell on each side to the grid
#: (about 6 px of a 1440-px screen). Rasterising takes about 25 ms at 300 points, 90 ms at
#: 10,000 (measured on 2 cores), once per design shown
GRID_CELLS = 256
#: the most the covering rectangle may zoom in on the fitted view (its width over the width of
#: the drawing fitted whole); a design that covers no rectangle this big (a ring, a thin star)
#: is shown whole instead
MAX_COVER_ZOOM = 2.0


@dataclass(frozen=True)
class Coverage:
    """Where the pattern is: ``mask[i, j]`` for the grid cell whose lower-left corner is
    ``origin + cell · (j, i)`` (rows go up in y), and the bounds of the whole drawing."""

    mask: np.ndarray  # (rows, cols) bool
    origin: tuple[float, float]
    cell: float
    bounds: tuple[float, float, float, float]  # the drawing's (x0, y0, x1, y1)

    def rectangle(
        self, aspect: float, zoomed: bool = False
    ) -> tuple[float, float, float, float] | None:
        """The largest rectangle (x0, y0, x1, y1) whose width over height is ``aspect`` inside
        the pattern, nearest its centre; None if it would zoom in on the whole drawing more
        than ``MAX_COVER_ZOOM`` times (or nothing is covered). ``zoomed``: the view zooms in
        on the whole drawing anyway (to make its bands legible), so any rectangle will do:
        then it zooms in on pattern, not on a hole or a corner of the background."""
        found = largest_inside(self.mask, float(aspect))
        if found is None:
            return None
        i, j, rows, cols = found
        x0, y0 = self.origin[0] + j * self.cell, self.origin[1] + i * self.cell
        w, h = cols * self.cell, rows * self.cell
        cx, cy = x0 + 0.5 * w, y0 + 0.5 * h
        w, h = min(w, h * aspect), min(h, w / aspect)  # exactly the aspect, about the centre
        rect = (cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h)
        bx0, by0, bx1, by1 = self.bounds
        whole = max((bx1 - bx0) / aspect, by1 - by0)  # the height the whole drawing needs
        if not zoomed and whole > MAX_COVER_ZOOM * (rect[3] - rect[1]):
            return None
        return rect


def coverage(design, bounds: tuple[float, float, float, float]) -> Coverage | None:
    """Where a plane design's pattern certainly is (see the module docstring); None for a design
    that repeats, a globe, one in the Poincaré disk (shown whole: its rim is the point of it),
    or one without kept circles. ``bounds``: the drawing's bounds."""
    if getattr(design, "is_globe", False) or design.periodic:
        return None
    if design.structure.packing.geometry == "disk":
        return None
    st = design.structure
    kept = np.asarray(st.kept, bool)
    if not kept.any():
        return None
    centres = np.asarray(st.packing.centers, np.float64)
    radii = np.asarray(st.packing.radii, np.float64)
    x0, y0, x1, y1 = bounds
    cell = max(x1 - x0, y1 - y0) / GRID_CELLS
    shape = (int(np.ceil((y1 - y0) / cell)) + 1, int(np.ceil((x1 - x0) / cell)) + 1)
    mask = np.zeros(shape, bool)
    origin = (x0, y0)
    _discs(mask, origin, cell, centres[kept], radii[kept])
    drawn = kept.copy()  # and the circles gadgets removed: their holes are tiled by fillers
    gadgets = st.complex.gadgets
    drawn[np.asarray(gadgets.square, np.int64)] = True
    drawn[np.asarray(gadgets.bowtie, np.int64).ravel()] = True
    faces = np.asarray(st.complex.faces, np.int64)
    whole = faces[drawn[faces].all(axis=1)]
    _triangles(mask, origin, cell, centres[whole])
    return Coverage(mask, origin, cell, bounds)


def _cells_of_boxes(lo: np.ndarray, hi: np.ndarray, shape: tuple[int, int]):
    """Every grid cell (row, col) whose centre may lie in each box, as flat arrays with the
    index of its box: (k,) ints ``box, row, col``. ``lo``, ``hi``: (n, 2) in cells (x, y)."""
    c0 = np.clip(np.floor(lo[:, 0] - 0.5).astype(np.int64), 0, shape[1] - 1)
    c1 = np.clip(np.ceil(hi[:, 0] - 0.5).astype(np.int64), 0, shape[1] - 1)
    r0 = np.clip(np.floor(lo[:, 1] - 0.5).astype(np.int64), 0, shape[0] - 1)
    r1 = np.clip(np.ceil(hi[:, 1] - 0.5).astype(np.int64), 0, shape[0] - 1)
    nc, nr = c1 - c0 + 1, r1 - r0 + 1
    per = nc * nr
    box = np.repeat(np.arange(len(lo)), per)
    k = np.arange(int(per.sum())) - np.repeat(np.cumsum(per) - per, per)
    return box, r0[box] + k // nc[box], c0[box] + k % nc[box]


def _discs(mask, origin, cell, centres: np.ndarray, radii: np.ndarray) -> None:
    """Mark the cells whose centres lie in the discs. ``centres`` (n, 2), ``radii`` (n,)."""
    c = (centres - origin) / cell
    r = radii / cell
    box, row, col = _cells_of_boxes(c - r[:, None], c + r[:, None], mask.shape)
    d2 = (col + 0.5 - c[box, 0]) ** 2 + (row + 0.5 - c[box, 1]) ** 2
    inside = d2 <= r[box] ** 2
    mask[row[inside], col[inside]] = True


def _triangles(mask, origin, cell, corners: np.ndarray) -> None:
    """Mark the cells whose centres lie in the triangles. ``corners``: (n, 3, 2)."""
    if not len(corners):
        return
    q = (corners - origin) / cell
    box, row, col = _cells_of_boxes(q.min(axis=1), q.max(axis=1), mask.shape)
    px, py = col + 0.5, row + 0.5
    t = q[box]
    sides = []
    for a, b in ((0, 1), (1, 2), (2, 0)):  # which side of each edge the cell's centre is on
        ex, ey = t[:, b, 0] - t[:, a, 0], t[:, b, 1] - t[:, a, 1]
        sides.append(ex * (py - t[:, a, 1]) - ey * (px - t[:, a, 0]))
    s = np.stack(sides)
    inside = (s >= 0).all(axis=0) | (s <= 0).all(axis=0)
    mask[row[inside], col[inside]] = True


def largest_inside(mask: np.ndarray, aspect: float) -> tuple[int, int, int, int] | None:
    """The largest block of cells ``(row, col, rows, cols)`` with ``cols / rows`` about
    ``aspect``, all of them set in ``mask`` (rows, cols) bool, nearest the set cells' centroid;
    None if no cell is set.

    >>> m = np.zeros((6, 10), bool); m[1:5, 2:9] = True
    >>> largest_inside(m, 1.5)
    (1, 2, 4, 6)
    """
    if not mask.any():
        return None
    table = np.zeros((mask.shape[0] + 1, mask.shape[1] + 1), np.int64)
    table[1:, 1:] = mask.cumsum(axis=0).cumsum(axis=1)
    rows_set, cols_set = np.nonzero(mask)
    centre = (rows_set.mean() + 0.5, cols_set.mean() + 0.5)

    def fits(rows: int):
        cols = max(int(round(rows * aspect)), 1)
        if rows > mask.shape[0] or cols > mask.shape[1]:
            return None
        t = table
        count = t[rows:, cols:] - t[:-rows, cols:] - t[rows:, :-cols] + t[:-rows, :-cols]
        full = count == rows * cols
        at = np.argwhere(full)
        if not len(at):
            return None
        d = (at[:, 0] + rows / 2 - centre[0]) ** 2 + (at[:, 1] + cols / 2 - centre[1]) ** 2
        i, j = at[int(np.argmin(d))]
        return int(i), int(j), rows, cols

    lo, hi = 0, mask.shape[0]  # the most rows that fit lies in [lo, hi] (0: none)
    while lo < hi:  # if a block of k rows fits, so does one of k - 1 rows
        mid = (lo + hi + 1) // 2
        if fits(mid) is not None:
            lo = mid
        else:
            hi = mid - 1
    return fits(lo) if lo > 0 else None
