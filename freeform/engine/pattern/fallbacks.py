"""One warning line for the PIC fillers that still fall back (their strands bend).

Since the exact judgement (``motifs.evaluate._rescue``) a filler falls back only where its
motif would leave the filler or cross itself, which happens at the extremes (θ near 90°, small
τ) and in very irregular fillers. :func:`fallback_warning` says how many fillers do, where they
are, and which parameters nearby would avoid them: the defaults when they do, else the nearest
(τ, θ) on a coarse grid around the design's that leaves none (or fewest).
"""

from __future__ import annotations

import numpy as np

from freeform.engine.params import Params

#: the grid searched for parameters without fallbacks: θ in degrees, τ
THETA_GRID_DEG = np.arange(60.0, 82.0, 2.0)
TAU_GRID = np.round(np.arange(0.70, 0.905, 0.02), 2)
#: grid points tried, nearest first (each is one evaluation: ~1 ms at 300 rosettes)
MAX_TRIES = 48


def fallback_fillers(design) -> np.ndarray:
    """(F,) patch polygons of the drawn fillers whose apexes fell back."""
    mt, geo = design.structure.motifs, design.geometry
    return np.unique(mt.fill_poly[~geo.apex_ok])


def _count(structure, params: Params) -> int:
    from freeform.engine.design.planar import evaluate

    return evaluate(structure, params).geometry.broken_fillers


def avoiding_params(design) -> tuple[Params, int]:
    """Parameters near the design's that leave the fewest fallbacks (none where possible):
    the defaults first, then the grid point nearest to the design's (τ, θ), distances measured
    in grid steps. Returns (params, fallbacks left there)."""
    p, s = design.params, design.structure
    default = p.with_(tau=Params().tau, theta_deg=Params().theta_deg)
    n = _count(s, default)
    if n == 0:
        return default, 0
    taus = [p.tau] if p.tau_auto else TAU_GRID
    cand = sorted(
        ((t, th) for t in taus for th in THETA_GRID_DEG),
        key=lambda c: ((c[0] - p.tau) / 0.02) ** 2 + ((c[1] - p.theta_deg) / 2.0) ** 2,
    )
    best = (n, default)
    for t, th in cand[:MAX_TRIES]:
        q = p.with_(tau=float(t), theta_deg=float(th))
        k = _count(s, q)
        if k < best[0]:
            best = (k, q)
        if k == 0:
            break
    return best[1], best[0]


def fallback_warning(design) -> str | None:
    """One line naming how many fillers fall back, where, and what would avoid them; None
    when none does."""
    n = design.geometry.broken_fillers
    if n == 0:
        return None
    if design.is_globe:  # a design on the sphere: its own line
        return design.fallback_warning()
    p = design.params
    polys = fallback_fillers(design)
    patch = design.structure.patch
    pts = patch.points(design.tau)
    centres = np.array([pts[patch.poly_ptr[g] : patch.poly_ptr[g + 1]].mean() for g in polys])
    if len(centres) <= 3:
        where = "at " + ", ".join(f"({c.real:.4g}, {c.imag:.4g})" for c in centres)
    else:
        where = (
            f"over x {centres.real.min():.4g} to {centres.real.max():.4g}, "
            f"y {centres.imag.min():.4g} to {centres.imag.max():.4g}"
        )
    fix, left = avoiding_params(design)
    tau = "auto" if p.tau_auto else f"{p.tau:g}"
    what = f"τ {fix.tau:g}, θ {fix.theta_deg:g}°"
    if fix.tau == Params().tau and fix.theta_deg == Params().theta_deg:
        what = f"the defaults ({what})"
    advice = f"{what} leave{'s' if what.startswith('τ') else ''} " + (
        "none" if left == 0 else f"{left}, the fewest nearby"
    )
    return (
        f"{n} filler{'s fall' if n != 1 else ' falls'} back at τ {tau}, θ {p.theta_deg:g}° "
        f"({'their strands bend' if n != 1 else 'its strands bend'}) {where}; {advice}"
    )


def warn_fallbacks(design, stream=None) -> None:
    """Print :func:`fallback_warning` as one ``freeform: warning:`` line on stderr, if any."""
    import sys

    line = fallback_warning(design)
    if line is not None:
        print(f"freeform: warning: {line}", file=stream or sys.stderr)
