"""Motif coordinates on the sphere for one (τ, θ): the per-frame path.

The point table is the planar one (:class:`~.motifs.Motifs`): [star midpoints m (S) | star
points x (S) | star crossings y (S) | filler midpoints (Q) | filler apexes (Q)], here as unit
vectors (T, 3). Everything is geodesic: a great circle is its unit normal, the geodesic
midpoint of a and b is normalize(a + b), two great circles meet at ±normalize(n1 × n2) (the
one near the polygon is taken), and a tangent direction t at m turned by θ counter-clockwise
(seen from outside) is cos θ t + sin θ (m × t).

Wheel star. For star edge j of the polygon of circle (c, ρ) scaled to circumradius τρ, the star
point x_j lies on the perpendicular bisector of the geodesic chord m_{j-1} m_{j+1} (the great
circle with normal m_{j+1} − m_{j−1}) at angular distance d from c, on m_j's side; the foot of
the perpendicular from c where that great circle misses the circle of radius d. d is exact for
the regular spherical n-gon, as α is in the plane: its inradius b has tan b = tan(τρ) cos(π/n)
(the right triangle centre, edge midpoint, vertex), and in the triangle c, m_{j+1}, x_j the
angle at c is C = 2π/n and the angle at m_{j+1} is π/2 − θ (the segment meets the edge at θ),
so the four-part formula gives

    tan d = sin b / (cos b cos C + sin C tan θ),

which tends to the plane's d = b cos θ / cos(θ − 2π/n) as ρ → 0.

PIC fillers. Each filler is solved in its own gnomonic chart: the central projection onto the
tangent plane at the normalised mean of its corners, p ↦ (p·e1, p·e2)/(p·n). It maps great
circles to straight lines and keeps which side of a line a point is on, so where two rays meet,
whether a point is inside the filler, and whether two segments cross are all the same in the
chart as on the sphere: the planar apex pass (:func:`~.motifs.evaluate._apex`, with its
fallbacks, exact rescue and moves along a ray) runs there unchanged, and its apexes are
projected back. Only angles are not kept, so the rays are made on the sphere (θ at the edge's
geodesic midpoint, or the star's great circle continued through a shared midpoint) and handed
to the pass as lines (a point behind the midpoint), never as a rotation in the chart.

Doubts. The chart is fixed per structure (centred at the filler's corners' mean at the
reference τ) and is faithful on the open hemisphere around its centre: a filler lies between its
circles' centres and the face's incentre for every τ in (0, 1], well inside it (the largest
circles, the tetrahedron's, have ρ ≈ 55°), and an apex beyond it could not be inside the filler,
so nothing is lost there: where two rays meet only beyond the hemisphere, their lines meet in
the chart at the image of the antipode, behind the midpoints, and the pass finds no apex ahead
and falls back, as it should. The star's inner circle is exact for regular polygons only, as α
is in the plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import cross3, dot3, unit3
from freeform.engine.pattern.motifs import Motifs
from freeform.engine.pattern.motifs.chunks import as_given_lines
from freeform.engine.pattern.motifs.evaluate import _apex, broken_counts
from freeform.engine.pattern.sphere.kernels import filler_rays, from_chart
from freeform.engine.pattern.sphere.patch import SpherePatch
from freeform.engine.records import frozen

#: every point of a design on the sphere is a unit vector to this (|‖p‖ − 1|)
UNIT_TOL = 1e-12
#: a strand through a shared edge midpoint m stays on one great circle: |det[p_prev, m, p_next]|
#: divided by |p_prev − m| |p_next − m| (the sine of the turn there) is below this
GEODESIC_TOL = 1e-9
#: a motif point may lie this far (sine of the angle, seen from the centre) outside the great
#: circle of a side of its polygon (the midpoints lie on the sides)
INSIDE_TOL = 1e-12


@dataclass(frozen=True, eq=False)
class SphereGeometry:
    """Motif coordinates on the sphere for one (τ, θ).

    points3 (T, 3) float64  the point table (unit vectors), indexed by ``seg_index`` and by the
                            strands' and faces' ids
    seg_index (K, 2)        drawn segments (fixed per structure)
    apex_ok (Q,), star_ok (S,), broken_fillers, broken_stars: as in the plane
    """

    points3: np.ndarray
    seg_index: np.ndarray
    apex_ok: np.ndarray
    star_ok: np.ndarray
    broken_fillers: int
    broken_stars: int
    x_mismatch: int = 0  # as MotifGeometry's: no bowtie barrels on a sphere

    @property
    def segments3(self) -> np.ndarray:
        """(K, 2, 3) the drawn geodesic segments' ends."""
        return self.points3[self.seg_index]


@dataclass(frozen=True, eq=False)
class SphereTables:
    """What the per-frame pass needs beyond the motif tables, fixed per structure.

    chunks      the filler chunks with every edge's two rays given as lines: edge k of a
                chunk's n edges has its toward-end ray through point k and its toward-start ray
                through point n + k of the array the pass is handed as star points
    chart (Q, 3, 3)  each filler edge's gnomonic chart, rows e1, e2, n (n: the normalised mean
                of its filler's corners at the reference τ; e2 = n × e1)
    star_centre (S, 3)  the centre of the circle of each star edge
    """

    chunks: tuple
    chart: np.ndarray
    star_centre: np.ndarray


def sphere_tables(sp: SpherePatch, circle_centre: np.ndarray, tau: float) -> SphereTables:
    """The per-structure tables of :func:`evaluate_sphere_motifs` (charts at ``tau``)."""
    mt = sp.motifs
    out = []
    for c in mt.fill_chunks:
        if len(c.xr_plus) or len(c.xr_minus) or len(c.xa) or len(c.xb_o):  # (sphere complexes
            raise AssertionError("a bowtie barrel on the sphere")  # have no gadgets)
        out.append(as_given_lines(c))
    corner = sp.points(tau)[sp.patch.nxt[mt.fill_edge]]
    if len(corner):
        n_ = unit3(np.add.reduceat(corner, mt.fill_ptr[:-1], axis=0))[mt.fill_local]
    else:
        n_ = np.zeros((0, 3))
    e1, e2 = _basis(n_)
    return SphereTables(
        chunks=tuple(out),
        chart=frozen(np.stack([e1, e2, n_], axis=1)),
        star_centre=frozen(np.asarray(circle_centre)[mt.star_owner]),
    )


def star_radius(tau_rho: np.ndarray, n: np.ndarray, theta: float) -> np.ndarray:
    """Angular radius d of the circle the star points lie on (module docstring)."""
    b = np.arctan(np.tan(tau_rho) * np.cos(np.pi / n))
    big_c = 2 * np.pi / n
    return np.arctan2(np.sin(b), np.cos(b) * np.cos(big_c) + np.sin(big_c) * np.tan(theta))


def _stars(mt: Motifs, centre: np.ndarray, rho_tau: np.ndarray, sm: np.ndarray, theta: float):
    """Star points x, crossings y and whether x was found on its circle, for all star edges."""
    mp, mn = sm[mt.s_prev], sm[mt.s_next]
    q = unit3(mp + mn)
    w = unit3(cross3(mn - mp, q))  # outward: the chord direction turned clockwise at q
    d = star_radius(rho_tau, mt.star_n, theta)
    qc, wc = dot3(q, centre), dot3(w, centre)
    big_r = np.hypot(qc, wc)
    phi0 = np.arctan2(wc, qc)  # the bisector's point nearest the centre
    ratio = np.cos(d) / big_r
    ok = ratio <= 1
    phi = phi0 + np.arccos(np.minimum(ratio, 1.0))  # on m_j's side (outward)
    x = np.cos(phi)[:, None] * q + np.sin(phi)[:, None] * w
    # crossing of x_e → m_next(e) with x_next(e) → m_e
    xn = x[mt.s_next]
    n1 = cross3(x, mn)
    n2 = cross3(xn, sm)
    y = unit3(cross3(n1, n2))
    y *= np.sign(dot3(y, x + xn))[:, None]
    return x, y, ok


def _basis(n: np.ndarray):
    """An orthonormal tangent basis (e1, e2) at each unit n, e2 = n × e1 (counter-clockwise
    seen from outside is counter-clockwise in the chart)."""
    axis = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    e1 = unit3(cross3(n, axis))
    return e1, cross3(n, e1)


def _fillers(c, mt: Motifs, chart: np.ndarray, inst, sm, x, theta: float):
    """Midpoints, apexes and apex_ok of the filler edges of chunk ``c`` (module docstring).

    The rays in the chart: a great circle leaving m along d has, up to a positive factor
    (m·n > 0), the chart derivative d_xy (m·n) − m_xy (d·n) there; it is handed to the apex
    pass as the line through m and m minus that. Compiled (``sphere_kernels.filler_rays``;
    tests/engine/sphere_motifs_reference.py works the apexes out on the sphere, for the tests)."""
    pb = inst[mt.patch.nxt[mt.fill_edge[c.lo : c.hi]]]
    ts = mt.fill_twin_star[c.lo : c.hi]
    fm, z_m, z_b, lines = filler_rays(
        pb, c.prv, ts, sm, x, mt.s_next, mt.s_prev, chart, np.cos(theta), np.sin(theta)
    )
    apex_z, ok = _apex(c, z_m, z_b - z_b[c.prv], lambda: z_b, z_m, lines, 1.0)
    return fm, from_chart(chart, apex_z), ok


def evaluate_sphere_motifs(sp: SpherePatch, tables: SphereTables, tau, theta: float):
    """Every motif coordinate on the sphere for τ (scalar or per-circle (V,)) and θ (radians),
    a :class:`SphereGeometry`. Vectorised over all polygons (a loop over chunks of whole
    fillers only)."""
    mt = sp.motifs
    p = sp.patch
    S, Q = mt.n_star, mt.n_fill
    inst = sp.points(tau)
    pts = np.empty((3 * S + 2 * Q, 3))
    # stars
    a, b = mt.star_edge, p.nxt[mt.star_edge]
    sm = unit3(inst[a] + inst[b])
    owner = np.asarray(mt.star_owner)
    tr = (tau if np.ndim(tau) == 0 else np.asarray(tau)[owner]) * sp.rho[a]
    x, y, star_ok = _stars(mt, tables.star_centre, tr, sm, theta)
    pts[:S], pts[S : 2 * S], pts[2 * S : 3 * S] = sm, x, y
    # fillers: rays on the sphere, apexes in each filler's gnomonic chart, chunk by chunk of
    # whole fillers (their temporaries stay in cache)
    apex_ok = np.empty(Q, bool)
    for c in tables.chunks:
        lo, hi = 3 * S + c.lo, 3 * S + c.hi
        pts[lo:hi], pts[Q + lo : Q + hi], apex_ok[c.lo : c.hi] = _fillers(
            c, mt, tables.chart[c.lo : c.hi], inst, sm, x, theta
        )
    return SphereGeometry(
        points3=pts,
        seg_index=mt.seg,
        apex_ok=apex_ok,
        star_ok=star_ok,
        **broken_counts(mt, apex_ok, star_ok),
    )
