"""Long runs and large faces of a coarse globe, densified so that their chords follow the sphere
(no GL).

The globe draws every straight run of a strand as its chord and every face triangle flat
(render/globe/draw.py). For designs of a few hundred rosettes a run spans at most a few degrees
and its chord sags under a pixel; on a coarse sphere (``icosphere --subdivisions 0``: 12
rosettes, runs of 20° and more) the sag is ten pixels, the stars' great circles turn into
straight lines and the rim of the globe, where flat faces fall short of the silhouette, into a
polygon. So, where the view needs it:

- runs longer than an arc end at each of their vertices, and their strand edges longer than it
  get evenly spaced *virtual* vertices on the great circle, which end runs too;
- the face triangles of a face whose longest edge is over an arc are split n × n (n the same
  for the whole face, so the triangles of one face share their edges' new vertices) with
  virtual vertices on the sphere.

A virtual vertex is ``normalize((1 − t) p_a + t p_b)`` (or of three corners, barycentric) of
points of the frame's table: the point table is extended by them each frame, and nothing else
changes (``Virtual.points``). How fine depends on the view: a chord of arc α sags
1 − cos(α/2) radii, so the drawing takes the coarsest of ``LEVELS`` that keeps a run's sag
under ``STROKE_SAG_PX`` and a face's under ``FACE_SAG_PX`` at the globe's radius in pixels
(``stroke_level``, ``face_level``), each made once, when first needed. ``sphere --points 300``
on a 1280×720 view (radius 331 px) needs none (its longest run, 8.8°, sags 0.98 px), so it is
drawn as before, with no more instances; the 12 rosettes of ``icosphere --subdivisions 0``
(runs up to 23.8°) there have their runs divided to 8°: 1,320 runs for 420.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from freeform.engine.geometry import arc
from freeform.render.plane.runs import Runs, StrandNet, build_runs

#: the arcs (radians) a run or a face's triangle edges are divided to, coarse to fine in steps of
#: √2 (a division costs instances: the first that keeps the sag within bounds is drawn, ``level``)
LEVELS = tuple(math.radians(16.0 / math.sqrt(2.0) ** k) for k in range(11))
#: the largest sag (px) of a run's chord below its great circle, and of a face triangle below
#: the sphere (a face's shows only at the silhouette, which it leaves that far inside). 1.5 px
#: keeps ``sphere --points 300`` undivided up to a radius of 500 px (a 1920×1080 view), whose
#: longest run, 8.8°, sags 1.47 px there; a division to 5.7° at 1 px would add 27 % instances
STROKE_SAG_PX, FACE_SAG_PX = 1.5, 2.0


def chord_arc(radius_px: float, sag_px: float) -> float:
    """The arc (radians) whose chord sags ``sag_px`` on a globe of ``radius_px``:
    1 − cos(α/2) = sag / radius."""
    return 2.0 * math.acos(max(1.0 - sag_px / max(radius_px, 1e-9), -1.0))


def level(longest: float, allowed: float) -> float | None:
    """The division (one of ``LEVELS``) for arcs up to ``longest`` where ``allowed`` may be
    drawn as one chord; None: none needed."""
    if longest <= allowed:
        return None
    return next((lv for lv in LEVELS if lv <= allowed), LEVELS[-1])


def stroke_level(longest: float, radius_px: float) -> float | None:
    """The division of the runs on a globe of ``radius_px`` (``STROKE_SAG_PX``)."""
    return level(longest, chord_arc(radius_px, STROKE_SAG_PX))


def face_level(longest_edge: float, radius_px: float) -> float | None:
    """The division of the face triangles (``FACE_SAG_PX``): a triangle of edge e sags like a
    chord of arc 2 e / √3 (its circumradius is e / √3)."""
    return level(longest_edge, 0.5 * math.sqrt(3.0) * chord_arc(radius_px, FACE_SAG_PX))


@dataclass(frozen=True, eq=False)
class Virtual:
    """Virtual points after a table of ``n`` points: point n + v is the normalised
    ``w[v] · p[src[v]]`` (``src (V, 3)`` ids, ``w (V, 3)`` weights)."""

    n: int
    src: np.ndarray
    w: np.ndarray

    def points(self, p3: np.ndarray) -> np.ndarray:
        """The table ``p3 (n, 3)`` with the virtual points after it."""
        if not len(self.src):
            return p3
        v = np.einsum("vk,vkj->vj", self.w, p3[self.src])
        v /= np.linalg.norm(v, axis=1, keepdims=True)
        return np.concatenate([p3, v])


def equal_angles(alpha: np.ndarray, n: np.ndarray) -> np.ndarray:
    """The lerp parameters t of the n − 1 points dividing arcs of ``alpha`` radians into n
    equal angles, for every (alpha, n), concatenated: normalize((1 − t) a + t b) lies at angle
    kα/n from a where t = sin(kα/n) / (sin(kα/n) + sin((n − k)α/n))."""
    reps = n - 1
    al = np.repeat(alpha, reps)
    nn = np.repeat(n, reps).astype(np.float64)
    kk = np.arange(int(reps.sum())) - np.repeat(np.cumsum(reps) - reps, reps) + 1.0
    s1, s2 = np.sin(kk * al / nn), np.sin((nn - kk) * al / nn)
    return s1 / (s1 + s2)


def follow_arcs(v: np.ndarray, closed: bool, max_arc: float) -> np.ndarray:
    """The polyline of unit vectors ``v (V, 3)`` (``closed``: with its closing edge) with
    points inserted on the great circles of its edges, at equal angles, so that no edge spans
    more than ``max_arc`` (the SVG's strands and faces, drawn as polylines)."""
    v = np.asarray(v, dtype=np.float64)
    if len(v) < 2:
        return v
    b = np.roll(v, -1, axis=0) if closed else v[1:]
    a = v if closed else v[:-1]
    n = np.maximum(np.ceil(arc(a, b) / max_arc).astype(np.int64), 1)
    if (n == 1).all():
        return v
    t = equal_angles(arc(a, b)[n > 1], n[n > 1])
    rows = np.repeat(np.flatnonzero(n > 1), n[n > 1] - 1)
    extra = (1.0 - t)[:, None] * a[rows] + t[:, None] * b[rows]
    extra /= np.linalg.norm(extra, axis=1, keepdims=True)
    # each edge's start, then its inserted points, then (open) the last vertex
    order = np.concatenate([np.arange(len(a)), rows + 0.5])
    allp = np.concatenate([a, extra])
    out = allp[np.argsort(order, kind="stable")]
    return out if closed else np.concatenate([out, v[-1:]])


def dense_strands(
    net: StrandNet, runs: Runs, p3: np.ndarray, max_arc: float
) -> tuple[StrandNet, Virtual, Runs]:
    """The strands with the runs longer than ``max_arc`` ended at every vertex and their long
    edges divided by virtual vertices (module docstring), over the table extended by the
    ``Virtual`` points, and their runs. Unchanged (the same ``net`` and ``runs``) where
    nothing is long."""
    P = len(p3)
    ids = net.ids
    run_arc = arc(p3[runs.a], p3[runs.b])
    long = run_arc > max_arc
    if not long.any():
        return net, Virtual(P, np.zeros((0, 3), np.int64), np.zeros((0, 3))), runs
    # every strand vertex's successor along its strand (−1 at an open end)
    n_in = np.diff(net.ptr)
    strand = np.repeat(np.arange(net.count), n_in)
    pos = np.arange(len(ids)) - net.ptr[strand]
    succ = np.where(pos + 1 < n_in[strand], np.arange(len(ids)) + 1, net.ptr[strand])
    succ = np.where((pos + 1 < n_in[strand]) | net.closed[strand], succ, -1)
    ok = succ >= 0
    seg = np.zeros(len(ids))
    seg[ok] = arc(p3[ids[ok]], p3[ids[succ[ok]]])
    k = np.where(ok, np.ceil(seg / max_arc).astype(np.int64) - 1, 0).clip(0)  # inserted
    # new positions: each old vertex followed by the virtual vertices of its edge
    new_at = np.arange(len(ids)) + np.concatenate([[0], np.cumsum(k)[:-1]])
    total = len(ids) + int(k.sum())
    new_ids = np.empty(total, np.int64)
    new_ids[new_at] = ids
    straight = np.zeros(total, bool)
    bent = np.zeros(len(ids), bool)
    bent[runs.interior[long[runs.interior_run]]] = True
    straight[new_at] = net.straight & ~bent
    rows = np.flatnonzero(k)
    reps = k[rows]
    owner = np.repeat(rows, reps)  # the old vertex whose edge each virtual vertex divides
    t = equal_angles(seg[rows], reps + 1)
    first = np.repeat(new_at[rows] + 1, reps)
    offset = np.arange(len(owner)) - np.repeat(np.cumsum(reps) - reps, reps)
    new_ids[first + offset] = P + np.arange(len(owner))
    src = np.stack([ids[owner], ids[succ[owner]], ids[owner]], axis=1)
    w = np.stack([1.0 - t, t, np.zeros_like(t)], axis=1)
    added = np.bincount(strand, weights=k, minlength=net.count).astype(np.int64)
    new_ptr = np.concatenate([[0], np.cumsum(n_in + added)])

    def local(c: np.ndarray) -> np.ndarray:  # [strand, k] of a crossing in the new strands
        c = c.reshape(-1, 2)
        return np.stack([c[:, 0], new_at[net.ptr[c[:, 0]] + c[:, 1]] - new_ptr[c[:, 0]]], 1)

    dense = StrandNet(new_ptr, new_ids, net.closed, local(net.over), local(net.under), straight)
    return dense, Virtual(P, src, w), build_runs(dense)


def _grid(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The n × n split of a triangle (a, b, c): barycentric weights ``(K, 3)`` of its points
    (i steps toward b, j toward c) and its ``(n², 3)`` triangles (as oriented as a, b, c)."""
    pts = [(i, j) for i in range(n + 1) for j in range(n + 1 - i)]
    at = {p: k for k, p in enumerate(pts)}
    tris = []
    for i in range(n):
        for j in range(n - i):
            tris.append((at[i, j], at[i + 1, j], at[i, j + 1]))
            if i + j < n - 1:
                tris.append((at[i + 1, j], at[i + 1, j + 1], at[i, j + 1]))
    w = np.array([((n - i - j) / n, i / n, j / n) for i, j in pts])
    return w, np.array(tris, np.int64)


def longest_edges(tri: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(T,) the longest edge (radians) of each triangle ``tri (T, 3)`` of unit vectors ``p``."""
    if not len(tri):
        return np.zeros(0)
    return np.max([arc(p[tri[:, i]], p[tri[:, (i + 1) % 3]]) for i in range(3)], axis=0)


def face_divisions(tri: np.ndarray, face_of_tri: np.ndarray, p: np.ndarray, max_arc: float):
    """(G,) the n of each face's n × n split for ``max_arc``: its longest triangle edge over
    the arc, rounded up (1: not split). Kept per level by the caller: a new triangulation of
    a few faces (``faces.FaceTriangles.update``) changes their diagonals, not the need."""
    faces = int(face_of_tri.max()) + 1 if len(face_of_tri) else 0
    worst = np.zeros(faces)
    if len(tri):
        np.maximum.at(worst, face_of_tri, longest_edges(tri, p))
    return np.maximum(np.ceil(worst / max_arc).astype(np.int64), 1)


def dense_faces(tri: np.ndarray, face_of_tri: np.ndarray, n_points: int, n_face: np.ndarray):
    """The face triangles ``tri (T, 3)`` (ids of ``n_points`` face vertices) with each face
    split ``n_face`` × ``n_face`` (``face_divisions``), the same n for all the face's
    triangles: ``(tri (T', 3), Virtual over the face vertices, face (V,) of each virtual
    vertex)``. A shared edge of two triangles of one face is divided at the same weights of the
    same two corners, so its new vertices coincide and nothing cracks."""
    F = n_points
    n = n_face[face_of_tri] if len(tri) else np.zeros(0, np.int64)
    if (n == 1).all():
        return tri, Virtual(F, np.zeros((0, 3), np.int64), np.zeros((0, 3))), np.zeros(0, np.int64)
    out, src, w, vface = [tri[n == 1]], [], [], []
    base = F
    for m in np.unique(n[n > 1]):
        rows = np.flatnonzero(n == m)
        gw, gt = _grid(int(m))
        k = len(gw)
        src.append(np.repeat(tri[rows], k, axis=0))
        w.append(np.tile(gw, (len(rows), 1)))
        vface.append(np.repeat(face_of_tri[rows], k))
        first = base + k * np.arange(len(rows))
        out.append((first[:, None, None] + gt[None]).reshape(-1, 3))
        base += k * len(rows)
    virtual = Virtual(F, np.concatenate(src), np.concatenate(w))
    return np.concatenate(out), virtual, np.concatenate(vface)


__all__ = [
    "FACE_SAG_PX",
    "LEVELS",
    "STROKE_SAG_PX",
    "Virtual",
    "arc",
    "chord_arc",
    "dense_faces",
    "dense_strands",
    "face_divisions",
    "face_level",
    "follow_arcs",
    "level",
    "longest_edges",
    "stroke_level",
]
