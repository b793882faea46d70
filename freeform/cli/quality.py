"""`freeform quality [design options] --tau-sweep A:B:STEP [--json FILE] [-o PLOT.png]`
(docs/formats.md, the README): the mean filler deviation from regularity per τ, and more.

- always: the design's error at its own τ and its motif fallback count;
- ``--tau auto``: also the per-polygon τ optimisation against its start (error, fallback count
  before and after, the field's range and smoothness, time);
- ``--tau-sweep A:B:STEP``: the table over τ (error, every filler's mean, fallback count), the
  best τ; ``--json`` writes ``{"tau": [...], "error": [...], ...}``; ``-o`` the plot;
- ``--offset-sweep A:B:STEP``: the paper's alternative, every cyclic polygon offset inward by a
  constant d, with d in units of the median kept circle radius.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import TYPE_CHECKING

from freeform.cli.args import params_from_args, source_from_args
from freeform.engine.errors import ParameterError, show
from freeform.engine.io.atomic import check_output
from freeform.engine.limits import check

if TYPE_CHECKING:
    import numpy as np

MEASURE = {
    "name": "Zabrodsky continuous symmetry measure against the regular n-gon",
    "normalisation": "rms",
    "formula": "S = 1 - |Z1|^2 / (n * sum |z_j - centroid|^2), Z1 = sum z_j exp(-2 pi i j / n)",
    "error": "mean of S over the drawn pentagons",
}


def parse_range(text: str, flag: str, lo: float, hi: float) -> np.ndarray:
    """'A:B:STEP' → (T,) values a, a + step, …, b (inclusive), each in [lo, hi]."""
    import numpy as np

    from freeform.engine.quality.deviation import tau_range

    try:
        a, b, step = (float(v) for v in text.split(":"))
    except ValueError:
        raise ParameterError(
            f"{flag}: expected A:B:STEP such as 0.6:0.95:0.01 (got {show(text)})"
        ) from None
    if not (step > 0 and a <= b and np.isfinite([a, b, step]).all()):
        raise ParameterError(f"{flag}: need A ≤ B and STEP > 0 (got {show(text)})")
    with np.errstate(all="ignore"):
        count = np.floor((b - a) / step + 1e-2) + 1  # before anything is allocated
    check("sweep_steps", float(count), flag)
    values = tau_range(a, b, step)
    if values[0] < lo or values[-1] > hi:
        raise ParameterError(f"{flag}: values must lie in [{lo:g}, {hi:g}] (got {show(text)})")
    return values


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``quality`` subcommand."""
    q = subparsers.add_parser(
        "quality",
        parents=[design_options],
        help="filler deviation from regularity: τ sweep, offset sweep, per-polygon τ",
        description=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    q.add_argument("--tau-sweep", metavar="A:B:STEP", help="sweep a global τ (e.g. 0.6:0.95:0.01)")
    q.add_argument(
        "--offset-sweep",
        metavar="A:B:STEP",
        help="sweep a constant inward offset d / r_median (e.g. 0.05:0.45:0.01)",
    )
    q.add_argument(
        "--smooth",
        type=float,
        default=None,
        metavar="λ",
        help="with --tau auto: weight of the smoothness penalty on τ across edges (0.5)",
    )
    q.add_argument(
        "--normalisation",
        choices=("rms", "max"),
        default="rms",
        help="size normalisation of the sweeps' measure: unit RMS radius (rms, default) or "
        "Zabrodsky's farthest vertex at 1 (max); per-polygon τ always uses rms",
    )
    q.add_argument("--json", metavar="FILE", help="write the numbers as JSON")
    q.add_argument("-o", "--output", metavar="PLOT.png", help="plot the sweep (needs matplotlib)")
    q.set_defaults(func=cmd_quality)


def cmd_quality(a: argparse.Namespace) -> int:
    """The error at the design's τ, then what the flags ask for: per-polygon τ, the sweeps, the
    JSON and the plot."""
    from freeform.engine.design.planar import build_structure
    from freeform.sources.load import load

    if a.output:  # a missing matplotlib is said before the sweeps run, not after
        from freeform.quality.plot import check_plotting

        check_plotting()
    taus, offs = _sweeps_from_args(a)
    src = source_from_args(a)
    cx, stored = load(src)
    params = params_from_args(a, stored)
    structure = build_structure(cx, params.layers, params.solver)
    out: dict = {"measure": _measure(a.normalisation)}
    rep = _at_own_tau(src, structure, params, out)
    if a.smooth is not None and not params.tau_auto:
        raise ParameterError("--smooth weights the per-polygon τ: give --tau auto too")
    auto_error = _per_polygon_tau(a, structure, params, rep, out) if params.tau_auto else None
    sw = _tau_sweep(a, structure, params, taus, out) if taus is not None else None
    osw = _offset_sweep(a, structure, offs, out) if offs is not None else None
    if a.json:
        _write_json(a.json, out)
    if a.output:
        from freeform.quality.plot import sweep_plot

        offset_tau = None if offs is None else 1.0 - offs
        sweep_plot(
            a.output,
            sw,
            offset=osw,
            offset_tau=offset_tau,
            auto_error=auto_error,
            title=src.describe(),
        )
        print(f"wrote {a.output}")
    sys.stdout.flush()
    return 0


def _sweeps_from_args(a: argparse.Namespace):
    """The τ and offset sweeps' values ((T,) arrays or None), the outputs checked first."""
    if a.output and not a.tau_sweep:
        raise ParameterError("-o PLOT.png plots a sweep: give --tau-sweep A:B:STEP")
    taus = parse_range(a.tau_sweep, "--tau-sweep", 1e-6, 1 - 1e-6) if a.tau_sweep else None
    offs = parse_range(a.offset_sweep, "--offset-sweep", 0.0, 10.0) if a.offset_sweep else None
    for name, flag in (("json", "--json"), ("output", "-o")):
        if getattr(a, name):
            check_output(getattr(a, name), flag)
    return taus, offs


def _measure(normalisation: str) -> dict:
    """The JSON's account of the measure (Zabrodsky's, at the sweeps' normalisation)."""
    if normalisation != "max":
        return MEASURE
    return {
        **MEASURE,
        "normalisation": "max",
        "formula": MEASURE["formula"] + ", times mean|z - centroid|^2 / max|z - centroid|^2",
    }


def _at_own_tau(src, structure, params, out: dict):
    """The design's error at its own (global) τ, printed and stored in ``out``."""
    from freeform.engine.design.planar import evaluate
    from freeform.engine.quality.deviation import report

    rep = report(evaluate(structure, params.with_(tau_auto=False)))
    print(
        f"design: {src.describe()}, {int(structure.kept.sum())} rosettes, "
        f"{rep.pentagons} drawn pentagons ({rep.fillers} fillers)"
    )
    print(
        f"τ = {params.tau:g}: error {rep.error:.6f} (all fillers {rep.error_fillers:.6f}, "
        f"worst {rep.worst:.4f}); {rep.broken_fillers} fillers used the motif fallback"
    )
    out["design"] = {
        "source": src.describe(),
        "params": {"tau": params.tau, "theta_deg": params.theta_deg, "layers": params.layers},
        "rosettes": int(structure.kept.sum()),
        "pentagons": rep.pentagons,
        "fillers": rep.fillers,
    }
    out["at_tau"] = {"tau": params.tau, **rep.as_dict()}
    return rep


def _per_polygon_tau(a: argparse.Namespace, structure, params, rep, out: dict) -> float:
    """``--tau auto``: the optimised τ field against its start; returns its error."""
    from freeform.engine.design.planar import evaluate
    from freeform.engine.quality.autotau import AutoTau, optimise_tau
    from freeform.engine.quality.deviation import report

    field = None
    if a.smooth is not None:
        field = optimise_tau(structure, AutoTau(start=params.tau, smooth=a.smooth))
    d = evaluate(structure, params, tau_field=field)
    tf, rep2 = d.auto_tau, report(d)
    print(
        f"per-polygon τ (from {tf.options.start:g}): error {tf.error_start:.6f} → "
        f"{tf.error:.6f} ({-100 * tf.reduction:+.1f} %); fallback {rep.broken_fillers} → "
        f"{rep2.broken_fillers}; {len(tf.free)} circles, τ {tf.tau[tf.free].min():.3f}–"
        f"{tf.tau[tf.free].max():.3f}, step across edges rms {tf.step_rms:.3f} max "
        f"{tf.step_max:.3f}; {tf.seconds:.2f} s"
    )
    out["auto"] = {
        **tf.summary(),
        "broken_fillers_start": rep.broken_fillers,
        "broken_fillers": rep2.broken_fillers,
        "error_fillers": rep2.error_fillers,
        "worst": rep2.worst,
    }
    return rep2.error


def _tau_sweep(a: argparse.Namespace, structure, params, taus: np.ndarray, out: dict):
    """The table over a global τ and its best value."""
    from freeform.engine.quality.deviation import sweep_tau

    sw = sweep_tau(structure, taus, params.theta, a.normalisation)
    print("τ sweep (error: mean deviation of the drawn pentagons from the regular pentagon)")
    print(f"{'τ':>8} {'error':>10} {'fillers':>10} {'fallback':>9}")
    for i, (t, e, f, b) in enumerate(
        zip(sw.value, sw.error, sw.error_fillers, sw.broken, strict=True)
    ):
        mark = "  ← least" if i == sw.best else ""
        print(f"{t:8.4f} {e:10.6f} {f:10.6f} {b:9d}{mark}")
    print(f"best τ = {sw.best_value:.4f}: error {sw.best_error:.6f}")
    out.update(
        tau=sw.value.tolist(),
        error=sw.error.tolist(),
        error_fillers=sw.error_fillers.tolist(),
        broken_fillers=sw.broken.tolist(),
        best={"tau": sw.best_value, "error": sw.best_error},
    )
    return sw


def _offset_sweep(a: argparse.Namespace, structure, offs: np.ndarray, out: dict):
    """The paper's alternative: every cyclic polygon offset inward by d = offs · r_median."""
    from freeform.engine.quality.deviation import median_kept_radius, sweep_offset

    r = median_kept_radius(structure)
    osw = sweep_offset(structure, offs * r, a.normalisation)
    print(f"offset sweep (every cyclic edge moved inward by d; median kept radius {r:.6g})")
    print(f"{'d/r':>8} {'error':>10} {'fillers':>10}")
    for i, (t, e, f) in enumerate(zip(offs, osw.error, osw.error_fillers, strict=True)):
        mark = "  ← least" if i == osw.best else ""
        print(f"{t:8.4f} {e:10.6f} {f:10.6f}{mark}")
    print(f"best d = {offs[osw.best]:.4f} r_median: error {osw.best_error:.6f}")
    out["offset"] = {
        "d_over_r": offs.tolist(),
        "r_median": r,
        "error": osw.error.tolist(),
        "error_fillers": osw.error_fillers.tolist(),
        "best": {"d_over_r": float(offs[osw.best]), "error": osw.best_error},
    }
    return osw


def _write_json(path: str, out: dict) -> None:
    from freeform.engine.io.atomic import atomic_write

    out.setdefault("tau", [])
    out.setdefault("error", [])
    atomic_write(path, json.dumps(out, indent=1, allow_nan=False))
    print(f"wrote {path}")
