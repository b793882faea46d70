"""Per-rosette tuning: the tuned star has the requested τ and α, measured from
the drawn geometry; strands stay straight and segments inside; the file round-trips; bad
tuning names the vertex and the field."""

import dataclasses
import json

import numpy as np
import pytest
import test_motifs
from test_motifs import star_of

from freeform.engine.complex.generators import hex_lattice
from freeform.engine.design.planar import build_design
from freeform.engine.errors import DesignFileError
from freeform.engine.io.encode import design_to_dict, parse
from freeform.engine.params import Params
from freeform.engine.pattern.tuning import make_tuning
from freeform.engine.tolerances import GEOM_TOL

from helpers import point_in_polygon, seg_cross
from reference import alpha as alpha_rule  # the paper's §4.4 ratio, written out apart

# the motif suite's own straightness check, applied to a tuned design (not collected here)
straight_through_midpoints = (
    test_motifs.test_strands_run_straight_through_every_shared_edge_midpoint
)

TAU, ALPHA = 0.96, 0.75


def centre_vertex(cx):
    """An interior vertex far from the boundary (the deepest)."""
    return int(np.argmax(cx.topology.depth))


@pytest.fixture(scope="module")
def tuned():
    cx = hex_lattice((10, 10))
    v = centre_vertex(cx)
    t = make_tuning({v: {"tau": TAU, "alpha": ALPHA, "color": "#c03020"}})
    return v, build_design(dataclasses.replace(cx, tuning=t), Params(tau=0.8, theta_deg=72))


def measured(design, v):
    """(τ, α) of circle v's star, from its drawn points: the cyclic polygon's corners sit at
    τ·r from the centre, the star points on the circle of radius α·τ·r·cos(π/n)."""
    pk = design.structure.packing
    c, r = complex(*pk.centers[v]), pk.radii[v]
    poly = next(p for p in design.polygons() if p["vertex"] == v)
    q = np.array(poly["points"]) @ [1, 1j]
    tau = np.abs(q - c) / r
    _, x = star_of(design, v)
    n = len(q)
    return tau, np.abs(x - c) / (tau.mean() * r * np.cos(np.pi / n)), n


def test_the_tuned_star_has_the_requested_tau_and_alpha(tuned):
    v, d = tuned
    tau, alpha, _ = measured(d, v)
    assert np.allclose(tau, TAU, atol=GEOM_TOL)
    assert np.allclose(alpha, ALPHA, atol=GEOM_TOL)


def test_its_neighbours_keep_the_design_tau_and_the_theta_rule(tuned):
    v, d = tuned
    t = d.structure.complex.topology
    w = int(t.neighbours(v)[0])
    tau, alpha, n = measured(d, w)
    assert np.allclose(tau, 0.8, atol=GEOM_TOL)
    assert np.allclose(alpha, alpha_rule(np.radians(72), n), atol=GEOM_TOL)


def test_tuning_changes_the_star_it_names(tuned):
    """Control: the measurement can fail (an untuned design measures differently)."""
    v, d = tuned
    plain = build_design(dataclasses.replace(d.structure.complex, tuning=None))
    tau, alpha, _ = measured(plain, v)
    assert abs(tau.mean() - TAU) > 0.1 and abs(alpha.mean() - ALPHA) > 0.1


def test_strands_stay_straight_around_a_tuned_rosette(tuned):
    _, d = tuned
    assert d.geometry.broken_fillers == 0
    straight_through_midpoints(d)


def test_segments_stay_inside_their_polygons(tuned):
    _, d = tuned
    mt, patch = d.structure.motifs, d.structure.patch
    pts = patch.points(d.tau)  # the tuned τ: the patch around the rosette follows it
    seg = d.segments
    p0, p1 = seg[:, 0] + 1j * seg[:, 1], seg[:, 2] + 1j * seg[:, 3]
    scale = float(np.median(d.structure.packing.radii))
    for g in np.unique(mt.seg_poly):
        poly = pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]]
        for i in np.flatnonzero(mt.seg_poly == g):
            assert point_in_polygon((p0[i] + p1[i]) / 2, poly)
            assert not seg_cross(p0[i], p1[i], poly, np.roll(poly, -1), eps=1e-12 * scale**2).any()


def test_the_design_file_round_trips_the_tuning(tuned):
    v, d = tuned
    data = json.loads(json.dumps(design_to_dict(d)))
    assert data["complex"]["rosettes"] == {str(v): {"tau": TAU, "alpha": ALPHA, "color": "#c03020"}}
    cx, _ = parse(data, "design.json")
    assert cx.tuning == d.structure.complex.tuning
    again = build_design(cx, Params(tau=0.8))
    assert np.allclose(again.segments, d.segments, atol=GEOM_TOL)


def test_top_level_rosettes_object_is_read_too():
    cx = hex_lattice((6, 6))
    v = centre_vertex(cx)
    data = {"complex": {"faces": cx.faces.tolist()}, "rosettes": {str(v): {"tau": 0.9}}}
    got, _ = parse(data, "design.json")
    assert got.tuning.entry(v) == {"tau": 0.9}


@pytest.mark.parametrize(
    "entry, message",
    [
        ({"tau": 1.2}, "rosettes.{v}.tau: 1.2 is outside (0, 0.99]"),
        ({"tau": "big"}, "rosettes.{v}.tau: expected a number"),
        ({"alpha": 1.0}, "rosettes.{v}.alpha: 1 is outside (0, 1)"),
        ({"color": "red"}, "rosettes.{v}.color: expected '#rrggbb'"),
        ({"sharpness": 2}, "rosettes.{v}.sharpness: not a rosette field"),
    ],
)
def test_bad_tuning_names_the_vertex_and_the_field(entry, message):
    cx = hex_lattice((6, 6))
    v = centre_vertex(cx)
    data = {"complex": {"faces": cx.faces.tolist()}, "rosettes": {str(v): entry}}
    with pytest.raises(DesignFileError) as e:
        parse(data, "design.json")
    assert str(e.value).startswith("design.json: " + message.format(v=v))
    assert "\n" not in str(e.value)


def test_a_boundary_or_missing_vertex_is_refused():
    cx = hex_lattice((6, 6))
    b = int(cx.topology.boundary_cycle[0])
    for v, why in ((b, "on the boundary"), (10_000, "no vertex 10000")):
        data = {"complex": {"faces": cx.faces.tolist(), "rosettes": {str(v): {"tau": 0.9}}}}
        with pytest.raises(DesignFileError, match=f"complex.rosettes.{v}: .*{why}"):
            parse(data, "c.json")


def test_a_tuned_colour_paints_that_rosettes_faces_only(tuned):
    """The painted faces are exactly those inside the rosette's cyclic polygon, the star face
    (which holds the centre) among them."""
    from freeform.render.scene.compose import design_face_colors
    from freeform.render.scene.records import rgba
    from freeform.render.style.look import Look

    v, d = tuned
    s = d.structure
    cols = design_face_colors(s, Look(style="filled"))
    red = np.all(np.abs(cols - rgba("#c03020")) < 1e-9, axis=1)
    pk = s.packing
    c, r = complex(*pk.centers[v]), pk.radii[v]
    faces = d.faces()
    inside = np.array(
        [np.all(np.abs(np.array(f["points"]) @ [1, 1j] - c) < TAU * r + 1e-9) for f in faces]
    )
    assert red.any()
    assert np.array_equal(red, inside)
    holds_centre = [point_in_polygon(c, np.array(f["points"]) @ [1, 1j]) for f in faces]
    assert red[int(np.flatnonzero(holds_centre)[0])]


def test_tuning_beside_gadgets_keeps_strands_straight():
    """Gadget fillers take τ from several circles (the patch's extra τ terms): a tuned circle
    next to them moves them consistently."""
    from freeform.engine.complex.generators import grid_gadgets

    cx = grid_gadgets((8, 8), seed=2)
    plain = build_design(cx)
    s = plain.structure
    topo = cx.topology
    ring = topo.flower[np.isin(topo.flower_owner, cx.gadgets.square)]  # a square's neighbours
    near = sorted(set(ring.tolist()) & set(np.flatnonzero(s.kept).tolist()))
    assert near
    v = near[0]
    t = make_tuning({v: {"tau": 0.9, "alpha": 0.55}})
    d = build_design(dataclasses.replace(cx, tuning=t))
    tau, alpha, _ = measured(d, v)
    assert np.allclose(tau, 0.9, atol=GEOM_TOL) and np.allclose(alpha, 0.55, atol=GEOM_TOL)
    assert d.geometry.broken_fillers <= plain.geometry.broken_fillers
    straight_through_midpoints(d)
