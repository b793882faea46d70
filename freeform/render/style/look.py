"""How a design is drawn: the :class:`Look` record and its field metadata.

Every field carries ``help, lo, hi, choices`` metadata: the command line's appearance flags and
the viewer's panel are generated from it, so a new look parameter appears in both from this one
definition. Widths are fractions of the design's median strand segment length ℓ
(``freeform.render.style.resolved.structure_ell``), so a look means the same at any scale. A
look names things; ``render.style.resolved`` turns it, once per drawing, into the colours and
widths drawn.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass, field, fields, replace

from freeform.engine.errors import ParameterError, not_one_of
from freeform.render.style.palettes import PALETTES

STYLES = ("lines", "filled", "interlaced", "deviation")  # deviation: fillers by regularity (§8)
#: edge finishes of a freeform design (engine.pattern.finish.rosettes); periodic designs have no
#: edge
FINISHES = ("rosettes", "frame", "none")
#: frames of --finish frame: auto is the design's own region where it has one, else rect; the
#: flag also takes a region file (FILE.svg or FILE.json, as --region reads it: render.scene.frame)
FRAMES = ("auto", "rect", "circle")
#: pictures of the hyperbolic plane a --geometry disk design is drawn in (render.scene.models)
MODELS = ("poincare", "klein", "half-plane", "band")
FRAME_FILES = (".svg", ".json")


def frame_value(text: str) -> str:
    """``--frame``'s value: one of ``FRAMES`` or a region file's name; a ValueError else."""
    t = str(text).strip()
    if t in FRAMES or t.lower().endswith(FRAME_FILES):
        return t
    raise ValueError(f"{t!r} is neither one of {', '.join(FRAMES)} nor a .svg or .json file")


#: the pipeline's stages that --show draws (render.scene.overlays), in drawing order
STAGES = ("complex", "packing", "patch")
#: what --show draws: none, or stages of the pipeline, canonically in STAGES order (the flag
#: takes any order or subset: ``canonical_show``)
SHOWS = (
    "none",
    "complex",
    "packing",
    "patch",
    "complex,packing",
    "complex,patch",
    "packing,patch",
    "complex,packing,patch",
)
#: where --show's stages go: over the motifs, under the bands (over the faces), or alone
SHOW_MODES = ("over", "under", "instead")


def canonical_show(text: str) -> str:
    """``--show``'s value in its canonical form (the stages in ``STAGES`` order, comma
    separated, or 'none'); a ValueError names an unknown stage."""
    names = [t.strip() for t in str(text).split(",") if t.strip() and t.strip() != "none"]
    bad = [n for n in names if n not in STAGES]
    if bad:
        raise ValueError(f"no stage {bad[0]!r}; choose any of {', '.join(STAGES)} or none")
    return ",".join(s for s in STAGES if s in names) or "none"


def _opt(default, help, lo=None, hi=None, choices=None, **extra):
    """A field with its metadata; ``extra``: ``flag`` (None: no flag of its own), ``word`` (a
    word the flag also takes, naming the bool field it sets, as ``--band-width local``)."""
    return field(default=default, metadata=dict(help=help, lo=lo, hi=hi, choices=choices, **extra))


@dataclass(frozen=True)
class Look:
    """How a design is drawn. Widths are fractions of the median strand segment length ℓ.

    The defaults were chosen by eye at the command line's default size (300 points, 1600 px,
    about 9 px per ℓ) and hold at any scale: bands a fifth of ℓ each side of the centre line
    (the classic w = 0.03 for a tile edge of 1 is about 0.12 ℓ, which reads as a hairline at
    these densities), outline and gap a quarter of that, lines an eighth of ℓ.
    """

    style: str = _opt("interlaced", "drawing style", choices=STYLES)
    palette: str = _opt(
        "ivory-indigo",
        f"colour scheme: a built-in's name ({', '.join(sorted(PALETTES))}; --list-palettes "
        "shows them), colours (#rrggbb,...: the background, the stars', the petals', more band "
        "colours) or a JSON file (docs/formats.md)",
    )
    background: str | None = _opt(None, "background colour (#rrggbb; default: the palette's)")
    line_width: float = _opt(0.12, "line width (lines, filled), in ℓ", 0.001, 1.0)
    band_width: float = _opt(
        0.2,
        "band half-width (interlaced), in ℓ",
        0.001,
        1.0,
        word=("local", "band_local", "scaled by each rosette's size"),
    )
    band_local: bool = _opt(
        False,
        "band width local: scaled by each rosette's size, smooth across fillers, so small "
        "rosettes stay open (freeform designs; --band-width local)",
        choices=(False, True),
        flag=None,
    )
    outline: float = _opt(0.05, "band outline width, in ℓ", 0.0, 0.5)
    gap: float = _opt(0.05, "gap around an over band at a crossing, in ℓ", 0.0, 0.5)
    margin: float = _opt(
        0.04, "margin on every side, fraction of the image's smaller side", 0.0, 0.45
    )
    color_by: str = _opt(
        "kind",
        "colour faces by kind, by parity, or each rosette's star and petals by its order or size",
        choices=("kind", "parity", "order", "size"),
    )
    legend: bool = _opt(
        False, "a legend of the colours of --color-by order or size, in the PNG or SVG's corner"
    )
    gap_fill: str = _opt(
        "outline",
        "what shows in the gap: the outline colour or what lies beneath",
        choices=("outline", "under"),
    )
    fill_faces: bool = _opt(True, "fill the faces (filled and interlaced styles)")
    periods: tuple[int, int] = _opt((2, 2), "periods shown of a periodic design, WxH")
    tile: bool = _opt(False, "a periodic design: exactly one period, a seamless tile")
    model: str = _opt(
        "poincare",
        "the picture of a hyperbolic (--geometry disk) design: the Poincaré disk, the Klein disk "
        "(geodesics straight), the upper half-plane or the band (a strip)",
        choices=MODELS,
    )
    finish: str = _opt(
        "rosettes",
        "edge of a freeform design: pared to whole rosettes, clipped to a frame, or everything "
        "the patch draws",
        choices=FINISHES,
    )
    frame: str = _opt(
        "auto",
        "shape of the frame of --finish frame (a border band the strands run into): rect, "
        "circle, a region file FILE.svg|FILE.json, or auto: the region of a --complex region "
        "design (holes included), else rect",
        choices=FRAMES,
        parse=frame_value,
    )
    show: str = _opt(
        "none",
        "intermediate stages drawn with the motifs (the paper's panels): any of complex, "
        "packing, patch, comma separated, or none",
        choices=SHOWS,
        parse=canonical_show,
    )
    show_mode: str = _opt(
        "over",
        "where --show's stages go: over the motifs, under the bands, or instead of the motifs",
        choices=SHOW_MODES,
    )
    globe_back: str = _opt(
        "dim",
        "a design on the sphere: its back hemisphere dimmed behind the globe's translucent "
        "body, or hidden",
        choices=("dim", "hide"),
    )
    min_outline_px: float = _opt(
        1.0, "thinnest band outline and line, in device pixels (legible at any size)", 0.0, 4.0
    )

    def __post_init__(self) -> None:
        """Check every field (a ParameterError names the field: ``style: 'foo' is not one of
        …``) and put ``show`` in its canonical form."""
        try:
            object.__setattr__(self, "show", canonical_show(self.show))
        except (ValueError, TypeError) as e:
            raise ParameterError.about("show", f": {e}") from None
        problem = look_problem(self)
        if problem is not None:
            raise ParameterError.about(*problem)

    def validated(self) -> Look:
        """The look (checked when it was made: kept for callers that validate explicitly)."""
        return self


def look_problem(look: Look) -> tuple | None:
    """(field, problem, other fields it names) for the first field of ``look`` that is wrong,
    or None (see ``ParameterError.about``)."""
    from freeform.render.style.palettes import PALETTES, palette

    try:
        frame_value(look.frame)
    except ValueError as e:
        return "frame", f": {e}"
    for f in fields(look):
        v, m = getattr(look, f.name), f.metadata
        if f.name == "frame":
            continue  # checked above: a region file's name is a frame too
        if m.get("choices") and v not in m["choices"]:
            return f.name, not_one_of(v, m["choices"])
        if m.get("lo") is not None:
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                return f.name, f": {v!r} is not a number"
            if not (m["lo"] <= v <= m["hi"]):
                return f.name, f" must be between {m['lo']:g} and {m['hi']:g} (got {v:g})"
    w, h = look.periods
    if not (isinstance(w, int) and isinstance(h, int) and 1 <= w <= 64 and 1 <= h <= 64):
        return "periods", f" must be WxH with 1 to 64 each (got {w}x{h})"
    if look.outline > look.band_width:
        return (
            "outline",
            f" ({look.outline:g}) must not exceed band_width ({look.band_width:g}): the "
            "outline lies inside the band",
            ("band_width",),
        )
    try:
        if look.palette not in PALETTES:  # colours or a file: read them once here
            palette(look.palette)
    except KeyError:
        names = ", ".join(sorted(PALETTES))
        near = difflib.get_close_matches(str(look.palette), list(PALETTES), n=1)
        hint = f" did you mean {near[0]}?" if near else ""
        return (
            "palette",
            f": no palette {look.palette!r};{hint} choose one of {names}, or give colours",
        )
    except ValueError as e:
        return "palette", f": {e}"
    if look.legend and look.color_by not in ("order", "size"):
        return (
            "legend",
            f": a legend names the colours of color_by order or size, not {look.color_by}",
            ("color_by",),
        )
    if look.background is not None:
        from freeform.render.scene.records import rgba

        try:
            rgba(look.background)
        except ValueError as e:
            return "background", f": {e}"
    return None


#: what a geometry draws by default, for fields the user did not give (a flag given always
#: wins): the Poincaré disk's rosettes shrink a hundredfold toward the rim, so its ℓ (the
#: median segment, the unit of every width) is the rim's and one global band width leaves
#: hairlines at the centre; local widths give each rosette the look's width in its own scale
GEOMETRY_LOOKS: dict[str, dict[str, object]] = {
    "disk": {"band_local": True},
    "disk-euclidean": {"band_local": True},
}


def look_for_geometry(look: Look, geometry: str, given: Iterable[str]) -> Look:
    """The look with ``geometry``'s defaults (``GEOMETRY_LOOKS``) for the fields not in
    ``given`` (the fields the command line or a file set; ``band_width`` counts for
    ``band_local``, its word)."""
    given = set(given)
    if "band_width" in given:
        given.add("band_local")
    extra = {k: v for k, v in GEOMETRY_LOOKS.get(geometry, {}).items() if k not in given}
    return replace(look, **extra) if extra else look


def look_after_geometry_change(look: Look, old: str, new: str) -> Look:
    """The look once the geometry goes from ``old`` to ``new`` while it is drawn (the viewer's
    panel): each field of either geometry's defaults (``GEOMETRY_LOOKS``) that still holds the
    value ``old`` gives it follows the geometry, and one the user set otherwise stays."""
    defaults = {f.name: f.default for f in fields(Look)}
    was, will = GEOMETRY_LOOKS.get(old, {}), GEOMETRY_LOOKS.get(new, {})
    extra = {}
    for k in set(was) | set(will):
        if getattr(look, k) == was.get(k, defaults[k]):
            extra[k] = will.get(k, defaults[k])
    return replace(look, **extra) if extra else look
