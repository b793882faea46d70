"""``--show complex,packing,patch``: the pipeline's intermediate stages over the drawing, as the
paper's panels (a) complex, (b) packing, (c) patch.

Each stage is a ``PatternLayer`` of thin lines (a pixel and a half wide at any zoom, in a
translucent colour, united so that shared edges do not darken) over its own point table:

- complex: every edge of the triangulation between circle centres (fixed per structure);
- packing: every circle as a closed polygon of ``CIRCLE_SIDES`` vertices (fixed);
- patch: every polygon of the patch, whose vertices move with τ: its frame is
  ``patch.points(design.tau)`` (``points_of``).

Freeform designs only (a periodic design's stages would need the wallpaper's copies).
"""

from __future__ import annotations

import numpy as np

#: the stages, in the order they are drawn
STAGES = ("complex", "packing", "patch")
#: their colours (translucent: the motifs show through)
COLORS = {
    "complex": (0.75, 0.16, 0.12, 0.8),
    "packing": (0.1, 0.45, 0.75, 0.8),
    "patch": (0.1, 0.55, 0.3, 0.85),
}
#: half-width of the overlay lines, pixels
HALF_WIDTH_PX = 0.75
CIRCLE_SIDES = 48


def parse_show(text: str) -> tuple[str, ...]:
    """The stages named in ``--show`` (comma separated, any order), in drawing order; a
    ValueError names an unknown one."""
    names = [t.strip() for t in text.split(",") if t.strip() and t.strip() != "none"]
    bad = [n for n in names if n not in STAGES]
    if bad:
        raise ValueError(f"no stage {bad[0]!r}; choose from {', '.join(STAGES)}")
    return tuple(s for s in STAGES if s in names)


def _net(ptr, closed):
    from freeform.render.plane.runs import StrandNet

    ptr = np.asarray(ptr, np.int64)
    n = int(ptr[-1])
    return StrandNet(ptr, np.arange(n), closed, np.zeros((0, 2)), np.zeros((0, 2)), [False] * n)


def stage_layer(structure, stage: str):
    """The ``PatternLayer`` of one stage (its points at the structure's default τ)."""
    from freeform.render.plane.layer import PatternLayer
    from freeform.render.plane.runs import build_runs
    from freeform.render.style.stroke import StrokeStyle

    pk = structure.packing
    c = pk.centers[:, 0] + 1j * pk.centers[:, 1]
    if stage == "complex":
        f = structure.complex.faces
        e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
        e = np.unique(e, axis=0)
        pts = c[e.ravel()]
        net = _net(np.arange(0, 2 * len(e) + 1, 2), np.zeros(len(e), bool))
    elif stage == "packing":
        t = np.exp(2j * np.pi * np.arange(CIRCLE_SIDES) / CIRCLE_SIDES)
        pts = (c[:, None] + pk.radii[:, None] * t[None]).ravel()
        net = _net(np.arange(0, CIRCLE_SIDES * len(c) + 1, CIRCLE_SIDES), np.ones(len(c), bool))
    elif stage == "patch":
        p = structure.patch
        pts = p.points(structure.tau)
        net = _net(p.poly_ptr, np.ones(p.n_polygons, bool))
    else:
        raise ValueError(f"no stage {stage!r}")
    style = StrokeStyle(
        kind="lines",
        half_width=HALF_WIDTH_PX,
        color=COLORS[stage],
        units="px",
        unite=True,
        cap="round",
    )
    return PatternLayer(net, build_runs(net), np.asarray(pts, np.complex128), style)


def points_of(stage: str, design, layer) -> np.ndarray:
    """A frame's point table for a stage's layer: the patch moves with τ, the others not."""
    if stage == "patch":
        return design.structure.patch.points(design.tau)
    return layer.points


__all__ = ["STAGES", "parse_show", "points_of", "stage_layer"]
