"""The numbers of docs/quality.md: the paper's §8 claim over many random packings, the offset
alternative, and per-polygon τ. Heavy (minutes); not part of the tests.

    python -m freeform.quality.experiment --out docs/quality

For every packing (Delaunay complexes of several sizes, blue-noise and uniform samplers, seeds
the tests do not use): the global τ of least error (grid 0.01, then Brent to 1e-5), the same
with Zabrodsky's own normalisation, the best constant edge offset and radial offset, the error
and motif fallback count at τ = 0.8 and with per-polygon τ, the relaxation bound on what any
per-circle τ can reach, and timings. Writes results.json, sweep.png and the deviation images.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from pathlib import Path

import numpy as np

SIZES = (250, 500, 1000, 2000)
SAMPLERS = ("blue", "uniform")
SEEDS = (101, 102, 103, 104, 105)
SWEEP = (0.6, 0.95, 0.005)


def one(points: int, sampler: str, seed: int) -> dict:
    """Every number of one packing (a Delaunay complex of ``points`` points)."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure, evaluate
    from freeform.engine.params import Params
    from freeform.engine.quality.deviation import best_tau, fillers, median_kept_radius

    t0 = time.perf_counter()
    s = build_structure(delaunay(points, seed, sampler))
    t_build = time.perf_counter() - t0
    fl = fillers(s)
    r = median_kept_radius(s)
    tau_b, err_b = best_tau(s)
    tau_m, _ = best_tau(s, normalisation="max")
    offsets = _offsets(s, fl, r)
    broken_best = evaluate(s, Params(tau=float(np.clip(tau_b, 0.01, 0.99)))).broken_fillers
    return {
        "points": points,
        "sampler": sampler,
        "seed": seed,
        "rosettes": int(s.kept.sum()),
        "pentagons": int(fl.pentagon.sum()),
        "build_s": t_build,
        "best_tau": tau_b,
        "best_error": err_b,
        "best_tau_max_norm": tau_m,
        "best_broken": broken_best,
        **offsets["best"],
        "at": _at_taus(s, fl),
        **_per_polygon(s, tau_b),
        "sweep_error": offsets["sweep"].error.tolist(),
        "offset_error_at_equivalent_tau": offsets["curve"],
    }


def _offsets(s, fl, r: float) -> dict:
    """The paper's alternative to a scale: the best constant edge offset and radial offset
    (in units of the median kept radius ``r``), the τ sweep, and the edge offset's error at
    each swept τ's equivalent offset (1 − τ) r."""
    from freeform.engine.quality.deviation import (
        filler_deviation,
        least_error,
        mean_error,
        offset_patch,
        radial_offset_tau,
        sweep_tau,
        tau_range,
    )

    patch = s.patch
    op = offset_patch(patch)
    d_b, err_d = least_error(
        lambda d: mean_error(fl, filler_deviation(fl, op.points(d * r))), 0.02, 0.6
    )
    d_r, err_r = least_error(
        lambda d: mean_error(fl, filler_deviation(fl, patch.points(radial_offset_tau(s, d * r)))),
        0.02,
        0.6,
    )
    sw = sweep_tau(s, tau_range(*SWEEP))
    curve = [mean_error(fl, filler_deviation(fl, op.points((1.0 - t) * r))) for t in sw.value]
    best = {
        "offset_best_d_over_r": d_b,
        "offset_best_error": err_d,
        "radial_best_d_over_r": d_r,
        "radial_best_error": err_r,
    }
    return {"best": best, "sweep": sw, "curve": curve}


def _at_taus(s, fl) -> dict:
    """The error and the motif fallback count at τ = 0.7, 0.8, 0.9."""
    from freeform.engine.design.planar import evaluate
    from freeform.engine.params import Params
    from freeform.engine.quality.deviation import filler_deviation, mean_error

    at = {}
    for t in (0.7, 0.8, 0.9):
        d = evaluate(s, Params(tau=t))
        at[str(t)] = {
            "error": mean_error(fl, filler_deviation(fl, s.patch.points(t))),
            "broken": d.broken_fillers,
        }
    return at


def _per_polygon(s, tau_b: float) -> dict:
    """Per-polygon τ from the default start (its error, fallbacks and median time of three
    runs), from the best global τ, and the relaxation bound on any per-circle τ."""
    from freeform.engine.design.planar import evaluate
    from freeform.engine.params import Params
    from freeform.engine.quality.autotau import AutoTau, optimise_tau, relaxed_bound

    tf = optimise_tau(s, AutoTau())
    times = []
    for _ in range(3):
        t1 = time.perf_counter()
        optimise_tau(s, AutoTau())
        times.append(time.perf_counter() - t1)
    auto = evaluate(s, Params(tau_auto=True), tau_field=tf)
    tf_best = optimise_tau(s, AutoTau(start=float(np.clip(tau_b, 0.6, 0.95))))
    return {
        "auto": {
            **tf.summary(),
            "broken": auto.broken_fillers,
            "seconds_median": float(np.median(times)),
        },
        "auto_from_best": {"start": tf_best.options.start, "error": tf_best.error},
        "relaxed_bound": relaxed_bound(s),
    }


def cyclic_vs_regular(points: int, sampler: str, seed: int, tau: float = 0.8) -> dict:
    """The paper's §7 "Cyclic vs. regular polygons" at ``tau``: the drawn pentagons' error with
    the cyclic polygons of §4.3 and with regular polygons fitted to them in the same circles
    (``engine.quality.regular``), the pentagons that are then not convex, and the cyclic
    polygons' own mean deviation (what regular polygons would gain in the stars)."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.pattern.patch import CYCLIC
    from freeform.engine.quality.deviation import filler_deviation, fillers, mean_error
    from freeform.engine.quality.regular import non_convex, regular_points
    from freeform.engine.quality.regularity import deviation_csr

    s = build_structure(delaunay(points, seed, sampler))
    fl = fillers(s)
    p = s.patch
    cyclic, regular = p.points(tau), regular_points(p, tau)
    five = next((g for g in fl.groups if g.n == 5), None)
    row = {"points": points, "sampler": sampler, "seed": seed, "tau": tau}
    for name, z in (("cyclic", cyclic), ("regular", regular)):
        row[f"{name}_error"] = mean_error(fl, filler_deviation(fl, z))
        row[f"{name}_non_convex"] = int(non_convex(z[five.inst]).sum()) if five else 0
    row["pentagons"] = int(fl.pentagon.sum())
    stars = p.cyclic_of_vertex[np.flatnonzero(s.kept)]
    ptr = np.concatenate([[0], np.cumsum(p.sizes[stars])])
    inst = np.concatenate([np.arange(p.poly_ptr[g], p.poly_ptr[g + 1]) for g in stars])
    assert (p.kind[stars] == CYCLIC).all()
    row["star_deviation"] = float(deviation_csr(cyclic[inst], ptr).mean())
    return row


def regular_table(cases) -> list[dict]:
    """:func:`cyclic_vs_regular` summed per (points, sampler) over ``cases``: mean errors, the
    non-convex pentagons in all, and the ratio regular / cyclic."""
    rows = [cyclic_vs_regular(*c) for c in cases]
    out = []
    for n in sorted({r["points"] for r in rows}):
        for sampler in SAMPLERS:
            sel = [r for r in rows if r["points"] == n and r["sampler"] == sampler]
            if not sel:
                continue
            out.append(
                {
                    "points": n,
                    "sampler": sampler,
                    "packings": len(sel),
                    "cyclic_error": _mean(sel, "cyclic_error"),
                    "regular_error": _mean(sel, "regular_error"),
                    "ratio": float(np.mean([r["regular_error"] / r["cyclic_error"] for r in sel])),
                    "pentagons": int(sum(r["pentagons"] for r in sel)),
                    "cyclic_non_convex": int(sum(r["cyclic_non_convex"] for r in sel)),
                    "regular_non_convex": int(sum(r["regular_non_convex"] for r in sel)),
                    "star_deviation": _mean(sel, "star_deviation"),
                }
            )
            print(out[-1], flush=True)
    return out


def _mean(rows: list[dict], key: str) -> float:
    return float(np.mean([r[key] for r in rows]))


def images(out: Path, size: int = 640) -> list[str]:
    """The paper's figure: one blue-noise patch coloured by deviation at τ = 0.7, 0.8, 0.9,
    with per-polygon τ, and with the best constant offset (fillers only: no motifs there)."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure, evaluate
    from freeform.engine.params import Params
    from freeform.engine.quality.deviation import (
        filler_deviation,
        fillers,
        least_error,
        mean_error,
        median_kept_radius,
        offset_patch,
    )
    from freeform.export.png import write_png
    from freeform.render.gl.offscreen import render_png
    from freeform.render.scene.deviation import patch_faces, patch_layers
    from freeform.render.scene.records import Background, Scene
    from freeform.render.style.look import Look

    s = build_structure(delaunay(400, 107, "uniform"))
    look = Look(style="deviation", line_width=0.05)
    names = []
    for label, params in (
        ("0.7", Params(tau=0.7)),
        ("0.8", Params(tau=0.8)),
        ("0.9", Params(tau=0.9)),
        ("auto", Params(tau_auto=True)),
    ):
        name = f"deviation-tau-{label}.png"
        write_png(evaluate(s, params), look, out / name, (size, size))
        names.append(name)
    fl = fillers(s)
    r = median_kept_radius(s)
    op = offset_patch(s.patch)
    d, _ = least_error(lambda d: mean_error(fl, filler_deviation(fl, op.points(d * r))), 0.02, 0.6)
    pts = op.points(d * r)
    faces, colors = patch_faces(
        s.patch, s.motifs.drawn_polys, pts, fl.poly, filler_deviation(fl, pts), 0.04
    )
    d08 = evaluate(s, Params())
    from freeform.render.scene.compose import ell

    layers = patch_layers(faces, colors, look.line_width * ell(d08))
    name = "deviation-offset.png"
    render_png(
        Scene(tuple(layers), Background("#ffffff"), d08.bounds()),
        out / name,
        (size, size),
        margin=look.margin,
    )
    names.append(name)
    return names


def plot(rows: list[dict], out: Path) -> None:
    """Error against τ over the packings (median and min–max band) for both samplers, with the
    constant offset drawn at the τ of a median-radius circle (τ = 1 − d / r_median)."""
    from freeform.quality.plot import _pyplot

    plt = _pyplot()
    taus = tau_values()
    fig, ax = plt.subplots(figsize=(7.0, 4.4), dpi=150)
    for sampler, color, name in (
        ("blue", "#1f4e99", "blue-noise"),
        ("uniform", "#c0392b", "uniform"),
    ):
        sel = [r for r in rows if r["sampler"] == sampler]
        for key, ls, what in (
            ("sweep_error", "-", "scale τ"),
            ("offset_error_at_equivalent_tau", "--", "offset d"),
        ):
            e = np.array([r[key] for r in sel])
            ax.fill_between(taus, e.min(0), e.max(0), color=color, alpha=0.18, lw=0)
            ax.plot(
                taus,
                np.median(e, 0),
                color=color,
                lw=1.5,
                ls=ls,
                label=f"{what}, {name} points ({len(sel)} packings)",
            )
    ax.axvline(0.8, color="#555555", lw=0.8, ls=":")
    ax.set_xlim(0.65, 0.95)
    ax.set_ylim(0, 0.08)
    ax.set_xlabel("τ   (offset: τ = 1 − d / r_median)")
    ax.set_ylabel("mean pentagon deviation")
    ax.set_title(
        "deviation of the drawn pentagons from the regular pentagon: median and "
        "min–max over packings",
        fontsize=8.5,
    )
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper center", ncol=2)
    fig.tight_layout()
    fig.savefig(out / "sweep.png")
    plt.close(fig)


def tau_values() -> np.ndarray:
    from freeform.engine.quality.deviation import tau_range

    return tau_range(*SWEEP)


def smooth_table(cases) -> list[dict]:
    """Per-polygon τ for several smoothness weights λ (and wider bounds at λ = 0)."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.quality.autotau import AutoTau, optimise_tau

    rows = []
    structures = [(c, build_structure(delaunay(*c))) for c in cases]
    for smooth, lo, hi in (
        (0.0, 0.3, 0.99),
        (0.0, 0.6, 0.95),
        (0.1, 0.6, 0.95),
        (0.5, 0.6, 0.95),
        (2.0, 0.6, 0.95),
        (10.0, 0.6, 0.95),
    ):
        for sampler in SAMPLERS:
            red, rms, mx = [], [], []
            for c, s in structures:
                if c[2] != sampler:
                    continue
                tf = optimise_tau(s, AutoTau(smooth=smooth, lo=lo, hi=hi))
                red.append(tf.reduction)
                rms.append(tf.step_rms)
                mx.append(tf.step_max)
            if not red:
                continue
            rows.append(
                {
                    "smooth": smooth,
                    "bounds": [lo, hi],
                    "sampler": sampler,
                    "packings": len(red),
                    "reduction": float(np.mean(red)),
                    "step_rms": float(np.mean(rms)),
                    "step_max": float(np.max(mx)),
                }
            )
            print(rows[-1], flush=True)
    return rows


def grid_check(points=250, seed=101, sampler="uniform", step=0.005) -> dict:
    """Check the relaxation bound is a global optimum per pentagon: a dense grid over each
    pentagon's two scales never goes below the L-BFGS-B relaxed value (beyond grid error)."""
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.quality.autotau import relaxed_bound
    from freeform.engine.quality.deviation import fillers, tau_range
    from freeform.engine.quality.regularity import deviation

    s = build_structure(delaunay(points, seed, sampler))
    fl = fillers(s)
    g = fl.groups[0]
    inst = g.inst[fl.pentagon[g.rows]]
    p = s.patch
    own = p.owner[inst]
    a, b = p.anchor[inst], np.where(own >= 0, p.spoke[inst], 0)
    # pentagon o, M_u, T_uv, T_vu, M_v: vertices 1, 2 scale with u, vertices 3, 4 with v
    assert (own[:, 1] == own[:, 2]).all() and (own[:, 3] == own[:, 4]).all()
    t = tau_range(0.3, 0.99, step)
    best = np.full(len(inst), np.inf)
    for tu in t:
        z = a[:, None, :] + b[:, None, :] * np.where(np.arange(5) < 3, tu, t[:, None])[
            None, :, :
        ] * (np.arange(5) > 0)
        best = np.minimum(best, deviation(z.reshape(-1, 5)).reshape(len(inst), -1).min(1))
    return {
        "design": [points, seed, sampler],
        "grid_step": step,
        "grid_mean": float(best.mean()),
        "relaxed_bound": relaxed_bound(s),
    }


def summary(rows: list[dict]) -> dict:
    def stats(v):
        v = np.asarray(v, np.float64)
        return {
            "mean": float(v.mean()),
            "std": float(v.std(ddof=1)),
            "min": float(v.min()),
            "max": float(v.max()),
            "median": float(np.median(v)),
        }

    out = {}
    for key, sel in [("all", rows)] + [
        (sampler, [r for r in rows if r["sampler"] == sampler]) for sampler in SAMPLERS
    ]:
        e08 = np.array([r["at"]["0.8"]["error"] for r in sel])
        out[key] = {
            "packings": len(sel),
            "best_tau": stats([r["best_tau"] for r in sel]),
            "best_tau_max_norm": stats([r["best_tau_max_norm"] for r in sel]),
            "error_at_0.8_over_best": stats(e08 / [r["best_error"] for r in sel]),
            "offset_over_best_scale": stats(
                [r["offset_best_error"] / r["best_error"] for r in sel]
            ),
            "offset_best_d_over_r": stats([r["offset_best_d_over_r"] for r in sel]),
            "radial_over_best_scale": stats(
                [r["radial_best_error"] / r["best_error"] for r in sel]
            ),
            "auto_reduction_vs_0.8": stats([r["auto"]["reduction"] for r in sel]),
            "bound_reduction_vs_0.8": stats(1 - np.array([r["relaxed_bound"] for r in sel]) / e08),
            "best_global_reduction_vs_0.8": stats(
                1 - np.array([r["best_error"] for r in sel]) / e08
            ),
            "broken_at_0.8": int(sum(r["at"]["0.8"]["broken"] for r in sel)),
            "broken_auto": int(sum(r["auto"]["broken"] for r in sel)),
            "auto_step_rms": stats([r["auto"]["step_rms"] for r in sel]),
            "auto_step_max": stats([r["auto"]["step_max"] for r in sel]),
        }
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="docs/quality")
    p.add_argument("--quick", action="store_true", help="two packings (smoke test)")
    p.add_argument("--no-images", action="store_true")
    p.add_argument(
        "--regular",
        action="store_true",
        help="only the cyclic-versus-regular table (regular.json; under a minute)",
    )
    a = p.parse_args(argv)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    cases = [(n, s, k) for n in SIZES for s in SAMPLERS for k in SEEDS]
    if a.quick:
        cases = [(250, "blue", 101), (250, "uniform", 101)]
    regular = regular_table(cases)
    (out / "regular.json").write_text(json.dumps(regular, indent=1))
    if a.regular:
        return 0
    rows = []
    for n, s, k in cases:
        row = one(n, s, k)
        rows.append(row)
        print(
            f"{n:5d} {s:7s} {k}: {row['rosettes']:5d} rosettes  best τ {row['best_tau']:.4f}  "
            f"err {row['best_error']:.5f}  "
            f"offset ×{row['offset_best_error'] / row['best_error']:.2f}"
            f"  auto −{100 * row['auto']['reduction']:.1f} % (bound −"
            f"{100 * (1 - row['relaxed_bound'] / row['at']['0.8']['error']):.1f} %)  "
            f"fallback {row['at']['0.8']['broken']} → {row['auto']['broken']}  "
            f"{row['auto']['seconds_median']:.3f} s",
            flush=True,
        )
    # auto τ at 10k rosettes, once (timing only)
    from freeform.engine.complex.generators import delaunay
    from freeform.engine.design.planar import build_structure
    from freeform.engine.quality.autotau import optimise_tau

    big = build_structure(delaunay(2000 if a.quick else 10_900, 109))
    tf = optimise_tau(big)
    smooth = smooth_table(
        [(n, k, sm) for n in (500, 1000) for sm in SAMPLERS for k in SEEDS[:3]]
        if not a.quick
        else [(250, 101, "uniform")]
    )
    check = grid_check()
    print(check)
    result = {
        "smooth_table": smooth,
        "grid_check": check,
        "machine": {
            "platform": platform.platform(),
            "processor": platform.processor(),
            "python": platform.python_version(),
        },
        "summary": summary(rows),
        "large": {"rosettes": int(big.kept.sum()), **tf.summary()},
        "packings": rows,
    }
    (out / "results.json").write_text(json.dumps(result, indent=1))
    plot(rows, out)
    if not a.no_images:
        images(out)
    print(json.dumps(result["summary"], indent=1))
    print(json.dumps(result["large"], indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
