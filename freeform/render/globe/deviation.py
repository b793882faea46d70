"""The ``deviation`` style on a globe: the arrangement's faces that belong to fillers coloured by
how far their fillers are from regular, on the plane's fixed scale (``render.scene.deviation``),
every other face as in ``filled``.

The plane's style fills the patch polygons themselves; a globe draws the faces of the strands'
arrangement (``strands.face_ptr``), and those do not follow the polygons' edges: a rosette's
petal holds a vertex of its cyclic polygon and reaches into the two fillers beside it. Which
faces are the fillers' is read from the point table's blocks (``engine.pattern.motifs``: star
midpoints, star points, star crossings, filler midpoints, filler apexes): a face with no star
point or crossing among its vertices lies among fillers only, and the fillers it belongs to are
those of its apexes. Measured on ``sphere --points 300``: such a face is either a filler's
centre (its own n apexes and n midpoints) or the small face round a face's incentre, shared by
the three fillers meeting there, which gets the mean of their deviations. Stars, petals and the
kites between a star's arms keep the palette's colours, so the rosettes read as in ``filled``
and the fillers' regions between them go green to red.

The assignment is combinatorial, kept per structure; a frame measures the fillers at its τ
(``engine.quality.sphere`` on the sphere; a plane or disk design lifted onto the globe is
measured in the plane, ``engine.quality.deviation``) and averages them into the faces.
"""

from __future__ import annotations

import numpy as np

from freeform.render.scene.deviation import deviation_colors
from freeform.render.style.palettes import palette
from freeform.render.style.resolved import ResolvedStyle, background_for, class_colors, look_of


def face_fillers(structure):
    """``(faces (k,), weights (k, F) sparse)``: the arrangement's faces that lie among fillers
    and, row by row, the weights (1 / count) of the drawn fillers
    (``engine.quality.deviation.fillers`` order) whose apexes they hold; per structure
    (``structure.derived``)."""

    def make():
        from scipy.sparse import csr_matrix

        from freeform.engine.quality.deviation import fillers

        st, mt = structure.strands, structure.motifs
        fl = fillers(structure)
        S, Q = mt.n_star, mt.n_fill
        row = np.full(structure.patch.n_polygons, -1, np.int64)
        row[fl.poly] = np.arange(fl.count)
        ptr = np.asarray(st.face_ptr, np.int64)
        ids = np.asarray(st.face_ids, np.int64)
        face = np.repeat(np.arange(len(ptr) - 1), np.diff(ptr))
        starry = np.zeros(len(ptr) - 1, bool)
        starry[face[(ids >= S) & (ids < 3 * S)]] = True  # a star point or a star crossing
        apex = ids >= 3 * S + Q
        f = face[apex]
        filler = row[np.asarray(mt.fill_poly)[ids[apex] - 3 * S - Q]]
        keep = ~starry[f] & (filler >= 0)
        pairs = np.unique(np.stack([f[keep], filler[keep]], 1), axis=0)
        faces, inverse, count = np.unique(pairs[:, 0], return_inverse=True, return_counts=True)
        weights = csr_matrix(
            (1.0 / count[inverse], (inverse, pairs[:, 1])), shape=(len(faces), fl.count)
        )
        return faces, weights

    return structure.derived.get(("globe_deviation", "faces"), make)


def filler_deviations(design) -> np.ndarray:
    """(F,) deviation of the design's drawn fillers at its τ (``engine.quality.deviation.fillers``
    order): measured on the sphere for a design on the sphere, in the plane for a lifted one."""
    if design.is_globe:
        from freeform.engine.quality.sphere import sphere_design_deviation

        return sphere_design_deviation(design)[1]
    from freeform.engine.quality.deviation import design_deviation

    return design_deviation(design)[1]


def globe_face_colors(design, look, hide_background: bool = False) -> np.ndarray | None:
    """``(G, 4)`` straight-alpha colours of the design's arrangement faces in the ``deviation``
    style (module docstring), or None for any other style (the globe's own palette colours).
    ``look``: the globe's ``ResolvedStyle`` (its faces' colours, resolved once: the per-frame
    path) or a ``Look`` (resolved here); ``hide_background``: faces in the background colour
    get alpha 0 (the SVG's)."""
    flags = look_of(look)
    if flags.style != "deviation":
        return None
    if isinstance(look, ResolvedStyle) and look.face_colors is not None:
        colors, hidden = look.face_colors.copy(), look.in_background
    else:
        pal = palette(flags.palette)
        colors, hidden = class_colors(
            flags, pal, background_for(flags, pal), design.structure.strands
        )
    if hide_background:
        colors[hidden] = 0.0
    faces, weights = face_fillers(design.structure)
    if len(faces):
        colors[faces] = deviation_colors(weights @ filler_deviations(design))
    return colors


__all__ = ["face_fillers", "filler_deviations", "globe_face_colors"]
