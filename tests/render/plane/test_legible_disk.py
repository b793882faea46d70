"""Bands in the Poincaré disk: ``--band-width local`` gives each rosette the look's
width in its own scale, and the disk draws that by default when ``--band-width`` is not given.

With one global width (a multiple of ℓ, the median segment, which the many small rim rosettes
set) the central rosettes' bands are hairlines; locally they are as wide, relative to their
rosette, as a plane design's.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from freeform.cli.main import main
from freeform.engine.model import design_for
from freeform.engine.params import Params
from freeform.export.png import render_image
from freeform.render import read_png
from freeform.render.scene.compose import drawing_bounds, image_margin, stroke_style
from freeform.render.scene.records import to_uint8
from freeform.render.scene.view import fit_view
from freeform.render.style.look import Look, look_after_geometry_change, look_for_geometry
from freeform.render.style.palettes import palette
from freeform.render.style.per_rosette import local_width_scale
from freeform.sources import Source, load

SIZE = (500, 500)


@pytest.fixture(scope="module")
def disk():
    cx, _ = load(Source(complex="heptagonal", rings=4))
    return design_for(cx, Params(geometry="disk", layers=1))


def _centre_band_px(ctx, design, look) -> float:
    """Pixels of band (fill or outline colour, faces unfilled) within the centre rosette's
    circle, as a fraction of the circle's pixels."""
    pal = palette(look.palette)
    img = render_image(design, look, SIZE, ctx=ctx)[..., :3].astype(int)
    view = fit_view(drawing_bounds(design, look), SIZE, image_margin(design, look))
    s = design.structure
    kept = np.flatnonzero(s.kept)
    c = kept[np.argmax(s.packing.radii[kept])]  # the centre rosette is the largest
    yy, xx = np.mgrid[0 : SIZE[1], 0 : SIZE[0]]
    w = view.pixel_to_world(np.c_[xx.ravel() + 0.5, yy.ravel() + 0.5])
    inside = np.hypot(*(w - s.packing.centers[c]).T) < s.packing.radii[c]
    bg = to_uint8(pal.background)[:3]
    band = np.abs(img.reshape(-1, 3) - bg).max(axis=-1) > 12
    return float(band[inside].mean())


def test_local_widths_open_the_disk_centre(ctx, disk) -> None:
    """The centre rosette's bands: local ones several times the global hairlines' area, and
    the local factor there is well above 1 (its ℓ is many times the rim's)."""
    g = _centre_band_px(ctx, disk, Look(fill_faces=False))
    loc = _centre_band_px(ctx, disk, Look(fill_faces=False, band_local=True))
    assert loc > 2.5 * g, (g, loc)
    s = disk.structure
    kept = np.flatnonzero(s.kept)
    c = kept[np.argmax(s.packing.radii[kept])]
    k = local_width_scale(s)
    z = disk.geometry.points
    near = np.abs(z - complex(*s.packing.centers[c])) < 0.5 * s.packing.radii[c]
    assert np.median(k[near]) > 3.0
    # and the bands there stay inside their rosette: the factor times the global half-width
    # is under a tenth of the centre circle's radius
    st = stroke_style(disk, Look())
    assert np.max(k[near]) * st.half_width < 0.1 * s.packing.radii[c]


def test_the_disk_defaults_to_local_widths_unless_given() -> None:
    assert look_for_geometry(Look(), "disk", ()).band_local
    assert not look_for_geometry(Look(), "plane", ()).band_local
    assert not look_for_geometry(Look(band_width=0.2), "disk", ("band_width",)).band_local
    # the flag's word counts as given too
    assert look_for_geometry(Look(band_local=True), "plane", ("band_local",)).band_local


def test_a_live_change_of_geometry_brings_its_widths_unless_the_user_set_them() -> None:
    # the viewer's panel: plane → disk → plane with the defaults, then with the user's choice
    disk = look_after_geometry_change(Look(), "plane", "disk")
    assert disk.band_local
    assert not look_after_geometry_change(disk, "disk", "plane").band_local
    mine = Look(band_local=True)  # local widths chosen on a plane stay on the disk
    assert look_after_geometry_change(mine, "plane", "disk").band_local
    chosen = look_after_geometry_change(Look(band_local=False), "disk", "disk")
    assert not chosen.band_local  # no change of geometry, no change of look
    # on the disk the user went back to one width: switching to the plane keeps it
    assert not look_after_geometry_change(
        replace(disk, band_local=False), "disk", "plane"
    ).band_local
    assert look_after_geometry_change(Look(), "plane", "plane") == Look()


def test_the_cli_draws_the_disk_with_local_widths_by_default(tmp_path) -> None:
    base = [
        "render",
        "--complex",
        "heptagonal",
        "--rings",
        "3",
        "--geometry",
        "disk",
        "--layers",
        "1",
        "--size",
        "240x240",
    ]
    out = {}
    for name, extra in (
        ("default", []),
        ("local", ["--band-width", "local"]),
        ("global", ["--band-width", "0.2"]),
    ):
        path = tmp_path / f"{name}.png"
        assert main([*base, *extra, "-o", str(path)]) == 0
        out[name] = read_png(path)
    assert np.array_equal(out["default"], out["local"])
    assert not np.array_equal(out["default"], out["global"])


@pytest.mark.parametrize("extra, local", [([], True), (["--band-width", "0.2"], False)])
def test_the_viewer_starts_the_disk_with_local_widths_unless_given(extra, local) -> None:
    from freeform.cli.main import build_parser
    from freeform.cli.view import app_from_args

    args = [
        "view",
        "--complex",
        "heptagonal",
        "--rings",
        "3",
        "--geometry",
        "disk",
        "--layers",
        "1",
        *extra,
    ]
    assert app_from_args(build_parser().parse_args(args)).state.look.band_local is local


def test_the_disk_svg_at_its_size_keeps_the_centre_ribbons(disk) -> None:
    """A disk SVG with local widths and a nominal size: the wide central bands keep their
    cores (the pixel rule at the global, rim-sized width would make every band a line)."""
    from freeform.export.svg import design_svg

    look = Look(band_local=True)
    text = design_svg(disk, look, SIZE)
    groups = text.count('class="strand"')
    assert groups >= 1 and text.count('class="band"') == groups
    # the control: at the SVG's nominal scale the global width is too thin for a ribbon
    vb = [float(v) for v in text.split('viewBox="')[1].split('"')[0].split()]
    k = float(text.split(' width="')[1].split('"')[0]) / vb[2]
    st = stroke_style(disk, look).at_scale(k)
    assert st.outline == st.half_width
