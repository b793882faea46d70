"""``--finish frame``: the design clipped to a rectangle or circle and bordered by a band.

The frame is fixed per structure (computed at the default τ and θ, like ℓ), so a live τ/θ
animation moves the pattern under a still frame. Its outline is the largest rectangle (the
design's bounding box shrunk about its centre) or circle (shapely's maximum inscribed circle)
inside the union of the design's faces, pulled in by ``INSET`` ℓ so that a moving τ does not
expose its edge.

It is drawn as two layers over the pattern, so that the strands *run into* the border rather
than stop at a cut (a cut would need new points every frame):

1. a mask: the plane outside the frame's centre line, in the background colour (faces: four
   rectangles around a rectangular frame, a ring of quads around a circle);
2. the border: one closed band along the outline, ``BORDER`` times the band half-width each
   side (its fill and outline in the look's colours), which covers the strands' ends.

Both layers carry their own point table, which no frame changes.
"""

from __future__ import annotations

import numpy as np

#: how far inside the faces' union the frame's outer edge stays (in ℓ)
INSET = 1.0
#: the border band's half-width, in units of the look's band (or line) half-width
BORDER = 2.5
#: vertices of a circular frame
CIRCLE_SIDES = 192


def frame_outline(structure, kind: str, ell: float, pad: float) -> np.ndarray:
    """(n,) complex: the frame's centre line, counter-clockwise (world), for ``kind`` 'rect' or
    'circle'; ``pad``: the border's half-width (world), kept inside the faces too."""
    import shapely
    from shapely.geometry import Polygon, box

    from freeform.engine.motifs import evaluate as evaluate_motifs
    from freeform.engine.params import Params

    geo = evaluate_motifs(structure.motifs, Params().tau, Params().theta, structure.cache)
    st = structure.strands
    z = geo.points
    polys = []
    for g in range(st.n_faces):
        q = z[st.face_ids[st.face_ptr[g] : st.face_ptr[g + 1]]]
        if len(q) >= 3:
            polys.append(Polygon(np.c_[q.real, q.imag]).buffer(0))
    union = shapely.unary_union(polys).buffer(1e-9 * ell).buffer(-(INSET * ell + pad))
    if union.is_empty or union.area <= 0:
        from freeform.engine.errors import ParameterError

        raise ParameterError(
            "--finish frame: the design is too small for a frame inside its faces (use "
            "--finish rosettes or a larger complex)"
        )
    if kind == "circle":
        line = shapely.maximum_inscribed_circle(union, tolerance=0.01 * ell)
        (cx, cy), (px, py) = np.asarray(line.coords)
        r = float(np.hypot(px - cx, py - cy))
        t = 2 * np.pi * np.arange(CIRCLE_SIDES) / CIRCLE_SIDES
        return complex(cx, cy) + r * np.exp(1j * t)
    x0, y0, x1, y1 = union.bounds
    c = union.representative_point() if not union.contains(union.centroid) else union.centroid
    cx, cy = c.x, c.y
    lo, hi = 0.0, 1.0  # the box (x0..x1, y0..y1) shrunk about (cx, cy) by s: the largest inside
    for _ in range(40):
        s = 0.5 * (lo + hi)
        b = box(cx + s * (x0 - cx), cy + s * (y0 - cy), cx + s * (x1 - cx), cy + s * (y1 - cy))
        lo, hi = (s, hi) if union.contains(b) else (lo, s)
    bx0, by0 = cx + lo * (x0 - cx), cy + lo * (y0 - cy)
    bx1, by1 = cx + lo * (x1 - cx), cy + lo * (y1 - cy)
    return np.array([complex(bx0, by0), complex(bx1, by0), complex(bx1, by1), complex(bx0, by1)])


def mask_faces(outline: np.ndarray, far: float):
    """(points, ptr, ids): convex quads covering the plane from the outline out to ``far``
    beyond it (one quad per outline edge, between the edge and its copy pushed out)."""
    n = len(outline)
    c = outline.mean()
    out = c + (outline - c) * (1.0 + far / np.abs(outline - c).min())
    pts = np.concatenate([outline, out])
    ids = []
    for i in range(n):
        j = (i + 1) % n
        ids += [i, j, n + j, n + i]  # counter-clockwise: the outline runs ccw, out beyond it
    return pts, np.arange(0, 4 * n + 1, 4), np.asarray(ids, np.int64)


def frame_layers(structure, look, stroke, ell: float, background) -> tuple:
    """The mask and border ``PatternLayer``s of a framed drawing (see the module docstring)."""
    from dataclasses import replace

    from freeform.render.faces import FaceFill
    from freeform.render.pattern import PatternLayer
    from freeform.render.runs import StrandNet, build_runs
    from freeform.render.scene import rgba

    def make():
        pad = BORDER * stroke.half_width
        outline = frame_outline(structure, look.frame, ell, pad)
        return outline

    outline = structure.derived.get(
        ("frame", "outline", look.frame, float(stroke.half_width)), make
    )
    n = len(outline)
    x = np.abs(outline - outline.mean()).max()
    pts, ptr, ids = mask_faces(outline, 4.0 * x)
    bg = np.asarray(rgba(background), np.float64)
    mask = PatternLayer(
        StrandNet([0], [], [], np.zeros((0, 2)), np.zeros((0, 2)), []),
        build_runs(StrandNet([0], [], [], np.zeros((0, 2)), np.zeros((0, 2)), [])),
        pts,
        None,
        FaceFill(ptr, ids, np.tile(bg, (len(ptr) - 1, 1))),
    )
    net = StrandNet([0, n], np.arange(n), [True], np.zeros((0, 2)), np.zeros((0, 2)), [False] * n)
    border_stroke = replace(stroke, half_width=BORDER * stroke.half_width,
                            outline=min(stroke.outline, BORDER * stroke.half_width))  # fmt: skip
    border = PatternLayer(net, build_runs(net), outline.astype(np.complex128), border_stroke)
    return mask, border, outline


__all__ = ["BORDER", "INSET", "frame_layers", "frame_outline", "mask_faces"]
