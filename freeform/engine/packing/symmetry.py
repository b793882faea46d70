"""A symmetric complex's packing made exactly symmetric (engine/complex/symmetry.py).

The packing depends on the combinatorics alone (paper §4.2: radii from the angle sums, centres
from the radii), so a complex that its group maps onto itself has a packing the group maps onto
itself, about the centre vertex's circle, up to the solver's and the layout's rounding (1e-12 of
the size, measured; more at 100k circles). Here that rounding is averaged out over the orbits:
in the frame w = e^{-iφ}(z − z_c) of the centre circle z_c and the packing's own mirror axis φ
(the angle of the vertices the first mirror fixes), every centre becomes the mean of what each
element says it is, w_v = mean_g g⁻¹·w[perms[g, v]], and every radius the mean over its orbit.
The mean is itself symmetric (it is a projection onto the symmetric packings), and it moves each
circle by no more than the rounding it removes, so the tangencies are checked again afterwards
(by the caller's ``finite_packing``, to TANGENCY_TOL). Last, dN's packing is turned about the
centre circle so that its first mirror lies at the drawing's axis, where the least-squares fit
to the drawing left it a little off: the design stands exactly as its group's frame does.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.symmetry import Symmetry
from freeform.engine.errors import PackingError


def packing_axis(sym: Symmetry, z: np.ndarray) -> float:
    """The angle φ (radians) of the packing's first mirror (dN; 0 for cN): the circular mean,
    modulo π, of the directions from the centre circle to the circles that mirror fixes."""
    if sym.group.kind == "c":
        return 0.0
    c = sym.centre_vertex
    n = sym.group.n
    fixed = np.flatnonzero(sym.perms[n] == np.arange(len(z)))
    d = z[fixed[fixed != c]] - z[c]
    if not len(d):
        raise PackingError(f"{sym.group}: no circle on the first mirror to find its axis by")
    return float(np.angle(np.sum(d**2 / np.abs(d) ** 2)) / 2)


def symmetrised(sym: Symmetry, r: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(radii (V,), centres (V,) complex128) averaged over the group's orbits (module
    docstring); the centre circle and the mirror axis stay where the layout put them."""
    c = sym.centre_vertex
    phi = packing_axis(sym, z)
    w = np.exp(-1j * phi) * (z - z[c])
    g_count = sym.group.size
    acc = np.zeros_like(w)
    racc = np.zeros_like(r)
    for g in range(g_count):
        acc += sym.group.act(sym.group.inverse(g), w[sym.perms[g]])
        racc += r[sym.perms[g]]
    # the mirror where the drawing has it: every packing here is turned to stand as the
    # drawing does (align_to, fit_similarity), so its axis is the frame's to within that fit
    turn = sym.axis if sym.group.kind == "d" else phi
    return racc / g_count, z[c] + np.exp(1j * turn) * (acc / g_count)


# ----------------------------------------------------------------------------- the torus
# A torus complex with a wallpaper group (engine/complex/wallpaper.py): the packing's flat torus
# has the group as isometries (a conformal automorphism of a flat torus is one), up to rounding.
# The lattice is set to the group's exactly (w1 along +x, w2 = w1·i or w1·e^{±iπ/3}); each
# element is written in lattice coordinates λ (z = λ1·w1 + λ2·w2) as λ ↦ M λ + t, M an integer
# matrix (its linear part, found from the edge vectors and snapped to the group's angles) and t
# a half-integer vector (vertex 0, the origin's rotation centre, sits at λ = 0); then every
# centre becomes the mean over the group of g⁻¹(λ at g·v), unwrapped beside λ_v, and every radius
# its orbit's mean, as in the plane.

#: how far (a fraction of the period) the layout's lattice and elements may be from the group's
#: before the packing is refused as not having its symmetry
TORUS_SNAP_TOL = 1e-6


def symmetrised_torus(sym: Symmetry, r: np.ndarray, z: np.ndarray, faces, w1, w2, shift):
    """(radii (V,), centres (V,) complex, w1, w2, face_shift (F, 3) complex) of a torus
    packing made exactly symmetric under its wallpaper group (the comment above)."""
    group = sym.group
    w1n, w2n = _group_lattice(group, w1, w2)
    lam = _coords(z, w1, w2)
    linear = _linear_parts(sym, z, faces, shift)
    racc = np.zeros_like(r)
    acc = np.zeros_like(lam)
    for g in range(group.size):
        m = _integer_matrix(linear[g], w1n, w2n, group, g)
        t = _translation(m, lam, sym.perms[g], group, g)
        minv = np.rint(np.linalg.inv(m))
        est = (lam[sym.perms[g]] - t) @ minv.T
        acc += est - np.rint(est - lam)
        racc += r[sym.perms[g]]
    lam = acc / group.size
    n = np.rint(_coords(shift, w1, w2))
    zn = lam[:, 0] * w1n + lam[:, 1] * w2n
    return racc / group.size, zn, w1n, w2n, n[..., 0] * w1n + n[..., 1] * w2n


def _coords(v: np.ndarray, w1: complex, w2: complex) -> np.ndarray:
    det = (np.conj(w1) * w2).imag
    return np.stack([(np.conj(v) * w2).imag / det, (np.conj(w1) * v).imag / det], -1)


def _group_lattice(group, w1: complex, w2: complex) -> tuple[complex, complex]:
    """The lattice the group needs, nearest the layout's: w1 along +x, w2 = w1 times the
    nearest of the group's ratios (any for p1, p2)."""
    if group.n <= 2:
        return w1, w2
    ratios = [1j] if group.n == 4 else [np.exp(1j * np.pi / 3), np.exp(2j * np.pi / 3)]
    q = w2 / w1
    best = min(ratios, key=lambda x: abs(q - x))
    if abs(q - best) > TORUS_SNAP_TOL or abs(w1.imag) > TORUS_SNAP_TOL * abs(w1):
        raise PackingError(
            f"{group}: the torus packing's lattice (w2/w1 = {q:.6g}) is not the group's"
        )
    s = abs(w1)
    return complex(s), complex(s * best)


def _linear_parts(sym: Symmetry, z, faces, shift) -> list[complex]:
    """Per element, its linear part as β: a rotation w ↦ βw (β = ε^k), or a mirror-type
    w ↦ β w̄, β found from the edge vectors (each directed edge's image under the element is a
    directed edge) and snapped to a multiple of π/N."""
    group = sym.group
    pos = z[faces] + shift
    v = len(z)
    a, b = faces.ravel(), np.roll(faces, -1, axis=1).ravel()
    vec = (np.roll(pos, -1, axis=1) - pos).ravel()
    keys = a * v + b
    order = np.argsort(keys)
    keys, vec = keys[order], vec[order]
    out = []
    for g in range(group.size):
        if g < group.n:
            out.append(complex(np.exp(2j * np.pi * g / group.n)))
            continue
        p = sym.perms[g]
        img = vec[np.searchsorted(keys, p[keys // v] * v + p[keys % v])]
        beta = np.angle(np.mean(img / np.conj(vec)))
        step = np.pi / group.n
        snapped = step * np.round(beta / step)
        if abs(beta - snapped) > TORUS_SNAP_TOL:
            raise PackingError(f"{group}: element {g} is no isometry of the torus packing")
        out.append(complex(np.exp(1j * snapped)))
    return out


def _integer_matrix(beta: complex, w1: complex, w2: complex, group, g: int) -> np.ndarray:
    """(2, 2) integer matrix of the linear part (β, mirror when g ≥ N) in the basis w1, w2."""
    f = (lambda w: beta * np.conj(w)) if g >= group.n else (lambda w: beta * w)
    cols = _coords(np.array([f(w1), f(w2)]), w1, w2)  # (2, 2): row j = image of w_j
    m = np.rint(cols.T)
    if np.abs(cols.T - m).max() > TORUS_SNAP_TOL:
        raise PackingError(f"{group}: element {g} does not map the packing's lattice to itself")
    return m


def _translation(m: np.ndarray, lam: np.ndarray, perm: np.ndarray, group, g: int) -> np.ndarray:
    """(2,): the element's translation t in λ ↦ Mλ + t, a half-integer vector modulo 1."""
    d = lam[perm] - lam @ m.T
    d = d - np.rint(d - d[0])
    est = d.mean(axis=0)
    t = np.rint(2 * est) / 2
    if np.abs(est - t).max() > TORUS_SNAP_TOL:
        raise PackingError(f"{group}: element {g} moves the origin off the group's centres")
    return t
