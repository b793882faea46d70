"""The pipeline: complex → packing → selection → patch → motifs, and the design record.

Stages are pure functions between frozen records. What does not depend on τ and θ is collected
in a :class:`Structure` (built once per complex and selection); :func:`evaluate` turns a
structure and parameters into a :class:`Design` in a few vectorised passes, which is what the
viewer calls every frame. The one object that holds state (it keeps stage results and re-runs
only what a changed parameter touches) is :class:`freeform.engine.model.Model`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np

from freeform.engine.complex.triangulation import Complex
from freeform.engine.design.hyperbolic import hyperbolic_geometry, hyperbolic_parts
from freeform.engine.packing.layout import Packing
from freeform.engine.packing.plane import pack
from freeform.engine.params import Params, validate
from freeform.engine.pattern.motifs import (
    LinearCache,
    MotifGeometry,
    Motifs,
    build_motifs,
    linear_cache,
    x_overlap,
)
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.pattern.patch import CYCLIC, HEXAGON, KIND_NAMES, Patch, build_patch
from freeform.engine.pattern.selection import select
from freeform.engine.pattern.strands import REGION_NAMES, Strands, build_strands
from freeform.engine.pattern.tuning import alpha_per_circle, tuned_tau
from freeform.engine.quality.autotau import AutoTau, TauField, auto_tau
from freeform.engine.records import Derived, frozen


@dataclass(frozen=True, eq=False)
class Structure:
    """Everything about a design that does not depend on τ or θ."""

    complex: Complex
    packing: Packing
    layers: int
    kept: np.ndarray  # (V,) bool: circles drawn as rosettes
    patch: Patch
    motifs: Motifs
    cache: LinearCache
    strands: Strands
    # the reference (τ, θ) the X/PIC choices and strands were made at (τ: a float, or (V,))
    tau: float | np.ndarray = 0.8
    theta: float = np.radians(72.0)
    x_mask: np.ndarray | None = None  # (H,) bool: the patch's hexagons that draw the X
    # a disk packing's motifs built in the hyperbolic plane (engine.design.hyperbolic) and
    # drawn along geodesics; False: the Euclidean construction in the circles' images
    hyperbolic: bool = False
    # values computed from this structure on first use (ℓ, runs, fillers, auto τ, ...)
    derived: Derived = field(default_factory=Derived, repr=False, compare=False)

    #: its points are complex numbers in the plane (or the disk), not unit vectors (.protocol)
    is_globe: ClassVar[bool] = False

    @property
    def periodic(self) -> bool:
        """Whether it repeats under ``packing.lattice`` (a flat torus)."""
        return self.packing.lattice is not None


@dataclass(frozen=True, eq=False)
class Design:
    """A design in the plane or the Poincaré disk: its structure, its parameters and the motif
    coordinates they give (a :class:`~freeform.engine.design.protocol.DesignProtocol`)."""

    params: Params
    structure: Structure
    geometry: MotifGeometry
    auto_tau: TauField | None = None  # the per-circle τ when params.tau_auto (quality branch)
    tuned_tau: np.ndarray | None = None  # (V,) the τ drawn when rosettes are tuned (tuning.py)

    @property
    def tau(self):
        """The τ the design was evaluated with: params.tau, or the per-circle (V,) field (with
        the complex's per-rosette overrides)."""
        if self.tuned_tau is not None:
            return self.tuned_tau
        return self.params.tau if self.auto_tau is None else self.auto_tau.tau

    @property
    def tau_field(self) -> np.ndarray | None:
        """(V,) float64 per-circle τ, or None for one global τ."""
        return None if self.auto_tau is None else self.auto_tau.tau

    @property
    def segments(self) -> np.ndarray:
        """(K, 4) float64 drawn motif segments [x0, y0, x1, y1]."""
        return self.geometry.segments

    @property
    def kept(self) -> np.ndarray:
        return self.structure.kept

    def rosettes(self) -> list[dict]:
        """One entry per drawn rosette: its circle, order (number of star points), centre."""
        s = self.structure
        verts = np.flatnonzero(s.kept)
        polys = s.patch.cyclic_of_vertex[verts]
        order = s.patch.sizes[polys]
        c = s.packing.centers[verts]
        return [
            {"vertex": int(v), "order": int(n), "center": [float(x), float(y)]}
            for v, n, (x, y) in zip(verts, order, c, strict=True)
        ]

    def polygons(self) -> list[dict]:
        """The drawn polygons of the patch (counter-clockwise), evaluated at this τ."""
        p = self.structure.patch
        pts = p.points(self.tau)
        out = []
        for g in self.structure.motifs.drawn_polys:
            q = pts[p.poly_ptr[g] : p.poly_ptr[g + 1]]
            out.append(
                {
                    "kind": KIND_NAMES[p.kind[g]],
                    "vertex": int(p.vertex[g]) if p.kind[g] == CYCLIC else None,
                    "points": np.stack([q.real, q.imag], 1).tolist(),
                }
            )
        return out

    @property
    def broken_fillers(self) -> int:
        return self.geometry.broken_fillers

    def strand_points(self) -> np.ndarray:
        """(P,) complex vertices of all strands (CSR by ``structure.strands.ptr``)."""
        st = self.structure.strands
        return self.geometry.points[st.ids] + st.shift

    def strand_listing(self, midcuts: bool = False):
        """Strands as the design file lists them: (pieces, where).

        pieces: list of (points (m,) complex, closed). In the plane these are the strands.
        On a torus each strand is cut where it passes into another period cell and every piece
        is moved into the base cell, so that each piece's end is the start of the next piece
        in a neighbouring copy (stamped periods meet seamlessly, nothing is listed twice).
        where: (P, 2) int64 [piece, k] of every strand vertex (a vertex on a cut belongs to
        the piece it starts).

        ``midcuts`` (for drawing): cut in the middle of the segment that crosses into the next
        cell instead, at a new vertex where the strand runs straight and nothing crosses, so
        that the bands of the two pieces meet without a seam.
        """
        st = self.structure.strands
        z = self.strand_points()
        ptr, closed = st.ptr, st.closed
        lat = self.structure.packing.lattice
        where = np.empty((len(z), 2), np.int64)
        if lat is None:
            where[:, 0] = np.repeat(np.arange(st.n_strands), np.diff(ptr))
            where[:, 1] = np.arange(len(z)) - ptr[where[:, 0]]
            return [(z[ptr[i] : ptr[i + 1]], bool(closed[i])) for i in range(st.n_strands)], where
        from freeform.engine.packing.torus import cells

        w1, w2 = complex(*lat[0]), complex(*lat[1])
        cell = cells(z, w1, w2)
        pieces = []
        for i in range(st.n_strands):
            lo, hi = ptr[i], ptr[i + 1]
            if closed[i]:
                pieces.append((z[lo:hi], True))
                where[lo:hi, 0], where[lo:hi, 1] = len(pieces) - 1, np.arange(hi - lo)
                continue
            zz, c = z[lo:hi], cell[lo:hi]
            n = hi - lo
            cut = np.flatnonzero((c[1:] != c[:-1]).any(axis=1)) + 1
            starts = np.concatenate([[0], cut])
            ends = np.concatenate([cut, [n - 1]])
            first = len(pieces)
            for a0, e0 in zip(starts, ends, strict=True):
                if a0 == n - 1:
                    break  # the strand's last vertex only closes the period
                t = c[a0, 0] * w1 + c[a0, 1] * w2
                if midcuts:
                    body = zz[a0:e0]
                    head = [(zz[a0 - 1] + zz[a0]) / 2] if a0 > 0 else []
                    if a0 == 0:  # the period's start: continue from the end of the last piece
                        head = [(zz[n - 2] + zz[n - 1]) / 2 - (zz[n - 1] - zz[0])]
                    tail = [(zz[e0 - 1] + zz[e0]) / 2]
                    pts = np.concatenate([head, body, tail]) - t
                    where[lo + a0 : lo + e0, 1] = np.arange(e0 - a0) + 1
                else:
                    pts = zz[a0 : e0 + 1] - t
                    where[lo + a0 : lo + e0, 1] = np.arange(e0 - a0)
                pieces.append((pts, False))
                where[lo + a0 : lo + e0, 0] = len(pieces) - 1
            # the last vertex is the first one a period on: it belongs to the first piece
            where[hi - 1] = (first, 1 if midcuts else 0)
        return pieces, where

    def strands(self) -> list[dict]:
        pieces, _ = self.strand_listing()
        return [{"points": np.stack([p.real, p.imag], 1).tolist(), "closed": c} for p, c in pieces]

    def crossings(self) -> list[dict]:
        st = self.structure.strands
        pieces, where = self.strand_listing()
        over = where[st.ptr[st.over[:, 0]] + st.over[:, 1]]
        under = where[st.ptr[st.under[:, 0]] + st.under[:, 1]]
        z = np.array([pieces[a][0][b] for a, b in over]) if len(over) else np.zeros(0, complex)
        return [
            {
                "point": [float(p.real), float(p.imag)],
                "over": [int(a), int(b)],
                "under": [int(c), int(d)],
            }
            for p, (a, b), (c, d) in zip(z, over, under, strict=True)
        ]

    @property
    def periodic(self) -> bool:
        return self.structure.periodic

    is_globe: ClassVar[bool] = False

    @property
    def geometry_kind(self) -> str:
        """ "plane" (flat tori too) or "disk" (the Poincaré disk), as the packing was made."""
        return self.structure.packing.geometry

    def faces(self) -> list[dict]:
        st = self.structure.strands
        z = self.geometry.points[st.face_ids] + st.face_shift
        xy = np.stack([z.real, z.imag], 1)
        return [
            {
                "points": xy[st.face_ptr[i] : st.face_ptr[i + 1]].tolist(),
                "kind": REGION_NAMES[st.face_kind[i]],
                "parity": int(st.face_parity[i]),
            }
            for i in range(st.n_faces)
        ]

    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the drawn segments."""
        s = self.segments
        if not len(s):
            return (0.0, 0.0, 1.0, 1.0)
        xs, ys = s[:, [0, 2]], s[:, [1, 3]]
        return (float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max()))


def build_structure(
    cx: Complex,
    layers: int = 2,
    solver: str = "newton",
    packing: Packing | None = None,
    tau: float | None = None,
    theta: float | None = None,
    hyperbolic: bool = False,
) -> Structure:
    """Pack (unless a packing is given), select, and build the patch and motif structure.

    ``tau`` and ``theta`` (radians; default Params()) are the structure's reference: they
    choose, for each bowtie barrel, the perfect X or PIC (the X exactly where PIC would
    overlap itself there, paper §5), and they give the geometry the strands' combinatorics
    are read from. Both stay fixed while :func:`evaluate` moves τ and θ. ``hyperbolic``: a disk
    packing's motifs are built in the hyperbolic plane (where that construction applies:
    :func:`~freeform.engine.design.hyperbolic.hyperbolic_parts`).
    """
    pk = packing if packing is not None else pack(cx, solver)
    has_polygon = cx.topology.interior.copy()
    if cx.layout is not None:
        has_polygon &= ~cx.layout.removed  # a gadget's removed circles have no polygon
    kept = select(cx, layers, has_polygon)
    patch = build_patch(cx, pk, has_polygon)
    return _structure(cx, pk, layers, kept, patch, tau, theta, hyperbolic)


def _structure(cx, pk, layers, kept, patch, tau, theta, hyperbolic=False) -> Structure:
    # τ is one number, or the per-circle field auto τ draws with (restructure under auto τ)
    tau = Params().tau if tau is None else float(tau) if np.ndim(tau) == 0 else frozen(tau)
    theta = Params().theta if theta is None else float(theta)
    drawn_tau = tuned_tau(cx.tuning, tau, cx.n_vertices)  # tuned rosettes keep their own τ
    x_mask = barrel_x_mask(patch, drawn_tau, theta)
    motifs = build_motifs(patch, kept, x_mask)
    if cx.symmetry is not None:
        chunks = tuple(replace(c, symmetric=True) for c in motifs.fill_chunks)
        motifs = replace(motifs, symmetric=True, fill_chunks=chunks)
    cache = linear_cache(motifs)
    # strands' combinatorics come from any valid geometry: the reference parameters'
    ref = evaluate_motifs(
        motifs, drawn_tau, theta, cache, alpha_per_circle(cx.tuning, cx.n_vertices)
    )
    s = Structure(
        complex=cx,
        packing=pk,
        layers=layers,
        kept=kept,
        patch=patch,
        motifs=motifs,
        cache=cache,
        strands=build_strands(motifs, ref.points),
        tau=tau,
        theta=theta,
        x_mask=frozen(x_mask),
    )
    if hyperbolic and hyperbolic_parts(s) is not None:
        s = replace(s, hyperbolic=True, derived=s.derived)
    return s


def barrel_x_mask(patch: Patch, tau, theta: float) -> np.ndarray:
    """(H,) bool over the patch's hexagons: where PIC would overlap itself at (τ, θ)."""
    hexes = np.flatnonzero(patch.kind == HEXAGON)
    if not len(hexes):
        return np.zeros(0, bool)
    q = patch.points(tau)[patch.poly_ptr[hexes][:, None] + np.arange(6)]
    return x_overlap(q, theta)


def restructure(structure: Structure, tau, theta: float) -> Structure:
    """The structure with its X/PIC choices remade for (τ, θ) (τ a float or the (V,) per-circle
    field); the same structure when nothing changes. Reuses the packing, selection and patch."""
    s = structure
    if s.x_mask is None or not len(s.x_mask):
        return s
    new = barrel_x_mask(s.patch, tuned_tau(s.complex.tuning, tau, s.complex.n_vertices), theta)
    hexes = np.flatnonzero(s.patch.kind == HEXAGON)
    near = np.searchsorted(hexes, s.motifs.x.near_poly)  # only the barrels that are drawn
    if np.array_equal(new[near], s.x_mask[near]):
        return s
    return _structure(s.complex, s.packing, s.layers, s.kept, s.patch, tau, theta, s.hyperbolic)


def evaluate(
    structure: Structure,
    params: Params,
    tau_field: TauField | None = None,
    optimise: bool = True,
) -> Design:
    """Coordinates for (τ, θ): the per-frame path (no packing, no rebuild).

    With ``params.tau_auto`` the per-circle τ is ``tau_field`` or, if none is given and
    ``optimise``, the optimised field for this structure starting from ``params.tau`` (computed
    once per structure and start, then kept in ``structure.derived``: θ animation does not
    re-optimise). With ``optimise=False`` and no field, one τ (the start) is used: the frame
    path of :class:`~freeform.engine.model.Model` never runs the optimiser.
    """
    if tau_field is None and params.tau_auto and optimise:
        tau_field = auto_tau(structure, AutoTau(start=params.tau))
    tau = params.tau if tau_field is None else tau_field.tau
    cx = structure.complex
    tuned = None
    if cx.tuning is not None:  # per-rosette overrides (engine.pattern.tuning)
        tau = tuned = tuned_tau(cx.tuning, tau, cx.n_vertices)
        if np.ndim(tuned) == 0:
            tuned = None
    if structure.hyperbolic:  # (per-rosette α is the plane's: the θ rule here)
        geo = hyperbolic_geometry(structure, tau, params.theta)
    else:
        alphas = alpha_per_circle(cx.tuning, cx.n_vertices)
        geo = evaluate_motifs(structure.motifs, tau, params.theta, structure.cache, alphas)
    return Design(
        params=params, structure=structure, geometry=geo, auto_tau=tau_field, tuned_tau=tuned
    )


def build_design(cx: Complex, params: Params | None = None) -> Design:
    """The whole pipeline from a complex."""
    params = validate(params or Params())
    s = build_structure(cx, params.layers, params.solver, tau=params.tau, theta=params.theta)
    return evaluate(s, params)
