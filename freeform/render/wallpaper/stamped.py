"""A wallpaper drawn as GL instances of one period, tile by tile.

One period's strand pieces, band runs and face triangles
(``engine.pattern.wallpaper.build_wallpaper`` with the single translation 0) are uploaded once;
every image tile then draws the periods that reach it as instances of that one period, each with its
lattice translation (``pattern.PreparedPattern.set_copies``: a ``(K, 2)`` float32 buffer of offsets
in pixels,
``a_copy_px`` in ``view.glsl``). Memory is bounded by the pixels of a band of tiles, one
period's buffers and eight bytes a copy, whatever the window; the time grows with the copies
drawn (their vertices), no longer with any CPU work per copy. Where that would be more than
``period_texture.LOD_PRIMITIVES`` (periods a few pixels across), the tiles are drawn from one
period's image instead (``render.wallpaper.period_texture``), at the cost of the pixels; ``plan``
decides, and refuses an instanced image past the ``wallpaper_primitives`` limit, before anything is
allocated.

Seams. The pieces of a period are cut mid-segment where a strand leaves the period cell (it
runs straight there and nothing crosses), every crossing lies inside one piece of one copy, and
the two halves of a cut segment are the same straight line in both copies, so copies drawn
independently meet without a seam: this is the wallpaper of ``render.scene.compose`` (which builds
every copy's index data at once), drawn from one copy.

Pixels. The copies of a tile are the ones ``build_wallpaper`` would stamp for the tile's
rectangle (``engine.pattern.wallpaper.window_translations``), in the same order, drawn faces first,
then strands, like the one-window render; a copy's points reach the GPU as float32 offsets
from the structure's anchor plus the copy's offset in pixels (computed in float64), where the
one-window render rounds the translated points themselves: the two agree to float32 rounding,
so only anti-aliased edges of overlapping copies may differ (``STAMP_TOLERANCE``).
"""

from __future__ import annotations

import math

import numpy as np

from freeform.engine.geometry import cross2
from freeform.render.scene.records import Background, Scene
from freeform.render.scene.view import Tile, View

#: smallest tile edge (pixels) when a caller asks for tiles; below this the per-tile overhead
#: outweighs what culling copies per tile saves
MIN_TILE = 256
#: per channel, the most a stamped pixel may differ from the one-window render (anti-aliased
#: edges of overlapping copies blended in another order), and the fraction of pixels that may
STAMP_TOLERANCE = 2
STAMP_FRACTION = 0.01
#: the largest texture side assumed when no context was asked (``plan``)
LOD_SIDE = 2048


def cell_area(lattice) -> float:
    """Area of one period cell of a lattice given as two rows (x, y)."""
    a, b = np.asarray(lattice, dtype=np.float64).reshape(2, 2)
    return abs(float(cross2(a, b)))


def period_wallpaper(structure):
    """``(Wallpaper, StrandNet, Runs, cell)`` of one period (translation 0) and the bounds of
    its pieces and faces (kept on ``structure.derived``)."""

    def make():
        from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
        from freeform.engine.pattern.wallpaper import build_wallpaper, period_box
        from freeform.render.plane.runs import StrandNet, build_runs

        ref = evaluate_motifs(structure.motifs, structure.tau, structure.theta, structure.cache)
        wp = build_wallpaper(structure, (0.0, 0.0, 0.0, 0.0), ref.points, copies=[0j])
        net = StrandNet(
            wp.strand_ptr, wp.strand_vid, wp.closed, wp.over, wp.under, wp.straight, seams=True
        )
        return wp, net, build_runs(net), period_box(structure, ref.points)

    return structure.derived.get(("stamped", "period"), make)


class StampedScene:
    """The scene of a periodic design's window, drawn as instances of one period (``look``: a
    ``Look`` or its ``render.style.resolved.ResolvedStyle`` for the design's structure).

    ``offscreen.iter_bands`` recognises it by ``period_scene``: it prepares that scene once
    (one layer holding one period) and draws every tile with ``drawer``: instanced, the tile's
    copies handed to the prepared layer (``use_tile``), or, where the periods are a few pixels
    across, from one period's image (``render.wallpaper.period_texture``). ``lod``: True / False
    forces the period texture on / off (None: chosen by the primitives the image would draw).
    """

    def __init__(self, design, look, window, lod: bool | None = None) -> None:
        from freeform.render.plane.layer import PatternLayer
        from freeform.render.scene.compose import anchor_point
        from freeform.render.scene.faces import FaceFill
        from freeform.render.style.resolved import resolve_style

        structure = design.structure
        self.design = design
        self.style = style = resolve_style(look, structure)  # (a record given is used as it is)
        self.look = style.look
        self.window = tuple(float(v) for v in window)
        self.bounds = self.window
        self.anchor_point = anchor_point(structure)
        self.lattice = self._lattice = structure.packing.lattice
        self.lod = lod
        wp, net, runs, self.cell = period_wallpaper(structure)
        faces = None
        if style.fills_faces:
            faces = FaceFill(wp.face_ptr, wp.face_vid, style.face_colors)
        points = wp.points(design.geometry.points)
        empty = np.zeros(0, np.complex128)  # copies come per tile
        self.period_layer = PatternLayer(net, runs, points, style.stroke, faces, copies=empty)
        self._background = Background(style.background)

    # --------------------------------------------------- what the renderer asks of a scene
    def world_bounds(self) -> tuple[float, float, float, float]:
        return self.window

    def needs_msaa(self) -> bool:
        return self.period_layer.needs_msaa

    def pad_px(self) -> float:
        return self.period_layer.pad_px()

    def tile_edge(self, view: View) -> int:
        """The tile edge: about ten periods. Culling copies per tile saves little beyond, and
        llvmpipe bins a whole tile's instanced primitives before it rasterises them (one tile
        of 1600² pixels for 64×64 periods held 1.4 GB; tiles of ten periods, 0.5 GB)."""
        return max(MIN_TILE, int(10 * math.sqrt(cell_area(self._lattice)) * view.scale))

    def period_scene(self) -> Scene:
        """The one period as a scene (its layer draws no copy until ``use_tile``)."""
        return Scene(
            (self.period_layer,),
            self._background,
            bounds=self.window,
            anchor_point=self.anchor_point,
        )

    def tile_window(self, view: View, tile: Tile) -> tuple[float, float, float, float]:
        """The world rectangle a tile of ``view`` shows (one pixel more on every side)."""
        corners = view.pixel_to_world(
            np.array([[tile.x0 - 1, tile.y0 + tile.h + 1], [tile.x0 + tile.w + 1, tile.y0 - 1]])
        )
        (x0, y0), (x1, y1) = corners
        return (float(x0), float(y0), float(x1), float(y1))

    def window_copies(self, window) -> np.ndarray:
        """(K,) complex translations of the copies that reach ``window`` (with the quarter-
        period margin of ``build_wallpaper``, so bands and caps reaching in are drawn)."""
        from freeform.engine.pattern.wallpaper import window_translations

        return window_translations(self._lattice, window, self.cell)

    def tile_copies(self, view: View, tile: Tile) -> np.ndarray:
        """The copies that reach ``tile`` of ``view``."""
        return self.window_copies(self.tile_window(view, tile))

    def use_tile(self, prepared, view: View, tile: Tile) -> int:
        """Point the prepared period scene at the copies reaching ``tile``; how many."""
        copies = self.tile_copies(view, tile)
        prepared.layers[0].set_copies(copies)
        return len(copies)

    def plan(self, view: View, max_side: int) -> bool:
        """Decide how ``view`` is drawn (before anything is allocated): True from the period
        texture (``lod``, or chosen by the primitives the image would draw), else instanced,
        refused with a ``LimitError`` past ``wallpaper_primitives``."""
        from freeform.engine.limits import check
        from freeform.render.wallpaper.period_texture import instanced_primitives, lod_wanted

        lod = self.lod if self.lod is not None else lod_wanted(self, view, max_side)
        if not lod:
            check(
                "wallpaper_primitives",
                instanced_primitives(self, view),
                "--periods / --window at this --size: primitives drawn",
            )
        self._planned = (view, lod)
        return lod

    def drawer(self, renderer, prepared, view: View):
        """A context manager drawing the tiles of ``view``, called ``drawer(tile, target)``:
        instanced or from the period texture (as ``plan`` decided)."""
        from freeform.render.wallpaper.period_texture import PeriodTexture

        planned = getattr(self, "_planned", None)
        lod = planned[1] if planned and planned[0] == view else self.plan(view, LOD_SIDE)
        if lod:
            return PeriodTexture(renderer, prepared, self, view)
        return _Instanced(self, renderer, prepared, view)


class _Instanced:
    """Draws each tile as instances of the period, the copies that reach it."""

    def __init__(self, scene, renderer, prepared, view) -> None:
        self.scene, self.renderer, self.prepared, self.view = scene, renderer, prepared, view

    def __call__(self, tile: Tile, target) -> None:
        self.scene.use_tile(self.prepared, self.view, tile)
        self.renderer.draw(self.prepared, self.view, tile, target)

    def __enter__(self) -> _Instanced:
        return self

    def __exit__(self, *exc: object) -> None:
        pass


def stamped_scene_for(design, look, window=None):
    """A ``StampedScene`` of a periodic design (window default ``design_window``), or the plain
    scene where stamping does not apply (a finite design, the deviation style); ``look``: a
    ``Look`` or its resolved style."""
    from freeform.render.scene.compose import design_window, scene_for
    from freeform.render.style.resolved import look_of

    if not design.periodic or look_of(look).style == "deviation":
        return scene_for(design, look, window)
    return StampedScene(design, look, window or design_window(design, look))


__all__ = ["STAMP_TOLERANCE", "StampedScene", "period_wallpaper", "stamped_scene_for"]
