"""Making one figure: its PNG and SVG, and the numbers measured on it.

Every picture is drawn by the project's own writers: a ``render`` or ``tuned`` figure is the
library's design saved as ``freeform render`` saves it (``library.Design.save``: ``export.png``,
``export.svg``), a ``sweep`` is ``freeform quality``'s plot (``quality.plot.sweep_plot``), and
the §7 alternatives are designs of a patch fixed at other points
(``engine.quality.variant``) drawn by the same writers in the ``deviation`` style. The numbers
come from ``engine.quality``: the mean deviation of the drawn pentagons (the paper's error), the
best τ, the rosettes' orders, the fillers whose motif fell back.
"""

from __future__ import annotations

import dataclasses
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from freeform.gallery.commands import command_lines, size_of, sweep_of
from freeform.gallery.figures import (
    TUNED,
    TUNED_FILE,
    TUNED_QUICK_RINGS,
    TUNED_RINGS,
    Figure,
)


def make_figure(fig: Figure, folder: Path, quick: bool, flags: dict[str, str]) -> dict[str, Any]:
    """Write ``ID.png`` and ``ID.svg`` of ``fig`` into ``folder``; its manifest entry (files,
    commands, numbers, seconds)."""
    t0 = time.perf_counter()
    opts = fig.options_for(quick)
    paths = [folder / f"{fig.id}.png", folder / f"{fig.id}.svg"]
    if fig.kind == "tuned":
        write_tuned_complex(folder / TUNED_FILE, quick)
        opts = {**opts, "complex": str(folder / TUNED_FILE)}
    numbers = _MAKERS[fig.kind](opts, paths, quick)
    return {
        "id": fig.id,
        "paper": fig.paper,
        "caption": fig.caption,
        "kind": fig.kind,
        "quick": quick,
        "files": [p.name for p in paths],
        "commands": command_lines(fig, quick, flags),
        "numbers": numbers,
        "seconds": round(time.perf_counter() - t0, 2),
    }


# ----------------------------------------------------------------------------- the kinds


def _render(opts: dict, paths: list[Path], quick: bool) -> dict[str, Any]:
    """A design saved as ``freeform render`` saves it; its rosettes and its error."""
    d = _design(opts)
    for p in paths:
        d.save(p, size=size_of(quick))
    return design_numbers(d)


def _sweep(opts: dict, paths: list[Path], quick: bool) -> dict[str, Any]:
    """``freeform quality --tau-sweep``: the error per τ, plotted; the best τ to 1e-5."""
    from freeform.engine.quality.deviation import best_tau, sweep_tau, tau_range
    from freeform.quality.plot import sweep_plot

    d = _design(opts)
    s = d.engine.structure
    sw = sweep_tau(s, tau_range(*sweep_of(quick)), d.params.theta)
    for p in paths:
        sweep_plot(p, sw, title=d.source.describe())
    tau, err = best_tau(s)
    at = float(np.interp(0.8, sw.value, sw.error))
    return {
        "rosettes": len(d.rosettes),
        "best_tau": round(tau, 5),
        "best_error": round(err, 6),
        "error_at_0.8": round(at, 6),
        "error_at_0.7": round(float(np.interp(0.7, sw.value, sw.error)), 6),
        "error_at_0.9": round(float(np.interp(0.9, sw.value, sw.error)), 6),
    }


def _regular(opts: dict, paths: list[Path], quick: bool) -> dict[str, Any]:
    """Regular polygons fitted in the circles (``engine.quality.regular``) against the cyclic
    ones, at the design's τ."""
    from freeform.engine.quality.deviation import filler_deviation, fillers, mean_error, report
    from freeform.engine.quality.regular import non_convex, regular_points
    from freeform.engine.quality.variant import fixed_structure, variant_design

    d = _design(opts)
    s, params = d.engine.structure, d.engine.params
    z = regular_points(s.patch, params.tau)
    variant = variant_design(fixed_structure(s, z), params)
    _draw_variant(variant, paths, quick)
    fl = fillers(s)
    cyclic, regular = report(d.engine).error, mean_error(fl, filler_deviation(fl, z))
    five = next(g for g in fl.groups if g.n == 5)
    return {
        "rosettes": len(d.rosettes),
        "tau": params.tau,
        "pentagons": int(fl.pentagon.sum()),
        "error_cyclic": round(cyclic, 6),
        "error_regular": round(regular, 6),
        "regular_over_cyclic": round(regular / cyclic, 3),
        "non_convex_cyclic": int(non_convex(s.patch.points(params.tau)[five.inst]).sum()),
        "non_convex_regular": int(non_convex(z[five.inst]).sum()),
        "fallback_cyclic": d.broken_fillers,
        "fallback_regular": int(variant.geometry.broken_fillers),
    }


def _offset(opts: dict, paths: list[Path], quick: bool) -> dict[str, Any]:
    """Cyclic polygons offset inward by the best constant distance (the paper's alternative to
    the scale), against the best scale."""
    from freeform.engine.quality.deviation import (
        best_tau,
        filler_deviation,
        fillers,
        least_error,
        mean_error,
        median_kept_radius,
        offset_patch,
    )
    from freeform.engine.quality.variant import fixed_structure, offset_star_tau, variant_design

    d = _design(opts)
    s, params = d.engine.structure, d.engine.params
    fl, r, op = fillers(s), median_kept_radius(s), offset_patch(s.patch)
    dist, err = least_error(
        lambda t: mean_error(fl, filler_deviation(fl, op.points(t * r))), 0.02, 0.6
    )
    variant = variant_design(
        fixed_structure(s, op.points(dist * r)), params, offset_star_tau(s, dist * r)
    )
    _draw_variant(variant, paths, quick)
    tau, scale_err = best_tau(s)
    return {
        "rosettes": len(d.rosettes),
        "best_d_over_r": round(dist, 4),
        "error_offset": round(err, 6),
        "best_tau": round(tau, 5),
        "error_scale": round(scale_err, 6),
        "offset_over_scale": round(err / scale_err, 3),
        "fallback_offset": int(variant.geometry.broken_fillers),
    }


def _tuned(opts: dict, paths: list[Path], quick: bool) -> dict[str, Any]:
    """The hand-tuned centrepiece, rendered from the complex file written for it."""
    d = _design(opts)
    for p in paths:
        d.save(p, size=size_of(quick))
    tuning = d.engine.structure.complex.tuning
    centre = int(tuning.vertex[0])
    ros = d.rosettes
    return {
        **design_numbers(d),
        "centre_order": int(ros["order"][ros["vertex"] == centre][0]),
        "centre_tau": float(tuning.tau[0]),
        "centre_alpha": float(tuning.alpha[0]),
    }


_MAKERS = {
    "render": _render,
    "sweep": _sweep,
    "regular": _regular,
    "offset": _offset,
    "tuned": _tuned,
}


# ----------------------------------------------------------------------------- helpers


def _design(opts: dict):
    from freeform.library.design import design

    o = dict(opts)
    return design(o.pop("complex", "delaunay"), **o)


def _draw_variant(variant, paths: list[Path], quick: bool) -> None:
    """A variant design in the ``deviation`` style, by the project's PNG and SVG writers."""
    from freeform.engine.io.atomic import atomic_write
    from freeform.export.png import write_png
    from freeform.export.svg import design_svg
    from freeform.render.style.look import Look

    look = Look(style="deviation")
    png, svg = paths
    write_png(variant, look, png, size_of(quick))
    atomic_write(svg, design_svg(variant, look, size_of(quick)))


def design_numbers(d) -> dict[str, Any]:
    """What the index shows of a design: rosettes, their orders, τ, θ, the error, the
    fallbacks, the barrels drawn as a perfect X."""
    from freeform.engine.quality.deviation import report

    orders = Counter(int(o) for o in d.rosettes["order"])
    rep = report(d.engine)
    x = d.engine.structure.x_mask
    return {
        "rosettes": len(d.rosettes),
        "orders": {str(k): orders[k] for k in sorted(orders)},
        "highest_order": max(orders) if orders else 0,
        "tau": d.params.tau,
        "theta_deg": round(d.params.theta_deg, 6),
        "error": round(rep.error, 6) if np.isfinite(rep.error) else None,
        "fallback": int(rep.broken_fillers),
        "x_barrels": int(np.count_nonzero(x)) if x is not None else 0,
    }


def write_tuned_complex(path: Path, quick: bool) -> None:
    """The tuned figure's complex file. As examples/make_centrepiece.py builds the repository's
    example: a centre and rings of 8k points at radius k, each turned by half a step against the
    one inside it, triangulated by Delaunay; the centre has degree 8 (a 16-fold rosette) and the
    rings meet in mostly degree-6 vertices (12-fold rosettes round it, as in the paper's
    figure). The centre's circle is tuned as the paper's (``complex.rosettes``)."""
    from scipy.spatial import Delaunay

    from freeform.engine.complex.triangulation import make_complex
    from freeform.engine.design.planar import build_design
    from freeform.engine.io.atomic import atomic_write
    from freeform.engine.io.encode import encode
    from freeform.engine.params import Params
    from freeform.engine.pattern.tuning import make_tuning

    rings = TUNED_QUICK_RINGS if quick else TUNED_RINGS
    pts = [np.zeros((1, 2))]
    for k in range(1, rings + 1):
        a = (np.arange(8 * k) + 0.5 * (k % 2)) * (2 * np.pi / (8 * k))
        pts.append(k * np.stack([np.cos(a), np.sin(a)], 1))
    xy = np.concatenate(pts)
    cx = make_complex(Delaunay(xy).simplices, xy, source="gallery: tuned centrepiece")
    tuned = dataclasses.replace(cx, tuning=make_tuning({0: dict(TUNED)}))
    atomic_write(path, encode(build_design(tuned, Params())))
