"""The ``deviation`` drawing style (paper §8, its Fig. "scale factor"): every drawn filler filled
from green (regular) through yellow to red (far from regular), the cyclic polygons in a neutral
tone, the patch's polygon outlines thin and the motif lines on top.

The colour scale is fixed (0 to :data:`DEVIATION_MAX`, linear, clipped), not fitted to each
design, so that images at different τ, or before and after per-polygon τ, compare directly.
At τ = 0.8 a blue-noise design's fillers average 0.006 (pale green); at τ = 0.7 or with a
constant offset they average 0.04 (red).

As a composition (``render.scene.compose``) the style is two pattern layers:

1. the drawn patch polygons as faces over the patch's vertex instances (``patch.points(τ)``),
   stroked along their outlines (closed strands over the same ids, a third of the line width);
2. the drawn motif segments (``motifs.seg``, point-id pairs) over the motif point table, as
   lines with round caps. Not the strands: a periodic design's strands are loops on the torus,
   whose plane coordinates jump from one period to the next.

Everything combinatorial (polygon vertex ids, the outline runs) is fixed per structure; a frame
gives the two point tables and the fillers' colours, so animating τ uploads coordinates and
colours only, like the other styles.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.pattern.patch import CYCLIC
from freeform.engine.quality.deviation import (
    design_deviation,
    design_tau,
    filler_deviation,
    fillers,
)

#: deviation drawn fully red (Zabrodsky's measure, RMS-normalised; paper §7)
DEVIATION_MAX = 0.04
#: green → yellow → red, sRGB
RAMP = np.array([[0.10, 0.60, 0.25], [0.98, 0.84, 0.25], [0.84, 0.16, 0.12]])
NEUTRAL = (0.93, 0.91, 0.86, 1.0)  # cyclic polygons
EDGE = "#8a8474"  # polygon outlines
LINE = "#1b1b3a"  # motif lines


def deviation_colors(dev: np.ndarray, vmax: float = DEVIATION_MAX) -> np.ndarray:
    """(F,) deviations → (F, 4) float64 straight-alpha RGBA on the green–yellow–red ramp.

    >>> deviation_colors(np.array([0.0, 1.0]))[:, :3].round(2).tolist()
    [[0.1, 0.6, 0.25], [0.84, 0.16, 0.12]]
    """
    t = np.clip(np.nan_to_num(np.asarray(dev, np.float64) / vmax, nan=1.0), 0.0, 1.0) * 2.0
    k = np.minimum(t.astype(np.int64), 1)
    f = (t - k)[:, None]
    rgb = RAMP[k] * (1 - f) + RAMP[k + 1] * f
    return np.concatenate([rgb, np.ones((len(rgb), 1))], axis=1)


def polygon_ids(patch, polys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ptr (G+1,), ids (P,)) of the given patch polygons: CSR rows of vertex-instance ids
    (indices into ``patch.points(τ)``)."""
    n = patch.sizes[polys]
    ptr = np.concatenate([[0], np.cumsum(n)]).astype(np.int64)
    ids = np.repeat(patch.poly_ptr[polys] - ptr[:-1], n) + np.arange(int(ptr[-1]))
    return ptr, ids.astype(np.int64)


def polygon_arrays(patch, polys: np.ndarray, points: np.ndarray):
    """(ptr (G+1,), xy (P, 2)) of the given patch polygons at the vertex instances ``points``."""
    ptr, ids = polygon_ids(patch, polys)
    z = points[ids]
    return ptr, np.stack([z.real, z.imag], 1)


def polygon_colors(patch, drawn, filler_poly, filler_dev, vmax=DEVIATION_MAX) -> np.ndarray:
    """(D, 4) colours of the drawn polygons: fillers by deviation, cyclic ones neutral."""
    colors = np.tile(np.array(NEUTRAL), (len(drawn), 1))
    where = np.full(patch.n_polygons, -1, np.int64)
    where[drawn] = np.arange(len(drawn))
    colors[where[filler_poly]] = deviation_colors(filler_dev, vmax)
    return colors


def patch_faces(patch, drawn: np.ndarray, points: np.ndarray, filler_poly, filler_dev, vmax):
    """Faces and colours of the drawn polygons: fillers by deviation, cyclic ones neutral.

    drawn : (D,) patch polygons; points : (N,) complex instances; filler_poly, filler_dev :
    (F,) the fillers and their deviations. Returns (Faces, (D, 4) colours).
    """
    from freeform.render.plane.interlace import Faces

    ptr, xy = polygon_arrays(patch, drawn, points)
    colors = polygon_colors(patch, drawn, filler_poly, filler_dev, vmax)
    kind = np.where(patch.kind[drawn] == CYCLIC, 0, 2)
    return Faces(ptr, xy, kind, np.zeros(len(drawn), np.int64)), colors


def deviation_faces(design, vmax: float = DEVIATION_MAX):
    """The drawn polygons of a design at its own τ (global or per circle) as (Faces, colours)."""
    s = design.structure
    poly, dev = design_deviation(design)
    pts = s.patch.points(design_tau(design))
    return patch_faces(s.patch, s.motifs.drawn_polys, pts, poly, dev, vmax)


def patch_layers(faces, colors, line_width: float, segments: np.ndarray | None = None):
    """Explicit-geometry layers of the same drawing (a figure of a bare patch, without a
    structure): filled ``faces``, their outlines (a third of ``line_width``, world units) and
    optionally the motif ``segments`` (K, 4) on top."""
    from freeform.render.plane.api import line_geometry
    from freeform.render.plane.interlace import FillLayer, triangulate_faces
    from freeform.render.plane.strokes import Polylines
    from freeform.render.scene.records import LineLayer, LineStyle

    outline = Polylines(faces.ptr, faces.points, np.ones(faces.count, bool))
    layers = [
        FillLayer(faces, triangulate_faces(faces), colors),
        LineLayer(line_geometry(None, outline), LineStyle(line_width / 3, "world", EDGE)),
    ]
    if segments is not None:
        layers.append(LineLayer(line_geometry(segments), LineStyle(line_width, "world", LINE)))
    return layers


def _static(structure):
    """The style's per-structure index data: polygon CSR, outline net and runs, the motif
    segments as two-point strands and their runs."""
    from freeform.render.plane.runs import StrandNet, build_runs

    def make():
        drawn = structure.motifs.drawn_polys
        ptr, ids = polygon_ids(structure.patch, drawn)
        n = len(ptr) - 1
        none = np.zeros((0, 2), np.int64)
        outline = StrandNet(ptr, ids, np.ones(n, bool), none, none, np.zeros(len(ids), bool))
        seg = np.asarray(structure.motifs.seg, np.int64).reshape(-1)
        k = len(seg) // 2
        segs = StrandNet(
            np.arange(0, 2 * k + 1, 2), seg, np.zeros(k, bool), none, none, np.zeros(2 * k, bool)
        )
        return ptr, ids, outline, build_runs(outline), segs, build_runs(segs)

    return structure.derived.get(("deviation", "static"), make)


def deviation_layers(structure, width: float, vmax: float = DEVIATION_MAX):
    """The style's static pattern layers for a structure (motif lines ``width`` wide, world
    units) and its frame function ``design -> [(points, colors, check)] * 2``, for
    ``render.scene.compose.Composition``."""
    from freeform.render.plane.layer import PatternLayer
    from freeform.render.scene.faces import FaceFill
    from freeform.render.style.stroke import StrokeStyle

    ptr, ids, outline_net, outline_runs, seg_net, seg_runs = _static(structure)
    drawn = structure.motifs.drawn_polys
    neutral = np.tile(np.array(NEUTRAL), (len(drawn), 1))
    empty = np.zeros(0, np.complex128)
    polygons = PatternLayer(
        outline_net,
        outline_runs,
        empty,
        StrokeStyle(kind="lines", half_width=width / 6, color=EDGE, unite=True),
        FaceFill(ptr, ids, neutral),
    )
    lines = PatternLayer(
        seg_net, seg_runs, empty, StrokeStyle("lines", width / 2, LINE, unite=True)
    )

    def frame(design):
        pts = structure.patch.points(design_tau(design))
        fl = fillers(structure)  # what design_deviation does, with the points computed once
        colors = polygon_colors(structure.patch, drawn, fl.poly, filler_deviation(fl, pts), vmax)
        return [(pts, colors, False), (design.geometry.points, None, False)]

    return (polygons, lines), frame


__all__ = [
    "DEVIATION_MAX",
    "EDGE",
    "LINE",
    "NEUTRAL",
    "RAMP",
    "deviation_colors",
    "deviation_faces",
    "deviation_layers",
    "patch_faces",
    "patch_layers",
    "polygon_arrays",
    "polygon_colors",
    "polygon_ids",
]
