"""Strands, crossings, interlacing and faces: alternation, one over per crossing, no unlisted
crossings, straight through midpoints, faces 2-coloured, on many designs and parameters."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay, hex_lattice, square_lattice
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.engine.pattern.strands import PETAL, STAR

from helpers import seg_cross


def strand_edges(d):
    st = d.structure.strands
    z = d.strand_points()
    a, b = [], []
    for i in range(st.n_strands):
        p = z[st.ptr[i] : st.ptr[i + 1]]
        q = np.roll(p, -1) if st.closed[i] else p[1:]
        a.append(p[: len(q)])
        b.append(q)
    return np.concatenate(a), np.concatenate(b)


def check_strands(d):
    st = d.structure.strands
    z = d.strand_points()
    scale = float(np.median(d.structure.packing.radii))
    # 1. the strands cover the drawn segments exactly: same total length, every edge on one
    a, b = strand_edges(d)
    seg = d.segments
    seg_len = np.hypot(seg[:, 2] - seg[:, 0], seg[:, 3] - seg[:, 1]).sum()
    assert abs(np.abs(b - a).sum() - seg_len) < 1e-9 * seg_len
    assert st.conflicts == 0
    # 2. every crossing is a vertex of both strands, and over and under are different passes
    cz = d.geometry.points[st.cross_id]
    for side in (st.over, st.under):
        assert np.abs(z[st.ptr[side[:, 0]] + side[:, 1]] - cz).max() < 1e-12 * scale
    assert ((st.over[:, 0] != st.under[:, 0]) | (st.over[:, 1] != st.under[:, 1])).all()
    # 3. along every strand the crossings alternate over and under
    flags = {}
    for o, u in zip(st.over, st.under, strict=True):
        flags.setdefault(int(o[0]), []).append((int(o[1]), 1))
        flags.setdefault(int(u[0]), []).append((int(u[1]), 0))
    for s, seq in flags.items():
        seq.sort()
        f = [x[1] for x in seq]
        assert all(f[i] != f[i + 1] for i in range(len(f) - 1)), s
        if st.closed[s] and len(f) > 1:
            assert f[0] != f[-1]
    # 4. straight through every crossing at an edge midpoint (and turning only at x, p)
    mt = d.structure.motifs
    S = mt.n_star
    mids = (st.cross_id < S) | (st.cross_id >= 3 * S)
    ok = d.geometry.apex_ok
    bent_ids = mt.off_fm + np.flatnonzero(~(ok & ok[mt.f_prev]))  # beside a fallback apex
    bent_z = d.geometry.points[bent_ids]
    near = (
        np.abs(d.geometry.points[st.cross_id][:, None] - bent_z[None, :]).min(1) < 1e-9
        if len(bent_z)
        else np.zeros(len(st.cross_id), bool)
    )
    mids &= ~near
    for side in (st.over, st.under):
        s_, k = side[mids, 0], side[mids, 1]
        n = st.ptr[s_ + 1] - st.ptr[s_]
        prev = st.ptr[s_] + np.where(st.closed[s_], (k - 1) % n, k - 1)
        nxt = st.ptr[s_] + np.where(st.closed[s_], (k + 1) % n, k + 1)
        here = st.ptr[s_] + k
        u, v = z[here] - z[prev], z[nxt] - z[here]
        assert np.abs(np.angle(v / u)).max() < 1e-9
    # 5. no two strand edges cross except at listed crossings (which are vertices): no proper
    #    crossing at all between edge interiors
    mid = (a + b) / 2
    tree = cKDTree(np.stack([mid.real, mid.imag], 1))
    reach = float(np.abs(b - a).max())
    pairs = tree.query_pairs(reach, output_type="ndarray")
    assert not seg_cross(
        a[pairs[:, 0]], b[pairs[:, 0]], a[pairs[:, 1]], b[pairs[:, 1]], eps=1e-12 * scale**2
    ).any()


def check_faces(d):
    st = d.structure.strands
    # every rosette has its centre and its ring of petals
    assert (st.face_kind == STAR).sum() == d.kept.sum()
    assert (st.face_kind == PETAL).sum() == sum(r["order"] for r in d.rosettes())
    # 2-colouring: faces sharing an edge differ
    owner = {}
    for f in range(st.n_faces):
        ids = st.face_ids[st.face_ptr[f] : st.face_ptr[f + 1]]
        for u, v in zip(ids, np.roll(ids, -1), strict=True):
            owner.setdefault((min(u, v), max(u, v)), []).append(f)
    shared = [fs for fs in owner.values() if len(fs) == 2]
    assert shared and all(st.face_parity[f] != st.face_parity[g] for f, g in shared)
    # faces are counter-clockwise simple cycles
    z = d.geometry.points[st.face_ids]
    area = [0.5 * (np.conj(q) * np.roll(q, -1)).imag.sum() for q in np.split(z, st.face_ptr[1:-1])]
    assert min(area) > 0


DESIGNS = {
    "hex": lambda: hex_lattice((8, 8)),
    "square": lambda: square_lattice((8, 8)),
    "delaunay": lambda: delaunay(400, seed=2),
    "uniform": lambda: delaunay(300, seed=4, sampler="uniform"),
}


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_strands_and_faces(name):
    s = build_structure(DESIGNS[name]())
    d = evaluate(s, Params())
    check_strands(d)
    check_faces(d)


@given(n=st.integers(60, 500), seed=st.integers(0, 1000))
def test_strands_on_random_designs(n, seed):
    d = evaluate(build_structure(delaunay(n, seed)), Params())
    check_strands(d)


@pytest.mark.parametrize("tau,theta", [(0.7, 60.0), (0.9, 80.0), (0.75, 65.0)])
def test_the_combinatorics_hold_while_tau_and_theta_move(tau, theta):
    s = build_structure(delaunay(300, seed=9))
    d = evaluate(s, Params(tau=tau, theta_deg=theta))
    check_strands(d)
    check_faces(d)


def test_design_file_lists_strands_and_crossings():
    from freeform.engine.io.encode import design_to_dict

    from helpers import listed

    d = evaluate(build_structure(hex_lattice((6, 6))), Params())
    out = listed(design_to_dict(d, with_geometry=True))
    assert len(out["strands"]) == d.structure.strands.n_strands
    c = out["crossings"][0]
    s, k = c["over"]
    assert np.allclose(out["strands"][s]["points"][k], c["point"])
