"""The pipeline: complex → packing → selection → patch → motifs, and the design record.

Stages are pure functions between frozen records. What does not depend on τ and θ is collected
in a :class:`Structure` (built once per complex and selection); :func:`evaluate` turns a
structure and parameters into a :class:`Design` in a few vectorised passes, which is what the
viewer calls every frame. :class:`Pipeline` is the one object that holds state: it caches stage
results and re-runs only what a changed parameter touches.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .autotau import AutoTau, TauField, auto_tau
from .complex import Complex
from .motifs import LinearCache, MotifGeometry, Motifs, build_motifs, linear_cache
from .motifs import evaluate as evaluate_motifs
from .packing import Packing, pack
from .params import Params, validate
from .patch import CYCLIC, KIND_NAMES, Patch, build_patch
from .selection import select
from .strands import REGION_NAMES, Strands, build_strands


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


@dataclass(frozen=True, eq=False)
class Design:
    """A design: its structure, its parameters and the motif coordinates they give."""

    params: Params
    structure: Structure
    geometry: MotifGeometry
    auto_tau: TauField | None = None  # the per-circle τ when params.tau_auto (quality branch)

    @property
    def tau(self):
        """The τ the design was evaluated with: params.tau, or the per-circle (V,) field."""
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
        return self.geometry.points[self.structure.strands.ids]

    def strands(self) -> list[dict]:
        st = self.structure.strands
        z = self.strand_points()
        xy = np.stack([z.real, z.imag], 1)
        return [
            {"points": xy[st.ptr[i] : st.ptr[i + 1]].tolist(), "closed": bool(st.closed[i])}
            for i in range(st.n_strands)
        ]

    def crossings(self) -> list[dict]:
        st = self.structure.strands
        z = self.geometry.points[st.cross_id]
        return [
            {
                "point": [float(p.real), float(p.imag)],
                "over": [int(a), int(b)],
                "under": [int(c), int(d)],
            }
            for p, (a, b), (c, d) in zip(z, st.over, st.under, strict=True)
        ]

    def faces(self) -> list[dict]:
        st = self.structure.strands
        z = self.geometry.points[st.face_ids]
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
    cx: Complex, layers: int = 2, solver: str = "newton", packing: Packing | None = None
) -> Structure:
    """Pack (unless a packing is given), select, and build the patch and motif structure."""
    pk = packing if packing is not None else pack(cx, solver)
    has_polygon = cx.topology.interior.copy()
    kept = select(cx, layers, has_polygon)
    patch = build_patch(cx, pk, has_polygon)
    motifs = build_motifs(patch, kept)
    cache = linear_cache(motifs)
    # strands' combinatorics come from any valid geometry: use the default parameters
    ref = evaluate_motifs(motifs, Params().tau, Params().theta, cache)
    return Structure(
        complex=cx,
        packing=pk,
        layers=layers,
        kept=kept,
        patch=patch,
        motifs=motifs,
        cache=cache,
        strands=build_strands(motifs, ref.points),
    )


def evaluate(structure: Structure, params: Params, tau_field: TauField | None = None) -> Design:
    """Coordinates for (τ, θ): the per-frame path (no packing, no rebuild).

    With ``params.tau_auto`` the per-circle τ is ``tau_field`` or, if none is given, the
    optimised field for this structure starting from ``params.tau`` (computed once per
    structure and start, then cached: θ animation does not re-optimise).
    """
    if tau_field is None and params.tau_auto:
        tau_field = auto_tau(structure, AutoTau(start=params.tau))
    tau = params.tau if tau_field is None else tau_field.tau
    geo = evaluate_motifs(structure.motifs, tau, params.theta, structure.cache)
    return Design(params=params, structure=structure, geometry=geo, auto_tau=tau_field)


def build_design(cx: Complex, params: Params | None = None) -> Design:
    """The whole pipeline from a complex."""
    params = validate(params or Params())
    return evaluate(build_structure(cx, params.layers, params.solver), params)


class Pipeline:
    """The one place that mutates: holds the current complex, stage results and parameters.

    ``set(**changes)`` re-runs only the stages a change touches: a new solver re-packs; new
    layers rebuild the selection and structure; τ and θ only re-evaluate coordinates.
    """

    def __init__(self, cx: Complex, params: Params | None = None):
        self.complex = cx
        self.params = validate(params or Params())
        self._packing: Packing | None = None
        self._structure: Structure | None = None
        self.design = self._rebuild()

    def _rebuild(self) -> Design:
        if self._packing is None:
            self._packing = pack(self.complex, self.params.solver)
        if self._structure is None:
            self._structure = build_structure(
                self.complex, self.params.layers, packing=self._packing
            )
        return evaluate(self._structure, self.params)

    def set(self, **changes) -> Design:
        new = self.params.with_(**changes)
        if new.solver != self.params.solver:
            self._packing = self._structure = None
        elif new.layers != self.params.layers:
            self._structure = None
        self.params = new
        self.design = self._rebuild()
        return self.design

    def set_complex(self, cx: Complex) -> Design:
        self.complex = cx
        self._packing = self._structure = None
        self.design = self._rebuild()
        return self.design
