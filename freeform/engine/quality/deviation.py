"""Quality of a patch (paper §8 "Choosing a scale factor", paper §7): how far the drawn fillers
are from regular polygons, as a function of τ, and the paper's alternative (a constant offset).

The motif PIC draws in a filler is best when the filler is nearly regular, so the paper scores a
patch by the mean deviation of its pentagons from the regular pentagon
(:func:`freeform.engine.quality.regularity.deviation`, Zabrodsky's measure normalised to unit RMS
radius) and picks the τ that minimises it. *Fillers* here are every drawn non-cyclic polygon
(pentagons, and whatever gadgets add, each measured against the regular polygon with as many
vertices); a design's *error* is the mean over its drawn pentagons only, as in the paper, so that
it is comparable across designs with and without gadgets. "Drawn" means the fillers whose motif
is drawn (those bordering a kept rosette), exactly the non-cyclic polygons of the design file.

The measure of every filler is a dense pass per filler size over the patch's vertex instances
anchor + τ[owner] · spoke, so a whole sweep over τ costs one patch evaluation per τ.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import dot, unit
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.pattern.patch import CYCLIC, PENTAGON, Patch
from freeform.engine.quality.regularity import deviation
from freeform.engine.records import frozen


@dataclass(frozen=True, eq=False)
class FillerGroup:
    """The drawn fillers with n vertices.

    rows : (m,) int64   their positions in :attr:`Fillers.poly`
    inst : (m, n) int64 their patch vertex instances, counter-clockwise
    """

    n: int
    rows: np.ndarray
    inst: np.ndarray


@dataclass(frozen=True, eq=False)
class Fillers:
    """The drawn fillers of a structure (order of ``motifs.drawn_polys``), grouped by size.

    poly : (F,) int64  patch polygon of each filler
    kind : (F,) int8   PENTAGON, HEXAGON, ...
    pentagon : (F,) bool  the fillers the design error averages over
    groups : one :class:`FillerGroup` per filler size
    """

    poly: np.ndarray
    kind: np.ndarray
    pentagon: np.ndarray
    groups: tuple[FillerGroup, ...]

    @property
    def count(self) -> int:
        return len(self.poly)


def fillers(structure) -> Fillers:
    """The drawn fillers of a :class:`~freeform.engine.design.planar.Structure` (computed once per
    structure and kept in ``structure.derived``)."""
    return structure.derived.get(
        ("quality", "fillers"), lambda: fillers_of(structure.patch, structure.motifs.drawn_polys)
    )


def fillers_of(patch: Patch, drawn_polys: np.ndarray) -> Fillers:
    """The non-cyclic polygons among ``drawn_polys`` (D,) of a patch, grouped by size."""
    drawn = np.asarray(drawn_polys, np.int64)
    poly = drawn[patch.kind[drawn] != CYCLIC]
    sizes = patch.sizes[poly]
    groups = []
    for n in np.unique(sizes):
        rows = np.flatnonzero(sizes == n)
        inst = patch.poly_ptr[poly[rows]][:, None] + np.arange(n)
        groups.append(FillerGroup(int(n), frozen(rows), frozen(inst)))
    kind = patch.kind[poly]
    return Fillers(
        poly=frozen(poly),
        kind=frozen(kind),
        pentagon=frozen(kind == PENTAGON),
        groups=tuple(groups),
    )


def filler_deviation(fl: Fillers, points: np.ndarray, normalisation: str = "rms") -> np.ndarray:
    """Deviation from regularity of every filler, given the patch's vertex instances.

    points : (N,) complex128 (``patch.points(tau)``, or any other placement of the instances,
    such as :func:`offset_points`). Returns (F,) float64.
    """
    out = np.empty(fl.count, np.float64)
    for g in fl.groups:
        out[g.rows] = deviation(points[g.inst], normalisation)
    return out


def mean_error(fl: Fillers, dev: np.ndarray) -> float:
    """The design error: the mean deviation over the drawn pentagons (nan if there are none)."""
    d = dev[fl.pentagon]
    return float(d.mean()) if len(d) else float("nan")


def design_deviation(design, normalisation: str = "rms") -> tuple[np.ndarray, np.ndarray]:
    """Per-filler deviations of a design at its own τ (global or per circle).

    Returns (poly (F,) int64 patch polygons, deviation (F,) float64). This is what the
    ``deviation`` drawing style and the viewer colour by.
    """
    fl = fillers(design.structure)
    pts = design.structure.patch.points(design_tau(design))
    return fl.poly, filler_deviation(fl, pts, normalisation)


def design_tau(design):
    """The τ a design was evaluated with: its per-circle field if it has one, else params.tau."""
    field = getattr(design, "tau_field", None)
    return design.params.tau if field is None else field


@dataclass(frozen=True)
class QualityReport:
    """Summary of a design's filler quality (paper §7).

    error          mean deviation of the drawn pentagons (the paper's patch error)
    error_fillers  mean deviation of every drawn filler
    worst          largest filler deviation
    pentagons, fillers  how many were measured
    broken_fillers fillers whose motif used the PIC fallback (paper §4.4)
    """

    error: float
    error_fillers: float
    worst: float
    pentagons: int
    fillers: int
    broken_fillers: int

    def as_dict(self) -> dict:
        return dict(self.__dict__)


def report(design) -> QualityReport:
    """The quality report of a design at its own τ."""
    fl = fillers(design.structure)
    _, dev = design_deviation(design)
    return QualityReport(
        error=mean_error(fl, dev),
        error_fillers=float(dev.mean()) if len(dev) else float("nan"),
        worst=float(dev.max()) if len(dev) else float("nan"),
        pentagons=int(fl.pentagon.sum()),
        fillers=fl.count,
        broken_fillers=int(design.geometry.broken_fillers),
    )


# ----------------------------------------------------------------------------- sweeps


@dataclass(frozen=True, eq=False)
class Sweep:
    """A sweep of one parameter (τ, or an offset distance).

    value (T,)          the parameter values
    error (T,)          mean pentagon deviation at each
    error_fillers (T,)  mean deviation over every drawn filler
    broken (T,) int64   fillers whose motif used the fallback (-1 where not computed)
    """

    value: np.ndarray
    error: np.ndarray
    error_fillers: np.ndarray
    broken: np.ndarray

    @property
    def best(self) -> int:
        """Index of the least error (the first, on ties)."""
        return int(np.nanargmin(self.error))

    @property
    def best_value(self) -> float:
        return float(self.value[self.best])

    @property
    def best_error(self) -> float:
        return float(self.error[self.best])


def tau_range(a: float, b: float, step: float) -> np.ndarray:
    """a, a + step, ..., up to b inclusive (to a hundredth of a step): (T,) float64."""
    if not step > 0 or not b >= a:
        raise ValueError("a range needs step > 0 and b ≥ a")
    count = int(np.floor((b - a) / step + 1e-2)) + 1
    return a + step * np.arange(count)


def sweep_tau(structure, taus, theta: float | None = None, normalisation: str = "rms") -> Sweep:
    """Error for each global τ in ``taus`` (T,). With ``theta`` (radians) the motifs are also
    evaluated and the fallback counted per τ (slower: a motif pass per τ). ``normalisation``:
    see :func:`~freeform.engine.quality.regularity.deviation`."""
    taus = np.asarray(taus, np.float64)
    fl = fillers(structure)
    patch = structure.patch
    err, allm, broken = (np.empty(len(taus)) for _ in range(3))
    for i, t in enumerate(taus):
        dev = filler_deviation(fl, patch.points(float(t)), normalisation)
        err[i] = mean_error(fl, dev)
        allm[i] = dev.mean() if len(dev) else np.nan
        if theta is None:
            broken[i] = -1
        else:
            geo = evaluate_motifs(structure.motifs, float(t), theta, structure.cache)
            broken[i] = geo.broken_fillers
    return Sweep(frozen(taus), frozen(err), frozen(allm), frozen(broken, np.int64))


def least_error(fn, lo: float, hi: float, step: float = 0.01, tol: float = 1e-5):
    """Minimise a 1-D error function: a grid of ``step`` over [lo, hi], then bounded Brent
    (scipy) within one step of the best grid point. Returns (argmin, min). The grid guards
    against the local minima a bare Brent search could settle in."""
    from scipy.optimize import minimize_scalar

    grid = tau_range(lo, hi, step)
    errs = np.array([fn(float(t)) for t in grid])
    k = int(np.nanargmin(errs))
    a, b = max(lo, grid[k] - step), min(hi, grid[k] + step)
    res = minimize_scalar(fn, bounds=(a, b), method="bounded", options={"xatol": tol})
    if res.fun <= errs[k]:
        return float(res.x), float(res.fun)
    return float(grid[k]), float(errs[k])


def best_tau(structure, lo: float = 0.5, hi: float = 0.99, normalisation: str = "rms"):
    """The global τ of least design error, to about 1e-5: (τ, error)."""
    fl = fillers(structure)
    patch = structure.patch
    return least_error(
        lambda t: mean_error(fl, filler_deviation(fl, patch.points(t), normalisation)), lo, hi
    )


# ----------------------------------------------------------------------------- offsets


@dataclass(frozen=True, eq=False)
class OffsetPatch:
    """Vertex instances for cyclic polygons offset inward by a distance d instead of scaled:

        instance = base + d · direction      (linear in d, like the scaled patch is in τ)

    base : (N,) complex128  the instances at τ = 1 (cyclic polygons inscribed in their circles)
    direction : (N,) complex128  how far each moves per unit d (0 for the face incentres)
    """

    base: np.ndarray
    direction: np.ndarray

    def points(self, d: float) -> np.ndarray:
        return self.base + d * self.direction


def offset_patch(patch: Patch) -> OffsetPatch:
    """The paper's alternative to τ (§8): every edge of every cyclic polygon moved inward by the
    same distance d (a parallel offset of the polygon), fillers following their corners.

    A vertex with inward edge normals n₀ (incoming edge) and n₁ (outgoing edge) moves to
    p + d (n₀ + n₁) / (1 + n₀·n₁), the meeting point of the two offset lines. Unlike a scale
    about the centre this moves the tangency vertices T off the line of centres (their two
    edges differ in length), so a pentagon's side T[u,v]–T[v,u] no longer passes exactly through
    the tangency point; it is still shared by the two pentagons across it, so the patch still
    tiles. Valid while d is below the inradius of the offset polygons' shortest edges: a larger d
    turns short edges inside out (the measure then reports those fillers as very irregular).
    """
    base = patch.anchor + np.where(patch.owner >= 0, patch.spoke, 0)
    cyc = patch.kind[patch.poly_of] == CYCLIC
    direction = np.zeros_like(base)
    i = np.flatnonzero(cyc)
    e1 = base[patch.nxt[i]] - base[i]
    e0 = base[i] - base[patch.prv[i]]
    n1 = 1j * unit(e1)  # inward (left) normals: polygons are counter-clockwise
    n0 = 1j * unit(e0)
    direction[i] = (n0 + n1) / (1.0 + dot(n0, n1))
    # filler instances owned by a circle sit on a corner of its cyclic polygon: find that corner
    # across the filler edge starting there or the one ending there
    f = np.flatnonzero(~cyc & (patch.owner >= 0))
    tw, tw_prev = patch.twin[f], patch.twin[patch.prv[f]]
    own = (tw >= 0) & cyc[np.maximum(tw, 0)]
    before = ~own & (tw_prev >= 0) & cyc[np.maximum(tw_prev, 0)]
    src = np.where(own, patch.nxt[np.maximum(tw, 0)], np.maximum(tw_prev, 0))
    # twin_shift carries the twin's frame into ours (nonzero on a torus); directions are shared
    base = base.copy()
    found = own | before
    g = f[found]
    shift = np.where(own, patch.twin_shift[f], patch.twin_shift[patch.prv[f]])[found]
    base[g] = base[src[found]] + shift
    direction[g] = direction[src[found]]
    # a circle without a cyclic polygon (a boundary circle; with layers = 1 its fillers are
    # drawn) has no edges to offset: move its vertices straight toward its centre by d
    h = f[~found]
    direction[h] = -unit(patch.spoke[h])
    return OffsetPatch(frozen(base), frozen(direction))


def sweep_offset(structure, distances, normalisation: str = "rms") -> Sweep:
    """Error for each inward edge offset d in ``distances`` (T,) (world units; scale by the
    radii, e.g. the median kept radius, to compare designs). No motif pass: ``broken`` is -1."""
    d = np.asarray(distances, np.float64)
    fl = fillers(structure)
    op = offset_patch(structure.patch)
    err, allm = np.empty(len(d)), np.empty(len(d))
    for i, t in enumerate(d):
        dev = filler_deviation(fl, op.points(float(t)), normalisation)
        err[i] = mean_error(fl, dev)
        allm[i] = dev.mean() if len(dev) else np.nan
    return Sweep(frozen(d), frozen(err), frozen(allm), frozen(np.full(len(d), -1), np.int64))


def radial_offset_tau(structure, d: float, floor: float = 1e-3) -> np.ndarray:
    """Another reading of "offset by a constant distance": shrink every circle's radius by d and
    inscribe the polygon as before, i.e. the per-circle τ_v = 1 − d / r_v (clipped at ``floor``
    for circles smaller than d). Returns (V,) float64; works with every per-circle τ path."""
    r = structure.packing.radii
    return np.clip(1.0 - d / r, floor, 1.0 - 1e-9)


def median_kept_radius(structure) -> float:
    """Median radius of the kept circles: the unit offset distances are given in."""
    return float(np.median(structure.packing.radii[structure.kept]))
