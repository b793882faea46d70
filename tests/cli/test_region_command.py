"""The command line of shaped designs: regions, points files, centrepieces, gadgets,
--boundary; bad input is one line naming the problem, and nothing is written."""

from __future__ import annotations

import json

import numpy as np
import pytest

from freeform.cli.main import main

from helpers import listed


def run(*args):
    """The command; an export writes the derived geometry too (the tests read its rosettes)."""
    args = [str(a) for a in args]
    if args[:1] == ["export"]:
        args.insert(1, "--with-geometry")
    return main(args)


SVG_HEAD = '<svg xmlns="http://www.w3.org/2000/svg" width="200" height="200" viewBox="0 0 200 200">'
ARCH = (
    SVG_HEAD + '<path d="M 20 190 L 20 100 A 90 90 0 0 1 100 10 A 90 90 0 0 1 180 100 '
    'L 180 190 Z M 100 70 A 25 25 0 1 0 100 120 A 25 25 0 1 0 100 70 Z"/></svg>'
)


def _order_at(design: dict, x: float, y: float) -> int | None:
    design = listed(design)
    v = np.asarray(design["complex"]["vertices"])
    for r in design["rosettes"]:
        if np.hypot(*(v[r["vertex"]] - [x, y])) < 1e-9:
            return r["order"]
    return None


def test_an_svg_region_with_a_centrepiece(tmp_path):
    svg = tmp_path / "arch.svg"
    svg.write_text(ARCH)
    out = tmp_path / "arch.json"
    assert (
        run(
            "export",
            "--complex",
            "region",
            "--region",
            svg,
            "--points",
            700,
            "--centre",
            "100,160:16",
            "-o",
            out,
        )
        == 0
    )
    d = json.loads(out.read_text())
    assert d["params"]["boundary"] == "shape"  # the default for regions
    assert _order_at(d, 100, -160) == 16  # the SVG's y points down; the design stands upright
    # the file loads back to the same design
    again = tmp_path / "again.json"
    assert run("export", "--complex", out, "-o", again) == 0
    assert json.loads(again.read_text())["segments"] == d["segments"]


def test_a_json_region_renders_with_density_and_formula_boundary(tmp_path):
    from PIL import Image

    reg = tmp_path / "sq.json"
    reg.write_text(json.dumps({"region": [[[0, 0], [4, 0], [4, 2], [0, 2]]]}))
    img = tmp_path / "d.png"
    grey = np.zeros((8, 16), np.uint8)
    grey[:, 8:] = 255
    Image.fromarray(grey).save(img)
    out = tmp_path / "sq.svg"
    assert (
        run(
            "render",
            "--complex",
            "region",
            "--region",
            reg,
            "--points",
            400,
            "--density",
            img,
            "--grade",
            2,
            "--boundary",
            "formula",
            "-o",
            out,
        )
        == 0
    )
    assert out.read_text().rstrip().endswith("</svg>")


def test_a_points_file(tmp_path):
    pts = np.random.default_rng(2).random((400, 2)) * 5
    f = tmp_path / "p.csv"
    f.write_text("x,y\n" + "\n".join(f"{x:.9f},{y:.9f}" for x, y in pts))
    out = tmp_path / "p.json"
    assert (
        run(
            "export", "--complex", "points", "--points-file", f, "--centre", "2.5,2.5:11", "-o", out
        )
        == 0
    )
    d = json.loads(out.read_text())
    assert d["params"]["boundary"] == "shape" and _order_at(d, 2.5, 2.5) == 11


def test_delaunay_with_a_centrepiece_and_gadgets(tmp_path):
    out = tmp_path / "d.json"
    assert (
        run("export", "--points", 600, "--centre", "0.5,0.5:13", "--gadgets", "0.1,0.1", "-o", out)
        == 0
    )
    d = listed(json.loads(out.read_text()))
    assert _order_at(d, 0.5, 0.5) == 13
    # a centrepiece keeps the design in the drawing's coordinates: its rosette is within one
    # spacing of the point asked for (blue noise at 600 points: spacing about sqrt(0.5/600))
    (r,) = [
        r
        for r in d["rosettes"]
        if r["order"] == 13
        and np.hypot(*(np.asarray(d["complex"]["vertices"][r["vertex"]]) - 0.5)) < 1e-9
    ]
    assert np.hypot(r["center"][0] - 0.5, r["center"][1] - 0.5) < np.sqrt(0.5 / 600)
    assert d["params"]["boundary"] == "shape"
    assert len(d["complex"]["gadgets"]["square"]) > 0 and len(d["complex"]["gadgets"]["bowtie"]) > 0


def test_gadgets_on_a_lattice_and_bowtie_star_gaps(tmp_path):
    out = tmp_path / "h.json"
    assert (
        run("export", "--complex", "hex", "--grid", "10x10", "--gadgets", "0.3,0", "-o", out) == 0
    )
    assert len(json.loads(out.read_text())["complex"]["gadgets"]["square"]) > 0
    star = tmp_path / "s.json"
    assert (
        run(
            "export",
            "--complex",
            "bowtie-star",
            "--bowties",
            3,
            "--gaps",
            "1",
            "--rings",
            4,
            "-o",
            star,
        )
        == 0
    )
    d = json.loads(star.read_text())
    assert _order_at(d, 0.0, 0.0) == 3 * 3 + 2 * 3


REGION_ERRORS = [
    (
        "open.svg",
        SVG_HEAD + '<path id="w" d="M 0 0 L 100 100 L 150 20"/></svg>',
        (),
        "path 'w', subpath 0, is open",
    ),
    (
        "cross.json",
        json.dumps({"region": [[[0, 0], [2, 2], [2, 0], [0, 2]]]}),
        (),
        "ring 0 (the outer ring) crosses itself",
    ),
    ("flat.json", json.dumps({"region": [[[0, 0], [1, 0], [2, 0]]]}), (), "has zero area"),
    (
        "small.json",
        json.dumps({"region": [[[0, 0], [1, 0], [1, 1], [0, 1]]]}),
        ("--spacing", "0.5"),
        "too small for one rosette",
    ),
    (
        "out.json",
        json.dumps({"region": [[[0, 0], [4, 0], [4, 4], [0, 4]]]}),
        ("--centre", "9,9:16"),
        "the point lies outside the region",
    ),
    (
        "text.svg",
        SVG_HEAD + '<text x="10" y="10">A</text></svg>',
        (),
        "convert text to paths first",
    ),
]


@pytest.mark.parametrize(("name", "text", "extra", "message"), REGION_ERRORS)
def test_a_bad_region_is_one_line_and_nothing_is_written(
    tmp_path, capsys, name, text, extra, message
):
    reg = tmp_path / name
    reg.write_text(text)
    out = tmp_path / "x.png"
    assert run("render", "--complex", "region", "--region", reg, *extra, "-o", out) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and str(reg) in err and "\n" not in err
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--complex", "region"), "--complex region needs --region"),
        (("--complex", "points"), "--complex points needs --points-file"),
        (("--complex", "hex", "--centre", "1,1:16"), "--centre: not available for --complex hex"),
        (("--centre", "0.5,0.5:50"), "order 50 is not available"),
        (("--gadgets", "0.8,0.8"), "--gadgets 0.8,0.8: the chances"),
        (("--complex", "bowtie-star", "--gaps", "x"), "--gaps: expected G"),
        (("--boundary", "round"), "--boundary"),
    ],
)
def test_bad_options_are_one_line(tmp_path, capsys, args, message):
    out = tmp_path / "x.json"
    assert run("export", *args, "-o", out) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and "\n" not in err
    assert not out.exists()


def test_a_spacing_that_would_make_too_many_points_is_refused_at_once(tmp_path, capsys):
    reg = tmp_path / "sq.json"
    reg.write_text(json.dumps({"region": [[[0, 0], [1000, 0], [1000, 1000], [0, 1000]]]}))
    assert (
        run(
            "render",
            "--complex",
            "region",
            "--region",
            reg,
            "--spacing",
            0.01,
            "-o",
            tmp_path / "x.png",
        )
        == 2
    )
    err = capsys.readouterr().err
    assert "--spacing 0.01" in err and "over the limit" in err


def test_bench_has_a_region_section():
    from freeform.bench.region import bench_region

    (row,) = bench_region(quick=True)
    assert row["vertices"] > 250 and row["complex_s"] > 0 and row["shape_s"] > 0
    assert row["hausdorff"] < 0.03  # the star's outline is kept (the region tests' bound)
