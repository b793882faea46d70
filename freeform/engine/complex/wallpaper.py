"""Exact wallpaper symmetry of a torus complex (``torus-random --symmetry p4|p6|...``, paper §6).

A wallpaper group acts on the plane with a lattice of translations L; on the torus C/L it is the
finite group of its point operations, each taken modulo L. The torus here is the group's own
lattice, spanned by 1 and τ: τ = e^{iπ/3} (hexagonal: p3, p6 and their mirror forms) or τ = i
(square: p4 and its mirror forms; p1 and p2 too). In these coordinates, with a rotation centre of
the highest order at the origin, element ``k`` (0 ≤ k < N) is the rotation w ↦ ε^k w,
ε = e^{2πi/N}, and, in a group with mirrors, element ``N + k`` is w ↦ ε^k (μ w̄ + t): μ = 1 puts
the first mirror along the lattice vector 1 (p31m, p4m, p6m), μ = −1 across it (p3m1), and
t = (1 + i)/2 makes p4g's mirrors miss the fourfold centres. :class:`WallpaperGroup` has the
rosette group's interface (engine/complex/symmetry.py: ``size``, ``act``, ``inverse``), so a torus
complex's :class:`~freeform.engine.complex.symmetry.Symmetry` holds one, about the origin, with
``perms`` found modulo the lattice.

Points (:func:`wallpaper_points`). Every rotation centre of order 3 or more gets a vertex (else the
points nearest it would make a regular polygon that a Delaunay triangulation splits unevenly, as
the rosette groups' centre would). Random points are then thrown in the cell and copied by the
group; a point whose copy by a rotation lies nearer than the spacing's gap is moved onto its
centre, and one nearer than half a gap to a mirror or a glide's axis, or crowded by another
orbit, is dropped. The periodic Delaunay triangulation of the symmetric
points is then the group's own: generic symmetric points have no co-circular ties but the ones a
mirror makes, and those are ruled out by putting points along every mirror, closer than points
off the mirrors come to it, so that its segments are Delaunay edges (:func:`_mirror_points`). A
triangulation that still is not invariant is refused (:func:`wallpaper_symmetry`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from freeform.engine.complex.symmetry import MATCH_TOL, Symmetry, invariant, tie_cells
from freeform.engine.errors import ComplexError, ParameterError
from freeform.engine.records import frozen

HEX = complex(np.exp(1j * np.pi / 3))
#: points along a mirror are at most this many blue-noise radii apart, and points off the
#: mirrors keep this many from them: more than half the step, so no point off a mirror comes
#: into the circle on two neighbours' segment of it (that segment is then a Delaunay edge)
MIRROR_STEP = 0.8
MIRROR_BAND = 0.5
#: the first points beside a crossing of mirrors lie this many steps from it on every mirror
#: through it (equally far, so none comes into the circle on another's segment)
SHELL = 0.9
SQUARE = 1j


@dataclass(frozen=True)
class WallpaperGroup:
    """A wallpaper group acting on the torus C/L of its lattice L = Z + τZ (module docstring).

    name : "p4g"   n : rotation order N   tau : the lattice's second vector
    mirrors : whether it has mirror-type elements   mu, glide : their w ↦ ε^k (μ w̄ + t)
    """

    name: str
    n: int
    tau: complex
    mirrors: bool = False
    mu: float = 1.0
    glide: complex = 0j

    def __str__(self) -> str:
        return self.name

    @property
    def kind(self) -> str:
        """ "d" with mirrors, "c" without (as a rosette group's kind)."""
        return "d" if self.mirrors else "c"

    @property
    def size(self) -> int:
        """The number of elements modulo the lattice: N, or 2N with the mirrors."""
        return self.n * (2 if self.mirrors else 1)

    def act(self, g: int, w: np.ndarray) -> np.ndarray:
        """Element g applied to points w (complex, any shape), not reduced modulo L."""
        eps = np.exp(2j * np.pi * (g % self.n) / self.n)
        if g < self.n:
            return eps * w
        return eps * (self.mu * np.conj(w) + self.glide)

    def inverse(self, g: int) -> int:
        """The element undoing g modulo L (every mirror-type element here is an involution)."""
        return g if g >= self.n else (-g) % self.n

    def reduce(self, w: np.ndarray) -> np.ndarray:
        """Points w moved by lattice vectors into the cell [0, 1)·1 + [0, 1)·τ."""
        a, b = self.coords(w)
        return w - np.floor(a + 1e-12) - np.floor(b + 1e-12) * self.tau

    def coords(self, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Lattice coordinates (a, b) of w = a + b·τ."""
        b = np.imag(w) / self.tau.imag
        return np.real(w) - b * self.tau.real, b

    def nearest(self, d: np.ndarray) -> np.ndarray:
        """The shortest vector among d + L (d complex, any shape): d reduced to about the
        origin (the nearest of the candidates round the rounded coordinates)."""
        a, b = self.coords(d)
        base = d - np.round(a) - np.round(b) * self.tau
        best = base.copy()
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                cand = base + i + j * self.tau
                best = np.where(np.abs(cand) < np.abs(best), cand, best)
        return best

    @property
    def area(self) -> float:
        return float(self.tau.imag)


#: the groups ``--symmetry`` takes for a torus, by name
WALLPAPER_GROUPS: dict[str, WallpaperGroup] = {
    g.name: g
    for g in (
        WallpaperGroup("p1", 1, SQUARE),
        WallpaperGroup("p2", 2, SQUARE),
        WallpaperGroup("p3", 3, HEX),
        WallpaperGroup("p4", 4, SQUARE),
        WallpaperGroup("p6", 6, HEX),
        WallpaperGroup("p31m", 3, HEX, mirrors=True),
        WallpaperGroup("p3m1", 3, HEX, mirrors=True, mu=-1.0),
        WallpaperGroup("p4m", 4, SQUARE, mirrors=True),
        WallpaperGroup("p4g", 4, SQUARE, mirrors=True, glide=(1 + 1j) / 2),
        WallpaperGroup("p6m", 6, HEX, mirrors=True),
    )
}


def parse_wallpaper(text: str, flag: str = "--symmetry") -> WallpaperGroup:
    """``"p6m"`` → its group; a ParameterError naming the flag and the choices otherwise (a
    rosette group cN/dN has no place on a torus)."""
    key = str(text).strip().lower()
    if key in WALLPAPER_GROUPS:
        return WALLPAPER_GROUPS[key]
    why = (
        "a rosette group cN|dN fixes a centre, which a torus has not; "
        if re.fullmatch(r"[cd]\d+", key)
        else ""
    )
    raise ParameterError(
        f"{flag} {text}: a torus takes a wallpaper group; {why}choose one of "
        f"{', '.join(WALLPAPER_GROUPS)}"
    )


# ----------------------------------------------------------------------------- points


def rotation_centres(group: WallpaperGroup, order: int) -> np.ndarray:
    """(k,) complex: the fixed points in the cell of the rotations of exactly ``order``."""
    out = []
    for g in range(1, group.n):
        if group.n // np.gcd(g, group.n) != order:
            continue
        eps = np.exp(2j * np.pi * g / group.n)
        for i in range(-2, 3):
            for j in range(-2, 3):
                out.append((i + j * group.tau) / (1 - eps))
    if not out:
        return np.zeros(0, complex)
    return _distinct(group.reduce(np.array(out)))


def _distinct(w: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """The points of w (complex) that no earlier one equals (to tol), in their order."""
    key = np.round(np.stack([w.real, w.imag], 1) / tol).astype(np.int64)
    _, first = np.unique(key, axis=0, return_index=True)
    return w[np.sort(first)]


def orbit(group: WallpaperGroup, w: complex) -> np.ndarray:
    """The distinct copies of one point in the cell (identity first)."""
    return _distinct(group.reduce(np.array([group.act(g, w) for g in range(group.size)])))


def _snap(
    group: WallpaperGroup, w: np.ndarray, gap: float, band: float
) -> tuple[np.ndarray, np.ndarray]:
    """Points w (m,) moved onto the centre of each rotation that copies them nearer than gap,
    and (m,) bool: whether each is then clear of its copies (on them, or at least gap from
    them, and ``band`` from any mirror or glide axis: the mirrors have their own points,
    :func:`_mirror_points`, and a point moved onto one would crowd them)."""
    w = np.array(w, complex)
    for _ in range(3):
        for g in range(1, group.n):
            d = group.nearest(group.act(g, w) - w)
            near = (np.abs(d) < gap) & (np.abs(d) > 1e-12)
            eps = np.exp(2j * np.pi * g / group.n)  # w ↦ εw + b fixes w + d / (1 − ε)
            w = np.where(near, w + d / (1 - eps), w)
    ok = np.ones(len(w), bool)
    for g in range(1, group.size):
        d = np.abs(group.nearest(group.act(g, w) - w))
        ok &= (d >= (gap if g < group.n else max(gap, 2 * band))) | ((d <= 1e-12) & (g < group.n))
    return group.reduce(w), ok


def _copies_tree(group: WallpaperGroup, w: np.ndarray) -> tuple[cKDTree, np.ndarray]:
    """A tree of the points w (k,) and their 3×3 lattice translates, and each entry's point."""
    shifts = np.array([i + j * group.tau for i in (-1, 0, 1) for j in (-1, 0, 1)])
    big = (w[None, :] + shifts[:, None]).ravel()
    return cKDTree(np.stack([big.real, big.imag], 1)), np.tile(np.arange(len(w)), 9)


def wallpaper_points(
    group: WallpaperGroup, points: int, rng: np.random.Generator, sampler: str = "blue"
) -> np.ndarray:
    """(V, 2) float64: about ``points`` points in the cell that the group maps onto themselves
    modulo L (module docstring): the rotation centres first (the origin is vertex 0), then the
    mirrors' points, then whole orbits of random points."""
    r = np.sqrt(0.5 * group.area / points)
    gap = r if sampler == "blue" else 0.05 * r
    taken = [rotation_centres(group, k) for k in (6, 4, 3)]
    taken = np.concatenate([np.zeros(1, complex), *taken, _mirror_points(group, MIRROR_STEP * r)])
    taken = _distinct(taken)
    for _ in range(400):
        if len(taken) >= points:
            break
        cand = group.reduce(rng.random(64) + rng.random(64) * group.tau)
        cand, ok = _snap(group, cand, gap, MIRROR_BAND * r)
        taken = np.concatenate([taken, *_orbits(group, cand[ok], taken, gap, points)])
    return np.stack([taken.real, taken.imag], 1)


def _orbits(group: WallpaperGroup, cand: np.ndarray, taken: np.ndarray, gap: float, points: int):
    """The orbits (each (k,) complex) of the candidates, in their order, that keep at least gap
    from ``taken``, from one another and from themselves, while the count stays under
    ``points``."""
    tree, _ = _copies_tree(group, taken)
    out, fresh, count = [], np.zeros(0, complex), len(taken)
    for w in cand:
        if count >= points:
            break
        copies = orbit(group, w)
        d, _ = tree.query(np.stack([copies.real, copies.imag], 1))
        if d.min() < gap or not _self_clear(group, copies, gap):
            continue
        if len(fresh) and np.abs(group.nearest(copies[:, None] - fresh[None, :])).min() < gap:
            continue
        out.append(copies)
        fresh = np.concatenate([fresh, copies])
        count += len(copies)
    return out


def _self_clear(group: WallpaperGroup, copies: np.ndarray, gap: float) -> bool:
    """Whether an orbit's distinct copies keep at least gap from one another on the torus."""
    if len(copies) < 2:
        return True
    d = np.abs(group.nearest(copies[:, None] - copies[None, :]))
    return bool(d[~np.eye(len(copies), dtype=bool)].min() >= gap)


def _mirror_points(group: WallpaperGroup, step: float) -> np.ndarray:
    """(k,) complex: points along every mirror, at most ``step`` apart, whole orbits; none
    without mirrors. Each mirror's crossings with the others (rotation centres) are points, the
    first points beside a crossing lie SHELL steps from it on every mirror through it (so none
    of them comes into the circle on its neighbours' segment: the segments are Delaunay edges,
    as the points off the mirrors keep further from them), and the rest are spaced evenly."""
    if not group.mirrors:
        return np.zeros(0, complex)
    lines = [line for g in range(group.n, group.size) for line in _mirror_lines(group, g)]
    out = []
    for a, u, period in lines:
        at = _crossings(a, u, period, lines, group.tau)
        for s0, s1 in zip(at, np.append(at[1:], at[0] + period), strict=True):
            out.append(a + u * _spaced(s0, s1, step))
    return _distinct(group.reduce(np.concatenate(out)))


def _crossings(a: complex, u: complex, period: float, lines, tau: complex) -> np.ndarray:
    """Where the line a + s·u meets the other mirrors, as sorted s in [0, period) (0 alone
    when it meets none)."""
    at = []
    shifts = np.array([i + j * tau for i in range(-4, 5) for j in range(-4, 5)])
    for b, v, _ in lines:
        den = (np.conj(u) * v).imag
        if abs(den) < 1e-12:
            continue
        # a + s·u on the line b + λ + t·v, for the lattice vectors λ near
        at.append((np.conj(b + shifts - a) * v).imag / den)
    if not at:
        return np.zeros(1)
    at = np.mod(np.concatenate(at), period)
    at[at > period - 1e-9] = 0.0
    at = np.sort(at)
    return at[np.concatenate([[True], np.diff(at) > 1e-9])]


def _spaced(s0: float, s1: float, step: float) -> np.ndarray:
    """Parameters from s0 (included) to s1 (excluded): s0, then SHELL steps from each end, and
    evenly between, at most ``step`` apart."""
    length = s1 - s0
    if length <= 2 * step:
        k = max(1, int(np.ceil(length / step)))
        return s0 + length * np.arange(k) / k
    inner = length - 2 * SHELL * step
    k = max(1, int(np.ceil(inner / step)))
    return np.concatenate([[s0], s0 + SHELL * step + inner * np.arange(k + 1) / k])


def _mirror_lines(group: WallpaperGroup, g: int) -> list[tuple[complex, complex, float]]:
    """The mirror lines of element g that cross the cell: (a point, unit direction, the length
    of one period of the line), each as it repeats modulo L; none for a glide."""
    eps = np.exp(2j * np.pi * (g % group.n) / group.n)
    beta = eps * group.mu  # the linear part w ↦ β w̄ reflects in the line at angle arg(β)/2
    u = np.exp(0.5j * np.angle(beta))
    out = []
    for i in range(-2, 3):
        for j in range(-2, 3):
            # w ↦ β w̄ + c (c = ε t + lattice vector) is a reflection iff c ⟂ u: then it fixes c/2
            c = eps * group.glide + i + j * group.tau
            if abs((c * np.conj(u)).real) > 1e-12:
                continue
            period = _line_period(group, u)
            out.append((c / 2, u, period))
    return out


def _line_period(group: WallpaperGroup, u: complex) -> float:
    """The shortest lattice vector along u (a mirror's direction is always a lattice one)."""
    best = np.inf
    for i in range(-3, 4):
        for j in range(-3, 4):
            v = i + j * group.tau
            if abs(v) > 1e-12 and abs((v * np.conj(u)).imag) < 1e-9:
                best = min(best, abs(v))
    return float(best)


# ----------------------------------------------------------------------------- the group's action


def torus_permutations(points: np.ndarray, group: WallpaperGroup, what: str = "") -> np.ndarray:
    """(G, V) int64: the vertex at each element's image (modulo L) of each point (V, 2), or a
    ComplexError naming a point whose image is no point (to MATCH_TOL of the cell)."""
    w = points[:, 0] + 1j * points[:, 1]
    tree, owner = _copies_tree(group, group.reduce(w))
    out = np.empty((group.size, len(w)), np.int64)
    for g in range(group.size):
        gw = group.reduce(group.act(g, w))
        d, idx = tree.query(np.stack([gw.real, gw.imag], 1))
        bad = d > MATCH_TOL
        if bad.any():
            v = int(np.argmax(bad))
            where = f"{what}: " if what else ""
            raise ComplexError(
                f"{where}the torus does not have {group} symmetry: the image of vertex {v} "
                f"({points[v, 0]:.6g}, {points[v, 1]:.6g}) is no vertex"
            )
        out[g] = owner[idx]
    return out


def wallpaper_symmetry(
    points: np.ndarray, faces: np.ndarray, group: WallpaperGroup, what: str = ""
) -> tuple[np.ndarray, Symmetry]:
    """The faces (F, 3) made invariant and the :class:`Symmetry` of a torus complex's points
    (V, 2) and faces (F, 3) under the group (about the origin): the faces no element maps to
    faces are co-circular ties, merged into their cells, one cell of each orbit fanned and
    copied to the others (as engine/complex/symmetry.py does in the plane); a ComplexError
    when they are not ties, or a cell is its own image."""
    points = np.asarray(points, np.float64)
    faces = np.asarray(faces, np.int64)
    perms = torus_permutations(points, group, what)
    bad = ~invariant(faces, perms)
    where = f"{what}: " if what else ""
    if bad.any():
        w = points[:, 0] + 1j * points[:, 1]
        cells = tie_cells(points, faces, bad, perms, at=lambda idx: _side_by_side(group, w, idx))
        fans, done = [], set()
        for cell in cells:
            if tuple(np.sort(cell)) in done:  # another cell's copy: fanned with it
                continue
            done.update(tuple(np.sort(p[cell])) for p in perms)
            fans.append(_fans(group, w, cell, perms))
        if any(f is None for f in fans):
            raise ComplexError(
                f"{where}the periodic triangulation cannot be made {group}-symmetric (a "
                "Delaunay cell is its own image; try another --seed)"
            )
        faces = np.concatenate([faces[~bad], *fans])
        faces = _counter_clockwise(group, w, np.unique(_rolled(faces), axis=0))
        bad = ~invariant(faces, perms)
    if bad.any():
        raise ComplexError(
            f"{where}the periodic triangulation is not {group}-symmetric: face "
            f"{int(np.argmax(bad))} has no image among the faces (try another --seed)"
        )
    sym = Symmetry(group, frozen(np.zeros(2)), 0.0, frozen(perms))  # type: ignore[arg-type]
    return faces, sym


def _side_by_side(group: WallpaperGroup, w: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """(k, 2): the points idx unwrapped to the copies nearest the first (a small cell's)."""
    z = w[idx[0]] + group.nearest(w[idx] - w[idx[0]])
    return np.stack([z.real, z.imag], 1)


def _fans(group: WallpaperGroup, w: np.ndarray, cell: np.ndarray, perms) -> np.ndarray | None:
    """The faces (k, 3) of a tie cell's orbit: the cell fanned from its first vertex in
    counter-clockwise order and copied by every element; None when an element other than
    the identity maps the cell onto itself (it would need a vertex at its centre)."""
    images = [np.sort(p[cell]) for p in perms]
    if sum(np.array_equal(im, np.sort(cell)) for im in images) > 1:
        return None
    q = _side_by_side(group, w, cell)
    c = q.mean(axis=0)
    ring = cell[np.argsort(np.arctan2(q[:, 1] - c[1], q[:, 0] - c[0]))]
    fan = np.stack([np.full(len(ring) - 2, ring[0]), ring[1:-1], ring[2:]], 1)
    return np.concatenate([p[fan] for p in perms])


def _rolled(faces: np.ndarray) -> np.ndarray:
    """Faces (F, 3) each rolled to start at its smallest vertex (so copies made twice match)."""
    k = np.argmin(faces, axis=1)
    idx = (k[:, None] + np.arange(3)) % 3
    f = np.take_along_axis(faces, idx, axis=1)
    flip = f[:, 1] > f[:, 2]  # one order per vertex set: orientation is set afterwards
    f[flip] = f[flip][:, [0, 2, 1]]
    return f


def _counter_clockwise(group: WallpaperGroup, w: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Faces (F, 3) each turned counter-clockwise, its corners unwrapped side by side."""
    d1 = group.nearest(w[faces[:, 1]] - w[faces[:, 0]])
    d2 = group.nearest(w[faces[:, 2]] - w[faces[:, 0]])
    cw = (np.conj(d1) * d2).imag < 0
    out = faces.copy()
    out[cw] = out[cw][:, ::-1]
    return out
