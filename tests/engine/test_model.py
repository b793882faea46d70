"""The model: re-runs only the stages a change touches, keeps expensive work out of the frame
path (auto τ, the X/PIC flip), and ends where a fresh build starts."""

from __future__ import annotations

import collections
import functools

import numpy as np
import pytest

from freeform.engine import model as model_mod
from freeform.engine.complex.generators import delaunay, grid_gadgets
from freeform.engine.design.planar import build_design
from freeform.engine.model import Model, design_for
from freeform.engine.params import Params
from freeform.engine.quality import autotau
from freeform.engine.tolerances import UPDATE_TOL

STAGES = ("pack", "build_structure", "restructure", "evaluate")


@functools.cache
def plain():
    return delaunay(120, seed=13, sampler="uniform")


@functools.cache
def barrels():
    """Bowtie barrels only: (τ, θ) = (0.7, 65°) wants another X/PIC choice than (0.8, 72°)."""
    return grid_gadgets((7, 6), seed=5, probs=(0, 0, 1))


@pytest.fixture
def calls(monkeypatch):
    """Counts of the model's stage calls and of the optimiser's runs."""
    n = collections.Counter()

    def counting(name, real):
        def f(*a, **k):
            n[name] += 1
            return real(*a, **k)

        return f

    for name in STAGES:
        monkeypatch.setattr(model_mod, name, counting(name, getattr(model_mod, name)))
    monkeypatch.setattr(autotau, "optimise_tau", counting("optimise", autotau.optimise_tau))
    return n


def test_a_change_reruns_only_the_stages_it_touches(calls):
    m = Model(plain())
    assert (calls["pack"], calls["build_structure"]) == (1, 1)
    packing, structure = m.packing, m.structure
    m.set(theta_deg=65.0)
    m.set(tau=0.75)
    assert (calls["pack"], calls["build_structure"], calls["optimise"]) == (1, 1, 0)
    assert m.structure is structure and m.design.params.theta_deg == 65.0
    m.set(layers=3)
    assert (calls["pack"], calls["build_structure"]) == (1, 2)
    assert m.packing is packing and m.structure is not structure
    m.set(solver="cs")
    assert (calls["pack"], calls["build_structure"]) == (2, 3)
    assert m.packing is not packing


def test_rebuilt_shares_what_it_can_and_leaves_the_original_alone(calls):
    m = Model(plain())
    before = (m.packing, m.structure, m.design, m.params)
    m3 = m.rebuilt(m.params.with_(layers=3))
    assert (m.packing, m.structure, m.design, m.params) == before
    assert m3.packing is m.packing and m3.structure is not m.structure
    assert calls["pack"] == 1 and calls["build_structure"] == 2
    same = m.rebuilt(m.params.with_(tau=0.7))
    assert same.structure is m.structure and calls["build_structure"] == 2


def test_animating_tau_with_auto_tau_never_optimises_in_the_frame_path(calls):
    m = Model(plain(), Params(tau_auto=True))
    assert calls["optimise"] == 1
    field0 = m.design.auto_tau
    free = field0.free
    for t in np.linspace(0.8, 0.86, 7)[1:]:
        d = m.live(m.params.with_(tau=float(t)))
        assert calls["optimise"] == 1
        job = m.wanted()
        assert job is not None and job.optimise and not job.restructure
        # drawn meanwhile: the last optimum moved by the change of start, within the bounds
        want = np.full(len(field0.tau), t)
        want[free] = np.clip(field0.tau[free] + (t - 0.8), field0.options.lo, field0.options.hi)
        assert np.abs(d.tau_field - want).max() < 1e-12
    # the background work, handed back, gives what a fresh build at the last start gives
    assert m.adopt(job.run()) and calls["optimise"] == 2
    assert m.wanted() is None
    fresh = build_design(plain(), m.params)
    assert np.abs(m.design.tau_field - fresh.tau_field).max() < 1e-12
    assert np.abs(m.design.geometry.points - fresh.geometry.points).max() <= UPDATE_TOL * 10


def test_an_x_pic_flip_is_background_work_and_the_old_structure_draws_meanwhile(calls):
    m = Model(barrels())
    old = m.structure
    p = m.params.with_(tau=0.7, theta_deg=65.0)
    d = m.live(p)
    assert calls["restructure"] == 0 and calls["build_structure"] == 1
    assert d.structure is old and d.geometry.x_mismatch > 0  # the old choices, still drawn
    job = m.wanted()
    assert job is not None and job.restructure and not job.optimise
    # more frames before the work is done: still the old structure, still no rebuild
    m.live(p.with_(theta_deg=65.5))
    assert m.structure is old and calls["restructure"] == 0
    job = m.wanted()
    done = job.run()
    assert calls["restructure"] == 1
    assert m.adopt(done) and m.structure is not old and m.design.geometry.x_mismatch == 0
    fresh = build_design(barrels(), p.with_(theta_deg=65.5))
    assert np.array_equal(m.structure.x_mask, fresh.structure.x_mask)
    assert np.abs(m.design.geometry.points - fresh.geometry.points).max() <= UPDATE_TOL * 10


def test_work_for_a_structure_the_model_no_longer_has_is_dropped():
    m = Model(barrels())
    m.live(m.params.with_(tau=0.7, theta_deg=65.0))
    job = m.wanted()
    m.set(layers=3)
    structure, design = m.structure, m.design
    assert not m.adopt(job.run())
    assert m.structure is structure and m.design is design


def test_settle_and_design_for_agree_with_the_functional_pipeline():
    p = Params(tau=0.7, theta_deg=65.0)
    a, b = design_for(barrels(), p), build_design(barrels(), p)
    assert a.geometry.x_mismatch == 0 == b.geometry.x_mismatch
    assert np.array_equal(a.structure.x_mask, b.structure.x_mask)
    assert np.abs(a.geometry.points - b.geometry.points).max() <= UPDATE_TOL * 10


def test_live_follows_tau_and_theta_but_not_layers():
    m = Model(plain())
    d = m.live(Params(tau=0.7, theta_deg=60.0, layers=3))
    assert (d.params.tau, d.params.theta_deg, d.params.layers) == (0.7, 60.0, 2)
    assert m.wanted() is None


def test_auto_tau_keeps_a_few_fields_per_structure(calls):
    s = Model(plain()).structure
    starts = 0.7 + 0.01 * np.arange(autotau.FIELDS_KEPT + 2)
    for t in starts:
        autotau.auto_tau(s, autotau.AutoTau(start=float(t)))
    assert calls["optimise"] == len(starts)
    assert autotau.cached_field(s, autotau.AutoTau(start=0.7)) is None  # the oldest went
    last = autotau.AutoTau(start=float(starts[-1]))
    kept = autotau.cached_field(s, last)
    assert kept is not None and kept is autotau.auto_tau(s, last)
    assert calls["optimise"] == len(starts)


def test_a_restructure_is_asked_for_once_per_parameters(calls):
    m = Model(barrels())
    p = m.params.with_(tau=0.7, theta_deg=65.0)
    m.live(p)
    job = m.wanted()
    assert job.restructure
    # the flip did not happen (say the builder's answer was the same structure): the same
    # parameters do not ask again, new ones do
    m.adopt(model_mod.Refreshed(job, m.structure, None))
    assert m.design.geometry.x_mismatch > 0 and m.wanted() is None
    m.live(p)
    assert m.wanted() is None
    m.live(p.with_(theta_deg=65.1))
    assert m.wanted() is not None and m.wanted().restructure


def test_a_restructure_asked_for_is_not_lost_before_it_is_done():
    m = Model(barrels())
    p = m.params.with_(tau=0.7, theta_deg=65.0)
    m.live(p)
    m.live(p)  # the same parameters again (a save settles, a redraw) before the work ran
    job = m.wanted()
    assert job is not None and job.restructure
    assert m.settle().geometry.x_mismatch == 0
