"""The web centrepiece (``--centre X,Y:ORDER:web``): the web-like sub-complex of paper §8
(``engine.complex.web``) set into a field of ordinary circles, as the paper's composition of its
Fig. "high-order" (c) sets several.

The web's rings are ORDER/2 circles each, every ring ``growth`` times the one inside it
(``engine.complex.web``). Its outer ring is its outline, which the surrounding triangulation
meets: there the circles must be ordinary ones, so the ring's radius is ρ = r / sin(π/n) for
circles of radius r (n equal circles tangent round a ring), and the rings inside it are drawn at
ρ / g, ρ / g², ... toward the big centre.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.web import growth, web_faces, web_points

#: the orders a web centrepiece takes (below 16 its centre would be smaller than the field's)
ORDERS = range(16, 49, 2)
#: the most rings a web centrepiece has, its outline included
MAX_RINGS = 6


def rings_for(n: int, centre: float) -> int:
    """The most rings (2 to MAX_RINGS) that keep the centre's circle at least ``centre`` times
    an ordinary one, for n circles a ring: the centre is 1/sin(π/n) − 1 times the first ring's
    circles, and each ring g = ``growth(n)`` times the one inside it, up to the outline's
    ordinary circles.

    >>> [rings_for(n, 1.0) for n in (8, 10, 12, 16, 24)]
    [2, 2, 3, 5, 6]
    """
    big, g = 1 / np.sin(np.pi / n) - 1, growth(n)
    fit = [r for r in range(2, MAX_RINGS + 1) if big / g ** (r - 1) >= centre]
    return max(fit, default=2)


def web_centrepiece(order: int, at: complex, radius: float, centre: float = 1.0):
    """A web of ``order`` (even) centred at ``at``, its outer ring's circles of ``radius`` and
    its centre's at least ``centre`` times that where the order allows (:func:`rings_for`).

    Returns (points (V,) complex128 with the centre first, faces (F, 3) int64 counter-clockwise,
    outline (order/2,) int64: the outer ring, counter-clockwise)."""
    n = order // 2
    rings = rings_for(n, centre)
    xy = web_points(n, rings)
    outer = growth(n) ** (rings - 1)  # the outer ring's radius in web_points
    scale = radius / np.sin(np.pi / n) / outer
    pts = at + scale * (xy[:, 0] + 1j * xy[:, 1])
    outline = 1 + (rings - 1) * n + np.arange(n)
    return pts, web_faces(n, rings), outline
