"""Fillers' regularity on the sphere: the plane's measure in each filler's gnomonic chart, and
per-circle τ (auto τ) for designs on the sphere.

Measure. A filler's vertices are unit vectors p_j. Its chart is the gnomonic projection onto
the tangent plane at n, the normalised mean of its vertices:

    z_j = (p_j·e1 + i p_j·e2) / (p_j·n),        (e1, e2, n) right-handed,

so a polygon counter-clockwise seen from outside stays counter-clockwise. There the plane's
measure (:func:`~.regularity.deviation`, Zabrodsky's, RMS-normalised) is applied unchanged, so
the numbers compare with the plane's. The chart is chosen by the polygon alone, so the measure
does not depend on where the polygon is on the sphere or how it is turned; a regular spherical
n-gon (equal sides and angles) maps to a regular planar n-gon (the rotation by 2π/n about its
centre axis commutes with the projection, and its vertex mean is that axis), so it measures 0.

Distortion. Great circles are straight in the chart, but lengths are not kept: a point at angle r
from n lands at distance tan r (radial scale 1/cos² r, tangential 1/cos r), so a shape whose
vertices lie at different angles from n is stretched by about r²/2 relative to one at the centre.
Regular polygons are not affected (every vertex at the same r); an irregular filler's measure
differs from an isometric chart's (the azimuthal equidistant one, distance r along the geodesic) by
O(r²) of itself. Measured at τ 0.7 to 0.9 (``tests/engine/quality/test_sphere_quality.py`` checks
the bound): on ``sphere --points 300`` the fillers reach r ≤ 0.086 rad (scale ratio 1/cos r ≤ 1.004)
and the two charts' measures differ by at most 0.27 % of the deviation;
``icosphere --subdivisions 2``: r ≤ 0.064, at most 0.16 %; the coarsest spheres are the worst,
``icosphere --subdivisions 0`` (12 rosettes): r ≤ 0.24, 1.6 %. In the limit of a small
polygon the measure is the plane's.

Auto τ. A filler vertex owned by circle v is p = cos(τ_v ρ_v) c + sin(τ_v ρ_v) u
(:class:`~.sphere_patch.SpherePatch`), so dp/dτ_v = ρ_v (−sin(τ_v ρ_v) c + cos(τ_v ρ_v) u); the
incentres do not move. The objective is the plane's (:mod:`freeform.engine.quality.autotau`: mean
filler deviation plus λ times the mean squared τ step across complex edges) with the filler term
measured here; its gradient is exact, chart included: with g_j = ∂S/∂z_j
(:func:`~.regularity.deviation_grad`), moving p_j with the chart fixed gives (Re g_j e1 + Im g_j e2
− k_j n) / (p_j·n), k_j = Re(conj(g_j) z_j); moving the chart's centre by d = α e1 + β e2 (the basis
carried along without turning; S does not see a turn of it) moves every z_j by −d − z_j Re(conj(z_j)
d), the translation costs nothing (Σ g_j = 0), so S changes by Re(conj(G) d), G = −Σ_j k_j z_j, and
n follows each p_j through (I − n nᵀ) / |Σ p|. The optimiser, bounds, start and the fallback to the
start when the design error did not improve are the plane's (:func:`.autotau.optimised`).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.geometry import cross3, dot3, unit3
from freeform.engine.quality.autotau import AutoTau, TauField, _Objective, auto_tau, optimised
from freeform.engine.quality.deviation import Fillers, fillers, mean_error
from freeform.engine.quality.regularity import deviation, deviation_grad


def tangent_basis(n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(e1, e2) unit tangents at each unit n (..., 3), e1 × e2 = n."""
    axis = np.eye(3)[np.argmin(np.abs(n), axis=-1)]
    e1 = unit3(cross3(n, axis))
    return e1, cross3(n, e1)


def chart(p: np.ndarray):
    """Each polygon's vertices ``p (m, k, 3)`` (unit vectors) in its gnomonic chart (module
    docstring): ``(z (m, k) complex128, (n, e1, e2) each (m, 3), h (m, k) = p·n, |Σ p| (m,))``.
    A vertex at or beyond the chart's horizon (h ≤ 0) has no place in it: nan."""
    p = np.asarray(p, np.float64)
    c = p.sum(axis=-2)
    size = np.sqrt(dot3(c, c))
    n = c / size[..., None]
    e1, e2 = tangent_basis(n)
    h = dot3(p, n[..., None, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        z = (dot3(p, e1[..., None, :]) + 1j * dot3(p, e2[..., None, :])) / h
    z = np.where(h > 0, z, np.nan)
    return z, (n, e1, e2), h, size


def sphere_deviation(p: np.ndarray, normalisation: str = "rms") -> np.ndarray:
    """Deviation from the regular polygon of each spherical polygon ``p (m, k, 3)`` (unit
    vectors, counter-clockwise seen from outside), measured in its gnomonic chart: (m,) in
    [0, 1]; nan for a polygon reaching its chart's horizon.

    >>> a = np.exp(2j * np.pi * np.arange(5) / 5)  # a regular pentagon 0.1 rad round the pole
    >>> p = np.stack([np.sin(0.1) * a.real, np.sin(0.1) * a.imag, np.full(5, np.cos(0.1))], 1)
    >>> float(np.round(sphere_deviation(p[None])[0], 12))
    0.0
    """
    z = chart(p)[0]
    return np.atleast_1d(deviation(z, normalisation))


def sphere_deviation_grad(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The RMS measure of each polygon ``p (m, k, 3)`` and its gradient with respect to the
    vertices, chart included (module docstring): ``(s (m,), g (m, k, 3))``, a small move dp
    changing s by Σ_j g_j · dp_j to first order (components along p_j do nothing to unit
    vectors' moves and are not removed)."""
    z, (n, e1, e2), h, size = chart(p)
    s, g = deviation_grad(z)
    k = (np.conj(g) * z).real
    e1, e2, n = e1[:, None], e2[:, None], n[:, None]
    fixed = (g.real[..., None] * e1 + g.imag[..., None] * e2 - k[..., None] * n) / h[..., None]
    big_g = -(k * z).sum(axis=1)
    centre = (big_g.real[:, None, None] * e1 + big_g.imag[:, None, None] * e2) / size[:, None, None]
    return s, fixed + centre


def filler_vertices(structure, fl: Fillers, tau) -> list[np.ndarray]:
    """Per filler group of ``fl``: its fillers' vertices (m, n, 3) on the sphere at τ (a float
    or (V,))."""
    pts = structure.sphere_patch.points(tau)
    return [pts[g.inst] for g in fl.groups]


def sphere_filler_deviation(fl: Fillers, points3: np.ndarray, normalisation: str = "rms"):
    """(F,) deviation of every filler of ``fl`` given the patch's instances on the sphere
    (``sphere_patch.points(τ)``, (N, 3)); the sphere's :func:`.deviation.filler_deviation`."""
    out = np.empty(fl.count, np.float64)
    for g in fl.groups:
        out[g.rows] = sphere_deviation(points3[g.inst], normalisation)
    return out


def sphere_design_deviation(design, normalisation: str = "rms"):
    """(poly (F,) patch polygons, deviation (F,)) of the drawn fillers of a design on the
    sphere at its own τ (global or per circle): the sphere's :func:`.deviation.design_deviation`,
    what the globe's ``deviation`` style colours by."""
    s = design.structure
    fl = fillers(s)
    return fl.poly, sphere_filler_deviation(fl, s.sphere_patch.points(design.tau), normalisation)


def sphere_error(structure, tau) -> float:
    """The design error on the sphere at τ (float or (V,)): the mean deviation of the drawn
    pentagons, as in the plane (:func:`.deviation.mean_error`)."""
    fl = fillers(structure)
    return mean_error(fl, sphere_filler_deviation(fl, structure.sphere_patch.points(tau)))


class SphereObjective(_Objective):
    """The plane's objective (:mod:`freeform.engine.quality.autotau`) with the fillers measured on
    the sphere."""

    def __init__(self, structure, fl: Fillers, opts: AutoTau):
        self.sp = structure.sphere_patch
        edges = np.asarray(structure.complex.edges, np.int64)
        super().__init__(self.sp.patch, fl, edges, len(structure.packing.radii), opts)
        del self.sp  # arrays only from here: the viewer pickles the objective to its solver

    def make_parts(self, patch, fl: Fillers, local: np.ndarray) -> list:
        sp = self.sp
        parts = []
        for g in fl.groups:
            own = patch.owner[g.inst]
            # an incentre (no owner) has ρ = 0 and no direction: cos 0 · centre, fixed
            rho = np.where(sp.owned[g.inst], sp.rho[g.inst], 0.0)
            loc = np.where(own >= 0, local[np.maximum(own, 0)], 0)
            parts.append((sp.centre[g.inst], sp.direction[g.inst], rho, loc))
        return parts

    def filler_sum(self, x: np.ndarray) -> tuple[float, np.ndarray]:
        f = 0.0
        grad = np.zeros(len(x))
        for c, u, rho, loc in self.parts:
            a = x[loc] * rho
            ca, sa = np.cos(a)[..., None], np.sin(a)[..., None]
            s, g = sphere_deviation_grad(ca * c + sa * u)
            f += s.sum()
            dp = rho[..., None] * (ca * u - sa * c)  # ∂p/∂τ of each vertex (0: an incentre)
            grad += np.bincount(loc.ravel(), dot3(g, dp).ravel(), minlength=len(x))
        return f, grad


def sphere_optimise_tau(structure, options: AutoTau | None = None, minimise=None) -> TauField:
    """:func:`.autotau.optimise_tau` for a :class:`~.sphere_design.SphereStructure`: a τ per
    circle minimising the drawn fillers' deviation measured on the sphere; never worse than the
    start on the design error (mean pentagon deviation)."""
    import time

    opts = (options or AutoTau()).validated()
    t0 = time.perf_counter()
    fl = fillers(structure)
    obj = SphereObjective(structure, fl, opts)
    n = len(structure.packing.radii)
    return optimised(obj, lambda tau: sphere_error(structure, tau), n, opts, minimise, t0)


def sphere_auto_tau(structure, options: AutoTau | None = None, minimise=None) -> TauField:
    """:func:`sphere_optimise_tau`, kept per (structure, options) as :func:`.autotau.auto_tau`
    keeps the plane's (``autotau.cached_field`` finds it)."""
    return auto_tau(structure, options, minimise, optimise=sphere_optimise_tau)


__all__ = [
    "SphereObjective",
    "chart",
    "filler_vertices",
    "sphere_auto_tau",
    "sphere_deviation",
    "sphere_deviation_grad",
    "sphere_design_deviation",
    "sphere_error",
    "sphere_filler_deviation",
    "sphere_optimise_tau",
    "tangent_basis",
]
