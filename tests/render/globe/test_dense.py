"""Coarse globes densified (render/globe/dense.py): the runs' chords and the face triangles keep
within the sag bounds at the view's scale, the densified strands pass through the same points
on the same great circles, and the split faces stay watertight and oriented."""

from __future__ import annotations

import math

import numpy as np
import pytest

from freeform.engine.geometry import arc
from freeform.engine.params import Params
from freeform.render.globe.dense import (
    FACE_SAG_PX,
    STROKE_SAG_PX,
    dense_faces,
    dense_strands,
    face_divisions,
    face_level,
    longest_edges,
    stroke_level,
)
from freeform.render.globe.draw import globe_straight
from freeform.render.globe.faces import SphereFaceTriangles
from freeform.render.plane.runs import StrandNet, build_runs
from freeform.sources import Source, load_globe


@pytest.fixture(scope="module")
def ico():
    from freeform.engine.design.sphere import sphere_design

    d = sphere_design(load_globe(Source(complex="icosphere", subdivisions=0)), Params())
    st = d.structure.strands
    net = StrandNet(st.ptr, st.ids, st.closed, st.over, st.under, globe_straight(d.structure))
    return d, net, build_runs(net)


def _sag_px(radius: float, angle: np.ndarray) -> np.ndarray:
    return radius * (1.0 - np.cos(0.5 * angle))


@pytest.mark.parametrize("radius", [150.0, 368.0, 1500.0])
def test_runs_keep_their_sag_within_the_bound(ico, radius) -> None:
    d, net, runs = ico
    p = d.geometry.points3
    longest = float(arc(p[runs.a], p[runs.b]).max())
    assert _sag_px(radius, longest) > STROKE_SAG_PX  # the coarse design needs dividing
    lv = stroke_level(longest, radius)
    dense, virtual, r2 = dense_strands(net, runs, p, lv)
    q = virtual.points(p)
    assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-12
    assert _sag_px(radius, arc(q[r2.a], q[r2.b])).max() <= STROKE_SAG_PX
    assert r2.dropped_clips == 0 and r2.count > runs.count


def test_densified_strands_follow_the_same_great_circles_through_the_same_points(ico) -> None:
    d, net, runs = ico
    p = d.geometry.points3
    dense, virtual, _ = dense_strands(net, runs, p, math.radians(4.0))
    q = virtual.points(p)
    P = len(p)
    for s in range(net.count):
        old = net.ids[net.ptr[s] : net.ptr[s + 1]]
        new = dense.ids[dense.ptr[s] : dense.ptr[s + 1]]
        assert np.array_equal(new[new < P], old)  # the old vertices, in order
        # each virtual vertex lies on the great circle of the old edge it divides, between
        # its ends
        ring = np.r_[new, new[:1]] if net.closed[s] else new
        owner = None
        for i, v in enumerate(ring):
            if v < P:
                owner = v
                continue
            nxt = next(u for u in ring[i:] if u < P)
            a, b = q[owner], q[nxt]
            assert abs(np.dot(np.cross(a, b), q[v])) < 1e-12
            assert arc(a[None], q[v][None])[0] < arc(a[None], b[None])[0]
    # the crossings name the same points
    for c in ("over", "under"):
        old, new = getattr(net, c), getattr(dense, c)
        assert np.array_equal(
            net.ids[net.ptr[old[:, 0]] + old[:, 1]], dense.ids[dense.ptr[new[:, 0]] + new[:, 1]]
        )


def test_a_fine_design_is_not_divided_at_the_default_view() -> None:
    from freeform.engine.design.sphere import sphere_design

    d = sphere_design(load_globe(Source(complex="sphere", points=300)), Params())
    st = d.structure.strands
    net = StrandNet(st.ptr, st.ids, st.closed, st.over, st.under, globe_straight(d.structure))
    runs = build_runs(net)
    p = d.geometry.points3
    assert stroke_level(float(arc(p[runs.a], p[runs.b]).max()), 331.0) is None


def test_split_faces_stay_watertight_oriented_and_within_their_sag(ico) -> None:
    d, _, _ = ico
    st = d.structure.strands
    p = d.geometry.points3[np.asarray(st.face_ids)]
    t = SphereFaceTriangles(np.asarray(st.face_ptr), p)
    edge = float(longest_edges(t.tri, p).max())
    lv = face_level(edge, 368.0)
    assert lv is not None
    n = face_divisions(t.tri, t.face_of_tri, p, lv)
    tri, virtual, vface = dense_faces(t.tri, t.face_of_tri, len(p), n)
    q = virtual.points(p)
    a, b, c = q[tri[:, 0]], q[tri[:, 1]], q[tri[:, 2]]
    # seen from outside, counter-clockwise, as the faces' own triangles
    ok = np.einsum("ij,ij->i", np.cross(b - a, c - a), a + b + c) > 0
    assert ok.mean() > 0.999
    # the sag of each flat triangle (its circumradius' chord) within the faces' bound
    longest = longest_edges(tri, q)
    assert _sag_px(368.0, 2.0 * longest / math.sqrt(3.0)).max() <= FACE_SAG_PX
    # watertight: an edge of the split that no other triangle shares (reversed) lies on the
    # great circle of one of its face's boundary edges: nothing cracks inside a face
    F = len(p)
    orig = {
        tuple(sorted(r)): f for r, f in zip(t.tri.tolist(), t.face_of_tri.tolist(), strict=True)
    }
    face = [int(vface[max(r) - F]) if max(r) >= F else orig[tuple(sorted(r))] for r in tri.tolist()]
    key = np.round(q, 11)
    seen = {}
    for tr in tri:
        for i in range(3):
            u, v = tuple(key[tr[i]]), tuple(key[tr[(i + 1) % 3]])
            seen[u, v] = seen.get((u, v), 0) + 1
    ptr = t.ptr
    unpaired = 0
    for k, tr in enumerate(tri):
        f = face[k]
        corners = p[ptr[f] : ptr[f + 1]]
        normals = np.cross(corners, np.roll(corners, -1, axis=0))
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        for i in range(3):
            u, v = tr[i], tr[(i + 1) % 3]
            if (tuple(key[v]), tuple(key[u])) in seen:
                continue
            unpaired += 1
            on = (np.abs(normals @ q[u]) < 1e-9) & (np.abs(normals @ q[v]) < 1e-9)
            assert on.any(), (k, i)
    assert unpaired > 0  # the faces' boundaries (a control on the test itself)


@pytest.mark.parametrize("closed", [False, True])
def test_follow_arcs_divides_long_edges_on_their_great_circles(closed) -> None:
    from freeform.render.globe.dense import follow_arcs

    rng = np.random.default_rng(3)
    v = rng.normal(size=(6, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    out = follow_arcs(v, closed, math.radians(7.0))
    nxt = np.roll(out, -1, axis=0) if closed else out[1:]
    edges = arc(out if closed else out[:-1], nxt)
    assert edges.max() <= math.radians(7.0) + 1e-12
    assert np.abs(np.linalg.norm(out, axis=1) - 1).max() < 1e-12
    # the old vertices stay, in order, and every new one lies on its old edge's great circle
    keep = [int(np.flatnonzero(np.all(np.isclose(out, p, atol=1e-15), axis=1))[0]) for p in v]
    assert keep == sorted(keep) and keep[0] == 0
    ring = list(range(len(v))) + ([0] if closed else [])
    for i, j in zip(ring[:-1], ring[1:], strict=True):
        lo = keep[i]
        hi = keep[j] if j > i else len(out)
        n = np.cross(v[i], v[j])
        assert np.abs(out[lo:hi] @ n).max() < 1e-12


def test_the_svg_of_a_coarse_globe_follows_its_great_circles(ico) -> None:
    import re

    from freeform.export.globe import SVG_SAG_PX, globe_svg
    from freeform.render.globe.dense import chord_arc
    from freeform.render.globe.view import GlobeView
    from freeform.render.style.look import Look

    d, _, _ = ico
    view = GlobeView.looking_at((600, 600), 30.0, 20.0)
    svg = globe_svg(d, Look(style="lines"), view)
    strands = svg[svg.index('id="strands"') :]
    longest = 0.0
    for path in re.findall(r'<path d="M([^"]+)"', strands):
        xy = np.array([[float(c) for c in p.split()] for p in path.split("L")])
        if len(xy) > 1:
            longest = max(longest, float(np.linalg.norm(np.diff(xy, axis=0), axis=1).max()))
    step = 2 * view.radius_px * math.sin(0.5 * chord_arc(view.radius_px, SVG_SAG_PX))
    assert 0.5 * step < longest <= step + 1e-6  # divided, and no edge longer than that
