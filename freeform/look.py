"""How a design is drawn: the :class:`Look` record and its field metadata.

Every field carries ``help, lo, hi, choices`` metadata: the command line's appearance flags and
the viewer's panel are generated from it, so a new look parameter appears in both from this one
definition. Widths are fractions of the design's median strand segment length ℓ
(``freeform.render.compose.ell``), so a look means the same at any scale.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields

from .engine.errors import ParameterError

STYLES = ("lines", "filled", "interlaced", "deviation")  # deviation: fillers by regularity (§8)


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
