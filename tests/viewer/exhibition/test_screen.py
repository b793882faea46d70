"""Designs made for the screen: the density rule, the sources it makes, and the rectangle of the
screen a design covers (viewer/exhibition/screen.py, cover.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freeform.engine.complex.sampling import ASPECTS
from freeform.engine.design.planar import build_design
from freeform.engine.limits import limit
from freeform.render.scene.compose import drawing_bounds
from freeform.render.style.look import Look
from freeform.render.style.resolved import structure_ell
from freeform.sources import GENERATORS, Source, load_any
from freeform.viewer import camera
from freeform.viewer.exhibition import screen
from freeform.viewer.exhibition.cover import coverage, largest_inside
from freeform.viewer.exhibition.playlist import Item
from freeform.viewer.exhibition.screen import Chosen, for_screen, least_ell_px

WALL = (1440, 900)  # a 16:10 screen


def test_the_rule_asks_bands_min_band_px_wide_at_their_world_width():
    look = Look()
    ell = least_ell_px(look)
    assert 2 * look.band_width * ell == pytest.approx(screen.MIN_BAND_PX)
    assert screen.MIN_BAND_PX >= 4.0  # an outline, a two-pixel core, an outline
    wide = Look(band_width=0.4, outline=0.1)  # bands twice as wide: rosettes half as far apart
    assert least_ell_px(wide) == pytest.approx(ell / 2)
    lines = Look(style="lines")
    assert lines.line_width * least_ell_px(lines) == pytest.approx(screen.MIN_LINE_PX)


def test_a_random_design_takes_the_screen_s_shape_and_density():
    src = for_screen(Source(), WALL, Look(), Chosen())
    nx, ny = screen.across(WALL, Look())
    m = 2 * screen.MARGIN_SPACINGS["random"]
    assert src.aspect == pytest.approx((nx + m) / (ny + m), rel=1e-3)
    assert src.aspect > 1.2  # wider than tall, as the screen
    assert src.points == round((nx + m) * (ny + m))
    assert src.seed == Source().seed and src.sampler == Source().sampler
    big = for_screen(Source(), (3840, 2160), Look(), Chosen())
    assert big.points > 3 * src.points  # four times the pixels, about four times the rosettes


def test_what_the_user_gave_stays_as_given():
    given = Source(points=300, aspect=2.0)
    assert for_screen(given, WALL, Look(), Chosen(aspect=False, density=False)) == given
    shaped = for_screen(Source(points=300), WALL, Look(), Chosen(density=False))
    assert shaped.points == 300 and shaped.aspect > 1.2
    square = for_screen(Source(), WALL, Look(), Chosen(aspect=False))
    assert square.aspect is None and square.points > 100
    f = Source(complex="design.json")
    assert for_screen(f, WALL, Look(), Chosen()) == f
    round_ = for_screen(Source(symmetry="d6"), WALL, Look(), Chosen())
    assert round_.aspect is None and round_.points > 100  # a group's disk: no rectangle
    load_any(round_)  # the source the exhibition makes is one the generator accepts
    item = Item(Source(complex="delaunay"), True, 0)  # a design file's item: as it is
    assert screen.made_for(WALL, Look(), Chosen())(item) is item


@pytest.mark.parametrize("name", ["hex", "square", "grid-gadgets"])
def test_a_lattice_takes_a_grid_shaped_like_the_screen(name):
    src = for_screen(Source(complex=name), WALL, Look(), Chosen())
    w, h = src.grid
    assert w > h
    tall = for_screen(Source(complex=name), (900, 1440), Look(), Chosen())
    assert tall.grid[1] > tall.grid[0]
    huge = for_screen(Source(complex=name), (65536, 4096), Look(), Chosen())
    assert huge.grid[0] * huge.grid[1] <= limit("grid_cells")


@pytest.mark.parametrize("size", [(65536, 100), (100, 65536), (1, 1)])
def test_any_screen_gives_a_design_within_the_limits(size):
    src = for_screen(Source(), size, Look(), Chosen())
    lo, hi = ASPECTS
    assert lo <= src.aspect <= hi
    assert screen.LEAST_POINTS <= src.points <= limit("points")
    GENERATORS["delaunay"].build(src)  # and it builds


def _ell_px(src: Source, size: tuple[int, int]) -> tuple[float, float]:
    """ℓ on screen, in pixels, of the design made for ``size`` fitted to its covered rectangle
    (before the zoom to the least scale), and that rectangle's share of the drawing's bounds."""
    design = build_design(GENERATORS[src.complex].build(src))
    bounds = drawing_bounds(design, Look())
    rect = coverage(design, bounds).rectangle(size[0] / size[1])
    assert rect is not None
    area = (rect[2] - rect[0]) * (rect[3] - rect[1])
    share = area / ((bounds[2] - bounds[0]) * (bounds[3] - bounds[1]))
    return structure_ell(design.structure) * size[0] / (rect[2] - rect[0]), share


@pytest.mark.parametrize("size", [WALL, (1920, 1080), (900, 1440)])
@pytest.mark.parametrize(("name", "seed"), [("delaunay", 1), ("delaunay", 2), ("hex", 1)])
def test_the_rule_makes_the_density_it_promises(size, name, seed):
    """The measured constants hold: a design made for the screen shows ℓ within a tenth below
    (the viewer zooms in that little) to a third above the least ℓ of the rule."""
    src = for_screen(Source(complex=name, seed=seed), size, Look(), Chosen())
    ell, share = _ell_px(src, size)
    least = least_ell_px(Look())
    assert 0.9 * least <= ell <= 1.35 * least, (src.describe(), ell)
    assert share > 0.45  # most of the design is on the screen


def test_the_exhibition_s_least_scale_gives_the_least_ell():
    design = build_design(GENERATORS["delaunay"].build(Source(points=500)))
    s = screen.least_scale(design, Look())
    assert structure_ell(design.structure) * s == pytest.approx(least_ell_px(Look()))


def test_the_covered_rectangle_is_all_pattern(ctx):
    """Rendered at the camera that fits the window to it, the rectangle shows no background;
    the drawing fitted whole (the control) shows wide empty sides."""
    from freeform.export.png import render_image
    from freeform.render.style.palettes import PALETTES

    look = Look()
    bg = np.array([int(PALETTES[look.palette].background[i : i + 2], 16) for i in (1, 3, 5)])
    for src in (Source(points=300, aspect=1.3), Source(complex="grid-gadgets", grid=(20, 12))):
        design = build_design(GENERATORS[src.complex].build(src))
        bounds = drawing_bounds(design, look)
        size = (480, 300)
        rect = coverage(design, bounds).rectangle(size[0] / size[1])
        cam = camera.fit(rect, size, 0.0)
        img = render_image(design, look, size, view=cam.view(size), ctx=ctx)[..., :3]
        background = np.abs(img.astype(int) - bg).max(axis=2) <= 8
        if src.complex == "grid-gadgets":  # its squares' centres are in the background colour:
            background = _open(background)  # small faces, not empty margins
        assert background.mean() == 0.0, src.describe()
        whole = render_image(design, look, size, ctx=ctx)[..., :3]
        sides = np.abs(whole[:, :24].astype(int) - bg).max(axis=2) <= 8
        assert sides.mean() > 0.5


def _open(mask: np.ndarray) -> np.ndarray:
    """The mask less whatever is narrower than 15 px (faces inside the pattern)."""
    from scipy import ndimage

    return ndimage.binary_opening(mask, np.ones((15, 15), bool))


def test_a_periodic_design_has_no_rectangle_to_find():
    design = build_design(GENERATORS["torus-hex"].build(Source(complex="torus-hex")))
    assert coverage(design, drawing_bounds(design, Look())) is None


def test_a_design_that_covers_no_large_rectangle_is_shown_whole(ctx):
    """A centrepiece (bowtie-star: a diamond) covers a rectangle of a wide screen's shape only
    when zoomed in more than MAX_COVER_ZOOM times: None, so the viewer fits it whole; unless the
    view zooms in anyway (its bands legible): then onto pattern, no background."""
    from freeform.export.png import render_image

    design = build_design(GENERATORS["bowtie-star"].build(Source(complex="bowtie-star")))
    cover = coverage(design, drawing_bounds(design, Look()))
    assert cover.rectangle(3.0) is None
    rect = cover.rectangle(3.0, zoomed=True)
    size = (600, 200)
    img = render_image(design, Look(), size, view=camera.fit(rect, size, 0.0).view(size), ctx=ctx)
    assert not _near_background(img[..., :3]).any()


def test_a_design_in_the_disk_is_shown_whole():
    import freeform as ff

    design = ff.design(complex="heptagonal", rings=3, geometry="disk").engine
    assert design.geometry_kind == "disk"
    assert coverage(design, drawing_bounds(design, Look())) is None
    assert screen.least_scale(design, Look()) == 0.0


def _near_background(img: np.ndarray) -> np.ndarray:
    from freeform.render.style.palettes import PALETTES

    bg = PALETTES[Look().palette].background
    rgb = np.array([int(bg[i : i + 2], 16) for i in (1, 3, 5)])
    return np.abs(img.astype(int) - rgb).max(axis=2) <= 8


def _brute_largest(mask: np.ndarray, aspect: float) -> int:
    best = 0
    for rows in range(1, mask.shape[0] + 1):
        cols = max(int(round(rows * aspect)), 1)
        for i in range(mask.shape[0] - rows + 1):
            for j in range(mask.shape[1] - cols + 1):
                if mask[i : i + rows, j : j + cols].all():
                    best = rows
    return best


@settings(max_examples=60, deadline=None)
@given(
    st.integers(0, 2**32 - 1),
    st.integers(3, 14),
    st.integers(3, 14),
    st.sampled_from([0.5, 1.0, 1.6, 3.0]),
)
def test_the_largest_block_is_set_and_none_larger_is(seed, rows, cols, aspect):
    rng = np.random.default_rng(seed)
    mask = rng.random((rows, cols)) < 0.85
    got = largest_inside(mask, aspect)
    best = _brute_largest(mask, aspect)
    if best == 0:
        assert got is None
        return
    i, j, r, c = got
    assert mask[i : i + r, j : j + c].all()
    assert c == max(int(round(r * aspect)), 1)
    assert r == best
