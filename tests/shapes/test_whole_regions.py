"""Region designs keep their shape at the defaults: whole rosettes to the outline over at least
85 % of the region, every part kept, a part too narrow for a rosette named in one warning line,
holes finished like the outer edge, and a frame that follows the outline and every hole with
the pattern running into its band.

The shapes are the kinds a visual review used (tests/shapes/shapes_helpers.py): horns, a notch,
a long band, a hole, a thin rectangle, a ring.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from shapes_helpers import REVIEW, arm, region_file, ring

from freeform.cli.args import design_from_args
from freeform.cli.main import build_parser
from freeform.engine.pattern.finish.rosettes import hole_faces, pare_to_rosettes
from freeform.engine.pattern.strands import PETAL, STAR
from freeform.shapes.coverage import coverage, drawn_area, lost_warning
from freeform.shapes.region import make_region


def _design(path: str, *extra: str):
    a = build_parser().parse_args(
        ["export", "-o", "unused.json", "--complex", "region"] + ["--region", path, *extra]
    )
    return design_from_args(a)


def _region(d):
    return make_region([np.asarray(r) for r in d.structure.complex.region])


@pytest.fixture(scope="module")
def designs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("regions")
    return {name: _design(region_file(tmp, name, make())) for name, make in REVIEW.items()}


@pytest.mark.parametrize("name", list(REVIEW))
def test_whole_rosettes_cover_the_region_at_the_defaults(designs, name):
    d = designs[name]
    assert d.params.layers == 1  # a region's boundary circles sit on its outline
    p = pare_to_rosettes(d.structure)
    got = coverage(_region(d), drawn_area(d, p.face_keep))
    assert got >= 0.85, f"{name}: {got:.1%}"
    assert len(p.rosettes) >= 0.98 * d.structure.kept.sum()  # what is kept is drawn whole
    assert lost_warning(d, _region(d)) is None


def test_a_part_too_narrow_for_a_rosette_is_named_with_a_spacing_that_keeps_it(tmp_path):
    path = region_file(tmp_path, "arm", arm())
    d = _design(path, "--spacing", "0.15")
    line = lost_warning(d, _region(d), path)
    assert line is not None and "\n" not in line
    assert line.startswith(f"{path}: ") and "holds no rosette at spacing 0.15" in line
    share = float(line.split("% of the region")[0].split(": ")[-1])
    assert 10 <= share <= 25  # the arm is 2.1 of 11.1 units of area
    # the advice, taken, keeps the arm (judged independently: the drawn area along it)
    keep = float(line.split("--spacing ")[-1].split(" ")[0])
    assert keep < 0.15
    d2 = _design(path, "--spacing", str(keep))
    assert lost_warning(d2, _region(d2)) is None
    arm_box = shapely.box(3.2, 0, 8.8, 0.35)
    p = pare_to_rosettes(d2.structure)
    assert drawn_area(d2, p.face_keep).intersection(arm_box).area > 0.6 * arm_box.area


def test_a_hole_is_finished_like_the_outer_edge(tmp_path):
    """A ring at the user's spacing: the circles round the hole sit on its outline (their inner
    edges on one circle), and no face the finish keeps opens onto the hole except the petals of
    whole rosettes: the open fragments that fringed a hole are gone."""
    d = _design(region_file(tmp_path, "ring", ring()), "--spacing", "5")
    s = d.structure
    v, pk = s.complex.vertices, s.packing
    on = np.abs(np.hypot(v[:, 0], v[:, 1]) - 75.0) < 1e-6  # the hole's outline vertices
    inner = np.hypot(pk.centers[on, 0], pk.centers[on, 1]) - pk.radii[on]
    assert np.ptp(inner) < 0.5 * np.median(pk.radii[on])  # one circle, not a lumpy edge
    assert not s.kept[on].any()
    p = pare_to_rosettes(s)
    st = s.strands
    # faces that touch the hole's empty middle (share a strand point with it) are petals
    (hole,) = hole_faces(s)
    ids = st.face_ids[st.face_ptr[hole] : st.face_ptr[hole + 1]]
    face = np.repeat(np.arange(st.n_faces), np.diff(st.face_ptr))
    touching = np.unique(face[np.isin(st.face_ids, ids)])
    kept = touching[p.face_keep[touching] & (touching != hole)]
    assert len(kept) > 50
    assert np.isin(st.face_kind[kept], [STAR, PETAL]).all()
    assert not p.face_keep[hole]


@pytest.mark.parametrize("name", ["hexagram-hole", "crescent"])
def test_the_frame_follows_the_outline_and_every_hole_and_meets_the_pattern(designs, name):
    from freeform.render.scene.frame import BORDER, FARTHEST, frame_polygon
    from freeform.render.style.look import Look
    from freeform.render.style.resolved import resolve_style

    d = designs[name]
    s = d.structure
    style = resolve_style(Look(finish="frame"), s)
    pad = BORDER * style.stroke.half_width
    frame = frame_polygon(s, "auto", style.ell, pad)
    region = _region(d).polygon
    assert len(list(getattr(frame, "geoms", [frame]))) == 1
    assert len(frame.interiors) == len(region.interiors)  # a ring for every hole
    r = float(np.median(s.packing.radii[s.kept]))
    # it follows the outline: inside the region, and, away from the tips of horns and points
    # (where no disk of two circles' radii fits, nor a rosette), within FARTHEST radii of it
    # (the pattern along one arm of the hexagram stops 2.1 radii short: the band goes to it)
    assert region.buffer(1e-6 * r).contains(frame.buffer(pad))
    edge = region.boundary
    at = shapely.line_interpolate_point(edge, np.linspace(0, edge.length, 2000))
    wide = shapely.distance(region.buffer(-2 * r).buffer(2 * r), at) < 0.05 * r
    assert wide.mean() > 0.8
    off = shapely.distance(frame.boundary, at[wide])
    assert np.quantile(off, 0.95) < FARTHEST * r
    # a smooth offset along each ring, not a wavy line (the hole's ring keeps its own inset)
    for line in [region.exterior, *region.interiors]:
        at = shapely.line_interpolate_point(line, np.linspace(0, line.length, 1000))
        wide = shapely.distance(region.buffer(-2 * r).buffer(2 * r), at) < 0.05 * r
        off = shapely.distance(frame.boundary, at[wide])
        assert np.ptp(np.quantile(off, [0.05, 0.95])) < r
    # the pattern runs into the band: every point of the band's inner edge is within a band's
    # width of the pattern's faces (all of them: the frame finish draws the fringe too)
    band_in = frame.buffer(-pad).boundary
    n = int(band_in.length / (0.1 * r))
    q = shapely.line_interpolate_point(band_in, np.linspace(0, band_in.length, n))
    keep = np.ones(s.strands.n_faces, bool)
    keep[hole_faces(s)] = False
    faces = drawn_area(d, keep)
    gap = shapely.distance(faces, q)
    assert gap.max() <= 2 * pad, f"{name}: {gap.max() / (2 * pad):.2f} band widths"


def test_a_straight_edge_of_the_outline_gets_a_straight_band(designs):
    """Along one arm of the hexagram the pattern stops farther short of the outline than along
    the rest; the whole ring moves in as far as that edge asks, and the band there stays
    straight instead of following the pattern's ragged edge (which bent it by 0.08 circles'
    radii over the middle half of that edge): over the middle half of every edge its distance
    to the edge varies by less than a twentieth of a radius."""
    from freeform.render.scene.frame import BORDER, frame_polygon
    from freeform.render.style.look import Look
    from freeform.render.style.resolved import resolve_style

    s = designs["hexagram-hole"].structure
    style = resolve_style(Look(finish="frame"), s)
    frame = frame_polygon(s, "auto", style.ell, BORDER * style.stroke.half_width)
    r = float(np.median(s.packing.radii[s.kept]))
    ring = np.asarray(s.complex.region[0])
    t = np.linspace(0.25, 0.75, 400)[:, None]
    for p, q in zip(ring, np.roll(ring, -1, axis=0), strict=True):
        off = shapely.distance(frame.exterior, shapely.points(p + t * (q - p)))
        assert np.ptp(off) < 0.05 * r
