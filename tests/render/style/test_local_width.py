"""``--band-width local``: bands scaled by each rosette's size, smooth across
fillers, so that small rosettes stay open."""

from __future__ import annotations

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.png import render_image
from freeform.render.scene.compose import drawing_bounds, image_margin
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look
from freeform.render.style.palettes import palette
from freeform.render.style.per_rosette import LOCAL_WIDTH_RANGE, local_width_scale


@pytest.fixture(scope="module")
def crowded():
    """Uniform points: order-8 rosettes beside order-16 ones (the case where small rosettes clog
    with bands)."""
    return build_design(delaunay(220, 13, "uniform"))


def test_the_factor_is_smooth_and_in_range(crowded) -> None:
    s = crowded.structure
    k = local_width_scale(s)
    lo, hi = LOCAL_WIDTH_RANGE
    assert k.min() >= lo - 1e-12 and k.max() <= hi + 1e-12
    assert k[s.strands.ids].min() < 0.8  # some rosettes do narrow
    # along every strand segment the factor changes by little (no steps between runs)
    st = s.strands
    a, b = st.ids[:-1], st.ids[1:]
    inner = np.ones(len(a), bool)
    inner[st.ptr[1:-1] - 1] = False
    ratio = k[b[inner]] / k[a[inner]]
    assert np.percentile(np.abs(np.log(ratio)), 99) < 0.35 and np.abs(np.log(ratio)).max() < 0.8


def test_small_rosettes_stay_open(ctx, crowded) -> None:
    """Inside the smallest rosettes' circles, less of the picture is band with local widths,
    and the large rosettes keep their bands."""
    size = (900, 900)
    pal = palette("ivory-indigo")
    s = crowded.structure
    out = {}
    for scale in ("global", "local"):
        look = Look(style="interlaced", band_local=scale == "local", fill_faces=False)
        view = fit_view(drawing_bounds(crowded, look), size, image_margin(crowded, look))
        img = render_image(crowded, look, size, ctx=ctx)[..., :3].astype(int)
        bg = to_uint8(pal.background)[:3]
        band = np.abs(img - bg).max(axis=-1) > 12
        verts = np.flatnonzero(s.kept)
        r = s.packing.radii[verts]
        small, large = verts[r <= np.percentile(r, 15)], verts[r >= np.percentile(r, 85)]
        yy, xx = np.mgrid[0 : size[1], 0 : size[0]]
        w = view.pixel_to_world(np.c_[xx.ravel() + 0.5, yy.ravel() + 0.5])
        res = []
        for group in (small, large):
            inside = np.zeros(len(w), bool)
            for v in group:
                c, rr = s.packing.centers[v], s.packing.radii[v]
                inside |= np.hypot(w[:, 0] - c[0], w[:, 1] - c[1]) < 0.8 * rr
            res.append(band.ravel()[inside].mean())
        out[scale] = res
    (g_small, g_large), (l_small, l_large) = out["global"], out["local"]
    assert l_small < 0.8 * g_small, out
    assert l_large > 0.8 * g_large, out
