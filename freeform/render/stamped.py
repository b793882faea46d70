"""A wallpaper drawn tile by tile, each tile stamping only the periods that reach it.

The plain path (``compose.Composition`` over one window) builds the virtual point table, the
strand net and the runs of *every* period in the window at once, so memory grows with the
number of periods (4.5 GB for 64×64 periods of ``torus-hex --grid 6x6``). Here the image is cut
into tiles that each cover at most ``PERIODS_PER_TILE`` period cells; every tile gets its own
composition over the tile's world rectangle (``build_wallpaper`` adds its margin of a quarter
period, so bands and caps that reach into the tile from a copy outside it are drawn), is
drawn with the *same* full-image view and released before the next. Memory is bounded by one
band of pixels and the index data of ``PERIODS_PER_TILE`` periods, whatever the window.

Pixels: every tile draws the copies around it with the full image's view and the structure's
fixed anchor (the float32 packing of a copy does not depend on which tile draws it), so the
image equals the one-window render except where the two paths blend the same anti-aliased
edge of two overlapping copies in another order (tests compare with ``STAMP_TOLERANCE``).
"""

from __future__ import annotations

import math

import numpy as np

from freeform.render.scene import Scene
from freeform.render.view import Tile, View

#: most period cells one tile's composition covers (bounds the index data held at once)
PERIODS_PER_TILE = 64
#: smallest tile edge (pixels): below this, the per-tile overhead outweighs the memory saved
MIN_TILE = 256
#: per channel, the most a stamped pixel may differ from the one-window render (anti-aliased
#: edges of overlapping copies blended in another order), and the fraction of pixels that may
STAMP_TOLERANCE = 2
STAMP_FRACTION = 0.01


def cell_area(lattice) -> float:
    """Area of one period cell of a lattice given as two rows (x, y)."""
    (ax, ay), (bx, by) = np.asarray(lattice, dtype=np.float64).reshape(2, 2)
    return abs(ax * by - ay * bx)


class StampedScene:
    """The scene of a periodic design's window, handed to the renderer one tile at a time.

    ``offscreen.iter_bands`` recognises it by ``for_tile``: it fits the view to ``bounds``
    like a plain scene, cuts the image into tiles of at most ``tile_edge(view)`` pixels, and
    draws ``for_tile(view, tile)`` into each.
    """

    def __init__(self, design, look, window) -> None:
        from freeform.render.compose import Composition, anchor_point

        self.design = design
        self.look = look
        self.window = tuple(float(v) for v in window)
        self.bounds = self.window
        self.anchor_point = anchor_point(design.structure)
        self._lattice = design.structure.packing.lattice
        self._Composition = Composition
        # one small composition tells the renderer about the layers (MSAA, pixel pads)
        x0, y0 = self.window[:2]
        a = math.sqrt(cell_area(self._lattice))
        self._probe = self._scene((x0, y0, x0 + a, y0 + a))

    def _scene(self, window) -> Scene:
        comp = self._Composition(self.design.structure, self.look, window, keep=False)
        s = comp.scene(self.design)
        return Scene(s.layers, s.background, bounds=self.window, anchor_point=self.anchor_point)

    # --------------------------------------------------- what the renderer asks of a scene
    def world_bounds(self) -> tuple[float, float, float, float]:
        return self.window

    def needs_msaa(self) -> bool:
        return self._probe.needs_msaa()

    def pad_px(self) -> float:
        return self._probe.pad_px()

    def tile_edge(self, view: View) -> int:
        """Pixels a side of a tile covering about ``PERIODS_PER_TILE`` period cells."""
        side = math.sqrt(PERIODS_PER_TILE * cell_area(self._lattice)) * view.scale
        return max(MIN_TILE, int(side))

    def tile_window(self, view: View, tile: Tile) -> tuple[float, float, float, float]:
        """The world rectangle a tile of ``view`` shows (one pixel more on every side)."""
        corners = view.pixel_to_world(
            np.array([[tile.x0 - 1, tile.y0 + tile.h + 1], [tile.x0 + tile.w + 1, tile.y0 - 1]])
        )
        (x0, y0), (x1, y1) = corners
        return (float(x0), float(y0), float(x1), float(y1))

    def for_tile(self, view: View, tile: Tile) -> Scene:
        """The scene of the copies that reach ``tile`` (only they are built)."""
        return self._scene(self.tile_window(view, tile))


def stamped_scene_for(design, look, window=None):
    """A ``StampedScene`` of a periodic design (window default ``design_window``), or the plain
    scene where stamping does not apply (a finite design, the deviation style)."""
    from freeform.render.compose import design_window, scene_for

    look = look.validated()
    if not design.periodic or look.style == "deviation":
        return scene_for(design, look, window)
    return StampedScene(design, look, window or design_window(design, look))


__all__ = ["PERIODS_PER_TILE", "STAMP_TOLERANCE", "StampedScene", "stamped_scene_for"]
