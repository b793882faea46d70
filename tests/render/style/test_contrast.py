"""Every palette is readable: CIEDE2000 (``render.style.contrast``, checked against Sharma, Wu
and Dalal's published test pairs) between every face class and its neighbours, the
background and the band fill is at least 10; and the band's outline stands off its fill."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from freeform.render.style.contrast import delta_e2000, hex_delta_e, hex_to_lab
from freeform.render.style.palettes import PALETTES

#: least ΔE2000 between colours that meet in a drawing (1 is a just noticeable difference)
READABLE = 10.0

# (L*, a*, b*) pairs and ΔE00 from Sharma, Wu and Dalal (2005), Table 1 (pairs 1, 2, 3, 7, 17,
# 25): near-blue chroma (where the rotation term acts), a grey against a weak colour, a large
# difference and a near-yellow-green pair
SHARMA = [
    ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425),
    ((50.0, 3.1571, -77.2803), (50.0, 0.0, -82.7485), 2.8615),
    ((50.0, 2.8361, -74.0200), (50.0, 0.0, -82.7485), 3.4412),
    ((50.0, 0.0, 0.0), (50.0, -1.0, 2.0), 2.3669),
    ((50.0, 2.5, 0.0), (73.0, 25.0, -18.0), 27.1492),
    ((60.2574, -34.0099, 36.2677), (60.4626, -34.1751, 39.4387), 1.2644),
]


@pytest.mark.parametrize("lab1, lab2, expected", SHARMA)
def test_ciede2000_gives_the_published_differences(lab1, lab2, expected) -> None:
    assert float(delta_e2000(lab1, lab2)) == pytest.approx(expected, abs=1e-4)
    assert float(delta_e2000(lab2, lab1)) == pytest.approx(expected, abs=1e-4)  # symmetric


def test_srgb_white_and_black_are_the_ends_of_lightness() -> None:
    np.testing.assert_allclose(hex_to_lab("#ffffff"), [100.0, 0.0, 0.0], atol=0.02)
    np.testing.assert_allclose(hex_to_lab("#000000"), [0.0, 0.0, 0.0], atol=1e-9)
    assert hex_delta_e("#808080", "#808080") == 0.0


def _pairs(pal):
    """(what, colour, colour) of every pair a drawing puts side by side."""
    names = ("star", "petal", "other")
    for (i, a), (j, b) in itertools.combinations(enumerate(pal.kind), 2):
        yield f"{names[i]} / {names[j]} face", a, b
    yield "parity faces", *pal.parity
    band = pal.band_fills[0]
    faces = (*zip(names, pal.kind, strict=True), *zip(("even", "odd"), pal.parity, strict=True))
    for name, c in faces:
        yield f"{name} face / background", c, pal.background
        yield f"{name} face / band", c, band
    yield "band / outline", band, pal.band_outline


@pytest.mark.parametrize("name", sorted(PALETTES))
def test_every_palette_is_readable(name) -> None:
    low = [
        (round(hex_delta_e(a, b), 1), what, a, b)
        for what, a, b in _pairs(PALETTES[name])
        if hex_delta_e(a, b) < READABLE
    ]
    assert not low, f"{name}: {low}"
