"""Hand-made strands, crossings and faces for the interlace tests (what the engine will give)."""

from __future__ import annotations

import numpy as np

from freeform.render.plane.interlace import Crossings, Faces
from freeform.render.plane.strokes import Polylines


def two_strands(angle_deg: float = 90.0, over: int = 0) -> tuple[Polylines, Crossings]:
    """Two straight strands through the origin: strand 0 along x, strand 1 at ``angle_deg``;
    the crossing (0, 0) is vertex 1 of both; strand ``over`` is over."""
    a = np.radians(angle_deg)
    d = np.array([np.cos(a), np.sin(a)])
    s0 = np.array([[-5.0, 0.0], [0.0, 0.0], [5.0, 0.0]])
    s1 = np.array([-5.0 * d, [0.0, 0.0], 5.0 * d])
    strands = Polylines.from_list([s0, s1], closed=False)
    rows = np.array([[0, 1], [1, 1]])
    cross = Crossings(np.zeros((1, 2)), rows[[over]], rows[[1 - over]])
    return strands, cross


def square_weave() -> tuple[Polylines, Crossings, Faces]:
    """Two closed squares forming an 8-pointed star {8/2}: the axis-aligned square with corners
    (±1, ±1) and the diagonal one with corners (±√2, 0), (0, ±√2). They cross 8 times; walking
    either square the crossings alternate over and under. The pattern is symmetric under a
    quarter turn (not under a mirror, which swaps over and under).

    Faces: the central octagon (kind 0 "star", parity 0) and the 8 points of the star
    (kind 1 "petal", parity 1)."""
    r2 = np.sqrt(2.0)
    e = r2 - 1.0
    # crossings, counter-clockwise from the one on the right edge below the x axis
    cross_pts = np.array([[1, -e], [1, e], [e, 1], [-e, 1], [-1, e], [-1, -e], [-e, -1], [e, -1]])
    corners1 = np.array([[1, -1], [1, 1], [-1, 1], [-1, -1]])
    sq1 = []  # each corner, then the two crossings on the edge after it
    k_of_cross_1 = {}
    for i in range(4):
        sq1.append(corners1[i])
        for j in (2 * i, 2 * i + 1):
            k_of_cross_1[j] = len(sq1)
            sq1.append(cross_pts[j])
    corners2 = np.array([[r2, 0], [0, r2], [-r2, 0], [0, -r2]])
    sq2 = []
    k_of_cross_2 = {}
    # the diagonal square's edge from (√2, 0) to (0, √2) meets crossings 1 then 2, etc.
    for i in range(4):
        sq2.append(corners2[i])
        for j in (2 * i + 1, (2 * i + 2) % 8):
            k_of_cross_2[j] = len(sq2)
            sq2.append(cross_pts[j])
    strands = Polylines.from_list([np.array(sq1, float), np.array(sq2, float)], closed=True)
    over, under = [], []
    for j in range(8):
        a, b = [0, k_of_cross_1[j]], [1, k_of_cross_2[j]]
        over.append(a if j % 2 == 0 else b)
        under.append(b if j % 2 == 0 else a)
    crossings = Crossings(cross_pts.astype(float), np.array(over), np.array(under))
    octagon = cross_pts.astype(float)
    petals = []
    for i in range(4):  # the axis-aligned square's corners: crossing 2i+1, corner, crossing 2i+2
        c = corners1[(i + 1) % 4]
        petals.append([cross_pts[2 * i + 1], c, cross_pts[(2 * i + 2) % 8]])
    for i in range(4):  # the diagonal square's corners: between crossings 2i and 2i+1
        c = corners2[i]
        petals.append([cross_pts[(2 * i) % 8], c, cross_pts[(2 * i + 1) % 8]])
    polys = [octagon] + [np.array(p, float) for p in petals]
    faces = Faces.from_list(polys, kind=[0] + [1] * 8, parity=[0] + [1] * 8)
    return strands, crossings, faces
