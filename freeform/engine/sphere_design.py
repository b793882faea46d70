"""Designs on the sphere (issue 14 item 3): the structure, the τ/θ fast path, the design.

The pipeline mirrors the plane's (:mod:`.design`): a :class:`SphereStructure` holds what does
not depend on τ and θ (the sphere complex and its packing, the planar patch and motif tables
built from a topology-only stand-in, :mod:`.sphere_patch`, and the strands, :mod:`.sphere_strands`),
built once by :func:`sphere_structure`; :func:`evaluate_sphere` turns it and (τ, θ) into a
:class:`~.sphere_motifs.SphereGeometry` (unit vectors) in a few vectorised passes; a
:class:`SphereDesign` is the three together. Every point is a unit vector; strands and faces
index ``geometry.points3`` (their shifts are zero).

What a drawing reads: ``structure.strands`` (the planar record: runs, crossings, faces),
``structure.patch`` / ``structure.motifs`` (the planar tables: polygons, segments' polygons),
``geometry.points3`` and ``geometry.segments3``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .motifs import Motifs
from .params import Params, validate
from .patch import CYCLIC, KIND_NAMES, Patch
from .records import Derived
from .sphere_complex import SphereComplex
from .sphere_motifs import SphereGeometry, evaluate_sphere_motifs, line_chunks
from .sphere_patch import SpherePatch, build_sphere_patch
from .sphere_strands import build_sphere_strands
from .spherical import SpherePacking, pack_sphere
from .strands import REGION_NAMES, Strands

#: the default contact angle (radians), Params()'s
THETA = float(np.radians(72.0))


@dataclass(frozen=True, eq=False)
class SphereStructure:
    """Everything about a design on the sphere that does not depend on τ or θ.

    complex, packing   the sphere and its balanced packing (unit centres, angular radii)
    sphere_patch       the planar tables (stand-in complex, patch, motifs) and the patch's
                       instances on the sphere
    strands            the planar record; ``ids`` index the point table, shifts zero
    kept (V,) bool     circles drawn as rosettes (every circle: a sphere has no boundary)
    tau, theta         the reference parameters the strands' faces were ordered at
    """

    complex: SphereComplex
    packing: SpherePacking
    sphere_patch: SpherePatch
    strands: Strands
    kept: np.ndarray
    chunks: tuple  # the motifs' filler chunks with their rays as lines (sphere_motifs)
    tau: float = 0.8
    theta: float = THETA
    derived: Derived = field(default_factory=Derived, repr=False, compare=False)

    @property
    def patch(self) -> Patch:
        return self.sphere_patch.patch

    @property
    def motifs(self) -> Motifs:
        return self.sphere_patch.motifs

    @property
    def geometry(self) -> str:
        return "sphere"


def sphere_structure(
    sc: SphereComplex, sp: SpherePacking | None = None, tau: float = 0.8, theta: float = THETA
) -> SphereStructure:
    """The sphere's patch, motif tables and strands (topology, built once; packs it when no
    packing is given). ``tau``, ``theta``: the reference geometry the faces are ordered at."""
    sp = pack_sphere(sc) if sp is None else sp
    sphp = build_sphere_patch(sc, sp)
    chunks = line_chunks(sphp.motifs)
    ref = evaluate_sphere_motifs(sphp, chunks, np.asarray(sp.centers), float(tau), float(theta))
    return SphereStructure(
        complex=sc,
        packing=sp,
        sphere_patch=sphp,
        strands=build_sphere_strands(sphp.motifs, ref.points3),
        kept=sphp.motifs.kept,
        chunks=chunks,
        tau=float(tau),
        theta=float(theta),
    )


def evaluate_sphere(structure: SphereStructure, tau, theta: float) -> SphereGeometry:
    """Coordinates on the sphere for τ (a float, or (V,) per circle) and θ (radians): the
    per-frame path (no packing, no rebuild)."""
    s = structure
    return evaluate_sphere_motifs(
        s.sphere_patch, s.chunks, np.asarray(s.packing.centers), tau, float(theta)
    )


@dataclass(frozen=True, eq=False)
class SphereDesign:
    """A design on the sphere: its parameters, structure and the coordinates they give."""

    params: Params
    structure: SphereStructure
    geometry: SphereGeometry

    tau_field = None  # no auto τ on the sphere (yet)
    tuned_tau = None
    auto_tau = None

    @property
    def tau(self) -> float:
        return self.params.tau

    @property
    def kept(self) -> np.ndarray:
        return self.structure.kept

    @property
    def points3(self) -> np.ndarray:
        return self.geometry.points3

    @property
    def segments3(self) -> np.ndarray:
        """(K, 2, 3) drawn motif segments (unit vectors)."""
        return self.geometry.segments3

    @property
    def broken_fillers(self) -> int:
        return self.geometry.broken_fillers

    @property
    def periodic(self) -> bool:
        return False

    def strand_points(self) -> np.ndarray:
        """(P, 3) vertices of all strands (CSR by ``structure.strands.ptr``)."""
        return self.geometry.points3[self.structure.strands.ids]

    def rosettes(self) -> list[dict]:
        """One entry per drawn rosette: its circle, order, unit centre, angular radius."""
        s = self.structure
        verts = np.flatnonzero(s.kept)
        order = s.patch.sizes[s.patch.cyclic_of_vertex[verts]]
        c = np.asarray(s.packing.centers)[verts]
        r = np.asarray(s.packing.radii)[verts]
        return [
            {"vertex": int(v), "order": int(n), "center": p.tolist(), "radius": float(a)}
            for v, n, p, a in zip(verts, order, c, r, strict=True)
        ]

    def polygons(self) -> list[dict]:
        """The drawn polygons of the patch (counter-clockwise from outside) at this τ."""
        s = self.structure
        p = s.patch
        pts = s.sphere_patch.points(self.tau)
        out = []
        for g in s.motifs.drawn_polys:
            cyc = p.kind[g] == CYCLIC
            out.append(
                {
                    "kind": KIND_NAMES[p.kind[g]],
                    "vertex": int(p.vertex[g]) if cyc else None,
                    "points": pts[p.poly_ptr[g] : p.poly_ptr[g + 1]].tolist(),
                }
            )
        return out

    def strands(self) -> list[dict]:
        st = self.structure.strands
        z = self.strand_points()
        return [
            {"points": z[st.ptr[i] : st.ptr[i + 1]].tolist(), "closed": bool(st.closed[i])}
            for i in range(st.n_strands)
        ]

    def crossings(self) -> list[dict]:
        st = self.structure.strands
        p = self.geometry.points3[st.cross_id]
        return [
            {"point": q.tolist(), "over": [int(a), int(b)], "under": [int(c), int(d)]}
            for q, (a, b), (c, d) in zip(p, st.over, st.under, strict=True)
        ]

    def faces(self) -> list[dict]:
        st = self.structure.strands
        xyz = self.geometry.points3[st.face_ids]
        return [
            {
                "points": xyz[st.face_ptr[i] : st.face_ptr[i + 1]].tolist(),
                "kind": REGION_NAMES[st.face_kind[i]],
                "parity": int(st.face_parity[i]),
            }
            for i in range(st.n_faces)
        ]


def sphere_evaluate(structure: SphereStructure, params: Params) -> SphereDesign:
    """The design of a structure at ``params`` (τ, θ)."""
    return SphereDesign(params, structure, evaluate_sphere(structure, params.tau, params.theta))


def sphere_design(sc: SphereComplex, params: Params | None = None) -> SphereDesign:
    """The whole pipeline on the sphere: pack, build the structure, evaluate."""
    params = validate(params or Params())
    s = sphere_structure(sc, tau=params.tau, theta=params.theta)
    return sphere_evaluate(s, params)
