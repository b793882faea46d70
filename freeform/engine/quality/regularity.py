"""Deviation of a polygon from regularity: Zabrodsky's continuous symmetry measure (paper §7).

Zabrodsky, Peleg and Avnir ("Continuous symmetry measures", J. Am. Chem. Soc. 114, 1992) measure
how far a shape is from a symmetric one as the mean squared distance its points must move to
become the closest symmetric shape, after normalising the shape's size. For an n-gon and the
symmetry "regular n-gon" (rotational symmetry C_n acting on the vertices in their given order):

    S(z) = min over c, a in C of  (1/n) Σ_j |z_j − (c + a ω^j)|²  /  ((1/n) Σ_j |z_j − z̄|²)

with ω = exp(2πi/n), z̄ the centroid. The regular n-gon c + a ω^j (any centre, size and rotation,
counter-clockwise, vertex j of the polygon going to vertex j of the regular one) is fitted in
closed form: the functions j ↦ 1 and j ↦ ω^j are orthogonal, so c = z̄ and a = Z_1 / n, where
Z_k = Σ_j z_j ω^(−jk) is the discrete Fourier transform of the vertices. By Parseval the residual
is the energy of every other mode, and

    S = 1 − |Z_1|² / (n Σ_j |z_j − z̄|²)     in [0, 1].

S is 0 exactly for a counter-clockwise regular n-gon, is invariant under translation, rotation,
scaling and cyclic relabelling (which multiply Z_1 by a unit complex), and is 1 when Z_1 = 0
(for example a clockwise regular n-gon, or a polygon folded back onto itself).

Normalisation. We scale to unit RMS radius (the denominator above), which makes the closed form
exact. Zabrodsky's paper instead scales so that the farthest vertex is at distance 1 from the
centroid; ``normalisation="max"`` gives that variant, S_max = S · mean|z − z̄|² / max|z − z̄|²
(≤ S). Zabrodsky reports values ×100 (0 to 100); we keep the fraction in [0, 1].

Doubt: a mirror-image (clockwise) polygon is far from the counter-clockwise regular n-gon in this
vertex order. Every polygon of the patch is counter-clockwise, so that is the measure we want
(a filler that folds over would be a broken filler); reverse the order first to measure shape
alone.
"""

from __future__ import annotations

import numpy as np

NORMALISATIONS = ("rms", "max")


def _modes(n: int) -> np.ndarray:
    """ω^(−j) for j < n: (n,) complex128."""
    return np.exp(-2j * np.pi * np.arange(n) / n)


def _first_mode(z: np.ndarray) -> np.ndarray:
    """Z_1 = Σ_j z_j ω^(−j) of each row of (m, n) z: (m,) complex128.

    Written as n vector multiply-adds rather than ``z @ w``: a matrix-vector product goes
    through BLAS, whose worker threads stall badly when other processes load the cores (measured
    here: 40× slower per-polygon τ on a shared 2-core machine), and n is tiny anyway.
    """
    w = _modes(z.shape[-1])
    out = z[..., 0] * w[0]
    for j in range(1, z.shape[-1]):
        out += z[..., j] * w[j]
    return out


def regular_fit(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Closest counter-clockwise regular n-gon to each polygon, c + a ω^j.

    z : (m, n) complex128 vertices, counter-clockwise, n ≥ 3.
    Returns (c, a), each (m,) complex128: the centroid and the first Fourier mode Z_1 / n.

    >>> c, a = regular_fit(np.array([[0, 1, 1 + 1j, 1j]]))
    >>> complex(c[0]), complex(np.round(a[0], 12))
    ((0.5+0.5j), (-0.5-0.5j))
    """
    z = np.asarray(z, np.complex128)
    n = z.shape[-1]
    return z.mean(axis=-1), _first_mode(z) / n


def deviation(z: np.ndarray, normalisation: str = "rms") -> np.ndarray:
    """Continuous symmetry measure of each polygon against the regular n-gon.

    z : (m, n) complex128 vertices (or (n,) for one polygon), counter-clockwise, n ≥ 3.
    Returns (m,) float64 in [0, 1] (a float for one polygon). A polygon of zero size (all
    vertices equal) has no shape: nan.

    >>> round(float(deviation(np.array([0, 2, 2 + 1j, 1j]))), 12)  # a 2 × 1 rectangle
    0.1
    >>> float(deviation(np.zeros(4, complex)))
    nan
    """
    if normalisation not in NORMALISATIONS:
        raise ValueError(f"normalisation must be one of {NORMALISATIONS}, not {normalisation!r}")
    z = np.asarray(z, np.complex128)
    one = z.ndim == 1
    z = np.atleast_2d(z)
    n = z.shape[1]
    zc = z - z.mean(axis=1, keepdims=True)
    r2 = zc.real**2 + zc.imag**2
    energy = r2.sum(axis=1)
    z1 = _first_mode(zc)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = 1.0 - (z1.real**2 + z1.imag**2) / (n * energy)
        # rounding can leave -1e-16 for an exactly regular polygon: the measure is ≥ 0
        s = np.where(energy > 0, np.maximum(s, 0.0), np.nan)
        if normalisation == "max":
            s = s * (energy / n) / r2.max(axis=1)
    return float(s[0]) if one else s


def deviation_grad(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The RMS-normalised measure and its gradient with respect to the vertices.

    z : (m, n) complex128. Returns (s (m,) float64, g (m, n) complex128) such that a small move
    dz of the vertices changes s by Σ_j Re(conj(g_j) dz_j) to first order.

    With E = Σ|z_j − z̄|², P = |Z_1|²: dE = 2 Re Σ conj(z_j − z̄) dz_j (the centroid's own move
    drops out because Σ (z_j − z̄) = 0), dP = 2 Re Σ conj(Z_1 ω^j) dz_j, and
    s = 1 − P / (nE) gives g_j = −2 (E Z_1 ω^j − P (z_j − z̄)) / (n E²).
    """
    z = np.asarray(z, np.complex128)
    n = z.shape[1]
    w = _modes(n)
    zc = z - z.mean(axis=1, keepdims=True)
    energy = (zc.real**2 + zc.imag**2).sum(axis=1)
    z1 = _first_mode(zc)
    p = z1.real**2 + z1.imag**2
    s = 1.0 - p / (n * energy)
    g = (-2.0 / (n * energy**2))[:, None] * (
        energy[:, None] * z1[:, None] * np.conj(w)[None, :] - p[:, None] * zc
    )
    return s, g


def deviation_csr(z: np.ndarray, ptr: np.ndarray, normalisation: str = "rms") -> np.ndarray:
    """The measure for polygons of mixed sizes stored as CSR.

    z : (N,) complex128 vertices; ptr : (G+1,) int64 offsets (polygon g is z[ptr[g]:ptr[g+1]]).
    Returns (G,) float64. Polygons are grouped by size, so the work is a few dense passes.
    """
    ptr = np.asarray(ptr, np.int64)
    sizes = np.diff(ptr)
    out = np.empty(len(sizes), np.float64)
    for n in np.unique(sizes):
        rows = np.flatnonzero(sizes == n)
        idx = ptr[rows][:, None] + np.arange(n)
        out[rows] = deviation(z[idx], normalisation)
    return out
