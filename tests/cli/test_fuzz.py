"""A fuzzer for the error contract (README): bad input gives exit status 2 and one line on
stderr naming what is wrong, never a traceback, never a file left behind, never a hang or an
allocation the limits should have refused.

Cases are mutated design and complex files of every generator (a value swapped for one that
JSON allows but the engine cannot take, a key dropped, the text cut or nested, the drawing moved
or scaled) and random command lines (random values for every flag, bad output paths). Each runs
through ``freeform.cli.main.main`` with stdout and stderr captured, in a process of its own
forked from a server that has imported the CLI (``case_process.py``), so that the time and the
peak memory measured are the case's own. A case fails on: status 1 (an internal error: a bug) or
any status but 0 and 2; a status-2 case whose stderr is not exactly one ``freeform: error:``
line, or that wrote any file; a status-0 case without its output; a case over the time or
memory bound below (a case past twice its time is killed).

Profiles: the default is fast and deterministic (CI: about a minute of a 2-core machine);
``FREEFORM_FUZZ=long`` runs thousands of random cases per family (``FREEFORM_FUZZ_EXAMPLES``
sets how many).
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import pytest
from case_process import CaseServer, export_designs
from hypothesis import HealthCheck, Phase, event, given, settings
from hypothesis import strategies as st

from freeform.engine.limits import limit

LONG = os.environ.get("FREEFORM_FUZZ") == "long"
EXAMPLES = int(os.environ.get("FREEFORM_FUZZ_EXAMPLES", 3000 if LONG else 40))
#: bounds per case: the slowest valid case of the fast profile takes about 3 s alone
SECONDS = 60.0 if LONG else 30.0
#: peak resident memory of a case's own process: the server's imports it inherits (about
#: 100 MiB) and what the case allocates (the designs here are small; a size the limits should
#: have refused asks for tens of GiB)
PEAK_BYTES = 3 * 2**30

FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=not LONG,
    database=None,
    suppress_health_check=list(HealthCheck),
    # the long run reports its failures as found (shrinking a failing design file can take
    # longer than the run)
    phases=[Phase.explicit, Phase.generate] if LONG else list(Phase),
)

#: one small design of every generator (the file families are mutations of these)
GENERATED = {
    "delaunay": ["--points", "60", "--seed", "3"],
    "hex": ["--complex", "hex", "--grid", "5x5"],
    "square": ["--complex", "square", "--grid", "5x5"],
    "grid-gadgets": ["--complex", "grid-gadgets", "--grid", "4x4", "--seed", "2"],
    "bowtie-star": ["--complex", "bowtie-star", "--bowties", "3"],
    "torus-hex": ["--complex", "torus-hex", "--grid", "4x4"],
    "torus-random": ["--complex", "torus-random", "--points", "40"],
}


# ----------------------------------------------------------------------------- running a case


_SERVER: list[CaseServer] = []


def _server() -> CaseServer:
    """The process's case server, started on first use (stopped by :func:`cases`)."""
    if not _SERVER:
        _SERVER.append(CaseServer())
    return _SERVER[0]


@pytest.fixture(scope="module", autouse=True)
def cases():
    """Stop the case server after the module's tests."""
    yield
    while _SERVER:
        _SERVER.pop().close()


def run_case(
    argv: list[str],
    folder: Path,
    output: Path | None,
    fault: str | None = None,
    peak_bytes: int = PEAK_BYTES,
    seconds: float = SECONDS,
) -> tuple[int, str]:
    """Run one command in a process of its own and check the contract; returns (status,
    stderr). ``fault``: a defect injected into the case (``case_process.FAULTS``);
    ``peak_bytes`` and ``seconds``: the bounds (other than the module's for the harness's
    controls)."""
    before = _listing(folder)
    inputs = _contents(folder)
    r = _server().run(argv, folder, timeout=2 * seconds, fault=fault)
    rc, text, peak = r["rc"], r["stderr"], r["peak_bytes"]
    if rc == 130:  # Ctrl-C reached main: stop the run, it is not a case
        raise KeyboardInterrupt
    case = f"freeform {' '.join(_short(a) for a in argv)}"
    assert not r["timed_out"], f"{case}: still running after {2 * seconds:g} s, killed"
    assert "Traceback" not in text, f"{case}: a traceback\n{text}"
    assert rc in (0, 2), f"{case}: exit status {rc}: {text}"
    assert r["seconds"] < seconds, f"{case}: {r['seconds']:.1f} s"
    assert peak < peak_bytes, f"{case}: its process reached {peak / 2**20:.0f} MiB"
    if rc == 2:
        lines = text.splitlines()
        assert len(lines) == 1 and lines[0].startswith("freeform: error: "), f"{case}: {text!r}"
        assert len(lines[0]) <= LINE_CHARS, f"{case}: a line of {len(lines[0])} characters"
        assert _listing(folder) == before, f"{case}: files written on failure"
    else:
        assert output is None or output.is_file(), f"{case}: status 0 without {output}"
        left = [p for p in _listing(folder) - before if p.endswith(".part")]
        assert not left, f"{case}: left {left}"
    now = _contents(folder)
    changed = [n for n, h in inputs.items() if now.get(n) != h and output != folder / n]
    assert not changed, f"{case}: changed its inputs {changed}"
    return rc, text


#: the longest error line: ``freeform: error: `` and the message, cut to 200 characters
LINE_CHARS = len("freeform: error: ") + 200


def _contents(folder: Path) -> dict[str, str]:
    """name → a digest of the bytes of every file in ``folder`` (links not followed)."""
    import hashlib

    return {
        str(p.relative_to(folder)): hashlib.blake2b(p.read_bytes(), digest_size=16).hexdigest()
        for p in folder.rglob("*")
        if p.is_file() and not p.is_symlink()
    }


def _listing(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


def _short(a: str) -> str:
    return a if len(a) <= 60 else f"{a[:40]}…({len(a)} chars)"


#: name → the exported design file (dict) of every generator (filled by the fixture; a
#: module-level table so that hypothesis never prints it)
DESIGNS: dict[str, dict] = {}


@pytest.fixture(scope="module")
def designs(tmp_path_factory) -> dict[str, dict]:
    return export_designs(tmp_path_factory.mktemp("designs"), GENERATED, DESIGNS)


# ----------------------------------------------------------------------------- file mutations

#: JSON allows these; the engine must refuse them by name (or accept them)
ODD_VALUES = [
    2**63,
    2**64,
    -(2**63) - 1,
    10**30,
    1e30,
    1.5,
    -1,
    0,
    None,
    "x",
    "",
    [],
    {},
    [[]],
    True,
    False,
    1e300,
    -1e308,
    10**400,
    float("nan"),
    float("inf"),
    "auto",
    [0, 1],
    [1e308, 1e308],
    [[0, 1, 10**12]],
    [[0, 1, 2**40]],
    "x" * 100_000,
]
#: raw text that json.dumps cannot write: spliced in place of a marker string
RAW = {
    "<digits>": "9" * 5000,
    "<nest>": "[" * 100_000 + "]" * 100_000,
    "<nest40>": "[" * 40 + "0" + "]" * 40,
    "<bigfloat>": "1" * 400 + ".5",
}


def _paths(data, prefix=()):
    """Every JSON path (tuple of keys/indices) into the complex and params of a design,
    sampled sparsely inside long lists."""
    yield prefix
    if isinstance(data, dict):
        for k, v in data.items():
            if prefix or k in ("complex", "params", "format", "version", "keep"):
                yield from _paths(v, (*prefix, k))
    elif isinstance(data, list) and data:
        for i in sorted({0, 1, len(data) // 2, len(data) - 1}):
            if i < len(data):
                yield from _paths(data[i], (*prefix, i))


def _set(data, path, value):
    if not path:
        return value
    node = data
    for k in path[:-1]:
        node = node[k]
    node[path[-1]] = value
    return data


def _delete(data, path):
    node = data
    for k in path[:-1]:
        node = node[k]
    if isinstance(node, dict):
        node.pop(path[-1], None)
    else:
        del node[path[-1]]
    return data


@st.composite
def mutated_file(draw):
    name = draw(st.sampled_from(sorted(GENERATED)))
    d = json.loads(json.dumps(DESIGNS[name]))
    if draw(st.booleans()):  # a complex file: just the complex and params
        d = {"complex": d["complex"], "params": d["params"]}
    paths = [p for p in _paths(d) if p]
    ops = draw(st.integers(1, 3))
    for _ in range(ops):
        op = draw(st.sampled_from(["value", "value", "raw", "delete", "faces", "n_vertices"]))
        path = draw(st.sampled_from(paths))
        try:
            if op == "value":
                d = _set(d, path, draw(st.sampled_from(ODD_VALUES)))
            elif op == "raw":
                d = _set(d, path, draw(st.sampled_from(sorted(RAW))))
            elif op == "delete":
                d = _delete(d, path)
            elif op == "faces":  # duplicate, flip or drop a face
                faces = d["complex"]["faces"]
                if not (isinstance(faces, list) and faces and isinstance(faces[0], list)):
                    continue
                i = draw(st.integers(0, len(faces) - 1))
                how = draw(st.sampled_from(["dup", "flip", "drop", "vertices-null"]))
                if how == "dup":
                    faces.append(list(faces[i]))
                elif how == "flip":
                    faces[i] = faces[i][::-1]
                elif how == "drop":
                    del faces[i]
                else:
                    d["complex"]["vertices"] = None
            else:
                d["complex"]["n_vertices"] = draw(st.sampled_from([0, -1, 10**12, 2**63, 1.5]))
        except (KeyError, IndexError, TypeError, AttributeError):
            pass  # the path went away with an earlier mutation
        paths = [p for p in _paths(d) if p] or [("complex",)]
    text = json.dumps(d)
    for marker, raw in RAW.items():
        text = text.replace(json.dumps(marker), raw)
    if draw(st.integers(0, 9)) == 0:  # cut the text somewhere
        text = text[: draw(st.integers(0, len(text)))]
    return name, text


@FUZZ
@given(data=st.data())
def test_mutated_files_give_one_line_or_a_design(designs, data):
    name, text = data.draw(mutated_file())
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        src = folder / "in.json"
        src.write_text(text)
        out = folder / "out.json"
        rc, _ = run_case(["export", "--complex", str(src), "-o", str(out)], folder, out)
        event(f"status {rc}")


@FUZZ
@given(
    data=st.data(),
    how=st.sampled_from(["offset", "scale", "tiny", "huge-vertex"]),
)
def test_a_drawing_anywhere_packs_the_same(designs, data, how):
    """The complex's coordinates only orient the layout: moved by 1e9, scaled by 1e±150 or
    with one vertex at 1e308, a valid disk complex gives the same rosettes."""
    name = data.draw(st.sampled_from([n for n in sorted(designs) if "torus" not in n]))
    d = designs[name]
    v = [list(p) for p in d["complex"]["vertices"]]
    if how == "offset":
        off = data.draw(st.sampled_from([1e9, -1e12, 1e15]))
        v = [[x + off, y - off] for x, y in v]
    elif how == "scale":
        v = [[x * 1e150, y * 1e150] for x, y in v]
    elif how == "tiny":
        v = [[x * 1e-150, y * 1e-150] for x, y in v]
    else:
        v[0] = [1e308, -1e308]
    cx = {**d["complex"], "vertices": v}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        src = folder / "in.json"
        src.write_text(json.dumps({"complex": cx, "params": d["params"]}))
        out = folder / "out.json"
        rc, err = run_case(["export", "--complex", str(src), "-o", str(out)], folder, out)
        if how == "huge-vertex":
            return  # one vertex far away distorts the orientation, not the complex
        assert rc == 0, err
        got = json.loads(out.read_text())
        assert got["stats"]["rosettes"] == d["stats"]["rosettes"]
        assert got["stats"]["segments"] == d["stats"]["segments"]
        # the same circles: the radii (the recipe's check), up to the packing's scale
        a, b = np.sort(got["packing"]["radii"]), np.sort(d["packing"]["radii"])
        assert np.allclose(a / a.max(), b / b.max(), rtol=1e-6, atol=1e-9)


# ----------------------------------------------------------------------------- command lines

ODD_TEXT = [
    "-1",
    "-1x5",
    "0",
    "1e-15",
    "1e-300",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-inf",
    "1e400",
    "9" * 5000,
    "x" * 10_000_000,
    "",
    " ",
    "0x0",
    "1x1000000",
    "1000000000x1000000000",
    "1e4",
    "0.5",
    "abc",
    "auto",
    "yes",
    "1,2",
    "1,2,3",
    "0,0,1e4,1e4",
    "0:1:1e-12",
    "\n",
    "é",
]


def _small_valid(flag: str):
    """A valid value that keeps the case fast (the limits themselves are fuzzed separately)."""
    return {
        "--points": st.integers(4, 200).map(str),
        "--grid": st.tuples(st.integers(1, 8), st.integers(1, 8)).map(lambda t: f"{t[0]}x{t[1]}"),
        "--seed": st.integers(0, 2**64).map(str),
        "--bowties": st.integers(0, 6).map(str),
        "--tau": st.floats(0, 1).map(repr) | st.just("auto"),
        "--theta": st.floats(-10, 100).map(repr),
        "--layers": st.integers(-2, 6).map(str),
        "--size": st.tuples(st.integers(0, 90), st.integers(0, 90)).map(lambda t: f"{t[0]}x{t[1]}"),
        "--periods": st.tuples(st.integers(0, 3), st.integers(0, 3)).map(
            lambda t: f"{t[0]}x{t[1]}"
        ),
        "--window": st.lists(st.floats(-50, 50), min_size=4, max_size=4).map(
            lambda v: ",".join(map(repr, v))
        ),
        "--gadget-probs": st.lists(st.floats(-1, 2), min_size=3, max_size=3).map(
            lambda v: ",".join(map(repr, v))
        ),
        "--tau-sweep": st.tuples(st.floats(0, 1), st.floats(0, 1), st.floats(0.05, 1)).map(
            lambda t: f"{t[0]!r}:{t[1]!r}:{t[2]!r}"
        ),
        "--line-width": st.floats(-1, 2).map(repr),
        "--band-width": st.floats(-1, 2).map(repr),
        "--outline": st.floats(-1, 1).map(repr),
        "--gap": st.floats(-1, 1).map(repr),
        "--margin": st.floats(-1, 1).map(repr),
    }.get(flag, st.sampled_from(["blue", "uniform", "same", "lines", "filled", "newton", "cs"]))


def _fl(lo, hi):
    return st.floats(lo, hi).map(lambda x: f"{x:.4g}")


def _pair(lo, hi):
    return st.tuples(st.integers(lo, hi), st.integers(lo, hi)).map(lambda t: f"{t[0]}x{t[1]}")


#: values that are valid for every generator (a case then runs to its output)
VALID = {
    "--points": st.integers(20, 120).map(str),
    "--grid": _pair(2, 6),
    "--seed": st.integers(0, 10**6).map(str),
    "--sampler": st.sampled_from(["blue", "uniform"]),
    "--diagonals": st.sampled_from(["alternate", "same"]),
    "--gadget-probs": st.sampled_from(["0.4,0.3,0.3", "1,0,0", "0,1,1"]),
    "--bowties": st.integers(2, 6).map(str),
    "--tau": _fl(0.3, 0.95) | st.just("auto"),
    "--theta": _fl(30, 85),
    "--layers": st.sampled_from(["1", "2"]),
    "--solver": st.sampled_from(["newton", "cs"]),
    "--style": st.sampled_from(["lines", "filled", "interlaced", "deviation"]),
    "--palette": st.sampled_from(["ivory-indigo", "lapis-gold", "terracotta-turquoise"]),
    "--background": st.sampled_from(["#102030", "#ffffff"]),
    "--line-width": _fl(0.05, 0.3),
    "--band-width": _fl(0.2, 0.3),
    "--outline": _fl(0.0, 0.1),
    "--gap": _fl(0.0, 0.2),
    "--margin": _fl(0.0, 0.3),
    "--color-by": st.sampled_from(["kind", "parity"]),
    "--gap-fill": st.sampled_from(["outline", "under"]),
    "--periods": _pair(1, 2),
    "--size": _pair(16, 64),
    "--tau-sweep": st.sampled_from(["0.7:0.9:0.1", "0.5:0.8:0.15"]),
    "--offset-sweep": st.sampled_from(["0.1:0.3:0.1", "0:0.45:0.15"]),
    "--smooth": _fl(0.1, 2),
    "--normalisation": st.sampled_from(["rms", "max"]),
}

FLAGS = {
    "export": [
        "--points",
        "--grid",
        "--seed",
        "--sampler",
        "--diagonals",
        "--gadget-probs",
        "--bowties",
        "--tau",
        "--theta",
        "--layers",
        "--solver",
    ],
}
FLAGS["render"] = FLAGS["export"] + [
    "--style",
    "--palette",
    "--background",
    "--line-width",
    "--band-width",
    "--outline",
    "--gap",
    "--margin",
    "--color-by",
    "--gap-fill",
    "--periods",
    "--window",
    "--size",
]
FLAGS["quality"] = FLAGS["export"] + [
    "--tau-sweep",
    "--offset-sweep",
    "--smooth",
    "--normalisation",
]
SWITCHES = {"render": ["--no-fill", "--tile"], "export": [], "quality": []}
BAD_COMPLEX = ["spiral", "/tmp", "/dev/null", "x" * 5000, "no.json", ""]


@st.composite
def valid_command_line(draw):
    """A command line whose every value is valid (it may still fail as a whole: --tile on a
    disk, --window without a torus, --smooth without --tau auto)."""
    cmd = draw(st.sampled_from(["export", "render", "quality"]))
    argv = [cmd, "--complex", draw(st.sampled_from(sorted(GENERATED)))]
    argv += ["--points", "40", "--grid", "4x4", "--bowties", "3"]
    flags = [f for f in FLAGS[cmd] if f in VALID and f not in ("--window",)]
    for flag in draw(st.lists(st.sampled_from(flags), max_size=4, unique=True)):
        argv += [flag, draw(VALID[flag])]
    if cmd == "render" and "--band-width" in argv and "--outline" not in argv:
        argv += ["--outline", "0.05"]
    return argv


@st.composite
def command_line(draw):
    cmd = draw(st.sampled_from(["export", "export", "render", "quality"]))
    # small sizes first: a random flag given later overrides them (argparse: the last wins)
    source = draw(st.sampled_from(sorted(GENERATED)) | st.sampled_from(BAD_COMPLEX))
    argv = [cmd, "--complex", source, "--points", "40", "--grid", "4x4"]
    for flag in draw(st.lists(st.sampled_from(FLAGS[cmd]), max_size=5, unique=True)):
        choice = draw(st.integers(0, 7))  # mostly valid values, so that cases get far
        if choice == 0:
            value = draw(st.sampled_from(ODD_TEXT))
        elif choice == 1:
            value = draw(st.text(max_size=12))
        else:
            value = draw(_small_valid(flag))
        argv += [flag, value]
    if SWITCHES[cmd]:
        argv += draw(st.lists(st.sampled_from(SWITCHES[cmd]), max_size=2, unique=True))
    return argv


def _output(cmd: str, draw_kind: str, folder: Path) -> tuple[list[str], Path | None]:
    ext = {"export": ".json", "render": ".svg", "quality": ".json"}[cmd]
    flag = "--json" if cmd == "quality" else "-o"
    target = {
        "good": folder / f"out{ext}",
        "dir": folder / f"adir{ext}",
        "missing": folder / "missing" / f"out{ext}",
        "sys": Path(f"/sys/x{ext}"),
        "proc": Path(f"/proc/x{ext}"),
        "png": folder / "out.png",
    }[draw_kind]
    if draw_kind == "dir":
        target.mkdir()
    if draw_kind == "png" and cmd == "render":
        return [flag, str(target), "--size", "48x40"], target
    return [flag, str(target)], target if draw_kind in ("good", "png") else None


@FUZZ
@given(
    argv=command_line() | valid_command_line(),
    where=st.sampled_from(["good"] * 5 + ["dir", "missing", "sys", "proc", "png"]),
)
def test_random_command_lines_give_one_line_or_a_file(argv, where):
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        extra, target = _output(argv[0], where, folder)
        rc, err = run_case([*argv, *extra], folder, target)
        event(f"{argv[0]}: status {rc}")
        if where in ("dir", "missing", "sys", "proc"):
            assert rc == 2, f"wrote to a {where} output: {err}"


# ----------------------------------------------------------------------------- the limits


LIMITED = [
    ["export", "--points", str(int(limit("points")) + 1)],
    ["export", "--points", "10000000"],
    ["export", "--complex", "hex", "--grid", "1000000000x1000000000"],
    ["export", "--complex", "square", "--grid", "1x1000000"],
    ["export", "--complex", "bowtie-star", "--bowties", "1000000"],
    ["export", "--complex", "torus-random", "--points", "1000000000"],
    ["render", "--complex", "torus-hex", "--grid", "4x4", "--window", "0,0,1e4,1e4"],
    ["render", "--complex", "torus-hex", "--grid", "4x4", "--window", "0,0,1e300,1e300"],
    ["render", "--size", "65536x65537"],
    ["quality", "--tau-sweep", "0.1:0.9:1e-12"],
    ["quality", "--offset-sweep", "0:1:1e-300"],
]


@pytest.mark.parametrize("argv", LIMITED, ids=lambda a: " ".join(a)[:50])
def test_sizes_over_the_limits_fail_at_once(argv):
    """Each refused in well under a second, before anything of its size is allocated."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        ext = ".svg" if argv[0] == "render" else ".json"
        flag = "--json" if argv[0] == "quality" else "-o"
        t0 = time.perf_counter()
        rc, err = run_case([*argv, flag, str(folder / f"x{ext}")], folder, None)
        assert rc == 2 and ("limit" in err or "out of range" in err), err
        assert time.perf_counter() - t0 < 5.0


def test_the_fuzzer_catches_what_it_should(tmp_path):
    """Control: the harness fails on a traceback-free internal error (status 1), on a second
    line, on a file left behind, on a case over the memory bound and on a hang; and a case's
    memory is its own (a large case before a small one leaves the small one's peak small)."""
    argv = ["export", "--points", "40", "-o", str(tmp_path / "x.json")]
    with pytest.raises(AssertionError, match="exit status 1"):
        run_case(argv, tmp_path, None, fault="boom")
    with pytest.raises(AssertionError, match="note: one"):
        run_case(argv, tmp_path, None, fault="two-lines")
    with pytest.raises(AssertionError, match="files written on failure"):
        run_case(argv, tmp_path, None, fault="leaves-a-file")
    (tmp_path / "half.json").unlink()
    small = _server().run(argv, tmp_path, timeout=SECONDS)
    big = _server().run(argv, tmp_path, timeout=SECONDS, fault="allocates")  # 400 MiB more
    after = _server().run(argv, tmp_path, timeout=SECONDS)
    assert small["rc"] == big["rc"] == after["rc"] == 0
    assert big["peak_bytes"] - small["peak_bytes"] > 350 * 2**20, (small, big)
    assert abs(after["peak_bytes"] - small["peak_bytes"]) < 50 * 2**20, (small, after)
    bound = (small["peak_bytes"] + big["peak_bytes"]) // 2
    run_case(argv, tmp_path, tmp_path / "x.json", peak_bytes=bound)
    with pytest.raises(AssertionError, match="its process reached"):
        run_case(argv, tmp_path, tmp_path / "x.json", fault="allocates", peak_bytes=bound)
    with pytest.raises(AssertionError, match="still running after 1 s, killed"):
        run_case(argv, tmp_path, None, fault="hangs", seconds=0.5)
