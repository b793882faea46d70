"""Periodic patterns from toroidal complexes: the generators, regularity, seamless periods."""

import numpy as np
import pytest

from freeform.engine.complex.torus import torus_hex, torus_random
from freeform.engine.complex.triangulation import make_complex
from freeform.engine.design.planar import build_design
from freeform.engine.errors import ComplexError, ParameterError
from freeform.engine.io.encode import design_to_dict
from freeform.engine.params import Params
from freeform.engine.pattern.patch import CYCLIC

from helpers import listed


def test_torus_hex_gives_equal_radii_and_exactly_regular_twelve_gons():
    d = build_design(torus_hex((6, 8)))
    pk = d.structure.packing
    assert np.abs(pk.radii - 1).max() < 1e-9
    patch = d.structure.patch
    pts = patch.points(d.params.tau)
    for g in np.flatnonzero(patch.kind == CYCLIC):
        q = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        assert len(q) == 12
        side = np.abs(np.roll(q, -1) - q)
        assert np.ptp(side) < 1e-9 and np.ptp(np.abs(q - patch.centre[g])) < 1e-9
        turn = np.angle((np.roll(q, -2) - np.roll(q, -1)) / (np.roll(q, -1) - q))
        assert np.abs(turn - np.pi / 6).max() < 1e-9


@pytest.mark.parametrize("theta", [60.0, 72.0, 80.0])
def test_torus_hex_contact_angles_equal_theta_at_every_star_point(theta):
    d = build_design(torus_hex((6, 6)), Params(theta_deg=theta))
    mt, geo = d.structure.motifs, d.geometry
    patch = d.structure.patch
    pts = patch.points(d.params.tau)
    S = mt.n_star
    m, x = geo.points[:S], geo.points[S : 2 * S]
    e = mt.star_edge  # patch edge of each star edge
    edge = pts[patch.nxt[e]] - pts[e]
    for side in (mt.s_next, mt.s_prev):
        # the star segment from x_j ends at the midpoint of edge side(j)
        line = x - m[side]
        ang = np.degrees(np.abs(np.angle(line / edge[side])))
        ang = np.minimum(ang, 180 - ang)
        assert np.abs(ang - theta).max() < 1e-9


def lattice_of(d):
    w = d.structure.packing.lattice
    return complex(*w[0]), complex(*w[1])


def mod_lattice(z, w1, w2):
    det = (np.conj(w1) * w2).imag
    a = (np.conj(z) * w2).imag / det
    b = (np.conj(w1) * z).imag / det
    return (a - np.floor(a + 1e-9)) * w1 + (b - np.floor(b + 1e-9)) * w2


@pytest.mark.parametrize("make", [lambda: torus_hex((6, 6)), lambda: torus_random(150, 3)])
def test_stamped_periods_meet_seamlessly_and_nothing_is_listed_twice(make):
    d = build_design(make())
    out = listed(design_to_dict(d, with_geometry=True))
    w1, w2 = lattice_of(d)
    scale = float(np.median(d.structure.packing.radii))
    shifts = [i * w1 + j * w2 for i in (-1, 0, 1) for j in (-1, 0, 1)]
    starts, ends = [], []
    for s in out["strands"]:
        p = np.asarray(s["points"])
        z = p[:, 0] + 1j * p[:, 1]
        if s["closed"]:
            continue
        starts.append(z[0])
        ends.append(z[-1])
    starts, ends = np.array(starts), np.array(ends)
    assert len(ends) > 0
    # every strand end meets the start of a strand in one of the neighbouring copies
    cand = (starts[None, :] + np.array(shifts)[:, None]).ravel()
    dist = np.abs(ends[:, None] - cand[None, :]).min(axis=1)
    assert dist.max() < 1e-9 * scale
    # every piece starts in the base period cell (it is listed once, in this period)
    det = (np.conj(w1) * w2).imag
    a = (np.conj(starts) * w2).imag / det
    b = (np.conj(w1) * starts).imag / det
    assert (a > -1e-9).all() and (a < 1 + 1e-9).all() and (b > -1e-9).all() and (b < 1 + 1e-9).all()
    # nothing twice: polygons, segments and crossings are distinct modulo the lattice
    cen = np.array([np.mean(np.asarray(p["points"]) @ [1, 1j]) for p in out["polygons"]])
    key = np.round(mod_lattice(cen, w1, w2) / scale * 1e6)
    assert len(np.unique(np.stack([key.real, key.imag], 1), axis=0)) == len(cen)
    seg = np.asarray(out["segments"])
    mid = mod_lattice((seg[:, 0] + seg[:, 2]) / 2 + 1j * (seg[:, 1] + seg[:, 3]) / 2, w1, w2)
    key = np.round(mid / scale * 1e6)
    assert len(np.unique(np.stack([key.real, key.imag], 1), axis=0)) == len(seg)
    cz = np.array([c["point"][0] + 1j * c["point"][1] for c in out["crossings"]])
    key = np.round(mod_lattice(cz, w1, w2) / scale * 1e6)
    assert len(np.unique(np.stack([key.real, key.imag], 1), axis=0)) == len(cz)
    assert out["packing"]["lattice"] is not None and out["complex"]["torus"] is True
    assert d.structure.strands.conflicts == 0


def test_a_torus_from_faces_alone_and_from_a_file(tmp_path):
    import json

    from freeform.cli.main import main

    faces = torus_hex((4, 4)).faces.tolist()
    cx = make_complex(faces, torus=True)
    assert build_design(cx).kept.all()
    src = tmp_path / "t.json"
    src.write_text(json.dumps({"complex": {"faces": faces, "torus": True}}))
    out = tmp_path / "o.json"
    assert main(["export", "--complex", str(src), "--with-geometry", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["packing"]["lattice"] is not None
    with pytest.raises(ComplexError, match="no boundary"):
        make_complex(faces)  # a torus must say so


def test_torus_generators_reject_tiny_sizes():
    with pytest.raises(ParameterError, match="at least 3x4"):
        torus_hex((2, 4))
    with pytest.raises(ParameterError, match="even height"):
        torus_hex((5, 5))
    with pytest.raises(ParameterError, match="at least 9"):
        torus_random(5)
