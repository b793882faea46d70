"""Motif coordinates in the hyperbolic plane for one (τ, θ): the per-frame path.

The point table is the planar one (:class:`~.motifs.Motifs`): [star midpoints m (S) | star
points x (S) | star crossings y (S) | filler midpoints (Q) | filler apexes (Q)], here as points
of the hyperboloid (T, 3) (``lorentz``), handed on as Poincaré-disk points. Everything is
measured in the hyperbolic plane: midpoints are geodesic midpoints, θ is the hyperbolic angle at
an edge's midpoint between the edge and the ray, and every segment is a geodesic.

Wheel star. For star edge j of the polygon of circle (C, ρ) scaled to circumradius τρ, the star
point x_j lies on the perpendicular bisector of the geodesic m_{j−1} m_{j+1} at hyperbolic
distance d from C, on m_j's side. d is exact for the regular hyperbolic n-gon: its inradius b has
tanh b = tanh(τρ) cos(π/n) (the right triangle centre, edge midpoint, vertex), and in the
triangle C, m_{j+1}, x_j the angle at C is 2π/n, the sides from C are b and d, and the angle at
m_{j+1} is π/2 − θ (the segment meets the edge at θ), so the hyperbolic four-part formula
cosh b cos C = sinh b coth d − sin C cot(π/2 − θ) gives

    tanh d = sinh b / (cosh b cos C + sin C tan θ),

the sphere's formula with sin, cos of the sides made sinh, cosh; it tends to the plane's
d = b cos θ / cos(θ − 2π/n) as ρ → 0.

PIC fillers. Each filler is solved in its own Klein chart: the Klein model after the isometry
that takes the mean of its corners (at the reference τ) to the origin, the hyperbolic analogue
of the sphere's gnomonic chart. It maps geodesics to straight lines and is a projective map of the
whole plane, so where two rays meet, whether a point is inside the filler and whether two segments
cross are the same in the chart as in the hyperbolic plane: the planar apex pass
(:func:`~.motifs.evaluate._apex`) runs there unchanged and its apexes are mapped back. The Klein
model is not conformal (it is conformal only at its centre), so no angle is made in the chart:
the rays are turned by θ on the hyperboloid, in the tangent plane at the edge's midpoint, where
angles are the hyperbolic ones, and handed to the pass as lines (a point behind the midpoint
along the chart image of the ray's direction).

Frames. Every pass computes in the frame of its polygon: a star in that of its circle's centre,
a filler in that of its chart's centre (``lorentz.to_origin``, the disk isometry taking that
point to 0), with the hyperboloid's vectors of that frame, which stay of order one. In the disk's
own frame a point at 1 − 10⁻³ from the rim has hyperboloid coordinates near 10³, and the products
of nearby points lose six digits to cancellation; moved to its polygon's frame by the Möbius map
it keeps them (the map's own error grows only as 1/(1 − |z|)).

Doubts. The apex pass's fallbacks (the ear centroid, moves along a ray) are taken in the chart:
they are points of the filler, not hyperbolic centroids. The free lines that the plane turns away
from θ where a corner's rays miss (``motifs.turn``) are not turned here, and tuned stars keep the
θ rule, as on the sphere: a corner that misses falls back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.pattern.hyperbolic.lorentz import (
    as_point,
    from_origin,
    from_poincare,
    lcross,
    mdot,
    meet,
    midpoint,
    poincare_of_klein,
    tangent_toward,
    to_klein,
    to_origin,
    to_poincare,
)
from freeform.engine.pattern.hyperbolic.patch import HyperbolicPatch
from freeform.engine.pattern.motifs import MotifGeometry, Motifs
from freeform.engine.pattern.motifs.chunks import as_given_lines
from freeform.engine.pattern.motifs.evaluate import _apex, broken_counts
from freeform.engine.records import frozen

#: a strand through a shared edge midpoint m stays on one geodesic: |det[p_prev, m, p_next]|
#: over |p_prev − m| |p_next − m| (hyperboloid vectors; 0 when the three span a plane through
#: the origin) is below this
GEODESIC_TOL = 1e-9
#: contact angles measured hyperbolically at a regular rosette equal θ to this (radians)
ANGLE_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class HyperbolicTables:
    """What the per-frame pass needs beyond the motif tables, fixed per structure.

    chunks       the filler chunks with every edge's two rays given as lines (as on the sphere:
                 edge k of a chunk's n edges has its toward-end ray through point k and its
                 toward-start ray through point n + k of the array handed as star points)
    chart (Q,) complex  each filler edge's chart centre: the point of the mean of its filler's
                 corners at the reference τ (a Poincaré point)
    star_centre (S,) complex  the hyperbolic centre of the circle of each star edge
    """

    chunks: tuple
    chart: np.ndarray
    star_centre: np.ndarray


def supports(mt: Motifs) -> bool:
    """Whether the hyperbolic construction covers these motifs: no bowtie barrels (their X
    lines and hexagons are the plane's only)."""
    return not any(
        len(c.xr_plus) or len(c.xr_minus) or len(c.xa) or len(c.xb_o) for c in mt.fill_chunks
    )


def hyperbolic_tables(hp: HyperbolicPatch, mt: Motifs, tau) -> HyperbolicTables:
    """The per-structure tables of :func:`evaluate_hyperbolic_motifs` (charts at ``tau``)."""
    out = []
    for c in mt.fill_chunks:
        out.append(as_given_lines(c))
    corner = from_poincare(hp.points(tau)[mt.patch.nxt[mt.fill_edge]])
    if len(corner):
        n_ = to_poincare(as_point(np.add.reduceat(corner, mt.fill_ptr[:-1], axis=0)))
    else:
        n_ = np.zeros(0, np.complex128)
    return HyperbolicTables(
        chunks=tuple(out),
        chart=frozen(n_[mt.fill_local] if len(n_) else n_),
        star_centre=frozen(hp.circle_centre[mt.star_owner]),
    )


def star_radius(tau_rho: np.ndarray, n: np.ndarray, theta: float) -> np.ndarray:
    """Hyperbolic radius d of the circle the star points lie on (module docstring)."""
    b = np.arctanh(np.tanh(tau_rho) * np.cos(np.pi / n))
    big_c = 2 * np.pi / n
    return np.arctanh(np.sinh(b) / (np.cosh(b) * np.cos(big_c) + np.sin(big_c) * np.tan(theta)))


def _local(a: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(n, 3) the points z (n,) on the hyperboloid of the frame of a (n,) (module docstring)."""
    return from_poincare(to_origin(a, z))


def _global(a: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(n,) complex: hyperboloid points p (n, 3) of the frame of a, back in the disk."""
    return from_origin(a, to_poincare(p))


def _stars(mt: Motifs, centre: np.ndarray, rho_tau, inst: np.ndarray, theta: float):
    """Star midpoints m, points x, crossings y (Poincaré points) and whether x was found on its
    circle, for all star edges, computed in the frame of each star's centre (where C = 0).

    The bisector of m_{j−1} m_{j+1} is the geodesic cosh(s) q + sinh(s) w through their midpoint
    q, w its outward unit tangent; ⟨x(s), C⟩ = cosh d(x, C) = R cosh(s + s0) with
    R = sqrt(⟨q,C⟩² − ⟨w,C⟩²) (the cosh of C's distance to the bisector) and tanh s0 =
    ⟨w,C⟩ / ⟨q,C⟩, so x at distance d is s = −s0 + arccosh(cosh d / R), where cosh d ≥ R."""
    a, b = mt.star_edge, mt.patch.nxt[mt.star_edge]
    sm = midpoint(_local(centre, inst[a]), _local(centre, inst[b]))  # one frame per polygon
    mp, mn = sm[mt.s_prev], sm[mt.s_next]
    q = midpoint(mp, mn)
    w = lcross(q, tangent_toward(q, mn))  # the chord's direction turned clockwise: outward
    d = star_radius(rho_tau, mt.star_n, theta)
    qc, wc = q[:, 0], w[:, 0]  # ⟨q, C⟩ and ⟨w, C⟩ with C = (1, 0, 0)
    big_r = np.sqrt(np.maximum(qc * qc - wc * wc, 1.0))
    ratio = np.cosh(d) / big_r
    ok = ratio >= 1
    s = np.arccosh(np.maximum(ratio, 1.0)) - np.arctanh(np.clip(wc / qc, -1.0, 1.0))
    x = np.cosh(s)[:, None] * q + np.sinh(s)[:, None] * w
    # crossing of x_e → m_next(e) with x_next(e) → m_e
    y = meet(x, mn, x[mt.s_next], sm)
    return _global(centre, sm), _global(centre, x), _global(centre, y), ok


def _rays(mt: Motifs, c, a: np.ndarray, inst, sm, x, theta: float):
    """For the filler edges of chunk ``c`` in the frames of their chart centres ``a (n,)``: the
    midpoints fm (n, 3), their corners' ends pb (n, 3), and the two ray directions (2, n, 3) at
    fm, toward the edge's end and toward its start: turned by θ from the edge, or continuing the
    star's geodesics through a shared midpoint (``sm``, ``x``: the stars' Poincaré points)."""
    pb = _local(a, inst[mt.patch.nxt[mt.fill_edge[c.lo : c.hi]]])
    pa = pb[c.prv]
    fm = midpoint(pa, pb)
    t = tangent_toward(fm, pb)
    u = lcross(t, fm)  # t turned a quarter counter-clockwise: into the filler
    ct, st = np.cos(theta), np.sin(theta)
    d = np.stack([ct * t + st * u, -ct * t + st * u])
    ts = mt.fill_twin_star[c.lo : c.hi]
    has = np.flatnonzero(ts >= 0)
    if len(has):
        tw = ts[has]
        q = _local(a[has], sm[tw])
        for k, nb in enumerate((mt.s_next, mt.s_prev)):
            p = _local(a[has], x[nb[tw]])
            d[k, has] = mdot(p, q)[:, None] * q - p  # at q, away from p
    return fm, pb, d


def _fillers(c, mt: Motifs, a: np.ndarray, inst, sm, x, theta: float):
    """Midpoints, apexes and apex_ok of the filler edges of chunk ``c`` (module docstring).

    In the Klein chart of the frame of ``a`` (k = (p₁ + i p₂)/p₀) a geodesic leaving m along d
    has, up to a positive factor, the derivative d_xy m₀ − m_xy d₀; it is handed to the apex pass
    as the line through m and m minus that."""
    fm, pb, d = _rays(mt, c, a, inst, sm, x, theta)
    z_m, z_b = to_klein(fm), to_klein(pb)
    n = len(fm)
    m_xy = fm[:, 1] + 1j * fm[:, 2]
    lines = np.empty(2 * n, np.complex128)
    for k in range(2):
        d_xy = d[k, :, 1] + 1j * d[k, :, 2]
        lines[k * n : (k + 1) * n] = z_m - (d_xy * fm[:, 0] - m_xy * d[k, :, 0])
    apex_z, ok = _apex(c, z_m, z_b - z_b[c.prv], lambda: z_b, z_m, lines, 1.0)
    with np.errstate(invalid="ignore"):  # (an apex the pass refused may lie outside the disk)
        apex = from_origin(a, poincare_of_klein(apex_z))
    return _global(a, fm), apex, ok


def evaluate_hyperbolic_points(
    hp: HyperbolicPatch, mt: Motifs, tables: HyperbolicTables, tau, theta: float
):
    """(points (T,) complex Poincaré points, apex_ok (Q,), star_ok (S,)) for τ (scalar or
    per-circle (V,)) and θ (radians). Vectorised over all polygons (a loop over chunks of whole
    fillers)."""
    S, Q = mt.n_star, mt.n_fill
    inst = hp.points(tau)
    pts = np.empty(3 * S + 2 * Q, np.complex128)
    a = mt.star_edge
    owner = np.asarray(mt.star_owner)
    tr = (tau if np.ndim(tau) == 0 else np.asarray(tau)[owner]) * hp.rho[a]
    sm, x, y, star_ok = _stars(mt, tables.star_centre, tr, inst, theta)
    pts[:S], pts[S : 2 * S], pts[2 * S : 3 * S] = sm, x, y
    apex_ok = np.empty(Q, bool)
    for c in tables.chunks:
        lo, hi = 3 * S + c.lo, 3 * S + c.hi
        pts[lo:hi], pts[Q + lo : Q + hi], apex_ok[c.lo : c.hi] = _fillers(
            c, mt, tables.chart[c.lo : c.hi], inst, sm, x, theta
        )
    return pts, apex_ok, star_ok


def evaluate_hyperbolic_motifs(
    hp: HyperbolicPatch, mt: Motifs, tables: HyperbolicTables, tau, theta: float
) -> MotifGeometry:
    """Every motif coordinate for τ and θ as a :class:`~.motifs.MotifGeometry` whose points
    are Poincaré-disk points (its segments: the end points of geodesic arcs)."""
    pts, apex_ok, star_ok = evaluate_hyperbolic_points(hp, mt, tables, tau, theta)
    return MotifGeometry(
        points=pts,
        seg_index=mt.seg,
        apex_ok=apex_ok,
        star_ok=star_ok,
        **broken_counts(mt, apex_ok, star_ok),
    )
