"""An exhibition on a 16:10 screen (Xvfb 1440×900, full screen): each design fills the screen
edge to edge, its bands at least ``screen.MIN_BAND_PX`` wide, measured in the screenshot.

Measured in the pixels, not taken from the viewer: the background's share of every column and
row band of the screenshot; the bands' width by distance transform (pixels of no face's colour
and not the background's: bands, their outlines and their antialiased edges); the view's scale
from the rosettes' stars (the median distance between neighbouring stars' centroids on screen
over that between the kept circles' centres in the world), and from it ℓ on screen.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from scipy import ndimage
from scipy.spatial import cKDTree
from viewer_support import read

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.render.style.look import Look
from freeform.render.style.palettes import PALETTES
from freeform.render.style.resolved import structure_ell
from freeform.viewer.exhibition import screen

WALL = ["--exhibition", "--dt", "0.1", "--interval", "100", "--frames", "3"]
PAL = PALETTES[Look().palette]
#: column and row bands the screenshot is cut into; the most background any of them may show
BANDS, MOST_EMPTY = 20, 0.005


def _rgb(colour: str) -> np.ndarray:
    return np.array([int(colour[i : i + 2], 16) for i in (1, 3, 5)])


def _near(img: np.ndarray, colour: str, tol: int = 8) -> np.ndarray:
    return np.abs(img.astype(int) - _rgb(colour)).max(axis=2) <= tol


def _emptiest_band(img: np.ndarray) -> float:
    """The largest share of background pixels in any of BANDS column or row bands."""
    bg = _near(img, PAL.background)
    h, w = bg.shape
    cols = [bg[:, k * w // BANDS : (k + 1) * w // BANDS].mean() for k in range(BANDS)]
    rows = [bg[k * h // BANDS : (k + 1) * h // BANDS].mean() for k in range(BANDS)]
    return float(max(cols + rows))


def _band_widths(img: np.ndarray) -> np.ndarray:
    """Widths (px) of the bands along their centre lines: twice the distance transform of the
    band pixels at its ridge."""
    flat = _near(img, PAL.background)
    for colour in PAL.kind:
        flat |= _near(img, colour)
    band = ~flat
    dt = ndimage.distance_transform_edt(band)
    ridge = band & (dt >= ndimage.maximum_filter(dt, size=3))
    return 2.0 * dt[ridge]


def _star_spacing_px(img: np.ndarray) -> float:
    """The median distance between neighbouring stars' centroids (the star faces, dark)."""
    star = _near(img, PAL.kind[0])
    labels, n = ndimage.label(star)
    size = ndimage.sum(star, labels, range(1, n + 1))
    centres = np.array(ndimage.center_of_mass(star, labels, range(1, n + 1)))[size > 30]
    d, _ = cKDTree(centres).query(centres, 2)
    return float(np.median(d[:, 1]))


def _shown(r) -> str:
    (line,) = r.lines(r"exhibition: showing #1 ")
    return line


def test_an_exhibition_fills_a_16_10_screen_with_legible_bands(wide_view, tmp_path, ctx):
    r = wide_view(*WALL, "--monitor", "0", "--screenshot", "wall.png")
    assert r.returncode == 0, r.stderr
    shot = read(tmp_path / "wall.png")
    assert shot.shape == (900, 1440, 3)
    m = re.search(r"delaunay\(points=(\d+), seed=(\d+), sampler=blue, aspect=([\d.]+)\)", _shown(r))
    assert m, _shown(r)
    points, seed, aspect = int(m[1]), int(m[2]), float(m[3])
    assert aspect > 1.2  # made wider than tall, for the screen

    assert _emptiest_band(shot) <= MOST_EMPTY  # no empty sides, top or bottom
    widths = _band_widths(shot)
    assert np.percentile(widths, 25) >= screen.MIN_BAND_PX, np.percentile(widths, 25)

    design = build_design(delaunay(points, seed, aspect=aspect))
    st = design.structure
    kept = st.packing.centers[st.kept]
    world, _ = cKDTree(kept).query(kept, 2)
    scale = _star_spacing_px(shot) / np.median(world[:, 1])  # px per world unit, measured
    # ℓ on screen: at least the rule's, less 5 % for the stars' centroids as a measure
    assert structure_ell(st) * scale >= 0.95 * screen.least_ell_px(Look())

    # the controls: the same design fitted whole has wide empty sides; a dense one (the old
    # default view of 2,000 points) has bands the measure finds too narrow
    from freeform.export.png import render_image

    whole = render_image(design, Look(), (1440, 900), ctx=ctx)[..., :3]
    assert _emptiest_band(whole) > 0.5
    dense = render_image(build_design(delaunay(2000, 1)), Look(), (1440, 900), ctx=ctx)[..., :3]
    assert np.percentile(_band_widths(dense), 25) < screen.MIN_BAND_PX


def test_a_wallpaper_fills_the_screen_and_a_missing_monitor_falls_back(wide_view, tmp_path):
    """A periodic design is drawn over the whole screen at the rule's scale; ``--monitor 5``
    on a display with one monitor says so in one line and goes full screen on the primary."""
    r = wide_view(*WALL, "--complex", "torus-hex", "--monitor", "5", "--screenshot", "w.png")
    assert r.returncode == 0, r.stderr
    fallback = r"--monitor 5: no monitor 5 \(have 1: 0 \"[^\"]*\" 1440x900\); using the primary"
    assert len(r.lines(fallback)) == 1, r.stderr
    shot = read(tmp_path / "w.png")
    assert shot.shape == (900, 1440, 3)
    assert _emptiest_band(shot) <= MOST_EMPTY
    assert np.percentile(_band_widths(shot), 25) >= screen.MIN_BAND_PX


def test_the_points_given_stay_and_the_shape_is_the_screen_s(wide_view, tmp_path):
    r = wide_view(*WALL, "--points", "500", "--screenshot", "p.png")
    assert r.returncode == 0, r.stderr
    m = re.search(r"points=500, seed=1, sampler=blue, aspect=([\d.]+)", _shown(r))
    assert m and float(m[1]) > 1.2, _shown(r)
    assert _emptiest_band(read(tmp_path / "p.png")) <= MOST_EMPTY


@pytest.mark.parametrize("args", [["--aspect", "0:1"], ["--aspect", "wide"]])
def test_a_bad_aspect_is_one_line(view, args):
    r = view(*WALL, *args)
    assert r.returncode == 2
    assert r.stderr.strip().startswith("freeform: error: --aspect")
    assert len(r.stderr.strip().splitlines()) == 1, r.stderr
