"""Regular tessellations {p, q} and their regular packing: every rosette a regular hyperbolic star,
congruent to every other of its order (hyperbolic invariants measured in the Poincaré disk with
the disk's own distance and angles)."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.regular import regular_tessellation, tiling_sizes
from freeform.engine.design.hyperbolic import hyperbolic_parts
from freeform.engine.errors import ParameterError
from freeform.engine.model import design_for
from freeform.engine.packing.disk import pack_disk
from freeform.engine.params import Params
from freeform.engine.pattern.hyperbolic.motifs import ANGLE_TOL
from freeform.engine.tolerances import TANGENCY_TOL

#: hyperbolic lengths and angles of congruent rosettes agree to this
CONGRUENT_TOL = 1e-9

TILINGS = [(3, 7, 4), (7, 3, 3), (4, 5, 4), (5, 4, 4)]


def dist(p, q):
    a = np.abs(p - q) ** 2
    return np.arccosh(1 + 2 * a / ((1 - np.abs(p) ** 2) * (1 - np.abs(q) ** 2)))


def angle_at(m, a, b):
    ta, tb = (a - m) / (1 - np.conj(m) * a), (b - m) / (1 - np.conj(m) * b)
    return np.abs(np.angle(ta / tb))


@pytest.fixture(scope="module", params=TILINGS, ids=lambda t: f"{t[0]},{t[1]}")
def regular(request):
    p, q, rings = request.param
    return p, q, design_for(regular_tessellation(p, q, rings), Params(geometry="disk", layers=1))


def test_the_regular_packing_is_a_packing_with_equal_radii_by_kind(regular):
    p, q, d = regular
    pk = d.structure.packing
    assert pk.angle_error < 1e-12 and pk.tangency_error < TANGENCY_TOL
    big_r, a = tiling_sizes(p, q)
    hp, _ = hyperbolic_parts(d.structure)
    rho = hp.circle_rho
    kinds = {round(float(x), 9) for x in rho}
    assert kinds <= {round(a / 2, 9), round(big_r - a / 2, 9)}


def _invariants(d):
    """Per rosette (circle): its order and the sorted hyperbolic lengths and angles of its star:
    the star points' distance from the centre, the star segments m → x, and the contact angles."""
    mt = d.structure.motifs
    hp, _ = hyperbolic_parts(d.structure)
    S = mt.n_star
    z = d.geometry.points
    inst = hp.points(d.params.tau)
    m, x = z[:S], z[S + mt.s_next]
    b = inst[d.structure.patch.nxt[mt.star_edge]]
    c = hp.circle_centre[mt.star_owner]
    table = np.stack([dist(c, z[S : 2 * S]), dist(m, x), angle_at(m, x, b)], 1)
    out = {}
    for v in np.unique(mt.star_owner):
        rows = table[mt.star_owner == v]
        out[int(v)] = (len(rows), np.sort(rows, axis=0))
    return out


def test_every_rosette_is_congruent_to_every_other_of_its_order(regular):
    p, q, d = regular
    inv = _invariants(d)
    by_order: dict[int, list] = {}
    for n, rows in inv.values():
        by_order.setdefault(n, []).append(rows)
    assert sum(len(v) for v in by_order.values()) >= 5
    for rows in by_order.values():
        ref = rows[0]
        for r in rows[1:]:
            assert np.abs(r - ref).max() < CONGRUENT_TOL
        # regular: every star point at one distance, every segment one length
        assert np.ptp(ref[:, 0]) < CONGRUENT_TOL and np.ptp(ref[:, 1]) < CONGRUENT_TOL
        assert np.abs(ref[:, 2] - d.params.theta).max() < ANGLE_TOL


def test_theta_is_exact_at_every_regular_rosette_for_other_parameters():
    d = design_for(regular_tessellation(3, 7, 4), Params(geometry="disk", tau=0.6, theta_deg=55.0))
    for _, rows in _invariants(d).values():
        assert np.abs(rows[:, 2] - d.params.theta).max() < ANGLE_TOL


def test_the_maximal_packing_is_kept_for_the_heptagonal_complex():
    from freeform.engine.complex.hyperbolic import hyperbolic_triangulation

    cx = hyperbolic_triangulation(3)
    pk = pack_disk(cx)
    b = cx.topology.boundary
    assert b.any() and np.abs(np.abs(pk.z[b]) + pk.radii[b] - 1).max() < 1e-12  # horocycles


@pytest.mark.parametrize("p, q", [(4, 4), (3, 6), (6, 3), (2, 9)])
def test_a_euclidean_or_spherical_tiling_is_refused(p, q):
    with pytest.raises(ParameterError, match="hyperbolic tessellation"):
        regular_tessellation(p, q, 2)
