"""The gallery's page, ``index.html``: for every figure made, its picture, the paper's figure it
reproduces, a caption, the exact commands that make its files (run in the gallery's folder),
its numbers and a link to its SVG. One self-contained file; every value is escaped."""

from __future__ import annotations

import html
from typing import Any

from freeform.gallery.figures import FIGURES

#: how the numbers' keys read on the page
LABELS = {
    "rosettes": "rosettes",
    "orders": "orders (order: count)",
    "highest_order": "highest order",
    "tau": "τ",
    "theta_deg": "θ (degrees)",
    "error": "mean pentagon deviation",
    "fallback": "fillers whose motif fell back",
    "x_barrels": "barrels drawn as a perfect X",
    "best_tau": "best τ",
    "best_error": "deviation at the best τ",
    "error_at_0.7": "deviation at τ = 0.7",
    "error_at_0.8": "deviation at τ = 0.8",
    "error_at_0.9": "deviation at τ = 0.9",
    "pentagons": "drawn pentagons",
    "error_cyclic": "deviation, cyclic polygons",
    "error_regular": "deviation, regular polygons",
    "regular_over_cyclic": "regular / cyclic",
    "non_convex_cyclic": "non-convex pentagons, cyclic",
    "non_convex_regular": "non-convex pentagons, regular",
    "fallback_cyclic": "fallbacks, cyclic",
    "fallback_regular": "fallbacks, regular",
    "best_d_over_r": "best offset d / r (median kept radius)",
    "error_offset": "deviation at the best offset",
    "error_scale": "deviation at the best τ",
    "offset_over_scale": "offset / scale",
    "fallback_offset": "fallbacks, offset",
    "centre_order": "centrepiece order",
    "centre_tau": "the centrepiece's τ",
    "centre_alpha": "the centrepiece's α",
}

_STYLE = """
body { font: 15px/1.45 system-ui, sans-serif; max-width: 70rem; margin: 2rem auto; padding: 0 1rem;
       color: #222; background: #faf8f3; }
figure { margin: 0 0 3rem; padding: 1rem; background: #fff; border: 1px solid #ddd; }
figure img { width: 100%; max-width: 48rem; display: block; margin: 0 auto; }
figcaption { margin-top: .8rem; }
.paper { color: #8c1c24; font-weight: 600; }
pre { background: #f2efe8; padding: .6rem; overflow-x: auto; font-size: 13px; }
table { border-collapse: collapse; font-size: 14px; }
td { padding: .1rem .8rem .1rem 0; vertical-align: top; }
td:first-child { color: #555; }
"""


def page(made: dict[str, Any], version: str, quick: bool) -> str:
    """The page's HTML for the figures in ``made`` (by id; listed in the table's order)."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        "<title>Freeform Islamic geometric patterns: the paper's figures</title>",
        f"<style>{_STYLE}</style></head><body>",
        "<h1>The paper's figures, regenerated</h1>",
        "<p>Lin &amp; Kaplan, <i>Freeform Islamic Geometric Patterns</i>: every figure the "
        f"method makes, by freeform {_e(version)}"
        + (" (<b>--quick</b>: small designs and pictures)" if quick else "")
        + ". Each command writes its file when run in this folder; section numbers are the "
        "paper's LaTeX source's.</p>",
    ]
    for fig in FIGURES:
        if fig.id in made:
            parts.append(_figure(made[fig.id]))
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def _figure(entry: dict[str, Any]) -> str:
    png, svg = entry["files"]
    rows = "".join(
        f"<tr><td>{_e(LABELS.get(k, k))}</td><td>{_e(_value(v))}</td></tr>"
        for k, v in entry["numbers"].items()
    )
    commands = "\n".join(_e(c) for c in entry["commands"])
    return (
        f'<figure id="{_e(entry["id"])}">'
        f'<img src="{_e(png)}" alt="{_e(entry["caption"])}">'
        f'<figcaption><span class="paper">{_e(entry["paper"])}</span> — {_e(entry["caption"])} '
        f'<a href="{_e(svg)}">SVG</a>'
        f"<pre><code>{commands}</code></pre>"
        f'<table class="numbers">{rows}'
        f"<tr><td>made in</td><td>{_e(_value(entry['seconds']))} s</td></tr></table>"
        "</figcaption></figure>"
    )


def _value(v: Any) -> str:
    if isinstance(v, dict):
        return ", ".join(f"{k}: {n}" for k, n in v.items())
    if isinstance(v, float):
        return f"{v:.6g}"
    return "—" if v is None else str(v)


def _e(text: str) -> str:
    return html.escape(str(text), quote=True)
