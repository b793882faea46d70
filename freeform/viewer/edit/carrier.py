"""The editor's map between the complex's own drawing and the picture of its packing.

A circle packing is not the complex's drawing moved: the boundary radii and the angle sums bend
it (a third of the interior points of a lattice lie nearer another circle's centre than their
own after the best similarity). The editor shows and picks points on the picture, so it maps
the drawing onto the packing's *carrier*, the triangulation of the circles' centres, piecewise
linearly: a point in a face of the drawing goes to the same barycentric combination of that
face's three centres (so every vertex lands on its circle's centre), and back the same way.
Both triangulations are embedded with the same orientation (the packing is rotated, never
reflected), so the map is a homeomorphism of the two discs. Outside the disc it continues by
the least-squares similarity from the points to the centres.

Pure numpy; one point location costs O(F) (a click, a drag's move), and a whole record's points
are mapped through their vertex when unchanged (see :meth:`Carrier.forward`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: barycentric slack: a point this close outside a face (relative) still counts as in it
BARY_EPS = 1e-9


@dataclass(frozen=True, eq=False)
class Carrier:
    """faces (F, 3); src (n, 2) the drawing's points; dst (n, 2) the circles' centres;
    fit (a, b): the similarity z ↦ a·z + b (complex numbers) from src to dst."""

    faces: np.ndarray
    src: np.ndarray
    dst: np.ndarray
    fit: tuple[complex, complex]


def make_carrier(faces, src, dst) -> Carrier:
    src = np.asarray(src, np.float64)
    dst = np.asarray(dst, np.float64)
    p, z = src @ [1, 1j], dst @ [1, 1j]
    pc, zc = p - p.mean(), z - z.mean()
    den = float(np.sum(np.abs(pc) ** 2))
    a = complex(np.sum(np.conj(pc) * zc) / den) if den > 0 else 1.0 + 0j
    if a == 0:
        a = 1.0 + 0j
    return Carrier(np.asarray(faces, np.int64), src, dst, (a, complex(z.mean() - a * p.mean())))


def _locate(tri: np.ndarray, q: np.ndarray) -> tuple[int, np.ndarray | None]:
    """(face, barycentric (3,)) of the point ``q`` among triangles ``tri`` (F, 3, 2), or
    (-1, None) outside them all."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    v0, v1, v2 = b - a, c - a, q - a
    den = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        l1 = (v2[:, 0] * v1[:, 1] - v2[:, 1] * v1[:, 0]) / den
        l2 = (v0[:, 0] * v2[:, 1] - v0[:, 1] * v2[:, 0]) / den
    l0 = 1.0 - l1 - l2
    ok = (l0 >= -BARY_EPS) & (l1 >= -BARY_EPS) & (l2 >= -BARY_EPS) & np.isfinite(l1)
    hit = np.flatnonzero(ok)
    if not len(hit):
        return -1, None
    f = int(hit[0])
    return f, np.array([l0[f], l1[f], l2[f]])


def _through(c: Carrier, q, frm: np.ndarray, to: np.ndarray, inverse: bool) -> np.ndarray:
    q = np.asarray(q, np.float64).reshape(2)
    f, bary = _locate(frm[c.faces], q)
    if f >= 0:
        return bary @ to[c.faces[f]]
    a, b = c.fit
    z = complex(*q)
    w = (z - b) / a if inverse else a * z + b
    return np.array([w.real, w.imag])


def to_picture(c: Carrier, q) -> np.ndarray:
    """(2,) the picture's point of the drawing's point ``q``."""
    return _through(c, q, c.src, c.dst, inverse=False)


def to_drawing(c: Carrier, q) -> np.ndarray:
    """(2,) the drawing's point under the picture's point ``q``."""
    return _through(c, q, c.dst, c.src, inverse=True)


def forward(c: Carrier, points) -> np.ndarray:
    """(m, 2) the picture's points of the drawing's ``points``: a point that is one of the
    carrier's vertices (the same coordinates) goes to its centre; the others are located."""
    pts = np.asarray(points, np.float64).reshape(-1, 2)
    out = np.empty_like(pts)
    index = {tuple(p): i for i, p in enumerate(c.src.tolist())}
    for k, p in enumerate(pts.tolist()):
        i = index.get(tuple(p))
        out[k] = c.dst[i] if i is not None else to_picture(c, p)
    return out
