"""Small helpers for frozen records holding numpy arrays."""

from __future__ import annotations

import numpy as np


def frozen(a, dtype=None) -> np.ndarray:
    """Return a C-contiguous read-only copy of ``a`` (records never share writable arrays)."""
    out = np.array(a, dtype=dtype, copy=True, order="C")
    out.flags.writeable = False
    return out


def csr_rows(ptr: np.ndarray, values: np.ndarray) -> list[np.ndarray]:
    """Split a CSR value array into per-row views (for tests and small exports, not hot paths)."""
    return [values[ptr[i] : ptr[i + 1]] for i in range(len(ptr) - 1)]


def cross2(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z-component of the cross product of (..., 2) vectors."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
