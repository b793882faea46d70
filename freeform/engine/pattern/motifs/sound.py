"""The exact test of a filler's motif: every apex inside the filler, no two segments crossing.

A filler of n edges has the motif m_0 p_0 m_1 p_1 … (midpoints m, apexes p): segment k runs
from midpoint k to apex k, segment n + k from midpoint k + 1 to apex k. It is *sound* when each
apex lies strictly inside every edge line of its filler and no two of its 2n segments that share
no end cross or touch. The per-frame evaluation uses it for the few fillers its cheap sector
rule rejects (``evaluate._rescue``), and the line turning (``turn``) for the fillers it changes.
"""

from __future__ import annotations

import functools

import numpy as np

from freeform.engine.geometry import cross
from freeform.engine.records import frozen

#: relative tolerance of the exact crossing test: segments closer to touching than this (as a
#: fraction of the filler's squared size, in both cross products) count as crossing
CROSS_EPS = 1e-9


@functools.cache
def segment_pairs(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Pairs of an n-gon motif's 2n segments that share no end: segment k runs from midpoint k
    to apex k, segment n + k from midpoint k + 1 to apex k."""
    a, b = np.triu_indices(2 * n, 1)
    share = np.zeros((2 * n, 2 * n), bool)
    k = np.arange(n)
    share[k, n + k] = share[n + k, k] = True  # apex k
    share[k, n + (k - 1) % n] = share[n + (k - 1) % n, k] = True  # midpoint k
    keep = ~share[a, b]
    return frozen(a[keep]), frozen(b[keep])


def sound_rows(t, start, apex, need, mid, mid_next) -> np.ndarray:
    """(F,) bool: whether each of F fillers of n edges, given as (F, n) rows in order round
    the filler, has a sound motif (module docstring).

    t      (F, n) complex  edge vectors (the filler counter-clockwise: inside is to the left)
    start  (F, n) complex  each edge's start vertex
    apex   (F, n) complex  the apex of each corner (at the end of edge j)
    need   (F, n) bool     the apexes that must lie inside (others are not judged there)
    mid, mid_next (F, n)   the two midpoints each apex joins (of edge j and edge j + 1)
    """
    n = t.shape[1]
    k = cross(t, start)  # edge j's line: cross(t_j, p) > k_j on the inner side
    ins = cross(t[:, None, :], apex[:, :, None]) > k[:, None, :]  # (F, corner, edge)
    inside = (ins.all(axis=2) | ~need).all(axis=1)
    p0 = np.concatenate([mid, mid_next], axis=1)  # (F, 2n) segment starts: midpoints
    p1 = np.concatenate([apex, apex], axis=1)  # and ends: apexes
    a, b = segment_pairs(n)
    u0, u1, v0, v1 = p0[:, a], p1[:, a], p0[:, b], p1[:, b]
    du, dv = u1 - u0, v1 - v0
    d1 = cross(du, v0 - u0) * cross(du, v1 - u0)
    d2 = cross(dv, u0 - v0) * cross(dv, u1 - v0)
    scale = (np.abs(t).mean(axis=1) ** 4)[:, None] * CROSS_EPS
    crossing = ((d1 <= scale) & (d2 <= scale)).any(axis=1)
    return inside & ~crossing
