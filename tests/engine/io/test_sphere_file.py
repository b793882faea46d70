"""The design file of a design on the sphere: written by ``freeform export``,
read back, and the invariants re-checked from the file alone (its numbers, not the engine's)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.spatial import cKDTree

from freeform.cli.main import main
from freeform.engine.complex.sphere import icosphere, sphere_to_dict
from freeform.engine.design.sphere import sphere_design
from freeform.engine.errors import DesignFileError
from freeform.engine.io.sphere import SPHERE_DIGITS, read_sphere_design
from freeform.engine.params import Params
from freeform.engine.pattern.sphere.motifs import GEODESIC_TOL, INSIDE_TOL
from freeform.engine.tolerances import TANGENCY_TOL

from helpers import REPO, listed

#: what rounding to SPHERE_DIGITS decimals may move a coordinate (half a unit in the last place)
ROUNDING = 0.5 * 10.0**-SPHERE_DIGITS


def run(*args):
    return main([str(a) for a in args])


SOURCES = {
    "sphere-120": ("--complex", "sphere", "--points", 120, "--seed", 3),
    "icosphere-2": ("--complex", "icosphere", "--subdivisions", 2, "--tau", 0.75),
}


@pytest.fixture(scope="module", params=sorted(SOURCES))
def exported(request, tmp_path_factory):
    out = tmp_path_factory.mktemp("globe") / "globe.json"
    assert run("export", *SOURCES[request.param], "--with-geometry", "-o", out) == 0
    return out, listed(json.loads(out.read_text()))


def _angle(a, b):
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), np.einsum("...i,...i", a, b))


def test_the_file_says_sphere_and_every_point_is_xyz_on_the_unit_sphere(exported):
    _, d = exported
    assert d["geometry"] == "sphere" and d["complex"]["sphere"] is True
    seg = np.asarray(d["segments"])
    assert seg.shape[1] == 6 and len(seg) == d["stats"]["segments"] > 0
    points = [seg.reshape(-1, 3)]
    points += [np.asarray(s["points"]) for s in d["strands"]]
    points += [np.asarray(p["points"]) for p in d["polygons"]]
    points += [np.asarray([c["point"] for c in d["crossings"]])]
    points += [np.asarray([r["center"] for r in d["rosettes"]])]
    for p in points:
        assert p.shape[1] == 3
        assert np.abs(np.linalg.norm(p, axis=1) - 1).max() < 4 * ROUNDING


def test_the_packing_in_the_file_is_tangent_on_the_sphere(exported):
    _, d = exported
    c = np.asarray(d["packing"]["centers"])
    r = np.asarray(d["packing"]["radii"])
    f = np.asarray(d["complex"]["faces"])
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    gap = _angle(c[e[:, 0]], c[e[:, 1]]) - r[e[:, 0]] - r[e[:, 1]]
    assert np.abs(gap).max() < TANGENCY_TOL


def test_strands_in_the_file_run_straight_through_every_polygon_edge_midpoint(exported):
    _, d = exported
    mids = []
    for poly in d["polygons"]:
        q = np.asarray(poly["points"])
        m = q + np.roll(q, -1, axis=0)
        mids.append(m / np.linalg.norm(m, axis=1)[:, None])
    tree = cKDTree(np.concatenate(mids))
    checked = 0
    for s in d["strands"]:
        p = np.asarray(s["points"])
        if s["closed"]:
            a, m, b = np.roll(p, 1, axis=0), p, np.roll(p, -1, axis=0)
        else:
            a, m, b = p[:-2], p[1:-1], p[2:]
        dist, _ = tree.query(m)
        at = dist < 1e-9  # the strand vertices that are edge midpoints
        a, m, b = a[at], m[at], b[at]
        u, v = a - m, b - m
        det = np.einsum("ij,ij->i", np.cross(a, m), b)
        turn = det / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        # rounding moves each point by ≤ √3·ROUNDING: the turn by that over segment lengths
        slack = 8 * ROUNDING / np.minimum(np.linalg.norm(u, axis=1), np.linalg.norm(v, axis=1))
        assert (np.abs(turn) < GEODESIC_TOL + slack).all()
        checked += len(m)
    assert checked > 500


def test_segments_in_the_file_lie_inside_their_polygons(exported):
    _, d = exported
    # each segment (its ends and its midpoint) is inside (or on) one of the drawn polygons near
    # it, by the great circles of their sides (polygons are counter-clockwise from outside)
    polys = [np.asarray(p["points"]) for p in d["polygons"]]
    n = max(len(q) for q in polys)
    pad = np.stack([np.concatenate([q, np.repeat(q[:1], n - len(q), 0)]) for q in polys])
    nxt = np.stack(
        [np.concatenate([np.roll(q, -1, 0), np.repeat(q[:1], n - len(q), 0)]) for q in polys]
    )
    length = np.linalg.norm(nxt - pad, axis=2)
    normal = np.cross(pad, nxt) / np.where(length > 0, length, 1)[..., None]
    cen = pad.mean(axis=1)
    tree = cKDTree(cen / np.linalg.norm(cen, axis=1)[:, None])
    ends = np.asarray(d["segments"]).reshape(-1, 2, 3)
    mid = ends.sum(axis=1)
    mid /= np.linalg.norm(mid, axis=1)[:, None]
    _, near = tree.query(mid, k=12)
    worst = np.inf
    for q in (ends[:, 0], ends[:, 1], mid):
        side = np.einsum("kgni,ki->kgn", normal[near], q)  # (K, 12 polygons, n sides)
        side = np.where(length[near] > 0, side, np.inf)
        worst = min(worst, side.min(axis=2).max(axis=1).min())
    assert worst > -INSIDE_TOL - 8 * ROUNDING / 1e-3


def test_reading_the_file_back_rebuilds_the_same_design(exported, tmp_path):
    path, d = exported
    sc, params = read_sphere_design(path)
    assert sc.n_vertices == len(d["packing"]["radii"]) == d["stats"]["rosettes"]
    assert params == d["params"] and set(params) == {"tau", "theta_deg"}
    again = sphere_design(sc, Params(**params))
    seg = np.asarray(d["segments"]).reshape(-1, 2, 3)
    assert np.abs(again.segments3 - seg).max() <= ROUNDING * 1.01
    # exporting the file gives the same design (the generator's drawing is normalised once
    # more when read: its last bits may move), and from then on the file itself, byte for byte
    b, c = tmp_path / "b.json", tmp_path / "c.json"
    assert run("export", "--complex", path, "--with-geometry", "-o", b) == 0
    assert run("export", "--complex", b, "--with-geometry", "-o", c) == 0
    assert b.read_bytes() == c.read_bytes()
    seg_b = np.asarray(json.loads(b.read_text())["segments"]).reshape(-1, 2, 3)
    assert np.abs(seg_b - seg).max() <= 2 * ROUNDING + 1e-14


def test_a_sphere_complex_file_and_an_icosphere_export(tmp_path):
    src = tmp_path / "ico.json"
    src.write_text(json.dumps({"complex": sphere_to_dict(icosphere(1))}))
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert run("export", "--complex", src, "--tau", 0.7, "--with-geometry", "-o", a) == 0
    ico = ("--complex", "icosphere", "--subdivisions", 1, "--tau", 0.7, "--with-geometry")
    assert run("export", *ico, "-o", b) == 0
    da, db = json.loads(a.read_text()), json.loads(b.read_text())
    assert da["geometry"] == db["geometry"] == "sphere"
    assert da["stats"]["rosettes"] == 42 and da["params"]["tau"] == 0.7
    assert np.abs(np.asarray(da["segments"]) - np.asarray(db["segments"])).max() <= 2 * ROUNDING


def test_plane_files_stay_plane(tmp_path):
    out = tmp_path / "p.json"
    assert run("export", "--complex", "hex", "--grid", "6x6", "--with-geometry", "-o", out) == 0
    d = json.loads(out.read_text())
    assert d.get("geometry", "plane") == "plane"
    assert np.asarray(d["segments"]).shape[1] == 4


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda d: d["complex"].pop("sphere"), "complex.sphere is not true"),
        (lambda d: d.__setitem__("geometry", "disk"), "but complex.sphere is true"),
        (lambda d: d["params"].__setitem__("layers_", 3), "params.layers_ is not a parameter"),
        (lambda d: d["params"].__setitem__("tau", 7), "params.tau"),
    ],
)
def test_a_bad_sphere_file_is_refused_in_one_line(exported, tmp_path, capsys, edit, message):
    _, d = exported
    d = json.loads(json.dumps(d))
    edit(d)
    src, out = tmp_path / "bad.json", tmp_path / "out.json"
    src.write_text(json.dumps(d))
    assert run("export", "--complex", src, "-o", out) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not out.exists()


def test_a_plane_reader_refuses_a_sphere_file_in_one_line(exported):
    from freeform.engine.io.decode import read_file

    path, _ = exported
    with pytest.raises(DesignFileError, match="a design on the sphere") as e:
        read_file(path)
    assert "\n" not in str(e.value)


def test_export_refuses_the_disk_geometry_for_a_sphere(tmp_path, capsys):
    out = tmp_path / "x.json"
    assert run("export", "--complex", "icosphere", "--geometry", "disk", "-o", out) == 2
    assert "sphere complex" in capsys.readouterr().err and not out.exists()


def test_the_formats_page_documents_every_key_of_a_sphere_file(exported):

    from test_readme import keys_in_backticks

    path, _ = exported
    d = json.loads(path.read_text())  # its columns, as written
    page = REPO / "docs" / "formats.md"
    documented = keys_in_backticks(page.read_text())
    keys = set(d) | set(d["params"]) | set(d["complex"]) | set(d["packing"]) | set(d["stats"])
    for name in ("polygons", "rosettes", "strands", "crossings"):
        keys |= set(d[name])
    assert not sorted(keys - documented)
    assert '"geometry": "sphere"' in page.read_text()


def test_fallbacks_on_the_sphere_are_warned_in_one_line(tmp_path, capsys):
    out = tmp_path / "f.json"
    args = ("--complex", "icosphere", "--subdivisions", 1, "--tau", 0.6, "--theta", 85)
    assert run("export", *args, "-o", out) == 0
    err = capsys.readouterr().err
    n = json.loads(out.read_text())["stats"]["broken_fillers"]
    assert n > 0 and err.count("\n") == 1
    assert f"freeform: warning: {n} fillers fall back at τ 0.6, θ 85°" in err
    assert "τ 0.8, θ 72° leave none" in err  # the defaults leave none (asserted in the motifs)


@pytest.mark.parametrize("flag", [("--gadgets", "0.1,0.1"), ("--centre", "0,0:12")])
def test_plane_only_flags_are_refused_for_a_sphere(tmp_path, capsys, flag):
    out = tmp_path / "x.json"
    assert run("export", "--complex", "icosphere", *flag, "-o", out) == 2
    err = capsys.readouterr().err
    assert f"{flag[0]}: not available for a sphere complex" in err and err.count("\n") == 1
