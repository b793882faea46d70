"""auto τ's worker process: same answer as in-process, and a dead worker falls back."""

from __future__ import annotations

import numpy as np

from freeform.engine.complex.generators import delaunay
from freeform.engine.model import Model
from freeform.engine.quality.autotau import AutoTau, optimise_tau
from freeform.viewer.solver import ProcessSolver


def test_a_worker_that_dies_is_replaced_by_the_calling_thread(caplog):
    s = Model(delaunay(100, seed=4)).structure
    opts = AutoTau(start=0.78)
    here = optimise_tau(s, opts)
    solver = ProcessSolver()
    try:
        assert solver.wait_ready()
        there = optimise_tau(s, opts, solver)
        solver._proc.kill()  # the worker dies between two jobs
        solver._proc.wait()
        after = optimise_tau(s, opts, solver)
        assert not solver.start()  # no second worker: the fallback stays
    finally:
        solver.close()
    assert np.array_equal(there.tau, here.tau) and there.evaluations == here.evaluations
    assert np.array_equal(after.tau, here.tau)
    assert "optimising in-thread" in caplog.text


def test_the_spheres_objective_goes_to_the_worker_and_comes_back_the_same():
    """The viewer's builder hands a sphere's auto τ (engine.quality.sphere) to the worker too:
    its objective pickles (arrays only) and gives the in-process answer."""
    from freeform.engine.complex.sphere import icosphere
    from freeform.engine.quality.sphere import sphere_optimise_tau

    s = Model(icosphere(2)).structure
    here = sphere_optimise_tau(s)
    solver = ProcessSolver()
    try:
        assert solver.wait_ready()
        there = sphere_optimise_tau(s, minimise=solver)
    finally:
        solver.close()
    assert np.array_equal(there.tau, here.tau) and there.evaluations == here.evaluations
    assert there.error < there.error_start
