"""Built-in palettes after the classic tradition of Islamic geometric ornament, palettes made
from a list of colours or read from a JSON file, and the ramp ``--color-by order|size`` draws.

A palette names a background, two colours for the checkerboard (parity) colouring of faces,
three colours for colouring by face kind (star, petal, other), band fills (the first is the
band colour; all of them cycle over the strands when strands are coloured one by one), a band
outline and a line colour. Colours are sRGB hex strings.

``palette(text)`` takes a built-in's name, colours (``"#1b2a49,#c9a227,#f5efe0"``: the
background first, then the colours of the faces: :func:`from_colors`) or a JSON file
(:func:`read_palette`). ``ramp(pal, n)`` gives n colours of a palette, ``ramp_at(pal, t)`` a
colour between its ends, for colouring rosettes by order (a categorical set) or by size (a
ramp).

Every built-in palette is readable: its face colours differ from one another, from the
background and from the band fill by at least ΔE2000 10 (``render.style.contrast``; a test
checks), so that no face reads as a hole in the design or merges with its neighbour.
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
    """The palette ``name`` says: a built-in's name, colours separated by commas
    (:func:`from_colors`) or a JSON file (:func:`read_palette`); a ``KeyError`` lists the
    names, a ``ValueError`` says what is wrong with colours or a file."""
    if name in PALETTES:
        return PALETTES[name]
    text = str(name).strip()
    if text.lower().endswith(".json"):
        return read_palette(text)
    if text.startswith("#") or "," in text:
        return from_colors(text.split(","), name=text)
    raise KeyError(f"no palette {name!r}; have {sorted(PALETTES)}")


def _hex(color: str) -> str:
    """``#rrggbb`` (lower case) of a colour as written (``#rgb`` too); a ValueError else."""
    c = str(color).strip().lower()
    if len(c) == 4 and c.startswith("#"):
        c = "#" + "".join(ch * 2 for ch in c[1:])
    if len(c) != 7 or c[0] != "#" or any(ch not in "0123456789abcdef" for ch in c[1:]):
        raise ValueError(f"{str(color).strip()!r} is not a colour (#rrggbb)")
    return c


def _mix(a: str, b: str, t: float) -> str:
    """The colour a fraction ``t`` of the way from ``a`` to ``b``, mixed in CIELAB."""
    return _from_lab(tuple((1 - t) * x + t * y for x, y in zip(lab(a), lab(b), strict=True)))


def from_colors(colors, name: str = "custom") -> Palette:
    """A palette made from colours: the first is the background (and the "other" faces), the
    next the stars', then the petals' (one colour more serves both), the rest band colours
    cycled over the strands; the bands and their outline are derived to read against them (the
    band the lightest colour lightened, or darkened on a light ground; the outline and lines the
    darkest, darkened).

    >>> p = from_colors(["#1b2a49", "#c9a227", "#f5efe0"])
    >>> p.background, p.kind
    ('#1b2a49', ('#c9a227', '#f5efe0', '#1b2a49'))
    """
    cols = [_hex(c) for c in colors if str(c).strip()]
    if not 2 <= len(cols) <= 12:
        raise ValueError(f"a palette of colours takes 2 to 12 colours (got {len(cols)})")
    bg, inks = cols[0], cols[1:]
    star, petal = inks[0], inks[1] if len(inks) > 1 else _mix(inks[0], bg, 0.5)
    faces = (star, petal, bg)
    # the band: of the colours' tints and shades, the one farthest (ΔE2000) from every face
    # colour it lies on; its outline: black or white mixed into the darkest or lightest colour,
    # whichever stands out more from the band (WCAG contrast)
    tints = [_mix(c, end, t) for c in cols for end in ("#ffffff", "#000000") for t in (0.4, 0.7)]
    band = max(
        ("#ffffff", "#000000", *tints), key=lambda c: min(color_difference(c, f) for f in faces)
    )
    by_light = sorted(cols, key=relative_luminance)
    outlines = (_mix(by_light[0], "#000000", 0.5), _mix(by_light[-1], "#ffffff", 0.5))
    outline = max(outlines, key=lambda c: contrast_ratio(c, band))
    line = max(outlines, key=lambda c: contrast_ratio(c, bg))
    return Palette(
        name=str(name),
        background=bg,
        parity=(bg, star),
        kind=faces,
        band_fills=(band, *inks[2:]),
        band_outline=outline,
        line=line,
    )


#: the keys of a palette file (docs/formats.md, *Palette files*)
PALETTE_KEYS = ("name", "background", "parity", "kind", "band_fills", "band_outline", "line")


def read_palette(path: str) -> Palette:
    """A palette from a JSON file: ``{"colors": [...]}`` (as :func:`from_colors`), or every key
    of a :class:`Palette` (``background``, ``parity`` [2], ``kind`` [3], ``band_fills`` [1+],
    ``band_outline``, ``line``; ``name`` optional). A ValueError names the file and the key."""
    import json
    from pathlib import Path

    p = Path(path)
    try:
        if p.is_dir():
            raise ValueError(f"{path}: is a directory, not a palette file")
        raw = p.read_bytes()[: 1 << 20]
        data = json.loads(raw.decode("utf-8"))
    except FileNotFoundError:
        raise ValueError(f"{path}: no such palette file") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: not a readable JSON palette ({type(e).__name__})") from None
    if not isinstance(data, dict):
        raise ValueError(f"{path}: expected an object with colors, or the palette's keys")
    name = str(data.get("name", p.stem))
    if "colors" in data:
        if not isinstance(data["colors"], list):
            raise ValueError(f"{path}: colors must be a list of #rrggbb")
        try:
            return from_colors(data["colors"], name=name)
        except ValueError as e:
            raise ValueError(f"{path}: colors: {e}") from None
    unknown = sorted(set(data) - set(PALETTE_KEYS), key=str)
    if unknown:
        raise ValueError(f"{path}: {unknown[0]!r} is not a palette key ({', '.join(PALETTE_KEYS)})")
    sizes = {"parity": (2, 2), "kind": (3, 3), "band_fills": (1, 12)}
    out: dict = {"name": name}
    for key in PALETTE_KEYS[1:]:
        if key not in data:
            raise ValueError(f"{path}: missing {key!r}")
        v = data[key]
        try:
            if key in sizes:
                lo, hi = sizes[key]
                if not isinstance(v, list) or not lo <= len(v) <= hi:
                    raise ValueError(
                        f"a list of {lo}" + (f" to {hi}" if hi > lo else "") + " colours"
                    )
                out[key] = tuple(_hex(c) for c in v)
            else:
                out[key] = _hex(v)
        except ValueError as e:
            raise ValueError(f"{path}: {key}: {e}") from None
    return Palette(**out)


def palette_colors(pal: Palette) -> list[str]:
    """The palette's colours that can tell rosettes apart: its face colours and its further band
    colours, each once, those too close (ΔE2000 under REGION_MIN_DELTA_E) to the background, to
    the band colour (the bands lie on them) or to each other left out, from the darkest to the
    lightest (a ramp reads in lightness)."""
    seen: list[str] = []
    band = pal.band_fills[0].lower()
    for c in (*pal.kind, *pal.parity, *pal.band_fills[1:]):
        c = c.lower()
        near_ground = color_difference(c, pal.background) < REGION_MIN_DELTA_E
        if c in seen or near_ground or color_difference(c, band) < REGION_MIN_DELTA_E:
            continue
        if any(color_difference(c, s) < REGION_MIN_DELTA_E for s in seen):
            continue
        seen.append(c)
    if len(seen) < 2:  # a palette of one colour on its ground: from it to the ground's opposite
        base = seen[0] if seen else pal.line
        other = "#ffffff" if relative_luminance(base) < 0.5 else "#000000"
        seen = [base, _mix(base, other, 0.6)]
    seen.sort(key=lambda c: lab(c)[0])
    if color_difference(seen[0], seen[-1]) < 3 * REGION_MIN_DELTA_E:  # too short a ramp: its
        # dark end darker still, toward the line colour where that is darker (a light ground),
        # else toward black (a dark ground's light lines would fold the ramp back on itself)
        darker = pal.line if lab(pal.line)[0] < lab(seen[0])[0] else "#000000"
        seen.insert(0, _mix(seen[0], darker, 0.6 if darker == pal.line else 0.45))
    return seen


def ramp_at(pal: Palette, t):
    """(..., 3) sRGB floats: the colours fractions ``t`` (0 to 1, any shape) along the
    palette's ramp (``palette_colors``, mixed in CIELAB between neighbours)."""
    import numpy as np

    cols = np.array([lab(c) for c in palette_colors(pal)])
    # in LCh (lightness, chroma, hue), the hue the shorter way round: a mix in Lab of two far
    # hues passes through grey, one in LCh keeps the colours' strength
    lch = np.stack(
        [cols[:, 0], np.hypot(cols[:, 1], cols[:, 2]), np.arctan2(cols[:, 2], cols[:, 1])], 1
    )
    x = np.clip(np.asarray(t, np.float64), 0.0, 1.0) * (len(cols) - 1)
    i = np.minimum(x.astype(np.int64), len(cols) - 2)
    f = x - i
    a, b = lch[i], lch[i + 1]
    turn = (b[..., 2] - a[..., 2] + np.pi) % (2 * np.pi) - np.pi
    light = (1 - f) * a[..., 0] + f * b[..., 0]
    chroma = (1 - f) * a[..., 1] + f * b[..., 1]
    hue = a[..., 2] + f * turn
    return lab_to_rgb(np.stack([light, chroma * np.cos(hue), chroma * np.sin(hue)], -1))


def _hex_of(rgb) -> str:
    return "#" + "".join(f"{int(round(float(c) * 255)):02x}" for c in rgb)


def ramp(pal: Palette, n: int) -> list[str]:
    """``n`` colours for ``n`` categories (rosette orders): the palette's own colours where it
    has enough (``palette_colors``, spread over its range), else its ramp sampled evenly.

    >>> len(ramp(PALETTES["zellige"], 3)), len(set(ramp(PALETTES["zellige"], 7)))
    (3, 7)
    """
    cols = palette_colors(pal)
    if n <= len(cols):
        idx = [round(i * (len(cols) - 1) / max(n - 1, 1)) for i in range(n)]
        return [cols[i] for i in idx]
    return [_hex_of(c) for c in ramp_at(pal, [i / max(n - 1, 1) for i in range(n)])]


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
    """CIELAB (L*, a*, b*) of an sRGB colour, D65 white (``contrast.hex_to_lab``)."""
    from freeform.render.style.contrast import hex_to_lab  # numpy: not for --help

    return tuple(float(x) for x in hex_to_lab(hex_color))


def lab_to_rgb(lab_colors):
    """CIELAB (D65) (..., 3) → sRGB (..., 3) floats in [0, 1] (out-of-gamut channels clipped)."""
    import numpy as np

    c = np.asarray(lab_colors, np.float64)
    fy = (c[..., 0] + 16) / 116
    f = np.stack([fy + c[..., 1] / 500, fy, fy - c[..., 2] / 200], -1)
    e = 6 / 29
    xyz = np.where(f > e, f**3, 3 * e**2 * (f - 4 / 29)) * np.array([0.95047, 1.0, 1.08883])
    m = np.array(  # XYZ (D65) → linear sRGB, the inverse of lab()'s matrix
        [
            [3.2404542, -1.5371385, -0.4985314],
            [-0.9692660, 1.8760108, 0.0415560],
            [0.0556434, -0.2040259, 1.0572252],
        ]
    )
    rgb = np.clip(xyz @ m.T, 0.0, 1.0)
    return np.clip(np.where(rgb <= 0.0031308, 12.92 * rgb, 1.055 * rgb ** (1 / 2.4) - 0.055), 0, 1)


def _from_lab(lab_color) -> str:
    """CIELAB (D65) → the nearest sRGB hex colour."""
    return "#" + "".join(f"{int(round(float(c) * 255)):02x}" for c in lab_to_rgb(lab_color))


def color_difference(a: str, b: str) -> float:
    """CIE ΔE2000 between two sRGB hex colours (about 1: just noticeable side by side)."""
    from freeform.render.style.contrast import hex_delta_e  # numpy: not for --help

    return hex_delta_e(a, b)
