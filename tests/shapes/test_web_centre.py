"""Web centrepieces (``--centre X,Y:ORDER:web``, shapes/webs.py): the web-like sub-complex of
paper §8 set into a field, several at once as in the paper's composition."""

import numpy as np
import pytest

from freeform.engine.design.planar import build_structure
from freeform.shapes.centres import parse_centre
from freeform.shapes.make import make_delaunay
from freeform.shapes.region import RegionError
from freeform.shapes.webs import rings_for


def test_a_web_centre_is_parsed_and_named_back():
    c = parse_centre(" 0.25,0.5:24:web ")
    assert (c.x, c.y, c.order, c.kind) == (0.25, 0.5, 24, "web")
    assert parse_centre("0.25,0.5:24").kind == "graded"


@pytest.mark.parametrize("text", ["0,0:21:web", "0,0:12:web", "0,0:50:web", "0,0:24:spider"])
def test_a_web_of_an_order_it_cannot_make_is_refused(text):
    with pytest.raises(RegionError, match="--centre"):
        parse_centre(text)


def test_two_webs_in_a_field_keep_their_orders_and_rings():
    centres = ("0.3,0.35:24:web", "0.72,0.62:32:web")
    cx = make_delaunay(400, 3, "blue", centres, None).complex
    s = build_structure(cx)
    topo = cx.topology
    for text in centres:
        c = parse_centre(text)
        n = c.order // 2
        v = int(np.argmin(np.linalg.norm(cx.vertices - [c.x, c.y], axis=1)))
        assert np.allclose(cx.vertices[v], [c.x, c.y])
        assert topo.degree[v] == n
        assert s.kept[v] and s.patch.sizes[s.patch.cyclic_of_vertex[v]] == c.order
        # the first ring: n vertices of degree 5 (the centre, two in the ring, two outside)
        ring = topo.flower[topo.flower_ptr[v] : topo.flower_ptr[v + 1]]
        assert len(ring) == n and (topo.degree[ring] == 5).all()


def test_more_rings_for_higher_orders():
    assert [rings_for(n, 1.1) for n in (8, 12, 16, 24)] == sorted(
        rings_for(n, 1.1) for n in (8, 12, 16, 24)
    )
    assert rings_for(24, 1.1) > rings_for(10, 1.1)
