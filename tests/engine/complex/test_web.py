"""The web-like sub-complex (engine/complex/web.py): a centre of degree n in rings of n
vertices; its rosettes' orders, and the packing's n-fold symmetry and growth outward."""

import numpy as np
import pytest

from freeform.engine.complex.web import growth, web
from freeform.engine.design.planar import build_structure
from freeform.engine.errors import ParameterError
from freeform.engine.tolerances import GEOM_TOL


@pytest.mark.parametrize("order,rings", [(8, 3), (20, 5), (48, 4)])
def test_degrees_centre_first_ring_and_middle_rings(order, rings):
    n = order // 2
    cx = web(order, rings)
    topo = cx.topology
    assert topo.n_vertices == 1 + rings * n
    assert len(cx.faces) == n * (2 * rings - 1)
    assert topo.degree[0] == n
    ring = 1 + np.arange(rings * n).reshape(rings, n)
    assert (topo.degree[ring[0]] == 5).all()
    assert (topo.degree[ring[1:-1]] == 6).all()
    assert topo.boundary[ring[-1]].all() and not topo.boundary[ring[:-1]].any()


@pytest.mark.parametrize("order", [12, 24])
def test_rosette_orders_and_the_rings_grow_outward(order):
    n, rings = order // 2, 6
    s = build_structure(web(order, rings))
    p = s.patch
    kept = np.flatnonzero(s.kept)
    orders = p.sizes[p.cyclic_of_vertex[kept]]
    assert orders[kept == 0] == [order]
    assert set(orders.tolist()) == {order, 10, 12}
    r = s.packing.radii[1:].reshape(rings, n)
    # the complex has n-fold rotational symmetry, so has the packing: equal circles per ring
    assert np.ptp(r, axis=1).max() < GEOM_TOL * r.max()
    grow = r[1 : rings - 1, 0] / r[: rings - 2, 0]  # rings away from the boundary
    assert (grow > 1).all()
    # a ring's circles touch the next ring's, turned by π/n: |g e^{iπ/n} − 1| = sin(π/n)(1 + g)
    t = np.exp(1j * np.pi / n)
    assert np.allclose(np.abs(grow * t - 1), np.sin(np.pi / n) * (1 + grow), rtol=1e-6)
    assert np.allclose(grow, growth(n), rtol=1e-6)


@pytest.mark.parametrize(
    "order,rings,msg", [(21, 5, "must be even"), (6, 5, "from 8 to 48"), (20, 2, "--rings")]
)
def test_bad_orders_and_rings_are_refused(order, rings, msg):
    with pytest.raises(ParameterError, match=msg):
        web(order, rings)
