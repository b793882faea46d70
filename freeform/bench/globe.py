"""`freeform bench`, the globe's drawing rows: a turning globe of 300 and of 1,000 rosettes
(``sphere --points N``) at 1280×720 on the headless context (llvmpipe here).

Per row: the frame time of a turn (the view's rotation changes: the per-view cull, the draw
and ``finish``), median of ``FRAMES`` frames after a warm-up, with the viewer's multisampling
for the style (``render.globe.draw.globe_samples``: none); and
the τ/θ live update (``evaluate_sphere`` + the upload of the unit vectors), median of
``UPDATES``. The target is ``TARGET_FPS`` for 300 rosettes.
"""

from __future__ import annotations

import math
import time

import numpy as np

#: the frame rate asked of a 300-rosette globe at 1280×720 on llvmpipe (a smooth turn)
TARGET_FPS = 30.0
FRAMES, UPDATES = 40, 20
#: the looks measured: (style, globe_back); behind opaque faces (filled, interlaced) the back
#: hemisphere is not drawn whichever the setting
LOOKS = (("lines", "dim"), ("lines", "hide"), ("interlaced", "dim"), ("filled", "dim"))
SIZE = (1280, 720)


def bench_globe(quick: bool = False) -> list[dict]:
    """Rows: rosettes, style, msaa, frame_s (median), fps, update_s (median), meets_target."""
    from freeform.engine.design.sphere import sphere_design
    from freeform.engine.params import Params
    from freeform.render.gl.context import headless_context
    from freeform.sources import Source, load_globe

    ctx = headless_context()
    sizes = (60,) if quick else (300, 1000)
    frames, updates = (4, 3) if quick else (FRAMES, UPDATES)
    rows = []
    for n in sizes:
        d = sphere_design(load_globe(Source(complex="sphere", points=n)), Params())
        rosettes = int(np.asarray(d.structure.kept).sum())
        for style, back in LOOKS:
            frame_s, update_s, samples = _time_look(ctx, d, style, back, frames, updates)
            rows.append(
                {
                    "rosettes": rosettes,
                    "points": n,
                    "style": style,
                    "back": back,
                    "msaa": samples,
                    "size": f"{SIZE[0]}x{SIZE[1]}",
                    "frame_s": frame_s,
                    "fps": 1.0 / frame_s,
                    "update_s": update_s,
                    "meets_target": bool(n != 300 or 1.0 / frame_s >= TARGET_FPS),
                }
            )
    return rows


def _time_look(ctx, d, style: str, back: str, frames: int, updates: int):
    """(median frame s of a turn after two warm-up frames, median τ/θ update s, msaa) of the
    globe design ``d`` drawn in one look."""
    from freeform.engine.design.sphere import evaluate_sphere
    from freeform.render.gl.target import Target
    from freeform.render.globe.draw import GlobeDrawing, globe_samples, globe_straight
    from freeform.render.globe.view import GlobeView
    from freeform.render.style.look import Look

    look = Look(style=style, globe_back=back)
    samples = globe_samples(look)
    target = Target.offscreen(ctx, SIZE, samples)
    drawing = GlobeDrawing(ctx, d.structure.strands, look, straight=globe_straight(d.structure))
    try:
        drawing.update(d.geometry.points3)
        times = []
        for i in range(frames + 2):  # two warm-up frames
            view = GlobeView.looking_at(SIZE, 3.0 * i, 20.0)
            t = time.perf_counter()
            drawing.draw(view, target)
            ctx.finish()
            times.append(time.perf_counter() - t)
        up = []
        for i in range(updates):
            tau, theta = 0.75 + 0.002 * i, math.radians(70.0 + 0.1 * i)
            t = time.perf_counter()
            drawing.update(evaluate_sphere(d.structure, tau, theta).points3)
            ctx.finish()
            up.append(time.perf_counter() - t)
    finally:
        drawing.release()
        target.release()
    return float(np.median(times[2:])), float(np.median(up)), samples


def format_globe(rows) -> str:
    """The rows as a table (or the reason they were not measured)."""
    if isinstance(rows, dict) and "error" in rows:
        return f"\nglobe: not measured ({rows['error']})"
    lines = [
        "",
        f"a turning globe at {SIZE[0]}x{SIZE[1]} (target {TARGET_FPS:g} fps at 300 rosettes)",
        f"  {'rosettes':>8} {'style':>10} {'back':>5} {'msaa':>4} {'frame ms':>9} {'fps':>6} "
        f"{'τ/θ update ms':>14}",
    ]
    for r in rows:
        lines.append(
            f"  {r['rosettes']:>8} {r['style']:>10} {r.get('back', ''):>5} {r['msaa']:>4} "
            f"{1e3 * r['frame_s']:>9.1f} "
            f"{r['fps']:>6.1f} {1e3 * r['update_s']:>14.1f}"
        )
    return "\n".join(lines)


__all__ = ["TARGET_FPS", "bench_globe", "format_globe"]
