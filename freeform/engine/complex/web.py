"""The web-like sub-complex (paper §8, its Fig. "high-order" b and c): a high-order
centrepiece held by concentric rings of as many vertices as the centre has neighbours.

The centre (vertex 0) has degree n, so its rosette has order 2n (paper §4.4). Around it lie
``rings`` rings of n vertices each, the radial threads of a spider's web: ring k + 1 is turned
by half a step against ring k, and each annulus between two rings is a band of 2n triangles,
so a vertex of a middle ring has two neighbours in its own ring and two in each ring beside it:
degree 6, a 12-fold rosette. The first ring's vertices also touch the centre instead of two
inner ones: degree 5, 10-fold rosettes round the centrepiece.

The packing makes the web's geometry (paper §4.2). By the n-fold symmetry every ring is n equal
circles, tangent to each other: radius ρ·sin(π/n) for a ring of radius ρ. A web whose rings grow
by a constant factor g has ring k + 1's circles (turned by π/n) tangent to ring k's, so
|g·e^{iπ/n} − 1| = sin(π/n)·(1 + g): with c = cos(π/n), s = sin(π/n), c²g² − 2(c + s²)g + c² = 0,
and g is its larger root (2.59 for n = 6, 1.58 for n = 12). The rosettes therefore grow
geometrically outward, like the threads of a web, from a ring of small ones round the big centre
(a centre of degree n has 1/sin(π/n) − 1 times its neighbours' radius). :func:`growth` is g.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ParameterError
from freeform.engine.geometry import area2

#: the centre's rosette orders (even: the centre keeps all its n neighbours)
ORDERS = range(8, 49, 2)
#: rings of the web (the outer two are the packing's boundary layers, dropped by --layers 2)
RINGS = range(3, 13)


def web(order: int = 20, rings: int = 5) -> Complex:
    """A centre of rosette order ``order`` (degree order/2) in ``rings`` rings of order/2
    vertices: 1 + rings·order/2 vertices, order/2 · (2·rings − 1) faces."""
    order, rings = int(order), int(rings)
    if order not in ORDERS:
        raise ParameterError(
            f"--order must be even, from {ORDERS.start} to {ORDERS[-1]} (got {order})"
        )
    if rings not in RINGS:
        raise ParameterError(
            f"--rings must be from {RINGS.start} to {RINGS[-1]} for web (got {rings})"
        )
    n = order // 2
    pts = web_points(n, rings)
    return make_complex(web_faces(n, rings), pts, source=f"web(order={order}, rings={rings})")


def web_faces(n: int, rings: int) -> np.ndarray:
    """The faces (n·(2·rings − 1), 3) of a centre of degree n in ``rings`` rings of n vertices
    (numbered as :func:`web_points`), counter-clockwise."""
    ids = 1 + np.arange(rings * n).reshape(rings, n)
    faces = [np.stack([np.zeros(n, np.int64), ids[0], np.roll(ids[0], -1)], 1)]
    faces += [_band(ids[k], ids[k + 1], turned=k % 2 == 0) for k in range(rings - 1)]
    faces = np.concatenate(faces)
    flip = area2(web_points(n, rings)[faces]) < 0  # counter-clockwise in the drawing
    faces[flip] = faces[flip][:, ::-1]
    return faces


def growth(n: int) -> float:
    """The factor g by which each ring's circles are larger than the next ring in's, for n
    vertices a ring (module docstring)."""
    c, s = np.cos(np.pi / n), np.sin(np.pi / n)
    b = c + s * s
    return float((b + np.sqrt(b * b - c**4)) / (c * c))


def _band(inner: np.ndarray, outer: np.ndarray, turned: bool) -> np.ndarray:
    """The 2n triangles between two rings of n vertices (n,) each. ``turned``: the outer ring
    sits half a step counter-clockwise of the inner one (outer[t] between inner[t] and
    inner[t + 1]), else half a step clockwise (outer[t] between inner[t − 1] and inner[t])."""
    nxt_i, nxt_o = np.roll(inner, -1), np.roll(outer, -1)
    if turned:
        return np.concatenate(
            [np.stack([inner, nxt_i, outer], 1), np.stack([nxt_i, nxt_o, outer], 1)]
        )
    return np.concatenate([np.stack([inner, nxt_i, nxt_o], 1), np.stack([inner, nxt_o, outer], 1)])


def web_points(n: int, rings: int) -> np.ndarray:
    """A drawing close to the packing, (1 + rings·n, 2): the centre at 0, ring k (k = 1 ...)
    at radius g^(k−1), g = :func:`growth`, turned by half a step on every other ring (its
    vertices counter-clockwise)."""
    g = growth(n)
    k = np.arange(1, rings + 1)[:, None]
    angle = 2 * np.pi * (np.arange(n)[None, :] + 0.5 * (k % 2 == 0)) / n
    z = (g ** (k - 1)) * np.exp(1j * angle)
    z = np.concatenate([[0j], z.ravel()])
    return np.stack([z.real, z.imag], 1)
