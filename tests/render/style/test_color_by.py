"""``--color-by order|size``: a rosette's star and petals take one colour per
order (or size rank); other faces keep their kind colour."""

from __future__ import annotations

import colorsys

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish.rosettes import face_rosette
from freeform.engine.pattern.strands import OTHER, PETAL, STAR
from freeform.render.scene.compose import design_face_colors
from freeform.render.style.look import Look
from freeform.render.style.per_rosette import ROSETTE_HUE_SPAN


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(150, 3, "blue"))


def _hls(colors: np.ndarray) -> np.ndarray:
    """(G, 3) hue, lightness, saturation of (G, 4) colours."""
    return np.array([colorsys.rgb_to_hls(*c[:3]) for c in colors])


def _check_ranked(design, by: str, key_of_circle) -> None:
    """Every rosette's star faces share one colour and its petals another, both turned round
    the hue circle from their kind's colour by the same amount, which grows with the rosette's
    rank by ``key_of_circle`` (V,): 0 for the least key, ROSETTE_HUE_SPAN for the greatest, one
    turn per key and a different one for each; other faces keep their kind colour."""
    s = design.structure
    kinds = design_face_colors(s, Look(color_by="kind"))
    cols = design_face_colors(s, Look(color_by=by))
    rose = face_rosette(s)
    kind = s.strands.face_kind
    faces = np.flatnonzero(rose >= 0)
    assert set(kind[faces]) == {STAR, PETAL}
    hls, base = _hls(cols[faces]), _hls(kinds[faces])
    turn = (hls[:, 0] - base[:, 0] + 1e-9) % 1.0 - 1e-9
    assert np.allclose(hls[:, 1], base[:, 1], atol=1e-9)  # the lightness is the kind's
    for circle in np.unique(rose[faces]):
        mine = rose[faces] == circle
        assert np.ptp(turn[mine]) < 1e-9, circle  # the rosette's star and petals alike
        for k in (STAR, PETAL):
            own = cols[faces[mine & (kind[faces] == k)]]
            assert len(own) and np.ptp(own, axis=0).max() < 1e-12, (circle, k)
    key = key_of_circle[rose[faces]]
    levels = np.unique(key)
    assert len(levels) > 2
    per_level = np.array([turn[key == v].mean() for v in levels])
    for v in levels:
        assert np.ptp(turn[key == v]) < 1e-9, v  # one turn per key
    assert np.all(np.diff(per_level) > 1e-6)  # ranked: a greater key turns further
    assert per_level[0] == pytest.approx(0, abs=1e-9)
    assert per_level[-1] == pytest.approx(ROSETTE_HUE_SPAN)
    other = kind == OTHER
    assert other.any() and np.array_equal(cols[other], kinds[other])


def test_one_colour_per_order(design) -> None:
    s = design.structure
    cyclic = s.patch.cyclic_of_vertex
    points = np.where(cyclic >= 0, s.patch.sizes[np.maximum(cyclic, 0)] // 2, -1)
    _check_ranked(design, "order", points)  # a rosette's order: its cyclic 2n-gon's n


def test_size_ranks_rosettes(design) -> None:
    _check_ranked(design, "size", design.structure.packing.radii)
