"""A hyperbolic design drawn along its geodesics (``render.scene.geodesic``): the pieces lie on
circles orthogonal to the rim, measured with the circle through a point, another and the first's
inverse (never with the code's Möbius maps)."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.hyperbolic import hyperbolic_triangulation
from freeform.engine.model import design_for
from freeform.engine.params import Params


@pytest.fixture(scope="module")
def heptagonal():
    return [design_for(hyperbolic_triangulation(4), Params(geometry="disk"))]


def _orthogonal_circle(p, q):
    """Centre and radius of the circle through p and q orthogonal to the rim: it passes through
    p's inverse 1/p̄ too (None where p, q and 0 are collinear: a diameter)."""
    r = 1 / np.conj(p)
    a, b, c = p, q, r
    d = 2 * (a.real * (b.imag - c.imag) + b.real * (c.imag - a.imag) + c.real * (a.imag - b.imag))
    ux = (
        abs(a) ** 2 * (b.imag - c.imag)
        + abs(b) ** 2 * (c.imag - a.imag)
        + abs(c) ** 2 * (a.imag - b.imag)
    ) / d
    uy = (
        abs(a) ** 2 * (c.real - b.real)
        + abs(b) ** 2 * (a.real - c.real)
        + abs(c) ** 2 * (b.real - a.real)
    ) / d
    centre = ux + 1j * uy
    return centre, abs(centre - p)


def test_every_drawn_piece_lies_on_a_circle_orthogonal_to_the_rim(heptagonal):
    from freeform.engine.pattern.hyperbolic.geodesics import (
        MAX_PIECES,
        ORTHOGONAL_TOL,
        SAGITTA,
        geodesic_points,
    )
    from freeform.render.scene.compose import finished_topology, hyperbolic_topology
    from freeform.render.style.look import Look

    d = heptagonal[0]
    net, runs, fp, fi, refinement = hyperbolic_topology(d.structure, Look())
    z = refinement.points(d.geometry.points)
    assert len(z) > len(d.geometry.points)  # segments were subdivided
    p, q, v = z[refinement.a], z[refinement.b], z[len(d.geometry.points) :]
    centre, radius = _orthogonal_circle(p, q)
    # the circle is orthogonal to the rim (|c|² = R² + 1), and each virtual point lies on it
    assert np.abs(np.abs(centre) ** 2 - radius**2 - 1).max() < 1e-9 * (radius**2).max()
    assert (np.abs(np.abs(v - centre) - radius) / radius).max() < ORTHOGONAL_TOL
    # no piece strays from its arc by more than SAGITTA of its segment's chord: the first piece
    # of each segment (at s = 1/k), its arc's midpoint against its chord's
    first = np.flatnonzero(
        np.r_[
            True, (refinement.a[1:] != refinement.a[:-1]) | (refinement.b[1:] != refinement.b[:-1])
        ]
    )
    k = np.rint(1 / refinement.s[first]).astype(int)
    p0, p1 = z[refinement.a[first]], z[refinement.b[first]]
    v0 = v[first]
    arc_mid = geodesic_points(p0, p1, 0.5 / k)
    stray = np.abs(arc_mid - (p0 + v0) / 2)
    bound = SAGITTA * np.abs(p1 - p0)
    assert (stray[k < MAX_PIECES] <= 1.01 * bound[k < MAX_PIECES]).all()
    # the crossings are the same points before and after subdivision
    st = finished_topology(d.structure, Look())[0]  # the strands the look draws
    before = st.ids[st.ptr[st.over[:, 0]] + st.over[:, 1]]
    after = net.ids[net.ptr[net.over[:, 0]] + net.over[:, 1]]
    assert np.array_equal(before, after)
    # every run between two virtual points or a point and a virtual one: none skips a vertex
    assert runs.count == len(net.ids) - (~net.closed).sum()


def _frame_points(d, model):
    from freeform.render.scene.compose import Composition, hyperbolic_topology
    from freeform.render.style.look import Look

    look = Look(model=model)
    comp = Composition(d.structure, look)
    refinement = hyperbolic_topology(d.structure, look)[4]
    return comp.frame(d)[0].points, refinement


def test_the_klein_picture_draws_every_piece_on_its_straight_chord(heptagonal):
    d = heptagonal[0]
    z, refinement = _frame_points(d, "klein")
    t = len(d.geometry.points)
    p, q, v = z[refinement.a], z[refinement.b], z[t:]
    off = np.abs(((v - p) * np.conj(q - p)).imag) / np.abs(q - p) ** 2  # distance / chord
    assert off.max() < 1e-9 and np.abs(z).max() < 1


def test_the_half_plane_picture_draws_every_piece_on_a_circle_centred_on_the_axis(heptagonal):
    d = heptagonal[0]
    z, refinement = _frame_points(d, "half-plane")
    t = len(d.geometry.points)
    p, q, v = z[refinement.a], z[refinement.b], z[t:]
    assert (z.imag > 0).all()
    # the centre on the real axis equidistant from p and q: x = (|q|² − |p|²) / (2 (q − p).real)
    x = (np.abs(q) ** 2 - np.abs(p) ** 2) / (2 * (q - p).real)
    radius = np.abs(p - x)
    assert (np.abs(np.abs(v - x) - radius) / radius).max() < 1e-9
