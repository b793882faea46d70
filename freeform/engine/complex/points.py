"""Complexes from bare points: Delaunay of the user's points.

Used for ``--complex points --points-file FILE`` and for complex files that give ``vertices``
without ``faces``. qhull (scipy.spatial.Delaunay) triangulates the convex hull; faces of
(numerically) zero area that it can leave along a straight stretch of hull are peeled off, hull
face by hull face, so the result stays a disk.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay, QhullError

from freeform.engine.complex.triangulation import Complex, make_complex
from freeform.engine.errors import ComplexError
from freeform.engine.geometry import area2


def check_points(points, source: str = "points") -> np.ndarray:
    """(n, 2) float64 points, or a ComplexError naming the first problem.

    >>> check_points([[0, 0], [1, 0], [0, 0]], "p.csv")
    Traceback (most recent call last):
    ...
    freeform.engine.errors.ComplexError: p.csv: point 2 is on top of point 0 [0.0, 0.0]
    """
    where = f"{source}: " if source else ""
    try:
        p = np.asarray(points, np.float64)
    except (TypeError, ValueError):
        raise ComplexError(f"{where}points must be [x, y] pairs of numbers") from None
    if p.ndim != 2 or p.shape[1] != 2:
        raise ComplexError(f"{where}points must be x, y pairs (got an array of shape {p.shape})")
    if len(p) < 3:
        raise ComplexError(f"{where}{len(p)} points; a triangulation needs at least 3")
    bad = ~np.isfinite(p).all(axis=1)
    if bad.any():
        raise ComplexError(f"{where}point {int(np.argmax(bad))} is not finite")
    _, first, inv = np.unique(p, axis=0, return_index=True, return_inverse=True)
    if len(first) < len(p):
        dup = int(np.flatnonzero(first[inv.ravel()] != np.arange(len(p)))[0])
        orig = int(first[inv.ravel()[dup]])
        raise ComplexError(f"{where}point {dup} is on top of point {orig} {p[dup].tolist()}")
    q = normalised(p)
    if _flat(q):
        far = int(np.argmax(np.abs(p / 2 - np.median(p, axis=0) / 2).max(axis=1)))
        rest = np.delete(p, far, axis=0)
        if len(rest) >= 3 and not _flat(normalised(rest)):
            x, y = p[far]
            raise ComplexError(
                f"{where}point {far} ({x:.6g}, {y:.6g}) lies so far from the others that "
                "they all look like one line; move or drop it"
            )
        raise ComplexError(f"{where}all points lie on one line")
    return p


def normalised(p: np.ndarray) -> np.ndarray:
    """(n, 2) points moved and scaled into [-1, 1]² (their bounding box's centre at the
    origin), computed so that nothing overflows even at ±1e308."""
    lo, hi = p.min(axis=0), p.max(axis=0)
    c = lo / 2 + hi / 2
    scale = float(np.max(np.abs(p - c))) or 1.0
    return (p - c) / scale


def _flat(q: np.ndarray) -> bool:
    """Whether normalised points lie on one line (to 1e-12 of their extent)."""
    c = q - q.mean(axis=0)
    return bool(np.linalg.svd(c, compute_uv=False)[-1] <= 1e-12 * max(np.abs(c).max(), 1e-300))


#: Delaunay (qhull) squares the coordinates: outside this range they are normalised first
_QHULL_RANGE = (1e-100, 1e100)


def delaunay_faces(p: np.ndarray) -> np.ndarray:
    """Delaunay faces (F, 3) of checked points, flat hull faces peeled off. Coordinates whose
    squares would overflow or vanish are normalised for qhull (a similarity: the same
    triangulation); others are given as they are."""
    size = float(np.max(np.abs(p))) if len(p) else 1.0
    span = float(np.max(np.ptp(p, axis=0))) if len(p) else 1.0
    lo, hi = _QHULL_RANGE
    if not (lo <= span and size <= hi):
        p = normalised(p)
    try:
        faces = np.asarray(Delaunay(p).simplices, np.int64)
    except QhullError:
        raise ComplexError(
            "qhull could not triangulate the points (nearly all on one line, or spread over "
            "too many orders of magnitude)"
        ) from None
    for _ in range(len(faces)):
        q = p[faces]
        area = np.abs(area2(q))
        longest = np.max(np.linalg.norm(q - np.roll(q, 1, axis=1), axis=2), axis=1)
        flat = area < 1e-12 * longest**2
        if not flat.any():
            break
        e = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)
        _, inv, cnt = np.unique(e, axis=0, return_inverse=True, return_counts=True)
        on_hull = (cnt[inv.ravel()] == 1).reshape(3, -1).any(axis=0)
        peel = flat & on_hull
        if not peel.any():
            break
        faces = faces[~peel]
    return faces


def delaunay_complex(points, source: str = "points", **kw) -> Complex:
    """The Delaunay complex of the points (keyword arguments go to make_complex)."""
    p = check_points(points, source)
    faces = delaunay_faces(p)
    _check_all_used(faces, p, source)
    return make_complex(faces, p, source=source, **kw)


def _check_all_used(faces: np.ndarray, p: np.ndarray, source: str) -> None:
    """A point left in no triangle once the flat hull triangles are peeled: it lies on a hull
    edge so long beside it (a far outlier) that its triangles there are slivers."""
    used = np.zeros(len(p), bool)
    used[faces.ravel()] = True
    if not used.all():
        k = int(np.argmin(used))
        x, y = p[k]
        where = f"{source}: " if source else ""
        raise ComplexError(
            f"{where}point {k} ({x:.6g}, {y:.6g}) is in no triangle: beside a far point its "
            "triangles are slivers (points spread over too many orders of magnitude)"
        )
