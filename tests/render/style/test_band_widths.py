"""Bands at any pixels per ℓ: a ribbon with a core, or a line; never two outlines
touching.

A straight band at 3° to the pixel rows (so that its edges pass through every sub-pixel
position along it) is drawn on its own fill colour, and each pixel column across it is read as
the outline's coverage ``a`` (0: the fill colour, 1: the outline colour). Invariants, at the
defaults' proportions (half-width 0.2 ℓ, outline and gap 0.05 ℓ) and several pixels per ℓ:

- a ribbon (``band_widths_px``' first two cases): each side's outline adds up to at least the
  pixel minimum (``min_px``, less a rounding level per pixel), and between the two outlines a
  pixel is the pure fill colour, the core;
- a line (the third case): the column adds up to at least a pixel of outline and holds no core.
"""

from __future__ import annotations

import re
from importlib.resources import files

import numpy as np
import pytest

from freeform.render import Background, Scene, View, render
from freeform.render.plane.layer import pattern_layer
from freeform.render.plane.runs import StrandNet
from freeform.render.scene.records import to_uint8
from freeform.render.style import band_widths as widths_mod
from freeform.render.style.band_widths import band_line_below_px, band_widths_px
from freeform.render.style.stroke import StrokeStyle

FILL, OUTLINE = "#e0c890", "#202040"
#: the outline coverage below which a pixel counts as the pure fill colour (the core)
CORE_A = 0.06
#: rounding to 8 bits: a level per pixel, summed over a side of a few pixels
LEVEL = 1.0 / 255.0


def _band(ctx, px_per_ell: float, min_px: float = 1.0):
    """The image of one straight band at 3°, ℓ = 1, and its style and view."""
    e = np.exp(1j * np.radians(3.0))
    pts = np.array([-30 * e, 30 * e], complex) + 0.37j
    net = StrandNet([0, 2], np.arange(2), [False], np.zeros((0, 2)), np.zeros((0, 2)), [0, 0])
    st = StrokeStyle(
        "bands", 0.2, outline=0.05, gap=0.05, fills=(FILL,), outline_color=OUTLINE, min_px=min_px
    )
    size = (160, 48)
    view = View(*size, px_per_ell, (0.0, 0.37))
    img = render(Scene((pattern_layer(net, pts, st),), Background(FILL)), size, view=view, ctx=ctx)[
        ..., :3
    ].astype(float)
    f, o = to_uint8(FILL)[:3].astype(float), to_uint8(OUTLINE)[:3].astype(float)
    a = np.clip(((img - f) @ (o - f)) / ((o - f) @ (o - f)), 0.0, 1.0)
    return a, st, view


def _columns(a, view, step=3):
    """For columns across the middle of the image: (outline coverage above the centre line,
    below it, the least coverage within the band's drawn half-width less the outline, the
    column's total)."""
    h, w = a.shape
    out = []
    for x in range(20, w - 20, step):
        # the centre line's row at this column (y up in the world, rows down)
        wx = (x + 0.5 - w / 2) / view.scale
        yc = h / 2 - (np.tan(np.radians(3.0)) * wx) * view.scale
        col = a[:, x]
        rows = np.arange(h) + 0.5
        up, down = col[rows < yc].sum(), col[rows >= yc].sum()
        out.append((up, down, col, rows - yc))
    return out


@pytest.mark.parametrize("px_per_ell", [5.2, 6.3, 7.7, 10.0, 16.0, 40.0])
def test_a_ribbon_has_a_core_between_outlines_a_pixel_dark(ctx, px_per_ell) -> None:
    a, st, view = _band(ctx, px_per_ell)
    hw, o, _ = st.band_px(view.scale)
    assert hw > o  # a ribbon at these scales (the rule's first two cases)
    for up, down, col, d in _columns(a, view):
        for side in (up, down):
            assert side >= st.min_px - 4 * LEVEL, (px_per_ell, up, down)
        inside = np.abs(d) < hw - o
        assert inside.any() and col[inside].min() <= CORE_A, (px_per_ell, col[np.abs(d) < hw])


@pytest.mark.parametrize("px_per_ell", [2.0, 3.0, 4.5])
def test_too_dense_for_a_ribbon_is_a_line(ctx, px_per_ell) -> None:
    a, st, view = _band(ctx, px_per_ell)
    assert st.half_width * view.scale < band_line_below_px(st.min_px)
    for up, down, col, d in _columns(a, view):
        assert up + down >= st.min_px - 4 * LEVEL
        # no core (not a pale band on the faces): a line at least a pixel wide covers at least
        # half of the pixel its centre line passes through
        assert col[np.argmin(np.abs(d))] >= 0.5 - LEVEL


def test_the_control_world_widths_lose_the_core(ctx) -> None:
    """Without the rule (world widths, the outline widened to a pixel as before it), a band
    of 2 × 1.3 px is two outlines touching: no column has a core pixel."""
    _, _, view = _band(ctx, 6.5, min_px=0.0)
    st1 = StrokeStyle(
        "bands", 0.2, outline=1.0 / 6.5, gap=0.05, fills=(FILL,), outline_color=OUTLINE
    )
    net = StrandNet([0, 2], np.arange(2), [False], np.zeros((0, 2)), np.zeros((0, 2)), [0, 0])
    e = np.exp(1j * np.radians(3.0))
    pts = np.array([-30 * e, 30 * e], complex) + 0.37j
    img = render(
        Scene((pattern_layer(net, pts, st1),), Background(FILL)), (160, 48), view=view, ctx=ctx
    )[..., :3].astype(float)
    f, o = to_uint8(FILL)[:3].astype(float), to_uint8(OUTLINE)[:3].astype(float)
    a1 = np.clip(((img - f) @ (o - f)) / ((o - f) @ (o - f)), 0.0, 1.0)
    cores = [col[np.abs(d) < 1.3].min() <= CORE_A for _, _, col, d in _columns(a1, view)]
    assert not any(cores)
    # and the same band under the rule keeps one
    a2, _, _ = _band(ctx, 6.5)
    cores = [col[np.abs(d) < 1.0].min() <= CORE_A for _, _, col, d in _columns(a2, view)]
    assert all(cores)


def test_the_rule_is_continuous_where_a_ribbon_widens_and_monotone() -> None:
    """At the first case's edge the widened ribbon is the same; the drawn width never
    shrinks as the world width grows (a zoom never thins a band)."""
    m = 1.0
    edge = 0.5 * (2 * m + widths_mod.CORE_PX)
    lo, hi = band_widths_px(edge - 1e-9, edge / 4, 0.1, m), band_widths_px(edge, edge / 4, 0.1, m)
    assert np.allclose(lo[:2], hi[:2], atol=1e-6)
    hws = np.linspace(0.1, 20, 400)
    drawn = [band_widths_px(h, h / 4, h / 4, m)[0] for h in hws]
    assert np.all(np.diff(drawn) >= -1e-12)
    # widened by RIBBON_GROWTH at most
    assert max(d / h for d, h in zip(drawn, hws, strict=True) if d != max(h, m / 2)) <= (
        widths_mod.RIBBON_GROWTH + 1e-9
    )


def test_the_shaders_use_the_same_constants() -> None:
    """stroke.glsl's RIBBON_GROWTH and CORE_PX are render/plane/pattern.py's."""
    src = files("freeform.shaders").joinpath("stroke.glsl").read_text()
    for name in ("RIBBON_GROWTH", "CORE_PX"):
        m = re.search(rf"#define {name} ([0-9.]+)", src)
        assert m and float(m.group(1)) == getattr(widths_mod, name), name


@pytest.mark.parametrize("px_per_ell", [5.2, 7.7])
def test_a_widened_ribbon_keeps_its_crossings_and_ends(ctx, px_per_ell) -> None:
    """Two bands crossing at right angles, widened (the rule's second case): along the over
    band's centre line the core runs whole through the crossing; along the under band's, an
    outline pixel separates its core from the over band's; each open end is closed by the
    outline across it."""
    c = 0.37 + 0.21j
    pts = np.array([c - 4, c, c + 4, c - 4j, c, c + 4j])
    net = StrandNet([0, 3, 6], np.arange(6), [False, False], [[0, 1]], [[1, 1]], [0, 1, 0] * 2)
    st = StrokeStyle(
        "bands", 0.2, outline=0.05, gap=0.05, fills=(FILL,), outline_color=OUTLINE, min_px=1.0
    )
    view = View(64, 64, px_per_ell, (c.real, c.imag))
    hw, o, _ = st.band_px(view.scale)
    assert hw > 1.2 * st.half_width * view.scale  # widened
    img = render(
        Scene((pattern_layer(net, pts, st),), Background("#ffffff")), (64, 64), view=view, ctx=ctx
    )[..., :3].astype(float)
    f, ol = to_uint8(FILL)[:3].astype(float), to_uint8(OUTLINE)[:3].astype(float)
    a = np.clip(((img - f) @ (ol - f)) / ((ol - f) @ (ol - f)), 0.0, 1.0)
    is_fill = np.abs(img - f).max(axis=-1) <= 255 * CORE_A

    def px(z):
        p = view.world_to_pixel(np.array([[z.real, z.imag]]))[0]
        return int(np.floor(p[1])), int(np.floor(p[0]))

    # a pixel row / column through the core: the one whose centre is nearest the centre line
    r0, c0 = px(c)
    row = [is_fill[r0, px(c + t)[1]] for t in np.linspace(-3.5, 3.5, 60)]
    assert all(row), "the over band's core is cut at the crossing"
    along_under = a[:, c0]
    rows = [px(c + 1j * t)[0] for t in np.linspace(0.3 + hw / view.scale, 3.5, 40)]
    assert all(is_fill[r, c0] for r in rows[len(rows) // 4 :]), "the under band lost its core"
    # between the under band's core and the over band's (its centre row r0): an outline pixel
    top = min(rows)
    seg = along_under[min(top, r0) : max(top, r0) + 1]
    assert seg.max() >= 0.5, seg
    for end in (c - 4, c + 4, c - 4j, c + 4j):
        r, k = px(end - 0.5 * (end - c) / abs(end - c) / view.scale)
        assert a[r, k] >= 0.5, ("an open end without its outline", end)
