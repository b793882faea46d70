"""The motif tables' compiled passes equal scipy's own results: rows written straight as CSR
equal COO → CSR (sorted columns, repeats summed), and the real-times-complex product equals
scipy's complex product bit for bit."""

import numpy as np
import pytest
from scipy.sparse import coo_matrix, csr_matrix

from freeform.engine.pattern.motifs import kernels


@pytest.mark.parametrize("seed", range(4))
def test_rows_written_straight_equal_coo_to_csr_with_repeats_summed(seed):
    rng = np.random.default_rng(seed)
    n_cols, n, k = 40, 300, 4
    rank = rng.permutation(n_cols)
    inst = rng.integers(0, n_cols, (k, n))  # small range: many rows repeat a column
    weights = np.array([0.25, -0.5, 1.0, 0.75])
    indptr = np.zeros(n + 1, np.int32)
    indices = np.empty(k * n, np.int32)
    data = np.empty(k * n)
    pos = kernels.write_rows(rank, inst, weights, 0, 0, indptr, indices, data)
    rows = np.repeat(np.arange(n), k).reshape(n, k).T
    want = coo_matrix(
        (np.broadcast_to(weights[:, None], (k, n)).ravel(), (rows.ravel(), rank[inst].ravel())),
        shape=(n, n_cols),
    ).tocsr()
    want.sum_duplicates()
    assert pos == want.nnz < k * n  # some repeats were merged
    assert np.array_equal(indptr, want.indptr)
    assert np.array_equal(indices[:pos], want.indices)
    assert np.array_equal(data[:pos], want.data)


def test_real_times_complex_is_scipys_product_bit_for_bit():
    rng = np.random.default_rng(7)
    m = csr_matrix(rng.normal(size=(60, 50)) * (rng.random((60, 50)) < 0.2))
    z = rng.normal(size=50) + 1j * rng.normal(size=50)
    got = kernels.real_times_complex(m.indptr, m.indices, m.data, z)
    want = m @ z
    assert got.dtype == want.dtype and np.array_equal(got, want)
