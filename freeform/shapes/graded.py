"""The graded neighbourhood of a centrepiece: fans of circles grown round a core, sized by a
local packing.

A centre's circle is set by its neighbours' (paper §4.2: the packing's radii follow the
degrees alone); a vertex of degree n among equal circles has 1/sin(π/n) − 1 of their radius.
The core (the centre, its ring and, for an odd order, the bowties' f vertices) is closed by
one circle on each outline edge, touching both its ends, and a fan of circles outside each
outline vertex between those two: the more circles in a vertex's fan, the larger it grows,
and the centre with it. The local complex is packed with its outer circles all of radius 1
(an ordinary circle), and the fans are grown until the centre's circle reaches the size
asked for; its layout gives the construction's points, so that the surrounding triangulation
(which sees only the outer circles' centres, about an ordinary spacing apart) packs back to
about the same radii.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.triangulation import make_complex
from freeform.engine.packing.layout import layout
from freeform.engine.packing.radii import angle_sums

#: Fans of at most this many circles (the centre's circle stops growing there). It is what
#: holds order 5 at about 0.46 of a median circle: its core's two ring circles beside the
#: bowtie must grow to about 5 + 2√6 ordinary ones first (measured: fans of 12 give the centre
#: 0.48 and those circles 4.6, fans of 24 give 0.99 and 9.6); at 300 points a core that large
#: leaves no room in the unit square (it needs 0.62 round its centre), and at 3,000 points,
#: where it fits, the centre reaches 0.96 of the median between two rosettes ten times it.
MAX_FAN = 12
#: Steps of the radius iteration, and its tolerance on the interior angle sums.
STEPS = 20000
TOL = 1e-9


def fan_out(faces: list, outline: list, kinds: list, n: int, fans: dict) -> tuple:
    """The core closed by a circle on every outline edge and ``fans[kind]`` circles outside
    each outline vertex. ``faces``: counter-clockwise triples; ``outline``: the core's
    boundary, counter-clockwise; ``kinds``: a kind per outline vertex; ``n``: vertices so far.
    Returns (faces, outline, n) of the grown complex."""
    m = len(outline)
    faces = list(faces)
    gap = list(range(n, n + m))  # gap[j] on the edge outline[j] → outline[j + 1]
    n += m
    grown = []
    for j in range(m):
        w, w1 = outline[j], outline[(j + 1) % m]
        faces.append([w1, w, gap[j]])
        fan = list(range(n, n + fans[kinds[j]]))
        n += len(fan)
        chain = [gap[j - 1], *fan, gap[j]]  # counter-clockwise round w, outside the core
        faces += [[w, chain[t], chain[t + 1]] for t in range(len(chain) - 1)]
        grown += fan + [gap[j]]
    return faces, grown, n


def local_radii(faces: np.ndarray, outline: np.ndarray, n: int) -> np.ndarray:
    """Radii (n,) with the outline's circles of radius 1 and every other angle sum 2π (the
    fixed-point iteration of Collins and Stephenson: each circle resized as if its neighbours
    were equal)."""
    r = np.ones(n)
    inner = np.setdiff1d(np.arange(n), outline)
    k = np.bincount(faces.ravel(), minlength=n)[inner]  # faces = neighbours inside
    delta = np.sin(np.pi / k)
    for _ in range(STEPS):
        s = angle_sums(r, faces, n)[inner]
        if np.abs(s - 2 * np.pi).max() < TOL:
            break
        beta = np.sin(s / (2 * k))
        r[inner] = (1 - delta) / delta * beta * r[inner] / (1 - beta)
    return r


def graded(faces, outline, kinds, n: int, size: float, fans_for) -> tuple:
    """Grow fans (``fans_for(t)``: the fan per kind at step t = 0, 1, ...) until vertex 0's
    circle is at least ``size`` (in outer circles' radii) or a fan reaches MAX_FAN.

    Returns (points (V,) complex with vertex 0 at 0 and outer circles of radius 1, faces
    (F, 3), outline (m,), radii (V,))."""
    for t in range(MAX_FAN + 1):
        fans = fans_for(t)
        f, out, nv = fan_out(faces, outline, kinds, n, fans)
        f, out = np.asarray(f, np.int64), np.asarray(out, np.int64)
        r = local_radii(f, out, nv)
        if r[0] >= size or max(fans.values()) >= MAX_FAN:
            break
    z = layout(make_complex(f, n_vertices=nv).topology, r)
    return z - z[0], f, out, r
