"""Generated complexes (DESIGN §1, §7): Delaunay of random points, triangular and square lattices,
the gadget grid and the odd-order centrepiece.

Every generator returns a validated :class:`~freeform.engine.complex.Complex`. Lattice sizes are
given in cells: ``grid=(W, H)`` is W columns by H rows of cells, (W+1)·(H+1) vertices.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from .complex import Complex, Gadgets, make_complex
from .errors import ParameterError
from .records import cross2, frozen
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


#: default chances of a diagonal, a square gadget and a bowtie gadget in each grid cell
GADGET_PROBS = (0.4, 0.3, 0.3)


def grid_gadgets(
    grid: tuple[int, int] = (10, 10), seed: int = 1, probs: tuple[float, ...] = GADGET_PROBS
) -> Complex:
    """The gadget grid (paper §5, its last figure): W×H square cells, each split at random by a
    diagonal, a square gadget or a bowtie gadget, with chances ``probs`` (normalised).

    A diagonal cell is two triangles (either diagonal, evenly). A square-gadget cell gets a
    centre vertex joined to its four corners (4 triangles; the centre is the gadget). A bowtie
    cell gets two vertices a, b on one diagonal c–e (either, evenly), at a third and two thirds
    of it, each joined to the two other corners d, f (6 triangles acd, adb, bde, bef, abf, afc;
    the edge ab is the gadget). Every corner of the grid then has a rosette of order
    8 + 2·(diagonals through it) + (bowties whose d or f it is), odd where that count is odd.
    """
    w, h = _check_grid(grid)
    p = np.asarray(probs, np.float64).reshape(-1)
    if p.shape != (3,) or not np.isfinite(p).all() or (p < 0).any() or p.sum() <= 0:
        raise ParameterError(
            "--gadget-probs: expected three non-negative chances DIAG,SQUARE,BOWTIE "
            f"with a positive sum (got {','.join(f'{x:g}' for x in p)})"
        )
    p = p / p.sum()
    rng = np.random.default_rng(seed)
    kind = rng.choice(3, size=(h, w), p=p)  # 0 diagonal, 1 square, 2 bowtie
    flip = rng.random((h, w)) < 0.5  # which diagonal (diagonal cells and bowties)
    nx = w + 1
    xy = [np.stack(np.meshgrid(np.arange(w + 1.0), np.arange(h + 1.0)), -1).reshape(-1, 2)]
    n = (w + 1) * (h + 1)
    faces, squares, bowties = [], [], []
    for j in range(h):
        for i in range(w):
            # corners counter-clockwise from the lower left: p0 (i, j), p1, p2, p3
            q = [j * nx + i, j * nx + i + 1, (j + 1) * nx + i + 1, (j + 1) * nx + i]
            if flip[j, i]:
                q = q[1:] + q[:1]  # rotate, so the chosen diagonal is q0–q2
            k = kind[j, i]
            if k == 0:
                faces += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
            elif k == 1:
                a = n
                n += 1
                xy.append(np.array([[i + 0.5, j + 0.5]]))
                faces += [[a, q[t], q[(t + 1) % 4]] for t in range(4)]
                squares.append(a)
            else:
                c, d, e, f = q  # the bowtie lies along the diagonal c–e
                a, b = n, n + 1
                n += 2
                pc, pe = xy[0][c], xy[0][e]
                xy.append(np.stack([pc + (pe - pc) / 3, pc + 2 * (pe - pc) / 3]))
                faces += [[a, c, d], [a, d, b], [b, d, e], [b, e, f], [a, b, f], [a, f, c]]
                bowties.append([a, b])
    pts = np.concatenate(xy)
    faces = np.asarray(faces, np.int64)
    # number vertices and faces along the Z curve (see morton), and the gadgets with them
    unit = (pts - pts.min(0)) / max(w, h)
    order = np.argsort(morton(unit), kind="stable")
    new = np.empty(len(order), np.int64)
    new[order] = np.arange(len(order))
    faces = new[faces]
    faces = faces[np.argsort(morton(unit[order][faces].mean(axis=1)), kind="stable")]
    gad = Gadgets(
        square=frozen(new[np.asarray(squares, np.int64)], np.int64),
        bowtie=frozen(new[np.asarray(bowties, np.int64).reshape(-1, 2)], np.int64),
    )
    src = f"grid-gadgets(grid={w}x{h}, seed={seed}, probs={','.join(f'{x:g}' for x in p)})"
    return make_complex(faces, pts[order], gadgets=gad, source=src)
