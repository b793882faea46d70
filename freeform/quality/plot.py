"""The sweep plot of ``freeform quality -o PLOT.png`` (matplotlib, headless Agg backend).

Error (mean pentagon deviation) against τ, the best τ marked; the motif fallback count on a
second axis when it was computed; optionally the constant-offset sweep drawn against the τ a
circle of the median radius would have at that offset (τ = 1 − d / r_med), and the per-polygon τ
error as a horizontal line.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def check_plotting() -> None:
    """Refuse a plot at once (before any sweep runs) where matplotlib is missing."""
    _pyplot()


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        from freeform.engine.errors import ParameterError

        raise ParameterError(
            "-o PLOT.png needs matplotlib: pip install matplotlib (in a checkout of freeform: "
            "pip install '.[plot]')"
        ) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def sweep_plot(
    path: str | Path,
    sweep,
    *,
    offset=None,
    offset_tau: np.ndarray | None = None,
    auto_error: float | None = None,
    title: str = "",
) -> None:
    """Write the sweep plot to ``path`` (PNG, or any format matplotlib knows by suffix).

    sweep : a :class:`~freeform.engine.quality.deviation.Sweep` over τ; offset : a Sweep over offset
    distances with ``offset_tau`` (T,) the equivalent τ of each; auto_error : the per-polygon τ
    design's error.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2), dpi=150)
    _curves(ax, sweep, offset, offset_tau, auto_error)
    _axes(ax, sweep, offset)
    if (np.asarray(sweep.broken) >= 0).all():
        _fallback_axis(ax, sweep)
    ax.legend(loc="upper center", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    from freeform.engine.io.atomic import atomic_write

    fmt = Path(path).suffix.lstrip(".").lower() or "png"
    try:
        atomic_write(path, lambda fh: fig.savefig(fh, format=fmt))
    finally:
        plt.close(fig)


def _curves(ax, sweep, offset, offset_tau, auto_error) -> None:
    """The τ sweep with its best point, the offset sweep, the per-polygon τ's error."""
    ax.plot(sweep.value, sweep.error, color="#1f4e99", lw=1.8, label="scale τ")
    ax.plot([sweep.best_value], [sweep.best_error], "o", color="#1f4e99")
    ax.annotate(
        f"τ = {sweep.best_value:.3f}\n{sweep.best_error:.5f}",
        (sweep.best_value, sweep.best_error),
        textcoords="offset points",
        xytext=(8, 14),
        fontsize=8,
    )
    if offset is not None and offset_tau is not None:
        ax.plot(
            offset_tau,
            offset.error,
            color="#c0392b",
            lw=1.4,
            ls="--",
            label="constant offset d (at τ = 1 − d / r_median)",
        )
    if auto_error is not None:
        ax.axhline(
            auto_error, color="#2e8b57", lw=1.2, ls=":", label=f"per-polygon τ ({auto_error:.5f})"
        )


def _axes(ax, sweep, offset) -> None:
    """Labels, and an error axis from 0 to the curves' top (at most 8 times the least)."""
    ax.set_xlabel("τ")
    ax.set_ylabel("mean pentagon deviation (Zabrodsky, RMS-normalised)")
    top = np.nanmax(sweep.error)
    if offset is not None:
        top = max(top, float(np.nanmax(offset.error)))
    ax.set_ylim(0, min(top, 8 * sweep.best_error) * 1.05)
    ax.grid(alpha=0.3)


def _fallback_axis(ax, sweep) -> None:
    """The motif fallback count over τ, on a second axis."""
    ax2 = ax.twinx()
    ax2.plot(sweep.value, sweep.broken, color="#888888", lw=1.0, alpha=0.8)
    if not np.any(sweep.broken):  # no fallback anywhere: a count axis from 0, not ±0.04
        ax2.set_ylim(0, 1)
    ax2.set_ylabel("fillers using the motif fallback", color="#666666")
    ax2.tick_params(axis="y", colors="#666666")
