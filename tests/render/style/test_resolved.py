"""The look is resolved once per render (``render.style.resolved``), and every writer draws the
record's colours and widths: a PNG, its SVG, a globe, the live path.

Counting: a ``ResolvedStyle`` made is one resolution, and a palette looked up by name (a read of
``palettes.PALETTES``, through which ``palette(name)`` goes) is a name re-derived. A render makes
one record and reads the palette once; the live path makes none per frame.
"""

from __future__ import annotations

import collections
import re
from dataclasses import replace

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay
from freeform.engine.complex.torus import torus_hex
from freeform.engine.design.planar import build_design, evaluate
from freeform.engine.params import Params
from freeform.export.globe import globe_image, globe_svg
from freeform.export.png import render_image, write_png
from freeform.export.svg import _fmt, design_svg, view_box
from freeform.render.gl.renderer import Target
from freeform.render.globe.view import GlobeView
from freeform.render.plane import pattern
from freeform.render.plane.live import LiveDrawing
from freeform.render.scene.compose import drawing_bounds, image_margin
from freeform.render.scene.records import to_uint8
from freeform.render.style import palettes
from freeform.render.style.look import Look
from freeform.render.style.resolved import ResolvedStyle, resolve_style

SIZE = (160, 120)


@pytest.fixture(scope="module")
def free():
    return build_design(delaunay(60, 1))


@pytest.fixture(scope="module")
def torus():
    return build_design(torus_hex((3, 4)))


@pytest.fixture
def counts(monkeypatch) -> collections.Counter:
    """Counts records made ("style") and palettes read by name ("palette")."""
    n: collections.Counter = collections.Counter()

    class Counted(dict):
        def __getitem__(self, name):
            n["palette"] += 1
            return super().__getitem__(name)

    monkeypatch.setattr(palettes, "PALETTES", Counted(palettes.PALETTES))
    made = ResolvedStyle.__init__

    def counted(self, *a, **k):
        n["style"] += 1
        made(self, *a, **k)

    monkeypatch.setattr(ResolvedStyle, "__init__", counted)
    return n


def test_the_counting_sees_a_resolution(free, counts) -> None:
    """The harness itself: resolving twice counts two records and two palette reads."""
    resolve_style(Look(), free.structure)
    resolve_style(Look(style="filled"), free.structure)
    assert counts == {"style": 2, "palette": 2}


LOOKS = [
    Look(style="lines"),
    Look(style="filled", color_by="order"),
    Look(style="interlaced", band_local=True),
    Look(style="interlaced", finish="frame", show="complex"),
    Look(style="filled", show="patch", show_mode="under"),
    Look(style="deviation"),
]


@pytest.mark.parametrize("look", LOOKS, ids=lambda k: f"{k.style}-{k.finish}-{k.show}")
def test_a_png_and_an_svg_resolve_the_look_once(ctx, free, look, counts, tmp_path) -> None:
    write_png(free, look, tmp_path / "a.png", SIZE, ctx=ctx)
    assert counts == {"style": 1, "palette": 1}
    counts.clear()
    design_svg(free, look, SIZE)
    assert counts == {"style": 1, "palette": 1}


@pytest.mark.parametrize("tile", [False, True])
def test_a_wallpaper_resolves_the_look_once(ctx, torus, tile, counts, tmp_path) -> None:
    """Stamped PNG and one period's ``<use>``s in the SVG; a tile and its pattern."""
    look = Look(style="interlaced", periods=(2, 2), tile=tile)
    write_png(torus, look, tmp_path / "w.png", SIZE, ctx=ctx)
    assert counts == {"style": 1, "palette": 1}
    counts.clear()
    design_svg(torus, look, SIZE)
    assert counts == {"style": 1, "palette": 1}


@pytest.mark.parametrize("style", ["filled", "deviation"])
def test_a_globe_resolves_the_look_once(ctx, free, style, counts) -> None:
    view = GlobeView.looking_at(SIZE, 30, 20)
    globe_image(free, Look(style=style), view, ctx)
    assert counts == {"style": 1, "palette": 1}
    counts.clear()
    globe_svg(free, Look(style=style), view)
    assert counts == {"style": 1, "palette": 1}


@pytest.mark.parametrize("style", ["interlaced", "deviation"])
def test_live_frames_resolve_nothing(ctx, free, style, counts) -> None:
    """The live path resolves at its first frame; later frames read the record."""
    s = free.structure
    frames = [evaluate(s, Params(tau=t)) for t in (0.75, 0.8, 0.85)]
    target = Target.offscreen(ctx, SIZE, 0)
    try:
        with LiveDrawing(ctx, s, Look(style=style)) as live:
            live.update(frames[0])
            view = live.view(SIZE)
            live.draw(view, target)
            assert counts == {"style": 1, "palette": 1}
            for d in frames[1:]:
                live.update(d)
                live.draw(view, target)
            assert counts == {"style": 1, "palette": 1}
    finally:
        target.release()


def test_video_frames_resolve_the_look_once(ctx, free, counts) -> None:
    """A loop's frames (plane and globe) draw with one record, resolved before the first."""
    from freeform.engine.animation import Animation
    from freeform.export.video.globe import GlobeFrames
    from freeform.export.video.loop import Frames, loop_animation

    anim = loop_animation(Animation().validated(), 2.0)
    with Frames(free, Look(style="filled"), anim, 1, 2.0, SIZE, ctx=ctx) as fr:
        fr.fix_view(np.array([0.0, 1.0]))
        for t in (0.0, 0.5, 1.0):
            fr.frame(t)
    assert fr.restructures == 0 and counts == {"style": 1, "palette": 1}
    counts.clear()
    view = GlobeView.looking_at(SIZE, 30, 20)
    with GlobeFrames(free, Look(style="deviation"), anim, 1, 2.0, view, ctx=ctx) as gf:
        for t in (0.0, 0.5, 1.0):
            gf.frame(t)
    assert counts == {"style": 1, "palette": 1}


# ------------------------------------------------------- writers draw the record's values


def _odd(style: ResolvedStyle) -> ResolvedStyle:
    """The record with colours no palette has: a green background, magenta faces, an orange
    band fill and a cyan outline or line."""
    st = style.stroke
    if st.kind == "bands":
        st = replace(st, fills=("#ff8000",), outline_color="#00c0c0")
    else:
        st = replace(st, color="#00c0c0")
    faces = None
    if style.face_colors is not None:
        faces = np.tile([1.0, 0.0, 1.0, 1.0], (len(style.face_colors), 1))
    return replace(style, background="#20a020", stroke=st, face_colors=faces)


def _has(img: np.ndarray, color: str, at_least: int = 20) -> bool:
    return int(np.all(img[..., :3] == to_uint8(color)[:3], axis=-1).sum()) >= at_least


@pytest.mark.parametrize("kind", ["filled", "interlaced"])
def test_png_and_svg_paint_the_records_colours(ctx, free, kind) -> None:
    """Given a record, both writers paint its colours, not the palette's its look names."""
    style = _odd(resolve_style(Look(style=kind, finish="none"), free.structure))
    img = render_image(free, style, (400, 400), ctx=ctx)
    svg = design_svg(free, style, (400, 400))
    line = style.stroke.outline_color if kind == "interlaced" else style.stroke.color
    painted = ["#20a020", "#ff00ff", line] + (["#ff8000"] if kind == "interlaced" else [])
    for color in painted:
        assert _has(img, color), color
        assert f'"{color}"' in svg, color
    pal = style.palette
    for color in (pal.background, *pal.kind, pal.line, pal.band_outline, *pal.band_fills):
        assert f'"{color.lower()}"' not in svg  # nothing from the palette's names


def test_png_and_svg_draw_the_records_widths(ctx, free, monkeypatch) -> None:
    """Lines: the PNG's stroke program is given the record's stroke, and the SVG's stroke
    width is that stroke at the nominal size's scale (``at_scale``); a record with lines
    twice as wide draws more ink and a stroke width twice as large."""
    look = Look(style="lines", finish="none", min_outline_px=0.0)
    base = resolve_style(look, free.structure)
    seen = []
    real = pattern.stroke_uniforms

    def spy(prog, st, scale):
        seen.append(st)
        real(prog, st, scale)

    monkeypatch.setattr(pattern, "stroke_uniforms", spy)
    ink, widths = [], []
    for k in (1.0, 2.0):
        style = replace(base, stroke=replace(base.stroke, half_width=k * base.stroke.half_width))
        seen.clear()
        img = render_image(free, style, SIZE, ctx=ctx)
        assert seen and all(st is style.stroke for st in seen)
        ink.append((np.abs(img[..., :3].astype(int) - img[0, 0, :3]).max(-1) > 40).mean())
        svg = design_svg(free, style, SIZE)
        box = view_box(drawing_bounds(free, style), image_margin(free, style))
        px = min(SIZE[0] / box[2], SIZE[1] / box[3])
        want = _fmt(max(box[2], box[3]))(2 * style.stroke.at_scale(px).half_width)
        (got,) = re.findall(r'<g id="strands"[^>]*stroke-width="([^"]+)"', svg)
        assert got == want
        widths.append(float(got))
    assert ink[1] > 1.25 * ink[0]
    assert widths[1] == pytest.approx(2 * widths[0], rel=0.05)  # the view box grew a little
