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
