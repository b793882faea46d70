"""The patch in the hyperbolic plane: the planar tables, hyperbolic coordinates.

Circles. A Euclidean circle inside the Poincaré disk is a hyperbolic circle (the same point set),
with a hyperbolic centre C (not its Euclidean centre) and radius ρ (``lorentz.hyperbolic_circle``).
The packing's tangency points are therefore the tangency points of the hyperbolic circles, and
the hyperbolic distance of two tangent centres is ρ_u + ρ_v.

Scaling by τ, hyperbolically. An instance owned by circle v lies on the geodesic ray from C_v in
the unit tangent direction u toward its point P on the circle (a tangency point, or an arc
point); scaling by τ multiplies its hyperbolic distance from the centre by τ:

    p(τ) = cosh(τ ρ_v) C_v + sinh(τ ρ_v) u   (on the hyperboloid),

P itself at τ = 1. It is computed in the disk, in the frame of C_v (``lorentz.to_origin``: the
isometry taking C_v to 0 keeps directions there, and geodesics from 0 are rays): the point at
distance τρ from 0 in the direction e^{iφ} of P is tanh(τρ/2) e^{iφ}, moved back to C_v. Working
in each circle's own frame keeps every digit however close to the rim it lies.

Arc points. The plane's arc midpoint halves the arc between two tangency points in the angle at
the Euclidean centre; here the angle is the hyperbolic one at C_v (the two differ: the circle's
Euclidean parametrisation is not its hyperbolic one). Each arc point keeps its plane fraction of
the angle between the tangencies around it (1/2 for the midpoint M), measured at C_v.

Incentres. The plane's o of a face is the incentre of its triangle of centres: the centre of the
circle through the three tangency points, orthogonal to the three circles. That circle is a
hyperbolic circle too (Möbius maps keep circles and orthogonality); o here is its hyperbolic
centre, independent of τ.

Horocycles. The maximal packing's boundary circles touch the rim: infinite hyperbolic radius, no
centre to scale from. They own no polygon of their own, but a filler between a kept circle and a
boundary circle (``--layers 1``) has corners on one. Those instances keep the plane's rule, scaled
by τ about the horocycle's Euclidean centre (which lies inside the disk): a doubt, and the one
place where τ is not hyperbolic. The fillers' rays are still hyperbolic.

Not covered: gadgets (their o's are means of arc points of several circles) — a design with
gadgets is built with the Euclidean construction (``motifs.supports``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.pattern.hyperbolic.lorentz import from_origin, hyperbolic_circle, to_origin
from freeform.engine.pattern.patch import CYCLIC, PENTAGON, Patch
from freeform.engine.records import frozen

#: a boundary circle whose Euclidean image reaches this close to the rim is a horocycle
HOROCYCLE_GAP = 1e-9


@dataclass(frozen=True, eq=False)
class HyperbolicPatch:
    """Every patch instance in the Poincaré disk as a function of τ.

    centre (N,) complex, direction (N,) complex, rho (N,), owned (N,) bool
        instance i = the point at hyperbolic distance τρ from ``centre`` in the unit direction
        ``direction`` (at the centre) where owned; the fixed point ``centre`` where not (an
        incentre, or a horocycle's instance)
    circle_centre (V,) complex, circle_rho (V,)  every circle's hyperbolic centre and radius
                                                 (inf for horocycles; their centre meaningless)
    owner (N,)  the patch's owners (whose τ scales the instance)
    plane (H,) int64, plane_anchor (H,), plane_spoke (H,) complex
        the instances owned by horocycles, scaled as in the plane (module docstring)
    """

    centre: np.ndarray
    direction: np.ndarray
    rho: np.ndarray
    owned: np.ndarray
    circle_centre: np.ndarray
    circle_rho: np.ndarray
    owner: np.ndarray
    plane: np.ndarray
    plane_anchor: np.ndarray
    plane_spoke: np.ndarray

    def points(self, tau) -> np.ndarray:
        """(N,) complex: every patch instance for τ (a scalar, or (V,) per circle)."""
        own = self.owner
        t = tau if np.ndim(tau) == 0 else np.asarray(tau, np.float64)[np.maximum(own, 0)]
        w = np.tanh(0.5 * np.asarray(t * self.rho)) * self.direction
        p = np.where(self.owned, from_origin(self.centre, w), self.centre)
        if len(self.plane):
            tp = t if np.ndim(t) == 0 else t[self.plane]
            p[self.plane] = self.plane_anchor + tp * self.plane_spoke
        return p


def build_hyperbolic_patch(
    patch: Patch, n_entries: int, centers: np.ndarray, radii: np.ndarray
) -> HyperbolicPatch:
    """The instances of ``patch`` (built from the Euclidean images of the circles, ``centers``
    (V,) complex and ``radii`` (V,); ``n_entries`` D: the keys of tangency points are the flower
    entries [0, D), the contract of :func:`~freeform.engine.pattern.patch.build_patch`) placed in
    the hyperbolic plane (module docstring)."""
    C, rho = hyperbolic_circle(centers, radii)
    horo = np.abs(centers) + radii >= 1 - HOROCYCLE_GAP
    rho = np.where(horo, np.inf, rho)
    own = np.asarray(patch.owner)
    at_one = patch.points(1.0)  # every instance's point at τ = 1 (on its circle)
    centre = at_one.copy()  # the fixed points, where not owned
    direction = np.zeros(len(own), np.complex128)
    o = np.maximum(own, 0)
    owned = (own >= 0) & ~horo[o]
    w = to_origin(C[o[owned]], at_one[owned])
    direction[owned] = w / np.abs(w)
    _arc_directions(patch, n_entries, at_one, direction, owned)
    _incentres(patch, centre, at_one)
    centre[owned] = C[o[owned]]
    plane = np.flatnonzero((own >= 0) & horo[o])
    return HyperbolicPatch(
        centre=frozen(centre),
        direction=frozen(direction),
        rho=frozen(np.where(owned, rho[o], 0.0)),
        owned=frozen(owned),
        circle_centre=frozen(C),
        circle_rho=frozen(rho),
        owner=frozen(own),
        plane=frozen(plane),
        plane_anchor=frozen(patch.anchor[plane]),
        plane_spoke=frozen(patch.spoke[plane]),
    )


def _arc_directions(patch: Patch, n_entries: int, at_one, direction, owned) -> None:
    """Re-aim the arc points of every cyclic polygon (and their copies in the fillers, which
    share their keys) at their plane fraction of the hyperbolic angle between the tangencies
    before and after them (module docstring). ``direction`` is changed in place."""
    cyc = np.flatnonzero(np.asarray(patch.kind) == CYCLIC)
    if not len(cyc):
        return
    lo, hi = patch.poly_ptr[cyc], patch.poly_ptr[cyc + 1]
    size = hi - lo
    inst = np.repeat(lo - np.cumsum(size) + size, size) + np.arange(size.sum())
    start, end = np.repeat(lo, size), np.repeat(hi, size)
    is_t = np.asarray(patch.key)[inst] < n_entries
    # a cyclic polygon starts with a tangency and lists T, its arc points, T, ...: the running
    # maximum of tangency ids is the one before, the running minimum from the end the one after
    prev_t = np.maximum.accumulate(np.where(is_t, inst, -1))
    after = np.minimum.accumulate(np.where(is_t, inst, np.iinfo(np.int64).max)[::-1])[::-1]
    next_t = np.append(after[1:], end[-1])
    next_t = np.where(next_t >= end, start, next_t)
    arc = ~is_t & owned[inst]
    if not arc.any():
        return
    i, a, b = inst[arc], prev_t[arc], next_t[arc]
    z0 = patch.anchor[i]  # the Euclidean centre
    fa, fb, fi = at_one[a] - z0, at_one[b] - z0, at_one[i] - z0
    frac = (np.angle(fi / fa) % (2 * np.pi)) / _ccw_angle(np.angle(fb / fa))
    ua, ub = direction[a], direction[b]  # the directions at the hyperbolic centre
    direction[i] = ua * np.exp(1j * frac * _ccw_angle(np.angle(ub / ua)))
    _copy_by_key(patch, i, direction, owned)


def _ccw_angle(a: np.ndarray) -> np.ndarray:
    """An angle taken counter-clockwise in (0, 2π] (a full turn where it is 0: a polygon of one
    tangency)."""
    a = a % (2 * np.pi)
    return np.where(a == 0, 2 * np.pi, a)


def _copy_by_key(patch: Patch, i: np.ndarray, direction: np.ndarray, owned: np.ndarray) -> None:
    """Every owned instance with the key of one of ``i`` takes its direction."""
    keys = np.asarray(patch.key)
    order = np.argsort(keys[i])
    ks, src = keys[i][order], i[order]
    j = np.flatnonzero(owned)
    pos = np.minimum(np.searchsorted(ks, keys[j]), len(ks) - 1)
    hit = ks[pos] == keys[j]
    direction[j[hit]] = direction[src[pos[hit]]]


def _incentres(patch: Patch, centre: np.ndarray, at_one: np.ndarray) -> None:
    """Every pentagon's o (its instance 0): the hyperbolic centre of the circle through the
    face's tangency points, whose Euclidean centre is the plane's o and which passes through
    the pentagon's tangency point (instance 2). ``centre`` is changed in place."""
    pent = np.flatnonzero(np.asarray(patch.kind) == PENTAGON)
    if not len(pent):
        return
    o = patch.poly_ptr[pent]
    zo = at_one[o]
    centre[o] = hyperbolic_circle(zo, np.abs(at_one[o + 2] - zo))[0]
