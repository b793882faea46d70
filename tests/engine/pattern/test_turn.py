"""θ over its whole range and τ over (0.5, 0.95): the design stays whole.

A grid of (τ, θ) on the command line's default design and on uniform points. At every point
no star leaves its polygon (no collapse), the rosettes drawn are those reported (one star
inside each reported circle), the motifs are finite, and turning the free filler
lines (motifs/turn.py) never leaves more fillers falling back than plain PIC, and turned fillers
keep their motifs inside, uncrossed, with strands straight through every crossing point. For θ
in [40°, 85°] at most 1 % of the fillers fall back, the band included where two stars across a
tangency ask one line for both sides of its chord (its θ falls with τ: about 60° at τ 0.55, 48°
at 0.7, 40° at 0.8), which the crossing point's slide serves.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure, evaluate, restructure
from freeform.engine.params import Params
from freeform.engine.pattern.motifs.evaluate import ALPHA_MAX
from freeform.engine.pattern.strands import STAR
from freeform.engine.pattern.wallpaper import strand_straight
from freeform.engine.tolerances import GEOM_TOL

from helpers import plain_pic, seg_cross

TAUS = (0.55, 0.7, 0.75, 0.8, 0.9, 0.94)
THETAS = (37.0, 40.0, 45.0, 50.0, 60.0, 72.0, 80.0, 85.0, 89.0)


@pytest.fixture(scope="module", params=["blue", "uniform"])
def structure(request):
    return build_structure(delaunay(300, seed=1, sampler=request.param))


def _design(structure, tau, theta):
    p = Params(tau=tau, theta_deg=theta)
    return evaluate(restructure(structure, p.tau, p.theta), p)


@pytest.mark.parametrize("tau", TAUS)
def test_a_sweep_of_tau_and_theta_keeps_the_design_whole(structure, tau):
    mt = structure.motifs
    fillers = len(np.unique(mt.fill_local))
    for theta in THETAS:
        d = _design(structure, tau, theta)
        geo = d.geometry
        assert np.isfinite(geo.points).all()
        # no collapse: every drawn star point inside its polygon's midpoint circle
        x = geo.points[mt.off_x : mt.off_x + mt.n_star][mt.drawn_star]
        c, r = mt.star_c[mt.drawn_star], mt.star_rcos[mt.drawn_star]
        assert (np.abs(x - c) <= ALPHA_MAX * tau * r * (1 + GEOM_TOL)).all()
        _check_drawn_rosettes_are_reported(d)
        with plain_pic():
            plain = _design(structure, tau, theta).geometry.broken_fillers
        assert geo.broken_fillers <= plain, (tau, theta)
        if 40.0 <= theta <= 85.0:
            assert geo.broken_fillers <= 0.01 * fillers, (tau, theta, geo.broken_fillers)


def _check_drawn_rosettes_are_reported(d):
    """The rosettes drawn are the rosettes reported: one star face per reported rosette, with
    twice its order of corners, inside its circle (no star spilling over its neighbours)."""
    st = d.structure.strands
    ros = d.rosettes()
    cen = np.array([complex(*r["center"]) for r in ros])
    rad = d.structure.packing.radii[[r["vertex"] for r in ros]]
    z = d.geometry.points[st.face_ids] + st.face_shift
    stars = np.flatnonzero(st.face_kind == STAR)
    assert len(stars) == len(ros)
    owner = []
    for f in stars:
        q = z[st.face_ptr[f] : st.face_ptr[f + 1]]
        k = int(np.argmin(np.abs(cen - q.mean())))
        assert len(q) == 2 * ros[k]["order"]
        assert np.abs(q - cen[k]).max() <= d.tau * rad[k] * (1 + GEOM_TOL)
        owner.append(k)
    assert len(set(owner)) == len(ros)


def test_turned_lines_keep_strands_straight_through_every_midpoint(structure):
    """Where a line turned (its filler fell back under plain PIC and no longer does), the strand
    still runs straight through the midpoint: the line is one line on both sides."""
    d = _design(structure, 0.55, 80.0)
    with plain_pic():
        plain = _design(structure, 0.55, 80.0)
    assert (~plain.geometry.apex_ok).sum() > 0  # control: plain PIC falls back here
    s, geo = d.structure, d.geometry
    st = s.strands
    z = geo.points[st.ids] + st.shift
    want = strand_straight(s)
    idx = np.arange(len(z))
    start = np.repeat(st.ptr[:-1], np.diff(st.ptr))
    end = np.repeat(st.ptr[1:], np.diff(st.ptr))
    k = np.flatnonzero(want & (idx - 1 >= start) & (idx + 1 < end))
    ok = np.ones(len(geo.points), bool)
    ok[s.motifs.off_fp : s.motifs.off_fp + s.motifs.n_fill] = geo.apex_ok
    k = k[ok[st.ids[k - 1]] & ok[st.ids[k + 1]]]
    a, b = z[k - 1] - z[k], z[k + 1] - z[k]
    sin = (np.conj(a) * b).imag / (np.abs(a) * np.abs(b))
    assert len(k) > 0.95 * int(want.sum() * 0.9)
    assert (np.abs(sin) < 1e-9).all() and ((np.conj(a) * b).real < 0).all()


@pytest.mark.parametrize("tau,theta", [(0.8, 40.0), (0.7, 45.0), (0.55, 60.0)])
def test_in_the_band_crossing_points_slide_and_the_strands_stay_whole(structure, tau, theta):
    """Where two stars' lines across a tangency pass close to its edge's midpoint, plain PIC
    falls back in many fillers; sliding the crossing point (along the edge, or a few hundredths
    off it) serves them. The slid points stay near their edge's middle, the two fillers beside
    an edge share theirs, and the strands stay whole: straight through every crossing point,
    no two strand edges crossing except at listed crossings."""
    mt = structure.motifs
    fillers = len(np.unique(mt.fill_local))
    d = _design(structure, tau, theta)
    with plain_pic():
        plain = _design(structure, tau, theta)
    assert plain.geometry.broken_fillers > 0.05 * fillers  # control: the band
    assert d.geometry.broken_fillers <= 0.01 * fillers
    q = np.arange(mt.n_fill)
    fm = d.geometry.points[mt.off_fm + q]
    moved = np.abs(fm - plain.geometry.points[mt.off_fm + q])
    patch = structure.patch
    z = patch.points(tau)
    edge = np.abs(z[patch.nxt[mt.fill_edge]] - z[mt.fill_edge])
    scale = float(np.median(structure.packing.radii))
    slid = moved > GEOM_TOL * scale
    assert slid.sum() > 0.05 * fillers
    assert (moved[slid] <= 0.35 * edge[slid]).all()  # near the middle of its edge
    assert (mt.fill_twin_fill[slid] >= 0).all()  # only between two fillers
    tw = mt.fill_twin_fill[slid]
    assert np.allclose(fm[slid], fm[tw], rtol=0, atol=GEOM_TOL * scale)  # one point, both sides
    _check_strands_whole(d, scale)


def _check_strands_whole(d, scale):
    s, geo = d.structure, d.geometry
    st = s.strands
    z = geo.points[st.ids] + st.shift
    idx = np.arange(len(z))
    start = np.repeat(st.ptr[:-1], np.diff(st.ptr))
    end = np.repeat(st.ptr[1:], np.diff(st.ptr))
    k = np.flatnonzero(strand_straight(s) & (idx - 1 >= start) & (idx + 1 < end))
    ok = np.ones(len(geo.points), bool)
    ok[s.motifs.off_fp : s.motifs.off_fp + s.motifs.n_fill] = geo.apex_ok
    k = k[ok[st.ids[k - 1]] & ok[st.ids[k + 1]]]
    a, b = z[k - 1] - z[k], z[k + 1] - z[k]
    sin = (np.conj(a) * b).imag / (np.abs(a) * np.abs(b))
    assert (np.abs(sin) < 1e-9).all() and ((np.conj(a) * b).real < 0).all()
    a, b = [], []
    for i in range(st.n_strands):
        p = z[st.ptr[i] : st.ptr[i + 1]]
        q = np.roll(p, -1) if st.closed[i] else p[1:]
        a.append(p[: len(q)])
        b.append(q)
    a, b = np.concatenate(a), np.concatenate(b)
    tree = cKDTree(np.stack([((a + b) / 2).real, ((a + b) / 2).imag], 1))
    pairs = tree.query_pairs(float(np.abs(b - a).max()), output_type="ndarray")
    assert not seg_cross(
        a[pairs[:, 0]], b[pairs[:, 0]], a[pairs[:, 1]], b[pairs[:, 1]], eps=1e-12 * scale**2
    ).any()
