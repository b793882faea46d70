"""Frame-rate measurement of the line renderer (used by ``freeform bench``; no assertions).

Timings are honest: every frame ends with ``ctx.finish()`` (or a read-back), so queued GPU work
is counted. The segments are synthetic, motif-like: short segments of similar length spread
evenly over the frame.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import moderngl
import numpy as np

from freeform.bench.sizes import ROSETTE_POINTS
from freeform.render.gl.context import headless_context
from freeform.render.gl.offscreen import renderer_for
from freeform.render.gl.renderer import Target
from freeform.render.plane.strokes import segment_strokes
from freeform.render.scene.records import Background, LineLayer, LineStyle, Scene
from freeform.render.scene.view import View


def synthetic_segments(n: int, size: tuple[int, int], seed: int = 0) -> np.ndarray:
    """``(n, 4) float64`` segments in world units = pixels of a ``size`` frame centred at 0,
    with lengths about the spacing of ``n`` evenly spread points (like a dense star pattern)."""
    rng = np.random.default_rng(seed)
    w, h = size
    spacing = np.sqrt(w * h / max(n, 1))
    mid = (rng.random((n, 2)) - 0.5) * (w, h)
    ang = rng.random(n) * np.pi
    half = 0.5 * spacing * (0.8 + 0.8 * rng.random(n))
    d = np.stack([np.cos(ang), np.sin(ang)], axis=1) * half[:, None]
    return np.concatenate([mid - d, mid + d], axis=1)


def bench_lines(
    counts: Sequence[int] = (20_000, 60_000),
    size: tuple[int, int] = (1920, 1080),
    frames: int = 30,
    width_px: float = 2.0,
    samples: int = 0,
    seed: int = 0,
    ctx: moderngl.Context | None = None,
) -> list[dict]:
    """Frames per second drawing ``n`` segments at ``size`` (each of ``counts``), off-screen.

    Returns one dict per count: ``segments``, ``size`` [W, H], ``frames``, ``fps`` and
    ``ms_per_frame`` (draw + finish), ``fps_readback`` (draw + MSAA resolve + read to numpy),
    ``renderer`` (the GL renderer string). ``samples=0`` is what ``render`` uses for a
    line-only scene (strokes compute their own coverage).
    """
    ctx = ctx or headless_context()
    renderer = renderer_for(ctx)
    target = Target.offscreen(ctx, size, samples)
    view = View(size[0], size[1], 1.0, (0.0, 0.0))
    results = []
    try:
        for n in counts:
            seg = synthetic_segments(int(n), size, seed)
            scene = Scene(
                (LineLayer(segment_strokes(seg), LineStyle(width_px, "px")),), Background("#f4efe1")
            )
            with renderer.prepare(scene) as prepared:
                renderer.draw(prepared, view, None, target)  # warm-up (shader JIT, uploads)
                ctx.finish()
                t0 = time.perf_counter()
                for _ in range(frames):
                    renderer.draw(prepared, view, None, target)
                    ctx.finish()
                draw_s = (time.perf_counter() - t0) / frames
                read_frames = max(1, frames // 3)
                t0 = time.perf_counter()
                for _ in range(read_frames):
                    renderer.draw(prepared, view, None, target)
                    target.read()
                read_s = (time.perf_counter() - t0) / read_frames
            results.append(
                {
                    "segments": int(n),
                    "size": [int(size[0]), int(size[1])],
                    "frames": frames,
                    "fps": 1.0 / draw_s,
                    "ms_per_frame": 1e3 * draw_s,
                    "fps_readback": 1.0 / read_s,
                    "samples": target.samples,
                    "renderer": str(ctx.info["GL_RENDERER"]),
                }
            )
    finally:
        target.release()
    return results


#: Delaunay point counts giving about 100 (quick), 300 and 1,000 rosettes
DESIGN_POINTS = {
    "quick": (ROSETTE_POINTS[100],),
    "full": (ROSETTE_POINTS[300], ROSETTE_POINTS[1000]),
}


def bench_designs(
    quick: bool = False,
    size: tuple[int, int] | None = None,
    frames: int | None = None,
    styles: Sequence[str] = ("lines", "filled", "interlaced"),
    ctx: moderngl.Context | None = None,
    points: Sequence[int] | None = None,
) -> list[dict]:
    """Frames per second of ``freeform.render.plane.live.LiveDrawing`` on Delaunay designs of
    ``points`` points (default :data:`DESIGN_POINTS`: about 300 and 1,000 rosettes; ``quick``:
    about 100, on a 320×180 frame), every style, two modes:

    - ``draw``: the frame's drawing only (the coordinates already on the GPU);
    - ``update+upload+draw``: a new (τ, θ) every frame: the engine's per-frame evaluation,
      the upload of the coordinates that changed, and the drawing.

    Each frame ends with ``ctx.finish()``. Rows: ``rosettes``, ``size`` [W, H], ``style``,
    ``mode``, ``fps`` (1 / median frame time), ``ms_median``, ``ms_p90``, ``frames``,
    ``segments`` (strand edges), ``instances`` (straight runs drawn), ``triangles`` (faces),
    ``renderer``.
    """
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.params import Params

    ctx = ctx or headless_context()
    size = size or ((320, 180) if quick else (1920, 1080))
    frames = frames or (3 if quick else 30)
    target = Target.offscreen(ctx, size, 0)
    # the same (τ, θ) path for every design and style
    params = [
        Params(tau=0.8 + 0.04 * np.sin(i / 7), theta_deg=72 + 3 * np.cos(i / 5))
        for i in range(frames + 1)
    ]
    rows = []
    try:
        for n in points or DESIGN_POINTS["quick" if quick else "full"]:
            s = build_structure(delaunay(n, seed=1))
            for style in styles:
                rows += _style_rows(ctx, s, style, target, params)
    finally:
        target.release()
    return rows


def _style_rows(ctx, s, style: str, target, params) -> list[dict]:
    """The two rows (``draw``, ``update+upload+draw``) of one design in one style; ``params``:
    the first frame's, then one per timed frame."""
    from freeform.engine.design.planar import evaluate
    from freeform.engine.params import Params
    from freeform.render.plane.live import LiveDrawing
    from freeform.render.style.look import Look

    st = s.strands
    common = {
        "rosettes": int(s.kept.sum()),
        "size": [int(target.size[0]), int(target.size[1])],
        "style": style,
    }
    segments = int(len(st.ids) - len(st.closed) + st.closed.sum())
    frames = len(params) - 1
    live = LiveDrawing(ctx, s, Look(style=style))
    rows = []
    try:
        live.update(evaluate(s, Params()))
        view = live.view(target.size)
        layer = live.prepared.layers[0]
        live.draw(view, target)  # warm-up: shader JIT, first uploads
        ctx.finish()
        for mode in ("draw", "update+upload+draw"):
            times = []
            for i in range(frames):
                t0 = time.perf_counter()
                if mode != "draw":
                    live.update(evaluate(s, params[i + 1]))
                live.draw(view, target)
                ctx.finish()
                times.append(time.perf_counter() - t0)
            med = float(np.median(times))
            rows.append(
                {
                    **common,
                    "mode": mode,
                    "fps": 1.0 / med,
                    "ms_median": 1e3 * med,
                    "ms_p90": 1e3 * float(np.percentile(times, 90)),
                    "frames": frames,
                    "segments": segments,
                    "instances": int(layer.count) if layer.stroke else 0,
                    "triangles": int(len(layer.triangles.tri)) if layer.faces else 0,
                    "renderer": str(ctx.info["GL_RENDERER"]),
                }
            )
    finally:
        live.release()
    return rows


def render_rows(quick: bool) -> dict:
    """The ``render`` section's keys: its rows, or none and the reason (no GL here)."""
    try:
        return {"render": bench_designs(quick=quick)}
    except Exception as e:  # noqa: BLE001 - a missing GL is reported, not fatal
        return {"render": [], "render_note": f"render benchmark skipped: {e}"}


def format_render(res: dict) -> list[str]:
    """The ``rendering`` table (or the reason it was skipped)."""
    from freeform.bench.section import rows_table

    return rows_table("rendering", res.get("render_note") or res["render"])
