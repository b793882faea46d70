"""Designs on the sphere: the structure, the τ/θ fast path, the design.

The pipeline mirrors the plane's (:mod:`freeform.engine.design.planar`): a :class:`SphereStructure`
holds what does not depend on τ and θ (the sphere complex and its packing, the planar patch and
motif tables built from a topology-only stand-in, :mod:`freeform.engine.pattern.sphere.patch`, and
the strands, :mod:`freeform.engine.pattern.sphere.strands`), built once by :func:`sphere_structure`;
:func:`evaluate_sphere` turns it and (τ, θ) into a :class:`~.sphere_motifs.SphereGeometry` (unit
vectors) in a few vectorised passes; a :class:`SphereDesign` is the three together. Every point is a
unit vector; strands and faces index ``geometry.points3`` (their shifts are zero).

What a drawing reads: ``structure.strands`` (the planar record: runs, crossings, faces),
``structure.patch`` / ``structure.motifs`` (the planar tables: polygons, segments' polygons),
``geometry.points3`` and ``geometry.segments3``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from freeform.engine.complex.sphere import SphereComplex
from freeform.engine.packing.sphere import SpherePacking, pack_sphere
from freeform.engine.params import Params, validate
from freeform.engine.pattern.motifs import Motifs
from freeform.engine.pattern.patch import CYCLIC, KIND_NAMES, Patch
from freeform.engine.pattern.sphere.motifs import (
    SphereGeometry,
    SphereTables,
    evaluate_sphere_motifs,
    sphere_tables,
)
from freeform.engine.pattern.sphere.patch import SpherePatch, build_sphere_patch
from freeform.engine.pattern.sphere.strands import build_sphere_strands
from freeform.engine.pattern.strands import REGION_NAMES, Strands
from freeform.engine.quality.autotau import AutoTau, TauField
from freeform.engine.records import Derived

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

    ``patch`` and ``motifs`` are the planar tables (which instance is which point, which point
    joins which); their planar coordinates belong to the stand-in and mean nothing: the points
    on the sphere are ``sphere_patch.points(τ)`` (patch instances) and the geometry's points3.
    """

    complex: SphereComplex
    packing: SpherePacking
    sphere_patch: SpherePatch
    strands: Strands
    kept: np.ndarray
    tables: SphereTables  # the per-frame pass's own tables: filler charts, chunks (sphere_motifs)
    tau: float = 0.8
    theta: float = THETA
    derived: Derived = field(default_factory=Derived, repr=False, compare=False)

    @property
    def patch(self) -> Patch:
        return self.sphere_patch.patch

    @property
    def motifs(self) -> Motifs:
        return self.sphere_patch.motifs

    #: every point is a unit vector on the sphere (.protocol); a sphere never repeats
    is_globe: ClassVar[bool] = True
    periodic: ClassVar[bool] = False


def sphere_structure(
    sc: SphereComplex, sp: SpherePacking | None = None, tau: float = 0.8, theta: float = THETA
) -> SphereStructure:
    """The sphere's patch, motif tables and strands (topology, built once; packs it when no
    packing is given). ``tau``, ``theta``: the reference geometry the faces are ordered at."""
    sp = pack_sphere(sc) if sp is None else sp
    sphp = build_sphere_patch(sc, sp)
    tables = sphere_tables(sphp, np.asarray(sp.centers), float(tau))
    ref = evaluate_sphere_motifs(sphp, tables, float(tau), float(theta))
    return SphereStructure(
        complex=sc,
        packing=sp,
        sphere_patch=sphp,
        strands=build_sphere_strands(sphp.motifs, ref.points3),
        kept=sphp.motifs.kept,
        tables=tables,
        tau=float(tau),
        theta=float(theta),
    )


def evaluate_sphere(structure: SphereStructure, tau, theta: float) -> SphereGeometry:
    """Coordinates on the sphere for τ (a float, or (V,) per circle) and θ (radians): the
    per-frame path (no packing, no rebuild)."""
    return evaluate_sphere_motifs(structure.sphere_patch, structure.tables, tau, float(theta))


@dataclass(frozen=True, eq=False)
class SphereDesign:
    """A design on the sphere: its parameters, structure and the coordinates they give (a
    :class:`~freeform.engine.design.protocol.DesignProtocol` whose points are unit vectors)."""

    params: Params
    structure: SphereStructure
    geometry: SphereGeometry
    auto_tau: TauField | None = None  # the per-circle τ when params.tau_auto (sphere_quality)

    tuned_tau = None

    @property
    def tau(self):
        """The τ the design was evaluated with: params.tau, or the per-circle (V,) field."""
        return self.params.tau if self.auto_tau is None else self.auto_tau.tau

    @property
    def tau_field(self) -> np.ndarray | None:
        """(V,) float64 per-circle τ, or None for one global τ."""
        return None if self.auto_tau is None else self.auto_tau.tau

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
    def segments(self) -> np.ndarray:
        """(K, 2, 3) drawn motif segments (unit vectors): :attr:`segments3`."""
        return self.geometry.segments3

    @property
    def broken_fillers(self) -> int:
        return self.geometry.broken_fillers

    periodic: ClassVar[bool] = False
    is_globe: ClassVar[bool] = True
    geometry_kind: ClassVar[str] = "sphere"

    def fallback_warning(self) -> str | None:
        """The one warning line for the fillers that fall back (:func:`sphere_fallback_warning`,
        what ``fallbacks.fallback_warning`` gives for a design on the sphere)."""
        return sphere_fallback_warning(self)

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


def sphere_evaluate(
    structure: SphereStructure,
    params: Params,
    tau_field: TauField | None = None,
    optimise: bool = True,
) -> SphereDesign:
    """The design of a structure at ``params`` (τ, θ). With ``params.tau_auto`` the τ per
    circle is ``tau_field`` or, if none is given and ``optimise``, the optimised field for this
    structure and start (:func:`.sphere_quality.sphere_auto_tau`, kept per structure), as the
    plane's ``design.evaluate``."""
    if tau_field is None and params.tau_auto and optimise:
        from freeform.engine.quality.sphere import sphere_auto_tau

        tau_field = sphere_auto_tau(structure, AutoTau(start=params.tau))
    tau = params.tau if tau_field is None else tau_field.tau
    geo = evaluate_sphere(structure, tau, params.theta)
    return SphereDesign(params, structure, geo, auto_tau=tau_field)


def sphere_design(sc: SphereComplex, params: Params | None = None) -> SphereDesign:
    """The whole pipeline on the sphere: pack, build the structure, evaluate."""
    params = validate(params or Params())
    s = sphere_structure(sc, tau=params.tau, theta=params.theta)
    return sphere_evaluate(s, params)


def sphere_fallback_warning(d: SphereDesign) -> str | None:
    """One line naming how many fillers fall back, where (longitude and latitude of their
    centres, degrees) and which (τ, θ) nearby leaves none or fewest (the plane's grid,
    :mod:`freeform.engine.pattern.fallbacks`); None when none does."""
    from freeform.engine.pattern.fallbacks import MAX_TRIES, TAU_GRID, THETA_GRID_DEG

    n = d.geometry.broken_fillers
    if n == 0:
        return None
    s, p = d.structure, d.params
    bad = np.unique(s.motifs.fill_local[~d.geometry.apex_ok])
    ends = d.geometry.points3[s.motifs.fill_ptr[bad] + 3 * s.motifs.n_star]
    lon = np.degrees(np.arctan2(ends[:, 1], ends[:, 0]))
    lat = np.degrees(np.arcsin(np.clip(ends[:, 2], -1, 1)))
    auto = d.auto_tau is not None  # auto τ: the field stays, only θ is tried (as the plane)
    cand = sorted(
        ((float(t), float(th)) for t in ([p.tau] if auto else TAU_GRID) for th in THETA_GRID_DEG),
        key=lambda c: ((c[0] - p.tau) / 0.02) ** 2 + ((c[1] - p.theta_deg) / 2.0) ** 2,
    )
    best = (n, p.tau, p.theta_deg)
    first = [] if auto else [(Params().tau, Params().theta_deg)]
    for t, th in first + cand[:MAX_TRIES]:
        k = evaluate_sphere(s, d.tau if auto else t, np.radians(th)).broken_fillers
        if k < best[0]:
            best = (k, t, th)
        if k == 0:
            break
    left, t, th = best
    tau = "auto" if auto else f"{p.tau:g}"
    what = f"θ {th:g}° leaves " if auto else f"τ {t:g}, θ {th:g}° leave "
    advice = what + ("none" if left == 0 else f"{left}, the fewest")
    return (
        f"{n} filler{'s fall' if n != 1 else ' falls'} back at τ {tau}, θ {p.theta_deg:g}° "
        f"({'their strands bend' if n != 1 else 'its strands bend'}) at longitudes "
        f"{lon.min():.0f}° to {lon.max():.0f}°, latitudes "
        f"{lat.min():.0f}° to {lat.max():.0f}°; {advice}"
    )
