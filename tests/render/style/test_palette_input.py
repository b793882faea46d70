"""Palettes given as colours or as a JSON file: the roles the colours take, the bands and
outlines derived to read against them (the palettes' own contrast rules), and errors that name
what is wrong."""

from __future__ import annotations

import json

import pytest

from freeform.engine.errors import ParameterError
from freeform.render.style.look import Look
from freeform.render.style.palettes import (
    OUTLINE_MIN_CONTRAST,
    REGION_MIN_DELTA_E,
    color_difference,
    contrast_ratio,
    palette,
)

COLOURS = [
    "#1b2a49,#c9a227,#f5efe0",
    "#f4efe4,#2e6bb8,#b4513a",
    "#000000,#ffffff",
    "#e9dcbc,#26336a",
]


@pytest.mark.parametrize("text", COLOURS)
def test_colours_make_a_readable_palette(text):
    p = palette(text)
    cols = text.split(",")
    assert p.background == cols[0] and p.kind[0] == cols[1] and p.kind[2] == cols[0]
    band = p.band_fills[0]
    # the band stands apart from every face it lies on, and its outline from the band
    assert min(color_difference(band, f) for f in p.kind) >= REGION_MIN_DELTA_E
    assert contrast_ratio(p.band_outline, band) >= OUTLINE_MIN_CONTRAST
    assert contrast_ratio(p.line, p.background) >= OUTLINE_MIN_CONTRAST
    assert Look(palette=text).palette == text


def test_a_palette_file_of_colours_or_of_every_role(tmp_path):
    short = tmp_path / "short.json"
    short.write_text(json.dumps({"colors": ["#1b2a49", "#c9a227", "#f5efe0"]}))
    assert palette(str(short)).kind[:2] == ("#c9a227", "#f5efe0")
    full = tmp_path / "full.json"
    roles = {
        "name": "mine",
        "background": "#ffffff",
        "parity": ["#ffffff", "#222222"],
        "kind": ["#222222", "#888888", "#ffffff"],
        "band_fills": ["#dddd00"],
        "band_outline": "#000000",
        "line": "#000000",
    }
    full.write_text(json.dumps(roles))
    p = palette(str(full))
    assert p.name == "mine" and p.band_fills == ("#dddd00",)


@pytest.mark.parametrize(
    "make, message",
    [
        (lambda d: "#12,#ffffff", "'#12' is not a colour"),
        (lambda d: "#ffffff", "takes 2 to 12 colours"),
        (lambda d: str(d / "none.json"), "no such palette file"),
        (lambda d: str(d), None),  # a folder is no palette name
        (lambda d: _file(d, {"colors": "red"}), "colors must be a list"),
        (lambda d: _file(d, {"background": "#fff", "wobble": 1}), "'wobble' is not a palette"),
        (lambda d: _file(d, {"background": "#ffffff"}), "missing 'parity'"),
        (lambda d: "rainbow", "no palette 'rainbow'; choose one of alhambra"),
        (lambda d: "zelige", "no palette 'zelige'; did you mean zellige?"),
    ],
)
def test_a_bad_palette_is_one_error_naming_it(tmp_path, make, message):
    with pytest.raises(ParameterError, match=r"^palette: ") as e:
        Look(palette=make(tmp_path))
    if message:
        assert message in str(e.value)


def _file(folder, data) -> str:
    path = folder / "p.json"
    path.write_text(json.dumps(data))
    return str(path)


def test_the_command_line_takes_colours_and_names_the_flag(tmp_path, capsys):
    from freeform.cli.main import main

    out = tmp_path / "c.svg"
    args = ["render", "--complex", "hex", "--grid", "5x5", "-o", str(out)]
    assert main([*args, "--palette", COLOURS[0]]) == 0
    assert 'fill="#1b2a49"' in out.read_text()
    assert main([*args, "--palette", "#12,#fff"]) == 2
    assert "--palette: '#12' is not a colour" in capsys.readouterr().err
