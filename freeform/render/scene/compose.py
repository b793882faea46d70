"""Scene composition: a design + its resolved look (``render.style.resolved``) → the layers that
draw it.

This is the one place where engine records meet their appearance; PNG (``export.png``), SVG
(``export.svg``), the viewer (``render.plane.live.LiveDrawing``) and the tests all draw what
:class:`Composition` returns. A composition reads every colour and width from the
``ResolvedStyle`` it is given (or resolves the ``Look`` it is given, once): it looks up no
palette and derives no width itself.

A composition splits a drawing in two:

- the **static** part, fixed per structure, look and window: the strands as a ``StrandNet``
  with their straight ``Runs``, the faces as point ids with their colours, the stroke style
  (widths from ℓ). It is built once; what only depends on the structure is cached on
  ``structure.derived``;
- the **frame**: per layer, the point table its ids index (and, for the ``deviation`` style,
  the faces' colours), taken from a design by :meth:`Composition.frame`. A new τ or θ changes
  only this, in every style, so the live path uploads coordinates and nothing else.

Sizes of lines and bands are fractions of the design's typical strand segment length ℓ (its
median), so that a pattern looks the same at any scale, in a PNG of any size and in its SVG.
ℓ comes from the structure at the default parameters, so it does not jitter while τ and θ
are animated.

Styles: ``lines`` (strands), ``filled`` (faces under the strands), ``interlaced`` (faces under
interlaced bands), ``deviation`` (``render.scene.deviation``: the patch's polygons coloured by the
fillers' deviation from regularity, their outlines, the motif lines on top).

The layers of a composition, in drawing order, by name: ``pattern`` (faces and strands; with
``--show-mode under`` the faces apart first, ``faces``), ``show-STAGE`` (``--show``,
``render.scene.overlays``), ``frame-mask`` and ``frame`` (``--finish frame``), or the
deviation style's ``deviation-0`` (polygons) and ``deviation-1`` (motif lines).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, replace

import numpy as np

from freeform.engine.design.planar import Design, Structure
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.engine.progress import report
from freeform.render.plane.layer import PatternLayer
from freeform.render.plane.runs import StrandNet, build_runs
from freeform.render.scene.faces import FaceFill
from freeform.render.scene.records import Background, Scene
from freeform.render.style.look import Look
from freeform.render.style.palettes import palette
from freeform.render.style.resolved import (
    ResolvedStyle,
    background_for,
    look_of,
    plane_face_colors,
    resolve_style,
    stroke_for,
    structure_ell,
)
from freeform.render.style.stroke import StrokeStyle

#: wallpaper windows kept per structure (a pan or zoom of the viewer asks for a new one)
WALLPAPER_WINDOWS = 4
COMPOSE_STEPS = 3  # reported as the "compose" stage


# ------------------------------------------------------------- per-structure values ---


def ell(design: Design) -> float:
    """Median strand segment length of the design at the default τ and θ (world units;
    ``render.style.resolved.structure_ell``)."""
    return structure_ell(design.structure)


def strand_topology(structure: Structure) -> tuple[StrandNet, object]:
    """The structure's strands as a ``StrandNet`` and their straight ``Runs`` (built once per
    structure, kept on ``structure.derived``)."""

    def make():
        from freeform.engine.pattern.wallpaper import strand_straight

        st = structure.strands
        net = StrandNet(st.ptr, st.ids, st.closed, st.over, st.under, strand_straight(structure))
        return net, build_runs(net)

    return structure.derived.get(("compose", "strand_topology"), make)


def pared(structure: Structure, look: Look | ResolvedStyle):
    """The ``engine.pattern.finish.rosettes.Pared`` drawing of a freeform structure under
    ``look.finish`` (None: everything is drawn — finish ``none``, a periodic design, or no whole
    rosette)."""
    look = look_of(look)
    if look.finish != "rosettes" or _periodic(structure) or look.style == "deviation":
        return None
    from freeform.engine.pattern.finish.rosettes import pare_to_rosettes

    p = pare_to_rosettes(structure)
    return None if p.empty else p


def frame_parts(structure: Structure, look: Look | ResolvedStyle):
    """``(mask, border, outline)`` of ``look.finish == 'frame'`` (``render.scene.frame``), or None
    (another finish, a periodic design, the deviation style). ``look``: a look or its style
    resolved for ``structure`` (the border's widths and colours, the mask's background)."""
    flags = look_of(look)
    if flags.finish != "frame" or _periodic(structure) or flags.style == "deviation":
        return None
    from freeform.render.scene.frame import frame_layers

    return frame_layers(structure, resolve_style(look, structure))


def finished_topology(structure: Structure, look: Look | ResolvedStyle) -> tuple[StrandNet, object]:
    """The strands a look draws, as a ``StrandNet`` and its ``Runs``: the structure's own
    (:func:`strand_topology`) or, with the *rosettes* finish, the pieces pared to whole
    rosettes (built once per structure, kept on ``structure.derived``)."""
    look = look_of(look)
    p = pared(structure, look)
    if p is None:
        return strand_topology(structure)

    def make():
        from freeform.engine.pattern.wallpaper import strand_straight

        straight = strand_straight(structure)[p.source] & ~p.joined
        net = StrandNet(p.ptr, p.ids, p.closed, p.over, p.under, straight)
        return net, build_runs(net)

    return structure.derived.get(("compose", "finished_topology", look.finish), make)


def hyperbolic_topology(structure: Structure, look: Look | ResolvedStyle):
    """A hyperbolic structure's drawing along geodesics for the strands a look draws
    (:func:`finished_topology`): ``(StrandNet, Runs, face_ptr, face_ids, Refinement)``
    (``render.scene.geodesic``), kept on ``structure.derived``."""
    look = look_of(look)

    def make():
        from freeform.render.scene.geodesic import geodesic_topology

        return geodesic_topology(structure, finished_topology(structure, look)[0])

    return structure.derived.get(("compose", "hyperbolic_topology", look.finish), make)


class RecentWindows:
    """The last few values of one structure by window (wallpapers, compositions, tables: a
    pan of a periodic design asks for new ones; bounded, oldest out first)."""

    def __init__(self) -> None:
        self.entries: OrderedDict = OrderedDict()

    def get(self, window: tuple, make):
        if window in self.entries:
            self.entries.move_to_end(window)
            return self.entries[window]
        value = make()
        self.entries[window] = value
        while len(self.entries) > WALLPAPER_WINDOWS:
            self.entries.popitem(last=False)
        return value


def wallpaper_topology(structure: Structure, window: tuple, keep: bool = True):
    """A periodic structure's stamped periods covering ``window``: ``(Wallpaper, StrandNet,
    Runs)`` over the wallpaper's virtual point table (the last few windows are kept on
    ``structure.derived``; ``keep=False``: built and not kept, for a composition drawn once;
    the PNG's and the viewer's wallpapers draw one period as GL instances instead:
    ``render.wallpaper.stamped``, ``render.wallpaper.live``)."""
    window = tuple(float(v) for v in window)

    def make():
        from freeform.engine.pattern.wallpaper import build_wallpaper

        ref = evaluate_motifs(structure.motifs, structure.tau, structure.theta, structure.cache)
        wp = build_wallpaper(structure, window, ref.points)
        net = StrandNet(
            wp.strand_ptr, wp.strand_vid, wp.closed, wp.over, wp.under, wp.straight, seams=True
        )
        return wp, net, build_runs(net)

    if not keep:
        return make()
    cache = structure.derived.get(("compose", "wallpapers"), RecentWindows)
    return cache.get(window, make)


def wallpaper_for(structure: Structure, window: tuple):
    """The stamped periods of a periodic structure covering ``window`` (cached)."""
    return wallpaper_topology(structure, window)[0]


def anchor_point(structure: Structure) -> tuple[float, float]:
    """A world point fixed per structure (the mean centre of its rosettes) that GPU coordinates
    are taken relative to: every frame of a structure packs the same float32 numbers that a
    fresh render of that frame packs."""
    c = structure.packing.centers[structure.kept]
    if not len(c):
        c = structure.packing.centers
    m = c.mean(axis=0) if len(c) else np.zeros(2)
    return (float(m[0]), float(m[1]))


# ------------------------------------------------------------------ appearance ---
#
# For callers that hold a look and no resolved style (tests, figures): each resolves what it
# names. A render resolves its look once (``resolve_style``) and reads the record instead.


def background_color(look: Look | ResolvedStyle) -> str:
    """The look's background colour: its own, or its palette's (the ``deviation`` style:
    white unless given)."""
    if isinstance(look, ResolvedStyle):
        return look.background
    look = look.validated()
    return background_for(look, palette(look.palette))


def design_face_colors(structure: Structure, look: Look) -> np.ndarray:
    """(G, 4) straight-alpha colour of every face of a structure for a look (alpha 0: in the
    background colour, not drawn), whether or not its style fills faces
    (``resolved.plane_face_colors``)."""
    look = look.validated()
    pal = palette(look.palette)
    return plane_face_colors(structure, look, pal, background_for(look, pal))[0]


def stroke_style(design: Design, look: Look | ResolvedStyle) -> StrokeStyle:
    """The ``StrokeStyle`` of a look for a design (widths in world units, from ℓ)."""
    return resolve_style(look, design.structure).stroke


def look_stroke(look: Look, scale: float) -> StrokeStyle:
    """The ``StrokeStyle`` of a look for a design whose ℓ is ``scale`` (world units)."""
    look = look.validated()
    return stroke_for(look, palette(look.palette), scale)


def _grown(b, d: float) -> tuple[float, float, float, float]:
    return (b[0] - d, b[1] - d, b[2] + d, b[3] + d)


def design_window(design: Design, look: Look | ResolvedStyle) -> tuple[float, float, float, float]:
    """What an image of the design shows: the drawing's bounds in the plane; for a periodic
    design, ``look.periods`` periods (one with ``look.tile``) of the endless wallpaper."""
    if not design.periodic:
        return drawing_bounds(design, look)
    from freeform.engine.packing.torus import period_window

    flags = look_of(look)
    periods = (1, 1) if flags.tile else flags.periods
    return period_window(design.structure.packing.lattice, periods)


def drawing_bounds(design: Design, look: Look | ResolvedStyle) -> tuple[float, float, float, float]:
    """World rectangle of the drawing: the design's bounds grown by the line or band width
    (what a render fits into its image; the viewer fits the same). ``look``: a look or its
    style resolved for the design's structure."""
    flags = look_of(look)
    if design.periodic and flags.style != "deviation":
        return design_window(design, look)
    if flags.style == "deviation":
        return design.bounds()
    style = resolve_style(look, design.structure)
    fr = frame_parts(design.structure, style)
    if fr is not None:  # the frame's outline and its border
        z = fr[2]
        grow = fr[1].stroke.half_width
        return (
            float(z.real.min() - grow),
            float(z.imag.min() - grow),
            float(z.real.max() + grow),
            float(z.imag.max() + grow),
        )
    b = design.bounds()
    p = pared(design.structure, flags)
    if p is not None or flags.model != "poincare" and design.structure.hyperbolic:
        ids = p.ids if p is not None else design.geometry.seg_index.ravel()
        z = model_points(design, flags, design.geometry.points[ids])
        b = (z.real.min(), z.imag.min(), z.real.max(), z.imag.max())
    return _grown(tuple(float(v) for v in b), style.stroke.half_width)


def reach_bounds(design: Design, look: Look | ResolvedStyle) -> tuple[float, float, float, float]:
    """World rectangle that no drawing of ``design.structure`` leaves, at any τ in [0, 1] and
    any θ: a fixed extent to frame an animation by.

    Every motif point lies in its polygon of the patch (§4.3, §4.4: a star inside its cyclic
    polygon, a PIC motif or its fallback inside its filler). A cyclic polygon is τ times its
    circle; a filler lies in the triangle of its face's three centres. So the circles of the
    drawn vertices and of every face that touches one bound the drawing, grown by the stroke.
    A wallpaper's window and a frame's outline do not move with τ and θ: they are their own
    bounds."""
    flags = look_of(look)
    if design.periodic or frame_parts(design.structure, look) is not None:
        return drawing_bounds(design, look)
    st = design.structure
    if st.hyperbolic and flags.model != "poincare":  # (the circles' images are not circles)
        return drawing_bounds(design, look)
    faces = st.complex.faces
    near = np.zeros(len(st.kept), bool)
    near[faces[st.kept[faces].any(axis=1)].ravel()] = True
    near |= st.kept
    z, r = st.packing.z[near], st.packing.radii[near]
    if not len(z):
        return drawing_bounds(design, look)
    b = (
        float((z.real - r).min()),
        float((z.imag - r).min()),
        float((z.real + r).max()),
        float((z.imag + r).max()),
    )
    grow = 0.0 if flags.style == "deviation" else resolve_style(look, st).stroke.half_width
    return _grown(b, grow)


def image_margin(design: Design, look: Look | ResolvedStyle) -> float:
    """A wallpaper is cropped to its window; a finite design keeps the look's margin."""
    return 0.0 if design.periodic else look_of(look).margin


# -------------------------------------------------------------------- composition ---


@dataclass(frozen=True, eq=False)
class LayerFrame:
    """What one frame gives one layer: ``points (T,) complex128``, the point table its ids
    index; ``colors (G, 4)`` new face colours (None: unchanged); ``check``: look for strands
    bent where they should run straight (the engine reported fallbacks)."""

    points: np.ndarray
    colors: np.ndarray | None = None
    check: bool = True


#: an empty strand net, for a layer of faces only
def _no_strands() -> StrandNet:
    return StrandNet([0], [], [], np.zeros((0, 2)), np.zeros((0, 2)), [])


class Composition:
    """The static layers of one structure drawn with one look (and, for a periodic design, one
    window of its wallpaper), and how a design of that structure supplies each frame.

    look : a ``Look`` (resolved here, once) or its ``ResolvedStyle`` for ``structure``; the
    record is ``style``, its validated look ``look``. keep : keep a wallpaper's window on
    ``structure.derived`` (False: a composition drawn once).

    >>> # comp = Composition(structure, Look(style="filled"))
    >>> # scene = comp.scene(design)            # a render Scene (PNG, tests)
    >>> # frames = comp.frame(other_design)     # what the live path uploads
    """

    def __init__(
        self,
        structure: Structure,
        look: Look | ResolvedStyle,
        window: tuple | None = None,
        keep: bool = True,
    ) -> None:
        self.structure = structure
        self.style = resolve_style(look, structure)
        self.look = self.style.look
        self.window = None
        self._gather = None  # a wallpaper's virtual point table (None: the design's own)
        self._frame = None  # the deviation style's frame function (else _strand_frame: a
        # bound method here would be a reference cycle, whose arrays would wait for the garbage
        # collector, which a tiled render outruns)
        pared(structure, self.look)  # the finish first (its own "finish" stage), then "compose"
        report("compose", 0, COMPOSE_STEPS, "steps")
        if self.look.style == "deviation":
            named = self._deviation_layers()
        else:
            pattern = self._pattern_layer(window, keep)
            named = self._in_order(pattern, self._stage_layers()) + self._frame_layers()
        self.names = tuple(n for n, _ in named)
        self.layers = tuple(layer for _, layer in named)

    def _deviation_layers(self) -> tuple:
        """The deviation style's two layers (polygons, motif lines) and its frame function."""
        from freeform.render.scene.deviation import deviation_layers

        layers, frame = deviation_layers(self.structure, self.style.line_width)
        self._frame = lambda design: [LayerFrame(*f) for f in frame(design)]
        return tuple((f"deviation-{i}", layer) for i, layer in enumerate(layers))

    def _pattern_layer(self, window: tuple | None, keep: bool) -> PatternLayer:
        """The strands and faces: a periodic design's wallpaper over ``window``, else the
        structure's strands under the look's finish. Runs bent by the filler fallback are split
        by the GPU layer (and by the SVG writer); each frame brings the point table."""
        structure, style = self.structure, self.style
        if _periodic(structure):
            if window is None:
                raise ValueError("a periodic design's composition needs a window")
            self.window = tuple(float(v) for v in window)
            wp, net, runs = wallpaper_topology(structure, self.window, keep)
            faces = None
            if style.fills_faces:
                colors = np.tile(style.face_colors, (len(wp.translations), 1))
                faces = FaceFill(wp.face_ptr, wp.face_vid, colors)
            self._gather = wp.points
        else:
            net, runs = finished_topology(structure, self.look)
            report("compose", 1, COMPOSE_STEPS, "steps")
            faces = None
            face_ptr, face_ids = structure.strands.face_ptr, structure.strands.face_ids
            if structure.hyperbolic:  # every segment subdivided along its geodesic
                net, runs, face_ptr, face_ids, geo = hyperbolic_topology(structure, self.look)
                self._gather = _in_model(geo.points, self.look.model)
            if style.fills_faces:
                colors = style.face_colors
                p = pared(structure, self.look)
                if p is not None:  # faces outside the whole rosettes are not drawn
                    colors = colors.copy()
                    colors[~p.face_keep, 3] = 0.0
                faces = FaceFill(face_ptr, face_ids, colors)
        empty = np.zeros(0, np.complex128)
        scale = style.width_scale if self.window is None else None
        if structure.hyperbolic:
            scale = _model_widths(structure, self.look, scale)
        return PatternLayer(net, runs, empty, style.stroke, faces, width_scale=scale)

    def _stage_layers(self) -> tuple:
        """``--show``: the pipeline's stages, named ``show-STAGE`` (freeform designs only)."""
        if self.look.show == "none" or self.window is not None:
            return ()
        from freeform.render.scene.overlays import parse_show, stage_layer

        structure = self.structure
        return tuple(
            (
                f"show-{st}",
                structure.derived.get(("overlays", st), lambda st=st: stage_layer(structure, st)),
            )
            for st in parse_show(self.look.show)
        )

    def _in_order(self, pattern: PatternLayer, stages: tuple) -> tuple:
        """The pattern and the stages in ``--show-mode``'s order: the stages over the motifs,
        alone (the paper's panels a-c), or under them (over the faces)."""
        mode = self.look.show_mode if stages else "over"
        if mode == "over":
            return (("pattern", pattern), *stages)
        if mode == "instead":
            return stages
        if pattern.faces is None:  # under, nothing filled: the stages beneath the strands
            return (*stages, ("pattern", pattern))
        empty, none = np.zeros(0, np.complex128), _no_strands()
        return (  # under: faces, then the stages, then the bands over them
            ("faces", PatternLayer(none, build_runs(none), empty, None, pattern.faces)),
            *stages,
            ("pattern", replace(pattern, faces=None)),
        )

    def _frame_layers(self) -> tuple:
        """``--finish frame``: the mask and the border, layers no frame changes."""
        fr = frame_parts(self.structure, self.style)
        return () if fr is None else (("frame-mask", fr[0]), ("frame", fr[1]))

    def _strand_frame(self, design: Design) -> list[LayerFrame]:
        pts = design.geometry.points
        if self._gather is not None:
            pts = self._gather(pts)
        check = bool(design.geometry.broken_fillers or design.geometry.broken_stars)
        from freeform.render.scene.overlays import points_of

        out = []
        for name, layer in zip(self.names, self.layers, strict=True):
            if name == "pattern":
                out.append(LayerFrame(pts, None, check))
            elif name == "faces":
                out.append(LayerFrame(pts, None, False))
            elif name.startswith("show-"):
                out.append(LayerFrame(points_of(name[5:], design, layer), None, False))
            else:  # the frame's layers: their own fixed points
                out.append(LayerFrame(layer.points, None, False))
        return out

    def frame(self, design: Design) -> list[LayerFrame]:
        """Per layer, what ``design`` (of this composition's structure) gives it."""
        if design.structure is not self.structure:
            raise ValueError("Composition.frame: the design has another structure")
        return self._strand_frame(design) if self._frame is None else self._frame(design)

    def pattern_layers(self, design: Design) -> tuple[PatternLayer, ...]:
        """The layers with ``design``'s coordinates (and colours)."""
        return tuple(
            layer.with_frame(f.points, f.colors)
            for layer, f in zip(self.layers, self.frame(design), strict=True)
        )

    def scene(self, design: Design) -> Scene:
        """The render scene of ``design``: the layers over the look's background, fitted to
        :func:`design_window` (the window of a wallpaper)."""
        report("compose", 2, COMPOSE_STEPS, "steps")
        bounds = self.window if self.window is not None else drawing_bounds(design, self.style)
        report("compose", COMPOSE_STEPS, COMPOSE_STEPS, "steps")
        return Scene(
            self.pattern_layers(design),
            Background(self.style.background),
            bounds=bounds,
            anchor_point=anchor_point(self.structure),
        )


def _in_model(gather, model: str):
    """The frame's gather of a hyperbolic design drawn in ``model`` (``render.scene.models``)."""
    from freeform.render.scene.models import model_map

    f = model_map(model)
    return gather if f is None else (lambda pts: f(gather(pts)))


def _model_widths(structure: Structure, look: Look, scale):
    """The local band widths of a hyperbolic structure's virtual table: each segment's
    interpolated along it, times the picture's local scale off the Poincaré disk (None: none)."""
    from freeform.engine.design.hyperbolic import hyperbolic_geometry
    from freeform.render.scene.models import model_scale

    geo = hyperbolic_topology(structure, look)[4]
    if look.model == "poincare":
        return None if scale is None else geo.values(scale)
    ref = geo.points(hyperbolic_geometry(structure, structure.tau, structure.theta).points)
    base = geo.values(scale) if scale is not None else 1.0
    return base * model_scale(look.model, ref)


def model_points(design: Design, look: Look | ResolvedStyle, z: np.ndarray) -> np.ndarray:
    """Poincaré points ``z`` of a design in the picture its look draws it in (unchanged for
    any other design)."""
    from freeform.render.scene.models import model_map

    f = model_map(look_of(look).model) if design.structure.hyperbolic else None
    return z if f is None else f(z)


def _periodic(structure: Structure) -> bool:
    return structure.periodic


def composition_for(
    design: Design, look: Look | ResolvedStyle, window: tuple | None = None
) -> Composition:
    """The composition drawing ``design`` with ``look`` (or its resolved style); ``window``:
    the part of a periodic design's wallpaper (default :func:`design_window`)."""
    if design.periodic and look_of(look).style != "deviation":
        window = tuple(window or design_window(design, look))
    else:
        window = None
    return Composition(design.structure, look, window)


def warm(structure: Structure, look: Look | ResolvedStyle) -> Composition:
    """Compute, off the render thread (the viewer's builder), everything a first frame of
    ``structure`` drawn with ``look`` needs on the CPU: the resolved style, ℓ, the strand runs,
    a wallpaper's default window, the deviation style's index data. They stay on
    ``structure.derived``, so ``LiveDrawing``'s first ``update`` only uploads."""
    flags = look_of(look)
    window = None
    if _periodic(structure) and flags.style != "deviation":
        from freeform.engine.packing.torus import period_window

        periods = (1, 1) if flags.tile else flags.periods
        window = tuple(period_window(structure.packing.lattice, periods))
    return composition_of(structure, look, window)


def composition_of(
    structure: Structure, look: Look | ResolvedStyle, window: tuple | None = None
) -> Composition:
    """The :class:`Composition` of a structure, look and window, kept on ``structure.derived``
    by look and window (the live drawing's: :func:`warm` makes it on the builder thread)."""
    window = None if window is None else tuple(float(v) for v in window)
    kept = structure.derived.get(("compose", "compositions"), RecentWindows)
    return kept.get((look_of(look), window), lambda: Composition(structure, look, window))


def scene_for(design: Design, look: Look | ResolvedStyle, window: tuple | None = None) -> Scene:
    """The render scene of a design drawn with a look (or its resolved style); ``window``: the
    part of a periodic design's wallpaper to draw (default design_window)."""
    return composition_for(design, look, window).scene(design)


__all__ = [
    "Composition",
    "LayerFrame",
    "RecentWindows",
    "anchor_point",
    "background_color",
    "composition_for",
    "composition_of",
    "design_face_colors",
    "design_window",
    "drawing_bounds",
    "ell",
    "finished_topology",
    "frame_parts",
    "hyperbolic_topology",
    "image_margin",
    "model_points",
    "look_stroke",
    "pared",
    "scene_for",
    "strand_topology",
    "stroke_style",
    "structure_ell",
    "warm",
    "wallpaper_for",
    "wallpaper_topology",
]
