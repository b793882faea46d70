"""The ``live`` section of ``freeform bench``: what the viewer does per frame, measured.

Per frame the viewer asks the model for the design at the new (τ, θ) (``Model.live``: the
coordinates only, never a rebuild or an optimisation) and uploads it (``drawing.update``, the
viewer's drawing class). This section times exactly that, on a headless context, for:

- every style (lines, filled, interlaced, deviation) on a blue-noise Delaunay design of about
  1,000 rosettes (1,300 points, seed 1);
- auto τ (interlaced): frames draw the last optimised field shifted to the new start; the
  re-optimisation is background work and is not in the frame;
- a gadget design (interlaced; a 34×34 grid with squares and bowties, about 960 rosettes),
  where τ/θ moving across a bowtie barrel's X/PIC threshold makes the model ask for a new
  structure: that background work runs between frames, untimed, as often as the viewer's
  builder would start it at 60 frames a second (every ``REFRESH_GAP_S``), warming the new
  structure's drawing as the builder does (``builder.run_refresh``: composition, run tables,
  faces, triangles), and the frame after it pays what the viewer's would (a new drawing for
  the new structure, which then only uploads: ``ms_max``).

Each frame ends with ``ctx.finish()`` so the upload is really done. τ and θ move as the render
benchmark's do (τ = 0.8 ± 0.04, θ = 72° ± 3°). Rows: ``style``, ``tau_auto``, ``gadgets``,
``rosettes``, ``ms_median``, ``ms_max``, ``frames``.

**Stall while τ animates with auto τ** (:func:`auto_tau_stall`): the viewer's frame loop in
miniature, with a real builder thread: every frame takes finished background work
(``Model.adopt``), evaluates and uploads, hands the model's wanted work to the builder, and then
waits for the next 1/60 s tick, so the optimiser runs beside the frames as it does in the
viewer (in the builder's worker process, ``viewer/solver.py``, started before the run).
τ sweeps 0.72 … 0.88 over the run; the row gives the longest frame (``ms_max``: the stall),
the median, and how many optimised fields came back and were swapped in; then the same frames
once more with nothing handed to the builder (``ms_max_without_background``): what the
machine itself adds (on a shared machine, most of it).
"""

from __future__ import annotations

import time

import numpy as np

from freeform.engine.complex.generators import delaunay, grid_gadgets
from freeform.engine.model import Model
from freeform.engine.params import Params

#: (style, tau_auto, gadgets) of the rows, in order
CASES = (
    ("lines", False, False),
    ("filled", False, False),
    ("interlaced", False, False),
    ("deviation", False, False),
    ("interlaced", True, False),
    ("interlaced", False, True),
)
#: the designs: (Delaunay points, gadget grid) for about 1,000 rosettes; quick: about 100
SIZES = {False: (1300, (34, 34)), True: (210, (12, 12))}


def _params(i: int, tau_auto: bool) -> Params:
    return Params(
        tau=0.8 + 0.04 * np.sin(i / 7), theta_deg=72 + 3 * np.cos(i / 5), tau_auto=tau_auto
    )


def _complex(quick: bool, gadgets: bool):
    points, grid = SIZES[bool(quick)]
    return grid_gadgets(grid, seed=1) if gadgets else delaunay(points, seed=1)


class _Live:
    """A model and the viewer's drawing of it, brought up to date the way a frame does."""

    def __init__(self, ctx, model: Model, look) -> None:
        from freeform.viewer.drawing import DRAWING

        self.ctx, self.model, self.look, self.make = ctx, model, look, DRAWING
        self.drawing = DRAWING(ctx, model.structure, look)
        self.drawing.update(model.design)
        self.structure = model.structure

    def frame(self, params: Params) -> None:
        if self.model.structure is not self.structure:  # adopted background work
            self.drawing.release()
            self.drawing = self.make(self.ctx, self.model.structure, self.look)
            self.structure = self.model.structure
        self.drawing.update(self.model.live(params))
        self.ctx.finish()

    def release(self) -> None:
        self.drawing.release()


def bench_live(quick: bool = False, frames: int | None = None, ctx=None) -> list[dict]:
    """Rows of live update+upload times (see the module docstring)."""
    from freeform.render.gl.context import headless_context
    from freeform.render.style.look import Look

    ctx = ctx or headless_context()
    from freeform.viewer.builder import REFRESH_GAP_S, run_refresh

    frames = frames or (4 if quick else 40)
    gap = max(round(REFRESH_GAP_S * 60), 1)  # frames between two refreshes at 60 Hz
    rows = []
    models: dict[tuple[bool, bool], Model] = {}
    for style, tau_auto, gadgets in CASES:
        key = (tau_auto, gadgets)
        if key not in models:
            models[key] = Model(_complex(quick, gadgets), Params(tau_auto=tau_auto))
        model = models[key]
        live = _Live(ctx, model, Look(style=style))
        try:
            live.frame(_params(0, tau_auto))  # warm-up: shader JIT, first uploads
            times, last = [], -gap
            for i in range(1, frames + 1):
                t0 = time.perf_counter()
                live.frame(_params(i, tau_auto))
                times.append(time.perf_counter() - t0)
                job = model.wanted()
                if job is not None and job.restructure and i - last >= gap:
                    model.adopt(run_refresh(job, live.look))  # the builder's part: untimed
                    last = i
        finally:
            live.release()
        ms = np.asarray(times) * 1e3
        rows.append(
            {
                "style": style,
                "tau_auto": tau_auto,
                "gadgets": gadgets,
                "rosettes": int(model.structure.kept.sum()),
                "ms_median": float(np.median(ms)),
                "ms_max": float(ms.max()),
                "frames": len(ms),
            }
        )
    return rows


def auto_tau_stall(quick: bool = False, seconds: float | None = None, ctx=None) -> dict:
    """The longest frame while τ animates with auto τ, background optimiser running, and the
    same run with no background work (the machine's own jitter, for comparison); see the
    module docstring."""
    from freeform.render.gl.context import headless_context

    ctx = ctx or headless_context()
    seconds = seconds or (0.5 if quick else 3.0)
    n = max(int(seconds * 60), 2)
    with_bg, adopted, rosettes = _animate_auto_tau(ctx, quick, n, background=True)
    without, _, _ = _animate_auto_tau(ctx, quick, n, background=False)
    return {
        "style": "interlaced",
        "tau_auto": True,
        "rosettes": rosettes,
        "frames": len(with_bg),
        "ms_median": float(np.median(with_bg)),
        "ms_max": float(with_bg.max()),
        "fields_adopted": adopted,
        "ms_median_without_background": float(np.median(without)),
        "ms_max_without_background": float(without.max()),
    }


def _animate_auto_tau(ctx, quick: bool, n: int, background: bool):
    """n frames at 60 Hz with τ sweeping 0.72 … 0.88 under auto τ; returns (frame ms (n,),
    fields adopted, rosettes). Without ``background`` no work is handed on (frames draw the
    shifted first field throughout)."""
    from freeform.render.style.look import Look
    from freeform.viewer.builder import Builder, RefreshResult

    model = Model(_complex(quick, False), Params(tau=0.72, tau_auto=True))
    live = _Live(ctx, model, Look(style="interlaced"))
    builder = Builder()
    if background:
        builder.start_solver(wait=True)  # the worker process starts once per viewer: untimed
    times, adopted, sent = [], 0, None
    try:
        start = time.perf_counter()
        for i in range(n):
            t0 = time.perf_counter()
            for r in builder.poll():
                if isinstance(r, RefreshResult) and r.ok and model.adopt(r.done, False):
                    adopted += 1
            live.frame(Params(tau=0.72 + 0.16 * i / (n - 1), tau_auto=True))
            job = model.wanted()
            if background and job is not None and job is not sent:
                builder.refresh(job, live.look)
            sent = job
            times.append(time.perf_counter() - t0)
            rest = start + (i + 1) / 60 - time.perf_counter()
            if rest > 0:
                time.sleep(rest)
    finally:
        builder.close()
        live.release()
    return np.asarray(times) * 1e3, adopted, int(model.structure.kept.sum())


def live_section(quick: bool = False) -> tuple[list[dict], dict | None, str | None]:
    """(live rows, the stall row, a note why there are none): what ``freeform bench`` adds."""
    try:
        return bench_live(quick), auto_tau_stall(quick), None
    except Exception as e:  # noqa: BLE001 - a missing GL is reported, not fatal
        return [], None, f"live benchmark skipped: {type(e).__name__}: {e}"


def format_live(rows: list[dict], stall: dict | None) -> list[str]:
    """The table lines of the section."""
    lines = [
        "live update+upload per frame (Model.live + drawing.update, finished)",
        f"  {'style':>10} {'auto τ':>6} {'gadgets':>7} {'rosettes':>8} {'median ms':>10} "
        f"{'max ms':>8}",
    ]
    for r in rows:
        lines.append(
            f"  {r['style']:>10} {r['tau_auto']!s:>6} {r['gadgets']!s:>7} {r['rosettes']:>8} "
            f"{r['ms_median']:>10.2f} {r['ms_max']:>8.2f}"
        )
    plain = ("interlaced", False, False)
    ref = next(
        (r["ms_median"] for r in rows if (r["style"], r["tau_auto"], r["gadgets"]) == plain),
        None,
    )
    if ref:
        worst = max(rows, key=lambda r: r["ms_median"])
        lines.append(
            f"  slowest row / interlaced: {worst['ms_median'] / ref:.1f}× ({worst['style']}"
            f"{', auto τ' if worst['tau_auto'] else ''}{', gadgets' if worst['gadgets'] else ''})"
        )
    if stall:
        lines.append(
            f"  τ animated with auto τ, {stall['rosettes']} rosettes, {stall['frames']} frames "
            f"at 60 Hz: longest frame {stall['ms_max']:.1f} ms (median {stall['ms_median']:.2f}), "
            f"{stall['fields_adopted']} optimised fields swapped in; with no background work "
            f"{stall['ms_max_without_background']:.1f} ms "
            f"(median {stall['ms_median_without_background']:.2f})"
        )
    return lines
