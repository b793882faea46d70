"""Which runs and face triangles of a globe each hemisphere's pass draws: culled on the CPU per
view, so that the GPU shades only what can show (no GL here).

A pass keeps the pixels of its side by the facing value (globe.glsl), which is affine in the
point and so linear along a run's chord and across a flat face triangle; a pixel of a run takes
the facing at its clamped place along the chord (pattern.frag), a pixel of a triangle the
interpolated one (globe_fill.frag). A run therefore has a pixel in the front pass only if one of
its ends faces the eye (max ≥ 0), and in the back pass only if one end faces away (min < 0); a
triangle likewise by its three vertices. The test is exact for what the passes draw; ``EPS``
covers the float32 the shaders compute in, so that a run on the horizon is drawn by both passes
(each keeps its own pixels of it) and never by neither.

Measured on llvmpipe (``sphere --points 300``, 1280×720, 12,516 runs): a run costs its four
vertices and two triangles in every pass it is sent to even when the vertex shader moves it off
screen, about 4 ms a pass; sent only where it shows, the front pass gets about 40 % of the runs
and the back 60 %.
"""

from __future__ import annotations

import numpy as np

#: facing margin: float32 in the shaders against float64 here (facing is at most 1 in size)
EPS = 1e-5


def run_sides(fa: np.ndarray, fb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(front, back)`` int64 indices of the runs with facing ``fa`` at their start and ``fb``
    at their end (both ``(R,)``) that have pixels in the front and in the back pass."""
    front = np.flatnonzero(np.maximum(fa, fb) >= -EPS)
    back = np.flatnonzero(np.minimum(fa, fb) < EPS)
    return front, back


def front_triangles(tri: np.ndarray, facing: np.ndarray) -> np.ndarray:
    """The rows of ``tri (T, 3)`` (vertex ids into ``facing``) with a pixel in the front pass."""
    if not len(tri):
        return tri
    return tri[facing[tri].max(axis=1) >= -EPS]


__all__ = ["EPS", "front_triangles", "run_sides"]
