"""The :class:`Topology` record: a complex's combinatorics, derived once by
``complex.make_complex`` (corners, flowers, boundary, depth). A module of its own so that the
stages reading it (gadgets, packing, layout) need nothing else of ``complex``."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Topology:
    """Combinatorics of a valid complex.

    flower_ptr : (V+1,) int64   CSR offsets into ``flower`` / ``flower_corner``
    flower     : (D,) int64     neighbours of each vertex, counter-clockwise; interior vertices
                                list a cycle, boundary vertices a path from the boundary neighbour
                                after them to the one before them
    flower_corner: (D,) int64   corner (3·face + slot) of the vertex in the face between
                                flower[i] and flower[i+1] (cyclically for interior vertices);
                                -1 after the last neighbour of a boundary vertex
    degree     : (V,) int64     number of neighbours
    boundary   : (V,) bool
    boundary_cycle : (b,) int64 boundary vertices in order (empty on a torus)
    depth      : (V,) int64     combinatorial distance from the boundary (0 on it; on a torus
                                every vertex gets V, "infinitely deep")
    edges      : (E,2) int64    undirected edges, i < j
    """

    n_vertices: int
    faces: np.ndarray
    flower_ptr: np.ndarray
    flower: np.ndarray
    flower_corner: np.ndarray
    degree: np.ndarray
    boundary: np.ndarray
    boundary_cycle: np.ndarray
    depth: np.ndarray
    edges: np.ndarray

    @property
    def interior(self) -> np.ndarray:
        return ~self.boundary

    def neighbours(self, v: int) -> np.ndarray:
        return self.flower[self.flower_ptr[v] : self.flower_ptr[v + 1]]

    @property
    def flower_owner(self) -> np.ndarray:
        """(D,) the vertex each flower entry belongs to."""
        return np.repeat(np.arange(self.n_vertices), self.degree)

    def flower_entry(self, v: np.ndarray, w: np.ndarray) -> np.ndarray:
        """Index into ``flower`` of w in v's flower, for arrays of directed edges (v, w)."""
        key = self.flower_owner * self.n_vertices + self.flower
        order = np.argsort(key, kind="stable")
        want = np.asarray(v, np.int64) * self.n_vertices + np.asarray(w, np.int64)
        pos = np.searchsorted(key[order], want)
        found = order[np.minimum(pos, len(order) - 1)]
        if not (key[found] == want).all():
            raise KeyError("flower_entry: not an edge of the complex")
        return found
