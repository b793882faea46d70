"""The ``deviation`` drawing style (paper §8, its Fig. "scale factor"): every drawn filler filled
from green (regular) through yellow to red (far from regular), the cyclic polygons in a neutral
tone, the patch's polygon outlines thin and the motif lines on top.

The colour scale is fixed (0 to :data:`DEVIATION_MAX`, linear, clipped), not fitted to each
design, so that images at different τ, or before and after per-polygon τ, compare directly.
At τ = 0.8 a blue-noise design's fillers average 0.006 (pale green); at τ = 0.7 or with a
constant offset they average 0.04 (red).

For the viewer: :func:`deviation_colors` maps deviations to colours, :func:`deviation_faces`
gives the filled polygons of a design (engine arrays to the renderer's ``Faces``), and
:func:`deviation_layers` / :func:`deviation_scene` the whole style.
"""

from __future__ import annotations

import functools

import numpy as np

from ..engine.patch import CYCLIC
from ..engine.quality import design_deviation, design_tau

#: deviation drawn fully red (Zabrodsky's measure, RMS-normalised; DESIGN §8)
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


def polygon_arrays(patch, polys: np.ndarray, points: np.ndarray):
    """(ptr (G+1,), xy (P, 2)) of the given patch polygons at the vertex instances ``points``."""
    n = patch.sizes[polys]
    ptr = np.concatenate([[0], np.cumsum(n)]).astype(np.int64)
    inst = np.repeat(patch.poly_ptr[polys] - ptr[:-1], n) + np.arange(int(ptr[-1]))
    z = points[inst]
    return ptr, np.stack([z.real, z.imag], 1)


def patch_faces(patch, drawn: np.ndarray, points: np.ndarray, filler_poly, filler_dev, vmax):
    """Faces and colours of the drawn polygons: fillers by deviation, cyclic ones neutral.

    drawn : (D,) patch polygons; points : (N,) complex instances; filler_poly, filler_dev :
    (F,) the fillers and their deviations. Returns (Faces, (D, 4) colours).
    """
    from ..render.interlace import Faces

    ptr, xy = polygon_arrays(patch, drawn, points)
    colors = np.tile(np.array(NEUTRAL), (len(drawn), 1))
    where = np.full(patch.n_polygons, -1, np.int64)
    where[drawn] = np.arange(len(drawn))
    colors[where[filler_poly]] = deviation_colors(filler_dev, vmax)
    kind = np.where(patch.kind[drawn] == CYCLIC, 0, 2)
    return Faces(ptr, xy, kind, np.zeros(len(drawn), np.int64)), colors


def deviation_faces(design, vmax: float = DEVIATION_MAX):
    """The drawn polygons of a design at its own τ (global or per circle) as (Faces, colours)."""
    s = design.structure
    poly, dev = design_deviation(design)
    pts = s.patch.points(design_tau(design))
    return patch_faces(s.patch, s.motifs.drawn_polys, pts, poly, dev, vmax)


@functools.lru_cache(maxsize=8)
def structure_triangles(structure) -> np.ndarray:
    """(T, 3) int64 triangles of a structure's drawn polygons, computed once (earcut at the
    default τ) and reused at every τ: the vertex order of each polygon does not change with τ,
    and the polygons stay convex or nearly so (a fan from vertex o is valid for every star-
    shaped filler), so the viewer need not re-triangulate per frame (≈ 0.1 s at 1,000
    rosettes)."""
    from ..engine.params import Params
    from ..render.interlace import triangulate_faces

    pts = structure.patch.points(Params().tau)
    ptr, xy = polygon_arrays(structure.patch, structure.motifs.drawn_polys, pts)
    from ..render.interlace import Faces

    n = len(ptr) - 1
    return triangulate_faces(Faces(ptr, xy, np.zeros(n, np.int64), np.zeros(n, np.int64)))


def patch_layers(
    faces,
    colors,
    line_width: float,
    segments: np.ndarray | None = None,
    triangles: np.ndarray | None = None,
):
    """Render layers: filled polygons, their outlines (a third of ``line_width``, world units)
    and optionally the motif ``segments`` (K, 4) on top. ``triangles`` (T, 3): a cached
    triangulation of ``faces`` (default: triangulate now)."""
    from ..render.api import line_geometry
    from ..render.interlace import FillLayer, triangulate_faces
    from ..render.scene import LineLayer, LineStyle
    from ..render.strokes import Polylines

    outline = Polylines(faces.ptr, faces.points, np.ones(faces.count, bool))
    layers = [
        FillLayer(faces, triangulate_faces(faces) if triangles is None else triangles, colors),
        LineLayer(line_geometry(None, outline), LineStyle(line_width / 3, "world", EDGE)),
    ]
    if segments is not None:
        layers.append(LineLayer(line_geometry(segments), LineStyle(line_width, "world", LINE)))
    return layers


def deviation_layers(design, look, vmax: float = DEVIATION_MAX) -> list:
    """The style's layers for a design (the viewer draws them over its own background)."""
    from ..draw import ell

    faces, colors = deviation_faces(design, vmax)
    tris = structure_triangles(design.structure)
    return patch_layers(faces, colors, look.line_width * ell(design), design.segments, tris)


def deviation_scene(design, look, vmax: float = DEVIATION_MAX):
    """The render Scene of the ``deviation`` style (what ``draw.scene_for`` returns for it)."""
    from ..render.scene import Background, Scene

    bg = look.background or "#ffffff"
    return Scene(tuple(deviation_layers(design, look, vmax)), Background(bg), design.bounds())


def deviation_svg(design, look, vmax: float = DEVIATION_MAX) -> str:
    """The ``deviation`` style as SVG text (filled polygons, outlines, motif lines)."""
    from ..draw import ell
    from ..svg import _fmt, view_box

    faces, colors = deviation_faces(design, vmax)
    bx, by, bw, bh = view_box(design.bounds(), look.margin)
    f = _fmt(max(bw, bh))
    w = look.line_width * ell(design)
    rgb = np.round(colors[:, :3] * 255).astype(int)
    hexes = [f"#{r:02x}{g:02x}{b:02x}" for r, g, b in rgb]
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{f(bx)} {f(by)} {f(bw)} {f(bh)}">',
        f'<rect x="{f(bx)}" y="{f(by)}" width="{f(bw)}" height="{f(bh)}" '
        f'fill="{look.background or "#ffffff"}"/>',
        f'<g stroke="{EDGE}" stroke-width="{f(w / 3)}" stroke-linejoin="round">',
    ]
    for g in range(faces.count):
        q = faces.points[faces.ptr[g] : faces.ptr[g + 1]]
        pts = " ".join(f"{f(x)},{f(-y)}" for x, y in q)
        parts.append(f'<polygon points="{pts}" fill="{hexes[g]}"/>')
    parts.append("</g>")
    seg = design.segments
    d = " ".join(f"M{f(a)} {f(-b)}L{f(c)} {f(-e)}" for a, b, c, e in seg)
    parts.append(
        f'<path d="{d}" fill="none" stroke="{LINE}" stroke-width="{f(w)}" stroke-linecap="round"/>'
    )
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
