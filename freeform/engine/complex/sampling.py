"""Point samplers for generated complexes. Randomness comes only from the Generator passed in.

Points fill a rectangle of area 1, the unit square unless a ``box = (width, height)`` is given
(:func:`box_of` makes one of an aspect ratio, so that a design fills a screen): n points have
the same spacing in any box.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from freeform.engine.errors import ParameterError

#: The blue-noise minimum distance is sqrt(_FILL / n): loose enough that n points always fit
#: (random sequential adsorption jams near 0.55 * 2 / sqrt(3) ≈ 0.64 of this density).
_FILL = 0.5


#: the unit square
UNIT = (1.0, 1.0)
#: the widths over heights a random design's rectangle may have (a screen's are 1:3 to 32:9)
ASPECTS = (0.1, 10.0)


def check_aspect(aspect: float | None) -> None:
    """``aspect`` is None (the unit square) or a ratio within :data:`ASPECTS`."""
    if aspect is None:
        return
    lo, hi = ASPECTS
    if isinstance(aspect, bool) or not isinstance(aspect, (int, float)) or not lo <= aspect <= hi:
        raise ParameterError(
            f"--aspect must be a width to height between 1:10 and 10:1 (got {aspect!r})"
        )


def box_of(aspect: float | None) -> tuple[float, float]:
    """The rectangle of area 1 whose width over height is ``aspect`` (None: the unit square).

    >>> box_of(None), box_of(4.0)
    ((1.0, 1.0), (2.0, 0.5))
    """
    if aspect is None:
        return UNIT
    a = float(aspect)
    return (float(np.sqrt(a)), float(1.0 / np.sqrt(a)))


def border_points(n: int, box: tuple[float, float] = UNIT) -> np.ndarray:
    """Points evenly spaced along the border of the box, about 1.2 spacings apart (4·sqrt(n / 2)
    on the unit square).

    A Delaunay triangulation of points in a square has only O(log n) hull vertices, joined to the
    inside by fans of slivers; the circle packing then has a handful of huge boundary circles and
    its radii vary wildly. Points on the border give a boundary ring with one vertex per spacing.
    Returns (m, 2) float64, corners included.
    """
    w, h = box
    step = 1.2 * np.sqrt(_FILL * w * h / max(n, 1))
    tx = np.arange(max(1, int(round(w / step)))) / max(1, int(round(w / step)))
    ty = np.arange(max(1, int(round(h / step)))) / max(1, int(round(h / step)))
    sides = (
        (tx * w, np.zeros_like(tx)),
        (np.full_like(ty, w), ty * h),
        (w - tx * w, np.full_like(tx, h)),
        (np.zeros_like(ty), h - ty * h),
    )
    return np.concatenate([np.stack(s, 1) for s in sides])


def uniform_points(n: int, rng: np.random.Generator, box: tuple[float, float] = UNIT) -> np.ndarray:
    """Exactly n points: the border points, the rest uniform inside. Returns (n, 2) float64."""
    b = border_points(n, box)[: max(n - 1, 0)]
    return np.concatenate([b, rng.random((n - len(b), 2)) * np.asarray(box)])


def blue_noise_points(
    n: int, rng: np.random.Generator, box: tuple[float, float] = UNIT
) -> np.ndarray:
    """Exactly n points in the box with a minimum spacing (Poisson-disk, dart throwing).

    The border points come first (see :func:`border_points`) and the rest keep clear of them.

    Vectorised random sequential adsorption on a background grid with cells of side r/√2 (at
    most one point per cell): candidates come in batches, are tested against accepted points in
    the 5×5 cells around them and against each other, and the survivors are accepted. Far faster
    than scipy's PoissonDisk at 10^5 points; the minimum distance is only shrunk (by 10 %) if the
    box jams before n points fit, which does not happen at the default density.
    Returns (n, 2) float64.
    """
    if n <= 0:
        return np.zeros((0, 2))
    r = np.sqrt(_FILL * box[0] * box[1] / n)
    pts = border_points(n, box)[: max(n - 1, 0)]
    stale = 0
    while len(pts) < n:
        grid, cell = _grid_of(pts, r, box)
        want = n - len(pts)
        cand = rng.random((max(2 * want, 256), 2)) * np.asarray(box)
        ok = _far_from(cand, pts, grid, cell, r)
        cand = cand[ok]
        if len(cand) > 1:
            pairs = cKDTree(cand).query_pairs(r, output_type="ndarray")
            drop = np.zeros(len(cand), bool)
            drop[pairs.max(axis=1)] = True
            cand = cand[~drop]
        cand = cand[:want]
        pts = np.concatenate([pts, cand])
        stale = stale + 1 if len(cand) < max(1, want // 50) else 0
        if stale >= 8:  # jammed: relax the spacing (existing points stay valid)
            r *= 0.9
            stale = 0
    return pts


def _grid_of(pts: np.ndarray, r: float, box: tuple[float, float]):
    cell = r / np.sqrt(2.0)
    g = np.ceil(np.asarray(box) / cell).astype(np.int64)
    grid = np.full((g[0] + 4, g[1] + 4), -1, np.int64)  # two cells of padding on each side
    if len(pts):
        ij = np.minimum((pts / cell).astype(np.int64), g - 1) + 2
        grid[ij[:, 0], ij[:, 1]] = np.arange(len(pts))
    return grid, cell


def _far_from(cand, pts, grid, cell, r) -> np.ndarray:
    g = np.asarray(grid.shape) - 4
    ij = np.minimum((cand / cell).astype(np.int64), g - 1) + 2
    ok = np.ones(len(cand), bool)
    if not len(pts):
        return ok
    for dx in range(-2, 3):
        for dy in range(-2, 3):
            k = grid[ij[:, 0] + dx, ij[:, 1] + dy]
            hit = k >= 0
            d2 = ((cand[hit] - pts[k[hit]]) ** 2).sum(axis=1)
            bad = np.flatnonzero(hit)[d2 < r * r]
            ok[bad] = False
    return ok
