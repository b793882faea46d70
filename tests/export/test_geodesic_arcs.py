"""SVG arcs of hyperbolic designs: every arc command is a piece of a circle orthogonal to the rim
through its two ends, bending the way the geodesic does (its midpoint worked out in the disk's
distance, not with the writer's formulas)."""

from __future__ import annotations

import re

import numpy as np

from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
from freeform.engine.model import design_for
from freeform.engine.params import Params
from freeform.export.geodesic_arcs import geodesic_ops
from freeform.export.svg import design_svg
from freeform.render.style.look import Look


def _geodesic_midpoint(p, q):
    """The midpoint of the geodesic p q: the normalised sum of their hyperboloid vectors, read
    in the Klein disk (where it lies on the chord) and taken back to the Poincaré disk."""
    kp, kq = 2 * p / (1 + abs(p) ** 2), 2 * q / (1 + abs(q) ** 2)
    gp, gq = 1 / np.sqrt(1 - abs(kp) ** 2), 1 / np.sqrt(1 - abs(kq) ** 2)
    k = (gp * kp + gq * kq) / (gp + gq)  # the hyperboloid midpoint, projected to the Klein disk
    return k / (1 + np.sqrt(1 - abs(k) ** 2))


def test_each_arc_is_orthogonal_to_the_rim_and_bends_like_its_geodesic():
    rng = np.random.default_rng(3)
    r = 0.98 * np.sqrt(rng.random(40))
    z = r * np.exp(2j * np.pi * rng.random(40))
    ops = geodesic_ops(z, closed=False)
    assert ops[0] == ("M", complex(z[0]))
    for (kind, *rest), p, q in zip(ops[1:], z[:-1], z[1:], strict=True):
        assert kind == "A"
        radius, sweep, end = rest
        assert end == q
        mid = _geodesic_midpoint(p, q)
        # the circle the arc names: through p and q, its centre on the left of p → q for a
        # counter-clockwise sweep (1), on the right for a clockwise one
        h = np.sqrt(radius**2 - abs(q - p) ** 2 / 4)
        n = 1j * (q - p) / abs(q - p)
        c = (p + q) / 2 + (h if sweep == 1 else -h) * n
        assert abs(abs(c) ** 2 - radius**2 - 1) < 1e-9 * radius**2  # orthogonal to the rim
        assert abs(abs(mid - c) - radius) < 1e-9 * radius  # through the geodesic's midpoint


def test_a_diameter_is_a_straight_line():
    ops = geodesic_ops(np.array([-0.5 + 0j, 0.25 + 0j, 0.7 + 0j]), closed=True)
    assert [o[0] for o in ops] == ["M", "L", "L", "L", "Z"]


def test_the_svg_of_a_hyperbolic_design_draws_arcs():
    d = design_for(hyperbolic_triangulation(2), Params(geometry="disk"))
    svg = design_svg(d, Look(style="lines"))
    arcs = re.findall(r"A([-\d.e]+) \1 0 0 [01] ", svg)
    assert len(arcs) > 100
    e = design_for(hyperbolic_triangulation(2), Params(geometry="disk-euclidean"))
    assert not re.findall(r"A[-\d.e]+ [-\d.e]+ 0 0 [01] ", design_svg(e, Look(style="lines")))
