"""Appearance per rosette: ``--band-width local`` (a width factor per point from each rosette's
size) and ``--color-by order|size`` (a rosette's faces by its order or size). The first is
computed once per structure (cached on ``structure.derived``), the second once per resolved
style (``render.style.resolved``), from the engine's records."""

from __future__ import annotations

import numpy as np

from freeform.engine.design.planar import Structure
from freeform.engine.params import Params
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.render.scene.records import rgba
from freeform.render.style.palettes import Palette

#: the local band width's range, as a multiple of the global one
LOCAL_WIDTH_RANGE = (0.3, 1.0)
#: the disk's local factor (each rosette's own ℓ over the design's) is capped at this
DISK_LOCAL_MAX = 100.0
#: the local factor is 1 at this percentile of the strand vertices' blended ℓ (and capped there)
LOCAL_WIDTH_PERCENTILE = 75


def local_width_scale(structure: Structure) -> np.ndarray:
    """(T,) float64: the ``--band-width local`` factor of every point of the motif point table.

    Each drawn rosette i has its own segment length ℓ_i, the median length of the strand
    segments between its own star points (ids of the star blocks whose star edge lies in its
    polygon). A point's factor is a smooth blend of the ℓ_i of the nearest rosettes, weighted
    by exp(−(d / r_i)⁴) with d its distance to centre i and r_i the radius:
    about flat inside a rosette (so its star and petals keep one width) and falling off quickly
    beyond, so a filler between a small and a large rosette takes a width between theirs.
    The factor is 1 at the :data:`LOCAL_WIDTH_PERCENTILE` of the strand vertices and clipped to
    :data:`LOCAL_WIDTH_RANGE`: the larger rosettes keep the look's width, smaller ones narrow
    in proportion (doubt: the fourth power, the percentile and the clip are chosen by eye on
    uniform-sampled designs, where order-8 rosettes sit beside order-16 ones). In the
    Poincaré disk the factor is ℓ_i over the design's ℓ instead (up to ``DISK_LOCAL_MAX``).
    """

    def make() -> np.ndarray:
        geo = evaluate_motifs(structure.motifs, Params().tau, Params().theta, structure.cache)
        z = geo.points
        verts, ell_i = rosette_ells(structure, z)
        if not len(verts):
            return np.ones(len(z))
        blend = _blended(structure, verts, ell_i, z)
        st = structure.strands
        if structure.packing.geometry == "disk":
            # the Poincaré disk: rosettes shrink a hundredfold toward the rim, and ℓ (the
            # median segment, the global width's unit) is the rim's; each rosette takes its
            # own ℓ_i, the look's width in the model's local scale (wider at the centre)
            a, b, inner = _strand_edges(st)
            d = np.abs(z[b[inner]] - z[a[inner]])
            ell = float(np.median(d[d > 0])) if np.any(d > 0) else 1.0
            return np.clip(blend / ell, LOCAL_WIDTH_RANGE[0], DISK_LOCAL_MAX)
        # 1 at the larger rosettes (the look's band width is theirs): only smaller ones narrow
        ref = np.percentile(blend[st.ids], LOCAL_WIDTH_PERCENTILE)
        return np.clip(blend / ref, *LOCAL_WIDTH_RANGE)

    return structure.derived.get(("compose", "local_width_scale"), make)


def _strand_edges(strands):
    """``(a, b, inner)``: consecutive strand vertex ids and whether the step between them is a
    segment (not the step from one strand to the next)."""
    a, b = strands.ids[:-1], strands.ids[1:]
    inner = np.ones(len(a), bool)
    inner[strands.ptr[1:-1] - 1] = False
    return a, b, inner


def rosette_ells(structure: Structure, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(verts (R,), ell (R,))``: the drawn rosettes (kept circles with a cyclic polygon) whose
    own segment length ℓ_i is known, and ℓ_i, the median length at points ``z (T,) complex``
    of the strand segments between their own star points (ids of the star blocks whose star
    edge lies in their polygon)."""
    mo = structure.motifs
    S = len(mo.star_poly)
    a, b, inner = _strand_edges(structure.strands)
    star = inner & (a < 3 * S) & (b < 3 * S)
    pa, pb = mo.star_poly[a[star] % S], mo.star_poly[b[star] % S]
    same = pa == pb
    length = np.abs(z[b[star]] - z[a[star]])[same]
    poly = pa[same]
    patch = structure.patch
    verts = np.flatnonzero(structure.kept & (patch.cyclic_of_vertex >= 0))
    pv = patch.cyclic_of_vertex[verts]
    ell_i = np.array([np.median(length[poly == g]) if np.any(poly == g) else np.nan for g in pv])
    ok = np.isfinite(ell_i) & (ell_i > 0)
    return verts[ok], ell_i[ok]


def _blended(structure: Structure, verts: np.ndarray, ell_i: np.ndarray, z: np.ndarray):
    """(T,) the ℓ_i of the nearest rosettes (at most six) blended at every point of ``z``,
    weighted by exp(−(d / r_i)⁴)."""
    from scipy.spatial import cKDTree

    c = structure.packing.centers[verts]
    r = structure.packing.radii[verts]
    k = min(6, len(verts))
    d, j = cKDTree(c).query(np.c_[z.real, z.imag], k=k)
    d, j = d.reshape(len(z), k), j.reshape(len(z), k)
    g = np.exp(-((d / r[j]) ** 4)) + 1e-12
    return (g * ell_i[j]).sum(axis=1) / g.sum(axis=1)


def rosette_colors(structure: Structure, pal: Palette, by: str, colors: np.ndarray) -> np.ndarray:
    """Star and petal faces of ``colors (G, 4)`` recoloured per rosette (``--color-by``, ``by``
    'order' or 'size') from the palette: each order one of ``palettes.ramp``'s categorical
    colours, each size (circle radius, by rank) a colour along ``palettes.ramp_at``'s ramp.
    A star takes the colour; its petals the colour mixed halfway to the background, so that
    the two still read apart. Other faces keep their colour."""
    from freeform.engine.pattern.finish.rosettes import face_rosette
    from freeform.engine.pattern.strands import STAR

    rose = face_rosette(structure)
    has = rose >= 0
    if not has.any():
        return colors
    rgb = rosette_rgb(structure, pal, by, rose[has])
    petal = 0.5 * (rgb + np.asarray(rgba(pal.background))[:3])
    star = structure.strands.face_kind[has] == STAR
    out = np.array(colors, copy=True)
    out[np.flatnonzero(has), :3] = np.where(star[:, None], rgb, petal)
    out[np.flatnonzero(has), 3] = 1.0
    return out


def _keys(structure: Structure, by: str, verts: np.ndarray) -> np.ndarray:
    """Each rosette's order (star points) or its circle's radius."""
    if by == "order":
        return structure.patch.sizes[structure.patch.cyclic_of_vertex[verts]]
    return np.asarray(structure.packing.radii)[verts]


def rosette_rgb(structure: Structure, pal: Palette, by: str, verts: np.ndarray) -> np.ndarray:
    """(n, 3) sRGB floats: the colour of each rosette ``verts`` (n,) by order or size."""
    from freeform.render.style.palettes import ramp, ramp_at

    key = _keys(structure, by, verts)
    levels = np.unique(_keys(structure, by, np.flatnonzero(structure.kept)))
    rank = np.searchsorted(levels, key)
    if by == "order":
        table = np.array([rgba(c)[:3] for c in ramp(pal, len(levels))])
        return table[rank]
    return ramp_at(pal, rank / max(len(levels) - 1, 1))


#: how many swatches a legend of sizes shows (smallest to largest)
SIZE_SWATCHES = 5


def rosette_legend(structure: Structure, pal: Palette, by: str) -> list[tuple[str, str]]:
    """The legend of ``--color-by order|size``: (label, "#rrggbb") per swatch, every order
    ("order 8", ...) or SIZE_SWATCHES radii from the smallest to the largest rosette's."""
    from freeform.render.style.palettes import ramp, ramp_at

    kept = np.flatnonzero(structure.kept)
    if not len(kept):
        return []
    levels = np.unique(_keys(structure, by, kept))
    if by == "order":
        return [(f"order {int(n)}", c) for n, c in zip(levels, ramp(pal, len(levels)), strict=True)]
    n = min(SIZE_SWATCHES, len(levels))
    t = np.linspace(0.0, 1.0, n)
    picks = levels[np.round(t * (len(levels) - 1)).astype(np.int64)]
    cols = ramp_at(pal, t)
    out = []
    for r, c in zip(picks, cols, strict=True):
        out.append((f"radius {float(r):.3g}", "#" + "".join(f"{round(x * 255):02x}" for x in c)))
    return out


__all__ = [
    "DISK_LOCAL_MAX",
    "LOCAL_WIDTH_PERCENTILE",
    "LOCAL_WIDTH_RANGE",
    "local_width_scale",
    "rosette_colors",
    "rosette_legend",
    "rosette_rgb",
]
