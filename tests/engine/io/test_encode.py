"""The compact design file: same keys and shapes as the plain one, coordinates within the
rounding, gzip read back transparently, errors still one line."""

import gzip
import json
import re

import numpy as np
import pytest

from freeform.engine.complex.generators import delaunay, grid_gadgets
from freeform.engine.complex.torus import torus_hex
from freeform.engine.design.planar import build_design
from freeform.engine.errors import DesignFileError
from freeform.engine.io import decode
from freeform.engine.io import encode as DF
from freeform.engine.params import Params


@pytest.fixture(scope="module", params=["delaunay", "gadgets", "torus"])
def design(request):
    cx = {
        "delaunay": lambda: delaunay(300, seed=2),
        "gadgets": lambda: grid_gadgets((4, 4), seed=3),
        "torus": lambda: torus_hex((6, 6)),
    }[request.param]()
    return build_design(cx, Params(tau=0.75))


def shape_of(x):
    """The JSON's skeleton: keys, list lengths, types; numbers as 'num'."""
    if isinstance(x, dict):
        return {k: shape_of(v) for k, v in x.items()}
    if isinstance(x, list):
        return [shape_of(v) for v in x]
    if isinstance(x, bool) or x is None or isinstance(x, str):
        return x
    return "num"


def numbers(x, out):
    if isinstance(x, dict):
        for v in x.values():
            numbers(v, out)
    elif isinstance(x, list):
        for v in x:
            numbers(v, out)
    elif isinstance(x, (int, float)) and not isinstance(x, bool):
        out.append(float(x))
    return out


@pytest.mark.parametrize("geometry", [False, True], ids=["recipe", "with-geometry"])
def test_compact_file_has_the_plain_files_shape_and_values_within_rounding(design, geometry):
    plain = json.loads(json.dumps(DF.design_to_dict(design, with_geometry=geometry)))
    compact = json.loads(DF.encode(design, with_geometry=geometry))
    assert shape_of(compact) == shape_of(plain)
    digits = DF.coordinate_digits(design)
    a, b = np.array(numbers(plain, [])), np.array(numbers(compact, []))
    assert len(a) == len(b)
    # every number is the same or rounded to `digits` decimals (half a unit of the last place)
    assert np.abs(a - b).max() <= 0.5 * 10.0**-digits * (1 + 1e-6)
    # and that step is within ROUND_REL of the design's size
    c, r = design.structure.packing.centers, design.structure.packing.radii
    size = ((c + r[:, None]).max(0) - (c - r[:, None]).min(0)).max()
    assert 10.0**-digits <= DF.ROUND_REL * size


def test_rounding_makes_the_file_smaller(design):
    plain = json.dumps(DF.design_to_dict(design, with_geometry=True), separators=(",", ":"))
    assert len(DF.encode(design, with_geometry=True)) < 0.8 * len(plain)


def test_read_back_gives_the_same_complex_and_params(design, tmp_path):
    for name, gz in (("d.json", False), ("d.json.gz", True)):
        path = tmp_path / name
        path.write_bytes(DF.encode(design, gz=gz))
        cx, params = DF.read_file(path)
        src = design.structure.complex
        assert np.array_equal(cx.faces, src.faces) and cx.torus == src.torus
        assert params["tau"] == 0.75
    assert (tmp_path / "d.json.gz").read_bytes()[:2] == b"\x1f\x8b"
    assert len((tmp_path / "d.json.gz").read_bytes()) < len((tmp_path / "d.json").read_bytes())


def test_gzip_and_plain_hold_the_same_document(design):
    assert gzip.decompress(DF.encode(design, gz=True)) == DF.encode(design)


def test_dumps_is_the_text_of_encode(design):
    assert DF.dumps(design).encode() == DF.encode(design)


@pytest.mark.parametrize(
    "raw,msg",
    [
        (b"{not json", "not valid JSON (line 1"),
        (b"\x1f\x8b\x08\x00garbage", "not a readable gzip file"),
        (gzip.compress(b"[1, 2", mtime=0), "not valid JSON"),
        (b"\xff\xfe{}", "cannot read"),
    ],
    ids=["not-json", "bad-gzip", "gzip-not-json", "not-utf8"],
)
def test_bad_files_give_one_line(tmp_path, raw, msg):
    p = tmp_path / "bad.json"
    p.write_bytes(raw)
    with pytest.raises(DesignFileError, match=re.escape(msg)) as e:
        DF.read_file(p)
    assert "\n" not in str(e.value) and str(p) in str(e.value)


def test_export_writes_and_reads_gzip_transparently(tmp_path):
    from freeform.cli.main import main

    a, b, c = tmp_path / "a.json.gz", tmp_path / "b.json", tmp_path / "c.json.gz"
    assert main(["export", "--points", "120", "--seed", "3", "-o", str(a)]) == 0
    assert a.read_bytes()[:2] == b"\x1f\x8b"
    assert main(["export", "--complex", str(a), "-o", str(b)]) == 0
    assert main(["export", "--complex", str(b), "-o", str(c)]) == 0
    assert gzip.decompress(a.read_bytes()) == b.read_bytes() == gzip.decompress(c.read_bytes())


def test_reading_parses_only_the_leading_fields_but_refuses_a_truncated_file(design, tmp_path):
    raw = DF.encode(design, with_geometry=True)
    lead = decode._leading_fields(raw)
    full = json.loads(raw)
    assert lead == {k: full[k] for k in ("format", "version", "params", "complex")}
    p = tmp_path / "cut.json"
    p.write_bytes(raw[: len(raw) - 10])  # the head is intact, the file is not
    with pytest.raises(DesignFileError, match="not valid JSON"):
        DF.read_file(p)
    # another writer's key order still reads (the whole file is parsed)
    other = {"complex": full["complex"], "params": full["params"], "segments": full["segments"]}
    q = tmp_path / "other.json"
    q.write_text(json.dumps(other))
    cx, params = DF.read_file(q)
    assert np.array_equal(cx.faces, design.structure.complex.faces) and params == full["params"]
