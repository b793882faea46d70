"""The command line contract: export, render (SVG here; PNG in tests/render), errors, bench."""

import json
import subprocess
import sys

import numpy as np
import pytest

from freeform.cli import main


def run(*args):
    return main([str(a) for a in args])


def test_export_round_trip_is_byte_identical(tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert run("export", "--points", 150, "--seed", 4, "--tau", 0.75, "--theta", 70, "-o", a) == 0
    assert run("export", "--complex", a, "-o", b) == 0
    assert a.read_bytes() == b.read_bytes()
    d = json.loads(a.read_text())
    assert d["params"]["tau"] == 0.75 and d["params"]["theta_deg"] == 70


def test_design_file_has_the_contract_fields(tmp_path):
    out = tmp_path / "d.json"
    assert run("export", "--complex", "hex", "--grid", "7x6", "-o", out) == 0
    d = json.loads(out.read_text())
    assert d["format"] == "freeform-design" and d["version"] == 1
    for key in (
        "params",
        "complex",
        "packing",
        "polygons",
        "rosettes",
        "segments",
        "strands",
        "crossings",
    ):
        assert key in d
    assert {"tau", "theta_deg", "layers"} <= set(d["params"])
    c = d["complex"]
    assert c["torus"] is False and "square" in c["gadgets"] and "bowtie" in c["gadgets"]
    assert np.asarray(c["faces"]).shape[1] == 3
    n = len(d["packing"]["radii"])
    assert np.asarray(d["packing"]["centers"]).shape == (n, 2) and d["packing"]["lattice"] is None
    for poly in d["polygons"]:
        pts = np.asarray(poly["points"])
        assert poly["kind"] in ("cyclic", "pentagon", "hexagon") and pts.shape[1] == 2
        z = pts[:, 0] + 1j * pts[:, 1]
        assert (np.conj(z) * np.roll(z, -1)).imag.sum() > 0  # counter-clockwise
    assert all(len(s) == 4 for s in d["segments"])
    r = d["rosettes"][0]
    assert set(r) == {"vertex", "order", "center"}
    cr = d["crossings"][0]
    assert set(cr) == {"point", "over", "under"}
    assert d["stats"]["broken_fillers"] == 0


def test_file_params_are_used_and_the_command_line_overrides_them(tmp_path):
    src = tmp_path / "c.json"
    src.write_text(
        json.dumps({"complex": {"faces": _wheel_ring_faces()}, "params": {"tau": 0.7, "layers": 1}})
    )
    out = tmp_path / "o.json"
    assert run("export", "--complex", src, "-o", out) == 0
    assert json.loads(out.read_text())["params"]["tau"] == 0.7
    assert run("export", "--complex", src, "--tau", 0.85, "-o", out) == 0
    assert json.loads(out.read_text())["params"]["tau"] == 0.85


def _wheel_ring_faces():
    """Two rings of triangles around a centre: the centre has depth 2."""
    n = 6
    faces = [[0, 1 + i, 1 + (i + 1) % n] for i in range(n)]
    for i in range(n):
        a, b = 1 + i, 1 + (i + 1) % n
        c, d = 1 + n + i, 1 + n + (i + 1) % n
        faces += [[a, c, d], [a, d, b]]
    return faces


def test_keep_mask_from_the_complex_file(tmp_path):
    out = tmp_path / "full.json"
    assert run("export", "--complex", "hex", "--grid", "8x8", "-o", out) == 0
    d = json.loads(out.read_text())
    kept = [r["vertex"] for r in d["rosettes"]]
    keep = [False] * len(d["packing"]["radii"])
    for v in kept[: len(kept) // 2]:
        keep[v] = True
    d["complex"]["keep"] = keep
    src = tmp_path / "mask.json"
    src.write_text(json.dumps({"complex": d["complex"]}))
    assert run("export", "--complex", src, "-o", out) == 0
    got = {r["vertex"] for r in json.loads(out.read_text())["rosettes"]}
    assert got and got <= set(kept[: len(kept) // 2])


BAD_ARGS = [
    (["--tau", "1.5"], "--tau must be strictly between 0 and 1"),
    (["--tau", "abc"], "--tau: expected a number"),
    (["--theta", "95"], "--theta must be strictly between 0 and 90"),
    (["--layers", "0"], "--layers must be between 1"),
    (["--complex", "spiral"], "unknown generator 'spiral'"),
    (["--points", "2"], "--points must be at least 4"),
    (["--complex", "hex", "--grid", "3by4"], "--grid: expected WxH"),
    (["--points", "12", "--layers", "5"], "no circle is kept"),
]


@pytest.mark.parametrize("args,message", BAD_ARGS)
def test_bad_parameters_give_one_line_and_write_nothing(tmp_path, capsys, args, message):
    out = tmp_path / "x.json"
    assert run("export", *args, "-o", out) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert not out.exists() and not list(tmp_path.iterdir())


BAD_FILES = [
    ("{not json", "not valid JSON (line 1"),
    ("[1, 2]", "expected a JSON object"),
    ('{"format": "other"}', "format is 'other'"),
    ('{"version": 9, "complex": {"faces": []}}', "version 9 is not supported"),
    ('{"params": {}}', "missing field 'complex'"),
    ('{"complex": {}}', "complex.faces is missing"),
    ('{"complex": {"faces": [[0,1,2]], "keep": "all"}}', "complex.keep must be a list"),
    ('{"complex": {"faces": [[0,1,2]]}, "params": {"tua": 0.7}}', "params.tua is not a parameter"),
    ('{"complex": {"faces": [[0,1,2]], "gadgets": {"square": [[0, 1], 2]}}}', "complex.gadgets"),
]


@pytest.mark.parametrize("text,message", BAD_FILES)
def test_bad_design_files(tmp_path, capsys, text, message):
    src = tmp_path / "bad.json"
    src.write_text(text)
    out = tmp_path / "x.json"
    assert run("export", "--complex", src, "-o", out) == 2
    err = capsys.readouterr().err
    assert message in err and str(src) in err
    assert not out.exists()


def test_missing_file_and_missing_folder(tmp_path, capsys):
    assert run("export", "--complex", tmp_path / "nope.json", "-o", tmp_path / "x.json") == 2
    assert "no such file" in capsys.readouterr().err
    assert run("export", "-o", tmp_path / "no" / "x.json") == 2
    assert "does not exist" in capsys.readouterr().err


def test_render_svg_is_written_and_fits_the_design(tmp_path):
    out = tmp_path / "p.svg"
    assert run("render", "--complex", "hex", "--grid", "6x6", "-o", out) == 0
    text = out.read_text()
    assert text.startswith("<?xml") and "viewBox" in text and text.rstrip().endswith("</svg>")


def test_console_entry_point_runs(tmp_path):
    out = tmp_path / "d.json"
    r = subprocess.run(
        [sys.executable, "-m", "freeform", "export", "--points", "80", "-o", str(out)],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 0 and "rosettes" in r.stdout and out.is_file()


def test_bench_quick_json(tmp_path, capsys):
    out = tmp_path / "b.json"
    assert run("bench", "--quick", "--json", out) == 0
    d = json.loads(out.read_text())
    assert {r["solver"] for r in d["pack"]} == {"newton", "cs"}
    assert all(r["angle_error"] <= 1e-10 for r in d["pack"])
    assert all(r["ms_median"] > 0 for r in d["update"])
    assert "circle packing" in capsys.readouterr().out


def test_a_generator_name_is_not_read_as_a_file(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "hex").write_text("not a complex")
    assert run("export", "--complex", "hex", "--grid", "5x5", "-o", "d.json") == 0


def test_periodic_render_and_tile_options(tmp_path, capsys):
    out = tmp_path / "t.svg"
    assert (
        run(
            "render",
            "--complex",
            "torus-hex",
            "--grid",
            "6x4",
            "--tile",
            "--style",
            "lines",
            "-o",
            out,
        )
        == 0
    )
    assert "data-lattice" in out.read_text()
    bad = tmp_path / "p.svg"
    assert run("render", "--complex", "hex", "--tile", "-o", bad) == 2
    assert "--tile needs a periodic design" in capsys.readouterr().err and not bad.exists()
    assert run("render", "--complex", "torus-hex", "--periods", "0x2", "-o", bad) == 2
    assert "--periods must be WxH" in capsys.readouterr().err and not bad.exists()


def test_any_window_of_a_wallpaper(tmp_path, capsys):
    out = tmp_path / "w.svg"
    assert (
        run(
            "render",
            "--complex",
            "torus-random",
            "--points",
            "40",
            "--style",
            "lines",
            "--window",
            "100,-40,160,0",
            "-o",
            out,
        )
        == 0
    )
    assert 'viewBox="100 0 60 40"' in out.read_text()  # y is flipped in SVG
    for args, msg in (
        (["--complex", "hex"], "--window needs a periodic design"),
        (["--complex", "torus-hex"], "is not a rectangle"),
    ):
        bad = tmp_path / "x.svg"
        w = "0,0,1,1" if args[1] == "hex" else "3,3,1,1"
        assert run("render", *args, "--window", w, "-o", bad) == 2
        assert msg in capsys.readouterr().err and not bad.exists()
