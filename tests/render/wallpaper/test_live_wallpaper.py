"""The viewer's live wallpaper of a torus (render.wallpaper.live): one period on the GPU drawn
as GL instances draws what the composed drawing (every copy of the window) draws; a τ/θ frame
uploads one period's coordinates whatever the copies on screen; a pan uploads only copies."""

import moderngl
import numpy as np
import pytest

from freeform.engine.complex.torus import torus_hex
from freeform.engine.design.planar import build_design, evaluate
from freeform.engine.params import Params
from freeform.render.gl.renderer import Target
from freeform.render.plane.live import LiveDrawing, warm_drawing
from freeform.render.scene.view import View
from freeform.render.style.look import Look
from freeform.render.wallpaper.live import LIVE_LOD_PRIMITIVES
from freeform.render.wallpaper.stamped import STAMP_FRACTION, STAMP_TOLERANCE, StampedScene
from freeform.viewer.drawing import samples_for

SIZE = (240, 180)


@pytest.fixture(scope="module")
def design():
    return build_design(torus_hex((3, 4)))


def _cover(drawing, view):
    """What ``viewer.drawing.Picture._cover`` asks for: the view grown by half its size."""
    (x0, y0), (x1, y1) = view.pixel_to_world(np.array([[0.0, view.height], [view.width, 0.0]]))
    pad = 0.5 * max(x1 - x0, y1 - y0)
    drawing.set_window((x0 - pad, y0 - pad, x1 + pad, y1 + pad))


def _draw(ctx, drawing, view, look):
    _cover(drawing, view)
    target = Target.offscreen(ctx, view.size, samples_for(look))
    try:
        drawing.draw(view, target)
        return target.read().astype(int)
    finally:
        target.release()


def _views(drawing, lattice):
    """The fitted view, zoomed in 2.5× on a point across a period boundary, zoomed out."""
    fit = drawing.view(SIZE)
    w1, w2 = (np.asarray(v, float) for v in lattice)
    across = np.asarray(fit.center) + 1.5 * w1 + 0.5 * w2  # a corner between four periods
    return [
        fit,
        View(*SIZE, 2.5 * fit.scale, tuple(across)),
        View(*SIZE, 0.6 * fit.scale, tuple(np.asarray(fit.center) - 3.3 * w2)),
    ]


def _same(a, b):
    diff = np.abs(a - b).max(axis=-1)
    return np.mean(diff > STAMP_TOLERANCE) <= STAMP_FRACTION


@pytest.mark.parametrize(
    "style,which",
    [("lines", "hex"), ("filled", "hex"), ("interlaced", "hex"), ("interlaced", "sheared")],
)
def test_instanced_pixels_equal_the_composed_drawing(ctx, design, sheared, style, which):
    """At three views (one across a period boundary) and two τ/θ frames, the instanced drawing
    equals the composed one within ``STAMP_TOLERANCE`` on all but ``STAMP_FRACTION`` of the
    pixels (anti-aliased edges of overlapping copies blended in another order)."""
    look = Look(style=style)
    design = design if which == "hex" else sheared
    s = design.structure
    frames = [design, evaluate(s, Params(tau=0.7, theta_deg=64.0))]
    with LiveDrawing(ctx, s, look) as live, LiveDrawing(ctx, s, look, stamped=False) as comp:
        live.update(design), comp.update(design)
        assert live.wallpaper is not None and comp.wallpaper is None
        views = _views(live, s.packing.lattice)
        for d in frames:
            live.update(d), comp.update(d)
            for view in views:
                assert live.wallpaper.primitives(view) <= LIVE_LOD_PRIMITIVES
                a, b = _draw(ctx, live, view, look), _draw(ctx, comp, view, look)
                assert b.std() > 10  # not blank
                assert _same(a, b)
        # a control: another frame's picture is not within the tolerance
        live.update(frames[0])
        assert not _same(_draw(ctx, live, views[0], look), _draw(ctx, comp, views[0], look))


def test_tiny_periods_are_drawn_as_the_stamped_png_draws_them(ctx, design):
    """Zoomed out past ``LIVE_LOD_PRIMITIVES`` the live drawing draws from one period's image,
    as the headless stamped render does (``lod=True``): the same pixels, and a pan at that
    scale reuses the image."""
    look = Look(style="interlaced")
    with LiveDrawing(ctx, design.structure, look) as live:
        live.update(design)
        fit = live.view((320, 240))
        view = View(320, 240, fit.scale / 12, fit.center)
        assert live.wallpaper.primitives(view) > LIVE_LOD_PRIMITIVES
        got = _draw(ctx, live, view, look)
        assert live.wallpaper.from_texture
        texture = live.wallpaper._texture
        from freeform.render.gl.offscreen import render

        scene = StampedScene(design, look, live.wallpaper.scene.window, lod=True)
        want = render(scene, (320, 240), view=view, ctx=ctx).astype(int)
        assert want.std() > 10 and _same(got, want)
        panned = View(320, 240, view.scale, (view.center[0] + 3.1, view.center[1]))
        _draw(ctx, live, panned, look)
        assert live.wallpaper._texture is texture
        _draw(ctx, live, fit, look)  # fitted: instanced again
        assert not live.wallpaper.from_texture


class _Writes:
    """Bytes written into GL buffers (``moderngl.Buffer.write``), by buffer."""

    def __init__(self, monkeypatch):
        self.by: dict[int, int] = {}
        write = moderngl.Buffer.write

        def counted(buf, data, offset=0):
            self.by[buf.glo] = self.by.get(buf.glo, 0) + memoryview(data).nbytes
            return write(buf, data, offset)

        monkeypatch.setattr(moderngl.Buffer, "write", counted)

    def take(self) -> dict[int, int]:
        out, self.by = self.by, {}
        return out


def test_a_frame_uploads_one_period_whatever_the_copies(ctx, design, monkeypatch):
    """A τ/θ update writes the same bytes with 6 or 70 copies on screen, no more than the
    period's buffers hold; the composed drawing (the control) writes at least 5× more for the
    larger window it stamps."""
    look = Look(style="interlaced")
    s = design.structure
    other = evaluate(s, Params(tau=0.74, theta_deg=70.0))
    writes = _Writes(monkeypatch)
    out = {}
    for stamped in (True, False):
        with LiveDrawing(ctx, s, look, stamped=stamped) as live:
            live.update(design)
            fit = live.view(SIZE)
            sizes = []
            for zoom in (3.0, 0.4):
                view = View(*SIZE, zoom * fit.scale, fit.center)
                _draw(ctx, live, view, look)
                if stamped:
                    sizes.append(len(live.prepared.layers[0].copies))
                writes.take()
                live.update(other if zoom == 3.0 else design)
                sizes.append(sum(writes.take().values()))
            out[stamped] = sizes
            if stamped:
                layer = live.prepared.layers[0]
                held = sum(b.size for b in (layer.strokes.buf, layer.faces.pos, layer.faces.ibo))
    (few, one_a, many, one_b), (comp_a, comp_b) = out[True], out[False]
    assert many >= 10 * few  # the copies on screen grew
    assert one_a == one_b and 0 < one_a <= held
    assert comp_b >= 5 * comp_a  # the composed drawing uploads every copy


def test_a_pan_across_a_period_needs_no_rebuild(ctx, design, monkeypatch):
    """Panning by a lattice vector and a half (across period boundaries, out of the window the
    viewer stamped) keeps the prepared period and its buffers; only the copies' buffer is
    written. Panning by a whole lattice vector draws the same picture."""
    look = Look(style="filled")
    s = design.structure
    w1 = np.asarray(s.packing.lattice[0], float)
    with LiveDrawing(ctx, s, look) as live:
        live.update(design)
        view = View(*SIZE, 2.0 * live.view(SIZE).scale, (1.0, 2.0))
        before = _draw(ctx, live, view, look)
        prepared, layer = live.prepared, live.prepared.layers[0]
        objs = [o.glo for o in layer.gl_objects()]
        writes = _Writes(monkeypatch)
        for k in (1.5, 1.0):
            pan = View(*SIZE, view.scale, tuple(np.asarray(view.center) + k * w1))
            window = live.window
            after = _draw(ctx, live, pan, look)
            assert live.window != window  # the viewer's window moved: set_window was called
            assert live.prepared is prepared and [o.glo for o in layer.gl_objects()] == objs
            assert set(writes.take()) <= {layer.instancing.buffer.glo}
        assert _same(before, after)
        assert not _same(before, _draw(ctx, live, View(*SIZE, view.scale, (1.5, 2.0)), look))


def test_deviation_keeps_its_drawing_without_a_wallpaper(ctx, design):
    with LiveDrawing(ctx, design.structure, Look(style="deviation")) as live:
        live.update(design)
        assert live.wallpaper is None and live.prepared is not None


def test_a_warmed_wallpaper_only_uploads(ctx, monkeypatch):
    """After ``warm_drawing`` (the builder thread) the first update makes no tables."""
    import freeform.render.wallpaper.live as lw

    d = build_design(torus_hex((4, 4)))
    look = Look(style="interlaced")
    warm_drawing(d.structure, look, d)
    made = []
    monkeypatch.setattr(lw, "layer_tables", lambda layer: made.append(layer))
    with LiveDrawing(ctx, d.structure, look) as live:
        live.update(d)
        assert live.wallpaper is not None
    assert made == []


def test_the_live_wallpaper_bench_rows(ctx, design):
    """The bench's rows (``viewer.bench.wallpaper``): the two drawings see the same periods;
    the instanced one draws from the period texture only far out."""
    from freeform.viewer.bench.wallpaper import _row, format_live_wallpaper

    rows = [
        _row(ctx, design.structure, z, st, 1, "lines")
        for z, st in ((1.0, False), (1.0, True), (0.05, True))
    ]
    assert rows[0]["periods"] == rows[1]["periods"] > 0
    assert [r["lod"] for r in rows] == [False, False, True]
    assert rows[2]["periods"] > 100 * rows[1]["periods"]
    assert all(r["update_ms"] > 0 and r["draw_ms"] > 0 for r in rows)
    lines = format_live_wallpaper([{"torus": "t", **r} for r in rows])
    assert len(lines) == 3 + len(rows) + 1 and "texture" in lines[-2]
