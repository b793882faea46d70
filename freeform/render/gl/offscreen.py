"""Off-screen rendering: tiles of a view into a multisampled framebuffer, read back as numpy.

An image larger than the tile size is drawn tile by tile; every tile draws the *same* view
(shaders see full-image pixel coordinates, see ``render.scene.view``), so the stitched result
equals the untiled render. Tiles are produced one band (a row of tiles) at a time;
``render_png`` streams bands to the PNG writer, so GPU memory holds one tile and CPU memory one
band.

Output arrays are ``(H, W, 4) uint8``, row 0 the top of the image, straight (not premultiplied)
alpha. The same input always gives the same bytes.
"""

from __future__ import annotations

import os
import weakref
from collections.abc import Iterator

import moderngl
import numpy as np

from freeform.engine.io.atomic import atomic_open
from freeform.engine.memory import trim
from freeform.engine.progress import report
from freeform.render.errors import RenderError
from freeform.render.gl.context import headless_context
from freeform.render.gl.renderer import Renderer, Target
from freeform.render.plane.layer import PatternLayer
from freeform.render.png import PngWriter, filter_rows
from freeform.render.scene.records import Scene
from freeform.render.scene.view import Tile, View, fit_view

#: Default tile edge (pixels): a 4096² tile with 4× MSAA holds about 0.5 GiB of GPU memory.
DEFAULT_TILE = 4096
#: Most bytes of one band of tiles held on the CPU (rows are fewer for very wide images).
BAND_BYTES = 256 * 2**20
#: a scene of more primitives is drawn in tiles of at most BIG_TILE: llvmpipe bins every
#: primitive a tile holds before it rasterises them, and with a 4× MSAA target of 4096² a
#: 100,000-point design's tile held ~1 GB (2048²: a quarter, for ~10 % more time)
BIG_PRIMITIVES = 5_000_000
BIG_TILE = 2048
#: bytes of (RGBA) pixels handed to the PNG encoder at once
PNG_ROW_BYTES = 16 * 2**20

_renderers: weakref.WeakKeyDictionary[moderngl.Context, Renderer] = weakref.WeakKeyDictionary()


def renderer_for(ctx: moderngl.Context) -> Renderer:
    """The cached ``Renderer`` of a context."""
    if ctx not in _renderers:
        _renderers[ctx] = Renderer(ctx)
    return _renderers[ctx]


def default_tile(ctx: moderngl.Context) -> int:
    """``DEFAULT_TILE``, or less where the GPU's renderbuffer or viewport limits are smaller."""
    info = ctx.info
    return int(min(DEFAULT_TILE, info["GL_MAX_RENDERBUFFER_SIZE"], *info["GL_MAX_VIEWPORT_DIMS"]))


def unpremultiply(rgba: np.ndarray) -> np.ndarray:
    """Premultiplied ``(..., 4) uint8`` → straight alpha, in place when any alpha < 255."""
    alpha = rgba[..., 3]
    if alpha.min() == 255:
        return rgba
    a = alpha.astype(np.float32)
    with np.errstate(divide="ignore", invalid="ignore"):
        rgb = np.where(a[..., None] > 0, rgba[..., :3] * (255.0 / a[..., None]), 0.0)
    rgba[..., :3] = np.clip(np.round(rgb), 0, 255).astype(np.uint8)
    return rgba


def scene_primitives(scene) -> int:
    """Runs and face vertices of a scene's pattern layers (what a tile's draw bins)."""
    n = 0
    for layer in getattr(scene, "layers", ()):
        if isinstance(layer, PatternLayer):  # (other layers: a few explicit lines or faces)
            n += layer.runs.count + (len(layer.faces.ids) if layer.faces is not None else 0)
    return n


def resolve_view(scene: Scene, size: tuple[int, int], view: View | None, margin: float) -> View:
    """``view`` if given (its size must equal ``size``), else the scene's bounds fitted."""
    if view is None:
        return fit_view(scene.world_bounds(), size, margin, scene.pad_px())
    if view.size != tuple(size):
        raise RenderError(f"view is {view.width}×{view.height} but size is {size}")
    return view


def iter_bands(
    scene: Scene,
    size: tuple[int, int],
    *,
    view: View | None = None,
    margin: float = 0.05,
    tile: int | None = None,
    samples: int | None = None,
    ctx: moderngl.Context | None = None,
) -> Iterator[np.ndarray]:
    """Render ``scene`` in horizontal bands, top to bottom: ``(h_i, W, 4) uint8`` each.

    size : (W, H) pixels; view : the world→pixel map (default: fit the scene with ``margin``);
    tile : tile edge in pixels (default ``default_tile``); samples : MSAA samples, 0 for none,
    None for automatic: 4 when a layer has polygon edges to smooth (fills), else none (strokes
    compute their own exact coverage, so MSAA would not change them).
    """
    ctx = ctx or headless_context()
    width, height = (int(s) for s in size)
    view = resolve_view(scene, (width, height), view, margin)
    tile = _tile_edge(scene, ctx, view, tile)
    renderer = renderer_for(ctx)
    if samples is None:
        samples = 4 if scene.needs_msaa() else 0
    # a band (a row of tiles) is held in memory whole: keep it under BAND_BYTES
    rows = min(tile, max(64, BAND_BYTES // (4 * width)))
    target = Target.offscreen(ctx, (min(tile, width), min(rows, height)), samples)
    tiles = view.tiles((target.size[0], target.size[1]))
    try:
        if hasattr(scene, "period_scene"):
            yield from _stamped_bands(renderer, scene, view, tiles, width, target)
        else:
            yield from _composed_bands(renderer, scene, view, tiles, width, target)
    finally:
        target.release()


def _tile_edge(scene, ctx: moderngl.Context, view: View, tile: int | None = None) -> int:
    """The tile edge a render of ``scene`` uses: ``tile`` (default ``default_tile``, at most
    ``BIG_TILE`` for a scene of more than ``BIG_PRIMITIVES``), within the GPU's limits; a
    wallpaper (``render.wallpaper.stamped``: one period, copies per tile) at most its own
    ``tile_edge``, and planned here (instanced or from one period's image; refused past the
    limits)."""
    info = ctx.info
    if tile is None and scene_primitives(scene) > BIG_PRIMITIVES:
        tile = min(default_tile(ctx), BIG_TILE)
    tile = min(
        int(tile or default_tile(ctx)),
        int(info["GL_MAX_RENDERBUFFER_SIZE"]),
        *(int(v) for v in info["GL_MAX_VIEWPORT_DIMS"]),
    )
    if tile < 1:
        raise RenderError(f"tile size must be positive, got {tile}")
    if hasattr(scene, "period_scene"):
        tile = min(tile, scene.tile_edge(view))
        scene.plan(view, int(info["GL_MAX_RENDERBUFFER_SIZE"]))
    return tile


def _stamped_bands(renderer, scene, view: View, tiles, width: int, target) -> Iterator[np.ndarray]:
    """A wallpaper's bands: its one period prepared once, each tile drawn by the scene's
    drawer (the copies reaching it as instances, or from the period texture)."""
    done = 0
    with (
        renderer.prepare(scene.period_scene()) as prepared,
        scene.drawer(renderer, prepared, view) as draw,
    ):
        for band in _bands(tiles, width):
            for t, out in band:
                report("wallpaper", done, len(tiles), "tiles")
                done += 1
                draw(t, target)
                out[:] = target.read(t.w, t.h)
            yield unpremultiply(band.pixels)
    report("wallpaper", done, len(tiles), "tiles")


def _composed_bands(renderer, scene, view: View, tiles, width: int, target) -> Iterator[np.ndarray]:
    """A scene's bands: prepared for its one frame (less kept), each tile drawn in turn."""
    trim()  # what building the structure and the scene freed, back to the kernel
    report("draw", 0, len(tiles), "tiles")
    with renderer.prepare(scene, one_frame=True) as prepared:  # drawn once: less kept
        trim()  # the upload's temporaries
        done = 0
        for band in _bands(tiles, width):
            for t, out in band:
                renderer.draw(prepared, view, t, target)
                out[:] = target.read(t.w, t.h)
                done += 1
                report("draw", done, len(tiles), "tiles")
            yield unpremultiply(band.pixels)


class _Band(list):
    """One row of tiles: ``(tile, its slice of pixels)`` pairs over ``pixels``."""

    pixels: np.ndarray


def _bands(tiles: list[Tile], width: int) -> Iterator[_Band]:
    for y0 in sorted({t.y0 for t in tiles}):
        row = [t for t in tiles if t.y0 == y0]
        band = _Band()
        band.pixels = np.empty((row[0].h, width, 4), dtype=np.uint8)
        band += [(t, band.pixels[:, t.x0 : t.x0 + t.w]) for t in row]
        yield band


def render(
    scene: Scene,
    size: tuple[int, int],
    *,
    view: View | None = None,
    margin: float = 0.05,
    tile: int | None = None,
    samples: int | None = None,
    ctx: moderngl.Context | None = None,
) -> np.ndarray:
    """Render ``scene`` to an ``(H, W, 4) uint8`` array (row 0 = top, straight alpha)."""
    width, height = (int(s) for s in size)
    out = np.empty((height, width, 4), dtype=np.uint8)
    y = 0
    for band in iter_bands(
        scene, (width, height), view=view, margin=margin, tile=tile, samples=samples, ctx=ctx
    ):
        out[y : y + len(band)] = band
        y += len(band)
    return out


def render_png(
    scene: Scene,
    path: str | os.PathLike,
    size: tuple[int, int],
    *,
    view: View | None = None,
    margin: float = 0.05,
    tile: int | None = None,
    samples: int | None = None,
    rgb: bool = False,
    compress_level: int = 6,
    ctx: moderngl.Context | None = None,
    text: dict[str, str] | None = None,
    dpi: float | None = None,
) -> None:
    """Render ``scene`` straight into a PNG file (streamed by bands, written atomically).

    ``rgb=True`` drops the alpha channel (right for an opaque background); ``text``: PNG
    text chunks (keyword → value); ``dpi``: the resolution its pHYs chunk records.
    """
    width, height = (int(s) for s in size)
    channels = 3 if rgb else 4
    done = 0
    with atomic_open(path) as fh:
        writer = PngWriter(fh, width, height, channels, compress_level, text, dpi)
        for band in iter_bands(
            scene, (width, height), view=view, margin=margin, tile=tile, samples=samples, ctx=ctx
        ):
            # encoded a few rows at a time: the "png" stage reports as it goes (a band of
            # 8000-pixel rows takes seconds to compress), and no RGB copy of a whole band
            step = max(1, PNG_ROW_BYTES // (4 * width) // filter_rows(width, channels))
            step *= filter_rows(width, channels)  # the writer's own grouping: the same bytes
            for y in range(0, len(band), step):
                writer.write_rows(np.ascontiguousarray(band[y : y + step, :, :channels]))
                done += len(band[y : y + step])
                report("png", done, height, "rows")
        writer.close()


__all__ = [
    "DEFAULT_TILE",
    "Tile",
    "default_tile",
    "iter_bands",
    "render",
    "render_png",
    "renderer_for",
    "unpremultiply",
]
