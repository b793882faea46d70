"""Sparse symmetric positive definite solves for the packing's graph Laplacians.

Both linear problems of the packing are weighted graph Laplacians with Dirichlet rows removed:
the Newton step of the radii (minus the Jacobian of the angle sums, on the free vertices) and the
least-squares settling of the layout (on all vertices but one). Two ways to solve them:

- *direct*: SuperLU with a symmetric fill-reducing ordering (minimum degree on A + Aᵀ). Exact
  and fast up to some 10⁴ unknowns; beyond that the fill-in of a planar graph's factor (about
  n log n entries, with a large constant under minimum degree) makes each factorisation cost
  seconds and, at 3·10⁵ circles, tens of seconds.
- *amg*: conjugate gradients preconditioned by one V-cycle of smoothed-aggregation algebraic
  multigrid (pyamg; Vaněk, Mandel & Brezina 1996). A Laplacian is the textbook case for it:
  the constant vector is the near-null space that aggregation preserves, so the number of CG
  iterations stays about constant as the mesh grows and a solve costs O(n). The hierarchy is
  built once and reused for matrices of the same pattern whose weights drift (Newton steps):
  a stale preconditioner only costs iterations, never accuracy, since CG works with the
  current matrix.

The choice is by size (``DIRECT_UP_TO``) unless a caller names one.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix

#: Largest number of unknowns solved by sparse LU when the method is "auto".
DIRECT_UP_TO = 30_000
METHODS = ("auto", "direct", "amg")


def laplacian(ptr: np.ndarray, cols: np.ndarray, weights: np.ndarray, fixed: np.ndarray):
    """The weighted graph Laplacian diag(Σ w) - W of a graph given as CSR adjacency (row v's
    neighbours ``cols[ptr[v]:ptr[v+1]]``, each edge stored in both rows with the same weight),
    with the rows and columns of the ``fixed`` vertices (a (V,) bool mask) replaced by the
    identity: the SPD matrix of a Dirichlet problem on the other vertices, whose diagonal still
    counts the weights toward fixed neighbours. Built straight from the adjacency (no sort of
    triplets); returned canonical (sorted, no explicit zeros).
    """
    n = len(ptr) - 1
    row = np.repeat(np.arange(n), np.diff(ptr))
    diag = np.bincount(row, weights=weights, minlength=n)
    diag[fixed] = 1.0
    off = np.where(fixed[row] | fixed[cols], 0.0, -weights)
    new_ptr = ptr + np.arange(n + 1)
    at_diag = new_ptr[1:] - 1  # each row: its neighbours, then its diagonal
    rest = np.ones(len(cols) + n, bool)
    rest[at_diag] = False
    idx = np.empty(len(cols) + n, np.int64)
    data = np.empty(len(cols) + n)
    idx[rest], idx[at_diag] = cols, np.arange(n)
    data[rest], data[at_diag] = off, diag
    m = csr_matrix((data, idx, new_ptr), shape=(n, n))
    m.eliminate_zeros()
    m.sum_duplicates()  # sorts each row's columns (and sums multi-edges of tiny tori)
    return m


def pick(method: str, n: int) -> str:
    if method not in METHODS:
        raise ValueError(f"unknown linear method {method!r}; choose from {', '.join(METHODS)}")
    if method == "auto":
        return "direct" if n <= DIRECT_UP_TO else "amg"
    return method


class AMGSolver:
    """CG with a smoothed-aggregation V-cycle, the hierarchy built from the first matrix."""

    def __init__(self, a: csr_matrix):
        import pyamg

        self._ml = pyamg.smoothed_aggregation_solver(a, symmetry="hermitian", max_coarse=500)
        self._m = self._ml.aspreconditioner(cycle="V")
        self.iterations = 0

    def solve(self, a: csr_matrix, b: np.ndarray, rtol: float, maxiter: int = 400) -> np.ndarray:
        """x with ‖a x - b‖₂ ≤ rtol ‖b‖₂ (or the best after ``maxiter`` iterations)."""
        from scipy.sparse.linalg import cg

        count = [0]

        def tick(_):
            count[0] += 1

        x, _ = cg(a, b, rtol=rtol, atol=0.0, M=self._m, maxiter=maxiter, callback=tick)
        self.iterations += count[0]
        return x


class DirectSolver:
    """SuperLU of one matrix (symmetric mode, minimum degree on A + Aᵀ)."""

    def __init__(self, a):
        from scipy.sparse.linalg import splu

        self._lu = splu(a.tocsc(), permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})

    def solve(self, a, b: np.ndarray, rtol: float = 0.0) -> np.ndarray:
        return self._lu.solve(b)


def solver(a: csr_matrix, method: str = "auto"):
    """A solver for ``a`` (and, for "amg", for later matrices of its pattern)."""
    return DirectSolver(a) if pick(method, a.shape[0]) == "direct" else AMGSolver(a)
