"""Selection of the circles that become rosettes (paper §8 "Selecting interior circles", paper §7).

Circles on and near the boundary are distorted: keep those at combinatorial distance >= layers
from the boundary, then (optionally) intersect with an artist's keep mask, then keep the largest
connected component. A rosette needs its whole flower of neighbours' polygons, so layers >= 1.

A region's design (the complex carries its ``region``) keeps every component: its keep mask
already holds the circles inside the region, and a region made of parts (two lobes joined by a
neck too thin for rosettes, a star's arms around a hole) should keep all of them.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from freeform.engine.complex.triangulation import Complex
from freeform.engine.errors import ParameterError


def select(cx: Complex, layers: int = 2, has_polygon: np.ndarray | None = None) -> np.ndarray:
    """Mask (V,) of the vertices whose rosettes are drawn.

    ``has_polygon`` marks the vertices that have a cyclic polygon (interior, not removed by a
    gadget); a rosette is only possible there.
    """
    topo = cx.topology
    if not cx.torus and layers < 1:
        raise ParameterError(
            f"--layers must be at least 1 (got {layers}): boundary circles have "
            "no complete ring of neighbours"
        )
    keep = topo.depth >= layers if not cx.torus else np.ones(topo.n_vertices, bool)
    if has_polygon is not None:
        keep &= has_polygon
    if cx.keep is not None:
        keep &= cx.keep
    if not keep.any():
        deepest = int(topo.depth.max())
        raise ParameterError(
            f"no circle is kept: the deepest vertex is {deepest} layers from the boundary "
            f"and --layers is {layers}; use a larger complex or fewer layers"
        )
    if cx.region is not None:
        return keep
    return largest_component(topo.edges, keep)


def largest_component(edges: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The largest connected component of the subgraph induced by ``mask`` (ties: lowest vertex)."""
    nv = len(mask)
    e = edges[mask[edges[:, 0]] & mask[edges[:, 1]]]
    g = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(nv, nv))
    _, labels = connected_components(g, directed=False)
    sizes = np.bincount(labels[mask], minlength=labels.max() + 1)
    best = int(np.argmax(sizes))
    return mask & (labels == best)
