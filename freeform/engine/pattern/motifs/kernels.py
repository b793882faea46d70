"""Compiled passes of the motif tables (numba): the linear rows written straight into CSR
arrays, and the products of those real rows with complex columns.

Why compiled: both are one pass over ~3·10⁷ entries at 10⁵ rosettes. In numpy the rows need a
(rows, terms) table of columns, its argsort, the values permuted alike and the concatenations
(some 2 GB of fresh memory, and on these machines fresh memory costs more than the arithmetic);
scipy's product of a real matrix with a complex vector first copies the matrix's values into a
complex array. Here each row's few columns are sorted in registers and written once, and the
product sums the real and imaginary parts in the order scipy does (row by row, term by term,
from 0), so the numbers are the same.

``cache=True`` and a warm-up at import, as in :mod:`freeform.engine.pattern.walks`.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.compiled import kernel, warm_up


@kernel
def write_rows(rank, inst, weights, row0, pos, indptr, indices, data):  # pragma: no cover
    """Rows row0 .. row0 + n - 1: row i is sum_j weights[j] · column rank[inst[j, i]], its
    columns ascending, a column that comes twice one summed term (a tiny polygon). Writes
    indptr[row0 + 1 + i] and the terms from ``pos``; returns the position after them."""
    k, n = inst.shape
    cols = np.empty(k, np.int64)
    vals = np.empty(k, np.float64)
    for i in range(n):
        for j in range(k):  # insertion sort of the row's k terms by column (stable)
            c, v = rank[inst[j, i]], weights[j]
            q = j - 1
            while q >= 0 and cols[q] > c:
                cols[q + 1], vals[q + 1] = cols[q], vals[q]
                q -= 1
            cols[q + 1], vals[q + 1] = c, v
        for j in range(k):
            if j > 0 and cols[j] == cols[j - 1]:
                data[pos - 1] += vals[j]
            else:
                indices[pos] = cols[j]
                data[pos] = vals[j]
                pos += 1
        indptr[row0 + 1 + i] = pos
    return pos


@kernel
def real_times_complex(indptr, indices, data, z):  # pragma: no cover - compiled
    """(rows,) complex: the CSR matrix (real values) times the complex vector z."""
    n = len(indptr) - 1
    out = np.empty(n, np.complex128)
    for i in range(n):
        re, im = 0.0, 0.0
        for p in range(indptr[i], indptr[i + 1]):
            d = data[p]
            x = z[indices[p]]
            re += d * x.real
            im += d * x.imag
        out[i] = complex(re, im)
    return out


@warm_up
def _warm_up() -> None:
    """Load (or compile, the first time on a machine) the kernels for the types passed."""
    rank = np.arange(3, dtype=np.int64)
    inst = np.array([[0, 1], [1, 1]], np.int64)
    w = np.array([0.5, 0.5])
    for t in (np.int32, np.int64):
        indptr = np.zeros(3, t)
        indices = np.zeros(4, t)
        data = np.zeros(4)
        write_rows(rank, inst, w, 0, 0, indptr, indices, data)
        z = np.zeros(3, np.complex128)
        real_times_complex(indptr, indices, data, z)
        ro = z.copy()
        ro.flags.writeable = False
        real_times_complex(indptr, indices, data, ro)
