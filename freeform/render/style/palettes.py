"""Built-in palettes after the classic tradition of Islamic geometric ornament.

A palette names a background, two colours for the checkerboard (parity) colouring of faces,
three colours for colouring by face kind (star, petal, other), band fills (the first is the
band colour; all of them cycle over the strands when strands are coloured one by one), a band
outline and a line colour. Colours are sRGB hex strings.

Every palette is readable: its face colours differ from one another, from the background and
from the band fill by at least ΔE2000 10 (``render.style.contrast``; a test checks), so that no
face reads as a hole in the design or merges with its neighbour.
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
        # Ivory bands on a parchment ground (the ground a shade darker than the bands), the faces
        # between rosettes a pale lapis wash: no face is the ground's colour, so none reads as a
        # hole, and over and under read where a band crosses one.
        Palette(
            "ivory-indigo",
            "#e9dcbc",
            ("#b3c2d6", "#26336a"),
            ("#26336a", "#c9a14e", "#b3c2d6"),
            ("#fffcf3",),
            "#1b2450",
            "#1f2a5a",
        ),
        # Terracotta brick and turquoise glaze: Seljuk and Timurid tile mosaic.
        Palette(
            "terracotta-turquoise",
            "#e3d1ad",
            ("#b4513a", "#2b8c88"),
            ("#b4513a", "#2b8c88", "#c9a86e"),
            ("#fffaf0", "#f3e9d2"),
            "#3a2a1f",
            "#7a3325",
        ),
        # Fez zellige: green, cobalt, ochre and white tesserae with black grout.
        Palette(
            "zellige",
            "#f4f0e6",
            ("#24805a", "#d6a03d"),
            ("#2e6bb8", "#24805a", "#d6a03d"),
            ("#f4f0e6", "#24805a", "#2e6bb8", "#d6a03d"),
            "#17171a",
            "#17171a",
        ),
        # Lapis and gold leaf: Qur'an frontispieces (gold bands, carmine stars, two lapis blues
        # lighter than the night-blue ground).
        Palette(
            "lapis-gold",
            "#13214c",
            ("#1f4595", "#3a7fb8"),
            ("#9b2335", "#1f4595", "#3a7fb8"),
            ("#d4a646",),
            "#0b1330",
            "#d4a646",
        ),
        # Alhambra dado tiles: ochre, green, black and manganese on white.
        Palette(
            "alhambra",
            "#efe7d4",
            ("#c58f35", "#4d8358"),
            ("#2a2a2a", "#4d8358", "#c58f35"),
            ("#efe7d4", "#c58f35", "#4d8358", "#b86a4c"),
            "#2a2a2a",
            "#2a2a2a",
        ),
        # Ink on paper: a working drawing (white bands on a toned paper, stars inked solid, sepia
        # washes between).
        Palette(
            "ink",
            "#e2d9c6",
            ("#bfae8c", "#2b2a28"),
            ("#2b2a28", "#8c7b5e", "#bfae8c"),
            ("#fffefb",),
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


def face_classes(pal: Palette | str, kind, parity, by: str = "kind"):
    """``(table (C, 4) float64, key (G,) int64)``: the straight-alpha colours of a colouring's
    classes (``'kind'``: star, petal, other from ``kind`` (G,) 0/1/2; ``'parity'``: the
    checkerboard from ``parity`` (G,) 0/1) and each face's class.

    >>> table, key = face_classes("ivory-indigo", [0, 2], [1, 0], "parity")
    >>> table.shape, key.tolist()
    ((2, 4), [1, 0])
    """
    import numpy as np

    from freeform.render.scene.records import rgba

    pal = palette(pal) if isinstance(pal, str) else pal
    if by == "parity":
        table, key = pal.parity, np.asarray(parity, dtype=np.int64) % 2
    elif by == "kind":
        table, key = pal.kind, np.clip(np.asarray(kind, dtype=np.int64), 0, 2)
    else:
        raise ValueError(f"colour faces by 'parity' or 'kind', not {by!r}")
    return np.array([rgba(c) for c in table]), key


def background_classes(table, background):
    """``(C,) bool``: the classes of ``table (C, 4)`` painted in the ``background`` colour."""
    import numpy as np

    from freeform.render.scene.records import rgba

    bg = np.array(rgba(background))
    return np.all(np.abs(np.asarray(table) - bg) < 1e-9, axis=1)


def face_colors(pal: Palette | str, kind, parity, by: str = "kind", background=None):
    """``(G, 4) float64`` straight-alpha colour of each face, by ``'kind'`` (star, petal,
    other: ``kind`` (G,) 0/1/2) or by ``'parity'`` (``parity`` (G,) 0/1). With a
    ``background`` colour, faces that would be painted in it get alpha 0 (they are not drawn,
    in PNG or SVG). The one colouring of faces, for designs and explicit ``Faces`` alike
    (``face_classes``).

    >>> face_colors("ivory-indigo", [0, 2], [1, 0], "parity", "#b3c2d6")[:, 3].tolist()
    [1.0, 0.0]
    """
    lut, key = face_classes(pal, kind, parity, by)
    if background is not None:
        lut[background_classes(lut, background)] = 0.0
    return lut[key]


def with_face_overrides(colors, overrides):
    """``colors (G, 4)`` with some faces repainted: ``overrides`` is (faces (k,), "#rrggbb"
    each) or None (per-rosette colours from the complex's tuning, ``engine.pattern.tuning``). The
    one hook by which a design's own colours enter the look's face colours.

    >>> import numpy as np
    >>> with_face_overrides(np.zeros((2, 4)), (np.array([1]), ["#ff0000"]))[:, 0].tolist()
    [0.0, 1.0]
    """
    import numpy as np

    from freeform.render.scene.records import rgba

    if overrides is None or not len(overrides[0]):
        return colors
    out = np.array(colors, dtype=np.float64, copy=True)
    faces, hexes = overrides
    out[np.asarray(faces, np.int64)] = [rgba(c) for c in hexes]
    return out


# ----------------------------------------------------------------------------- contrast
#
# Two measures, for two jobs (tests/render/style/test_palettes.py applies both to every palette):
#
# - thin lines (a band's outline against its fill, a line against what it is drawn over) are
#   seen by luminance: the eye resolves fine detail through its luminance channel and only
#   coarsely through colour, so a dark-blue outline on a same-lightness red is lost at a
#   pixel's width. For them, the WCAG 2 contrast ratio (relative luminance, sRGB);
# - large regions next to each other (a band against the faces it crosses, the two parity
#   colours) are told apart by any difference, hue included: there the CIE ΔE2000 colour
#   difference (CIELAB, D65), which counts hue and chroma as well as lightness.


#: least WCAG contrast ratio of a band outline against every band fill, and of the line colour
#: against the background: 3:1, WCAG 2.1's minimum for graphical objects (SC 1.4.11)
OUTLINE_MIN_CONTRAST = 3.0
#: least ΔE2000 between the band colour and every face colour it lies on (kind and parity; a
#: face in the background colour is not drawn, the band lies on the background there), between
#: the face colours of each colouring, and so between the parity pair. Chosen by looking at
#: renders at 1600 px: the old ivory-indigo band on its ground (ΔE 2.1) and terracotta's (3.4)
#: were hard to read, ink's grey petals on white paper (9.0) just readable, 10 and more clear.
REGION_MIN_DELTA_E = 10.0


def _linear(hex_color: str):
    """sRGB hex → linear-light RGB in [0, 1] (IEC 61966-2-1)."""
    import numpy as np

    h = hex_color.lstrip("#")
    c = np.array([int(h[i : i + 2], 16) for i in (0, 2, 4)], dtype=np.float64) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def relative_luminance(hex_color: str) -> float:
    """WCAG 2 relative luminance Y of an sRGB colour, 0 (black) to 1 (white)."""
    r, g, b = _linear(hex_color)
    return float(0.2126 * r + 0.7152 * g + 0.0722 * b)


def contrast_ratio(a: str, b: str) -> float:
    """WCAG 2 contrast ratio (L1 + 0.05) / (L2 + 0.05), 1 (same) to 21 (black on white)."""
    la, lb = relative_luminance(a), relative_luminance(b)
    return (max(la, lb) + 0.05) / (min(la, lb) + 0.05)


def lab(hex_color: str) -> tuple[float, float, float]:
    """CIELAB (L*, a*, b*) of an sRGB colour, D65 white."""
    import numpy as np

    m = np.array(  # linear sRGB → XYZ (D65), IEC 61966-2-1
        [
            [0.4124564, 0.3575761, 0.1804375],
            [0.2126729, 0.7151522, 0.0721750],
            [0.0193339, 0.1191920, 0.9503041],
        ]
    )
    xyz = m @ _linear(hex_color) / np.array([0.95047, 1.0, 1.08883])
    e = 216 / 24389
    f = np.where(xyz > e, np.cbrt(xyz), (24389 / 27 * xyz + 16) / 116)
    return float(116 * f[1] - 16), float(500 * (f[0] - f[1])), float(200 * (f[1] - f[2]))


def delta_e2000(lab1, lab2) -> float:
    """CIE ΔE2000 between two CIELAB colours (Sharma, Wu and Dalal 2005, eqs. 1–22;
    kL = kC = kH = 1)."""
    import math

    (l1, a1, b1), (l2, a2, b2) = lab1, lab2
    c1, c2 = math.hypot(a1, b1), math.hypot(a2, b2)
    cm7 = ((c1 + c2) / 2) ** 7
    g = 0.5 * (1 - math.sqrt(cm7 / (cm7 + 25.0**7)))
    a1p, a2p = (1 + g) * a1, (1 + g) * a2
    c1p, c2p = math.hypot(a1p, b1), math.hypot(a2p, b2)
    h1p = math.degrees(math.atan2(b1, a1p)) % 360 if c1p else 0.0
    h2p = math.degrees(math.atan2(b2, a2p)) % 360 if c2p else 0.0
    dl, dc = l2 - l1, c2p - c1p
    if c1p * c2p == 0:
        dh = 0.0
    elif abs(h2p - h1p) <= 180:
        dh = h2p - h1p
    elif h2p - h1p > 180:
        dh = h2p - h1p - 360
    else:
        dh = h2p - h1p + 360
    dhh = 2 * math.sqrt(c1p * c2p) * math.sin(math.radians(dh / 2))
    lm, cm = (l1 + l2) / 2, (c1p + c2p) / 2
    if c1p * c2p == 0:
        hm = h1p + h2p
    elif abs(h1p - h2p) <= 180:
        hm = (h1p + h2p) / 2
    elif h1p + h2p < 360:
        hm = (h1p + h2p + 360) / 2
    else:
        hm = (h1p + h2p - 360) / 2
    t = (
        1
        - 0.17 * math.cos(math.radians(hm - 30))
        + 0.24 * math.cos(math.radians(2 * hm))
        + 0.32 * math.cos(math.radians(3 * hm + 6))
        - 0.20 * math.cos(math.radians(4 * hm - 63))
    )
    dtheta = 30 * math.exp(-(((hm - 275) / 25) ** 2))
    rc = 2 * math.sqrt(cm**7 / (cm**7 + 25.0**7))
    sl = 1 + 0.015 * (lm - 50) ** 2 / math.sqrt(20 + (lm - 50) ** 2)
    sc = 1 + 0.045 * cm
    sh = 1 + 0.015 * cm * t
    rt = -math.sin(math.radians(2 * dtheta)) * rc
    return math.sqrt(
        (dl / sl) ** 2 + (dc / sc) ** 2 + (dhh / sh) ** 2 + rt * (dc / sc) * (dhh / sh)
    )


def color_difference(a: str, b: str) -> float:
    """CIE ΔE2000 between two sRGB hex colours (about 1: just noticeable side by side)."""
    return delta_e2000(lab(a), lab(b))
