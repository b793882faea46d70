"""Toroidal complexes, the source of periodic patterns (paper §6): a hexagonal torus (every
vertex of degree 6) and the periodic Delaunay triangulation of random points.

A triangulation of the torus has a circle packing in a flat torus, whose layout repeats under two
translations, the *lattice*: :mod:`freeform.engine.packing.torus` packs it and holds the lattice
arithmetic.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ParameterError

#: a symmetric torus's points are triangulated moved by up to this fraction of their spacing
#: (about 1/√points of the cell): enough to split every tie one way, far too little to change a
#: triangle that is not a tie (the ties are then made symmetric, engine/complex/wallpaper.py)
JITTER = 1e-7

# ----------------------------------------------------------------------------- generators


def torus_hex(grid: tuple[int, int] = (6, 6)) -> Complex:
    """W×H vertices on a torus, every vertex of degree 6, rows offset by half a cell.

    With H even the offset rows close up, and the lattice is rectangular: W by H·√3/2 in units
    of the circle diameter, so one period is a seamless rectangular tile.
    """
    w, h = (int(v) for v in grid)
    if w < 3 or h < 4 or h % 2:
        raise ParameterError(
            f"--grid for torus-hex must be at least 3x4 with an even height "
            f"(got {w}x{h}): smaller tori are not simplicial"
        )
    vid = lambda i, j: (i % w) + w * (j % h)  # noqa: E731
    faces = []
    for j in range(h):
        for i in range(w):
            a, b = vid(i, j), vid(i + 1, j)
            c, d = vid(i, j + 1), vid(i + 1, j + 1)
            if j % 2 == 0:  # the row above is shifted right
                faces += [[a, b, d], [a, d, c]]
            else:
                faces += [[a, b, c], [b, d, c]]
    jj, ii = np.mgrid[0:h, 0:w]
    xy = np.stack([(ii + 0.5 * (jj % 2)) / w, jj / h], -1).reshape(-1, 2)
    return make_complex(np.asarray(faces), xy, torus=True, source=f"torus-hex(grid={w}x{h})")


def torus_random(
    points: int = 200, seed: int = 1, sampler: str = "blue", symmetry: str = ""
) -> Complex:
    """Periodic Delaunay triangulation of ``points`` random points in the unit square.

    The points are copied into the 3×3 block of cells around them; a triangle of that
    triangulation is kept once, from the copy where its lowest-numbered vertex is in the centre.
    ``symmetry`` (``p6m``): the points are made in the cell of that wallpaper group's lattice
    and copied by its elements, and the complex gets its exact symmetry
    (:mod:`freeform.engine.complex.wallpaper`).
    """
    if points < 9:
        raise ParameterError(f"--points must be at least 9 for a torus (got {points})")
    if sampler not in ("blue", "uniform"):
        raise ParameterError(f"unknown sampler {sampler!r}; choose from blue, uniform")
    rng = np.random.default_rng(seed)
    src = f"torus-random(points={points}, seed={seed})"
    if symmetry:
        return _symmetric_torus(points, rng, sampler, symmetry, seed)
    p = _periodic_blue(points, rng) if sampler == "blue" else rng.random((points, 2))
    return _periodic_complex(p, 1j, src)


def _periodic_complex(p: np.ndarray, tau: complex, src: str, jitter: float = 0.0) -> Complex:
    """The periodic Delaunay triangulation of points p (V, 2) in the cell of the lattice
    spanned by 1 and tau. ``jitter``: the points are triangulated moved by up to that much,
    alike in every copy, so that co-circular ties (a symmetric point set is full of them) are
    split alike in all nine copies and the triangles kept from different copies fit."""
    n = len(p)
    offs = np.array([(dx + dy * tau.real, dy * tau.imag) for dy in (-1, 0, 1) for dx in (-1, 0, 1)])
    q = p + jitter * np.random.default_rng(0).uniform(-1, 1, p.shape) if jitter else p
    big = (q[None, :, :] + offs[:, None, :]).reshape(-1, 2)
    tri = Delaunay(big).simplices
    orig, copy = tri % n, tri // n
    lowest = np.argmin(orig, axis=1)
    keep = copy[np.arange(len(tri)), lowest] == 4  # the centre copy
    faces = orig[keep]
    try:
        return make_complex(faces, p, torus=True, source=src)
    except Exception as e:  # too few points: two triangles share a pair of vertices twice
        raise ParameterError(
            f"{src}: the periodic triangulation is not simplicial ({e}); use more points"
        ) from None


def _symmetric_torus(points: int, rng, sampler: str, symmetry: str, seed: int) -> Complex:
    """``torus-random --symmetry G``: symmetric points, their periodic Delaunay triangulation
    and its Symmetry (engine/complex/wallpaper.py)."""
    from dataclasses import replace

    from freeform.engine.complex.wallpaper import (
        parse_wallpaper,
        wallpaper_points,
        wallpaper_symmetry,
    )

    group = parse_wallpaper(symmetry)
    src = f"torus-random(points={points}, seed={seed}, symmetry={group})"
    p = wallpaper_points(group, points, rng, sampler)
    cx = _periodic_complex(p, group.tau, src, jitter=JITTER / np.sqrt(points))
    faces, sym = wallpaper_symmetry(p, cx.faces, group, src)
    if not np.array_equal(faces, cx.faces):
        cx = make_complex(faces, p, torus=True, source=src)
    return replace(cx, symmetry=sym)


def _periodic_blue(n: int, rng: np.random.Generator) -> np.ndarray:
    """Blue noise on the torus: dart throwing with distances measured modulo 1."""
    from scipy.spatial import cKDTree

    r = np.sqrt(0.5 / n)
    pts = np.zeros((0, 2))
    for _ in range(200):
        if len(pts) >= n:
            break
        cand = rng.random((max(2 * (n - len(pts)), 64), 2))
        if len(pts):
            d, _ = cKDTree(pts, boxsize=1.0).query(cand)
            cand = cand[d >= r]
        if len(cand) > 1:
            pairs = cKDTree(cand, boxsize=1.0).query_pairs(r, output_type="ndarray")
            drop = np.zeros(len(cand), bool)
            drop[pairs.max(axis=1)] = True
            cand = cand[~drop]
        pts = np.concatenate([pts, cand[: n - len(pts)]])
        r *= 0.97 if len(cand) < 4 else 1.0
    if len(pts) < n:  # jammed (not at this density): top up uniformly
        pts = np.concatenate([pts, rng.random((n - len(pts), 2))])
    return pts
