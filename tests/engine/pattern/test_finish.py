"""A clean silhouette for ``--finish rosettes``: no rosette hanging on by a corner,
no island.

The invariant, checked on the strand net's faces with an adjacency built here from the faces'
own edges (two faces touch when they share an edge, a pair of point ids): call two kept
rosettes *touching* when a face of one shares an edge with a face of the other, or both share
an edge with one kept face that belongs to no rosette (a filler face). Then

- every kept rosette touches at least two other kept rosettes;
- the kept faces are one piece (connected through shared edges);
- the kept faces are a subset of the whole rosettes' region (the rule only removes).

The control: before the rule (all whole rosettes) some of these designs do have a rosette that
touches fewer than two, which is what the rule removes.
"""

from __future__ import annotations

from collections import defaultdict

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish.rosettes import (
    clean_silhouette,
    face_rosette,
    pare_to_rosettes,
    whole_rosette_faces,
)

SEEDS = [(120, 2), (120, 3), (150, 7), (90, 11), (200, 13)]


@pytest.fixture(scope="module", params=SEEDS, ids=[f"{n}-{s}" for n, s in SEEDS])
def design(request):
    n, seed = request.param
    return build_design(delaunay(n, seed, "blue"))


def _face_pairs(st) -> np.ndarray:
    """(E, 2) faces sharing an edge (by the faces' own cycles of point ids)."""
    by_edge = defaultdict(list)
    for g in range(st.n_faces):
        cyc = st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]
        for u, v in zip(cyc, np.roll(cyc, -1), strict=True):
            by_edge[(min(u, v), max(u, v))].append(g)
    return np.array([(fs[0], fs[1]) for fs in by_edge.values() if len(fs) == 2], np.int64)


def _touch_counts(structure, face_keep, rosettes) -> dict[int, int]:
    """For each rosette in ``rosettes``: how many others of them it touches (module doc)."""
    st = structure.strands
    pairs = _face_pairs(st)
    ros = face_rosette(structure)
    mine = np.isin(ros, rosettes) & face_keep
    owner = np.where(mine, ros, -1)
    filler = face_keep & (ros < 0)
    touch = defaultdict(set)
    by_filler = defaultdict(set)
    for f, g in pairs:
        a, b = owner[f], owner[g]
        if a >= 0 and b >= 0 and a != b:
            touch[a].add(b)
            touch[b].add(a)
        if a >= 0 and filler[g]:
            by_filler[g].add(a)
        if b >= 0 and filler[f]:
            by_filler[f].add(b)
    for rs in by_filler.values():
        for a in rs:
            touch[a] |= rs - {a}
    return {int(r): len(touch[r]) for r in rosettes}


def test_every_kept_rosette_touches_two_others(design) -> None:
    p = pare_to_rosettes(design.structure)
    counts = _touch_counts(design.structure, p.face_keep, p.rosettes)
    assert len(p.rosettes) > 10
    assert min(counts.values()) >= 2, {r: c for r, c in counts.items() if c < 2}


def test_the_kept_faces_are_one_piece(design) -> None:
    st = design.structure.strands
    p = pare_to_rosettes(design.structure)
    pairs = _face_pairs(st)
    keep = p.face_keep
    ok = keep[pairs[:, 0]] & keep[pairs[:, 1]]
    g = coo_matrix((np.ones(int(ok.sum())), tuple(pairs[ok].T)), shape=(st.n_faces,) * 2)
    _, label = connected_components(g, directed=False)
    assert len(np.unique(label[keep])) == 1


def test_the_rule_only_removes(design) -> None:
    s = design.structure
    whole, rosettes = whole_rosette_faces(s)
    p = pare_to_rosettes(s)
    assert set(p.rosettes.tolist()) <= set(rosettes.tolist())
    ros = face_rosette(s)
    kept_rosette_faces = p.face_keep & (ros >= 0) & np.isin(ros, rosettes)
    assert not (kept_rosette_faces & ~whole).any()


def test_the_control_whole_rosettes_alone_hang_on() -> None:
    """Without the rule (every whole rosette, its region by the same paring), some design
    here has a rosette that touches fewer than two others."""
    from freeform.engine.pattern.finish import rosettes as finish

    low = 0
    for n, seed in SEEDS[:3]:
        s = build_design(delaunay(n, seed, "blue")).structure
        whole, rosettes = whole_rosette_faces(s)
        st = s.strands
        nxt, nxt_id, _ = finish._segments(st)
        has = nxt >= 0
        left = finish._face_of_half_edges(st, np.where(has, st.ids, -1), nxt_id)
        right = finish._face_of_half_edges(st, nxt_id, np.where(has, st.ids, -1))
        G = st.n_faces
        lf, rf = np.where(left >= 0, left, G), np.where(right >= 0, right, G)
        face_keep = finish._region(whole, has, lf, rf, G)
        low += sum(c < 2 for c in _touch_counts(s, face_keep, rosettes).values())
    assert low > 0


def test_clean_silhouette_on_a_hand_made_graph() -> None:
    """A triangle strip of four rosettes (0-1-2, 1-2-3), a bead 4 on rosette 3, a pair 5-6
    apart: the strip stays, the bead and the pair go."""
    rosettes = np.array([10, 11, 12, 13, 14, 15, 16])
    pairs = [(10, 11), (10, 12), (11, 12), (11, 13), (12, 13), (13, 14), (15, 16)]
    contacts = np.array([p for p in pairs for _ in range(2)])  # two contacts a tangency
    keep = clean_silhouette(rosettes, contacts)
    assert keep.tolist() == [True, True, True, True, False, False, False]
    # a square of four (a quadrilateral filler) stays whole
    sq = clean_silhouette(rosettes[:4], np.array([(10, 11), (11, 12), (12, 13), (13, 10)]))
    assert sq.all()
