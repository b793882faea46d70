"""`freeform render` for the workshop (``cli/workshop.py``): physical sizes in every unit, a PNG at
a dpi, the cut file's report and overlay, the plot's report, a relief, and one-line errors that
write nothing."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from freeform.cli.main import main

DESIGN = ["--points", "60", "--seed", "3", "--finish", "frame", "--frame", "rect"]


def _render(tmp_path: Path, name: str, *args: str) -> Path:
    out = tmp_path / name
    assert main(["render", *DESIGN, *args, "-o", str(out)]) == 0
    return out


@pytest.mark.parametrize(
    "size, mm", [("400x400mm", (400, 400)), ("40x30cm", (400, 300)), ("16 x 12in", (406.4, 304.8))]
)
def test_physical_size_in_every_unit(tmp_path, size, mm, capsys) -> None:
    svg = _render(tmp_path, "panel.svg", "--svg-mode", "cut", "--physical-size", size)
    root = ET.fromstring(svg.read_text())
    assert (root.get("width"), root.get("height")) == (f"{mm[0]:g}mm", f"{mm[1]:g}mm")
    # the viewBox has the page's aspect, one user unit a hairline (0.0254 mm)
    x, y, w, h = (float(v) for v in root.get("viewBox").split())
    assert (
        (x, y) == (0, 0)
        and w * 0.0254 == pytest.approx(mm[0])
        and h * 0.0254 == pytest.approx(mm[1])
    )
    assert "islands: 0" in capsys.readouterr().out


def test_png_at_a_dpi(ctx, tmp_path) -> None:
    from PIL import Image

    png = _render(tmp_path, "p.png", "--physical-size", "100x50mm", "--dpi", "300")
    with Image.open(png) as im:
        assert im.size == (1181, 591)  # 100 mm and 50 mm at 300 per inch
        assert im.info["dpi"] == pytest.approx((300, 300), abs=0.01)


def test_cut_report_and_overlay(tmp_path, capsys) -> None:
    report, overlay = tmp_path / "r.json", tmp_path / "o.svg"
    args = ["--svg-mode", "cut", "--physical-size", "300x300mm", "--kerf", "0.2"]
    args += ["--min-feature", "1.5", "--report", str(report), "--overlay", str(overlay)]
    args += ["--cut-speed", "15"]
    _render(tmp_path, "panel.svg", *args)
    out = capsys.readouterr().out
    assert "min feature 1.5 mm" in out and "islands: 0" in out
    data = json.loads(report.read_text())
    assert data["unit"] == "mm" and data["kerf"] == 0.2 and data["islands"] == 0
    assert data["speed"] == 15.0
    total = sum(v for k, v in data["length"].items() if k != "through")
    assert data["time_s"] == pytest.approx(total / 15.0, abs=0.06)
    assert data["areas"]["material"] > 0 and data["outlines"]["frame"] == 1
    assert data["min_feature"]["width"] == 1.5
    layers = {g.get("id") for g in ET.fromstring(overlay.read_text()).iter() if g.get("id")}
    assert {"cut", "frame"} <= layers


def test_plot_report(tmp_path, capsys) -> None:
    report = tmp_path / "p.json"
    args = ["--style", "lines", "--svg-mode", "plot", "--physical-size", "200x200mm"]
    _render(tmp_path, "p.svg", *args, "--report", str(report))
    data = json.loads(report.read_text())
    assert data["strokes"] >= 1 and data["pen_down"] > data["pen_up"] > 0
    assert f"plot: {data['strokes']} strokes" in capsys.readouterr().out


@pytest.mark.parametrize("ext", ["dxf", "pdf", "stl", "3mf"])
def test_every_workshop_file(tmp_path, ext) -> None:
    pytest.importorskip({"dxf": "ezdxf", "pdf": "reportlab"}.get(ext, "trimesh"))
    data = _render(tmp_path, f"panel.{ext}", "--physical-size", "200x150mm").read_bytes()
    if ext == "stl":  # binary: a header, the count, 50 bytes a triangle
        assert len(data) == 84 + 50 * int.from_bytes(data[80:84], "little") > 84
    else:
        assert data.startswith({"dxf": b"  0\nSECTION", "pdf": b"%PDF", "3mf": b"PK"}[ext])


@pytest.mark.parametrize(
    "args, message, ext",
    [
        ([], "give --physical-size", "dxf"),
        ([], "give --physical-size", "stl"),
        (["--svg-mode", "cut", "--kerf", "0.2"], "--kerf needs --physical-size", "svg"),
        (["--physical-size", "400x400"], "--physical-size", "svg"),
        (["--physical-size", "0x400mm"], "--physical-size", "svg"),
        (
            ["--svg-mode", "cut", "--physical-size", "9x9mm", "--repair"],
            "needs --min-feature",
            "svg",
        ),
        (["--kerf", "0.2", "--physical-size", "9x9mm"], "--kerf is for cut files", "svg"),
        (["--report", "r.json"], "--report is for cut, plot and relief", "svg"),
        (["--size", "400mmx400mm"], "--size", "svg"),
        (["--svg-mode", "cut"], "--svg-mode cut: a PNG is painted", "png"),
        (["--physical-size", "9x9mm", "--dpi", "0"], "--dpi", "png"),
        (["--physical-size", "9x9mm", "--relief-height", "0"], "--relief-height", "stl"),
    ],
)
def test_bad_options_give_one_line_and_write_nothing(tmp_path, capsys, args, message, ext):
    rc = main(["render", *DESIGN, *args, "-o", str(tmp_path / f"x.{ext}")])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and err[0].startswith("freeform: error:"), err
    assert message in err[0], err
    assert list(tmp_path.iterdir()) == []
