"""Cyclic against regular polygons (paper §7, "Cyclic vs. regular polygons"): the paper's reason
for inscribing cyclic polygons in the circles rather than regular ones.

Regular polygons would give perfectly symmetric stars. The paper fits a regular polygon P̂ to
each cyclic polygon P with Zabrodsky's measure, centres P̂ on P's circumcentre (the circle's
centre) and finds that the fillers between them become distorted, some so much that their
motifs cross themselves. The fit (:func:`~freeform.engine.quality.regularity.regular_fit`) is
c + a ωʲ with a = Z₁ / n, the first Fourier mode of P's vertices; Z₁ does not change when the
polygon is translated, so centring P̂ on the circle keeps the fitted size and rotation.

The fillers keep their combinatorics and follow the cyclic polygons' corners: every vertex
instance of the patch that is a corner of some cyclic polygon (the tangency points T and arc
points M, shared by the fillers beside it: one ``patch.key`` per point) moves to that corner's
place on the regular polygon. The face incentres o do not move. This is in the plane only (on a
torus one point is met in several frames).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.geometry import cross
from freeform.engine.pattern.patch import CYCLIC, Patch


def regular_points(patch: Patch, tau: float) -> np.ndarray:
    """The patch's vertex instances (N,) complex128 at ``tau``, each cyclic polygon replaced by
    its fitted regular polygon centred on its circle's centre, the fillers' corners with them."""
    z = patch.points(tau)
    cyc = np.flatnonzero(patch.kind == CYCLIC)
    place = np.full(int(patch.key.max()) + 1, np.nan + 0j)  # each corner's new place, by key
    for n in np.unique(patch.sizes[cyc]):
        polys = cyc[patch.sizes[cyc] == n]
        inst = patch.poly_ptr[polys][:, None] + np.arange(n)
        w = np.exp(2j * np.pi * np.arange(n) / n)
        a = (z[inst] * np.conj(w)).sum(axis=1) / n  # Z₁ / n: translation does not change it
        place[patch.key[inst]] = patch.centre[polys][:, None] + a[:, None] * w
    new = place[patch.key]  # every instance that is such a corner goes where the corner went
    return np.where(np.isnan(new), z, new)


def non_convex(z: np.ndarray) -> np.ndarray:
    """Which polygons (m, n) complex128 (counter-clockwise) are not strictly convex: a corner
    that turns clockwise or not at all. (m,) bool."""
    e = np.roll(z, -1, axis=1) - z
    turn = cross(e, np.roll(e, -1, axis=1))
    return (turn <= 0).any(axis=1)
