"""The shipped strand builder (compiled linear walks) equals the reference one (pointer jumping,
tests/engine/strands_reference.py) field by field, on designs of every generator: the same
strands in the same order, the same crossings with the same over/under, the same faces with the
same kinds and colours (shifts, sums of period vectors, to rounding). Equal arrays imply
equal sets; the order being equal too keeps every
index that the design file and the renderers hand out unchanged."""

import numpy as np
import pytest
from strands_reference import build_strands as reference_build_strands

from freeform.engine.complex import generators as G
from freeform.engine.complex import torus as T
from freeform.engine.design.planar import build_structure
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.pattern.strands import build_strands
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


def _same(a, b, what):
    """Equal arrays (nan where nan), dtypes included, or a message naming ``what``."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape, what
    assert np.array_equal(a, b, equal_nan=a.dtype.kind in "fc"), what


@pytest.mark.parametrize("name", sorted(DESIGNS))
def test_linear_rows_and_chunks_equal_the_reference(name):
    """The motif tables' CSR rows (built straight as CSR) and the fillers' chunks (bucketed
    once) equal the COO-built rows and the per-chunk masks of tests/engine/motifs_reference.py,
    entry by entry and dtype by dtype."""
    from dataclasses import fields

    from motifs_reference import fill_chunks as reference_fill_chunks
    from motifs_reference import linear_rows as reference_linear_rows

    from freeform.engine.pattern.motifs.xcross import x_barrels

    s = build_structure(DESIGNS[name](), layers=2)
    mt, patch = s.motifs, s.patch
    fill_index = np.full(len(patch.poly_of), -1, np.int64)
    fill_index[mt.fill_edge] = np.arange(mt.n_fill)
    near, _, _, x_edges = x_barrels(patch, fill_index, s.x_mask)
    near_inst = patch.poly_ptr[near][:, None] + np.arange(6)
    m, used, extra = reference_linear_rows(
        patch, mt.star_edge, mt.fill_edge, x_edges.reshape(-1), near_inst.reshape(-1)
    )
    assert mt.lin.nnz > 0
    for part in ("indptr", "indices", "data"):
        _same(getattr(mt.lin, part), getattr(m, part), f"lin.{part}")
    assert mt.lin.shape == m.shape
    _same(mt.lin_inst, used, "lin_inst")
    assert (mt.lin_extra is None) == (extra is None)
    if extra is not None:
        for part in ("indptr", "indices", "data"):
            _same(getattr(mt.lin_extra, part), getattr(extra, part), f"lin_extra.{part}")
    want = reference_fill_chunks(
        np.diff(mt.fill_ptr), mt.f_next, mt.f_prev, mt.fill_twin_star, mt.s_next, mt.s_prev, mt.x
    )
    assert len(mt.fill_chunks) == len(want) > 0
    for got_c, want_c in zip(mt.fill_chunks, want, strict=True):
        for f in fields(want_c):
            g, w = getattr(got_c, f.name), getattr(want_c, f.name)
            if f.name == "kernel":
                assert len(g) == len(w)
                for i, (gk, wk) in enumerate(zip(g, w, strict=True)):
                    _same(gk, wk, f"kernel[{i}]")
            else:
                _same(g, w, f.name)
