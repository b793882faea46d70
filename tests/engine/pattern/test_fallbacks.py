"""PIC filler fallbacks: fewer of them, straight strands wherever none remains, motifs contained.

The filler apex falls back to a centroid (and its strands bend) only where the motif would
leave its filler or cross itself; the star-shaped sector rule, which is sufficient but not
necessary, is now backed by an exact judgement of the fillers it rejects. Measured here against
the sector rule alone (``_rescue`` and the line turning switched off) on the command line's
default design.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest

import freeform.engine.pattern.motifs  # noqa: F401  (the evaluation module, by its full name below)
from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_structure, evaluate, restructure
from freeform.engine.params import Params
from freeform.engine.pattern.wallpaper import strand_straight

from helpers import plain_pic, point_in_polygon, seg_cross

EVAL = sys.modules["freeform.engine.pattern.motifs.evaluate"]

#: the extremes of τ and θ, and the defaults
CASES = [dict(), dict(theta_deg=80.0), dict(theta_deg=85.0), dict(tau=0.6)]
#: where fillers still fall back once their lines turn and their crossing points slide
#: (motifs/turn.py): θ at the ends of its range
STILL = [dict(theta_deg=89.0), dict(tau=0.75, theta_deg=37.0)]
NAME = lambda kw: ",".join(f"{k}={v}" for k, v in kw.items()) or "defaults"  # noqa: E731


@pytest.fixture(scope="module")
def structure():
    from freeform.sources import Source, load

    cx, _ = load(Source())  # what `freeform render` draws without design options
    return build_structure(cx)


def _design(structure, kw, sector_only=False, monkeypatch=None):
    p = Params().with_(**kw)
    s = restructure(structure, p.tau, p.theta)
    if sector_only:
        monkeypatch.setattr(EVAL, "_rescue", lambda c, met, ok, *a: ok)
        monkeypatch.setattr(EVAL, "turn_lines", lambda mt, pick, theta, pts, ok: ok)
    try:
        return evaluate(s, p)
    finally:
        if sector_only:
            monkeypatch.undo()


@pytest.mark.parametrize("kw", CASES, ids=NAME)
def test_fewer_fillers_fall_back_than_under_the_sector_rule(structure, kw, monkeypatch):
    new = _design(structure, kw).geometry
    old = _design(structure, kw, sector_only=True, monkeypatch=monkeypatch).geometry
    assert old.broken_fillers > 0  # control: the sector rule alone rejects some here
    assert new.broken_fillers < old.broken_fillers
    assert (~new.apex_ok).sum() < (~old.apex_ok).sum()
    assert not (new.apex_ok < old.apex_ok).any()  # nothing the sector rule accepted is lost
    if not kw:
        assert new.broken_fillers == 0  # at the defaults none is left


def _straight_ok(design):
    """(wanted, checked, straight) over the strand vertices that should run straight and whose two
    neighbours are sound (no fallback apex, no fallen-back star point)."""
    s = design.structure
    st, mt, geo = s.strands, s.motifs, design.geometry
    z = geo.points[st.ids] + st.shift
    want = strand_straight(s)
    n = len(z)
    idx = np.arange(n)
    start = np.repeat(st.ptr[:-1], np.diff(st.ptr))
    end = np.repeat(st.ptr[1:], np.diff(st.ptr))
    closed = np.repeat(st.closed, np.diff(st.ptr))
    prv, nxt = idx - 1, idx + 1
    inner = (prv >= start) & (nxt < end)
    # a closed strand repeats its first vertex at its end: wrap past it
    wrap_p = closed & (idx == start)
    wrap_n = closed & (idx == end - 1)
    prv = np.where(wrap_p, end - 2, prv)
    nxt = np.where(wrap_n, start + 1, nxt)
    inner |= wrap_p
    inner &= ~wrap_n  # the repeated last vertex is the first one, checked there
    sound = np.ones(len(geo.points), bool)
    sound[mt.off_fp : mt.off_fp + mt.n_fill] = geo.apex_ok
    sound[mt.off_x : mt.off_x + mt.n_star] = geo.star_ok
    ids = st.ids
    check = want & inner
    check &= sound[ids[np.clip(prv, 0, n - 1)]] & sound[ids[np.clip(nxt, 0, n - 1)]]
    k = np.flatnonzero(check)
    a, b = z[prv[k]] - z[k], z[nxt[k]] - z[k]
    sin = (np.conj(a) * b).imag / (np.abs(a) * np.abs(b))
    straight = (np.abs(sin) < 1e-9) & ((np.conj(a) * b).real < 0)
    return int((want & inner).sum()), len(k), int(straight.sum())


@pytest.mark.parametrize("kw", CASES, ids=NAME)
def test_strands_run_straight_wherever_no_fallback_remains(structure, kw, monkeypatch):
    wanted, checked, straight = _straight_ok(_design(structure, kw))
    assert checked > 0.95 * wanted  # all but those beside a remaining fallback
    assert straight == checked
    # and more of them than under the sector rule alone (its fallbacks bend strands)
    _, old_checked, old_straight = _straight_ok(
        _design(structure, kw, sector_only=True, monkeypatch=monkeypatch)
    )
    assert old_straight == old_checked and checked >= old_checked
    if kw:
        assert checked > old_checked


@pytest.mark.parametrize("kw", CASES[1:], ids=NAME)
def test_rescued_motifs_stay_inside_their_fillers_and_never_cross(structure, kw, monkeypatch):
    d = _design(structure, kw)
    old = _design(structure, kw, sector_only=True, monkeypatch=monkeypatch).geometry
    mt, patch = d.structure.motifs, d.structure.patch
    rescued = np.unique(mt.fill_poly[d.geometry.apex_ok & ~old.apex_ok])
    assert len(rescued) > 0
    pts = patch.points(d.params.tau)
    seg = d.segments
    p0, p1 = seg[:, 0] + 1j * seg[:, 1], seg[:, 2] + 1j * seg[:, 3]
    scale = float(np.median(d.structure.packing.radii))
    for g in rescued:
        poly = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        k = np.flatnonzero(mt.seg_poly == g)
        for i in k:
            assert point_in_polygon((p0[i] + p1[i]) / 2, poly)
            assert not seg_cross(p0[i], p1[i], poly, np.roll(poly, -1), 1e-12 * scale**2).any()
            # no two segments of the motif cross (those sharing an end only touch there)
            assert not seg_cross(p0[i], p1[i], p0[k], p1[k], 1e-12 * scale**2).any()


def _bends(design) -> int:
    """Strand vertices that should run straight (midpoints, star crossings) but bend."""
    s = design.structure
    st = s.strands
    z = design.geometry.points[st.ids] + st.shift
    idx = np.arange(len(z))
    start = np.repeat(st.ptr[:-1], np.diff(st.ptr))
    end = np.repeat(st.ptr[1:], np.diff(st.ptr))
    k = np.flatnonzero(strand_straight(s) & (idx - 1 >= start) & (idx + 1 < end))
    a, b = z[k - 1] - z[k], z[k + 1] - z[k]
    sin = (np.conj(a) * b).imag / (np.abs(a) * np.abs(b))
    return int((~((np.abs(sin) < 1e-9) & ((np.conj(a) * b).real < 0))).sum())


@pytest.mark.parametrize("kw", CASES[1:], ids=NAME)
def test_what_still_falls_back_keeps_one_strand_straight_where_it_can(structure, kw, monkeypatch):
    with plain_pic():  # the fallbacks before any line turns
        d = _design(structure, kw)
        with monkeypatch.context() as mp:
            mp.setattr(EVAL, "_along", lambda c, ok, out, *a: out)  # centroid apexes only
            ears = _design(structure, kw)
    assert d.geometry.broken_fillers == ears.geometry.broken_fillers
    bad = int((~d.geometry.apex_ok).sum())
    assert _bends(ears) >= bad  # control: a centroid apex bends both of its strands
    assert _bends(d) < _bends(ears)
    # and the moved apexes' motifs stay inside their fillers without crossing
    mt, patch = d.structure.motifs, d.structure.patch
    pts = patch.points(d.params.tau)
    seg = d.segments
    p0, p1 = seg[:, 0] + 1j * seg[:, 1], seg[:, 2] + 1j * seg[:, 3]
    scale = float(np.median(d.structure.packing.radii))
    for g in np.unique(mt.fill_poly[~d.geometry.apex_ok]):
        poly = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        k = np.flatnonzero(mt.seg_poly == g)
        for i in k:
            assert point_in_polygon((p0[i] + p1[i]) / 2, poly)
            assert not seg_cross(p0[i], p1[i], poly, np.roll(poly, -1), 1e-12 * scale**2).any()
            assert not seg_cross(p0[i], p1[i], p0[k], p1[k], 1e-12 * scale**2).any()


# ----------------------------------------------------------------------------- the warning


def test_no_warning_without_fallbacks(structure):
    from freeform.engine.pattern.fallbacks import fallback_warning

    assert fallback_warning(_design(structure, {})) is None


@pytest.mark.parametrize("kw", STILL, ids=NAME)
def test_the_warning_names_the_count_and_parameters_that_avoid_them(structure, kw):
    from freeform.engine.pattern.fallbacks import avoiding_params, fallback_warning

    d = _design(structure, kw)
    n = d.geometry.broken_fillers
    line = fallback_warning(d)
    assert line is not None and "\n" not in line
    assert line.startswith(f"{n} filler")
    fix, left = avoiding_params(d)
    # what it advises holds, measured independently of the advice
    assert evaluate(structure, fix).geometry.broken_fillers == left == 0
    assert "leave" in line and "none" in line


def test_the_warning_advises_a_nearby_grid_point_when_the_defaults_fall_back_too():
    from freeform.engine.pattern.fallbacks import avoiding_params

    s = build_structure(delaunay(1000, seed=5, sampler="uniform"))
    d = evaluate(s, Params())
    assert d.geometry.broken_fillers > 0  # control: a design whose defaults fall back
    fix, left = avoiding_params(d)
    assert (fix.tau, fix.theta_deg) != (Params().tau, Params().theta_deg)
    assert evaluate(s, fix).geometry.broken_fillers == left < d.geometry.broken_fillers


def test_the_command_line_prints_one_warning_line(tmp_path, capsys):
    from freeform.cli.main import main

    out = tmp_path / "d.json"
    assert main(["export", "--theta", "89", "-o", str(out)]) == 0 and out.exists()
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("freeform: warning: ")
    assert main(["export", "-o", str(out)]) == 0
    assert capsys.readouterr().err == ""
