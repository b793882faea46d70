"""Generated complexes (DESIGN §1): Delaunay of random points, triangular and square lattices.

Every generator returns a validated :class:`~freeform.engine.complex.Complex`. Lattice sizes are
given in cells: ``grid=(W, H)`` is W columns by H rows of cells, (W+1)·(H+1) vertices.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from .complex import Complex, make_complex
from .errors import ParameterError
from .records import cross2
from .sampling import blue_noise_points, uniform_points

SAMPLERS = {"blue": blue_noise_points, "uniform": uniform_points}


def delaunay(points: int, seed: int = 1, sampler: str = "blue") -> Complex:
    """Delaunay triangulation of exactly ``points`` random points in the unit square."""
    if points < 4:
        raise ParameterError(f"--points must be at least 4 (got {points})")
    if sampler not in SAMPLERS:
        raise ParameterError(f"unknown sampler {sampler!r}; choose from {sorted(SAMPLERS)}")
    rng = np.random.default_rng(seed)
    p = SAMPLERS[sampler](points, rng)
    p = p[np.argsort(morton(p), kind="stable")]
    tri = Delaunay(p)
    faces = _drop_flat(tri.simplices, p)
    faces = faces[np.argsort(morton(p[faces].mean(axis=1)), kind="stable")]
    return make_complex(faces, p, source=f"delaunay(points={points}, seed={seed})")


def morton(p: np.ndarray, bits: int = 16) -> np.ndarray:
    """Z-order key of points in the unit square, (n,) uint64.

    Vertices and faces are numbered along this curve so that neighbours in the plane are
    neighbours in memory: every later per-element pass (packing, patch, the per-frame motif
    update) then reads its gathers from cache instead of from all over a large array.
    """
    q = np.clip((p * (1 << bits)).astype(np.uint64), 0, (1 << bits) - 1)
    key = np.zeros(len(p), np.uint64)
    for b in range(bits):
        for axis in range(2):
            bit = (q[:, axis] >> np.uint64(b)) & np.uint64(1)
            key |= bit << np.uint64(2 * b + axis)
    return key


def _drop_flat(faces: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Peel hull faces of (numerically) zero area; qhull can leave them on a near-straight hull.

    Only faces with a hull edge are peeled, repeatedly, so the result stays a disk.
    """
    faces = np.asarray(faces, np.int64)
    for _ in range(len(faces)):
        q = p[faces]
        area2 = np.abs(cross2(q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]))
        scale = (np.linalg.norm(q[:, 1] - q[:, 0], axis=1) + 1e-300) ** 2
        flat = area2 < 1e-12 * scale
        if not flat.any():
            return faces
        e = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)
        _, inv, cnt = np.unique(e, axis=0, return_inverse=True, return_counts=True)
        on_hull = (cnt[inv.ravel()] == 1).reshape(3, -1).any(axis=0)
        peel = flat & on_hull
        if not peel.any():
            return faces
        faces = faces[~peel]
    return faces


def _check_grid(grid: tuple[int, int], minimum: int = 1) -> tuple[int, int]:
    w, h = grid
    if w < minimum or h < minimum:
        raise ParameterError(f"--grid must be at least {minimum}x{minimum} cells (got {w}x{h})")
    return int(w), int(h)


def hex_lattice(grid: tuple[int, int] = (12, 12)) -> Complex:
    """Triangular lattice: W×H rhombic cells, each split into two triangles; interior degree 6.

    Rows are offset by half a cell alternately so that the outline is a rectangle, not a rhombus.
    """
    w, h = _check_grid(grid)
    nx, ny = w + 1, h + 1
    j, i = np.mgrid[0:ny, 0:nx]
    xy = np.stack([i + 0.5 * (j % 2), j * np.sqrt(3) / 2], axis=-1).reshape(-1, 2)
    vid = np.arange(nx * ny).reshape(ny, nx)
    faces = []
    for r in range(h):
        a, b = vid[r, :-1], vid[r, 1:]
        c, d = vid[r + 1, :-1], vid[r + 1, 1:]
        if r % 2 == 0:  # upper row shifted right: split each cell along a–d
            faces += [np.stack([a, b, d], 1), np.stack([a, d, c], 1)]
        else:  # upper row shifted left: split along b–c
            faces += [np.stack([a, b, c], 1), np.stack([b, d, c], 1)]
    return make_complex(np.concatenate(faces), xy, source=f"hex(grid={w}x{h})")


def square_lattice(grid: tuple[int, int] = (12, 12), diagonals: str = "alternate") -> Complex:
    """Square grid of W×H cells with one diagonal per cell.

    ``alternate`` flips the diagonal in a checkerboard (interior degrees 4 and 8, the classic
    8- and 16-fold rosettes); ``same`` uses one direction (combinatorially the hex lattice).
    """
    w, h = _check_grid(grid)
    if diagonals not in ("alternate", "same"):
        raise ParameterError(f"diagonals must be 'alternate' or 'same' (got {diagonals!r})")
    nx, ny = w + 1, h + 1
    j, i = np.mgrid[0:ny, 0:nx]
    xy = np.stack([i, j], axis=-1).reshape(-1, 2).astype(float)
    vid = np.arange(nx * ny).reshape(ny, nx)
    a, b = vid[:-1, :-1].ravel(), vid[:-1, 1:].ravel()
    c, d = vid[1:, :-1].ravel(), vid[1:, 1:].ravel()
    jj, ii = np.mgrid[0:h, 0:w]
    flip = ((ii + jj) % 2 == 1).ravel() if diagonals == "alternate" else np.zeros(w * h, bool)
    f1 = np.where(flip[:, None], np.stack([a, b, c], 1), np.stack([a, b, d], 1))
    f2 = np.where(flip[:, None], np.stack([b, d, c], 1), np.stack([a, d, c], 1))
    return make_complex(np.concatenate([f1, f2]), xy, source=f"square(grid={w}x{h})")
