"""The ``frame`` section of ``freeform bench``: the viewer's per-frame GPU work without a window,
on the headless EGL context, so that it runs the same on a machine without a display: Mesa's
llvmpipe here, a real GPU's driver where there is one (NVIDIA's EGL: ``freeform bench --gpu``,
scripts/gpu_bench.sh).

Per frame, as the viewer does it (``viewer.drawing.Picture.update``): new coordinates for (τ, θ)
(``Model.live``) and the drawing's upload (``update+upload``), then the pattern drawn into an
RGBA8 target of the window's size, multisampled as asked and resolved, and waited for
(``pattern draw``, ``ctx.finish``). The design is the ``viewer`` section's (a blue-noise
Delaunay design of about 1,000 rosettes, interlaced with faces, the default look), fitted to
the frame; τ and θ move every frame as the live section's do. Sizes: 1280×720, 1920×1080 and
3840×2160 (quick: 640×360), each with the viewer's default samples (0) and 4× multisampling.

Rows: the ``viewer`` section's keys (``part``, ``rosettes``, ``size``, ``frames``,
``ms_median``, ``ms_p99``, ``drawing``, ``msaa``) plus ``samples`` (the same number, by the
name the viewer's flag has) and ``renderer`` (the GL renderer that drew them).
"""

from __future__ import annotations

import time

import numpy as np

#: (sizes, frames) measured; quick: a small window and a few frames
SIZES = {False: ((1280, 720), (1920, 1080), (3840, 2160)), True: ((640, 360),)}
FRAMES = {False: 30, True: 4}
#: the samples measured at each size: the viewer's default, and its ``--samples 4``
SAMPLES = (0, 4)


def bench_frame(quick: bool = False, ctx=None) -> list[dict] | str:
    """Rows (update+upload and pattern draw per size and samples); a note without GL."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.model import Model
    from freeform.engine.params import Params
    from freeform.render.errors import RenderError
    from freeform.render.gl.context import headless_context
    from freeform.render.style.look import Look
    from freeform.viewer.bench.frames import POINTS, _stats
    from freeform.viewer.drawing import DRAWING

    try:
        ctx = ctx or headless_context()
    except RenderError as e:
        return f"no OpenGL context ({e})"
    renderer = str(ctx.info.get("GL_RENDERER", "?"))
    model = Model(delaunay(POINTS[bool(quick)], seed=1), Params())
    model.settle()
    rows = []
    with DRAWING(ctx, model.structure, Look()) as drawing:
        drawing.update(model.design)
        rosettes = int(model.structure.kept.sum())
        for size in SIZES[bool(quick)]:
            for samples in SAMPLES:
                upd, drw, got = _frames(ctx, model, drawing, size, samples, FRAMES[bool(quick)])
                for part, times in (("update+upload", upd), ("pattern draw", drw)):
                    row = _stats(part, times, rosettes, size, DRAWING.__name__, got)
                    rows.append({**row, "renderer": renderer})
    return rows


def _frames(ctx, model, drawing, size, samples: int, n: int):
    """(update s, draw s, samples drawn with) of ``n`` frames after two of warm-up."""
    from freeform.engine.params import Params
    from freeform.viewer.drawing import PatternTexture

    texture = PatternTexture(ctx, size, samples)
    view = drawing.view(size)
    upd, drw = [], []
    try:
        for i in range(n + 2):
            p = Params(tau=0.8 + 0.04 * np.sin(i / 7), theta_deg=72 + 3 * np.cos(i / 5))
            t0 = time.perf_counter()
            drawing.update(model.live(p))
            ctx.finish()
            t1 = time.perf_counter()
            drawing.draw(view, texture.target)
            texture.resolve()
            ctx.finish()
            t2 = time.perf_counter()
            if i >= 2:
                upd.append(t1 - t0)
                drw.append(t2 - t1)
        return upd, drw, texture.samples
    finally:
        texture.release()


def format_frame(rows: list[dict] | str) -> list[str]:
    """The table: one line per size and samples, update+upload and draw medians (p99)."""
    if isinstance(rows, str):
        return [f"headless frame: {rows}"]
    if not rows:
        return []
    lines = [f"headless frame ({rows[0]['renderer']}, {rows[0]['rosettes']} rosettes)"]
    lines.append(f"  {'size':>10} {'samples':>7} {'update+upload ms':>17} {'draw ms':>15}")
    by = {(r["size"], r["samples"], r["part"]): r for r in rows}
    for size, samples in dict.fromkeys((r["size"], r["samples"]) for r in rows):
        u, d = by[(size, samples, "update+upload")], by[(size, samples, "pattern draw")]
        lines.append(
            f"  {size:>10} {samples:>7} {u['ms_median']:>8.1f} ({u['ms_p99']:>6.1f})"
            f" {d['ms_median']:>6.1f} ({d['ms_p99']:>6.1f})"
        )
    return lines


__all__ = ["bench_frame", "format_frame"]
