"""The deviation style on the GPU (quality branch): filler pixels carry their ramp colour."""

import numpy as np

from freeform.engine.complex.generators import hex_lattice
from freeform.engine.design.planar import build_structure, evaluate
from freeform.engine.params import Params
from freeform.render import View, render
from freeform.render.scene.compose import scene_for
from freeform.render.scene.deviation import deviation_faces
from freeform.render.style.look import Look


def test_filler_pixels_have_their_deviation_colour(ctx):
    d = evaluate(build_structure(hex_lattice((5, 5))), Params(tau=0.7))
    faces, colors = deviation_faces(d)
    scene = scene_for(d, Look(style="deviation", line_width=0.01))
    x0, y0, x1, y1 = d.bounds()
    size = 400
    scale = 0.9 * size / max(x1 - x0, y1 - y0)
    view = View(size, size, scale, (0.5 * (x0 + x1), 0.5 * (y0 + y1)))
    img = render(scene, (size, size), view=view, ctx=ctx)
    checked = total = 0
    for g in range(faces.count):
        q = faces.points[faces.ptr[g] : faces.ptr[g + 1]]
        if len(q) != 5:
            continue
        # a point well inside the filler, off its motif lines: between the centroid and o
        p = 0.5 * (q.mean(axis=0) + q[0])
        px, py = (int(v) for v in view.world_to_pixel(p[None])[0])
        if not (0 <= px < size and 0 <= py < size):
            continue
        total += 1
        want = np.round(colors[g, :3] * 255)
        if np.abs(img[py, px, :3].astype(float) - want).max() <= 4:
            checked += 1
    assert total > 30 and checked >= 0.95 * total, (checked, total)
