"""Exact rosette symmetry of a planar complex: the groups cN and dN, their action, and the
triangulation made invariant.

A rosette group acts about a centre c with an axis at angle φ: in the frame w = e^{-iφ}(z − c),
element ``k`` (0 ≤ k < N) is the rotation w ↦ e^{2πik/N} w and, in dN, element ``N + k`` is the
reflection w ↦ e^{2πik/N} w̄ (its mirror at angle πk/N). A complex has the symmetry when the group
permutes its vertices and maps faces to faces: :class:`Symmetry` holds the group, the frame and
``perms`` (G, V), ``perms[g, v]`` the vertex at g·v, so ``perms[g][perms[h]] == perms[gh]``.

Why the triangulation needs fixing. A symmetric point set has many co-circular quadruples (a point
p and q beside a mirror with their images p′, q′ form an isosceles trapezoid; p, q, Rq, Rp likewise
about a rotation's bisector), and a Delaunay triangulation splits each such cell one way, which
the group does not respect. :func:`symmetric_faces` finds the faces that the group does not map to
faces, merges them across their co-circular edges into the cells of the Delaunay subdivision (convex
polygons), triangulates one cell of each orbit and copies it to the others; a cell that a group
element maps onto itself gets a new vertex at its centroid (fixed by that element) and a fan, the
only invariant triangulation in general. The centre of the group is always a vertex, so no cell
is turned onto itself by a rotation.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from freeform.engine.errors import ComplexError, ParameterError
from freeform.engine.records import frozen

#: the orders a rosette group may have (``--symmetry cN|dN``)
ORDERS = range(2, 25)
#: points that a group element maps within this fraction of the design's size of one another
#: are the same point
MATCH_TOL = 1e-9
#: an edge whose two faces' four points are co-circular to this fraction of the fourth power
#: of their longest edge is a tie of the Delaunay triangulation
TIE_TOL = 1e-9


@dataclass(frozen=True)
class Group:
    """A rosette group: ``kind`` "c" (rotations) or "d" (rotations and mirrors), order N."""

    kind: str
    n: int

    def __str__(self) -> str:
        return f"{self.kind}{self.n}"

    @property
    def size(self) -> int:
        """The number of elements: N, or 2N with the mirrors."""
        return self.n * (2 if self.kind == "d" else 1)

    @property
    def wedge(self) -> float:
        """The angle of a fundamental domain (radians): 2π/N, or π/N between two mirrors."""
        return 2 * np.pi / self.size

    def act(self, g: int, w: np.ndarray) -> np.ndarray:
        """Element g applied to frame coordinates w (complex, any shape)."""
        k, mirror = g % self.n, g >= self.n
        return np.exp(2j * np.pi * k / self.n) * (np.conj(w) if mirror else w)

    def inverse(self, g: int) -> int:
        """The element undoing g (a reflection is its own inverse)."""
        return g if g >= self.n else (-g) % self.n


def parse_group(text: str, flag: str = "--symmetry") -> Group:
    """``"d8"`` → Group("d", 8); a ParameterError naming the flag otherwise.

    >>> parse_group("D12"), parse_group("c5")
    (Group(kind='d', n=12), Group(kind='c', n=5))
    """
    m = re.fullmatch(r"\s*([cCdD])\s*(\d{1,3})\s*", str(text))
    n = int(m.group(2)) if m else 0
    if not m or n not in ORDERS:
        raise ParameterError(
            f"{flag}: expected cN or dN with N from {ORDERS.start} to {ORDERS.stop - 1} "
            f"(rotations, or rotations and mirrors; got {text!r})"
        )
    return Group(m.group(1).lower(), n)


@dataclass(frozen=True, eq=False)
class Symmetry:
    """A complex's symmetry: the group, its frame in the complex's drawing and its permutation
    of the vertices.

    centre : (2,) float64   the fixed point (a vertex of the complex sits on it)
    axis   : float          the frame's angle φ (radians): dN's first mirror
    perms  : (G, V) int64   perms[g, v] = the vertex at g·v
    """

    group: Group
    centre: np.ndarray
    axis: float
    perms: np.ndarray

    @property
    def centre_vertex(self) -> int:
        """The vertex every element fixes."""
        fixed = np.flatnonzero((self.perms == np.arange(self.perms.shape[1])).all(axis=0))
        return int(fixed[0])

    def orbits(self) -> np.ndarray:
        """(V,) int64: each vertex's orbit, numbered by its smallest vertex."""
        return self.perms.min(axis=0)


def to_frame(z: np.ndarray, centre, axis: float) -> np.ndarray:
    """Complex points z in the frame of a group about ``centre`` with axis ``axis``."""
    return np.exp(-1j * axis) * (z - complex(centre[0], centre[1]))


def from_frame(w: np.ndarray, centre, axis: float) -> np.ndarray:
    return complex(centre[0], centre[1]) + np.exp(1j * axis) * w


def permutations(
    points: np.ndarray, group: Group, centre, axis: float, what: str = ""
) -> np.ndarray:
    """(G, V) int64: the vertex at each element's image of each point (points (V, 2)), or a
    ComplexError naming a point whose image is no point (to MATCH_TOL of their extent)."""
    z = points[:, 0] + 1j * points[:, 1]
    w = to_frame(z, centre, axis)
    size = float(np.abs(w).max()) or 1.0
    tree = cKDTree(np.stack([w.real, w.imag], 1) / size)
    out = np.empty((group.size, len(z)), np.int64)
    for g in range(group.size):
        gw = group.act(g, w) / size
        d, idx = tree.query(np.stack([gw.real, gw.imag], 1))
        bad = d > MATCH_TOL
        if bad.any():
            v = int(np.argmax(bad))
            where = f"{what}: " if what else ""
            raise ComplexError(
                f"{where}the drawing does not have {group} symmetry: the image of vertex {v} "
                f"({points[v, 0]:.6g}, {points[v, 1]:.6g}) is no vertex"
            )
        out[g] = idx
    return out


def make_symmetry(
    points: np.ndarray, group: Group, centre, axis: float, what: str = ""
) -> Symmetry:
    """The :class:`Symmetry` of points (V, 2) that the group maps onto themselves."""
    perms = permutations(np.asarray(points, np.float64), group, centre, axis, what)
    sym = Symmetry(group, frozen(np.asarray(centre, np.float64)), float(axis), frozen(perms))
    if not (perms == np.arange(perms.shape[1])).all(axis=0).any():
        raise ComplexError(f"{what + ': ' if what else ''}no vertex at the centre of {group}")
    return sym


# ----------------------------------------------------------------------------- faces


def _face_keys(faces: np.ndarray, n: int) -> np.ndarray:
    """(F,) int64: a key per face, the same for any order of its vertices."""
    f = np.sort(faces, axis=1)
    return (f[:, 0] * n + f[:, 1]) * n + f[:, 2]


def invariant(faces: np.ndarray, perms: np.ndarray) -> np.ndarray:
    """(F,) bool: the faces that every element maps to a face."""
    n = perms.shape[1]
    keys = np.sort(_face_keys(faces, n))
    ok = np.ones(len(faces), bool)
    for p in perms:
        k = _face_keys(p[faces], n)
        at = np.minimum(np.searchsorted(keys, k), len(keys) - 1)
        ok &= keys[at] == k
    return ok


def symmetric_faces(
    points: np.ndarray, faces: np.ndarray, sym: Symmetry
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A triangulation of the same points that the group maps onto itself (module docstring).

    points : (V, 2) float64   faces : (F, 3) int64 (a Delaunay or constrained Delaunay
    triangulation, or any triangulation whose non-invariant faces are co-circular ties)
    Returns (points (V', 2), faces (F', 3), perms (G, V')): V' ≥ V where a cell needed a centre.
    A ComplexError when the non-invariant faces are not ties.
    """
    faces = np.asarray(faces, np.int64)
    bad = ~invariant(faces, sym.perms)
    if not bad.any():
        return points, faces, sym.perms
    cells = tie_cells(points, faces, bad, sym.perms)
    if any(len(c) == 3 for c in cells):  # a lone triangle without its copies: no tie
        raise ComplexError(
            f"the triangulation cannot be made {sym.group}-symmetric (faces that are not "
            "co-circular ties differ between copies)"
        )
    new_faces, new_points, perms = _retriangulate(points, faces, cells, sym)
    out = counter_clockwise(new_points, np.concatenate([faces[~bad], new_faces]))
    if not invariant(out, perms).all():
        raise ComplexError(
            f"the triangulation cannot be made {sym.group}-symmetric (faces that are not "
            "co-circular ties differ between copies)"
        )
    return new_points, out, perms


def tie_cells(
    points: np.ndarray, faces: np.ndarray, bad: np.ndarray, perms, at=None
) -> list[np.ndarray]:
    """The vertex sets of the polygons that the non-invariant faces make when joined across
    co-circular edges that the group does not keep (each a convex cyclic polygon: part of a
    Delaunay cell; an edge the group keeps, such as a mirror's, is never crossed). ``at``:
    vertex indices (k,) → their positions (k, 2) side by side (a torus unwraps them; by default
    ``points[idx]``)."""
    at = at or (lambda idx: points[idx])
    kept_edges = _invariant_edges(faces, perms)
    idx = np.flatnonzero(bad)
    f = faces[idx]
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    opp = np.concatenate([f[:, 2], f[:, 0], f[:, 1]])
    owner = np.tile(np.arange(len(f)), 3)
    key = np.sort(e, axis=1)
    order = np.lexsort((key[:, 1], key[:, 0]))
    key, owner, opp, e = key[order], owner[order], opp[order], e[order]
    same = (key[1:] == key[:-1]).all(axis=1)
    parent = np.arange(len(f))

    def root(a: int) -> int:
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a

    n = perms.shape[1]
    for i in np.flatnonzero(same):
        a, b = e[i]
        if min(a, b) * n + max(a, b) in kept_edges:
            continue
        if _cocircular(at(np.array([a, b, opp[i], opp[i + 1]]))):
            ra, rb = root(owner[i]), root(owner[i + 1])
            parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([root(i) for i in range(len(f))])
    return [np.unique(f[roots == r]) for r in np.unique(roots)]


def _invariant_edges(faces: np.ndarray, perms: np.ndarray) -> set[int]:
    """The edges (keys min·V + max) that every element maps to edges."""
    n = perms.shape[1]
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    keys = np.unique(np.sort(e, axis=1) @ np.array([n, 1]))
    ok = np.ones(len(keys), bool)
    ends = np.stack([keys // n, keys % n], 1)
    for p in perms:
        img = np.sort(p[ends], axis=1) @ np.array([n, 1])
        ok &= np.isin(img, keys)
    return set(keys[ok].tolist())


def _cocircular(q: np.ndarray) -> bool:
    """Whether four points (4, 2) lie on one circle (to TIE_TOL of their longest edge⁴)."""
    d = q[:3] - q[3]
    m = np.column_stack([d, (d**2).sum(axis=1)])
    span = np.ptp(q, axis=0).max()
    return abs(np.linalg.det(m)) <= TIE_TOL * span**4


def _retriangulate(points, faces, cells, sym: Symmetry):
    """Faces for every cell: one of each orbit triangulated (a fan from a vertex, or from a new
    centroid vertex when an element maps the cell onto itself) and copied by the group."""
    perms = sym.perms
    n = perms.shape[1]
    done: set[tuple] = set()
    out_faces: list[np.ndarray] = []
    extra_pts: list[np.ndarray] = []
    extra_perm: list[np.ndarray] = []  # per new orbit: (G,) indices of its copies
    for cell in cells:
        if tuple(cell) in done:
            continue
        images = [np.sort(p[cell]) for p in perms]
        for im in images:
            done.add(tuple(im))
        ring = _ccw_ring(points, cell)
        stab = [g for g, im in enumerate(images) if np.array_equal(im, cell)]
        if len(stab) == 1:
            fan = np.stack([np.full(len(ring) - 2, ring[0]), ring[1:-1], ring[2:]], 1)
            seen = set()
            for p, im in zip(perms, images, strict=True):
                if tuple(im) not in seen:
                    seen.add(tuple(im))
                    out_faces.append(p[fan])
            continue
        # an element maps the cell onto itself: a vertex at its centroid, fanned
        c = points[cell].mean(axis=0)
        base = n + sum(len(x) for x in extra_pts)
        copies, ids = {}, np.empty(len(perms), np.int64)
        w = to_frame(complex(c[0], c[1]), sym.centre, sym.axis)
        for g, im in enumerate(images):
            key = tuple(im)
            if key not in copies:
                copies[key] = base + len(copies)
            ids[g] = copies[key]
        pts = np.empty((len(copies), 2))
        for g in range(len(images)):
            gz = from_frame(sym.group.act(g, w), sym.centre, sym.axis)
            pts[ids[g] - base] = [gz.real, gz.imag]
        extra_pts.append(pts)
        extra_perm.append(ids)
        fan = np.stack([np.full(len(ring), -1), ring, np.roll(ring, -1)], 1)
        seen = set()
        for g, (p, im) in enumerate(zip(perms, images, strict=True)):
            if tuple(im) not in seen:
                seen.add(tuple(im))
                f = p[fan]
                f[:, 0] = ids[g]
                out_faces.append(f)
    if not extra_pts:
        return np.concatenate(out_faces), points, perms
    allp = np.concatenate([points, *extra_pts])
    return np.concatenate(out_faces), allp, _extend_perms(sym, perms, extra_perm, len(allp))


def _extend_perms(sym: Symmetry, perms, extra_perm, total: int) -> np.ndarray:
    """The permutations of the old vertices and the new centroid vertices: element g maps the
    copy made by element h to the copy made by g·h."""
    out = np.empty((len(perms), total), np.int64)
    out[:, : perms.shape[1]] = perms
    mult = _multiplication(sym.group)
    for ids in extra_perm:
        for g in range(len(perms)):
            out[g, ids] = ids[mult[g]]
    return out


def _multiplication(group: Group) -> np.ndarray:
    """(G, G) int64: mult[g, h] = the element g·h (found by acting on a generic point)."""
    w = np.array([0.3 + 0.1j])
    img = np.array([group.act(h, w)[0] for h in range(group.size)])
    out = np.empty((group.size, group.size), np.int64)
    for g in range(group.size):
        gh = group.act(g, img)
        out[g] = np.argmin(np.abs(gh[:, None] - img[None, :]), axis=1)
    return out


def _ccw_ring(points: np.ndarray, cell: np.ndarray) -> np.ndarray:
    """A convex cell's vertices counter-clockwise about their mean."""
    q = points[cell]
    c = q.mean(axis=0)
    return cell[np.argsort(np.arctan2(q[:, 1] - c[1], q[:, 0] - c[0]))]


def counter_clockwise(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Faces (F, 3) each turned counter-clockwise in the drawing (a mirror's copy of a face
    runs clockwise)."""
    q = points[faces]
    u, v = q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]
    cw = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0] < 0
    out = np.array(faces, np.int64)
    out[cw] = out[cw][:, ::-1]
    return out


def symmetric_keep(keep: np.ndarray, sym: Symmetry) -> np.ndarray:
    """(V,) bool: a keep mask with every orbit kept only where all its copies were."""
    return frozen(np.asarray(keep, bool)[sym.perms].all(axis=0))
