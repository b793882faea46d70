"""A design as pixels: the composition (``render.scene.compose``) rendered off-screen, as a numpy
image or straight into a PNG file (tiled beyond the GPU's limits, streamed, written
atomically). A periodic design's ``tile`` is one period cell of its lattice
(``export.tile``): exactly its aspect, its row offset in a text chunk, and beside it a
rectangular repeat where a sheared lattice has one."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from freeform.engine.design.planar import Design
from freeform.render.scene.compose import image_margin, scene_for
from freeform.render.style.look import Look
from freeform.render.style.resolved import ResolvedStyle, resolve_style


def tile_view(design: Design, look: Look, size: tuple[int, int], rows: int = 1):
    """(TileLayout, window, View) of a periodic design's tile about ``size[0]`` pixels wide
    (``rows`` periods high: a rectangular repeat)."""
    from freeform.export.tile import tile_layout
    from freeform.render.scene.view import View

    layout = tile_layout(design.structure.packing.lattice, int(size[0]))
    W, H = layout.size
    s = layout.scale
    window = (0.0, 0.0, W / s, rows * H / s)
    view = View(W, rows * H, s, (0.5 * W / s, 0.5 * rows * H / s))
    return layout, window, view


def render_image(
    design: Design, look: Look | ResolvedStyle, size: tuple[int, int], window=None, **kw
) -> np.ndarray:
    """The design as an (H, W, 4) uint8 image, row 0 at the top (headless, through EGL); the
    look is resolved once (``render.style.resolved``), or given resolved.

    window : (xmin, ymin, xmax, ymax) of a periodic design's wallpaper to show (default
    ``look.periods`` periods). Keyword arguments go to ``freeform.render.gl.offscreen.render``
    (``tile``, ``ctx``, ``view``). With ``look.tile`` (a periodic design, no window or view
    given) the image is one period cell: its size follows the lattice (``tile_view``), not
    ``size``'s height.
    """
    from freeform.export.legend import draw_legend, legend_entries
    from freeform.render.gl.offscreen import render

    style = resolve_style(look, design.structure)
    if style.look.tile and design.periodic and window is None and "view" not in kw:
        _, window, view = tile_view(design, style.look, size)
        img = render(scene_for(design, style, window), view.size, view=view, **kw)
    else:
        scene = scene_for(design, style, window)
        img = render(scene, size, margin=image_margin(design, style), **kw)
    return draw_legend(img, legend_entries(design.structure, style), style)


def write_png(
    design: Design, look: Look | ResolvedStyle, path, size: tuple[int, int], window=None, **kw
) -> list[Path]:
    """Render to a PNG file, tiled beyond the GPU's limits and written atomically; the files
    written. The look is resolved once (or given resolved). A periodic design's tile
    (``look.tile``, no window) is one period cell with its row offset in a ``freeform:tile``
    text chunk and, for a sheared lattice that realigns within ``export.tile.MAX_ROWS`` rows,
    its rectangular repeat beside it (``NAME-repeat.png``)."""
    from freeform.export.legend import legend_entries
    from freeform.render.gl.offscreen import render_png

    style = resolve_style(look, design.structure)
    if legend_entries(design.structure, style):  # drawn on the image in memory, then written
        return _write_with_legend(design, style, path, size, window, **kw)
    if not (style.look.tile and design.periodic and window is None):
        from freeform.render.wallpaper.stamped import stamped_scene_for

        # a wallpaper is built tile by tile (memory bounded by a tile's periods)
        scene = stamped_scene_for(design, style, window)
        render_png(scene, path, size, margin=image_margin(design, style), **kw)
        return [Path(path)]
    layout, window, view = tile_view(design, style.look, size)
    text = layout.text()
    render_png(scene_for(design, style, window), path, view.size, view=view, text=text, **kw)
    out = [Path(path)]
    if layout.offset and layout.rect_rows:
        p = Path(path)
        rect = p.with_name(p.stem + "-repeat" + p.suffix)
        _, window, view = tile_view(design, style.look, size, layout.rect_rows)
        render_png(scene_for(design, style, window), rect, view.size, view=view, text=text, **kw)
        out.append(rect)
    return out


__all__ = ["render_image", "tile_view", "write_png"]


def _write_with_legend(design, style, path, size, window, **kw) -> list[Path]:
    """The PNG with its legend (``export.legend``): rendered in memory, the legend drawn over
    it, written atomically; images up to ``MAX_LEGEND_PIXELS``."""
    from freeform.engine.errors import ParameterError
    from freeform.export.legend import MAX_LEGEND_PIXELS
    from freeform.render.png import write_png as write_image

    if size[0] * size[1] > MAX_LEGEND_PIXELS:
        raise ParameterError("legend: drawn on images of up to 8192x8192 pixels")
    dpi = kw.pop("dpi", None)
    write_image(path, render_image(design, style, size, window=window, **kw), dpi=dpi)
    return [Path(path)]
