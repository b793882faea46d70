"""``--color-by order|size``: a rosette's star and petals take one colour per
order (or size rank); other faces keep their kind colour."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish.rosettes import face_rosette
from freeform.engine.pattern.strands import OTHER, STAR
from freeform.render.scene.compose import design_face_colors
from freeform.render.style.look import Look


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(150, 3, "blue"))


def test_one_colour_per_order(design) -> None:
    s = design.structure
    kinds = design_face_colors(s, Look(color_by="kind"))
    cols = design_face_colors(s, Look(color_by="order"))
    rose = face_rosette(s)
    order = np.where(rose >= 0, s.patch.sizes[s.patch.cyclic_of_vertex[np.maximum(rose, 0)]], -1)
    kind = s.strands.face_kind
    for k in (STAR, 1):
        sel = (rose >= 0) & (kind == k)
        by_order = {}
        for o, c in zip(order[sel], cols[sel], strict=True):
            by_order.setdefault(int(o), set()).add(tuple(np.round(c, 9)))
        assert all(len(v) == 1 for v in by_order.values())  # one colour per order
        assert len({next(iter(v)) for v in by_order.values()}) == len(by_order) > 1
    other = kind == OTHER
    assert np.array_equal(cols[other], kinds[other])


def test_size_ranks_rosettes(design) -> None:
    s = design.structure
    cols = design_face_colors(s, Look(color_by="size"))
    rose = face_rosette(s)
    star = (rose >= 0) & (s.strands.face_kind == STAR)
    # rosettes of different radii get different star colours, equal radii the same
    r = s.packing.radii[rose[star]]
    c = cols[star]
    i, j = np.argmin(r), np.argmax(r)
    assert not np.allclose(c[i], c[j])
