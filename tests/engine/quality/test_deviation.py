"""Patch quality (paper §7): the design error against an independent computation on the design
file, the τ sweep's minimum inside the range, the offset alternative, and per-polygon τ."""

import json

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay, hex_lattice
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.io.encode import coordinate_digits, dumps, params_from_dict, parse
from freeform.engine.params import Params
from freeform.engine.pattern.patch import CYCLIC, PENTAGON
from freeform.engine.quality.autotau import AutoTau, _Objective, optimise_tau
from freeform.engine.quality.deviation import (
    FillerGroup,
    Fillers,
    design_deviation,
    fillers,
    offset_patch,
    radial_offset_tau,
    report,
    sweep_offset,
    sweep_tau,
    tau_range,
)

from helpers import listed, polygon_area

CASES = {
    "blue": lambda: delaunay(220, seed=11),
    "uniform": lambda: delaunay(220, seed=12, sampler="uniform"),
    "hex": lambda: hex_lattice((8, 7)),
}


@pytest.fixture(params=sorted(CASES), scope="module")
def structure(request):
    return build_structure(CASES[request.param]())


@pytest.fixture(scope="module")
def uniform():
    return build_structure(CASES["uniform"]())


def independent_error(data: dict) -> float:
    """Mean over the file's pentagons of 1 − |best square-fit regular pentagon|, computed the
    slow way: the closest regular pentagon by brute-force least squares, RMS-normalised."""
    out = []
    w = np.exp(2j * np.pi * np.arange(5) / 5)
    m = np.concatenate(
        [
            np.stack([np.ones(5), np.zeros(5), w.real, -w.imag], 1),
            np.stack([np.zeros(5), np.ones(5), w.imag, w.real], 1),
        ]
    )
    for p in data["polygons"]:
        if p["kind"] != "pentagon":
            continue
        z = np.array([complex(x, y) for x, y in p["points"]])
        sol, *_ = np.linalg.lstsq(m, np.concatenate([z.real, z.imag]), rcond=None)
        fit = sol[0] + 1j * sol[1] + (sol[2] + 1j * sol[3]) * w
        out.append(np.sum(np.abs(z - fit) ** 2) / np.sum(np.abs(z - z.mean()) ** 2))
    return float(np.mean(out))


@pytest.mark.parametrize("auto", [False, True])
def test_error_matches_an_independent_computation_on_the_design_file(uniform, auto):
    d = evaluate(uniform, Params(tau=0.75, tau_auto=auto))
    data = listed(json.loads(dumps(d, with_geometry=True)))
    # the file's coordinates are rounded to ROUND_REL (1e-9) of the design's size
    assert report(d).error == pytest.approx(independent_error(data), rel=1e-6)
    assert data["stats"]["broken_fillers"] == report(d).broken_fillers


def test_fillers_are_the_drawn_non_cyclic_polygons(structure):
    fl = fillers(structure)
    drawn = structure.motifs.drawn_polys
    kinds = structure.patch.kind[drawn]
    assert sorted(fl.poly.tolist()) == sorted(drawn[kinds != CYCLIC].tolist())
    assert fl.pentagon.all()  # no gadgets yet: every filler is a pentagon


def test_sweep_minimum_is_inside_the_range_and_near_the_papers_tau(structure):
    sw = sweep_tau(structure, tau_range(0.6, 0.95, 0.01))
    assert 0 < sw.best < len(sw.value) - 1
    assert 0.7 < sw.best_value < 0.9  # the paper: deviation is significant outside (0.7, 0.9)
    # the error rises away from the minimum on both sides
    assert sw.error[0] > 2 * sw.best_error and sw.error[-1] > 2 * sw.best_error


def test_sweep_counts_the_motif_fallback(uniform):
    sw = sweep_tau(uniform, [0.7, 0.8, 0.9], theta=np.radians(72))
    for t, b in zip(sw.value, sw.broken, strict=True):
        assert b == evaluate(uniform, Params(tau=float(t))).broken_fillers


def test_tau_range_includes_its_end():
    assert np.allclose(tau_range(0.7, 0.9, 0.05), [0.7, 0.75, 0.8, 0.85, 0.9])
    assert len(tau_range(0.5, 0.5, 0.1)) == 1


def test_offset_moves_every_cyclic_edge_inward_by_d(structure):
    patch = structure.patch
    op = offset_patch(patch)
    assert np.abs(op.points(0.0) - patch.points(1.0)).max() < 1e-12
    d = 0.1 * float(np.median(structure.packing.radii))
    z0, z1 = op.points(0.0), op.points(d)
    e = np.flatnonzero(patch.kind[patch.poly_of] == CYCLIC)
    a0, b0 = z0[e], z0[patch.nxt[e]]
    u = (b0 - a0) / np.abs(b0 - a0)
    # both ends of the offset edge lie on the original edge's line moved left (inward) by d
    for p in (z1[e], z1[patch.nxt[e]]):
        assert np.abs((np.conj(u) * (p - a0)).imag - d).max() < 1e-9 * d
    # and the offset patch still tiles: shared edges coincide, every polygon ccw
    t = patch.twin[patch.twin >= 0]
    s = np.flatnonzero(patch.twin >= 0)
    assert np.abs(z1[s] - z1[patch.nxt[t]]).max() < 1e-12
    for g in range(0, patch.n_polygons, 7):
        assert polygon_area(z1[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]) > 0


def test_offset_is_worse_than_the_scale(uniform):
    """The paper (§8): offsetting by a constant distance gives less regular pentagons."""
    r = float(np.median(uniform.packing.radii[uniform.kept]))
    best_offset = sweep_offset(uniform, r * tau_range(0.05, 0.45, 0.01)).best_error
    best_scale = sweep_tau(uniform, tau_range(0.6, 0.95, 0.01)).best_error
    assert best_offset > best_scale
    tau = radial_offset_tau(uniform, 0.2 * r)
    assert tau.shape == uniform.packing.radii.shape and (tau > 0).all() and (tau < 1).all()


# ----------------------------------------------------------------------------- per-polygon τ


@pytest.mark.parametrize("smooth", [0.0, 0.5, 5.0])
def test_auto_tau_never_increases_the_error_and_respects_the_bounds(structure, smooth):
    opts = AutoTau(smooth=smooth)
    tf = optimise_tau(structure, opts)
    assert tf.error <= tf.error_start
    assert tf.objective <= tf.objective_start
    free = tf.tau[tf.free]
    assert (free >= opts.lo).all() and (free <= opts.hi).all()
    rest = np.setdiff1d(np.arange(len(tf.tau)), tf.free)
    assert (tf.tau[rest] == opts.start).all()
    # the optimum is a stationary point of F (projected gradient, bounds inactive here)
    assert tf.converged


def test_auto_tau_lowers_the_error_of_an_irregular_design(uniform):
    tf = optimise_tau(uniform)
    assert tf.reduction > 0.08
    d = evaluate(uniform, Params(tau_auto=True))
    assert d.tau_field is not None and np.array_equal(d.tau_field, tf.tau)
    assert report(d).error == pytest.approx(tf.error, rel=1e-12)
    # no more fillers need the fallback (with the free lines turned, none may at either)
    assert d.broken_fillers <= evaluate(uniform, Params()).broken_fillers


def test_smoothness_keeps_neighbouring_tau_close(uniform):
    loose = optimise_tau(uniform, AutoTau(smooth=0.0))
    tight = optimise_tau(uniform, AutoTau(smooth=5.0))
    assert tight.step_rms < 0.5 * loose.step_rms
    assert tight.error >= loose.error - 1e-12


def test_objective_gradient_on_fillers_of_mixed_sizes(uniform):
    """Generic fillers (gadgets bring hexagons): treat the cyclic polygons as fillers too, so
    the objective sees groups of many sizes and shared owners, and check its gradient."""
    p = uniform.patch
    polys = np.flatnonzero(p.kind == CYCLIC)[:40]
    base = fillers(uniform)
    groups = list(base.groups)
    for n in np.unique(p.sizes[polys]):
        g = polys[p.sizes[polys] == n]
        groups.append(FillerGroup(int(n), np.arange(len(g)), p.poly_ptr[g][:, None] + np.arange(n)))
    fl = Fillers(base.poly, base.kind, base.pentagon, tuple(groups))
    obj = _Objective(p, fl, uniform.complex.topology.edges, len(p.cyclic_of_vertex), AutoTau())
    rng = np.random.default_rng(1)
    x = 0.8 + 0.05 * rng.normal(size=len(obj.free))
    _, g = obj(x)
    h = 1e-6
    for k in rng.choice(len(x), 12, replace=False):
        e = np.zeros(len(x))
        e[k] = h
        assert (obj(x + e)[0] - obj(x - e)[0]) / (2 * h) == pytest.approx(g[k], abs=1e-9)


def test_design_file_round_trip_of_auto_tau(uniform):
    d = evaluate(uniform, Params(tau_auto=True))
    data = listed(json.loads(dumps(d, with_geometry=True)))
    assert data["params"]["tau"] == "auto" and data["params"]["tau_start"] == 0.8
    assert len(data["tau_field"]) == len(uniform.packing.radii)
    assert data["stats"]["auto_tau"]["error"] == pytest.approx(d.auto_tau.error)
    _, params = parse(data, "test")
    p = params_from_dict(params)
    assert p.tau_auto and p.tau == 0.8
    # polygons in the file are evaluated with the field, not with the start τ
    patch = uniform.patch
    drawn = uniform.motifs.drawn_polys
    field, flat = patch.points(d.tau_field), patch.points(0.8)
    moved = 0.0
    rounding = 0.5 * 10.0 ** -coordinate_digits(d)  # the file's coordinates are rounded
    for g, q in zip(drawn, data["polygons"], strict=True):
        z = np.asarray(q["points"]) @ [1, 1j]
        assert np.abs(z - field[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]).max() <= 2 * rounding
        moved = max(moved, np.abs(z - flat[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]).max())
    assert moved > 1e-3
    # and the deviations the viewer colours by are those of the file's polygons
    poly, dev = design_deviation(d)
    assert len(poly) == sum(q["kind"] != "cyclic" for q in data["polygons"])
    pentagon = patch.kind[poly] == PENTAGON
    assert float(dev[pentagon].mean()) == pytest.approx(independent_error(data), rel=1e-6)


def test_pipeline_toggles_auto_tau_and_caches_the_field():
    from freeform.engine.model import Model

    pl = Model(delaunay(120, seed=13, sampler="uniform"))
    assert pl.design.tau_field is None and pl.design.tau == 0.8
    a = pl.set(tau_auto=True)
    b = pl.set(theta_deg=65.0)  # θ moves: the same field, not a new optimisation
    assert a.auto_tau is b.auto_tau and b.tau_field is not None
    assert (
        b.geometry.broken_fillers
        == evaluate(pl.structure, Params(theta_deg=65.0), tau_field=a.auto_tau).broken_fillers
    )
    assert pl.set(tau_auto=False).tau_field is None
