"""Generated complexes (paper §4.1, §5): Delaunay of random points, triangular and square lattices,
the gadget grid and the odd-order centrepiece.

Every generator returns a validated :class:`~freeform.engine.complex.triangulation.Complex`. Lattice
sizes are given in cells: ``grid=(W, H)`` is W columns by H rows of cells, (W+1)·(H+1) vertices.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay

from freeform.engine.complex.sampling import (
    blue_noise_points,
    box_of,
    check_aspect,
    uniform_points,
)
from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import ParameterError
from freeform.engine.geometry import area2, cross
from freeform.engine.progress import report
from freeform.engine.records import frozen

SAMPLERS = {"blue": blue_noise_points, "uniform": uniform_points}


def delaunay(
    points: int, seed: int = 1, sampler: str = "blue", aspect: float | None = None
) -> Complex:
    """Delaunay triangulation of exactly ``points`` random points in the unit square, or in the
    rectangle of area 1 whose width over height is ``aspect`` (a design for a screen)."""
    if points < 4:
        raise ParameterError(f"--points must be at least 4 (got {points})")
    if sampler not in SAMPLERS:
        raise ParameterError(f"unknown sampler {sampler!r}; choose from {sorted(SAMPLERS)}")
    check_aspect(aspect)
    # progress: points, triangulation, complex (about 0.6, 0.8 and 0.4 s at 10⁵ points)
    report("complex", 0, 3, "passes")
    rng = np.random.default_rng(seed)
    box = box_of(aspect)
    p = SAMPLERS[sampler](points, rng, box)
    unit = p / max(box)  # into the unit square, for the Z-order
    p = p[np.argsort(morton(unit), kind="stable")]
    report("complex", 1, 3, "passes")
    tri = Delaunay(p)
    faces = _drop_flat(tri.simplices, p)
    faces = faces[np.argsort(morton(p[faces].mean(axis=1) / max(box)), kind="stable")]
    report("complex", 2, 3, "passes")
    shape = "" if aspect is None else f", aspect={aspect:g}"
    cx = make_complex(faces, p, source=f"delaunay(points={points}, seed={seed}{shape})")
    report("complex", 3, 3, "passes")
    return cx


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


def along_z(pts: np.ndarray, faces: np.ndarray, side: float):
    """A lattice's vertices and faces numbered along the Z curve (:func:`morton`) over a square
    of ``side`` cells: ``(points (V, 2), faces (F, 3), new (V,))``, ``new`` each old vertex's
    number, for the gadget rows that name vertices."""
    unit = (pts - pts.min(0)) / side
    order = np.argsort(morton(unit), kind="stable")
    new = np.empty(len(order), np.int64)
    new[order] = np.arange(len(order))
    faces = new[faces]
    faces = faces[np.argsort(morton(unit[order][faces].mean(axis=1)), kind="stable")]
    return pts[order], faces, new


def _drop_flat(faces: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Peel hull faces of (numerically) zero area; qhull can leave them on a near-straight hull.

    Only faces with a hull edge are peeled, repeatedly, so the result stays a disk.
    """
    faces = np.asarray(faces, np.int64)
    for _ in range(len(faces)):
        q = p[faces]
        area = np.abs(area2(q))
        scale = (np.linalg.norm(q[:, 1] - q[:, 0], axis=1) + 1e-300) ** 2
        flat = area < 1e-12 * scale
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
    p = _gadget_chances(probs)
    rng = np.random.default_rng(seed)
    kind = rng.choice(3, size=(h, w), p=p)  # 0 diagonal, 1 square, 2 bowtie
    flip = rng.random((h, w)) < 0.5  # which diagonal (diagonal cells and bowties)
    pts, faces, squares, bowties = _grid_cells(w, h, kind, flip)
    # number vertices and faces along the Z curve (see morton), and the gadgets with them
    pts, faces, new = along_z(pts, faces, max(w, h))
    gad = Gadgets(
        square=frozen(new[np.asarray(squares, np.int64)], np.int64),
        bowtie=frozen(new[np.asarray(bowties, np.int64).reshape(-1, 2)], np.int64),
    )
    src = f"grid-gadgets(grid={w}x{h}, seed={seed}, probs={','.join(f'{x:g}' for x in p)})"
    return make_complex(faces, pts, gadgets=gad, source=src)


def _gadget_chances(probs) -> np.ndarray:
    """The three chances (diagonal, square, bowtie), normalised to sum 1."""
    p = np.asarray(probs, np.float64).reshape(-1)
    if p.shape != (3,) or not np.isfinite(p).all() or (p < 0).any() or p.sum() <= 0:
        raise ParameterError(
            "--gadget-probs: expected three non-negative chances DIAG,SQUARE,BOWTIE "
            f"with a positive sum (got {','.join(f'{x:g}' for x in p)})"
        )
    return p / p.sum()


def _grid_cells(w: int, h: int, kind: np.ndarray, flip: np.ndarray):
    """The grid's points (n, 2) and faces (F, 3), cell by cell as :func:`grid_gadgets` says,
    with the square gadgets' centres and the bowties' (a, b)."""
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
    return np.concatenate(xy), np.asarray(faces, np.int64), squares, bowties


def bowtie_star(bowties: int = 5, gaps=0, rings: int = 5) -> Complex:
    """An odd-order centrepiece (paper §5): ``bowties`` bowtie gadgets hung from one vertex.

    The centre v (vertex 0) has a ring of neighbours. Each bowtie takes three consecutive ring
    vertices c, a, b, and the ring vertex after b is its e (the next bowtie's c, or a plain
    ring vertex when ``gaps`` puts some between bowties); outside the ring, f is joined to c,
    a, b and e. So v is the d of every bowtie (and each f its f): a and b have degree 4, and v
    has degree 3K + G for K bowties and G plain ring vertices. Each bowtie's arc at v is split
    in three, so v's rosette has order 2(3K + G) - 3K = 3K + 2G: odd exactly when K is. K = 3
    gives a 9-fold rosette, K = 5 a 15-fold one, K = 1 with 2 gaps a 7-fold one.

    ``gaps``: plain ring vertices after each bowtie, an int or a sequence of K ints (K = 1
    needs at least one, so that c and e differ). ``rings``: concentric rings of ordinary
    vertices around the construction (zipped to it with triangles), so that the centre lies
    deep inside the disk; the centre's depth is ``rings`` + 2.
    """
    k = int(bowties)
    g = np.broadcast_to(np.asarray(gaps, np.int64), (k,)) if k > 0 else np.zeros(0, np.int64)
    if k < 1 or (g < 0).any() or 3 * k + int(g.sum()) < 5 or int(rings) < 1:
        raise ParameterError(
            f"--bowties must be at least 1 (got {k}), with non-negative gaps and at least 5 "
            f"ring vertices in all (3 per bowtie plus the gaps: a single bowtie needs 2 gaps), "
            f"and rings at least 1 (got {rings})"
        )
    ring, roles, nxt = _bowtie_ring(k, g)
    xy, faces, boundary, nxt = _fan(ring, roles, g, nxt)
    nxt = _outer_rings(xy, faces, boundary, nxt, int(rings))
    pts = np.array([[xy[v].real, xy[v].imag] for v in range(nxt)])
    faces = np.asarray(faces, np.int64)
    p = pts[faces]
    flip = area2(p) < 0
    faces[flip] = faces[flip][:, ::-1]
    # listed as (b, a): then the centre is each bowtie's d (naming only; d and f are alike)
    gad = Gadgets(bowtie=frozen(np.array([[b, a] for a, b, _ in roles], np.int64)))
    gap_txt = ",".join(str(int(x)) for x in g)
    src = f"bowtie-star(bowties={k}, gaps={gap_txt}, rings={rings})"
    return make_complex(faces, pts, gadgets=gad, source=src)


def _bowtie_ring(k: int, g: np.ndarray):
    """The centre's ring: vertex ids counter-clockwise (the centre is 0), c, a, b of each
    bowtie then its ``g`` plain vertices; (a, b, ring index of c) per bowtie; the next id."""
    ring: list[int] = []
    roles = []
    nxt = 1
    for i in range(k):
        c, a, b = nxt, nxt + 1, nxt + 2
        ring += [c, a, b]
        roles.append((a, b, len(ring) - 3))
        nxt += 3
        ring += list(range(nxt, nxt + int(g[i])))
        nxt += int(g[i])
    return ring, roles, nxt


def _fan(ring: list[int], roles: list, g: np.ndarray, nxt: int):
    """The centre's fan of triangles on the unit ring and each bowtie's f outside it (joined
    to c, a, b, e). Returns (positions {vertex: complex}, faces, the construction's boundary
    counter-clockwise, the next id)."""
    n1 = len(ring)
    ang = 2 * np.pi * np.arange(n1) / n1
    xy = {0: 0j}
    for t, v in enumerate(ring):
        xy[v] = np.exp(1j * ang[t])
    faces = [[0, ring[t], ring[(t + 1) % n1]] for t in range(n1)]
    boundary = []
    for i, (a, b, ic) in enumerate(roles):
        c, e = ring[ic], ring[(ic + 3) % n1]
        f = nxt
        nxt += 1
        u = np.exp(1j * (ang[ic + 1] + ang[ic + 2]) / 2)
        # f beyond the chords c–a and b–e (else its triangles would fold over the fan)
        reach = [_ray_hits_line(u, xy[p], xy[q]) for p, q in ((c, a), (b, e))]
        xy[f] = max([1.7] + [1.3 * t for t in reach if t is not None]) * u
        faces += [[a, f, c], [a, b, f], [b, e, f]]
        boundary += [c, f]
        boundary += ring[ic + 3 : ic + 3 + int(g[i])]
    return xy, faces, boundary, nxt


def _outer_rings(xy: dict, faces: list, boundary: list[int], nxt: int, rings: int) -> int:
    """``rings`` concentric rings around the construction, zipped to it with triangles (added
    to ``xy`` and ``faces``). They grow by 6 vertices each, as the rings of a triangular lattice
    do, so their vertices have degree about 6; radii keep the edge length about constant.
    Returns the next id."""
    radius = max(abs(xy[v]) for v in boundary)
    for _ in range(rings):
        n = len(boundary) + 6
        step = 2 * np.pi * radius / len(boundary)
        radius = max(radius + 0.7 * step, radius * n / len(boundary))
        outer = list(range(nxt, nxt + n))
        nxt += n
        phase = np.pi / n
        for t, v in enumerate(outer):
            xy[v] = radius * np.exp(1j * (2 * np.pi * t / n + phase))
        faces += _zip_rings(boundary, outer, xy)
        boundary = outer
    return nxt


def _ray_hits_line(u: complex, p: complex, q: complex) -> float | None:
    """Distance along the ray t·u (t > 0) from 0 to the line through p and q, if it hits."""
    d = q - p
    den = cross(u, d)
    if abs(den) < 1e-15:
        return None
    t = cross(p, d) / den
    return float(t) if t > 0 else None


def _zip_rings(inner: list[int], outer: list[int], xy: dict) -> list[list[int]]:
    """Triangulate the annulus between two closed rings, both angularly monotone about 0.

    Walk both rings by angle, each step joining the current pair to whichever next vertex comes
    first around the centre (the classic merge of two sorted cycles).
    """
    ai = np.angle([xy[v] for v in inner]) % (2 * np.pi)
    ao = np.angle([xy[v] for v in outer]) % (2 * np.pi)
    i0, j0 = int(np.argmin(ai)), int(np.argmin(ao))
    ni, no = len(inner), len(outer)
    # unwrap both rings' angles to increase from their first vertex
    ui = np.unwrap(np.roll(ai, -i0))
    uo = np.unwrap(np.roll(ao, -j0))
    ui = np.append(ui, ui[0] + 2 * np.pi)
    uo = np.append(uo, uo[0] + 2 * np.pi)
    faces, i, j = [], 0, 0
    while i < ni or j < no:
        vi, vo = inner[(i0 + i) % ni], outer[(j0 + j) % no]
        if j >= no or (i < ni and ui[i + 1] <= uo[j + 1]):
            faces.append([vi, inner[(i0 + i + 1) % ni], vo])
            i += 1
        else:
            faces.append([vi, outer[(j0 + j + 1) % no], vo])
            j += 1
    return faces
