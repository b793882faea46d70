"""Every palette is legible: outlines stand out from band fills, bands from the faces they lie on.

Two measures (``freeform.render.style.palettes`` says why): the WCAG 2 contrast ratio for thin lines
(seen by luminance) and CIE ΔE2000 for neighbouring regions (hue counts). The measures are first
checked against published values, then every palette against the shared thresholds
``OUTLINE_MIN_CONTRAST`` and ``REGION_MIN_DELTA_E``.
"""

from __future__ import annotations

import itertools

import pytest

from freeform.render.style.palettes import (
    OUTLINE_MIN_CONTRAST,
    PALETTES,
    REGION_MIN_DELTA_E,
    color_difference,
    contrast_ratio,
    lab,
    relative_luminance,
)

# ----------------------------------------------------------------------------- the measures


def test_wcag_contrast_matches_its_definition_at_known_points():
    assert contrast_ratio("#000000", "#ffffff") == pytest.approx(21.0)  # (1.05 / 0.05)
    assert contrast_ratio("#336699", "#336699") == pytest.approx(1.0)
    assert contrast_ratio("#ffffff", "#777777") == pytest.approx(4.48, abs=0.01)  # WCAG's classic
    assert relative_luminance("#ff0000") == pytest.approx(0.2126, abs=1e-4)
    assert contrast_ratio("#123456", "#abcdef") == contrast_ratio("#abcdef", "#123456")


def test_cielab_of_known_colours():
    assert lab("#ffffff") == pytest.approx((100.0, 0.0, 0.0), abs=0.01)
    assert lab("#ff0000") == pytest.approx((53.24, 80.09, 67.20), abs=0.02)
    assert lab("#000000") == pytest.approx((0.0, 0.0, 0.0), abs=1e-9)


# ----------------------------------------------------------------------------- the palettes

NAMES = sorted(PALETTES)


def _faces(p):
    """Face colours a band can lie on, per colouring (a face in the background colour is not
    drawn: the band lies on the background there, the same colour)."""
    return {"kind": p.kind, "parity": p.parity}


@pytest.mark.parametrize("name", NAMES)
def test_band_outline_stands_out_from_every_band_fill(name):
    p = PALETTES[name]
    for fill in p.band_fills:
        c = contrast_ratio(p.band_outline, fill)
        assert c >= OUTLINE_MIN_CONTRAST, f"{name}: outline {p.band_outline} on {fill}: {c:.2f}"


@pytest.mark.parametrize("name", NAMES)
def test_lines_stand_out_from_the_background(name):
    p = PALETTES[name]
    c = contrast_ratio(p.line, p.background)
    assert c >= OUTLINE_MIN_CONTRAST, f"{name}: line {p.line} on {p.background}: {c:.2f}"


@pytest.mark.parametrize("name", NAMES)
def test_the_band_differs_from_every_face_it_lies_on(name):
    p = PALETTES[name]
    band = p.band_fills[0]  # the band colour (the others only cycle per strand)
    for by, colors in _faces(p).items():
        for face in colors:
            d = color_difference(band, face)
            assert d >= REGION_MIN_DELTA_E, f"{name} ({by}): band {band} on {face}: ΔE {d:.1f}"


@pytest.mark.parametrize("name", NAMES)
def test_neighbouring_faces_differ(name):
    p = PALETTES[name]
    for by, colors in _faces(p).items():
        for a, b in itertools.combinations(colors, 2):
            if a.lower() == b.lower():
                continue  # one colour for two kinds: they are painted alike on purpose
            d = color_difference(a, b)
            assert d >= REGION_MIN_DELTA_E, f"{name} ({by}): faces {a} and {b}: ΔE {d:.1f}"


def test_the_issues_examples_are_caught_by_the_thresholds():
    # control: colours known to be hard to read fail the same checks
    assert color_difference("#f7f1e1", "#f2ead6") < REGION_MIN_DELTA_E  # old ivory-indigo
    assert color_difference("#d4a646", "#d4a646") < REGION_MIN_DELTA_E  # old lapis-gold stars
    assert contrast_ratio("#2a2a2a", "#7b3b2d") < OUTLINE_MIN_CONTRAST  # old alhambra fill
