"""Geodesics of the Poincaré disk as exact SVG arcs.

A hyperbolic design's strands are drawn over its segments subdivided along their geodesics
(``render.scene.geodesic``); its SVG writes the strands' centre lines exactly instead: between
two consecutive points of the design p and q, the geodesic is the arc of the circle through p
and q orthogonal to the rim, which also passes through p's inverse 1/p̄ (a circle orthogonal to
the unit circle is its own inverse), or the straight piece of a diameter where p, q and 0 are
collinear. The arc inside the disk is less than half its circle, so the SVG arc's large-arc flag
is 0 and its sweep is the turn of p − c to q − c.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.geometry import cross

#: p, q and 0 this close to collinear (|p × q| relative to |p||q|): the geodesic is a diameter
DIAMETER_TOL = 1e-9


def geodesic_ops(z: np.ndarray, closed: bool) -> list:
    """Path ops (``export.vector``'s: ``("M", p)``, ``("L", p)``, ``("A", r, sweep, p)``,
    ``("Z",)``) along the geodesics through the Poincaré points ``z (m,)`` in order."""
    if not len(z):
        return []
    ops: list = [("M", complex(z[0]))]
    nxt = np.r_[z[1:], z[:1]] if closed else z[1:]
    for p, q in zip(z[: len(nxt)], nxt, strict=True):
        ops.append(_step(complex(p), complex(q)))
    if closed:
        ops.append(("Z",))
    return ops


def _step(p: complex, q: complex):
    """The op from p to q along their geodesic."""
    if abs(cross(p, q)) <= DIAMETER_TOL * max(abs(p) * abs(q), 1e-300) or p == q:
        return ("L", q)
    c = _centre(p, q, 1 / np.conj(p))
    sweep = 1 if cross(p - c, q - c) > 0 else 0
    return ("A", abs(p - c), sweep, q)


def _centre(a: complex, b: complex, c: complex) -> complex:
    """The centre of the circle through a, b and c."""
    d = 2 * cross(b - a, c - a)
    ab, ac = abs(b - a) ** 2, abs(c - a) ** 2
    return a + 1j * ((b - a) * ac - (c - a) * ab) / d
