"""A look resolved for one drawing: every colour and width the writers draw, looked up once.

A :class:`~freeform.render.style.look.Look` holds names and fractions: a palette's name, a
style, widths in units of ℓ (the design's median strand segment length). ``resolve_style``
turns it, for one structure, into a :class:`ResolvedStyle`: the palette itself, the background
colour, ℓ, the strands' ``StrokeStyle`` in world units, every face's colour (its class's in the
palette, the rosettes' colours of ``--color-by order|size``, an artist's tuned colours) and the
local band widths (``--band-width local``). ``resolve_globe_style`` does the same for a design
drawn on a globe (ℓ measured on the sphere; faces in their classes' colours).

A render resolves its look once, where it starts (``export.png``, ``export.svg``,
``export.globe``, the video's frames, the viewer's ``LiveDrawing`` through its composition),
and hands the record on: the composition (``render.scene.compose``) and every writer read it,
and none looks a palette or a width up again. Functions that take a look accept the record
in its place (``resolve_style`` returns a record it is given as it is).

Widths stay in world units here. The pixels they cover depend on the target's scale, which is
known only once the drawing's bounds (grown by these very widths) are fitted, and which the
viewer changes with every zoom: at a scale, ``StrokeStyle.band_px`` / ``at_scale`` give the
widths drawn (the SVG at its nominal size), and the shaders apply the same rule per pixel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from freeform.engine.params import Params
from freeform.engine.pattern.motifs import evaluate as evaluate_motifs
from freeform.render.scene.records import RGBA, rgba
from freeform.render.style.look import Look
from freeform.render.style.palettes import (
    Palette,
    background_classes,
    face_classes,
    palette,
    with_face_overrides,
)
from freeform.render.style.stroke import StrokeStyle

#: styles whose faces are filled (when the look's ``fill_faces`` is on)
FILLED = ("filled", "interlaced")


@dataclass(frozen=True, eq=False)
class ResolvedStyle:
    """Everything a drawing of one structure takes from its look (see the module docstring).

    look : the validated ``Look``, for its flags (style, finish, frame, show, periods, tile,
           margin, globe_back, ...)
    palette : the ``Palette`` it names
    background : the background colour, ``'#rrggbb'`` (the look's, or its palette's; the
                 ``deviation`` style's white)
    ell : ℓ, the world length the look's widths are fractions of
    stroke : the strands' ``StrokeStyle``, widths in world units (ℓ times the look's)
    face_colors : (G, 4) float64 straight-alpha colour of every face as it is drawn (None where
                  the look fills no faces). In the plane a face in the background colour has
                  alpha 0 (not drawn) and rosettes' and tuned colours are painted over the
                  classes; on a globe every face keeps its class's colour (they hide the far
                  side)
    in_background : (G,) bool faces whose class's colour is the background's (None with
                    ``face_colors``)
    width_scale : (T,) float64 ``--band-width local``: the factor on the band widths at each
                  point of the motif table (None: 1 everywhere)
    """

    look: Look
    palette: Palette
    background: str
    ell: float
    stroke: StrokeStyle
    face_colors: np.ndarray | None = None
    in_background: np.ndarray | None = None
    width_scale: np.ndarray | None = None

    def __post_init__(self) -> None:
        # the record's own arrays are shared by every layer drawn from it: read-only
        for name in ("face_colors", "in_background"):
            v = getattr(self, name)
            if v is not None:
                v = np.asarray(v)
                v.flags.writeable = False
                object.__setattr__(self, name, v)

    @property
    def fills_faces(self) -> bool:
        """Whether faces are drawn under the strands (filled and interlaced, ``fill_faces``)."""
        return self.look.style in FILLED and self.look.fill_faces

    @property
    def background_rgba(self) -> RGBA:
        """The background as straight-alpha floats."""
        return rgba(self.background)

    @property
    def line_width(self) -> float:
        """The look's line width in world units (``line_width`` · ℓ)."""
        return self.look.line_width * self.ell

    def lines(self) -> StrokeStyle:
        """The look's lines (width, the palette's line colour, the pixel minimum) whatever its
        style: what a globe's back hemisphere is drawn with."""
        return stroke_for(self.look, self.palette, self.ell, "lines")

    def faces_without_background(self) -> np.ndarray | None:
        """``face_colors`` with the faces in the background colour at alpha 0 (a globe's SVG,
        which leaves them out as the plane does)."""
        if self.face_colors is None:
            return None
        return np.where(self.in_background[:, None], 0.0, self.face_colors)


def structure_ell(structure) -> float:
    """Median strand segment length of a structure at the default τ and θ (world units): ℓ,
    fixed per structure, so that widths do not jitter while τ and θ are animated."""

    def make() -> float:
        geo = evaluate_motifs(structure.motifs, Params().tau, Params().theta, structure.cache)
        st = structure.strands
        d = np.abs(np.diff(geo.points[st.ids]))
        inner = np.ones(len(d), bool)
        inner[st.ptr[1:-1] - 1] = False  # steps between strands are not segments
        d = d[inner & (d > 0)]
        return float(np.median(d)) if len(d) else 1.0

    return structure.derived.get(("compose", "ell"), make)


def background_for(look: Look, pal: Palette) -> str:
    """The look's background colour: its own, or its palette's (the ``deviation`` style:
    white unless given)."""
    if look.background is not None:
        return look.background
    return "#ffffff" if look.style == "deviation" else pal.background


def stroke_for(look: Look, pal: Palette, ell: float, kind: str | None = None) -> StrokeStyle:
    """The strands' ``StrokeStyle`` of a look with palette ``pal`` for a design whose ℓ is
    ``ell`` (world units): interlaced bands, else lines (``kind``: 'lines' whatever the
    style)."""
    if (kind or ("bands" if look.style == "interlaced" else "lines")) == "bands":
        w = look.band_width * ell
        return StrokeStyle(
            kind="bands",
            half_width=w,
            outline=min(look.outline * ell, w),
            gap=look.gap * ell,
            gap_fill=look.gap_fill,
            fills=pal.band_fills[:1],
            outline_color=pal.band_outline,
            min_px=look.min_outline_px,
        )
    return StrokeStyle(
        kind="lines",
        half_width=0.5 * look.line_width * ell,
        color=pal.line,
        min_px=look.min_outline_px,
    )


def class_colors(look: Look, pal: Palette, background: str, strands):
    """``(colors (G, 4), in_background (G,) bool)``: every face of ``strands`` in its class's
    colour (by kind or by parity: ``--color-by order|size`` colours the others by kind) and
    whether that colour is the background's."""
    by = look.color_by if look.color_by in ("kind", "parity") else "kind"
    table, key = face_classes(pal, strands.face_kind, strands.face_parity, by)
    return table[key], background_classes(table, background)[key]


def plane_face_colors(structure, look: Look, pal: Palette, background: str):
    """``(colors (G, 4), in_background (G,))`` of a structure's faces in the plane: the classes'
    colours with those in the background colour left out (alpha 0), recoloured per rosette by
    ``--color-by order|size``, and an artist's colours for single rosettes (the editor's tuning)
    over either."""
    from freeform.engine.pattern.tuning import face_color_overrides

    colors, in_background = class_colors(look, pal, background, structure.strands)
    colors[in_background] = 0.0
    if look.color_by in ("order", "size"):
        from freeform.render.style.per_rosette import rosette_colors

        colors = rosette_colors(structure, pal, look.color_by, colors)
    return with_face_overrides(colors, face_color_overrides(structure)), in_background


def resolve_style(look: Look | ResolvedStyle, structure) -> ResolvedStyle:
    """The look resolved for a plane or disk ``structure`` (freeform or periodic); a
    ``ResolvedStyle`` is returned as it is."""
    if isinstance(look, ResolvedStyle):
        return look
    look = look.validated()
    pal = palette(look.palette)
    background = background_for(look, pal)
    ell = structure_ell(structure)
    colors = in_background = width_scale = None
    if look.style in FILLED and look.fill_faces:
        colors, in_background = plane_face_colors(structure, look, pal, background)
    periodic = getattr(structure.packing, "lattice", None) is not None
    if look.band_local and look.style == "interlaced" and not periodic:
        from freeform.render.style.per_rosette import local_width_scale

        width_scale = local_width_scale(structure)
    stroke = stroke_for(look, pal, ell)
    return ResolvedStyle(look, pal, background, ell, stroke, colors, in_background, width_scale)


def resolve_globe_style(look: Look | ResolvedStyle, strands, ell: float) -> ResolvedStyle:
    """The look resolved for a design drawn on a globe: its ``strands`` (the arrangement's
    faces) and ℓ measured on the sphere (``render.globe.draw.globe_ell``); every face in its
    class's colour, the ``deviation`` style's included (a frame recolours the fillers'). A
    ``ResolvedStyle`` is returned as it is."""
    if isinstance(look, ResolvedStyle):
        return look
    look = look.validated()
    pal = palette(look.palette)
    background = background_for(look, pal)
    colors = in_background = None
    if look.style in (*FILLED, "deviation") and look.fill_faces:
        colors, in_background = class_colors(look, pal, background, strands)
    stroke = stroke_for(look, pal, ell)
    return ResolvedStyle(look, pal, background, ell, stroke, colors, in_background)


def look_of(look: Look | ResolvedStyle) -> Look:
    """The validated look of a look or of a resolved style (for its flags)."""
    return look.look if isinstance(look, ResolvedStyle) else look.validated()


__all__ = [
    "FILLED",
    "ResolvedStyle",
    "background_for",
    "class_colors",
    "look_of",
    "plane_face_colors",
    "resolve_globe_style",
    "resolve_style",
    "stroke_for",
    "structure_ell",
]
