"""Edits of a design by hand: the edited state as a frozen record, and the
pure operations on it that the viewer's editor (``viewer/edit/editor.py``) turns input into.

An :class:`Edited` record holds what the artist controls: the points (the complex's own drawing),
its faces (the edited complex's, or None: the Delaunay triangulation of the points), the keep mask,
the square and bowtie gadget marks and the per-rosette tuning
(:mod:`freeform.engine.pattern.tuning`). Every operation returns a new record; :func:`to_complex`
validates it (``make_complex``: orientation, gadget placement, ...) and is what a refused edit fails
in. :class:`History` is a stack of records: undo and redo move along it.

Faces. A complex whose faces are the Delaunay triangulation of its points (the generators',
``--complex points``) is edited in *Delaunay mode* (``faces`` None): every edit triangulates the
points afresh, so a dragged point flips edges as it goes. A hand-made complex keeps its
combinatorics wherever an edit does not reach:

- moving a point keeps the faces while every face stays counter-clockwise (a move that folds
  one falls back to the Delaunay triangulation of the points);
- a point added inside the complex is inserted locally (Bowyer–Watson: the faces around it
  whose circumcircles contain it are replaced by a fan to the new point, so a Delaunay
  complex stays Delaunay); a point outside it triangulates everything afresh (Delaunay);
- deleting an interior point re-triangulates the polygon of its neighbours (ear clipping,
  fattest ear first); deleting a boundary point drops its faces.

Deleting a point renumbers the vertices after it; marks and tuning follow their vertices (a
mark on the deleted point goes with it).

Symmetry. A record of a symmetric complex (``--symmetry cN|dN``, engine/complex/symmetry.py)
keeps its group: every edit is made to the whole orbit. A point added is added in every copy
(moved onto a mirror when it is nearer than SNAP spacings to its own reflection, refused at the
centre), a point moved moves all its copies (a point on a mirror stays on it), a point deleted
goes in every copy, and marks, the keep mask and tuning follow the orbit. Faces are always the
record's own (never re-triangulated as Delaunay, which would split the group's ties anyhow); the
copies are edited one after another, and the result must be invariant again, its ties resolved
alike (:func:`~freeform.engine.complex.symmetry.symmetric_faces`), or the edit is refused.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from scipy.spatial import Delaunay, QhullError

from freeform.engine.complex.symmetry import (
    Symmetry,
    counter_clockwise,
    from_frame,
    invariant,
    make_symmetry,
    symmetric_faces,
    to_frame,
)
from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import FreeformError
from freeform.engine.geometry import area2
from freeform.engine.pattern.tuning import Tuning, check_entry, make_tuning, with_entry
from freeform.engine.records import frozen

#: a point closer than this fraction of the median edge length to another is "on top of it"
MIN_GAP = 0.05
#: undo steps kept (at least 100 edits can be undone)
HISTORY_LIMIT = 200
#: a symmetric record: a point nearer its own reflection than this many spacings is put on
#: the mirror, and one nearer the centre than half of it is refused
SNAP = 0.5


class EditError(FreeformError):
    """An edit that cannot be made (names the point, edge or vertex); the record is unchanged."""


@dataclass(frozen=True, eq=False)
class Edited:
    """The hand-edited design.

    points : (n, 2) float64         the complex's drawing (world units)
    faces  : (F, 3) int64 or None   the edited complex's faces, or None: Delaunay of ``points``
    keep   : (n,) bool or None      the artist's keep mask (None: every circle may be kept)
    square : (s,) int64             vertices marked with a square gadget
    bowtie : (b, 2) int64           edges marked with a bowtie gadget
    tuning : Tuning or None         per-rosette τ, α, colour
    symmetry : Symmetry or None     the rosette group every edit keeps (module docstring)
    """

    points: np.ndarray
    faces: np.ndarray | None = None
    keep: np.ndarray | None = None
    square: np.ndarray = field(default_factory=lambda: frozen(np.zeros(0, np.int64)))
    bowtie: np.ndarray = field(default_factory=lambda: frozen(np.zeros((0, 2), np.int64)))
    tuning: Tuning | None = None
    symmetry: Symmetry | None = None

    @property
    def n(self) -> int:
        return len(self.points)

    def __eq__(self, other) -> bool:
        """Same points, faces (or both Delaunay), keep mask, marks and tuning."""
        if not isinstance(other, Edited):
            return NotImplemented

        def same(a, b):
            return (a is None and b is None) or (
                a is not None and b is not None and np.array_equal(a, b)
            )

        return (
            np.array_equal(self.points, other.points)
            and same(self.faces, other.faces)
            and same(self.keep, other.keep)
            and np.array_equal(np.sort(self.square), np.sort(other.square))
            and np.array_equal(_edge_set(self.bowtie), _edge_set(other.bowtie))
            and (self.tuning or None) == (other.tuning or None)
        )

    __hash__ = None  # type: ignore[assignment]


def _edge_set(e: np.ndarray) -> np.ndarray:
    e = np.sort(np.asarray(e, np.int64).reshape(-1, 2), axis=1)
    return e[np.lexsort((e[:, 1], e[:, 0]))]


def from_complex(cx: Complex, coords: np.ndarray | None = None) -> Edited:
    """The record of a complex (its drawing, or ``coords`` (V, 2) where it has none)."""
    if cx.torus:
        raise EditError("a torus cannot be edited by hand (its drawing is periodic)")
    pts = cx.vertices if cx.vertices is not None else coords
    if pts is None:
        raise EditError("this complex has no coordinates to edit")
    pts = frozen(pts, np.float64)
    own = cx.symmetry is not None or not is_delaunay(pts, cx.faces)
    return Edited(
        points=pts,
        faces=frozen(cx.faces, np.int64) if own else None,
        keep=None if cx.keep is None else frozen(cx.keep, bool),
        square=frozen(cx.gadgets.square, np.int64),
        bowtie=frozen(cx.gadgets.bowtie, np.int64),
        tuning=cx.tuning,
        symmetry=cx.symmetry,
    )


def is_delaunay(points: np.ndarray, faces: np.ndarray) -> bool:
    """Whether ``faces`` are the Delaunay triangulation of ``points`` (as sets of triangles;
    co-circular points may be split either way, and then count as not Delaunay)."""
    try:
        d = Delaunay(points).simplices
    except (QhullError, ValueError):
        return False
    if len(d) != len(faces):
        return False
    a = np.sort(np.asarray(faces, np.int64), axis=1)
    b = np.sort(d.astype(np.int64), axis=1)
    a, b = a[np.lexsort(a.T[::-1])], b[np.lexsort(b.T[::-1])]
    return bool(np.array_equal(a, b))


def triangulate(e: Edited) -> np.ndarray:
    """(F, 3) the record's faces: its own, or the Delaunay triangulation of its points."""
    if e.faces is not None:
        return e.faces
    if e.n < 3:
        raise EditError(f"{e.n} points cannot be triangulated (3 at least)")
    try:
        return np.asarray(Delaunay(e.points).simplices, np.int64)
    except (QhullError, ValueError):
        raise EditError("the points cannot be triangulated (all on one line?)") from None


def to_complex(e: Edited, source: str = "") -> Complex:
    """The validated complex of a record (raises :class:`ComplexError` or :class:`EditError`
    naming what is wrong)."""
    gad = Gadgets(square=frozen(e.square, np.int64), bowtie=frozen(e.bowtie, np.int64))
    cx = make_complex(triangulate(e), e.points, keep=e.keep, gadgets=gad, source=source)
    if e.tuning is not None:
        bad = [int(v) for v in e.tuning.vertex if cx.topology.boundary[v]]
        if bad:
            raise EditError(f"vertex {bad[0]} is on the boundary: it has no rosette to tune")
        cx = replace(cx, tuning=e.tuning)
    if e.symmetry is not None:
        cx = replace(cx, symmetry=e.symmetry)
    return cx


# ----------------------------------------------------------------------------- operations


def spacing(e: Edited) -> float:
    """The median edge length of the record's triangulation (1 for fewer than 3 points)."""
    if e.n < 3:
        return 1.0
    try:
        f = triangulate(e)
    except EditError:
        return 1.0
    z = e.points[f]
    d = np.linalg.norm(z - np.roll(z, 1, axis=1), axis=2)
    return float(np.median(d)) if d.size else 1.0


def _check_gap(e: Edited, xy, skip: int = -1, gap: float | None = None) -> None:
    if e.n == 0:
        return
    d = np.linalg.norm(e.points - np.asarray(xy, np.float64), axis=1)
    if skip >= 0:
        d[skip] = np.inf
    v = int(np.argmin(d))
    if d[v] < MIN_GAP * (spacing(e) if gap is None else gap):
        raise EditError(f"({xy[0]:.4g}, {xy[1]:.4g}) is on top of point {v}")


def _check_vertex(e: Edited, v: int) -> int:
    v = int(v)
    if not 0 <= v < e.n:
        raise EditError(f"no point {v} (there are {e.n})")
    return v


def add_point(e: Edited, xy, gap: float | None = None) -> Edited:
    """A new point at ``xy`` (the last vertex; a symmetric record: a point in every copy, the
    last vertices); the faces become Delaunay. ``gap``: the spacing the "on top of another
    point" check uses (default :func:`spacing`)."""
    if e.symmetry is None:
        return _add_one(e, xy, gap)
    out = replace(e, symmetry=None)
    for q in _copies(e, xy):
        out = _add_one(out, q, gap)
    return _symmetric_again(out, e.symmetry, "added")


def _add_one(e: Edited, xy, gap: float | None = None) -> Edited:
    xy = np.asarray(xy, np.float64).reshape(2)
    if not np.isfinite(xy).all():
        raise EditError("a point needs finite coordinates")
    _check_gap(e, xy, gap=gap)
    keep = None if e.keep is None else frozen(np.append(e.keep, True))
    pts = np.vstack([e.points, xy])
    faces = None if e.faces is None else _insert(pts, e.faces, e.n)
    return replace(e, points=frozen(pts), faces=faces, keep=keep)


def move_point(e: Edited, v: int, xy, gap: float | None = None) -> Edited:
    """Point ``v`` moved to ``xy`` (a symmetric record: every copy to its copy of ``xy``);
    the faces stay while none folds over (``gap``: as for :func:`add_point`; a drag passes
    the spacing at its start)."""
    if e.symmetry is None:
        return _move_one(e, v, xy, gap)
    v = _check_vertex(e, v)
    sym = e.symmetry
    xy = _onto_own_mirrors(e, v, np.asarray(xy, np.float64).reshape(2))
    w = to_frame(complex(xy[0], xy[1]), sym.centre, sym.axis)
    out, done = replace(e, symmetry=None), set()
    for g in range(sym.group.size):
        u = int(sym.perms[g, v])
        if u not in done:
            done.add(u)
            z = from_frame(sym.group.act(g, w), sym.centre, sym.axis)
            out = _move_one(out, u, (z.real, z.imag), gap)
    return _symmetric_again(out, sym, "moved")


def _move_one(e: Edited, v: int, xy, gap: float | None = None) -> Edited:
    v = _check_vertex(e, v)
    xy = np.asarray(xy, np.float64).reshape(2)
    if not np.isfinite(xy).all():
        raise EditError("a point needs finite coordinates")
    _check_gap(e, xy, skip=v, gap=gap)
    pts = np.array(e.points)
    pts[v] = xy
    faces = e.faces
    if faces is not None:
        area = area2(pts[faces])
        if not ((area > 0).all() or (area < 0).all()):
            faces = None  # a face folded over: triangulate afresh
    return replace(e, points=frozen(pts), faces=faces)


def delete_point(e: Edited, v: int) -> Edited:
    """Point ``v`` removed (a symmetric record: every copy); later vertices move down, marks
    and tuning follow."""
    if e.symmetry is None:
        return _delete_one(e, v)
    orbit = _orbit(e, v)
    if (orbit == e.symmetry.centre_vertex).any():
        raise EditError(f"point {v} is the centre of {e.symmetry.group}: it cannot be removed")
    if e.n - len(orbit) < 3:
        raise EditError("a design needs at least 3 points")
    return _symmetric_again(_delete_orbit(e, v, orbit), e.symmetry, "removed")


def _delete_orbit(e: Edited, v: int, orbit: np.ndarray) -> Edited:
    """The orbit of v removed: v's hole re-triangulated (as :func:`delete_point` does) and
    that triangulation copied into every copy's hole, so the copies agree exactly."""
    sym = e.symmetry
    faces = np.asarray(triangulate(e), np.int64)
    local = _remove(e.points, faces, v)
    if local is None:
        raise EditError(f"point {v} cannot be removed in every copy (its hole is not simple)")
    n = e.n
    old_keys = set((np.sort(faces, axis=1) @ [n * n, n, 1]).tolist())
    hole = local[[k not in old_keys for k in (np.sort(local, axis=1) @ [n * n, n, 1]).tolist()]]
    if np.isin(hole, orbit).any():
        raise EditError(
            f"point {v} is a neighbour of its own copy: their holes overlap; move it away from "
            "the mirror (or the centre) first"
        )
    stab = sym.perms[sym.perms[:, v] == v]
    if len(hole) and not invariant(hole, stab).all():
        raise EditError(
            f"point {v} lies on a mirror of {sym.group}: its hole cannot be filled alike on "
            "both sides; move it off the mirror first"
        )
    rest = faces[~np.isin(faces, orbit).any(axis=1)]
    copies = np.concatenate([p[hole] for p in sym.perms]) if len(hole) else hole
    if len(copies):
        _, first = np.unique(np.sort(copies, axis=1), axis=0, return_index=True)
        copies = copies[np.sort(first)]
    return _drop_vertices(e, orbit, np.concatenate([rest, copies]))


def _drop_vertices(e: Edited, drop: np.ndarray, faces: np.ndarray) -> Edited:
    """The record without vertices ``drop`` (faces (F, 3) in the old numbering, none at
    them); later vertices move down, marks and tuning follow."""
    gone = np.zeros(e.n, bool)
    gone[drop] = True
    new = np.cumsum(~gone) - 1
    new[gone] = -1
    sq = new[e.square]
    bt = new[e.bowtie] if len(e.bowtie) else e.bowtie
    if len(bt):
        bt = bt[(bt >= 0).all(axis=1)]
    tuning = None
    if e.tuning is not None:
        tuning = make_tuning(
            {int(new[w]): ent for w, ent in e.tuning.entries().items() if new[w] >= 0}
        )
    return replace(
        e,
        points=frozen(e.points[~gone]),
        faces=frozen(new[counter_clockwise(e.points, faces)], np.int64),
        keep=None if e.keep is None else frozen(np.asarray(e.keep)[~gone]),
        square=frozen(sq[sq >= 0], np.int64),
        bowtie=frozen(np.asarray(bt, np.int64).reshape(-1, 2)),
        tuning=tuning,
    )


def _delete_one(e: Edited, v: int) -> Edited:
    v = _check_vertex(e, v)
    if e.n <= 3:
        raise EditError("a design needs at least 3 points")
    new = np.arange(e.n) - (np.arange(e.n) > v)
    new[v] = -1
    sq = new[e.square]
    bt = new[e.bowtie] if len(e.bowtie) else e.bowtie
    if len(bt):
        bt = bt[(bt >= 0).all(axis=1)]
    faces = None
    if e.faces is not None:
        local = _remove(e.points, e.faces, v)
        if local is not None:
            faces = frozen(new[local], np.int64)
            try:  # a boundary point's faces dropped may pinch the disk: then Delaunay
                make_complex(faces, np.delete(e.points, v, axis=0))
            except FreeformError:
                faces = None
    tuning = None
    if e.tuning is not None:
        tuning = make_tuning(
            {int(new[w]): ent for w, ent in e.tuning.entries().items() if new[w] >= 0}
        )
    return replace(
        e,
        points=frozen(np.delete(e.points, v, axis=0)),
        faces=faces,
        keep=None if e.keep is None else frozen(np.delete(e.keep, v)),
        square=frozen(sq[sq >= 0], np.int64),
        bowtie=frozen(np.asarray(bt, np.int64).reshape(-1, 2)),
        tuning=tuning,
    )


def _ccw(pts: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Faces turned counter-clockwise, and their signed doubled areas."""
    area = area2(pts[faces])
    f = np.where((area < 0)[:, None], faces[:, [0, 2, 1]], faces)
    return f


def _insert(pts: np.ndarray, faces: np.ndarray, p: int) -> np.ndarray | None:
    """Faces with point ``p`` (the last of ``pts``) inserted by Bowyer–Watson, or None where
    it lies outside every face (the caller triangulates afresh)."""
    f = _ccw(pts, np.asarray(faces, np.int64))
    q = pts[p]
    z = pts[f]
    # inside (or on) a face: all three edge cross products non-negative
    e0, e1 = z, np.roll(z, -1, axis=1)
    side = (e1[..., 0] - e0[..., 0]) * (q[1] - e0[..., 1]) - (e1[..., 1] - e0[..., 1]) * (
        q[0] - e0[..., 0]
    )
    inside = np.flatnonzero((side >= 0).all(axis=1))
    if not len(inside):
        return None
    # the incircle determinant (positive: q inside the circumcircle of a ccw face)
    d = z - q
    m = np.concatenate([d, (d**2).sum(axis=2, keepdims=True)], axis=2)
    incircle = np.linalg.det(m) > 0
    # the cavity: faces reached from the containing one through shared edges, q in their
    # circumcircles
    half = {}
    for i, (a, b, c) in enumerate(f.tolist()):
        half[(a, b)] = half[(b, c)] = half[(c, a)] = i
    cavity, todo = {int(inside[0])}, [int(inside[0])]
    while todo:
        i = todo.pop()
        a, b, c = f[i].tolist()
        for x, y in ((a, b), (b, c), (c, a)):
            j = half.get((y, x))
            if j is not None and j not in cavity and incircle[j]:
                cavity.add(j)
                todo.append(j)
    rim = []
    for i in cavity:
        a, b, c = f[i].tolist()
        for x, y in ((a, b), (b, c), (c, a)):
            if half.get((y, x)) not in cavity:
                rim.append((x, y, p))
    new = np.array(rim, np.int64)
    if (area2(pts[new]) <= 0).any():
        return None  # the cavity is not star-shaped from q (a non-Delaunay complex)
    keep = np.ones(len(f), bool)
    keep[list(cavity)] = False
    return frozen(np.vstack([f[keep], new]))


def _remove(pts: np.ndarray, faces: np.ndarray, v: int) -> np.ndarray | None:
    """Faces without vertex ``v`` (old numbering): an interior vertex's hole ear-clipped, a
    boundary vertex's faces dropped; None where that fails (the caller triangulates afresh)."""
    f = _ccw(pts, np.asarray(faces, np.int64))
    at = (f == v).any(axis=1)
    rest = f[~at]
    nxt = {}
    for a, b, c in f[at].tolist():
        # rotate to (v, x, y): the link edge x → y runs counter-clockwise round v
        x, y = (b, c) if a == v else (c, a) if b == v else (a, b)
        nxt[x] = y
    if set(nxt) != set(nxt.values()):
        return frozen(rest) if len(rest) else None  # boundary: the hole opens to the outside
    ring, x = [], next(iter(nxt))
    for _ in range(len(nxt)):
        ring.append(x)
        x = nxt[x]
    if x != ring[0] or len(ring) != len(nxt):
        return None
    tris = []
    while len(ring) > 3:
        best, score = -1, -np.inf
        k = len(ring)
        for i in range(k):
            a, b, c = ring[i - 1], ring[i], ring[(i + 1) % k]
            tri = np.array([a, b, c])
            if area2(pts[tri]) <= 0:
                continue
            others = [w for w in ring if w not in (a, b, c)]
            if others:
                tq = pts[tri]
                o = pts[others]
                s = [
                    (tq[(j + 1) % 3, 0] - tq[j, 0]) * (o[:, 1] - tq[j, 1])
                    - (tq[(j + 1) % 3, 1] - tq[j, 1]) * (o[:, 0] - tq[j, 0])
                    for j in range(3)
                ]
                if ((s[0] >= 0) & (s[1] >= 0) & (s[2] >= 0)).any():
                    continue  # another ring point inside: not an ear
            sides = np.linalg.norm(pts[tri] - pts[np.roll(tri, 1)], axis=1)
            fat = area2(pts[tri]) / max(float((sides**2).sum()), 1e-300)
            if fat > score:
                best, score = i, fat
        if best < 0:
            return None
        k = len(ring)
        tris.append((ring[best - 1], ring[best], ring[(best + 1) % k]))
        ring.pop(best)
    tris.append(tuple(ring))
    return frozen(np.vstack([rest, np.array(tris, np.int64)]))


def set_kept(e: Edited, v: int, kept: bool) -> Edited:
    """Keep (True) or drop (False) the rosette of circle ``v`` (the keep mask; a symmetric
    record: its whole orbit)."""
    v = _check_vertex(e, v)
    keep = np.ones(e.n, bool) if e.keep is None else np.array(e.keep)
    keep[_orbit(e, v)] = bool(kept)
    return replace(e, keep=frozen(keep))


def toggle_square(e: Edited, v: int) -> Edited:
    """Mark a square gadget at vertex ``v``, or remove its mark (a symmetric record: at every
    copy)."""
    v = _check_vertex(e, v)
    sq, orbit = e.square, _orbit(e, v)
    sq = sq[~np.isin(sq, orbit)] if (sq == v).any() else np.append(sq, orbit)
    return replace(e, square=frozen(sq, np.int64))


def toggle_bowtie(e: Edited, a: int, b: int) -> Edited:
    """Mark a bowtie gadget at edge (a, b), or remove its mark (a symmetric record: at every
    copy of the edge)."""
    a, b = _check_vertex(e, a), _check_vertex(e, b)
    bt = np.asarray(e.bowtie, np.int64).reshape(-1, 2)
    hit = ((bt[:, 0] == a) & (bt[:, 1] == b)) | ((bt[:, 0] == b) & (bt[:, 1] == a))
    copies = (
        [[a, b]]
        if e.symmetry is None
        else np.unique(np.sort(e.symmetry.perms[:, [a, b]], axis=1), axis=0)
    )
    for x, y in copies:
        same = ((bt[:, 0] == x) & (bt[:, 1] == y)) | ((bt[:, 0] == y) & (bt[:, 1] == x))
        if hit.any():
            bt = bt[~same]
        elif not same.any():
            bt = np.vstack([bt, [x, y]])
    return replace(e, bowtie=frozen(bt, np.int64))


def tune(e: Edited, v: int, entry: dict[str, Any]) -> Edited:
    """Circle ``v``'s τ, α and colour set to ``entry`` (checked like the file's; empty:
    untuned; a symmetric record: its whole orbit)."""
    v = _check_vertex(e, v)
    try:
        entry = check_entry(v, entry, f"rosette {v}")
    except ValueError as err:
        raise EditError(str(err)) from None
    tuning = e.tuning
    for u in _orbit(e, v):
        tuning = with_entry(tuning, int(u), entry)
    return replace(e, tuning=tuning)


# ----------------------------------------------------------------------------- symmetry


def _orbit(e: Edited, v: int) -> np.ndarray:
    """(k,) int64: v and its copies, ascending (v alone without a symmetry)."""
    if e.symmetry is None:
        return np.array([v], np.int64)
    return np.unique(e.symmetry.perms[:, v])


def _copies(e: Edited, xy) -> list[np.ndarray]:
    """The copies of a point to add: on a mirror if it is that close to its reflection, one
    per distinct image; refused at the centre."""
    sym, gap = e.symmetry, SNAP * spacing(e)
    w = to_frame(complex(*np.asarray(xy, np.float64).reshape(2)), sym.centre, sym.axis)
    if abs(w) < gap / 2:
        raise EditError(f"({xy[0]:.4g}, {xy[1]:.4g}) is on the centre of {sym.group}")
    for g in range(sym.group.n, sym.group.size):  # the mirrors: put it on the nearest one
        if abs(sym.group.act(g, w) - w) < gap:
            u = np.exp(1j * np.pi * (g - sym.group.n) / sym.group.n)  # the mirror's direction
            w = (w * np.conj(u)).real * u
            break
    out: list[np.ndarray] = []
    for g in range(sym.group.size):
        z = from_frame(sym.group.act(g, w), sym.centre, sym.axis)
        q = np.array([z.real, z.imag])
        if all(np.linalg.norm(q - o) > 1e-9 * max(abs(w), 1e-300) for o in out):
            out.append(q)
    return out


def _onto_own_mirrors(e: Edited, v: int, xy: np.ndarray) -> np.ndarray:
    """A point on mirrors moved: ``xy`` projected onto the mirror through it (or the centre,
    for the centre itself)."""
    sym = e.symmetry
    fixing = [g for g in range(1, sym.group.size) if sym.perms[g, v] == v]
    if not fixing:
        return xy
    if any(g < sym.group.n for g in fixing):  # a rotation fixes it: the centre
        raise EditError(f"point {v} is the centre of {sym.group}: it cannot move")
    g = fixing[0]
    u = np.exp(1j * np.pi * (g - sym.group.n) / sym.group.n)
    w = to_frame(complex(xy[0], xy[1]), sym.centre, sym.axis)
    z = from_frame((w * np.conj(u)).real * u, sym.centre, sym.axis)
    return np.array([z.real, z.imag])


def _symmetric_again(e: Edited, sym: Symmetry, what: str) -> Edited:
    """The edited record with its group's permutation found again, its faces made invariant
    (ties resolved alike) or the edit refused."""
    pts = np.asarray(e.points)
    try:
        new = make_symmetry(pts, sym.group, sym.centre, sym.axis)
        faces = triangulate(e)
        if not invariant(faces, new.perms).all():
            pts, faces, perms = symmetric_faces(pts, faces, new)
            if len(pts) != len(e.points):
                raise FreeformError("a cell would need a new point")
            faces = counter_clockwise(pts, faces)
            new = replace(new, perms=perms)
    except FreeformError:
        raise EditError(
            f"the point cannot be {what} in every copy and keep the {sym.group} symmetry here"
        ) from None
    return replace(e, faces=frozen(faces, np.int64), symmetry=new)


def nearest_vertex(e: Edited, xy) -> tuple[int, float]:
    """(vertex, distance) of the point nearest ``xy`` (-1, inf without points)."""
    if e.n == 0:
        return -1, float("inf")
    d = np.linalg.norm(e.points - np.asarray(xy, np.float64), axis=1)
    v = int(np.argmin(d))
    return v, float(d[v])


def nearest_edge(cx: Complex, xy) -> tuple[int, int, float]:
    """(a, b, distance) of the edge of ``cx`` whose midpoint is nearest ``xy``."""
    ed = cx.topology.edges
    mid = cx.vertices[ed].mean(axis=1)
    d = np.linalg.norm(mid - np.asarray(xy, np.float64), axis=1)
    i = int(np.argmin(d))
    return int(ed[i, 0]), int(ed[i, 1]), float(d[i])


# ----------------------------------------------------------------------------- history


@dataclass(frozen=True, eq=False)
class History:
    """Records done (the last is the current one) and undone (the last is redone first)."""

    done: tuple[Edited, ...]
    undone: tuple[Edited, ...] = ()
    limit: int = HISTORY_LIMIT

    @property
    def current(self) -> Edited:
        return self.done[-1]

    def push(self, e: Edited) -> History:
        """A new current record; what was undone is forgotten."""
        done = (self.done + (e,))[-(self.limit + 1) :]
        return History(done, (), self.limit)

    def undo(self) -> History:
        if len(self.done) <= 1:
            raise EditError("nothing to undo")
        return History(self.done[:-1], self.undone + (self.done[-1],), self.limit)

    def redo(self) -> History:
        if not self.undone:
            raise EditError("nothing to redo")
        return History(self.done + (self.undone[-1],), self.undone[:-1], self.limit)


# ----------------------------------------------------------------------------- files


def complex_file_text(e: Edited, params: dict[str, Any] | None = None) -> str:
    """The complex file of a record (``{"complex": ..., "params": ...}``), with explicit faces:
    read back (:func:`read_edited`) it gives the same complex."""
    from freeform.engine.io.encode import complex_to_dict

    data: dict[str, Any] = {"complex": complex_to_dict(to_complex(e))}
    if params:
        data["params"] = params
    return json.dumps(data, separators=(",", ":"), allow_nan=False) + "\n"


def read_edited(path) -> tuple[Edited, dict[str, Any]]:
    """A record (and the params stored with it) from a complex or design file."""
    from freeform.engine.io.encode import read_file

    cx, params = read_file(path)
    return from_complex(cx), params
