"""Point samplers for generated complexes. Randomness comes only from the Generator passed in."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

#: The blue-noise minimum distance is sqrt(_FILL / n): loose enough that n points always fit
#: (random sequential adsorption jams near 0.55 * 2 / sqrt(3) ≈ 0.64 of this density).
_FILL = 0.5


def border_points(n: int) -> np.ndarray:
    """About 4·sqrt(n / 2) points evenly spaced along the border of the unit square.

    A Delaunay triangulation of points in a square has only O(log n) hull vertices, joined to the
    inside by fans of slivers; the circle packing then has a handful of huge boundary circles and
    its radii vary wildly. Points on the border give a boundary ring with one vertex per spacing.
    Returns (m, 2) float64, corners included.
    """
    per_side = max(1, int(round(1.0 / (1.2 * np.sqrt(_FILL / max(n, 1))))))
    t = np.arange(per_side) / per_side
    z, o = np.zeros_like(t), np.ones_like(t)
    sides = [np.stack(s, 1) for s in ((t, z), (o, t), (1 - t, o), (z, 1 - t))]
    return np.concatenate(sides)


def uniform_points(n: int, rng: np.random.Generator) -> np.ndarray:
    """Exactly n points: the border points, the rest uniform inside. Returns (n, 2) float64."""
    b = border_points(n)[: max(n - 1, 0)]
    return np.concatenate([b, rng.random((n - len(b), 2))])


def blue_noise_points(n: int, rng: np.random.Generator) -> np.ndarray:
    """Exactly n points in the unit square with a minimum spacing (Poisson-disk, dart throwing).

    The border points come first (see :func:`border_points`) and the rest keep clear of them.

    Vectorised random sequential adsorption on a background grid with cells of side r/√2 (at
    most one point per cell): candidates come in batches, are tested against accepted points in
    the 5×5 cells around them and against each other, and the survivors are accepted. Far faster
    than scipy's PoissonDisk at 10^5 points; the minimum distance is only shrunk (by 10 %) if the
    square jams before n points fit, which does not happen at the default density.
    Returns (n, 2) float64.
    """
    if n <= 0:
        return np.zeros((0, 2))
    r = np.sqrt(_FILL / n)
    pts = border_points(n)[: max(n - 1, 0)]
    stale = 0
    while len(pts) < n:
        grid, cell = _grid_of(pts, r)
        want = n - len(pts)
        cand = rng.random((max(2 * want, 256), 2))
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


def _grid_of(pts: np.ndarray, r: float):
    cell = r / np.sqrt(2.0)
    g = int(np.ceil(1.0 / cell))
    grid = np.full((g + 4, g + 4), -1, np.int64)  # two cells of padding on each side
    if len(pts):
        ij = np.minimum((pts / cell).astype(np.int64), g - 1) + 2
        grid[ij[:, 0], ij[:, 1]] = np.arange(len(pts))
    return grid, cell


def _far_from(cand, pts, grid, cell, r) -> np.ndarray:
    g = grid.shape[0] - 4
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
