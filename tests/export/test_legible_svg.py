"""An SVG shown at its nominal size (its ``width``/``height``) keeps the PNG's pixel minimum
: lines and band outlines at least a pixel of that size, bands as the PNG draws them.

The SVG is parsed with svgelements, which maps the viewBox onto the nominal size, so lengths
read from it are in nominal pixels: a line's stroke width directly; a band's half-width and
its core's as the distance from a strand's centre line (at the middles of its segments) to the
nearest edge of its body and of its core.
"""

from __future__ import annotations

import io

import numpy as np
import pytest
import svgelements as se

from freeform.engine.complex.generators import delaunay
from freeform.engine.design.planar import build_design
from freeform.export.svg import design_svg
from freeform.render.scene.compose import drawing_bounds, image_margin, stroke_style
from freeform.render.scene.view import fit_view
from freeform.render.style.band_widths import CORE_PX
from freeform.render.style.look import Look

#: nominal pixels of rounding allowed on a width (numbers are written to 1e-6 of the drawing)
TOL = 1e-3


@pytest.fixture(scope="module")
def dense():
    return build_design(delaunay(300, 0, "blue"))


def _parse(text: str):
    return se.SVG.parse(io.StringIO(text))


def _stroke_widths(svg) -> list[float]:
    """The stroke widths (nominal px) of the stroked paths."""
    return [
        el.stroke_width
        for el in svg.elements()
        if isinstance(el, se.Path) and el.stroke is not None and el.stroke.value is not None
    ]


@pytest.mark.parametrize("size", [400, 900, 2400])
def test_lines_are_a_nominal_pixel_wide_at_least(dense, size) -> None:
    look = Look(style="lines", finish="none")
    widths = _stroke_widths(_parse(design_svg(dense, look, (size, size))))
    assert widths and min(widths) >= look.min_outline_px - TOL, min(widths)


def test_the_control_an_svg_without_a_size_keeps_world_widths(dense) -> None:
    """Without a nominal size there is no pixel: at 400 px the world width is under one."""
    look = Look(style="lines", finish="none")
    text = design_svg(dense, look, None)
    # the same SVG given the size afterwards: its strokes then measure under a pixel
    bw = float(text.split('viewBox="')[1].split('"')[0].split()[2])
    text = text.replace("<svg ", f'<svg width="400" height="{400}" ', 1)
    widths = _stroke_widths(_parse(text))
    assert bw > 0 and max(widths) < 0.9


def _band_profile(design, look, size):
    """Median over strand segment middles of (body half-width, core half-width) in nominal px,
    and the PNG's drawn half-width and outline at that size."""
    svg = _parse(design_svg(design, look, (size, size)))
    body, core = [], []
    for el in svg.elements():
        if isinstance(el, se.Path) and el.values.get("class") in ("outline", "band"):
            kinds = (se.Line, se.Arc, se.Close)
            segs = [
                (complex(s.start.x, s.start.y), complex(s.end.x, s.end.y))
                for s in el
                if isinstance(s, kinds) and s.start
            ]
            (body if el.values["class"] == "outline" else core).extend(segs)
    # the world -> nominal px map of the root: viewBox onto width/height
    vb = [float(v) for v in svg.values["viewBox"].split()]
    k = float(svg.values["width"]) / vb[2]
    st_ = design.structure.strands
    z = design.geometry.points
    mids, dirs = [], []
    for s in range(len(st_.ptr) - 1):
        q = z[st_.ids[st_.ptr[s] : st_.ptr[s + 1]]]
        mids.extend(0.5 * (q[1:] + q[:-1]))
        dirs.extend((q[1:] - q[:-1]).conj())  # y flipped, as the SVG's
    pick = np.random.default_rng(1).permutation(len(mids))[:300]
    mids, dirs = np.array(mids)[pick], np.array(dirs)[pick]
    px = (mids.real - vb[0]) * k + 1j * (-mids.imag - vb[1]) * k
    dirs = dirs / np.abs(dirs)

    def dist(segs):
        """Distance to the nearest edge running alongside (parallel to the strand, reaching
        past the point): a long side, not a cut or an end."""
        a = np.array([p for p, _ in segs])
        b = np.array([q for _, q in segs])
        ab = b - a
        t = ((px[:, None] - a) * ab.conj()).real / np.maximum(abs(ab) ** 2, 1e-18)
        par = np.abs((ab[None, :] * dirs[:, None].conj()).imag) < 0.05 * np.abs(ab)[None, :]
        d = np.abs(px[:, None] - (a + np.clip(t, 0, 1) * ab))
        d = np.where(par & (t > 0) & (t < 1), d, np.inf)
        return d.min(axis=1)

    st = stroke_style(design, look)
    view = fit_view(drawing_bounds(design, look), (size, size), image_margin(design, look))
    hw, o, _ = st.band_px(view.scale)
    d_core = np.median(dist(core)) if core else 0.0
    return float(np.median(dist(body))), float(d_core), hw, o


@pytest.mark.parametrize("size", [500, 900, 2400])
def test_bands_at_the_nominal_size_are_the_pngs(dense, size) -> None:
    """The band's outline is at least a nominal pixel (or, too dense for a ribbon, the band
    is all outline); a ribbon keeps its core of CORE_PX; both as wide as the PNG's."""
    look = Look(style="interlaced", finish="none", fill_faces=False)
    w_body, w_core, hw, o = _band_profile(dense, look, size)
    assert w_body == pytest.approx(hw, abs=0.05)
    if o >= hw:  # a line
        assert w_core == 0.0 and 2 * w_body >= look.min_outline_px - TOL
    else:
        assert w_body - w_core >= look.min_outline_px - 0.05
        assert 2 * w_core >= CORE_PX - 0.05
        assert w_body - w_core == pytest.approx(o, abs=0.05)
