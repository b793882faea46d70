"""Centrepieces stand out: for every order the requested rosette's circle is at least 0.8 of
the design's median circle, its first ring is regular (equal circles at equal angles), and no
filler beside it falls back.

A vertex of degree n among equal circles has radius 1/sin(π/n) − 1 of theirs (0.41 for n = 4),
so a low order needs its neighbourhood shaped (shapes/centres.py: a graded ring, and for odd
orders fans grown round the bowtie core, shapes/graded.py); measured on the command line's
default design, the packing's own radii. An odd order's ring holds its bowties' removed
circles, smaller by their nature: its regularity is that of the circles it keeps.

Order 5 is the exception: its core is a triangle of three mutually tangent circles of degree
4 (the centre and the bowtie's a, b), and three equal such circles need their three other
neighbours 5 + 2√6 ≈ 9.9 times their size; in a design of 300 points there is no room for
neighbours that large, so its circle grows only as far as the fans allow (from 0.12 to 0.46).
"""

from __future__ import annotations

import numpy as np
import pytest

from freeform.cli.args import design_from_args
from freeform.cli.main import build_parser
from freeform.engine.pattern.fallbacks import fallback_fillers
from freeform.shapes.centres import EVEN_ORDERS, ODD_ORDERS

#: The least centre circle over the design's median circle.
LEAST = 0.8
#: A regular first ring: its circles' radii within this share of their mean (coefficient of
#: variation) and the angles between them within this share of 2π/n.
RING_SPREAD = 0.15
ANGLE_SPREAD = 0.2
#: ... and the circles an odd order's ring keeps within this share of their mean
ODD_RING_SPREAD = 0.2
#: Order 5's least centre circle (module docstring).
LEAST_5 = 0.4
ORDERS = list(EVEN_ORDERS) + list(ODD_ORDERS)


def _design(order: int):
    a = build_parser().parse_args(["export", "-o", "u.json", "--centre", f"0.5,0.5:{order}"])
    return design_from_args(a)


@pytest.mark.parametrize("order", ORDERS)
def test_the_centrepiece_is_as_large_as_an_ordinary_rosette_in_a_regular_ring(order):
    d = _design(order)
    s = d.structure
    pk, topo = s.packing, s.complex.topology
    xy = s.complex.vertices
    v = int(np.argmin(np.hypot(xy[:, 0] - 0.5, xy[:, 1] - 0.5)))  # drawn at the point
    (ours,) = [r for r in d.rosettes() if r["vertex"] == v]
    assert ours["order"] == order  # the rosette drawn is the one asked for
    med = float(np.median(pk.radii[s.kept]))
    assert pk.radii[v] >= (LEAST_5 if order == 5 else LEAST) * med, pk.radii[v] / med
    nb = topo.neighbours(v)
    r = pk.radii[nb]
    z = pk.centers[:, 0] + 1j * pk.centers[:, 1]
    if order % 2 == 0:
        assert r.std() <= RING_SPREAD * r.mean()
        a = np.sort(np.angle(z[nb] - z[v]))
        gaps = np.diff(np.r_[a, a[0] + 2 * np.pi])
        assert np.abs(gaps / (2 * np.pi / len(nb)) - 1).max() <= ANGLE_SPREAD
    else:
        kept = pk.radii[nb[s.kept[nb]]]
        assert kept.std() <= ODD_RING_SPREAD * kept.mean()
    # no filler falls back within two of its ring's circles of it
    polys = fallback_fillers(d)
    pts = s.patch.points(d.tau)
    ptr = s.patch.poly_ptr
    at = np.array([pts[ptr[g] : ptr[g + 1]].mean() for g in polys], complex)
    reach = pk.radii[v] + 2 * r.max() + 2 * med
    assert not (np.abs(at - z[v]) < reach).any()
