"""Circle packings on the unit sphere.

The route taken: puncture one vertex (the *pole*), pack the rest maximally in the unit disk
(:mod:`freeform.engine.packing.disk`), lift to the sphere by inverse stereographic projection, then
balance with a Möbius map so the centres' mean is the origin. The pole's circle is the outside of
the unit disk, which every boundary horocycle touches.

Caps as Lorentz vectors. A cap {X : n·X ≥ cos ρ} of the unit sphere is the unit spacelike vector
ℓ = (n, cos ρ) / sin ρ of R^{3,1} (⟨ℓ, ℓ⟩ = |ℓ_xyz|² − ℓ_t² = 1); two caps are externally
tangent exactly when ⟨ℓ1, ℓ2⟩ = −1 (n1·n2 = cos(ρ1 + ρ2)), and the Möbius maps of the sphere act
on caps linearly, as Lorentz transformations. So the lift and the balancing are linear algebra,
and angular radii come back as ρ = atan2(1, ℓ_t), accurate at every size.

Lift. Inverse stereographic projection from the north pole, z ↦ (2x, 2y, |z|² − 1)/(|z|² + 1),
takes the disk-model circle |z − c| = r to the plane 2c·X + (|c|² − r² − 1)Z = 1 + |c|² − r²;
the disk inside maps to the side where the left exceeds the right, and the normal's length
squared minus the offset's is 4r², so

    ℓ = (cx, cy, (|c|² − r² − 1)/2, (1 + |c|² − r²)/2) / r;

the unit disk itself is (0, 0, −1, 0) (the southern hemisphere), and the pole's cap, the rest of
the sphere, is (0, 0, 1, 0). Orientation: the map reverses it as seen from outside, so the disk
layout is mirrored (z ↦ z̄) first, and sphere faces stay counter-clockwise from outside.

Balancing. A Lorentz boost of velocity v (|v| < 1) is the Möbius map that moves the ball's point
v to the origin and pushes the sphere away from v's direction. Each step boosts by 3/2 of the
current mean m of the unit centres (for evenly spread points an infinitesimal boost by v moves
the mean by −(2/3)v, so this is Newton's step there), capped at |v| ≤ 0.9; the product of
boosts is re-applied to the original vectors, so rounding does not accumulate. Stops when
|m| < BALANCE_TOL. Doubt: the balanced packing is unique only up to rotation (then fixed by the
complex's drawing, Kabsch) and the iteration is a fixed point, not a proof; it converges in
~15 steps on every complex tried.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.complex.sphere import SphereComplex
from freeform.engine.errors import PackingError
from freeform.engine.geometry import arc
from freeform.engine.packing.disk import pack_disk
from freeform.engine.packing.radii import corners
from freeform.engine.records import frozen
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL

#: the balanced centres' mean is below this (a unit vector's length scale)
BALANCE_TOL = 1e-12
TWO_PI = 2.0 * np.pi


@dataclass(frozen=True, eq=False)
class SpherePacking:
    """A circle packing on the unit sphere.

    centers : (V,3) float64   unit vectors
    radii   : (V,)  float64   angular radii (radians)
    caps    : (V,4) float64   the Lorentz vectors (n, cos ρ)/sin ρ
    """

    centers: np.ndarray
    radii: np.ndarray
    caps: np.ndarray
    angle_error: float
    tangency_error: float
    iterations: int
    balance_steps: int
    balance: float  # |mean of the centres|
    pole: int
    geometry: str = "sphere"


def lift(z: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Lorentz vectors (V,4) of the caps that disk-model circles (centres z, radii r) lift to."""
    q = np.abs(z) ** 2 - r * r
    return np.stack([z.real, z.imag, 0.5 * (q - 1), 0.5 * (1 + q)], 1) / r[:, None]


def caps_to_circles(caps: np.ndarray):
    """Unit centres (V,3) and angular radii (V,) of Lorentz cap vectors."""
    xyz = caps[:, :3]
    n = np.linalg.norm(xyz, axis=1)
    return xyz / n[:, None], np.arctan2(1.0, caps[:, 3])


def boost(v: np.ndarray) -> np.ndarray:
    """The 4×4 Lorentz boost of velocity v (|v| < 1) acting on (x, y, z, t) column vectors:
    t' = γ(t − v·x), x' = x + ((γ − 1)(v·x)/|v|² − γt) v."""
    b = np.eye(4)
    s = float(v @ v)
    if s == 0:
        return b
    g = 1 / np.sqrt(1 - s)
    b[:3, :3] += (g - 1) * np.outer(v, v) / s
    b[:3, 3] = -g * v
    b[3, :3] = -g * v
    b[3, 3] = g
    return b


def balance(caps: np.ndarray, max_steps: int = 200):
    """Lorentz-transform the caps so the mean of their centres is the origin.
    Returns (caps, steps, |mean|)."""
    total = np.eye(4)
    cur = caps
    for step in range(max_steps + 1):
        c, _ = caps_to_circles(cur)
        m = c.mean(axis=0)
        size = float(np.linalg.norm(m))
        if size < BALANCE_TOL:
            return cur, step, size
        v = 1.5 * m
        if np.linalg.norm(v) > 0.9:
            v *= 0.9 / np.linalg.norm(v)
        total = boost(v) @ total
        cur = caps @ total.T
    raise PackingError(f"sphere packing: balancing did not converge (centres' mean {size:.3g})")


def kabsch(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation R (det +1) minimising Σ |R a_i − b_i|², for (n,3) point sets."""
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1, 1, d]) @ vt


# ----------------------------------------------------------------------------- checks


def corner_angles(rho: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Spherical angle at each corner (3F,): the half-angle form tan(α/2) = tan ι / sin ρi,
    ι the inradius, tan² ι = sin ρi sin ρj sin ρk / sin(ρi + ρj + ρk)."""
    i, j, k = corners(faces)
    si, sj, sk = np.sin(rho[i]), np.sin(rho[j]), np.sin(rho[k])
    t = sj * sk / (si * np.sin(rho[i] + rho[j] + rho[k]))
    return 2 * np.arctan(np.sqrt(t))


def angle_sums(rho: np.ndarray, faces: np.ndarray, n: int) -> np.ndarray:
    return np.bincount(faces.ravel(), weights=corner_angles(rho, faces), minlength=n)


def tangency_errors(caps: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """| angle between centres − (ρi + ρj) | per edge (radians), from the cap vectors."""
    c, rho = caps_to_circles(caps)
    ang = arc(c[edges[:, 0]], c[edges[:, 1]])
    return np.abs(ang - rho[edges[:, 0]] - rho[edges[:, 1]])


# ----------------------------------------------------------------------------- entry point


def pack_sphere(sc: SphereComplex) -> SpherePacking:
    """The balanced circle packing of a triangulated sphere (see the module docstring)."""
    dp = pack_disk(sc.disk)
    z = np.conj(dp.z)  # mirrored: stereographic projection reverses orientation
    caps = np.empty((sc.n_vertices, 4))
    caps[sc.keep] = lift(z, dp.radii)
    caps[sc.pole] = (0.0, 0.0, 1.0, 0.0)
    caps, steps, size = balance(caps)
    if sc.vertices is not None:
        c, _ = caps_to_circles(caps)
        rot = kabsch(c, np.asarray(sc.vertices))
        caps = np.concatenate([caps[:, :3] @ rot.T, caps[:, 3:]], axis=1)
    centers, rho = caps_to_circles(caps)
    terr = float(tangency_errors(caps, sc.edges).max())
    if terr > TANGENCY_TOL:
        raise PackingError(f"sphere packing: tangency error {terr:.3g} exceeds {TANGENCY_TOL:g}")
    aerr = float(np.abs(angle_sums(rho, sc.faces, sc.n_vertices) - TWO_PI).max())
    if aerr > ANGLE_SUM_TOL:
        raise PackingError(f"sphere packing: angle-sum error {aerr:.3g} rad")
    return SpherePacking(
        centers=frozen(centers),
        radii=frozen(rho),
        caps=frozen(caps),
        angle_error=aerr,
        tangency_error=terr,
        iterations=dp.iterations,
        balance_steps=steps,
        balance=size,
        pole=sc.pole,
    )
