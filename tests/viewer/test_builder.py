"""Designs are built on the worker thread; requests are latest-wins; failures become messages."""

from __future__ import annotations

import threading

import pytest

from freeform.engine import model as model_mod
from freeform.engine.params import Params
from freeform.sources import Source
from freeform.viewer.builder import Builder, BuildRequest

SMALL = Source(complex="delaunay", points=80, seed=2)


@pytest.fixture
def gated(monkeypatch):
    """Packing waits for ``gate`` (so a test can look at a build in progress); it records the
    thread it ran on and how often it ran."""
    gate, calls = threading.Event(), []
    real = model_mod.pack

    def pack(cx, solver):
        calls.append(threading.current_thread().name)
        assert gate.wait(10), "the test never opened the gate"
        return real(cx, solver)

    monkeypatch.setattr(model_mod, "pack", pack)
    b = Builder()
    yield b, gate, calls
    gate.set()
    b.close()


def test_builds_run_on_the_worker_and_report_progress(gated):
    b, gate, calls = gated
    n = b.request(BuildRequest(SMALL, Params()))
    assert b.busy and b.poll() == []  # the request returned while the build waits
    for _ in range(1000):  # until the worker waits in the packing (the gate holds it there)
        if calls:
            break
        threading.Event().wait(0.01)
    assert b.progress.running and b.progress.stage == "packing circles"
    assert b.progress.label == SMALL.describe() and 0.0 < b.progress.fraction < 1.0
    gate.set()
    assert b.wait(30)
    (r,) = b.poll()
    assert r.ok and r.number == n and r.structure.kept.sum() > 10
    assert r.design.structure is r.structure
    assert calls == ["freeform-builder"] and threading.current_thread().name != calls[0]
    assert not b.progress.running


def test_latest_request_wins(gated):
    b, gate, calls = gated
    first = b.request(BuildRequest(SMALL, Params()))
    for _ in range(500):  # until the worker holds the first request
        if calls:
            break
        threading.Event().wait(0.01)
    b.request(BuildRequest(Source(complex="delaunay", points=81, seed=2), Params()))
    last = b.request(BuildRequest(Source(complex="delaunay", points=82, seed=2), Params()))
    gate.set()
    assert b.wait(30)
    got = b.poll()
    assert [r.number for r in got] == [first, last]
    assert got[1].request.source.points == 82


def test_layers_change_reuses_the_packing(gated):
    b, gate, calls = gated
    gate.set()
    b.request(BuildRequest(SMALL, Params(layers=2)))
    assert b.wait(30)
    b.request(BuildRequest(SMALL, Params(layers=3)))
    assert b.wait(30)
    r2, r3 = b.poll()
    assert r2.ok and r3.ok and r3.structure.kept.sum() < r2.structure.kept.sum()
    assert r3.structure.packing is r2.structure.packing
    assert len(calls) == 1


def test_failures_are_results_with_a_message_and_the_worker_goes_on(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{ not json")
    b = Builder()
    try:
        b.request(BuildRequest(Source(complex="nosuch"), Params()))
        assert b.wait(30)
        b.request(BuildRequest(Source(complex=str(bad)), Params()))
        assert b.wait(30)
        b.request(BuildRequest(SMALL, Params(layers=50)))
        assert b.wait(30)
        b.request(BuildRequest(SMALL, Params()))
        assert b.wait(30)
        results = b.poll()
    finally:
        b.close()
    assert [r.ok for r in results] == [False, False, False, True]
    assert "unknown generator 'nosuch'" in results[0].error
    assert "bad.json" in results[1].error
    assert "no rosette" in results[2].error or "layers" in results[2].error
    assert all("\n" not in r.error for r in results[:3])


def test_file_params_come_from_the_file(tmp_path):
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_design
    from freeform.engine.io.encode import dumps

    path = tmp_path / "d.json"
    path.write_text(dumps(build_design(delaunay(80, seed=2), Params(tau=0.71, theta_deg=63.0))))
    b = Builder()
    try:
        b.request(BuildRequest(Source(complex=str(path)), Params(), file_params=True))
        assert b.wait(30)
        (r,) = b.poll()
    finally:
        b.close()
    assert r.ok and (r.params.tau, r.params.theta_deg) == (0.71, 63.0)


def test_a_model_refresh_runs_on_the_worker_and_is_adopted(monkeypatch):
    """The X/PIC flip a frame detects is rebuilt on the worker; the model keeps its old
    structure until the result is given back, then agrees with a fresh build."""
    import numpy as np

    from freeform.engine.design.planar import build_design
    from freeform.engine.tolerances import UPDATE_TOL

    threads = []
    real = model_mod.restructure

    def restructure(*a, **k):
        threads.append(threading.current_thread().name)
        return real(*a, **k)

    monkeypatch.setattr(model_mod, "restructure", restructure)
    bowties = Source(complex="grid-gadgets", grid=(7, 6), seed=5, gadget_probs=(0, 0, 1))
    b = Builder()
    try:
        b.request(BuildRequest(bowties, Params()))
        assert b.wait(60)
        (r,) = b.poll()
        m, old = r.model, r.structure
        p = Params(tau=0.7, theta_deg=65.0)
        assert m.live(p).geometry.x_mismatch > 0 and threads == []
        b.refresh(m.wanted())
        assert b.wait(60)
        (done,) = b.poll()
    finally:
        b.close()
    assert done.ok and threads == ["freeform-builder"] and m.structure is old
    assert m.adopt(done.done) and m.structure is not old
    fresh = build_design(m.complex, p)
    assert m.design.geometry.x_mismatch == 0
    assert np.abs(m.design.geometry.points - fresh.geometry.points).max() <= UPDATE_TOL * 10


def test_auto_tau_reoptimisations_are_spaced_and_the_last_one_runs(monkeypatch):
    """τ animated with auto τ asks every frame; the worker starts a re-optimisation at most
    every ``refresh_gap_s``, and the newest request is the one that runs."""
    import time

    from freeform.engine.complex.generators import delaunay
    from freeform.engine.model import Model

    starts = []
    real = model_mod.auto_tau

    def auto_tau(structure, opts, *how):
        starts.append((time.perf_counter(), opts.start))
        return real(structure, opts, *how)

    monkeypatch.setattr(model_mod, "auto_tau", auto_tau)
    m = Model(delaunay(80, seed=2), Params(tau_auto=True))
    starts.clear()  # the model's own first optimisation (start 0.8)
    b = Builder()
    b.refresh_gap_s = 0.3
    try:
        for t in (0.81, 0.82, 0.83):
            m.live(Params(tau=t, tau_auto=True))
            b.refresh(m.wanted())
            for _ in range(1000):  # until the worker has started the first
                if starts:
                    break
                time.sleep(0.01)
        assert b.wait(30)
        done = b.poll()
    finally:
        b.close()
    assert [s for _, s in starts] == [0.81, 0.83]  # 0.82 was replaced while 0.81's gap ran
    assert starts[1][0] - starts[0][0] >= 0.3 - 1e-3
    assert all(r.ok for r in done) and m.adopt(done[-1].done)
    assert m.design.auto_tau.options.start == 0.83 and m.wanted() is None


@pytest.mark.parametrize("worker", [True, False])
def test_auto_tau_in_the_worker_process_or_without_it_gives_the_in_process_field(
    monkeypatch, worker
):
    """The builder optimises in a worker process (off this interpreter's lock); if that
    cannot start, in its own thread: the field is the same bit for bit either way."""
    import numpy as np

    from freeform.engine.complex.generators import delaunay
    from freeform.engine.model import Model
    from freeform.viewer import solver as solver_mod

    if not worker:

        def no_processes(*a, **k):
            raise OSError("no processes here")

        monkeypatch.setattr(solver_mod.subprocess, "Popen", no_processes)
    cx = delaunay(120, seed=13, sampler="uniform")
    m = Model(cx)
    m.live(Params(tau=0.75, tau_auto=True))
    b = Builder()
    try:
        b.refresh(m.wanted())
        assert b.wait(60)
        (r,) = b.poll()
        used_worker = b._solver._ready
    finally:
        b.close()
    assert r.ok and used_worker == worker
    fresh = Model(cx, Params(tau=0.75, tau_auto=True)).design.auto_tau
    assert np.array_equal(r.done.tau_field.tau, fresh.tau)
    assert r.done.tau_field.evaluations == fresh.evaluations


def test_the_indicator_follows_the_engine_stages_of_a_build():
    """The builder listens to the engine: its progress names each engine stage in order,
    inside the builder's own steps, with the command line's count, and the bar moves on."""
    b = Builder()
    seen = []
    real = b._heard

    def spy(*report):
        real(*report)
        p = b.progress
        seen.append((report, p.step, p.engine, p.stage, p.fraction))

    b._heard = spy
    try:
        b.request(BuildRequest(Source(complex="delaunay", points=300, seed=2), Params()))
        assert b.wait(60)
        (r,) = b.poll()
        assert r.ok
    finally:
        b.close()
    order = []
    for _, step, engine, _, _ in seen:
        if not order or order[-1][1] != engine:
            order.append((step, engine))
    assert order == [
        ("reading the complex", "complex"),
        ("packing circles", "radii"),
        ("packing circles", "layout"),
        ("building motifs", "patch"),
        ("building motifs", "motifs"),
        ("building motifs", "strands"),
    ]
    fractions = [s[4] for s in seen]
    assert fractions == sorted(fractions) and 0.9 <= fractions[-1] < 1.0
    assert len(set(fractions)) > 6  # it moved with the counts, not only with the steps
    (stage, done, total, unit), step, _, text, _ = seen[-1]
    assert (stage, done, total, unit) == ("strands", 3, 3, "passes")
    assert text.startswith("building motifs: strands: 3/3 passes")
