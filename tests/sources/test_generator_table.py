"""The generator table (freeform/sources/generators.py): every generator makes a complex of the
kind it says, reads only the options it lists, and the command line's help, its error for an
unknown name and the README's table all list exactly the table's generators.

A new generator is one entry in the table and one small case in ``SMALL`` below.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from freeform.cli.main import main
from freeform.sources import GENERATORS, Source, load, load_sphere
from freeform.sources.generators import KINDS

from helpers import REPO

#: a small case of every generator: Source options (files are written by the fixture)
SMALL = {
    "delaunay": dict(points=60, seed=3),
    "region": dict(points=80, seed=2),
    "points": dict(seed=1),
    "hex": dict(grid=(5, 4)),
    "square": dict(grid=(5, 4)),
    "grid-gadgets": dict(grid=(5, 4), seed=2),
    "decagonal": dict(grid=(4, 3)),
    "bowtie-star": dict(bowties=3, rings=2),
    "web": dict(order=12, rings=3),
    "heptagonal": dict(rings=2),
    "regular": dict(tiling=(5, 4), rings=3),
    "torus-hex": dict(grid=(6, 4)),
    "torus-random": dict(points=60, seed=2),
    "sphere": dict(points=40, seed=1),
    "icosphere": dict(subdivisions=1),
}

#: Euler characteristic V − E + F of each kind of surface: a disk, a torus, a sphere
EULER = {"plane": 1, "disk": 1, "torus": 0, "sphere": 2}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A hexagonal region and a points file for the generators that read files."""
    d = tmp_path_factory.mktemp("sources")
    t = np.arange(6) * np.pi / 3
    region = d / "hexagon.json"
    region.write_text(json.dumps({"region": [np.stack([np.cos(t), np.sin(t)], 1).tolist()]}))
    rng = np.random.default_rng(4)
    points = d / "points.csv"
    points.write_text("\n".join(f"{x:.6f},{y:.6f}" for x, y in rng.random((70, 2))))
    return {"region": str(region), "points_file": str(points)}


def small_source(name: str, files: dict) -> Source:
    assert name in SMALL, f"give the new generator {name!r} a small case in SMALL"
    opts = dict(SMALL[name])
    if name == "region":
        opts["region"] = files["region"]
    if name == "points":
        opts["points_file"] = files["points_file"]
    return Source(complex=name, **opts)


def build(name: str, files: dict):
    src = small_source(name, files)
    if GENERATORS[name].kind == "sphere":
        return load_sphere(src)
    cx, stored = load(src)
    assert stored == {}
    return cx


def euler(faces: np.ndarray) -> int:
    """V − E + F of a triangulated surface given by its faces (F, 3)."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    return len(np.unique(faces)) - len(np.unique(edges, axis=0)) + len(faces)


def interior_degrees(faces: np.ndarray) -> np.ndarray:
    """The degrees of the vertices off the boundary (the boundary: edges of one face)."""
    edges = np.sort(faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    unique, count = np.unique(edges, axis=0, return_counts=True)
    on_boundary = np.unique(unique[count == 1])
    degree = np.bincount(unique.ravel())
    inside = np.setdiff1d(np.unique(faces), on_boundary)
    return degree[inside]


@pytest.mark.parametrize("name", list(GENERATORS))
def test_every_generator_makes_a_surface_of_its_kind(name, files):
    g = GENERATORS[name]
    assert g.kind in KINDS and g.name == name and g.doc and "\n" not in g.doc
    cx = build(name, files)
    faces = np.asarray(cx.faces)
    assert faces.ndim == 2 and faces.shape[1] == 3 and len(faces) > 0
    assert euler(faces) == EULER[g.kind], (name, euler(faces))
    if g.kind != "sphere":
        assert bool(cx.torus) == (g.kind == "torus")
    if g.kind == "disk":  # hyperbolic: more than six triangles round every interior vertex
        deg = interior_degrees(faces)
        if name == "regular":  # {5,4}: fanned centres of degree p, corners of degree 2q, and
            # the regular packing's radii it carries (hyperbolic: 2π/p + 2π/q < π)
            assert set(deg) == {5, 8} and (cx.disk_radii > 0).all()
        else:
            assert deg.min() >= 7


@pytest.mark.parametrize("name", list(GENERATORS))
def test_a_generator_reads_only_the_options_it_lists(name, files):
    """Changing an option the table does not list for a generator leaves its complex alone."""
    base = build(name, files)
    src = small_source(name, files)
    unused = {
        "points": src.points + 7,
        "seed": src.seed + 5,
        "sampler": "uniform",
        "grid": (src.grid[0] + 1, src.grid[1]),
        "diagonals": "same",
        "gadget_probs": (0.1, 0.1, 0.8),
        "bowties": src.bowties + 1,
        "subdivisions": src.subdivisions + 1,
        "rings": src.rings + 1,
        "order": src.order + 2,
    }
    opts = {k: v for k, v in unused.items() if k not in GENERATORS[name].options}
    other = Source(**{**src.__dict__, **opts})
    cx = load_sphere(other) if GENERATORS[name].kind == "sphere" else load(other)[0]
    assert np.array_equal(np.asarray(cx.faces), np.asarray(base.faces))


@pytest.mark.parametrize(
    "args,words",
    [
        (["--complex", "decagonal", "--grid", "6x5"], "rosettes (order 10)"),
        (["--complex", "web", "--order", "16", "--rings", "4"], "orders 10–16"),
    ],
)
def test_the_paper_s_decagonal_and_web_designs_render_from_the_command_line(
    args, words, tmp_path, capsys
):
    out = tmp_path / "d.svg"
    assert main(["render", *args, "-o", str(out)]) == 0
    assert words in capsys.readouterr().out
    assert out.read_text().lstrip().startswith("<?xml")


def test_the_sources_default_gadget_chances_are_the_engines():
    from freeform.engine.complex.generators import GADGET_PROBS

    assert Source().gadget_probs == GADGET_PROBS


def test_the_help_and_the_unknown_generator_error_list_every_generator(capsys):
    assert main(["export", "--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    listed = text.split("--complex NAME|FILE.json generator (", 1)[1].split(")", 1)[0]
    assert listed.split(", ") == list(GENERATORS)
    assert main(["export", "--complex", "spiral", "-o", "x.json"]) == 2
    err = capsys.readouterr().err
    names = err.split("choose one of ", 1)[1].split(", or give", 1)[0]
    assert names.split(", ") == sorted(GENERATORS) and err.count("\n") == 1


def readme_generator_rows() -> list[list[str]]:
    """The cells of the README's generator table, backticks dropped."""
    lines = (REPO / "README.md").read_text().splitlines()
    head = lines.index("| generator | kind | options | what it makes |")
    rows = []
    for line in lines[head + 2 :]:
        if not line.startswith("|"):
            break
        rows.append([c.strip().replace("`", "") for c in line.strip("|").split("|")])
    return rows


def test_the_readme_table_is_the_generator_table():
    """Name, kind, the flags of the options it reads, and the one-line doc, in table order."""

    def flag(option: str) -> str:
        return "--centre" if option == "centres" else "--" + option.replace("_", "-")

    want = [
        [g.name, g.kind, ", ".join(flag(o) for o in g.options), g.doc] for g in GENERATORS.values()
    ]
    assert readme_generator_rows() == want


def test_every_listed_option_is_a_design_flag(capsys):
    """The options in the table are flags of the design options (a misspelt one is caught)."""
    assert main(["export", "--help"]) == 0
    text = capsys.readouterr().out
    for g in GENERATORS.values():
        for o in g.options:
            flag = "--centre" if o == "centres" else "--" + o.replace("_", "-")
            assert re.search(rf"(^|\s){re.escape(flag)}[\s=]", text), (g.name, flag)
