"""Straight runs of strands on real engine designs (no GL): the merge loses nothing, every run is
straight, joints and cuts point at the right neighbours."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay, square_lattice
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.render.plane.runs import CLIP_SLOTS, StrandNet, bent_vertices, build_runs, split_bent
from freeform.render.scene.compose import strand_topology


@pytest.fixture(scope="module", params=["delaunay", "square"])
def structure(request):
    cx = delaunay(150, seed=4) if request.param == "delaunay" else square_lattice((5, 5))
    return build_structure(cx)


def _edges(net: StrandNet) -> set[tuple[int, int]]:
    """Undirected strand edges as point-id pairs."""
    out = set()
    for s in range(net.count):
        ids = list(net.ids[net.ptr[s] : net.ptr[s + 1]])
        nxt = ids[1:] + ids[:1] if net.closed[s] else ids[1:]
        pairs = zip(ids[: len(nxt)], nxt, strict=True)
        out |= {tuple(sorted(p)) for p in pairs}
    return out


def test_runs_cover_every_strand_edge_once(structure) -> None:
    net, runs = strand_topology(structure)
    covered = []
    for r in range(runs.count):
        s = runs.strand[r]
        ids = net.ids[net.ptr[s] : net.ptr[s + 1]]
        k0 = runs.v0[r] - net.ptr[s]
        seq = [ids[(k0 + j) % len(ids)] for j in range(runs.nseg[r] + 1)]
        assert seq[0] == runs.a[r] and seq[-1] == runs.b[r]
        covered += [tuple(sorted(p)) for p in zip(seq[:-1], seq[1:], strict=True)]
    assert len(covered) == len(set(covered)) == len(_edges(net))
    assert set(covered) == _edges(net)
    # and the merge is worth it: at most half as many instances as edges
    assert runs.count <= 0.5 * len(covered)


def test_runs_are_straight_and_turn_at_their_ends(structure) -> None:
    net, runs = strand_topology(structure)
    d = evaluate(structure, Params())
    z = d.geometry.points
    if d.geometry.broken_fillers == 0:
        assert not bent_vertices(runs, net.ids, z).any()
    runs = split_bent(net, runs, z)
    assert not bent_vertices(runs, net.ids, z).any()
    # every joint turns (else the two runs would have been one)
    has = runs.next >= 0
    u = z[runs.b[has]] - z[runs.a[has]]
    v = z[runs.next[has]] - z[runs.b[has]]
    turn = np.abs(np.angle(v / u))
    assert turn.min() > 1e-6


def test_neighbours_are_consistent(structure) -> None:
    """prev / next are the far ends of the runs before and after, along every strand."""
    net, runs = strand_topology(structure)
    for r in range(runs.count - 1):
        if runs.strand[r + 1] == runs.strand[r]:
            assert runs.next[r] == runs.b[r + 1] and runs.prev[r + 1] == runs.a[r]
            assert runs.b[r] == runs.a[r + 1]
    for s in np.flatnonzero(net.closed):
        rr = np.flatnonzero(runs.strand == s)
        assert runs.prev[rr[0]] == runs.a[rr[-1]] and runs.next[rr[-1]] == runs.b[rr[0]]
    open_s = ~net.closed[runs.strand]
    first = np.r_[True, runs.strand[1:] != runs.strand[:-1]]
    last = np.r_[runs.strand[1:] != runs.strand[:-1], True]
    assert np.all(runs.prev[first & open_s] == -1) and np.all(runs.next[last & open_s] == -1)


def test_each_under_crossing_cuts_its_run_along_the_over_strand(structure) -> None:
    net, runs = strand_topology(structure)
    st = structure.strands
    z = evaluate(structure, Params()).geometry.points
    assert runs.dropped_clips == 0 and st.conflicts == 0
    n_cuts = int((runs.clips[:, :, 0] >= 0).sum())
    assert n_cuts == len(st.cross_id)
    for r in np.flatnonzero(runs.clips[:, 0, 0] >= 0)[:200]:
        for k in range(CLIP_SLOTS):
            o0, o1 = runs.clips[r, k]
            if o0 < 0:
                continue
            a, b, p, q = z[runs.a[r]], z[runs.b[r]], z[o0], z[o1]
            # the crossing of the two centre lines lies inside both runs
            den = ((b - a).conjugate() * (q - p)).imag
            t = ((p - a).conjugate() * (q - p)).imag / den
            u = ((p - a).conjugate() * (b - a)).imag / den
            assert 0 < t < 1 and 0 < u < 1
            c = a + t * (b - a)
            assert np.min(np.abs(z[st.cross_id] - c)) < 1e-9 * abs(b - a)


def test_bent_vertex_splits_its_run() -> None:
    """Base and step: a straight strand is one run; bending its middle vertex makes it two."""
    net = StrandNet([0, 3], [0, 1, 2], [False], np.zeros((0, 2)), np.zeros((0, 2)), [0, 1, 0])
    z = np.array([0, 1, 2], complex)
    runs = build_runs(net)
    assert runs.count == 1 and runs.nseg.tolist() == [2]
    assert split_bent(net, runs, z) is runs
    bent = split_bent(net, runs, np.array([0, 1 + 0.1j, 2]))
    assert bent.count == 2 and bent.next[0] == 2 and bent.prev[1] == 0


def test_closed_strand_wraps() -> None:
    """A closed square with straight midpoints: four runs, each joint's neighbours wrap."""
    ids = np.arange(8)
    straight = ids % 2 == 1
    net = StrandNet([0, 8], ids, [True], np.zeros((0, 2)), np.zeros((0, 2)), straight)
    runs = build_runs(net)
    assert runs.count == 4 and runs.nseg.tolist() == [2, 2, 2, 2]
    assert runs.prev[0] == runs.a[3] and runs.next[3] == runs.b[0]


def test_a_run_under_two_strands_is_split_between_them() -> None:
    """A straight strand under, over, under three others: one straight run, but two cuts; it is
    split at the vertex between them (the over-crossing), one cut each."""
    # strand 0: x axis, vertices at x = 0..4 (crossings at 1, 2, 3); strands 1..3 vertical
    ids = [0, 1, 2, 3, 4, 5, 1, 6, 7, 2, 8, 9, 3, 10]
    ptr = [0, 5, 8, 11, 14]
    straight = [0, 1, 1, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0]
    over = [[1, 1], [0, 2], [3, 1]]
    under = [[0, 1], [2, 1], [0, 3]]
    net = StrandNet(ptr, ids, [False] * 4, over, under, straight)
    runs = build_runs(net)
    mine = np.flatnonzero(runs.strand == 0)
    assert len(mine) == 2 and runs.dropped_clips == 0
    assert runs.b[mine[0]] == 2 and (runs.clips[mine, 0, 0] >= 0).all()
    assert int((runs.clips[:, :, 0] >= 0).sum()) == 3


def test_local_split_equals_a_rebuild() -> None:
    """The GPU path splits runs at bent vertices locally (pattern.split_rows); the instances are
    those of runs rebuilt with the bent vertices as run ends."""
    from freeform.render.plane.instances import run_flags, run_gather, split_rows

    s = build_structure(delaunay(150, seed=4))
    net, base = strand_topology(s)
    d = evaluate(s, Params(tau=0.7, theta_deg=89.0))  # where fillers still fall back
    bent = bent_vertices(base, net.ids, d.geometry.points)
    assert d.geometry.broken_fillers and bent.sum() >= 10
    fill = np.arange(net.count)
    g, f = split_rows(
        net, base, run_gather(base, True), run_flags(base, fill, 7), np.flatnonzero(bent)
    )
    rebuilt = build_runs(net, base.boundary | bent)
    g2, f2 = run_gather(rebuilt, True), run_flags(rebuilt, fill, 7)

    def rows(g, f):
        return sorted(map(tuple, np.c_[g, f].tolist()))

    assert rows(g, f) == rows(g2, f2)
