"""The per-frame path: one structure drawn with one look on one GL context (the viewer's).

``LiveDrawing`` prepares the scene of its ``render.scene.compose.Composition`` once, at the first
``update``; every later ``update(design)`` hands each prepared layer the frame the composition
takes from the design (its point table, and for the ``deviation`` style the fillers' colours) and
uploads those numbers only (float32, ~40 bytes per run), in every style. ``draw`` draws the
background and the layers into a ``freeform.render.gl.renderer.Target`` (``Target.window(ctx)`` for
the window, ``Target.offscreen`` or any wrapped framebuffer otherwise).

A periodic design (but for the ``deviation`` style, drawn without a wallpaper) is drawn by
``render.wallpaper.live.LiveWallpaper`` instead: one period uploaded, drawn as GL instances of
the lattice translations reaching each view, so a frame uploads one period's coordinates and a
pan or zoom only the copies' offsets (``stamped=False``: every copy of ``window`` composed, as
before; the benchmark's and the tests' reference).

The first ``update`` has two halves: the CPU one (the composition and each layer's
``render.plane.tables.LayerTables``: run tables, visible faces, triangles), kept on
``structure.derived`` by :func:`scene_tables`, and the upload. :func:`warm_drawing` does the
first half ahead, off the render thread (the viewer's builder after an X/PIC flip), so that a
drawing of the new structure only creates and fills buffers.
"""

from __future__ import annotations

import numpy as np

from freeform.engine.design.planar import Design, Structure
from freeform.render.gl.offscreen import renderer_for
from freeform.render.plane.tables import LayerTables, layer_tables
from freeform.render.scene.compose import (
    Composition,
    RecentWindows,
    composition_of,
    design_window,
    drawing_bounds,
    warm,
)
from freeform.render.scene.layers import as_pattern
from freeform.render.style.look import Look
from freeform.render.style.resolved import ResolvedStyle, look_of, resolve_style


class LiveDrawing:
    """The design of one structure, drawn frame after frame with one look (``look``: a
    ``Look``, resolved once by the drawing's composition, or its ``ResolvedStyle``).

    >>> # drawing = LiveDrawing(ctx, structure, Look(style="interlaced"))
    >>> # drawing.update(evaluate(structure, params)); drawing.draw(view, target)
    """

    def __init__(
        self, ctx, structure: Structure, look: Look | ResolvedStyle, stamped: bool = True
    ) -> None:
        self.ctx = ctx
        self.stamped = stamped
        self.structure = structure
        self.look = look_of(look)
        self._given = look if isinstance(look, ResolvedStyle) else None  # a record to draw with
        self.renderer = renderer_for(ctx)
        self._prepared = None
        self._composition: Composition | None = None
        self.design: Design | None = None
        self.window: tuple | None = None  # the wallpaper drawn, for a periodic design
        self._wallpaper = None  # a periodic design's LiveWallpaper (instead of _prepared)

    @property
    def prepared(self):
        """The ``PreparedScene`` on the GPU (None before the first ``update``; a periodic
        design's: one period)."""
        return self._wallpaper.prepared if self._wallpaper is not None else self._prepared

    @property
    def style(self) -> ResolvedStyle:
        """The resolved look drawn (its composition's, or the wallpaper's; before the first
        ``update``, resolved here)."""
        if self._wallpaper is not None:
            return self._wallpaper.scene.style
        if self._composition is not None:
            return self._composition.style
        return resolve_style(self._given or self.look, self.structure)

    @property
    def wallpaper(self):
        """A periodic design's ``render.wallpaper.live.LiveWallpaper`` (None: drawn composed)."""
        return self._wallpaper

    def update(self, design: Design) -> None:
        """Upload the coordinates of ``design`` (a design of this drawing's structure)."""
        if design.structure is not self.structure:
            raise ValueError("LiveDrawing.update: the design has another structure")
        if self._wallpaper is not None:
            self._wallpaper.set_frame(design)
            self.design = design
            return
        if self._prepared is not None:
            frames = self._composition.frame(design)
            if all(
                layer.set_frame(f.points, f.colors, f.check)
                for layer, f in zip(self._prepared.layers, frames, strict=True)
            ):
                self.design = design
                return
        self._prepare(design)  # the first frame, or faces shown or hidden by new colours
        self.design = design

    def _prepare(self, design: Design) -> None:
        window = None
        if design.periodic and self.look.style != "deviation":
            if self.window is None:
                self.window = tuple(design_window(design, self.look))
            window = self.window
            if self.stamped:
                from freeform.render.wallpaper.live import LiveWallpaper

                look = self._given or self.look
                self._wallpaper = LiveWallpaper(self.renderer, design, look, window)
                return
        if self._composition is None or self._composition.window != window:
            self._composition = composition_of(self.structure, self._given or self.look, window)
        scene = self._composition.scene(design)
        # the CPU half (runs, faces, triangles): on structure.derived, made by the builder
        # thread after a rebuild (``warm_drawing``); only the upload is done here
        tables = scene_tables(self._composition, scene.layers)
        old = self._prepared
        self._prepared = self.renderer.prepare(scene, tables)
        if old is not None:
            old.release()

    def _restart(self) -> None:
        if self._prepared is not None or self._wallpaper is not None:
            self.release()
            self._composition = None
            if self.design is not None:
                self.update(self.design)

    def set_window(self, window: tuple) -> None:
        """Draw another part of a periodic design's wallpaper (the viewer calls it when a pan
        or zoom leaves the stamped periods). Instanced, every view draws the copies that reach
        it and nothing is re-uploaded; composed (``stamped=False``), the static buffers are."""
        self.window = tuple(float(v) for v in window)
        if self._wallpaper is None:
            self._restart()

    def set_look(self, look: Look | ResolvedStyle) -> None:
        """Draw with another look from the next ``draw`` on (re-uploads the static buffers)."""
        self.look = look_of(look)
        self._given = look if isinstance(look, ResolvedStyle) else None
        self._composition = None
        self._restart()

    def bounds(self) -> tuple[float, float, float, float]:
        """World rectangle (xmin, ymin, xmax, ymax) of the last design, bands included."""
        if self.design is None:
            raise RuntimeError("LiveDrawing.bounds before update")
        return drawing_bounds(self.design, self.style)

    def view(self, size: tuple[int, int]):
        """The view fitting ``bounds()`` into a ``size = (W, H)`` image with the look's margin."""
        from freeform.render.scene.view import fit_view

        return fit_view(self.bounds(), size, self.look.margin)

    def draw(self, view, target, tile=None) -> None:
        """Draw the last uploaded design (background included) into ``target``."""
        if self._wallpaper is not None:
            self._wallpaper.draw(view, target, tile)
            return
        if self._prepared is None:
            raise RuntimeError("LiveDrawing.draw before update")
        self.renderer.draw(self._prepared, view, tile, target)

    def release(self) -> None:
        """Free the GPU buffers (safe to call twice)."""
        if self._wallpaper is not None:
            self._wallpaper.release()
            self._wallpaper = None
        if self._prepared is not None:
            self._prepared.release()
            self._prepared = None

    def __enter__(self) -> LiveDrawing:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()


def scene_tables(composition, layers) -> tuple[LayerTables, ...]:
    """The tables of a composition's scene layers (``layers``: ``scene(design).layers``), kept
    on the structure's ``derived`` per look and window: made once, by whoever asks first (the
    builder thread through :func:`warm_drawing`, else the render thread). Tables whose faces are
    not the ones these layers show (the ``deviation`` style's colours can hide faces) are made
    anew and not kept."""
    layers = [as_pattern(layer) for layer in layers]
    recent = composition.structure.derived.get(("tables", "scene"), RecentWindows)
    kept = recent.get(
        (composition.look, composition.window), lambda: tuple(map(layer_tables, layers))
    )
    return tuple(
        t if _same_faces(t, layer) else layer_tables(layer)
        for t, layer in zip(kept, layers, strict=True)
    )


def _same_faces(t: LayerTables, layer) -> bool:
    if layer.faces is None:
        return t.keep is None
    return t.keep is not None and np.array_equal(t.keep, layer.faces.visible_mask())


def warm_drawing(structure, look, design) -> None:
    """Off the render thread (the viewer's builder, after a rebuild): everything the first
    ``LiveDrawing.update`` of ``structure`` drawn with ``look`` computes on the CPU — the
    composition (``compose.warm``) and its layers' tables, made for ``design``'s points (a
    design of ``structure``: the one the model will adopt). That update then only uploads.
    A periodic structure's: its one period's wallpaper and tables (``render.wallpaper.live``)."""
    look = look.validated()
    if design.periodic and look.style != "deviation":
        from freeform.render.wallpaper.live import period_tables
        from freeform.render.wallpaper.stamped import StampedScene

        scene = StampedScene(design, look, design_window(design, look))
        period_tables(structure, look, scene.period_layer)
        return
    comp = warm(structure, look)
    scene_tables(comp, comp.scene(design).layers)


__all__ = ["LiveDrawing", "scene_tables", "warm_drawing"]
