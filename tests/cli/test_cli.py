"""The command line contract: export, render (SVG here; PNG in tests/render), errors, bench."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest

from freeform.cli.main import main

from helpers import REPO, listed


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
    out, full = tmp_path / "d.json", tmp_path / "g.json"
    assert run("export", "--complex", "hex", "--grid", "7x6", "-o", out) == 0
    assert run("export", "--complex", "hex", "--grid", "7x6", "--with-geometry", "-o", full) == 0
    recipe = json.loads(out.read_text())
    assert recipe["format"] == "freeform-design" and recipe["version"] == 2
    assert set(recipe) == {"format", "version", "params", "complex", "source", "packing", "stats"}
    assert recipe["source"]["generator"] == "hex" and recipe["source"]["options"]["grid"] == [7, 6]
    d = listed(json.loads(full.read_text()))
    assert d["packing"]["radii"] == recipe["packing"]["radii"]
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
    assert set(r) == {"vertex", "order", "center", "radius"}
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
    assert run("export", "--complex", "hex", "--grid", "8x8", "--with-geometry", "-o", out) == 0
    d = json.loads(out.read_text())
    kept = d["rosettes"]["vertex"]
    keep = [False] * len(d["packing"]["radii"])
    for v in kept[: len(kept) // 2]:
        keep[v] = True
    d["complex"]["keep"] = keep
    src = tmp_path / "mask.json"
    src.write_text(json.dumps({"complex": d["complex"]}))
    assert run("export", "--complex", src, "--with-geometry", "-o", out) == 0
    got = set(json.loads(out.read_text())["rosettes"]["vertex"])
    assert got and got <= set(kept[: len(kept) // 2])


BAD_ARGS = [
    (["--tau", "1.5"], "--tau must be strictly between 0.5 and 0.95"),
    (["--tau", "abc"], "--tau: expected a number"),
    (["--theta", "95"], "--theta must be strictly between 36 and 90"),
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
    # the large-input keys, and the globe's frame rate, with values that were measured
    for key, fields in (
        ("structure", ("rosettes", "seconds", "peak_mb")),
        ("designfile", ("points", "mb", "write_s", "read_s")),  # and with_geometry, False/True
        ("wallpaper", ("periods", "seconds", "peak_mb")),
        ("globe", ("rosettes", "fps", "update_s")),
        ("live_wallpaper", ("periods", "update_ms", "draw_ms", "pan_ms")),
    ):
        assert d[key] and all(r[f] > 0 for r in d[key] for f in fields), (key, d[key])
    assert [r["with_geometry"] for r in d["designfile"]] == [False, True]
    # the wallpaper's peak is the render's own (freeform.engine.memory), not the bench's
    assert all(r["peak_mb"] < 2000 for r in d["wallpaper"])
    out = capsys.readouterr().out
    assert "circle packing" in out and "a turning globe" in out
    assert re.search(r"^live[ :]", out, re.MULTILINE)  # the viewer's sections, passed in
    # the tables speak to the user: no tracker labels (the word "issue" and a number) in titles
    assert not re.search(r"\bissues?\b", out, re.IGNORECASE), out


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


# ----------------------------------------------------------------------------- bad input


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and err[0].startswith("freeform: error: "), err
    return err[0]


@pytest.mark.parametrize(
    "args, message",
    [
        (["--tau", "-1"], "--tau must be strictly between 0.5 and 0.95 (got -1)"),
        (["--complex", "hex", "--grid", "-1x5"], "--grid must be at least 1x1"),
        (["--seed", "-1"], "--seed must be between 0 and"),
        (["--tau", "0.3"], "--tau must be strictly between 0.5 and 0.95 (got 0.3)"),
        (["--theta", "-5"], "--theta must be strictly between 36 and 90"),
        (["--bogus", "1"], "unrecognized arguments: --bogus"),
        (["--tau"], "argument --tau: expected one argument"),
        (["--points", "1000000000"], "over the limit of 100,000 random points"),
        (["--tau", "x" * 10_000], "…(10002 chars)"),
    ],
)
def test_command_line_errors_are_one_line(tmp_path, capsys, args, message):
    assert run("export", *args, "-o", tmp_path / "x.json") == 2
    line = _one_error_line(capsys)
    assert message in line and len(line) < 200
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "params, message",
    [
        ({"tau_auto": "yes"}, "params.tau_auto: 'yes' is not one of False, True"),
        ({"tau": 1.5}, "params.tau must be strictly between 0.5 and 0.95 (got 1.5)"),
        ({"layers": 2.5}, "params.layers must be an integer"),
        ({"tau": "x" * 10**6}, "params.tau: 'xxxx"),
    ],
)
def test_file_parameters_name_the_file_and_the_field(tmp_path, capsys, params, message):
    src = tmp_path / "design.json"
    src.write_text(json.dumps({"complex": {"faces": _wheel_ring_faces()}, "params": params}))
    assert run("export", "--complex", src, "-o", tmp_path / "x.json") == 2
    line = _one_error_line(capsys)
    assert f"{src}: {message}" in line and len(line) < 300
    if "xxxx" in message:
        assert line.endswith("…(1000002 chars) is not a number")


@pytest.mark.parametrize(
    "faces_text, message",
    [
        ("[[0, 1, 9223372036854775808]]", "complex.faces[0][2]: face 0 names vertex"),
        ("[[0, 1, 1e30]]", "complex.faces[0][2]: face 0 names vertex 1e+30"),
        ("[[0, 1, 1000000000000]]", "complex.faces[0][2]"),
        ("[[0, 1, 1.5]]", "face 0 has a vertex index 1.5 that is not an integer"),
        ("[[0, 1, " + "9" * 5000 + "]]", "a number of 5000 characters"),
        ("[" * 100_000 + "]" * 100_000, "brackets nested 1000"),
    ],
)
def test_numbers_json_allows_but_the_engine_cannot_take(tmp_path, capsys, faces_text, message):
    src = tmp_path / "c.json"
    src.write_text('{"complex": {"faces": ' + faces_text + ', "vertices": null}}')
    assert run("export", "--complex", src, "-o", tmp_path / "x.json") == 2
    assert message in _one_error_line(capsys)


def test_a_huge_coordinate_is_named(tmp_path, capsys):
    src = tmp_path / "c.json"
    verts = "[[0, 0], [1, 0], [0, " + "1" * 400 + "]]"
    src.write_text('{"complex": {"faces": [[0, 1, 2]], "vertices": ' + verts + "}}")
    assert run("export", "--complex", src, "-o", tmp_path / "x.json") == 2
    assert "a number of 400 characters" in _one_error_line(capsys)


def test_vertex_count_is_checked_against_the_faces_before_allocating(tmp_path, capsys):
    src = tmp_path / "c.json"
    src.write_text(json.dumps({"complex": {"faces": _wheel_ring_faces(), "n_vertices": 10**12}}))
    assert run("export", "--complex", src, "-o", tmp_path / "x.json") == 2
    assert "faces have at most 54 vertices" in _one_error_line(capsys)


def test_no_circle_kept_names_the_keep_mask(tmp_path, capsys):
    src = tmp_path / "mask.json"
    faces = _wheel_ring_faces()
    src.write_text(json.dumps({"complex": {"faces": faces, "keep": [False] * 13}}))
    assert run("export", "--complex", src, "--layers", 1, "-o", tmp_path / "x.json") == 2
    line = _one_error_line(capsys)
    assert f"{src}: no circle is kept: complex.keep keeps none of the" in line


def test_output_to_a_directory_is_refused_before_any_work(tmp_path, capsys, monkeypatch):
    from freeform.cli import export, render

    built = []
    for command in (export, render):
        monkeypatch.setattr(command, "design_from_args", lambda a, src=None: built.append(a))
    (tmp_path / "d.json").mkdir()
    assert run("export", "-o", tmp_path / "d.json") == 2
    assert "is a directory" in _one_error_line(capsys) and built == []
    (tmp_path / "p.svg").mkdir()
    assert run("render", "-o", tmp_path / "p.svg") == 2
    assert "is a directory" in _one_error_line(capsys) and built == []


@pytest.mark.parametrize("target", ["/proc/x.json", "/sys/x.json"])
def test_unwritable_places_name_the_target_not_the_part_file(capsys, target):
    assert run("export", "--points", 40, "-o", target) == 2
    line = _one_error_line(capsys)
    assert target in line and ".part" not in line


def test_a_full_disk_is_one_line_and_leaves_nothing(tmp_path):
    """`ulimit -f` (a file-size limit: writes fail with EFBIG) in a real process."""
    out = tmp_path / "d.json"
    export = "-m freeform export --points 80 --with-geometry"  # a file over 8 KiB
    cmd = f"ulimit -f 8; exec {sys.executable} {export} -o {out}"
    r = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, timeout=120)
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert f"{out}: cannot write: File too large" in r.stderr
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("signame, status", [("SIGTERM", 143), ("SIGINT", 130)])
def test_a_signal_removes_the_part_file(tmp_path, signame, status):
    """A slow export is stopped while its .part file exists; the file goes with it."""
    import signal
    import time

    out = tmp_path / "big.json"
    code = (
        "import time, freeform.engine.io.atomic as f, freeform.cli.main as c\n"
        "def slow(path, data):\n"
        "    with f.atomic_open(path) as fh:\n"
        "        fh.write(b'{'); fh.flush(); time.sleep(60)\n"
        "f.atomic_write = slow\n"
        f"raise SystemExit(c.main(['export', '--points', '40', '-o', {str(out)!r}]))\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True)
    try:
        for _ in range(600):
            if list(tmp_path.glob("*.part")):
                break
            time.sleep(0.05)
        assert list(tmp_path.glob("*.part")), "no .part file appeared"
        p.send_signal(getattr(signal, signame))
        p.wait(timeout=30)
    finally:
        p.kill()
    assert p.returncode == status, p.stderr.read()
    assert list(tmp_path.iterdir()) == []


# ----------------------------------------------------------------------------- progress


def test_flags_come_from_the_parameter_metadata(monkeypatch, capsys):
    """A field added to Params or Look is a flag with its range and default in --help, parsed
    and range-checked, with no other change."""
    import dataclasses

    import freeform.cli.args as cli
    from freeform.cli.main import build_parser
    from freeform.engine.params import Params, _param

    @dataclasses.dataclass(frozen=True)
    class MoreParams(Params):
        wobble: float = _param(0.25, "wobble", "how much the strands wobble", 0.0, 2.0)

    Look = cli.Look

    @dataclasses.dataclass(frozen=True)
    class MoreLook(Look):
        glow: float = dataclasses.field(
            default=3.0, metadata=dict(help="glow radius", lo=1.0, hi=9.0, choices=None)
        )

    monkeypatch.setattr(cli, "Params", MoreParams)
    monkeypatch.setattr(cli, "Look", MoreLook)
    assert main(["render", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    wobble = "--wobble X how much the strands wobble, strictly between 0 and 2 (default: 0.25)"
    assert wobble in text
    assert "--glow X glow radius, between 1 and 9 (default: 3)" in text
    a = build_parser().parse_args(["render", "--wobble", "1.5", "--glow", "4"])
    p = cli.params_from_args(a, {})
    assert isinstance(p, MoreParams) and p.wobble == 1.5 and p.tau == Params().tau
    assert cli.look_from_args(a).glow == 4.0
    a = build_parser().parse_args(["render", "--wobble", "-3"])
    with pytest.raises(cli.ParameterError, match=r"--wobble must be strictly between 0 and 2"):
        cli.params_from_args(a, {})


def test_help_shows_each_default_from_the_records(capsys):
    from freeform.engine.params import Params

    assert main(["render", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    from freeform.render.style.look import Look

    for flag, value in (
        ("--tau", Params().tau),
        ("--theta", Params().theta_deg),
        ("--layers", Params().layers),
        ("--line-width", Look().line_width),
        ("--band-width", Look().band_width),
        ("--margin", Look().margin),
    ):
        after = text.split(f" {flag} ", 1)[1]
        assert f"(default: {value:g})" in after.split(" --", 1)[0], flag


def test_the_readme_limits_table_is_the_limits_module():

    from freeform.engine.limits import table_markdown

    readme = (REPO / "README.md").read_text()
    assert table_markdown() in readme


@pytest.mark.parametrize("where", ["--complex", "-o"])
def test_a_file_name_too_long_is_one_line(tmp_path, capsys, where):
    name = str(tmp_path / ("x" * 5000 + ".json"))
    args = ["--complex", name, "-o", tmp_path / "a.json"] if where == "--complex" else ["-o", name]
    assert run("export", *args) == 2
    line = _one_error_line(capsys)
    assert "File name too long" in line and len(line) < 200


def test_help_and_version_print_without_numpy_the_engine_or_gl():
    """``freeform --help`` and each command's help build their parsers from the records alone,
    so they print at once on a cold start (docs/architecture.md, layers)."""
    code = (
        "import sys\n"
        "from freeform.cli.main import main\n"
        "for argv in ([], ['render'], ['export'], ['view'], ['video'], ['quality'], ['bench']):\n"
        "    assert main([*argv, '--help']) == 0\n"
        "assert main(['--version']) == 0\n"
        "heavy = ('numpy', 'moderngl', 'freeform.engine.model', 'freeform.render.plane')\n"
        "print('loaded:', [m for m in heavy if m in sys.modules])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.splitlines()[-1] == "loaded: []"
    assert re.search(r"^freeform \d+\.\d+", out.stdout, re.M)


def test_the_help_and_the_errors_name_the_formats_of_the_tables(capsys):
    """render's and video's -o, their one-line help and the error for another suffix are all
    the format tables (export/formats.py)."""
    from freeform.export.formats import RENDERS, VIDEOS

    assert main(["--help"]) == 0
    top = " ".join(capsys.readouterr().out.split())
    assert "render a design to PNG or SVG" in top and "(MP4, GIF, WebP)" in top
    for command, table, wrong in (("render", RENDERS, "x.bmp"), ("video", VIDEOS, "x.avi")):
        assert main([command, "--help"]) == 0
        assert "-o " + "|".join(f"FILE{s}" for s in table) in capsys.readouterr().out
        assert main([command, "-o", wrong]) == 2
        err = capsys.readouterr().err
        assert all(s in err for s in table) and err.count("\n") == 1, err


def test_a_disk_design_the_hyperbolic_construction_cannot_draw_says_so(tmp_path, capsys):
    """Gadgets in the disk are drawn with the plane's construction: one warning line says so;
    a design the hyperbolic construction draws, or the explicit disk-euclidean, says nothing."""
    base = ["render", "--complex", "grid-gadgets", "--grid", "5x5", "--size", "200x200"]
    assert main([*base, "--geometry", "disk", "-o", str(tmp_path / "a.png")]) == 0
    err = capsys.readouterr().err
    assert err.count("--geometry disk: this design's gadgets are drawn with the plane's") == 1
    assert main([*base, "--geometry", "disk-euclidean", "-o", str(tmp_path / "b.png")]) == 0
    assert "plane's construction" not in capsys.readouterr().err
    hept = ["render", "--complex", "heptagonal", "--rings", "2", "--geometry", "disk"]
    assert main([*hept, "--size", "200x200", "-o", str(tmp_path / "c.png")]) == 0
    assert "plane's construction" not in capsys.readouterr().err
