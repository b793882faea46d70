"""``--color-by order|size``: a rosette's star and petals take one colour per order (or size
rank), drawn from the palette: a categorical set of its colours for orders, a ramp between its
colours for sizes; other faces keep their kind colour."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.engine.pattern.finish.rosettes import face_rosette
from freeform.engine.pattern.strands import OTHER, PETAL, STAR
from freeform.render.scene.compose import design_face_colors
from freeform.render.scene.records import rgba
from freeform.render.style.look import Look
from freeform.render.style.palettes import PALETTES, color_difference, palette_colors


@pytest.fixture(scope="module")
def design():
    return build_design(delaunay(150, 3, "blue"))


def _hex(c) -> str:
    return "#" + "".join(f"{round(float(x) * 255):02x}" for x in c[:3])


def _check_ranked(design, by: str, key_of_circle, name: str) -> list[str]:
    """Every rosette's star faces share one colour and its petals another (the star's mixed
    halfway to the background); one colour per key, a different one for each; the least key
    takes the palette's darkest colour, the greatest its lightest (its ramp's ends); other faces
    keep their kind colour. Returns the star colours from the least key to the greatest."""
    s = design.structure
    pal = PALETTES[name]
    kinds = design_face_colors(s, Look(color_by="kind", palette=name))
    cols = design_face_colors(s, Look(color_by=by, palette=name))
    rose = face_rosette(s)
    kind = s.strands.face_kind
    faces = np.flatnonzero(rose >= 0)
    assert set(kind[faces]) == {STAR, PETAL}
    bg = np.array(rgba(pal.background))[:3]
    per_key: dict = {}
    for circle in np.unique(rose[faces]):
        mine = faces[rose[faces] == circle]
        star = cols[mine[kind[mine] == STAR]]
        petal = cols[mine[kind[mine] == PETAL]]
        assert len(star) and np.ptp(star, axis=0).max() < 1e-12, circle
        assert len(petal) and np.ptp(petal, axis=0).max() < 1e-12, circle
        assert np.allclose(petal[0, :3], 0.5 * (star[0, :3] + bg), atol=1e-9)
        per_key.setdefault(float(key_of_circle[circle]), set()).add(_hex(star[0]))
    assert len(per_key) > 2 and all(len(v) == 1 for v in per_key.values())  # one per key
    ranked = [next(iter(per_key[k])) for k in sorted(per_key)]
    ends = palette_colors(pal)
    assert color_difference(ranked[0], ends[0]) < 1.0
    assert color_difference(ranked[-1], ends[-1]) < 1.0
    other = kind == OTHER
    assert other.any() and np.array_equal(cols[other], kinds[other])
    return ranked


@pytest.mark.parametrize("name", sorted(PALETTES))
def test_one_colour_per_order_from_the_palette(design, name) -> None:
    s = design.structure
    cyclic = s.patch.cyclic_of_vertex
    points = np.where(cyclic >= 0, s.patch.sizes[np.maximum(cyclic, 0)], -1)
    ranked = _check_ranked(design, "order", points, name)
    assert len(set(ranked)) == len(ranked)  # every order its own colour
    own = palette_colors(PALETTES[name])
    if len(ranked) <= len(own):  # a categorical set: the palette's own colours
        assert set(ranked) <= set(own)


def test_size_ranks_rosettes_along_the_ramp(design) -> None:
    ranked = _check_ranked(design, "size", design.structure.packing.radii, "zellige")
    assert len(set(ranked)) > 10  # a ramp: many sizes, many colours


@pytest.mark.parametrize(
    "colours", ["#1b2a49,#c9a227,#f5efe0", "#f5efe0,#c9a227,#d8b860", *sorted(PALETTES)]
)
def test_the_ramp_runs_from_dark_to_light(colours) -> None:
    """Orders and sizes read in lightness (and hue, where the palette has hues): the ramp's
    colours grow lighter, on a dark ground with light lines as on a light one (a short ramp is
    widened at its dark end, never folded back over its range; a mix of two hues may dip by a
    unit or two of L*), and neighbours differ."""
    from freeform.render.style.palettes import lab, palette, ramp

    pal = PALETTES[colours] if colours in PALETTES else palette(colours)
    steps = ramp(pal, 5)
    light = [lab(c)[0] for c in steps]
    assert all(b > a - 2.0 for a, b in zip(light[:-1], light[1:], strict=True)), (steps, light)
    assert min(color_difference(a, b) for a, b in zip(steps[:-1], steps[1:], strict=True)) > 5, (
        steps
    )
