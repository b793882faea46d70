"""Compiled linear walks over successor arrays and graphs (numba): the strand and face tracing
of :mod:`.strands` in O(n) sequential passes.

Why compiled: a strand or a face is a linked list (``succ[i]`` is the element after i). Ranking
linked lists with vectorised numpy means pointer jumping (Wyllie), log2(L) passes of random
gathers over the whole array: at 10⁵ rosettes, 20 passes over 10⁷ entries. Following the links
one element at a time is O(n) with no sort, but only fast compiled. Each kernel here states the
result it must reproduce (the numpy formulation it replaced lives on in the tests as the
reference), so the numbering of strands, faces and colours is unchanged.

``cache=True``: the machine code is written next to this file (or numba's user cache) on first
use, so only the first run on a machine pays the compile (a few seconds), not every command.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def chain_rank(succ: np.ndarray, heads: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """Rank (distance from its head) of every element on a chain starting at one of ``heads``,
    -1 elsewhere. ``succ[i]`` is the element after i or -1; chains must be disjoint and acyclic
    (a cycle reached from a head would not end: the walk stops after n steps)."""
    n = len(succ)
    rank = np.full(n, -1, np.int64)
    for h in heads:
        x, r = h, 0
        while x >= 0 and r < n:
            rank[x] = r
            r += 1
            x = succ[x]
    return rank


@njit(cache=True)
def cycles(nxt: np.ndarray):  # pragma: no cover - compiled
    """Cycle decomposition of a permutation: (label, rank) per element.

    Cycles are numbered in order of their lowest element (the order in which scanning
    0..n-1 meets them, as scipy's strongly connected components numbers them on a
    permutation), and ranked from that lowest element along ``nxt``.
    """
    n = len(nxt)
    label = np.full(n, -1, np.int64)
    rank = np.zeros(n, np.int64)
    c = 0
    for s in range(n):
        if label[s] >= 0:
            continue
        x, r = s, 0
        while label[x] < 0:
            label[x] = c
            rank[x] = r
            r += 1
            x = nxt[x]
        c += 1
    return label, rank


@njit(cache=True)
def bfs_parity(indptr: np.ndarray, indices: np.ndarray) -> np.ndarray:  # pragma: no cover
    """Breadth-first depth parity (0/1) of every node from the lowest node of its component
    (an undirected graph in CSR form, both directions stored): a 2-colouring where the graph
    is bipartite, and the same colours as BFS depth where it is not."""
    n = len(indptr) - 1
    depth = np.full(n, -1, np.int64)
    queue = np.empty(n, np.int64)
    for s in range(n):
        if depth[s] >= 0:
            continue
        depth[s] = 0
        queue[0] = s
        head, tail = 0, 1
        while head < tail:
            x = queue[head]
            head += 1
            for k in range(indptr[x], indptr[x + 1]):
                y = indices[k]
                if depth[y] < 0:
                    depth[y] = depth[x] + 1
                    queue[tail] = y
                    tail += 1
    return depth % 2
