"""`freeform bench`, section ``live wallpaper``: the viewer's drawing of a periodic design.

The viewer's drawing (``render.plane.live.LiveDrawing``, as ``viewer.drawing.Picture`` drives it:
its ``_cover`` restamps the window when a pan or zoom leaves it) of ``torus-hex --grid 6x6``
and ``torus-random`` (200 points, seed 1) in the interlaced style, into a 1280×720 target
with the viewer's multisampling (``drawing.samples_for``), headless, at three zooms of the
fitted camera (``ZOOMS``: in, fitted, out and the camera's ``MIN_ZOOM``), in two ways:
``composed`` (every copy of the window in the composition: the drawing before instancing)
and ``instanced`` (one period, GL instances: ``render.wallpaper.live``; from the period
texture where the periods are tiny, ``lod`` in the row). Per frame, finished
(``ctx.finish``), medians over the frames:

- ``update``: the design at the new (τ, θ) (``evaluate``) and ``drawing.update``;
- ``draw``: drawing the view into the target;
- ``frame``: the two, what a frame of the animation costs;
- ``pan``: a pan by a third of a period and its draw (the composed drawing restamps when the
  view leaves its window; the instanced one only changes its copies).

Rows: ``torus``, ``style``, ``zoom``, ``drawing``, ``periods`` (on screen, about), ``lod``
(drawn from the period texture), ``update_ms``, ``draw_ms``, ``frame_ms``, ``pan_ms``.
"""

from __future__ import annotations

import time

import numpy as np

#: zooms relative to the fitted camera: in, fitted, out, and as far out as the viewer goes
ZOOMS = (4.0, 1.0, 0.25, 0.05)
#: the composed drawing is not measured further out: at the camera's ``MIN_ZOOM`` it stamps
#: some 15,000 periods of torus-hex 6x6 and was killed out of memory (23 GB machine)
COMPOSED_MIN_ZOOM = 0.25
SIZE = (1280, 720)
TORI = (("torus-hex 6x6", "hex"), ("torus-random 200", "random"))


def _structure(which: str):
    from freeform.engine.complex.torus import torus_hex, torus_random
    from freeform.engine.design.planar import build_structure

    return build_structure(torus_hex((6, 6)) if which == "hex" else torus_random(200, 1))


def _params(i: int):
    from freeform.engine.params import Params

    return Params(tau=0.8 + 0.04 * np.sin(i / 7), theta_deg=72 + 3 * np.cos(i / 5))


def _row(ctx, structure, zoom: float, stamped: bool, frames: int, style: str) -> dict:
    from freeform.engine.design.planar import evaluate
    from freeform.render.gl.renderer import Target
    from freeform.render.plane.live import LiveDrawing
    from freeform.render.scene.view import View
    from freeform.render.style.look import Look
    from freeform.render.wallpaper.stamped import cell_area
    from freeform.viewer.drawing import Picture, samples_for

    look = Look(style=style)
    target = Target.offscreen(ctx, SIZE, samples_for(look))
    drawing = LiveDrawing(ctx, structure, look, stamped=stamped)
    picture = Picture()  # (its window logic only: ``_cover``)
    picture.drawing = drawing
    try:
        drawing.update(evaluate(structure, _params(0)))
        fit = drawing.view(SIZE)
        view = View(*SIZE, fit.scale * zoom, fit.center)
        picture._cover(view)
        drawing.draw(view, target)  # warm-up: shaders, the window's copies
        ctx.finish()
        step = np.sqrt(cell_area(structure.packing.lattice)) / 3
        upd, drw, pan = [], [], []
        for i in range(1, frames + 1):
            t0 = time.perf_counter()
            drawing.update(evaluate(structure, _params(i)))
            ctx.finish()
            t1 = time.perf_counter()
            drawing.draw(view, target)
            ctx.finish()
            t2 = time.perf_counter()
            view = View(*SIZE, view.scale, (view.center[0] + step, view.center[1] + 0.5 * step))
            picture._cover(view)
            drawing.draw(view, target)
            ctx.finish()
            t3 = time.perf_counter()
            upd.append(t1 - t0)
            drw.append(t2 - t1)
            pan.append(t3 - t2)
        shown = SIZE[0] * SIZE[1] / view.scale**2 / cell_area(structure.packing.lattice)
        lod = bool(stamped and drawing.wallpaper.from_texture)
    finally:
        drawing.release()
        target.release()
    ms = lambda v: 1e3 * float(np.median(v))  # noqa: E731
    return {
        "zoom": zoom,
        "drawing": "instanced" if stamped else "composed",
        "periods": round(shown),
        "lod": lod,
        "update_ms": ms(upd),
        "draw_ms": ms(drw),
        "frame_ms": ms(np.add(upd, drw)),
        "pan_ms": ms(pan),
    }


def bench_live_wallpaper(quick: bool = False, ctx=None, style: str = "interlaced") -> list[dict]:
    """Rows of the section (see the module docstring); ``quick``: torus-hex at zoom 1 and
    0.05 only, 2 frames."""
    from freeform.render.gl.context import headless_context

    ctx = ctx or headless_context()
    rows = []
    for name, which in TORI[:1] if quick else TORI:
        structure = _structure(which)
        for zoom in (1.0, 0.05) if quick else ZOOMS:
            for stamped in (False, True):
                if not stamped and zoom < COMPOSED_MIN_ZOOM:
                    continue
                row = _row(ctx, structure, zoom, stamped, 2 if quick else 6, style)
                rows.append({"torus": name, "style": style, **row})
    return rows


def format_live_wallpaper(rows: list[dict] | dict) -> list[str]:
    """The table lines of the section (``rows``: ``{"error": ...}`` where it could not run)."""
    if isinstance(rows, dict):
        return ["", f"live wallpaper: not measured ({rows['error']})"]
    lines = [
        "",
        f"live wallpaper: the viewer's drawing of a torus at {SIZE[0]}x{SIZE[1]} (medians, ms;"
        " texture: instanced, from the period texture)",
        f"  {'torus':>17} {'zoom':>5} {'drawing':>9} {'periods':>7} {'update':>7} {'draw':>7} "
        f"{'frame':>7} {'pan':>7}",
    ]
    for r in rows:
        kind = "texture" if r["lod"] else r["drawing"]
        lines.append(
            f"  {r['torus']:>17} {r['zoom']:>5g} {kind:>9} {r['periods']:>7} "
            f"{r['update_ms']:>7.1f} {r['draw_ms']:>7.1f} {r['frame_ms']:>7.1f} {r['pan_ms']:>7.1f}"
        )
    lines.append(f"  (composed not run below zoom {COMPOSED_MIN_ZOOM:g}: out of memory)")
    return lines


if __name__ == "__main__":
    import sys

    print("\n".join(format_live_wallpaper(bench_live_wallpaper("--quick" in sys.argv))))
