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


class Derived:
    """Values derived from one record and computed on first use (ℓ, strand runs, fillers, the
    auto-τ field, ...): the cache lives and dies with the record that owns it, so nothing is
    keyed on object identity and nothing outlives the structure it was computed from.

    ``get(key, make)`` returns the value stored under ``key``, calling ``make()`` the first
    time. Keys are tuples or strings chosen by the caller (a module name first, by convention).
    Thread-safe enough for one builder thread and one render thread: two racing callers may
    both compute, and one result wins; values are pure functions of the record.

    >>> d = Derived(); calls = []
    >>> d.get("x", lambda: calls.append(1) or 42), d.get("x", lambda: 0), len(calls)
    (42, 42, 1)
    """

    __slots__ = ("_values",)

    def __init__(self) -> None:
        self._values: dict = {}

    def get(self, key, make):
        try:
            return self._values[key]
        except KeyError:
            value = make()
            return self._values.setdefault(key, value)

    def __len__(self) -> int:
        return len(self._values)

    def clear(self) -> None:
        self._values.clear()
