"""`freeform render` from the command line: every style to PNG and SVG, repeatable bytes, and
one-line errors that write nothing (GL: the PNGs go through EGL)."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from freeform.cli.main import main
from freeform.render.png import read_png
from freeform.render.style.palettes import PALETTES

DESIGN = ["--complex", "square", "--grid", "4x4"]


def _render(tmp_path: Path, name: str, *args: str) -> Path:
    out = tmp_path / name
    assert main(["render", *DESIGN, *args, "-o", str(out)]) == 0
    return out


@pytest.mark.parametrize("style", ["lines", "filled", "interlaced"])
@pytest.mark.parametrize("ext", ["png", "svg"])
def test_every_style_twice_gives_the_same_bytes(ctx, tmp_path, style, ext, capsys) -> None:
    a = _render(tmp_path, f"a.{ext}", "--style", style, "--size", "80x60")
    b = _render(tmp_path, f"b.{ext}", "--style", style, "--size", "80x60")
    assert a.read_bytes() == b.read_bytes()
    if ext == "png":
        assert read_png(a).shape == (60, 80, 4)
    else:
        root = ET.fromstring(a.read_text())
        assert root.get("viewBox") and root.get("width") and root.get("height")
    assert "wrote" in capsys.readouterr().out


def test_options_reach_the_drawing(ctx, tmp_path) -> None:
    plain = read_png(_render(tmp_path, "a.png", "--size", "64x64"))
    styled = read_png(
        _render(
            tmp_path,
            "b.png",
            "--size",
            "64x64",
            "--palette",
            "lapis-gold",
            "--background",
            "#102030",
            "--band-width",
            "0.3",
            "--gap-fill",
            "under",
        )
    )
    assert plain[0, 0].tolist() != styled[0, 0].tolist()
    assert styled[0, 0].tolist() == [0x10, 0x20, 0x30, 255]


@pytest.mark.parametrize(
    "args, message",
    [
        (["--palette", "nope"], "--palette"),
        (["--size", "12x"], "--size"),
        (["--size", "0x10"], "--size"),
        (["--background", "#12345"], "--background"),
        (["--background", "red"], "--background"),
        (["--margin", "0.7"], "--margin"),
        (["--band-width", "0.1", "--outline", "0.2"], "--outline"),
    ],
)
@pytest.mark.parametrize("ext", ["png", "svg"])
def test_bad_options_give_one_line_and_write_nothing(tmp_path, capsys, args, message, ext):
    rc = main(["render", *DESIGN, *args, "-o", str(tmp_path / f"x.{ext}")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("freeform: error:") and message in err[0]
    assert list(tmp_path.iterdir()) == []


def test_bad_output_name_and_missing_output(tmp_path, capsys) -> None:
    assert main(["render", *DESIGN, "-o", str(tmp_path / "x.jpg")]) == 2
    assert main(["render", *DESIGN]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(e.startswith("freeform: error:") for e in err)
    assert list(tmp_path.iterdir()) == []


def test_list_palettes(capsys) -> None:
    assert main(["render", "--list-palettes"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in out] == sorted(PALETTES)


def test_command_line_entry_point(ctx, tmp_path) -> None:
    """The real command (a fresh process, its own EGL context)."""
    out = tmp_path / "p.png"
    cmd = [sys.executable, "-m", "freeform", "render", *DESIGN, "--size", "40x30", "-o", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert read_png(out).shape == (30, 40, 4)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--complex", "torus-random", "--symmetry", "p5"], "--symmetry p5: a torus takes a"),
        (["--complex", "torus-random", "--symmetry", "d6"], "a rosette group cN|dN fixes a"),
        (["--complex", "torus-hex", "--symmetry", "p6"], "--symmetry is not used by --complex"),
    ],
)
def test_a_wallpaper_group_that_does_not_fit_gives_one_line(tmp_path, capsys, args, message):
    rc = main(["render", *args, "-o", str(tmp_path / "x.png")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("freeform: error:") and message in err[0]
    assert list(tmp_path.iterdir()) == []


def test_a_wallpaper_design_round_trips_through_its_file(ctx, tmp_path):
    import json

    design = tmp_path / "p6m.json"
    opts = ["--complex", "torus-random", "--symmetry", "p6m", "--points", "150"]
    assert main(["export", *opts, "-o", str(design)]) == 0
    assert json.loads(design.read_text())["complex"]["symmetry"]["group"] == "p6m"
    a, b = tmp_path / "a.svg", tmp_path / "b.svg"
    assert main(["render", *opts, "--periods", "2x2", "-o", str(a)]) == 0
    assert main(["render", "--complex", str(design), "--periods", "2x2", "-o", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()
