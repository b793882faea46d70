"""Packing a torus complex in a flat torus (paper §6): angle sums and tangency across the period
boundary, and the lattice reduction."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from freeform.engine.complex.torus import torus_random
from freeform.engine.design.planar import build_design
from freeform.engine.packing.radii import angle_sums
from freeform.engine.packing.torus import lattice_basis
from freeform.engine.tolerances import ANGLE_SUM_TOL, TANGENCY_TOL


@given(n=st.integers(30, 400), seed=st.integers(0, 500))
def test_random_tori_satisfy_the_angle_sums_and_tangency(n, seed):
    cx = torus_random(n, seed)
    d = build_design(cx)
    pk = d.structure.packing
    sums = angle_sums(pk.radii, cx.faces, cx.n_vertices)
    assert np.abs(sums - 2 * np.pi).max() <= ANGLE_SUM_TOL  # every vertex is interior
    # tangency across the period boundary: every face, in its own frame
    pos = pk.z[cx.faces] + pk.face_shift
    for s in range(3):
        i, j = cx.faces[:, s], cx.faces[:, (s + 1) % 3]
        rel = np.abs(np.abs(pos[:, s] - pos[:, (s + 1) % 3]) - (pk.radii[i] + pk.radii[j]))
        assert (rel / (pk.radii[i] + pk.radii[j])).max() <= TANGENCY_TOL
    # rosette orders are twice the degrees
    for r in d.rosettes():
        assert r["order"] == 2 * cx.topology.degree[r["vertex"]]


def test_lattice_basis_reduces_a_redundant_generating_set():
    w1, w2 = 3 + 0j, 1 + 2.5j
    vs = np.array([2 * w1 + w2, w1 + w2, 5 * w1 - 2 * w2, -w2, 3 * w1, 0j])
    b = lattice_basis(vs, 1e-9)
    assert len(b) == 2
    # same lattice: each basis vector is an integer combination of w1, w2 (so b spans a
    # sublattice), and the cells have the same area (so the sublattice is the whole lattice)
    det = lambda a, c: (np.conj(a) * c).imag  # noqa: E731
    for v in b:
        coef = np.array([det(v, w2), det(w1, v)]) / det(w1, w2)
        assert np.abs(coef - np.round(coef)).max() < 1e-9, coef
    assert abs(abs(det(*b)) - abs(det(w1, w2))) < 1e-9
    # and Gauss-reduced, as the docstring promises
    assert abs(b[0]) <= abs(b[1]) + 1e-12 and abs((b[1] / b[0]).real) <= 0.5 + 1e-12
