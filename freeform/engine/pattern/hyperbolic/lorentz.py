"""The hyperboloid model and its maps to the pictures of the hyperbolic plane.

A point of the hyperbolic plane is a vector p = (t, x, y) with ⟨p, p⟩ = 1 and t > 0, where
⟨a, b⟩ = a₀b₀ − a₁b₁ − a₂b₂ (the Minkowski product); ⟨a, b⟩ = cosh d(a, b). A tangent vector u at
p has ⟨u, p⟩ = 0 and ⟨u, u⟩ < 0 (unit: −1). The geodesic leaving p along a unit u is
cosh(s) p + sinh(s) u, s its hyperbolic length. Geodesics are the sections by planes through the
origin, so incidence (the line through two points, where two lines meet) is the projective
geometry the sphere's code already uses (cross products of Euclidean vectors); only what measures
(midpoints, distances, angles, turning a direction) differs from the sphere, by the signs of
the metric.

The models (all conformal except Klein, all with the same origin (1, 0, 0) at 0):

- Poincaré disk: z = (x + iy) / (1 + t); geodesics are arcs of circles orthogonal to the rim.
- Klein disk: k = (x + iy) / t, the central projection onto t = 1; geodesics are straight
  chords (the gnomonic chart of the hyperboloid). Not conformal.
- upper half-plane: w = i (1 + z) / (1 − z) of the Poincaré z (the Cayley map, z = 0 to i).
- band: b = (2/π) artanh(z): the strip |Im b| < 1/2, the diameter (−1, 1) its straight axis.
"""

from __future__ import annotations

import numpy as np

#: the Minkowski signature as a vector: ⟨a, b⟩ = Σ G a b
G = np.array([1.0, -1.0, -1.0])


def mdot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(...,) the Minkowski product of (..., 3) vectors."""
    return a[..., 0] * b[..., 0] - a[..., 1] * b[..., 1] - a[..., 2] * b[..., 2]


def lcross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(..., 3) G (a × b): Minkowski-orthogonal to a and b (⟨lcross(a, b), a⟩ = 0), and
    equivariant under the plane's orientation-preserving isometries. For a unit tangent t at p,
    lcross(t, p) is t turned a quarter counter-clockwise (at the origin: x to y)."""
    return np.cross(a, b) * G


def as_point(v: np.ndarray) -> np.ndarray:
    """(..., 3) a timelike v scaled onto the upper sheet: v / ±sqrt⟨v, v⟩ with t > 0."""
    s = np.sqrt(mdot(v, v)) * np.sign(v[..., 0])
    return v / s[..., None]


def as_tangent(u: np.ndarray) -> np.ndarray:
    """(..., 3) a spacelike u scaled to unit length (⟨u, u⟩ = −1)."""
    return u / np.sqrt(-mdot(u, u))[..., None]


def tangent_toward(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """(..., 3) the unit tangent at p of the geodesic from p to q: q − ⟨p,q⟩p, written with
    δ = q − p as δ + ⟨δ,δ⟩/2 · p (⟨p,δ⟩ = −⟨δ,δ⟩/2 on the hyperboloid), which keeps its digits
    for near points far out, where q − ⟨p,q⟩p cancels."""
    dl = q - p
    return as_tangent(dl + (0.5 * mdot(dl, dl))[..., None] * p)


def midpoint(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(..., 3) the geodesic midpoint of a and b."""
    return as_point(a + b)


def distance(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(...,) the hyperbolic distance of a and b."""
    return np.arccosh(np.maximum(mdot(a, b), 1.0))


def meet(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(..., 3) where the geodesic through a, b meets the one through c, d (the point of the
    projective intersection on the upper sheet; nan where the lines do not meet inside)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return as_point(np.cross(np.cross(a, b), np.cross(c, d)))


def from_poincare(z: np.ndarray) -> np.ndarray:
    """(..., 3) the hyperboloid points of Poincaré-disk points z (..., complex, |z| < 1)."""
    z = np.asarray(z, np.complex128)
    s = (z * np.conj(z)).real
    return np.stack([1 + s, 2 * z.real, 2 * z.imag], -1) / (1 - s)[..., None]


def to_poincare(p: np.ndarray) -> np.ndarray:
    """(...,) complex Poincaré-disk points of hyperboloid points p (..., 3)."""
    return (p[..., 1] + 1j * p[..., 2]) / (1 + p[..., 0])


def to_klein(p: np.ndarray) -> np.ndarray:
    """(...,) complex Klein-disk points of hyperboloid points p (..., 3)."""
    return (p[..., 1] + 1j * p[..., 2]) / p[..., 0]


def klein_of_poincare(z: np.ndarray) -> np.ndarray:
    """(...,) complex: the Klein point of a Poincaré point, 2z / (1 + |z|²)."""
    return 2 * z / (1 + (z * np.conj(z)).real)


def poincare_of_klein(k: np.ndarray) -> np.ndarray:
    """(...,) complex: the Poincaré point of a Klein point, k / (1 + sqrt(1 − |k|²))."""
    return k / (1 + np.sqrt(np.maximum(1 - (k * np.conj(k)).real, 0.0)))


def half_plane_of_poincare(z: np.ndarray) -> np.ndarray:
    """(...,) complex: the upper half-plane point of a Poincaré point (the Cayley map, 0 to i,
    1 to ∞)."""
    return 1j * (1 + z) / (1 - z)


def band_of_poincare(z: np.ndarray) -> np.ndarray:
    """(...,) complex: the band-model point of a Poincaré point, (2/π) artanh z: the strip
    |Im| < 1/2, the diameter (−1, 1) its axis."""
    return (2 / np.pi) * np.arctanh(z)


def to_origin(a: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(...,) complex: z moved by the disk's isometry z ↦ (z − a)/(1 − āz), which takes a to 0
    with a positive real derivative there (it keeps directions at a). Near the rim it keeps
    its digits where the hyperboloid's coordinates (of size 1/(1 − |z|²)) would not: computing
    in the frame of a polygon's own centre is how the motif passes stay exact far out."""
    return (z - a) / (1 - np.conj(a) * z)


def from_origin(a: np.ndarray, w: np.ndarray) -> np.ndarray:
    """(...,) complex: the inverse of :func:`to_origin`, w ↦ (w + a)/(1 + āw)."""
    return (w + a) / (1 + np.conj(a) * w)


def hyperbolic_circle(c: np.ndarray, r: np.ndarray):
    """The hyperbolic centre (..., complex, a Poincaré point) and radius (...,) of Euclidean
    circles of the Poincaré disk
    (centres c complex, radii r, inside the disk). The circle meets the diameter through its
    centre at |c| ± r; its hyperbolic centre is the hyperbolic midpoint of those two points and
    its radius half their distance (2 artanh of each is its signed distance from 0)."""
    c = np.asarray(c, np.complex128)
    a = np.abs(c)
    u = np.where(a > 0, c / np.where(a > 0, a, 1.0), 1.0)
    with np.errstate(divide="ignore"):
        s1, s2 = 2 * np.arctanh(a - r), 2 * np.arctanh(np.minimum(a + r, 1.0))
    m = 0.5 * (s1 + s2)
    rho = 0.5 * (s2 - s1)
    return np.tanh(0.5 * m) * u, rho
