"""Centrepieces: a rosette of exactly ORDER points near a requested point.

A vertex of degree n that keeps all its neighbours' circles has a rosette of order 2n, so an even
ORDER is a centre joined to a ring of ORDER/2 vertices. Its size is shaped too (paper §4.2: the
packing's radii follow the degrees alone): a vertex of degree n among equal circles has radius
1/sin(π/n) − 1 of theirs (0.41 for n = 4), so the ring is graded (:func:`_graded`): big circles
round a low order, ordinary ones round a high order, each with a fan of ordinary circles outside,
and the centre comes out at least as large as an ordinary circle with its ring regular.
Odd orders need bowtie gadgets, as in ``engine.complex.generators.bowtie_star``: K bowties and G
plain ring vertices around the centre give a ring of 3K + G vertices and a rosette of order 3K + 2G,
odd exactly when K is. Each bowtie takes three consecutive ring vertices c, a, b (the next ring
vertex is its e) and one vertex f outside the ring joined to c, a, b, e; a and b are the gadget's
removed circles.

A web centrepiece (``X,Y:ORDER:web``, even orders from 16) is the web-like sub-complex of
``engine.complex.web`` instead (:mod:`freeform.shapes.webs`): rings of ORDER/2 circles that
shrink from the ordinary ones of its outline toward the big centre.

The construction is made here, with its own faces; the surrounding triangulation only meets it
along its *outline* (the fans' centres for even orders; c, f, the gaps, ... for odd ones),
which is a polygon star-shaped about the centre (its vertices' angles increase around it), so
the constrained triangulation can treat the inside as a hole and leave it to these faces.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np

from freeform.shapes.graded import graded
from freeform.shapes.region import RegionError
from freeform.shapes.webs import ORDERS as WEB_ORDERS
from freeform.shapes.webs import web_centrepiece

EVEN_ORDERS = range(8, 49, 2)
ODD_ORDERS = range(5, 46, 2)
#: An ordinary circle's radius over the spacing (median Delaunay edge about 1.3 spacings).
MEDIAN_RADIUS = 0.65
#: The centre's circle over an ordinary one, aimed for.
CENTRE_SIZE = 1.1
#: The highest odd order made with several bowties (:func:`odd_plan`).
MANY_BOWTIES_MAX = 33
#: An odd centrepiece's f vertices get this many more fan circles than its ring vertices.
ODD_F_EXTRA = 2


@dataclass(frozen=True)
class Centre:
    """A requested centrepiece: (x, y) and the rosette's order."""

    x: float
    y: float
    order: int
    text: str = field(default="", compare=False, repr=False)  # as the user wrote it
    kind: str = "graded"  # or "web" (X,Y:ORDER:web)

    def __str__(self) -> str:
        tail = ":web" if self.kind == "web" else ""
        return self.text or f"{self.x:g},{self.y:g}:{self.order}{tail}"

    def flipped(self) -> Centre:
        """The same request in a frame with y negated (an SVG region's, see svgread)."""
        return Centre(self.x, -self.y, self.order, str(self), self.kind)


@dataclass(frozen=True, eq=False)
class Construction:
    """The local complex of one centrepiece.

    points  : (k, 2) float64   vertex 0 is the centre
    faces   : (F, 3) int64     local indices
    outline : (m,) int64       local indices of the outline, counter-clockwise
    bowties : (K, 2) int64     local (b, a) edges (so that the centre is each bowtie's d)
    reach   : float            distance from the centre to the farthest outline vertex
    """

    centre: Centre
    points: np.ndarray
    faces: np.ndarray
    outline: np.ndarray
    bowties: np.ndarray
    reach: float


def parse_centre(text: str) -> Centre:
    """'X,Y:ORDER' or 'X,Y:ORDER:web' → Centre, with the order checked.

    >>> parse_centre("0.5,-1:16")
    Centre(x=0.5, y=-1.0, order=16, kind='graded')
    >>> parse_centre("0,0:20:web").kind
    'web'
    """
    m = re.fullmatch(r"\s*([^,:]+),([^,:]+):\s*(\d+)\s*(?::\s*(web)\s*)?", text)
    try:
        x, y, order = float(m.group(1)), float(m.group(2)), int(m.group(3))
    except (AttributeError, ValueError):
        raise RegionError(
            f"--centre: expected X,Y:ORDER or X,Y:ORDER:web such as 0.5,0.5:16 (got {text!r})"
        ) from None
    kind = "web" if m.group(4) else "graded"
    if kind == "web" and order not in WEB_ORDERS:
        raise RegionError(
            f"--centre {text}: a web centrepiece has an even order, {WEB_ORDERS.start} to "
            f"{WEB_ORDERS[-1]}"
        )
    if not (np.isfinite(x) and np.isfinite(y)):
        raise RegionError(f"--centre {text}: the point must be finite")
    if order not in EVEN_ORDERS and order not in ODD_ORDERS:
        raise RegionError(
            f"--centre {text}: order {order} is not available; even orders 8-48 and odd "
            "orders 5-45 are"
        )
    return Centre(x, y, order, kind=kind)


def odd_plan(order: int) -> tuple[int, np.ndarray]:
    """(K bowties, gaps (K,) after each) for an odd order: 3K + 2·sum(gaps) = order.

    The most bowties (at most 5) whose gaps can be equal, else one bowtie; above
    MANY_BOWTIES_MAX one bowtie always (a centre five or more times an ordinary circle makes
    the pentagons of several bowties round it too long for their fillers' motifs: measured at
    orders 35, 39 and 45, 1 to 14 fillers fell back beside the centre, none with one bowtie).

    >>> [(k, g.tolist()) for k, g in map(odd_plan, (5, 9, 11, 15, 21, 45))]
    [(1, [1]), (3, [0, 0, 0]), (1, [4]), (5, [0, 0, 0, 0, 0]), (3, [2, 2, 2]), (1, [21])]
    """
    for k in (5, 3, 1) if order <= MANY_BOWTIES_MAX else (1,):
        g = (order - 3 * k) // 2
        if 3 * k <= order and g % k == 0 and 3 * k + g >= 4 and (k > 1 or g >= 1):
            return k, np.full(k, g // k, np.int64)
    raise RegionError(f"no bowtie plan for order {order}")  # unreachable for odd orders >= 5


def construct(c: Centre, spacing: float) -> Construction:
    """The centrepiece's vertices and faces, its outline's points about ``spacing`` apart."""
    if c.kind == "web":
        at, radius = complex(c.x, c.y), MEDIAN_RADIUS * spacing
        pts, faces, outline = web_centrepiece(c.order, at, radius, CENTRE_SIZE)
        return _record(c, pts, faces, outline, np.zeros((0, 2), np.int64))
    return _graded(c, spacing) if c.order % 2 == 0 else _odd(c, spacing)


def _odd(c: Centre, spacing: float) -> Construction:
    """An odd centrepiece: the bowtie core (module docstring) in graded fans
    (``shapes.graded``), grown until the centre's circle is CENTRE_SIZE ordinary ones."""
    k, gaps = odd_plan(c.order)
    m = 3 * k + int(gaps.sum())
    ring = list(range(1, m + 1))
    faces = [[0, ring[t], ring[(t + 1) % m]] for t in range(m)]
    outline, kinds, bowties, pos, n = [], [], [], 0, m + 1
    for i in range(k):
        ic = pos
        vc, va, vb = ring[ic], ring[ic + 1], ring[ic + 2]
        ve = ring[(ic + 3) % m]
        vf, n = n, n + 1
        faces += [[va, vc, vf], [vb, va, vf], [ve, vb, vf]]  # each edge once each way
        bowties.append([vb, va])
        plain = ring[ic + 3 : ic + 3 + int(gaps[i])]
        outline += [vc, vf, *plain]
        kinds += ["ring", "f"] + ["ring"] * len(plain)
        pos = ic + 3 + int(gaps[i])
    # f sits outside two removed circles and needs the larger fan (measured: orders 7 and 11)
    z, f, out, _ = graded(
        faces, outline, kinds, n, CENTRE_SIZE, lambda t: {"ring": t, "f": t + ODD_F_EXTRA}
    )
    pts = complex(c.x, c.y) + MEDIAN_RADIUS * spacing * z
    return _record(c, pts, f.tolist(), out, np.asarray(bowties))


def _graded(c: Centre, spacing: float) -> Construction:
    """An even centrepiece in a graded ring: the centre's n = ORDER/2 neighbours are big
    circles for a low order, so that the centre's own circle is as large as an ordinary one, and
    ordinary circles for a high order (the centre then larger), equal and at equal angles.

    A vertex of degree n among equal circles of radius R has radius R (1/sin(π/n) − 1): 0.41 R
    for n = 4, 0.70 R for n = 5. Here the centre gets a circle of radius r0 = CENTRE_SIZE · Rm
    (Rm: an ordinary circle's radius at this spacing), its ring circles R = r0 / (1/sin(π/n) − 1)
    but at least Rm (from n = 7 on; r0 then follows from R), tangent to it and to each other,
    and each ring circle a fan of ordinary circles along its
    outer side, tangent to it and to each other; between two ring circles one ordinary circle
    touches both. The faces are that arrangement's tangencies, so the packing (which depends on
    them alone) comes back close to these radii. The outline is the ordinary circles' centres.
    """
    p0 = complex(c.x, c.y)
    n = c.order // 2
    rm = MEDIAN_RADIUS * spacing
    grow = 1 / np.sin(np.pi / n) - 1  # the centre's radius over its ring circles'
    big = max(CENTRE_SIZE * rm / grow, rm)  # from n = 7 on, ordinary ring circles
    rho = big * (1 + grow)  # the ring circles tangent to the centre and to each other
    phi = 2 * np.pi * np.arange(n) / n
    ring = p0 + rho * np.exp(1j * phi)
    # the ordinary circle between ring circles i and i + 1, on their bisector, outside
    half = big  # half the distance between tangent ring circles
    out = np.sqrt((big + rm) ** 2 - half**2)
    gap_at = rho * np.cos(np.pi / n) + out
    gaps = p0 + gap_at * np.exp(1j * (phi + np.pi / n))
    pts = [p0, *ring]
    faces = [[0, 1 + i, 1 + (i + 1) % n] for i in range(n)]
    gap_ids = [1 + n + i for i in range(n)]
    pts += list(gaps)
    outline = []
    step = 2 * np.arcsin(rm / (big + rm))  # between tangent ordinary circles round a ring circle
    for i in range(n):
        q = ring[i]
        a0 = np.angle(gaps[i - 1] - q)
        a1 = np.angle(gaps[i] - q)
        span = np.mod(a1 - a0, 2 * np.pi)
        # fan circles strictly between gaps; every ring circle's span is the same angle, so a
        # span at a half step is rounded down for all of them (else rounding splits the ties)
        k = max(int(np.floor(span / step + 0.5 - 1e-9)) - 1, 0)
        fan = q + (big + rm) * np.exp(1j * (a0 + span * np.arange(1, k + 1) / (k + 1)))
        ids = list(range(len(pts), len(pts) + k))
        pts += list(fan)
        chain = [gap_ids[i - 1], *ids, gap_ids[i]]
        faces += [[1 + i, chain[j], chain[j + 1]] for j in range(len(chain) - 1)]
        faces.append([1 + i, gap_ids[i], 1 + (i + 1) % n])
        outline += chain[:-1]
    return _record(c, np.asarray(pts), faces, np.asarray(outline), np.zeros((0, 2), np.int64))


def _record(c, pts, faces, outline, bowties) -> Construction:
    xy = np.stack([np.real(pts), np.imag(pts)], 1).astype(np.float64)
    f = np.asarray(faces, np.int64)  # counter-clockwise: the ring runs counter-clockwise
    reach = float(np.abs(pts[outline] - pts[0]).max())
    return Construction(
        c, xy, f, np.asarray(outline, np.int64), np.asarray(bowties, np.int64).reshape(-1, 2), reach
    )
