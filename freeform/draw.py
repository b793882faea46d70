"""Where a design meets its appearance: engine records + a :class:`Look` → a render scene.

Sizes of lines and bands are fractions of the design's typical strand segment length ℓ (its
median), so that a pattern looks the same at any scale, in a PNG of any size and in its SVG.
ℓ comes from the structure at the default parameters, so it does not jitter while τ and θ
are animated.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, fields

import numpy as np

from .engine.design import Design, Structure
from .engine.errors import ParameterError
from .engine.motifs import evaluate as evaluate_motifs
from .engine.params import Params

STYLES = ("lines", "filled", "interlaced", "deviation")  # deviation: quality branch


def _opt(default, help, lo=None, hi=None, choices=None):
    return field(default=default, metadata=dict(help=help, lo=lo, hi=hi, choices=choices))


@dataclass(frozen=True)
class Look:
    """How a design is drawn. Widths are fractions of the median strand segment length ℓ.

    The defaults were chosen by eye at the command line's default size (300 points, 1600 px,
    about 9 px per ℓ) and hold at any scale: bands a fifth of ℓ each side of the centre line
    (the classic w = 0.03 for a tile edge of 1 is about 0.12 ℓ, which reads as a hairline at
    these densities), outline and gap a quarter of that, lines an eighth of ℓ.
    """

    style: str = _opt("interlaced", "drawing style", choices=STYLES)
    palette: str = _opt("ivory-indigo", "colour scheme")
    background: str | None = _opt(None, "background colour (#rrggbb; default: the palette's)")
    line_width: float = _opt(0.12, "line width (lines, filled), in ℓ", 0.001, 1.0)
    band_width: float = _opt(0.2, "band half-width (interlaced), in ℓ", 0.001, 1.0)
    outline: float = _opt(0.05, "band outline width, in ℓ", 0.0, 0.5)
    gap: float = _opt(0.05, "gap around an over band at a crossing, in ℓ", 0.0, 0.5)
    margin: float = _opt(
        0.04, "margin on every side, fraction of the image's smaller side", 0.0, 0.45
    )
    color_by: str = _opt("kind", "colour faces by kind or by parity", choices=("kind", "parity"))
    gap_fill: str = _opt(
        "outline",
        "what shows in the gap: the outline colour or what lies beneath",
        choices=("outline", "under"),
    )
    fill_faces: bool = _opt(True, "fill the faces (filled and interlaced styles)")
    periods: tuple[int, int] = _opt((2, 2), "periods shown of a periodic design, WxH")
    tile: bool = _opt(False, "a periodic design: exactly one period, a seamless tile")

    def validated(self) -> Look:
        from .render.palettes import PALETTES

        for f in fields(self):
            v, m = getattr(self, f.name), f.metadata
            flag = "--" + f.name.replace("_", "-")
            if m.get("choices") and v not in m["choices"]:
                raise ParameterError(f"{flag}: {v!r} is not one of {', '.join(m['choices'])}")
            if m.get("lo") is not None and not (m["lo"] <= v <= m["hi"]):
                raise ParameterError(
                    f"{flag} must be between {m['lo']:g} and {m['hi']:g} (got {v:g})"
                )
        w, h = self.periods
        if not (isinstance(w, int) and isinstance(h, int) and 1 <= w <= 64 and 1 <= h <= 64):
            raise ParameterError(f"--periods must be WxH with 1 to 64 each (got {w}x{h})")
        if self.outline > self.band_width:
            raise ParameterError(
                f"--outline ({self.outline:g}) must not exceed --band-width "
                f"({self.band_width:g}): the outline lies inside the band"
            )
        if self.palette not in PALETTES:
            raise ParameterError(
                f"--palette: no palette {self.palette!r}; choose one of "
                f"{', '.join(sorted(PALETTES))}"
            )
        if self.background is not None:
            from .render.scene import rgba

            try:
                rgba(self.background)
            except ValueError as e:
                raise ParameterError(f"--background: {e}") from None
        return self


@functools.lru_cache(maxsize=8)
def _ell(structure: Structure) -> float:
    geo = evaluate_motifs(structure.motifs, Params().tau, Params().theta, structure.cache)
    st = structure.strands
    z = geo.points[st.ids]
    d = np.abs(np.diff(z))
    inner = np.ones(len(d), bool)
    inner[st.ptr[1:-1] - 1] = False  # steps between strands are not segments
    d = d[inner & (d > 0)]
    return float(np.median(d)) if len(d) else 1.0


def ell(design: Design) -> float:
    """Median strand segment length of the design at the default τ and θ (world units)."""
    return _ell(design.structure)


@functools.lru_cache(maxsize=8)
def strand_topology(structure: Structure):
    """The structure's strands as the renderer's ``StrandNet`` and their straight ``Runs``
    (built once per structure; ``forget_structures`` empties the cache)."""
    from .engine.wallpaper import strand_straight
    from .render.runs import StrandNet, build_runs

    st = structure.strands
    net = StrandNet(st.ptr, st.ids, st.closed, st.over, st.under, strand_straight(structure))
    return net, build_runs(net)


def forget_structures() -> None:
    """Drop every per-structure cache of this module (ℓ and strand topologies)."""
    _ell.cache_clear()
    strand_topology.cache_clear()
    wallpaper_for.cache_clear()
    wallpaper_topology.cache_clear()


def _palette_and_background(look: Look):
    from .render.palettes import palette
    from .render.scene import rgba

    pal = palette(look.palette)
    return pal, rgba(look.background if look.background is not None else pal.background)


def face_colors(structure: Structure, look: Look) -> np.ndarray:
    """(G, 4) straight-alpha colour of every face for a look; faces that would be painted in
    the background colour get alpha 0 (they are not drawn, in PNG or SVG)."""
    from .render.scene import rgba

    pal, bg = _palette_and_background(look)
    st = structure.strands
    if look.color_by == "parity":
        table, key = pal.parity, np.asarray(st.face_parity, dtype=np.int64) % 2
    else:
        table, key = pal.kind, np.clip(np.asarray(st.face_kind, dtype=np.int64), 0, 2)
    lut = np.array([rgba(c) for c in table])
    lut[np.all(np.abs(lut - np.array(bg)) < 1e-9, axis=1)] = 0.0
    return lut[key]


def stroke_style(design: Design, look: Look):
    """The ``StrokeStyle`` of a look for a design (widths in world units, from ℓ)."""
    from .render.pattern import StrokeStyle

    pal, _ = _palette_and_background(look)
    scale = ell(design)
    if look.style == "interlaced":
        w = look.band_width * scale
        return StrokeStyle(
            kind="bands",
            half_width=w,
            outline=min(look.outline * scale, w),
            gap=look.gap * scale,
            gap_fill=look.gap_fill,
            fills=pal.band_fills[:1],
            outline_color=pal.band_outline,
        )
    return StrokeStyle(kind="lines", half_width=0.5 * look.line_width * scale, color=pal.line)


def design_window(design: Design, look: Look) -> tuple[float, float, float, float]:
    """What an image of the design shows: the drawing's bounds in the plane; for a periodic
    design, ``look.periods`` periods (one with ``look.tile``) of the endless wallpaper."""
    if not design.periodic:
        return drawing_bounds(design, look)
    from .engine.torus import period_window

    return period_window(design.structure.packing.lattice, (1, 1) if look.tile else look.periods)


def image_margin(design: Design, look: Look) -> float:
    """A wallpaper is cropped to its window; a finite design keeps the look's margin."""
    return 0.0 if design.periodic else look.margin


@functools.lru_cache(maxsize=8)
def wallpaper_for(structure: Structure, window: tuple):
    """The stamped periods of a periodic structure covering ``window`` (cached)."""
    from .engine.wallpaper import build_wallpaper

    ref = evaluate_motifs(structure.motifs, structure.tau, structure.theta, structure.cache)
    return build_wallpaper(structure, window, ref.points)


@functools.lru_cache(maxsize=8)
def wallpaper_topology(structure: Structure, window: tuple):
    """``StrandNet`` and ``Runs`` of a wallpaper (over its virtual point table)."""
    from .render.runs import StrandNet, build_runs

    wp = wallpaper_for(structure, window)
    net = StrandNet(wp.strand_ptr, wp.strand_vid, wp.closed, wp.over, wp.under, wp.straight)
    return wp, net, build_runs(net)


def pattern_for(design: Design, look: Look, window: tuple | None = None):
    """The design as one ``PatternLayer`` (faces, then lines or bands).

    A periodic design is drawn as the wallpaper covering ``window`` (default
    :func:`design_window`): its layer gathers from the wallpaper's virtual point table.
    """
    from .render.pattern import FaceFill, PatternLayer

    s = design.structure
    want_faces = look.style in ("filled", "interlaced") and look.fill_faces
    if design.periodic:
        window = tuple(window or design_window(design, look))
        wp, net, runs = wallpaper_topology(s, window)
        points = wp.points(design.geometry.points)
        faces = None
        if want_faces:
            colors = np.tile(face_colors(s, look), (len(wp.translations), 1))
            faces = FaceFill(wp.face_ptr, wp.face_vid, colors)
        return PatternLayer(net, runs, points, stroke_style(design, look), faces)
    net, runs = strand_topology(s)
    faces = None
    if want_faces:
        st = s.strands
        faces = FaceFill(st.face_ptr, st.face_ids, face_colors(s, look))
    # runs bent by the filler fallback are split by the GPU layer (and by the SVG writer)
    return PatternLayer(net, runs, design.geometry.points, stroke_style(design, look), faces)


def scene_for(design: Design, look: Look, window: tuple | None = None):
    """The render scene of a design drawn with a look (one pattern layer over the background);
    ``window``: the part of a periodic design's wallpaper to draw (default design_window)."""
    from .render.scene import Background, Scene

    # --- quality branch: fillers coloured by their deviation from regularity (paper §8)
    if look.style == "deviation":
        from .quality.draw import deviation_scene

        return deviation_scene(design, look)
    # --- end quality branch
    look = look.validated()
    pal, _ = _palette_and_background(look)
    if design.periodic:
        window = tuple(window or design_window(design, look))
    layer = pattern_for(design, look, window)
    bg = Background(look.background if look.background is not None else pal.background)
    bounds = window if design.periodic else design_window(design, look)
    return Scene((layer,), bg, bounds=bounds, anchor_point=anchor_point(design.structure))


def anchor_point(structure: Structure) -> tuple[float, float]:
    """A world point fixed per structure (the mean centre of its rosettes) that GPU coordinates
    are taken relative to: every frame of a structure packs the same float32 numbers that a
    fresh render of that frame packs."""
    c = structure.packing.centers[structure.kept]
    if not len(c):
        c = structure.packing.centers
    m = c.mean(axis=0) if len(c) else np.zeros(2)
    return (float(m[0]), float(m[1]))


def _grown(b, d: float) -> tuple[float, float, float, float]:
    return (b[0] - d, b[1] - d, b[2] + d, b[3] + d)


def drawing_bounds(design: Design, look: Look) -> tuple[float, float, float, float]:
    """World rectangle of the drawing: the design's bounds grown by the line or band width
    (what a render fits into its image; the viewer fits the same)."""
    if design.periodic:
        return design_window(design, look)
    if look.style == "deviation":
        return design.bounds()
    return _grown(design.bounds(), stroke_style(design, look).half_width)


def render_image(
    design: Design, look: Look, size: tuple[int, int], window=None, **kw
) -> np.ndarray:
    """The design as an (H, W, 4) uint8 image, row 0 at the top (headless, through EGL).

    window : (xmin, ymin, xmax, ymax) of a periodic design's wallpaper to show (default
    ``look.periods`` periods). Keyword arguments go to ``freeform.render.offscreen.render``
    (``tile``, ``ctx``, ``view``).
    """
    from .render.offscreen import render

    scene = scene_for(design, look, window)
    return render(scene, size, margin=image_margin(design, look), **kw)


def write_png(design: Design, look: Look, path, size: tuple[int, int], window=None, **kw) -> None:
    """Render to a PNG file, tiled beyond the GPU's limits and written atomically."""
    from .render.offscreen import render_png

    scene = scene_for(design, look, window)
    render_png(scene, path, size, margin=image_margin(design, look), **kw)


class LiveDrawing:
    """The per-frame path for the viewer: one structure drawn with one look on one context.

    Everything that depends only on the structure and the look (runs of the strands with their
    joints and cuts, face triangulation and colours, shaders) is uploaded once, at the first
    ``update``; every later ``update(design)`` uploads only the coordinates the runs and faces
    gather from the design's point table (float32, ~40 bytes per run). ``draw`` draws the
    background and the pattern into a ``freeform.render.gpu.Target`` (``Target.window(ctx)``
    for the window, ``Target.offscreen`` or any wrapped framebuffer otherwise).

    >>> # drawing = LiveDrawing(ctx, structure, Look(style="interlaced"))
    >>> # drawing.update(evaluate(structure, params)); drawing.draw(view, target)
    """

    def __init__(self, ctx, structure: Structure, look: Look) -> None:
        from .render.offscreen import renderer_for

        self.ctx = ctx
        self.structure = structure
        self.look = look.validated()
        self.renderer = renderer_for(ctx)
        self._prepared = None
        self.design: Design | None = None
        self.window: tuple | None = None  # the wallpaper drawn, for a periodic design

    def update(self, design: Design) -> None:
        """Upload the coordinates of ``design`` (a design of this drawing's structure)."""
        if design.structure is not self.structure:
            raise ValueError("LiveDrawing.update: the design has another structure")
        layer = self._prepared.layers[0] if self._prepared is not None else None
        if layer is not None and hasattr(layer, "set_points"):
            # strands bend only where the engine used a fallback (checked while they do)
            check = bool(design.geometry.broken_fillers or design.geometry.broken_stars)
            pts = design.geometry.points
            if design.periodic:
                pts = wallpaper_for(self.structure, self._window(design)).points(pts)
            layer.set_points(pts, check=check)
        else:  # the first frame, or a look without a pattern layer (deviation): prepare anew
            old = self._prepared
            window = self._window(design) if design.periodic else None
            self._prepared = self.renderer.prepare(scene_for(design, self.look, window))
            if old is not None:
                old.release()
        self.design = design

    def _window(self, design: Design) -> tuple:
        if self.window is None:
            self.window = tuple(design_window(design, self.look))
        return self.window

    def set_window(self, window: tuple) -> None:
        """Draw another part of a periodic design's wallpaper (re-uploads the static buffers;
        the viewer calls it when a pan or zoom leaves the stamped periods)."""
        self.window = tuple(float(v) for v in window)
        if self._prepared is not None:
            self._prepared.release()
            self._prepared = None
            if self.design is not None:
                self.update(self.design)

    def set_look(self, look: Look) -> None:
        """Draw with another look from the next ``draw`` on (re-uploads the static buffers)."""
        self.look = look.validated()
        if self._prepared is not None:
            self._prepared.release()
            self._prepared = None
            if self.design is not None:
                self.update(self.design)

    def bounds(self) -> tuple[float, float, float, float]:
        """World rectangle (xmin, ymin, xmax, ymax) of the last design, bands included."""
        if self.design is None:
            raise RuntimeError("LiveDrawing.bounds before update")
        return drawing_bounds(self.design, self.look)

    def view(self, size: tuple[int, int]):
        """The view fitting ``bounds()`` into a ``size = (W, H)`` image with the look's margin."""
        from .render.view import fit_view

        return fit_view(self.bounds(), size, self.look.margin)

    def draw(self, view, target, tile=None) -> None:
        """Draw the last uploaded design (background included) into ``target``."""
        if self._prepared is None:
            raise RuntimeError("LiveDrawing.draw before update")
        self.renderer.draw(self._prepared, view, tile, target)

    def release(self) -> None:
        """Free the GPU buffers (safe to call twice)."""
        if self._prepared is not None:
            self._prepared.release()
            self._prepared = None

    def __enter__(self) -> LiveDrawing:
        return self

    def __exit__(self, *exc: object) -> None:
        self.release()
