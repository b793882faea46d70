"""The {3,q} triangulation grown ring by ring (the Escher-like disk).

Every interior vertex has degree q ≥ 7, so the complex is hyperbolic: its maximal packing in
the unit disk (``--geometry disk``) has equal hyperbolic radii inside, which the Poincaré model
draws smaller and smaller toward the rim, the picture of Escher's *Circle Limit* prints. (In the
plane the same complex packs with wildly growing boundary circles.)

Growth. Ring 1 is q vertices around a centre. Given the boundary cycle b₀ … b_{n−1}
(counter-clockwise), every b_i still needs m_i = q − deg(b_i) neighbours to become interior
with degree q: one triangle (b_{i+1}, b_i, a_i) stands on each boundary edge, its apex a_i new,
and b_i gets the fan a_{i−1}, e₁, …, e_{m_i−2}, a_i of new vertices (counter-clockwise). The new
ring lists, for each i, b_i's extras and then a_i. New apexes have degree 4 and extras degree
3, so m ≥ q − 5 ≥ 2 on every later ring and the construction never stalls.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ParameterError

#: rings of the {3,7} complex: 9 rings are about 30,000 vertices
MAX_RINGS = 9


def hyperbolic_triangulation(rings: int = 5, q: int = 7) -> Complex:
    """The {3,q} triangulation with ``rings`` rings around a centre vertex (q ≥ 7)."""
    if isinstance(rings, bool) or not isinstance(rings, (int, np.integer)):
        raise ParameterError(f"--rings must be an integer (got {rings!r})")
    if not 1 <= rings <= MAX_RINGS:
        raise ParameterError(f"--rings must be between 1 and {MAX_RINGS} (got {rings})")
    if q < 7:
        raise ParameterError(f"degree {q}: a hyperbolic triangulation needs degree 7 or more")
    faces: list[tuple[int, int, int]] = []
    ring = list(range(1, q + 1))
    faces += [(0, ring[i], ring[(i + 1) % q]) for i in range(q)]
    degree = [q] + [3] * q
    for _ in range(rings - 1):
        n = len(ring)
        nxt = len(degree)
        apex = list(range(nxt, nxt + n))  # a_i on the edge (b_i, b_{i+1})
        degree += [4] * n
        new_ring: list[int] = []
        for i, b in enumerate(ring):
            m = q - degree[b]
            extras = list(range(len(degree), len(degree) + m - 2))
            degree += [3] * len(extras)
            fan = [apex[i - 1], *extras, apex[i]]
            faces += [(b, fan[t], fan[t + 1]) for t in range(len(fan) - 1)]
            faces.append((ring[(i + 1) % n], b, apex[i]))
            degree[b] = q
            new_ring += [*extras, apex[i]]
        ring = new_ring
    return make_complex(
        np.array(faces, np.int64), n_vertices=len(degree), source=f"heptagonal({rings})"
    )
