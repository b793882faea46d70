"""Laying out a packing: settling repairs the walk's seams from the edge vectors alone."""

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.packing import layout as L
from freeform.engine.packing import radii as R
from freeform.engine.packing.settle import settle_layout
from freeform.engine.tolerances import TANGENCY_TOL


@pytest.mark.parametrize("linear", ["direct", "amg"])
def test_settling_repairs_a_perturbed_layout(linear):
    # the walk's frames (base directions) are kept, its positions are spoiled by noise far
    # above the tolerance: settling must bring back tangency from the edge vectors alone
    cx = delaunay(2000, seed=8)
    t = cx.topology
    r, _ = R.solve_radii(t)
    root = int(np.argmax(t.depth))
    z, base, _ = L.walk(t, r, root)
    rng = np.random.default_rng(1)
    noisy = z + 1e-6 * r.mean() * (rng.normal(size=len(z)) + 1j * rng.normal(size=len(z)))
    noisy[root] = z[root]
    before = L.tangency_errors(noisy, r, t.edges).max()
    settled = settle_layout(
        t, r, noisy, base, L.flower_directions(t, r), pin=root, linear=linear, rtol=1e-12
    )
    after = L.tangency_errors(settled, r, t.edges).max()
    assert before > 1e-7 and after < 1e-3 * TANGENCY_TOL
    assert np.abs(settled - z).max() < TANGENCY_TOL * r.min()  # the walk, less its seams
