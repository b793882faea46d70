"""``freeform gallery --quick`` (freeform/gallery/): every figure of the table is listed on the
page with files that exist and are valid pictures, the numbers are the paper's, each figure's
shown command makes the same file, and the folder is never one with other files in it."""

from __future__ import annotations

import json
import os
import shlex
import time
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

import pytest

from freeform.cli.main import main
from freeform.gallery.figures import FIGURES
from freeform.render.png import read_png


class _Page(HTMLParser):
    """The figure ids, image sources, links and code blocks of the index page."""

    def __init__(self):
        super().__init__()
        self.ids, self.images, self.links, self.code = [], [], [], []
        self._in_code = False

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "figure":
            self.ids.append(a["id"])
        elif tag == "img":
            self.images.append(a["src"])
        elif tag == "a":
            self.links.append(a["href"])
        elif tag == "code":
            self._in_code = True
            self.code.append("")

    def handle_endtag(self, tag):
        if tag == "code":
            self._in_code = False

    def handle_data(self, data):
        if self._in_code:
            self.code[-1] += data


@pytest.fixture(scope="module")
def gallery(tmp_path_factory):
    out = tmp_path_factory.mktemp("gallery") / "g"
    t0 = time.perf_counter()
    assert main(["gallery", "-o", str(out), "--quick", "--quiet"]) == 0
    seconds = time.perf_counter() - t0
    manifest = json.loads((out / "gallery.json").read_text())
    page = _Page()
    page.feed((out / "index.html").read_text(encoding="utf-8"))
    return out, {e["id"]: e for e in manifest["figures"]}, page, seconds


def test_the_page_lists_every_figure_with_its_files(gallery):
    out, made, page, _ = gallery
    ids = [f.id for f in FIGURES]
    assert page.ids == ids and list(made) == ids
    assert page.images == [f"{i}.png" for i in ids]
    assert page.links == [f"{i}.svg" for i in ids]
    assert all(c.startswith("freeform ") for c in page.code)
    for i in ids:
        png = read_png(out / f"{i}.png")
        assert png.ndim == 3 and min(png.shape[:2]) >= 100
        assert len({tuple(px) for px in png.reshape(-1, png.shape[2])[::97]}) > 2  # not blank
        root = ET.parse(out / f"{i}.svg").getroot()
        assert root.tag == "{http://www.w3.org/2000/svg}svg"
        drawn = [el for el in root.iter() if el.tag.rsplit("}", 1)[-1] in ("path", "polygon")]
        assert drawn and sum(len(el.get("d", el.get("points", ""))) for el in drawn) > 1000


def test_the_numbers_are_the_paper_s(gallery):
    _, made, _, _ = gallery
    n = {i: e["numbers"] for i, e in made.items()}
    assert 0.7 < n["tau-sweep"]["best_tau"] < 0.9
    sweep = n["tau-sweep"]
    assert sweep["error_at_0.7"] > 2 * sweep["error_at_0.8"] < sweep["error_at_0.9"]
    dev = [n[f"deviation-tau-{t}"]["error"] for t in (0.7, 0.8, 0.9)]
    assert dev[1] < dev[0] and dev[1] < dev[2]
    assert abs(dev[1] - sweep["error_at_0.8"]) < 1e-6  # one design, one measure
    assert n["regular-polygons"]["regular_over_cyclic"] > 1.5
    assert n["regular-polygons"]["error_cyclic"] == n["cyclic-polygons"]["error"]
    assert n["offset-patch"]["offset_over_scale"] > 1.2
    assert set(n["decagonal"]["orders"]) == {"10"}
    assert set(n["web"]["orders"]) == {"10", "12", "16"}
    assert set(n["ordered-pattern"]["orders"]) == {"8", "16"}
    assert n["odd-orders"]["highest_order"] == 15 and n["odd-orders"]["x_barrels"] > 0
    assert n["web-composition"]["orders"]["24"] == n["web-composition"]["orders"]["32"] == 1
    assert n["tuned-centrepiece"]["centre_order"] == 16
    assert n["tuned-centrepiece"]["centre_tau"] == 0.96
    assert n["tuned-centrepiece"]["centre_alpha"] == 0.75
    assert any(int(k) % 2 for k in n["grid-gadgets"]["orders"])  # bowties: odd orders
    for e in n.values():
        assert e["rosettes"] > 0


def test_each_figure_s_command_makes_the_same_file(gallery, tmp_path, monkeypatch):
    out, made, _, _ = gallery
    monkeypatch.chdir(out)  # the commands run in the gallery's folder (its complex file)
    for i, e in made.items():
        line = e["commands"][-1]
        args = shlex.split(line)[1:]
        if args[0] == "gallery":  # the §7 alternatives: made by the gallery itself
            assert args[1:4] == ["-o", ".", "--only"] and args[4] == i
            continue
        target = args[args.index("-o") + 1]
        assert target == f"{i}.svg"
        args[args.index("-o") + 1] = str(tmp_path / target)
        assert main([*args, "--quiet"]) == 0, line
        if args[0] == "render":  # a plot's SVG carries matplotlib's date: compare renders
            assert (tmp_path / target).read_bytes() == (out / target).read_bytes(), line


def test_quick_is_quick(gallery):
    # CI runs it; the machine that wrote this ran it in about 13 s on 2 loaded cores
    assert gallery[3] < 90


def test_remaking_one_figure_keeps_the_others(gallery, tmp_path):
    out, made, _, _ = gallery
    copy = tmp_path / "g"
    copy.mkdir()
    for p in out.iterdir():
        (copy / p.name).write_bytes(p.read_bytes())
    assert main(["gallery", "-o", str(copy), "--quick", "--only", "web", "--quiet"]) == 0
    again = json.loads((copy / "gallery.json").read_text())
    assert [e["id"] for e in again["figures"]] == list(made)
    assert (copy / "index.html").read_text().count("<figure") == len(FIGURES)


@pytest.mark.parametrize(
    "files,words",
    [
        ({"notes.txt": "mine"}, "holds files the gallery did not write (notes.txt)"),
        ({"index.html": "<p>my page</p>"}, "no gallery.json"),
    ],
)
def test_a_folder_with_other_files_is_refused_and_left_alone(tmp_path, capsys, files, words):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    assert main(["gallery", "-o", str(tmp_path), "--quick", "--only", "web"]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1
    assert sorted(os.listdir(tmp_path)) == sorted(files)
    for name, text in files.items():
        assert (tmp_path / name).read_text() == text


def test_an_unknown_figure_is_named(tmp_path, capsys):
    assert main(["gallery", "-o", str(tmp_path / "g"), "--only", "mona-lisa"]) == 2
    err = capsys.readouterr().err
    assert "no figure 'mona-lisa'" in err and "overview-complex" in err
    assert not (tmp_path / "g").exists()
