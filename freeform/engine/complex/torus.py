"""Periodic patterns from toroidal complexes (paper §6).

A triangulation of the torus has a circle packing in a flat torus: every vertex is interior,
the angle sums of 2π fix the radii up to scale (normalised here to a geometric mean of 1), and
the layout on the universal cover repeats under two translations, the *lattice*.

Layout (``packing.pack_torus``; this module has the generators and the lattice arithmetic). The
planar walk (packing._walk) assigns each vertex one position and one base direction along a
breadth-first vertex tree; directions are sums of face angles and are consistent all
over the torus (a flat torus has translation holonomy only). Each face is then placed in its own
frame from its first corner, and its other corners land on translates of their vertices'
positions: those translations are lattice vectors. The lattice basis is reduced from all of
them (2D Gauss reduction); every translation is snapped to an exact integer combination.

Frames. ``Packing.face_shift[f, s]`` carries corner s of face f from its vertex's representative
centre into face f's frame; the patch, motifs and strands use it to place each polygon once per
fundamental domain and to unwrap strands and faces across the period boundary.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import PackingError, ParameterError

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


def torus_random(points: int = 200, seed: int = 1, sampler: str = "blue") -> Complex:
    """Periodic Delaunay triangulation of ``points`` random points in the unit square.

    The points are copied into the 3×3 block of unit squares around them; a triangle of that
    triangulation is kept once, from the copy where its lowest-numbered vertex is in the centre.
    """
    if points < 9:
        raise ParameterError(f"--points must be at least 9 for a torus (got {points})")
    rng = np.random.default_rng(seed)
    if sampler == "blue":
        p = _periodic_blue(points, rng)
    elif sampler == "uniform":
        p = rng.random((points, 2))
    else:
        raise ParameterError(f"unknown sampler {sampler!r}; choose from blue, uniform")
    offs = np.array([(dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1)], float)
    big = (p[None, :, :] + offs[:, None, :]).reshape(-1, 2)
    tri = Delaunay(big).simplices
    orig, copy = tri % points, tri // points
    lowest = np.argmin(orig, axis=1)
    keep = copy[np.arange(len(tri)), lowest] == 4  # the centre copy
    faces = orig[keep]
    src = f"torus-random(points={points}, seed={seed})"
    try:
        return make_complex(faces, p, torus=True, source=src)
    except Exception as e:  # too few points: two triangles share a pair of vertices twice
        raise ParameterError(
            f"{src}: the periodic triangulation is not simplicial ({e}); use more points"
        ) from None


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


# ----------------------------------------------------------------------------- lattices


def lattice_coords(v: np.ndarray, w1: complex, w2: complex) -> np.ndarray:
    """Coordinates (..., 2) of complex vectors in the basis (w1, w2)."""
    det = (np.conj(w1) * w2).imag
    x = (np.conj(v) * w2).imag / det
    y = (np.conj(w1) * v).imag / det
    return np.stack([x, y], -1)


def cells(z: np.ndarray, w1: complex, w2: complex) -> np.ndarray:
    """Integer period cell (..., 2) of each point: floor of its lattice coordinates."""
    return np.floor(lattice_coords(z, w1, w2) + 1e-9).astype(np.int64)


def lattice_basis(vectors: np.ndarray, tol: float) -> list[complex]:
    """A reduced basis of the lattice generated by complex vectors (noise below ``tol``).

    Vectors are added one at a time; three vectors in the plane are reduced by subtracting
    from the longest the nearest integer combination of the other two until one vanishes,
    and the remaining pair is Gauss-reduced (|w1| <= |w2|, |Re(w2/w1)| <= 1/2).
    """
    v = vectors[np.abs(vectors) > tol]
    if not len(v):
        return []
    # distinct vectors up to noise, shortest first
    key = np.round(np.stack([v.real, v.imag], 1) / tol).astype(np.int64)
    _, idx = np.unique(key, axis=0, return_index=True)
    v = v[idx]
    v = v[np.argsort(np.abs(v))]
    basis: list[complex] = []
    for x in v:
        basis = _add(basis, complex(x), tol)
    return _gauss(basis, tol) if len(basis) == 2 else basis


def _add(basis: list[complex], x: complex, tol: float) -> list[complex]:
    vs = [b for b in basis] + [x]
    for _ in range(200):
        vs = [u for u in vs if abs(u) > tol]
        vs.sort(key=abs)
        if len(vs) <= 1:
            return vs
        if len(vs) == 2:
            p, q = vs
            if abs((np.conj(p) * q).imag) > tol * abs(p):  # independent
                return _gauss([p, q], tol)
            k = np.round((q / p).real)  # parallel: one-dimensional Euclid
            vs = [p, q - k * p]
            continue
        p, q, w = vs
        if abs((np.conj(p) * q).imag) <= tol * abs(p):
            k = np.round((q / p).real)
            vs = [p, q - k * p, w]
            continue
        cx, cy = lattice_coords(np.array(w), p, q)
        vs = [p, q, w - np.round(cx) * p - np.round(cy) * q]
    raise PackingError("lattice reduction did not converge")


def _gauss(b: list[complex], tol: float) -> list[complex]:
    p, q = b
    for _ in range(100):
        if abs(q) < abs(p):
            p, q = q, p
        k = np.round((q / p).real)
        if k == 0:
            break
        q = q - k * p
    return [p, q] if abs(p) <= abs(q) else [q, p]


def translations(
    lattice: np.ndarray,
    window: tuple[float, float, float, float],
    cell: tuple[float, float, float, float],
) -> np.ndarray:
    """Lattice translations (K,) complex that carry a period with bounds ``cell`` (xmin, ymin,
    xmax, ymax) onto something overlapping ``window``: the copies to stamp."""
    w1 = complex(*lattice[0])
    w2 = complex(*lattice[1])
    corners = np.array(
        [
            complex(window[0], window[1]),
            complex(window[2], window[1]),
            complex(window[0], window[3]),
            complex(window[2], window[3]),
        ]
    )
    cell_c = np.array(
        [
            complex(cell[0], cell[1]),
            complex(cell[2], cell[1]),
            complex(cell[0], cell[3]),
            complex(cell[2], cell[3]),
        ]
    )
    rel = (corners[:, None] - cell_c[None, :]).ravel()
    c = lattice_coords(rel, w1, w2)
    lo, hi = np.floor(c.min(0)) - 1, np.ceil(c.max(0)) + 1
    i, j = np.mgrid[int(lo[0]) : int(hi[0]) + 1, int(lo[1]) : int(hi[1]) + 1]
    t = (i * w1 + j * w2).ravel()
    # keep the translates whose cell box meets the window
    x0, y0 = cell[0] + t.real, cell[1] + t.imag
    x1, y1 = cell[2] + t.real, cell[3] + t.imag
    hit = (x1 >= window[0]) & (x0 <= window[2]) & (y1 >= window[1]) & (y0 <= window[3])
    return t[hit]


def period_window(lattice: np.ndarray, periods: tuple[int, int]) -> tuple[float, ...]:
    """A window (xmin, ymin, xmax, ymax) showing about W×H periods: W·|w1| wide (w1 points
    along +x) and H times the height of one period."""
    w1, w2 = complex(*lattice[0]), complex(*lattice[1])
    width = periods[0] * abs(w1)
    height = periods[1] * abs((np.conj(w1) * w2).imag) / abs(w1)
    return (0.0, 0.0, float(width), float(height))
