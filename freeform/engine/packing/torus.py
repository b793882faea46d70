"""Packing a torus complex in a flat torus (paper §6), and the lattice arithmetic it needs.

Every vertex is interior, so the angle sums of 2π fix the radii up to scale (normalised here to a
geometric mean of 1), and the layout on the universal cover repeats under two translations, the
*lattice*.

Layout (:func:`pack_torus`). The planar walk (:func:`.layout.walk`) assigns each vertex one
position and one base direction along a breadth-first vertex tree; directions are sums of face
angles and are consistent all over the torus (a flat torus has translation holonomy only). Each
face is then placed in its own frame from its first corner, and its other corners land on
translates of their vertices' positions: those translations are lattice vectors. The lattice
basis is reduced from all of them (2D Gauss reduction, :func:`lattice_basis`); every translation
is snapped to an exact integer combination.

Frames. ``Packing.face_shift[f, s]`` carries corner s of face f from its vertex's representative
centre into face f's frame; the patch, motifs and strands use it to place each polygon once per
fundamental domain and to unwrap strands and faces across the period boundary. Drawings stamp
one period by the lattice translations that reach a window (:func:`translations`).

The torus complexes themselves come from :mod:`freeform.engine.complex.torus`.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.triangulation import Complex
from freeform.engine.errors import PackingError
from freeform.engine.geometry import cross
from freeform.engine.packing.layout import Packing, flower_directions, walk
from freeform.engine.packing.radii import angle_error, solve_radii
from freeform.engine.packing.symmetry import symmetrised_torus
from freeform.engine.records import frozen
from freeform.engine.tolerances import TANGENCY_TOL

# ----------------------------------------------------------------------------- packing


def pack_torus(cx: Complex, solver: str = "newton") -> Packing:
    """Radii, layout on the universal cover, lattice and per-face frames of a torus complex."""
    topo = cx.topology
    r, iters = solve_radii(topo, solver)
    r = r / np.exp(np.log(r).mean())
    err = angle_error(r, topo)
    z, base, _ = walk(topo, r, 0)
    raw = _face_translations(topo, r, z, base)
    w1, w2, n = _lattice_of(raw, scale=float(np.median(r)))
    w1, w2, z, shift = _normalise(topo.faces, z, w1, w2, n)
    if cx.symmetry is not None:
        r, z, w1, w2, shift = symmetrised_torus(cx.symmetry, r, z, topo.faces, w1, w2, shift)
    terr = _torus_tangency(z, r, topo.faces, shift)
    if terr > TANGENCY_TOL:
        raise PackingError(f"torus layout tangency error {terr:.3g} exceeds {TANGENCY_TOL:g}")
    return Packing(
        radii=frozen(r),
        centers=frozen(np.stack([z.real, z.imag], 1)),
        lattice=frozen(np.array([[w1.real, w1.imag], [w2.real, w2.imag]])),
        face_shift=frozen(shift),
        angle_error=err,
        tangency_error=terr,
        solver=solver,
        iterations=iters,
    )


def _face_translations(topo, r, z, base) -> np.ndarray:
    """(F, 3) complex: each face placed from its first corner, the translation from each
    corner's walk position to where the face puts it (zero at the first corner)."""
    faces = topo.faces
    off = flower_directions(topo, r)
    a = faces[:, 0]
    corner_pos = np.empty(faces.shape, np.complex128)
    corner_pos[:, 0] = z[a]
    for s in (1, 2):
        e = topo.flower_entry(a, faces[:, s])
        corner_pos[:, s] = z[a] + (r[a] + r[faces[:, s]]) * np.exp(1j * (base[a] + off[e]))
    return corner_pos - z[faces]


def _lattice_of(raw: np.ndarray, scale: float):
    """The reduced lattice basis (w1, w2) of the face translations, and each translation's
    integer coordinates (F, 3, 2) in it."""
    basis = lattice_basis(raw.ravel(), tol=1e-6 * scale)
    if len(basis) != 2:
        raise PackingError(f"the torus layout gave a lattice of rank {len(basis)}, not 2")
    w1, w2 = basis
    coef = lattice_coords(raw, w1, w2)
    n = np.round(coef)
    if np.abs(coef - n).max() > 1e-6:
        raise PackingError(
            "face translations are not lattice vectors "
            f"(off by {np.abs(coef - n).max():.2g} periods)"
        )
    return w1, w2, n


def _normalise(faces, z, w1, w2, n):
    """Turn the picture so the first period vector points along +x (and the basis is
    counter-clockwise), and put every representative centre in the fundamental parallelogram
    [0,1)·w1 + [0,1)·w2. Returns (w1, w2, z, face_shift (F, 3) complex)."""
    rot = np.conj(w1) / abs(w1)
    w1, w2, z = w1 * rot, w2 * rot, (z - z[0]) * rot
    if cross(w1, w2) < 0:
        w2 = -w2
        n[..., 1] = -n[..., 1]
    home = np.floor(lattice_coords(z, w1, w2) + 1e-9)
    z = z - home[..., 0] * w1 - home[..., 1] * w2
    n = n + home[faces]
    n = n - n[:, :1]  # each face's frame is its first corner's home
    return w1, w2, z, n[..., 0] * w1 + n[..., 1] * w2


def _torus_tangency(z, r, faces, shift) -> float:
    pos = z[faces] + shift
    worst = 0.0
    for s in range(3):
        t = (s + 1) % 3
        i, j = faces[:, s], faces[:, t]
        d = np.abs(pos[:, s] - pos[:, t])
        worst = max(worst, float((np.abs(d - (r[i] + r[j])) / (r[i] + r[j])).max()))
    return worst


# ----------------------------------------------------------------------------- lattices


def lattice_coords(v: np.ndarray, w1: complex, w2: complex) -> np.ndarray:
    """Coordinates (..., 2) of complex vectors in the basis (w1, w2)."""
    det = cross(w1, w2)
    x = cross(v, w2) / det
    y = cross(w1, v) / det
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
            if abs(cross(p, q)) > tol * abs(p):  # independent
                return _gauss([p, q], tol)
            k = np.round((q / p).real)  # parallel: one-dimensional Euclid
            vs = [p, q - k * p]
            continue
        p, q, w = vs
        if abs(cross(p, q)) <= tol * abs(p):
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
    height = periods[1] * abs(cross(w1, w2)) / abs(w1)
    return (0.0, 0.0, float(width), float(height))
