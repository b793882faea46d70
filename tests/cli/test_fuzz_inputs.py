"""The fuzzer's families for the files beside a design and the outputs that must never harm them
(README, the error contract): malicious SVGs, points files, density images, disk and sphere
files, video values, outputs named as inputs, and a process killed in the middle of a write.

Every case runs through ``freeform.cli.main.main`` in a process of its own (``case_process.py``,
as in ``test_fuzz.py``, whose checks it shares): status 0 or 2, one short line, nothing written
on failure, every file that was there before byte-identical afterwards (the inputs), no
``.part`` left, within the time and memory bounds. The SIGKILL family runs the real executable.

Profiles: the default is fast and deterministic; ``FREEFORM_FUZZ=long`` runs each family's long
count (``LONG_EXAMPLES`` below; ``FREEFORM_FUZZ_EXAMPLES`` overrides them all).
"""

from __future__ import annotations

import io
import json
import os
import signal
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from pathlib import Path

import numpy as np
import pytest
from case_process import export_designs
from hypothesis import HealthCheck, Phase, assume, event, given, settings
from hypothesis import strategies as st
from test_fuzz import LONG, run_case

from freeform.cli.main import main
from freeform.engine.limits import limit

#: cases per family: (default profile, long profile)
LONG_EXAMPLES = {
    "svg": (10, 400),
    "points": (10, 400),
    "density": (8, 300),
    "sphere-disk": (8, 300),
    "video": (6, 150),
    "same": (10, 400),
    "sigkill": (1, 12),
}


def family(name: str):
    """The hypothesis settings of a family: its count in the profile, deterministic by default
    (the SIGKILL family is never shrunk: each of its cases runs the executable twice)."""
    fast, long = LONG_EXAMPLES[name]
    n = int(os.environ.get("FREEFORM_FUZZ_EXAMPLES", long if LONG else fast))
    return settings(
        max_examples=n,
        deadline=None,
        derandomize=not LONG,
        database=None,
        suppress_health_check=list(HealthCheck),
        phases=[Phase.explicit, Phase.generate] if LONG or name == "sigkill" else list(Phase),
    )


@pytest.fixture(scope="module", autouse=True)
def cases():
    """Stop this module's case server after its tests."""
    from test_fuzz import _SERVER

    yield
    while _SERVER:
        _SERVER.pop().close()


SQUARE = '<path d="M10 10 L90 10 L90 90 L10 90 Z"/>'
SMALL = ["--points", "60"]


def _svg(body: str, root: str = 'xmlns="http://www.w3.org/2000/svg" viewBox="0 0 100 100"') -> str:
    return f"<svg {root}>{body}</svg>"


# ----------------------------------------------------------------------------- malicious SVG

#: numbers JSON cannot hold but an SVG can, and those a float cannot
ODD_NUMBERS = ["1e308", "-1e308", "1e400", "nan", "inf", "-inf", "1e-320", "9" * 400, "0", "-0"]


@st.composite
def use_bomb(draw) -> str:
    """Chains of ``<use>`` with a random fan-out (the 2.4 KB file of 10⁹ copies), with href or
    xlink:href, sometimes with a cycle."""
    depth, fan = draw(st.integers(2, 12)), draw(st.integers(2, 12))
    attr = draw(st.sampled_from(["href", "xlink:href"]))
    levels = ['<path id="a0" d="M10 10 L20 10 L20 20 Z"/>']
    for k in range(1, depth):
        target = f"a{k - 1}" if not draw(st.integers(0, 9)) == 0 else f"a{k}"  # a cycle
        levels.append(f'<g id="a{k}">' + f'<use {attr}="#{target}"/>' * fan + "</g>")
    xlink = ' xmlns:xlink="http://www.w3.org/1999/xlink"'
    root = f'xmlns="http://www.w3.org/2000/svg"{xlink} viewBox="0 0 100 100"'
    return _svg(f'<defs>{"".join(levels)}</defs><use {attr}="#a{depth - 1}"/>', root)


@st.composite
def odd_shape(draw) -> str:
    """A valid drawing with one number swapped for an odd one, or an odd element."""
    shapes = [
        SQUARE,
        '<circle cx="50" cy="50" r="40"/>',
        '<rect x="5" y="5" width="90" height="80" rx="10"/>',
        '<path d="M10 50 C 10 0 90 0 90 50 S 10 100 10 50 Z"/>',
        '<path d="M10 10 A 40 30 20 1 1 90 90 L 10 90 Z"/>',
        '<polygon points="50,5 95,95 5,95"/>',
        '<g transform="rotate(30 50 50) scale(1.5)"><ellipse cx="30" cy="30" rx="20" ry="10"/></g>',
    ]
    body = draw(st.sampled_from(shapes))
    how = draw(st.sampled_from(["number", "number", "text", "open", "cross", "pieces", "holes"]))
    if how == "number":
        digits = [i for i, c in enumerate(body) if c.isdigit() and not body[i - 1].isdigit()]
        i = draw(st.sampled_from(digits))
        j = i
        while j < len(body) and (body[j].isdigit() or body[j] == "."):
            j += 1
        body = body[:i] + draw(st.sampled_from(ODD_NUMBERS)) + body[j:]
    elif how == "text":
        body += "<text x='10' y='10'>ABC</text>"
    elif how == "open":
        body = '<path d="M10 10 L90 10 L90 90"/>'
    elif how == "cross":
        body = '<path d="M10 10 L90 90 L90 10 L10 90 Z"/>'
    elif how == "pieces":
        body = SQUARE.replace("90", "40") + '<path d="M60 60 L90 60 L90 90 Z"/>'
    else:
        n = draw(st.sampled_from([10, 3000, 30000]))
        holes = "".join(
            f"M{1 + (i % 200) * 0.45:.2f} {1 + (i // 200) * 0.45:.2f} h0.2 v0.2 h-0.2 Z"
            for i in range(n)
        )
        body = f'<path fill-rule="evenodd" d="M0 0 H100 V100 H0 Z {holes}"/>'
    return _svg(body)


@st.composite
def xml_attack(draw) -> str:
    """What the XML itself can do: entities, a DTD, deep nesting, another root, a cut."""
    return draw(
        st.sampled_from(
            [
                '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY a "aaaaaaaaaa">'
                + "".join(
                    f'<!ENTITY a{k} "{("&a;" if k == 0 else f"&a{k - 1};") * 10}">'
                    for k in range(8)
                )
                + ']><svg xmlns="http://www.w3.org/2000/svg"><text>&a7;</text></svg>',
                '<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file:///etc/passwd">]>'
                '<svg xmlns="http://www.w3.org/2000/svg"><text>&x;</text></svg>',
                "<html><body><p>not a drawing</p></body></html>",
                _svg("<g>" * 20_000 + SQUARE + "</g>" * 20_000),
                _svg(SQUARE * 60_000),
                _svg('<circle cx="50" cy="50" r="40"/>' * 8000),
                _svg(SQUARE)[: draw(st.integers(0, 60))],
                "\x00\xff\xfe" + _svg(SQUARE),
                "",
            ]
        )
    )


@family("svg")
@given(
    body=use_bomb() | odd_shape() | xml_attack(),
    how=st.sampled_from(["region", "region", "frame"]),
)
def test_malicious_svgs_give_one_line_or_a_design(body, how):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "in.svg").write_bytes(body.encode("utf-8", "surrogateescape"))
        if how == "region":
            argv = ["export", "--complex", "region", "--region", "in.svg", *SMALL, "-o", "o.json"]
            out = folder / "o.json"
        else:
            argv = ["render", *SMALL, "--finish", "frame", "--frame", "in.svg", "-o", "o.svg"]
            out = folder / "o.svg"
        rc, err = run_case(argv, folder, out)
        assert "root:" not in err  # nothing of /etc/passwd comes back
        event(f"{how}: status {rc}")


# ----------------------------------------------------------------------------- points files


@st.composite
def points_file(draw) -> tuple[str, bytes]:
    """A points file of every kind of trouble: a BOM, a header, comments, NUL, long fields,
    booleans and strings as numbers, duplicates, a line, huge or tiny scales, many rows."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.sampled_from([2, 3, 50, 200]))
    p = rng.random((n, 2)) * 10
    scale = draw(st.sampled_from([1.0, 1.0, 1e300, 1e-300, 1e100, 1e-100]))
    p = p * scale
    kind = draw(st.sampled_from(["csv", "csv", "json", "json-object"]))
    how = draw(
        st.sampled_from(
            ["plain", "bom", "header", "comment", "nul", "long", "odd", "dup", "line", "rows"]
        )
    )
    if how == "dup":
        p[-1] = p[0]
    elif how == "line":
        p[:, 1] = p[:, 0]
    if kind == "csv":
        rows = [f"{x!r},{y!r}" for x, y in p.tolist()]
        if how == "header":
            rows.insert(0, "x,y")
        elif how == "comment":
            rows.insert(draw(st.integers(0, len(rows))), "# a comment")
        elif how == "nul":
            rows[draw(st.integers(0, len(rows) - 1))] += "\x00"
        elif how == "long":
            rows.insert(draw(st.integers(0, len(rows))), "x" * draw(st.sampled_from([10, 200_000])))
        elif how == "odd":
            rows[draw(st.integers(0, len(rows) - 1))] = draw(
                st.sampled_from(
                    ["nan,1", "inf,0", "1,2,3", "true,false", "'1','2'", ",", "1e400,0"]
                )
            )
        elif how == "rows":
            rows += ["1,1"] * int(limit("text_rows"))
        text = ("\ufeff" if how == "bom" else "") + "\n".join(rows)
        return "p.csv", text.encode("utf-8")
    data = p.tolist()
    if how == "odd":
        data[draw(st.integers(0, len(data) - 1))] = draw(
            st.sampled_from([[True, 1], ["1", "2"], [None, 0], [1], [1, 2, 3], 5, {}, [[1, 2]]])
        )
    elif how == "rows":
        data += [[1.5, 2.5]] * int(limit("file_points"))
    obj = {"points": data} if kind == "json-object" else data
    if kind == "json-object" and how == "header":
        obj["colour"] = "red"
    text = ("\ufeff" if how == "bom" else "") + json.dumps(obj)
    return "p.json", text.encode("utf-8")


@family("points")
@given(f=points_file())
def test_points_files_give_one_line_or_a_design(f):
    name, raw = f
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / name).write_bytes(raw)
        argv = ["export", "--complex", "points", "--points-file", name, "-o", "o.json"]
        rc, _ = run_case(argv, folder, folder / "o.json")
        event(f"{name}: status {rc}")


def test_a_bom_keeps_the_first_point(tmp_path):
    """A CSV with a UTF-8 byte-order mark and no header row keeps all its points."""
    rng = np.random.default_rng(2)
    p = rng.random((200, 2)) * 10
    (tmp_path / "p.csv").write_text("\ufeff" + "\n".join(f"{x},{y}" for x, y in p), "utf-8")
    out = tmp_path / "o.json"
    rc, _ = run_case(
        ["export", "--complex", "points", "--points-file", "p.csv", "-o", str(out)], tmp_path, out
    )
    assert rc == 0
    assert len(json.loads(out.read_text())["complex"]["vertices"]) == 200


# ----------------------------------------------------------------------------- density images


def _forged_png(w: int, h: int, depth: int = 1, colour: int = 0) -> bytes:
    """A PNG whose header claims w × h pixels, with a few rows of data (a decompression bomb's
    header, without the bomb)."""

    def chunk(tag: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(tag + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", crc)

    rows = zlib.compress(b"\x00" * (1 + (w * depth + 7) // 8) * min(h, 4))
    head = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", rows) + chunk(b"IEND", b"")


@st.composite
def density_image(draw) -> tuple[str, bytes]:
    from PIL import Image

    how = draw(st.sampled_from(["mode", "mode", "mode", "forged", "cut", "bytes", "float"]))
    if how == "forged":
        side = draw(st.sampled_from([(65536, 65536), (2**31 - 1, 1), (13000, 13000), (4097, 4097)]))
        return "d.png", _forged_png(*side)
    g = np.tile(np.linspace(0, 1, draw(st.integers(1, 40))), (draw(st.integers(1, 30)), 1))
    if how == "float":
        a = (g * draw(st.sampled_from([1.0, 255.0, -1.0, np.nan, np.inf]))).astype(np.float32)
        buf = io.BytesIO()
        Image.fromarray(a).save(buf, "TIFF")
        return "d.tif", buf.getvalue()
    mode = draw(st.sampled_from(["1", "L", "P", "I;16", "I", "RGB", "RGBA", "LA"]))
    if mode == "I;16":
        im = Image.fromarray((g * 65535).astype(np.uint16))
    elif mode == "I":
        im = Image.fromarray((g * draw(st.sampled_from([65535, 2**31 - 1]))).astype(np.int32))
    else:
        im = Image.fromarray((g * 255).astype(np.uint8)).convert(mode)
    buf = io.BytesIO()
    im.save(buf, "PNG" if mode != "I" else "TIFF")
    raw = buf.getvalue()
    if how == "cut":
        raw = raw[: draw(st.integers(0, len(raw)))]
    elif how == "bytes":
        raw = draw(st.binary(max_size=200))
    return ("d.png" if mode != "I" else "d.tif"), raw


@family("density")
@given(img=density_image())
def test_density_images_give_one_line_or_a_design(img):
    name, raw = img
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / name).write_bytes(raw)
        (folder / "r.json").write_text(json.dumps({"region": [[[0, 0], [10, 0], [10, 8], [0, 8]]]}))
        argv = ["export", "--complex", "region", "--region", "r.json", *SMALL]
        argv += ["--density", name, "--grade", "3", "-o", "o.json"]
        rc, _ = run_case(argv, folder, folder / "o.json")
        event(f"status {rc}")


def test_every_depth_reads_the_same_grey_scale(tmp_path):
    """The same gradient as 1-bit (black and white halves), 8-bit grey, palette, RGB, RGBA,
    16-bit grey and float grey levels in [0, 1]: the same grey levels, within 8-bit rounding."""
    from PIL import Image

    from freeform.shapes.fill import read_density

    ramp = np.tile(np.linspace(0, 1, 64), (8, 1))
    images = {
        "L.png": Image.fromarray(np.rint(ramp * 255).astype(np.uint8)),
        "P.png": Image.fromarray(np.rint(ramp * 255).astype(np.uint8)).convert("P"),
        "RGB.png": Image.fromarray(np.rint(ramp * 255).astype(np.uint8)).convert("RGB"),
        "RGBA.png": Image.fromarray(np.rint(ramp * 255).astype(np.uint8)).convert("RGBA"),
        "I16.png": Image.fromarray(np.rint(ramp * 65535).astype(np.uint16)),
        "F.tif": Image.fromarray(ramp.astype(np.float32)),
    }
    for name, im in images.items():
        im.save(tmp_path / name)
        grey = read_density(tmp_path / name)
        assert grey.shape == ramp.shape, name
        assert np.abs(grey - ramp).max() <= 0.5 / 255 + 1e-7, name
    steps = (ramp >= 0.5).astype(np.uint8) * 255
    Image.fromarray(steps).convert("1").save(tmp_path / "one.png")
    assert np.array_equal(read_density(tmp_path / "one.png"), steps / 255.0)


# ----------------------------------------------------------------------------- disk and sphere

#: the designs the disk and sphere files are mutated from (filled by the fixture)
SPECIAL: dict[str, dict] = {}
SPECIAL_ARGS = {
    "sphere": ["--complex", "icosphere", "--subdivisions", "1"],
    "disk": ["--points", "60", "--geometry", "disk"],
}
#: keys of the plane (or of nothing) put into a sphere's or disk's file
ALIEN = {
    ("complex", "gadgets"): {"square": [0]},
    ("complex", "keep"): [True] * 4,
    ("complex", "region"): [[[0, 0], [1, 0], [0, 1]]],
    ("complex", "rosettes"): {"0": {"tau": 5}},
    ("complex", "torus"): True,
    ("complex", "n_vertices"): 10**12,
    ("complex", "colour"): "red",
    ("keep",): [True],
    ("rosettes",): {"3": {"tau": 0.5}},
    ("params", "geometry"): "disk",
    ("params", "solver"): "cs",
    ("params", "boundary"): "shape",
    ("geometry",): "sphere",
    ("complex", "gadgets", "a"): 1,
}


@pytest.fixture(scope="module")
def special(tmp_path_factory) -> dict[str, dict]:
    return export_designs(tmp_path_factory.mktemp("special"), SPECIAL_ARGS, SPECIAL)


@st.composite
def special_file(draw) -> str:
    name = draw(st.sampled_from(sorted(SPECIAL_ARGS)))
    d = json.loads(json.dumps(SPECIAL[name]))
    if draw(st.booleans()):
        d = {k: d[k] for k in ("complex", "params", "geometry") if k in d}
    for _ in range(draw(st.integers(1, 2))):
        how = draw(st.sampled_from(["alien", "alien", "vertex", "faces"]))
        if how == "alien":
            path, value = draw(st.sampled_from(sorted(ALIEN.items(), key=str)))
            node = d
            for k in path[:-1]:
                node = node.setdefault(k, {}) if isinstance(node, dict) else {}
            if isinstance(node, dict):
                node[path[-1]] = value
        elif how == "vertex" and d["complex"].get("vertices"):
            v = d["complex"]["vertices"]
            v[draw(st.integers(0, len(v) - 1))] = draw(
                st.sampled_from(
                    [[True, 0, 0], ["1", "0"], [1e308, 0, 0], [0, 0], [float("nan")] * 3]
                )
            )
        else:
            f = d["complex"]["faces"]
            f[draw(st.integers(0, len(f) - 1))] = draw(
                st.sampled_from([[0, 0, 1], [0, 1], [-1, 2, 3]])
            )
    return json.dumps(d)


@family("sphere-disk")
@given(data=st.data())
def test_disk_and_sphere_files_give_one_line_or_a_design(special, data):
    text = data.draw(special_file())
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "in.json").write_text(text)
        rc, _ = run_case(
            ["export", "--complex", "in.json", "-o", "o.json"], folder, folder / "o.json"
        )
        event(f"status {rc}")


def test_a_sphere_file_with_plane_keys_is_refused_by_name(special, tmp_path):
    for key, value in (("gadgets", {"square": [0]}), ("torus", True), ("keep", [True])):
        d = json.loads(json.dumps(SPECIAL["sphere"]))
        d["complex"][key] = value
        (tmp_path / "s.json").write_text(json.dumps(d))
        rc, err = run_case(["export", "--complex", "s.json", "-o", "o.json"], tmp_path, None)
        assert rc == 2 and f"complex.{key} does not apply" in err, err


# ----------------------------------------------------------------------------- video values

VIDEO_ODD = ["0", "-1", "nan", "inf", "-inf", "1e308", "1e-308", "1e9", "100000", "0.25", "x", ""]


@st.composite
def video_line(draw) -> tuple[list[str], str]:
    ext = draw(st.sampled_from([".gif", ".webp", ".mp4", ".avi"]))
    seconds = draw(st.sampled_from(["0.5", "1"]) | st.sampled_from(VIDEO_ODD))
    fps = draw(st.sampled_from(["2", "4"]) | st.sampled_from(VIDEO_ODD))
    size = draw(st.sampled_from(["16x16", "32x24", "33x24", "0x0", "100000x100000", "1x9"]))
    argv = ["video", "--points", "60", "--seconds", seconds, "--fps", fps, "--size", size]
    if draw(st.booleans()):
        argv += ["--crf", draw(st.sampled_from(["0", "51", "52", "-1", "20"]))]
    where = draw(st.sampled_from(["good", "good", "good", "dir", "missing", "proc"]))
    return argv, where + ext


@family("video")
@given(case=video_line())
def test_video_values_are_checked_first(case):
    argv, where = case
    kind, ext = where.split(".", 1)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        target = {"good": "out", "dir": "adir", "missing": "no/out", "proc": "/proc/out"}[kind]
        target += f".{ext}"
        if kind == "dir":
            (folder / target).mkdir()
        out = folder / target if kind == "good" else None
        rc, err = run_case([*argv, "-o", target], folder, out, seconds=60.0)
        if kind != "good":  # refused, and by the user's own name when the output is why
            assert rc == 2 and (target in err or "-o " not in err), err
        event(f"{ext}: status {rc}")


# ----------------------------------------------------------------------------- output = input


def _inputs(folder: Path) -> dict[str, list[str]]:
    """Every input kind, written into ``folder``: its flag and value in a command line."""
    (folder / "r.svg").write_text(_svg(SQUARE))
    (folder / "r.json").write_text(json.dumps({"region": [[[0, 0], [10, 0], [10, 8], [0, 8]]]}))
    p = np.random.default_rng(4).random((60, 2)) * 10
    (folder / "p.csv").write_text("\n".join(f"{x},{y}" for x, y in p))
    (folder / "p.json").write_text(json.dumps(p.tolist()))
    from PIL import Image

    Image.fromarray(np.tile(np.arange(0, 250, 10, dtype=np.uint8), (8, 1))).save(folder / "d.png")
    assert main(["export", "--points", "40", "-o", str(folder / "c.json")]) == 0
    return {
        "c.json": ["--complex", "c.json"],
        "r.svg": ["--complex", "region", "--region", "r.svg", *SMALL],
        "r.json": ["--complex", "region", "--region", "r.json", *SMALL],
        "p.csv": ["--complex", "points", "--points-file", "p.csv"],
        "p.json": ["--complex", "points", "--points-file", "p.json"],
        "d.png": ["--complex", "region", "--region", "r.json", "--density", "d.png", *SMALL],
        "frame": ["--finish", "frame", "--frame", "r.svg", *SMALL],
    }


#: the outputs of every command (the command, the flag, and what it needs besides)
OUTPUTS = [
    ("export", "-o", []),
    ("render", "-o", ["--size", "32x32"]),
    ("quality", "--json", ["--tau-sweep", "0.7:0.9:0.1"]),
    ("quality", "-o", ["--tau-sweep", "0.7:0.9:0.1"]),
    ("view", "--screenshot", ["--frames", "1"]),
    ("view", "--log", ["--frames", "1"]),
    ("video", "-o", ["--seconds", "1", "--fps", "2", "--size", "16x16"]),
]


@family("same")
@given(
    which=st.sampled_from(["c.json", "r.svg", "r.json", "p.csv", "p.json", "d.png", "frame"]),
    output=st.sampled_from(OUTPUTS),
    spelling=st.sampled_from(["same", "dot", "updown", "absolute", "symlink", "hardlink", "via"]),
)
def test_an_output_never_replaces_an_input(which, output, spelling):
    command, flag, extra = output
    assume(which != "frame" or command in ("render", "view", "video"))  # those take --frame
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "sub").mkdir()
        argv = _inputs(folder)[which]
        name = "r.svg" if which == "frame" else which
        target = {
            "same": name,
            "dot": f"./{name}",
            "updown": f"sub/../{name}",
            "absolute": str(folder / name),
            "symlink": "link" + Path(name).suffix,
            "hardlink": "hard" + Path(name).suffix,
            "via": name,
        }[spelling]
        if spelling == "symlink":
            os.symlink(name, folder / target)
        elif spelling == "hardlink":
            os.link(folder / name, folder / target)
        elif spelling == "via":  # the input named through a link, the output by its own name
            os.symlink(name, folder / ("in" + Path(name).suffix))
            argv = [a if a != name else "in" + Path(name).suffix for a in argv]
        rc, err = run_case([command, *argv, *extra, flag, target], folder, None)
        assert rc == 2, err
        event(f"{command} {flag}: {err.split(': ', 2)[-1][:40]}")


# ----------------------------------------------------------------------------- SIGKILL


def _freeform(args: list[str], cwd: Path, **kw) -> subprocess.Popen:
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parents[2])
    env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
    return subprocess.Popen([sys.executable, "-m", "freeform", *args], cwd=cwd, env=env, **kw)


@family("sigkill")
@given(
    what=st.sampled_from(["video", "export"]),
    delay=st.floats(0.0, 1.0),
)
def test_a_killed_write_leaves_nothing_after_the_next(what, delay):
    """SIGKILL while the output is being written (its .part file exists, plus a random delay):
    the target is untouched or whole, ffmpeg goes with its parent, and the next write of the
    same output leaves no .part behind."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        out = folder / ("big.json" if what == "export" else "loop.mp4")
        if what == "export":
            slow = ["export", "--points", "8000", "-o", out.name]
            quick = ["export", "--points", "40", "-o", out.name]
        else:
            slow = [
                "video",
                "--points",
                "200",
                "--seconds",
                "30",
                "--size",
                "320x240",
                "-o",
                out.name,
            ]
            quick = [
                "video",
                "--points",
                "60",
                "--seconds",
                "0.5",
                "--fps",
                "4",
                "--size",
                "16x16",
                "-o",
                out.name,
            ]
        p = _freeform(slow, folder, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            t0 = time.monotonic()
            while time.monotonic() - t0 < 240 and p.poll() is None:
                if [q for q in folder.iterdir() if q.name.endswith((".part", ".part.mp4"))]:
                    time.sleep(0.3 + delay)  # past check_output's own test file
                    if [q for q in folder.iterdir() if ".part" in q.name]:
                        break
                time.sleep(0.02)
            p.send_signal(signal.SIGKILL)
        finally:
            p.kill()
            p.wait()
        part = f"{out.name}.*part"  # what ffmpeg's command line names
        for _ in range(40):  # the kernel's SIGKILL, then its exit: a moment on a loaded machine
            left = subprocess.run(["pgrep", "-f", part], capture_output=True, text=True)
            if not left.stdout.strip():
                break
            time.sleep(0.25)
        assert not left.stdout.strip(), f"still running: {_processes(left.stdout)}"
        r = _freeform(quick, folder, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        _, err = r.communicate(timeout=240)
        assert r.returncode == 0, err
        names = sorted(q.name for q in folder.iterdir())
        assert names == [out.name], names
        event(what)


def _processes(pids: str) -> str:
    """The state and command line of each process id (for the message of a failure)."""
    ps = subprocess.run(
        ["ps", "-o", "pid,stat,args", "-p", ",".join(pids.split())], text=True, capture_output=True
    )
    return ps.stdout.strip()


def test_the_harness_sees_a_changed_input(tmp_path):
    """Control: a case that succeeds but rewrites a file that was there before fails."""
    (tmp_path / "in.json").write_text("{}")
    argv = ["export", "--points", "40", "-o", str(tmp_path / "x.json")]
    with pytest.raises(AssertionError, match="changed its inputs"):
        run_case(argv, tmp_path, tmp_path / "x.json", fault="changes-an-input")
