"""A design as pixels: the composition (``render.compose``) rendered off-screen, as a numpy
image or straight into a PNG file (tiled beyond the GPU's limits, streamed, written
atomically)."""

from __future__ import annotations

import numpy as np

from freeform.engine.design import Design
from freeform.look import Look
from freeform.render.compose import image_margin, scene_for


def render_image(
    design: Design, look: Look, size: tuple[int, int], window=None, **kw
) -> np.ndarray:
    """The design as an (H, W, 4) uint8 image, row 0 at the top (headless, through EGL).

    window : (xmin, ymin, xmax, ymax) of a periodic design's wallpaper to show (default
    ``look.periods`` periods). Keyword arguments go to ``freeform.render.offscreen.render``
    (``tile``, ``ctx``, ``view``).
    """
    from freeform.render.offscreen import render

    scene = scene_for(design, look, window)
    return render(scene, size, margin=image_margin(design, look), **kw)


def write_png(design: Design, look: Look, path, size: tuple[int, int], window=None, **kw) -> None:
    """Render to a PNG file, tiled beyond the GPU's limits and written atomically."""
    from freeform.render.offscreen import render_png

    scene = scene_for(design, look, window)
    render_png(scene, path, size, margin=image_margin(design, look), **kw)


__all__ = ["render_image", "write_png"]
