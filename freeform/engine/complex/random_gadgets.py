"""Gadgets placed at random in any complex with a drawing (``--gadgets S,B``).

Both gadgets of the paper (§5) live in a quadrilateral made of two triangles that share an edge,
as in the gadget grid (engine/generators.grid_gadgets): a *square* gadget is a new vertex inside
the quad joined to its four corners (degree 4: the gadget); a *bowtie* is two new vertices a, b
on one diagonal c–e of the quad, at a third and two thirds of it, each joined to the two other
corners d, f (the edge ab is the gadget). So placing gadgets means choosing disjoint quads:
a random greedy matching of triangles across interior edges, each matched quad becoming a square
gadget with chance S, a bowtie with chance B, or staying two triangles. Gadgets never share a
face (engine/gadgets.gadget_layout's rule), because matched quads are disjoint.

Only convex quads with no corner sharper than MIN_CORNER_DEG or blunter than its supplement are
used, so the new vertices lie inside them, the drawing stays a valid triangulation, and the
gadgets' fillers rarely fall back to bent strands. Faces already in a gadget, and faces at the
``avoid`` vertices (centrepieces, whose degree must not change), are left alone.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.triangulation import Complex, Gadgets, make_complex
from freeform.engine.errors import ParameterError
from freeform.engine.geometry import cross2
from freeform.engine.records import frozen


def parse_gadget_probs(text: str) -> tuple[float, float]:
    """'S,B' → (square, bowtie) chances, each in [0, 1] with S + B <= 1.

    >>> parse_gadget_probs("0.2,0.1")
    (0.2, 0.1)
    """
    try:
        s, b = (float(x) for x in text.split(","))
    except ValueError:
        raise ParameterError(
            f"--gadgets: expected two chances SQUARE,BOWTIE such as 0.2,0.1 (got {text!r})"
        ) from None
    check_probs(s, b)
    return s, b


def check_probs(s: float, b: float) -> None:
    if not (np.isfinite(s) and np.isfinite(b)) or s < 0 or b < 0 or s + b > 1:
        raise ParameterError(
            f"--gadgets {s:g},{b:g}: the chances must be non-negative and add up to at most 1"
        )


def place_gadgets(cx: Complex, square: float, bowtie: float, seed: int = 1, avoid=None) -> Complex:
    """``cx`` with square and bowtie gadgets in random disjoint convex quads (see module)."""
    check_probs(square, bowtie)
    if square == 0 and bowtie == 0:
        return cx
    if cx.vertices is None or cx.torus:
        raise ParameterError("--gadgets needs a planar complex with vertex coordinates")
    busy = _busy_faces(cx, avoid)
    f1, f2, quads = _candidate_quads(cx)
    rng = np.random.default_rng(seed)
    perm = rng.permutation(len(f1))
    draw = rng.random(len(f1))
    flip = rng.random(len(f1)) < 0.5
    xy = cx.vertices
    nv = cx.n_vertices
    drop, new_faces, new_xy, squares, bowties = [], [], [], [], []
    n = nv
    for t in perm:
        if busy[f1[t]] or busy[f2[t]]:
            continue
        busy[f1[t]] = busy[f2[t]] = True
        if draw[t] >= square + bowtie:
            continue
        drop += [f1[t], f2[t]]
        quad = quads[t].tolist()  # counter-clockwise around the quad
        if draw[t] < square:
            a = n
            n += 1
            new_xy.append(xy[quad].mean(axis=0))
            new_faces += [[a, quad[i], quad[(i + 1) % 4]] for i in range(4)]
            squares.append(a)
        else:
            c, d, e, f = quad if flip[t] else quad[1:] + quad[:1]  # the diagonal c–e
            a, b = n, n + 1
            n += 2
            new_xy += [xy[c] + (xy[e] - xy[c]) / 3, xy[c] + 2 * (xy[e] - xy[c]) / 3]
            new_faces += [[a, c, d], [a, d, b], [b, d, e], [b, e, f], [a, b, f], [a, f, c]]
            bowties.append([a, b])
    if not drop:
        return cx
    keep_faces = np.ones(len(cx.faces), bool)
    keep_faces[drop] = False
    f_all = np.concatenate([cx.topology.faces[keep_faces], np.asarray(new_faces, np.int64)])
    v_all = np.concatenate([xy, np.asarray(new_xy)])
    old = cx.gadgets
    gad = Gadgets(
        square=frozen(np.concatenate([old.square, np.asarray(squares, np.int64)])),
        bowtie=frozen(np.concatenate([old.bowtie, np.asarray(bowties, np.int64).reshape(-1, 2)])),
    )
    keep = None
    if cx.keep is not None:
        keep = np.concatenate([cx.keep, np.ones(n - nv, bool)])
    src = f"{cx.source} + gadgets({square:g},{bowtie:g}, seed={seed})"
    return make_complex(f_all, v_all, keep=keep, gadgets=gad, source=src)


def _busy_faces(cx: Complex, avoid) -> np.ndarray:
    """(F,) bool: faces a new gadget may not use (an existing gadget's; those around the
    vertices ``avoid``)."""
    faces = cx.topology.faces
    busy = np.zeros(len(faces), bool)
    if cx.layout is not None:
        busy |= cx.layout.face_gadget >= 0
    if avoid is not None and len(avoid):
        mark = np.zeros(cx.n_vertices, bool)
        mark[np.asarray(avoid, np.int64)] = True
        busy |= mark[faces].any(axis=1)
    return busy


def _candidate_quads(cx: Complex):
    """The quads two faces make across an interior edge, where :func:`_good_quads` allows a
    gadget: their faces (f1, f2) and corners (n, 4) counter-clockwise (p, s, q, r: the edge
    p→q of f1, r opposite it in f1, s in f2)."""
    faces = cx.topology.faces
    nf, nv = len(faces), cx.n_vertices
    # each directed corner edge (v -> next) with its face; interior edges appear both ways
    v0 = faces.ravel()
    v1 = np.roll(faces, -1, axis=1).ravel()
    opp = np.roll(faces, -2, axis=1).ravel()
    face_of = np.repeat(np.arange(nf), 3)
    key = v0 * nv + v1
    order = np.argsort(key)
    rev = np.searchsorted(key[order], v1 * nv + v0)
    rev = np.minimum(rev, len(key) - 1)
    twin = np.where(key[order][rev] == v1 * nv + v0, order[rev], -1)
    # one entry per interior edge: corner k (edge p->q in face f, opposite r) and its twin
    k = np.flatnonzero((twin >= 0) & (v0 < v1))
    p, q, r, s = v0[k], v1[k], opp[k], opp[twin[k]]
    xy = cx.vertices
    convex = _good_quads(xy[p], xy[s], xy[q], xy[r])
    k, p, q, r, s = (a[convex] for a in (k, p, q, r, s))
    return face_of[k], face_of[twin[k]], np.stack([p, s, q, r], axis=1)


#: Quads used for gadgets have every corner angle within [this, 180° − this]. Squat quads give
#: gadgets whose fillers fall back to bent strands (``broken_fillers``); measured on three
#: 1,000-point Delaunay complexes: 25 such fillers for 1,478 gadgets with any convex quad,
#: 10 for 1,138 at 45°, 2 for 842 at 60°.
MIN_CORNER_DEG = 60.0


def _good_quads(a, b, c, d) -> np.ndarray:
    """(n,) bool: the quads a, b, c, d (counter-clockwise) are convex with every corner angle
    in [MIN_CORNER_DEG, 180° − MIN_CORNER_DEG]."""
    quad = np.stack([a, b, c, d], axis=1)
    e = np.roll(quad, -1, axis=1) - quad  # edge leaving each corner
    back = -np.roll(e, 1, axis=1)  # edge arriving, reversed
    turn = cross2(back, e)  # > 0 where the quad turns left (convex corner)
    ang = np.degrees(np.arctan2(-turn, (e * back).sum(axis=2)) % (2 * np.pi))
    lo, hi = MIN_CORNER_DEG, 180.0 - MIN_CORNER_DEG
    return ((ang >= lo) & (ang <= hi)).all(axis=1)
