"""Built-in palettes after the classic tradition of Islamic geometric ornament.

A palette names a background, two colours for the checkerboard (parity) colouring of faces,
three colours for colouring by face kind (star, petal, other), band fills (the first is the
band colour; all of them cycle over the strands when strands are coloured one by one), a band
outline and a line colour. Colours are sRGB hex strings.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Palette:
    """Colours of one scheme (see the module docstring)."""

    name: str
    background: str
    parity: tuple[str, str]
    kind: tuple[str, str, str]  # star, petal, other
    band_fills: tuple[str, ...]
    band_outline: str
    line: str

    def all_colors(self) -> set[str]:
        """Every colour the palette can paint (lower-case hex)."""
        cols = {
            self.background,
            *self.parity,
            *self.kind,
            *self.band_fills,
            self.band_outline,
            self.line,
        }
        return {c.lower() for c in cols}


PALETTES: dict[str, Palette] = {
    p.name: p
    for p in (
        # Ivory plaster and indigo: Mamluk and Ottoman book illumination, carved stucco.
        Palette(
            "ivory-indigo",
            "#f2ead6",
            ("#f2ead6", "#26336a"),
            ("#26336a", "#c9a14e", "#f2ead6"),
            ("#f7f1e1",),
            "#1b2450",
            "#1f2a5a",
        ),
        # Terracotta brick and turquoise glaze: Seljuk and Timurid tile mosaic.
        Palette(
            "terracotta-turquoise",
            "#eadcc0",
            ("#b4513a", "#2b8c88"),
            ("#b4513a", "#2b8c88", "#eadcc0"),
            ("#f3e9d2", "#e6d3ae"),
            "#3a2a1f",
            "#7a3325",
        ),
        # Fez zellige: green, cobalt, ochre and white tesserae with black grout.
        Palette(
            "zellige",
            "#f4f0e6",
            ("#1f6b4e", "#f4f0e6"),
            ("#1f4e8c", "#1f6b4e", "#d6a03d"),
            ("#f4f0e6", "#1f6b4e", "#1f4e8c", "#d6a03d"),
            "#17171a",
            "#17171a",
        ),
        # Lapis and gold leaf: Qur'an frontispieces.
        Palette(
            "lapis-gold",
            "#13214c",
            ("#1c3c86", "#13214c"),
            ("#d4a646", "#1c3c86", "#13214c"),
            ("#d4a646",),
            "#0b1330",
            "#d4a646",
        ),
        # Alhambra dado tiles: ochre, green, black and manganese on white.
        Palette(
            "alhambra",
            "#efe7d4",
            ("#efe7d4", "#3a6b45"),
            ("#2a2a2a", "#3a6b45", "#c58f35"),
            ("#efe7d4", "#c58f35", "#3a6b45", "#7b3b2d"),
            "#2a2a2a",
            "#2a2a2a",
        ),
        # Ink on paper: a working drawing.
        Palette(
            "ink",
            "#fbf8f1",
            ("#fbf8f1", "#d9d2c3"),
            ("#b9b09c", "#d9d2c3", "#fbf8f1"),
            ("#fbf8f1",),
            "#1a1a1a",
            "#1a1a1a",
        ),
    )
}

DEFAULT_PALETTE = "ivory-indigo"


def palette(name: str = DEFAULT_PALETTE) -> Palette:
    """The built-in palette ``name`` (a ``KeyError`` lists the names)."""
    try:
        return PALETTES[name]
    except KeyError:
        raise KeyError(f"no palette {name!r}; have {sorted(PALETTES)}") from None


def face_colors(pal: Palette | str, kind, parity, by: str = "kind", background=None):
    """``(G, 4) float64`` straight-alpha colour of each face, by ``'kind'`` (star, petal,
    other: ``kind`` (G,) 0/1/2) or by ``'parity'`` (``parity`` (G,) 0/1). With a
    ``background`` colour, faces that would be painted in it get alpha 0 (they are not drawn,
    in PNG or SVG). The one colouring of faces, for designs and explicit ``Faces`` alike.

    >>> face_colors("ivory-indigo", [0, 2], [1, 0], "parity", "#f2ead6")[:, 3].tolist()
    [1.0, 0.0]
    """
    import numpy as np

    from freeform.render.scene import rgba

    pal = palette(pal) if isinstance(pal, str) else pal
    if by == "parity":
        table, key = pal.parity, np.asarray(parity, dtype=np.int64) % 2
    elif by == "kind":
        table, key = pal.kind, np.clip(np.asarray(kind, dtype=np.int64), 0, 2)
    else:
        raise ValueError(f"colour faces by 'parity' or 'kind', not {by!r}")
    lut = np.array([rgba(c) for c in table])
    if background is not None:
        bg = np.array(rgba(background))
        lut[np.all(np.abs(lut - bg) < 1e-9, axis=1)] = 0.0
    return lut[key]
