"""The viewer's live wallpaper of a periodic design: one period on the GPU, drawn as GL
instances of the lattice translations that reach the view (``render.wallpaper.stamped``'s machinery,
used for PNG output, here for a window drawn frame after frame).

What moves what:

- a τ/θ frame (``set_frame``) uploads one period's coordinates: the period's run rows and face
  vertices (``wallpaper.Wallpaper.points`` of the design's point table), whatever the number
  of copies on screen;
- a pan or a zoom (``draw`` with another view) changes only the copies: the translations
  reaching the view (``StampedScene.window_copies``, with its quarter-period margin, so bands
  and caps reaching in are drawn), eight bytes a copy, written when they or the scale change;
- nothing rebuilds the static buffers (run tables, face triangles, colours) but a new look
  (``LiveDrawing.set_look``), which makes a new drawing.

Tiny periods. Where a view would draw more than ``LIVE_LOD_PRIMITIVES`` instanced primitives,
it is drawn from one period's image (``period_texture.PeriodTexture``), as a PNG of a window of
tiny periods is past ``period_texture.LOD_PRIMITIVES``. The viewer's threshold is lower than the
output's: a frame should take a fraction of a second, and at 1280×720 on llvmpipe (2 shared
cores) the period texture drew ``torus-hex 6x6`` interlaced in 200–230 ms whatever the zoom,
instances in 150 ms at 0.22 M primitives, 450 ms at 0.89 M and 4.2 s at 5.6 M (the output's
threshold, 10 M, would allow 8 s a frame). It is where the two cost about the same, periods
about 100 pixels across, whose image the period texture draws faithfully (``LOD_CORRELATION``
was measured at periods of 50 to 150 pixels). The image depends on the frame's coordinates and
on the scale only, so a pan at one scale reuses it; a τ/θ frame or a zoom draws it again. The
output's ``wallpaper_primitives`` limit is not applied: past the threshold the period texture
is drawn unless a period is bigger than ``LOD_TEXTURE / LOD_SAMPLES`` pixels, when few
periods fit the window anyway (and the camera zooms out no further than ``camera.MIN_ZOOM``).

Seams and crossings are those of the stamped PNG (``render.wallpaper.stamped``): the period's pieces
are cut mid-segment where a strand leaves the cell, and every crossing lies in one piece of one
copy, so the over/under alternation continues across copies.
"""

from __future__ import annotations

import numpy as np

from freeform.render.plane.tables import LayerTables, layer_tables
from freeform.render.scene.layers import as_pattern
from freeform.render.scene.view import Tile, View
from freeform.render.wallpaper.period_texture import PeriodTexture, instanced_primitives, lod_wanted
from freeform.render.wallpaper.stamped import StampedScene, period_wallpaper

#: instanced primitives past which a view is drawn from the period texture (module docstring)
LIVE_LOD_PRIMITIVES = 500_000


def period_tables(structure, look, layer) -> tuple[LayerTables]:
    """The tables of a live wallpaper's period layer (run rows, faces, triangles), kept on
    ``structure.derived`` for the last few looks (``look``: a look or its resolved style):
    made once, by whoever asks first (the viewer's builder through ``live.warm_drawing``, else
    the render thread)."""
    from freeform.render.scene.compose import RecentWindows
    from freeform.render.style.resolved import look_of

    recent = structure.derived.get(("tables", "stamped"), RecentWindows)
    return recent.get(look_of(look), lambda: (layer_tables(layer),))


class LiveWallpaper:
    """One period of a periodic design prepared on a renderer, drawn per view as the
    instances that reach it (see the module docstring). ``design``: the first frame; ``look``:
    a look or its resolved style (``scene.style``)."""

    def __init__(self, renderer, design, look, window, lod: bool | None = None) -> None:
        structure = design.structure
        self.renderer = renderer
        self.scene = StampedScene(design, look, window, lod)
        self.wallpaper = period_wallpaper(structure)[0]
        tables = period_tables(structure, self.scene.look, as_pattern(self.scene.period_layer))
        self.prepared = renderer.prepare(self.scene.period_scene(), tables)
        self._max_side = int(renderer.ctx.info["GL_MAX_RENDERBUFFER_SIZE"])
        self._texture = None  # the period texture of the last frame at one scale

    @property
    def layer(self):
        """The prepared period layer (``pattern.PreparedPattern``)."""
        return self.prepared.layers[0]

    @property
    def from_texture(self) -> bool:
        """Whether the last draw since the last frame came from the period texture."""
        return self._texture is not None

    def set_frame(self, design) -> None:
        """Upload one period's coordinates of ``design`` (a design of this structure)."""
        pts = self.wallpaper.points(design.geometry.points)
        check = bool(design.geometry.broken_fillers or design.geometry.broken_stars)
        self.layer.set_frame(pts, None, check)
        self._drop_texture()

    def view_window(self, view: View, tile: Tile) -> tuple[float, float, float, float]:
        """The world rectangle ``tile`` of ``view`` shows (a pixel more on every side)."""
        return self.scene.tile_window(view, tile)

    def draw(self, view: View, target, tile: Tile | None = None) -> int:
        """Draw ``tile`` of ``view`` (all of it when None) into ``target``; returns the copies
        drawn as instances (0: drawn from the period texture)."""
        tile = tile or Tile(0, 0, view.width, view.height)
        scene = self.scene
        if self._lod(view, tile):
            if self._texture is None or self._texture.view.scale != view.scale:
                self._drop_texture()
                self._texture = PeriodTexture(self.renderer, self.prepared, scene, view)
            self._texture.view = view  # (the texture depends on the scale, not the centre)
            self._texture(tile, target)
            return 0
        self._drop_texture()  # (instanced: this scale's image is not needed)
        copies = scene.window_copies(scene.window)
        layer = self.layer
        if layer.copies is None or not np.array_equal(layer.copies, copies):
            layer.set_copies(copies)  # (uploaded by the draw, eight bytes a copy)
        self.renderer.draw(self.prepared, view, tile, target)
        return len(copies)

    def primitives(self, view: View, tile: Tile | None = None) -> float:
        """About how many primitives ``tile`` of ``view`` draws as instances (the scene's
        window becomes what the tile shows)."""
        self.scene.window = self.view_window(view, tile or Tile(0, 0, view.width, view.height))
        return instanced_primitives(self.scene, view)

    def _lod(self, view: View, tile: Tile) -> bool:
        """Whether ``view`` is drawn from the period texture (``scene.lod`` forces it)."""
        self.primitives(view, tile)  # (the window lod_wanted counts periods in)
        if self.scene.lod is not None:
            return self.scene.lod
        return lod_wanted(self.scene, view, self._max_side, LIVE_LOD_PRIMITIVES)

    def _drop_texture(self) -> None:
        if self._texture is not None:
            self._texture.__exit__(None, None, None)
            self._texture = None

    def release(self) -> None:
        self._drop_texture()
        self.prepared.release()


__all__ = ["LiveWallpaper", "period_tables"]
