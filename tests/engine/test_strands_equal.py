"""The shipped strand builder (compiled linear walks) equals the reference one (pointer jumping,
tests/engine/strands_reference.py) field by field, on designs of every generator: the same
strands in the same order, the same crossings with the same over/under, the same faces with the
same kinds and colours (shifts, sums of period vectors, to rounding). Equal arrays imply
equal sets; the order being equal too keeps every
index that the design file and the renderers hand out unchanged."""

import numpy as np
import pytest
from strands_reference import build_strands as reference_build_strands

from freeform.engine import generators as G
from freeform.engine import torus as T
from freeform.engine.design import build_structure
from freeform.engine.motifs import evaluate as evaluate_motifs
from freeform.engine.strands import build_strands
from freeform.engine.tolerances import GEOM_TOL

DESIGNS = {
    "delaunay-blue": lambda: G.delaunay(700, seed=3),
    "delaunay-uniform": lambda: G.delaunay(500, seed=5, sampler="uniform"),
    "hex": lambda: G.hex_lattice((9, 7)),
    "square-alternate": lambda: G.square_lattice((8, 6)),
    "square-same": lambda: G.square_lattice((7, 7), diagonals="same"),
    "gadgets": lambda: G.grid_gadgets((6, 6), seed=2),
    "bowtie-star": lambda: G.bowtie_star(5),
    "torus-hex": lambda: T.torus_hex((6, 6)),
    "torus-random": lambda: T.torus_random(300, seed=4),
}

FIELDS = (
    "ptr ids shift closed cross_id over under conflicts face_ptr face_ids face_shift "
    "face_kind face_parity"
).split()


@pytest.mark.parametrize("name", sorted(DESIGNS))
@pytest.mark.parametrize("layers", [1, 2])
def test_fast_strands_equal_the_reference(name, layers):
    s = build_structure(DESIGNS[name](), layers=layers)
    ref_pts = evaluate_motifs(s.motifs, s.tau, s.theta, s.cache).points
    want = reference_build_strands(s.motifs, ref_pts)
    got = build_strands(s.motifs, ref_pts)
    assert got.n_strands > 0 and got.n_faces > 0
    scale = float(np.abs(ref_pts).max())
    for f in FIELDS:
        a, b = np.asarray(getattr(got, f)), np.asarray(getattr(want, f))
        assert a.shape == b.shape, f
        if f.endswith("shift"):
            # sums of period vectors: the reference summed them over the whole array, the
            # walk face by face, so they agree to rounding (and are exactly 0 in the plane)
            assert np.abs(a - b).max(initial=0) <= GEOM_TOL * scale, f
            assert (a == 0).all() == (b == 0).all(), f
        else:
            assert np.array_equal(a, b), f
