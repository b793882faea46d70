"""The package's shape: the layers of pyproject.toml's import-linter contracts, no import
circles, an engine that knows nothing about drawing, and no module imported through a string.

The import graph comes from grimp (the library under import-linter), which reads every import
statement in the source, imports inside functions included; imports under
``if TYPE_CHECKING:`` are left out (they never run). An import made from a string
(``importlib.import_module``, ``__import__``) is invisible to it, hence the last check. Each
failure lists every offender with the lines that make it, so one run shows all that is left to
fix.
"""

from __future__ import annotations

import ast
import logging
import sys
import textwrap
from pathlib import Path

import grimp
import pytest
from importlinter.cli import lint_imports as _lint_imports

import freeform

from helpers import REPO


def lint_imports(**options) -> int:
    """import-linter's entry point, leaving the process's loggers as they were: it configures
    logging with ``dictConfig``, which disables every logger that exists by then (the viewer's
    among them), so that a later test of the same worker reading the log (``caplog``) would
    see nothing."""
    manager = logging.Logger.manager
    before = {
        n: lg.disabled for n, lg in manager.loggerDict.items() if isinstance(lg, logging.Logger)
    }
    try:
        return _lint_imports(**options)
    finally:
        for name, disabled in before.items():
            logging.getLogger(name).disabled = disabled


PACKAGE = Path(freeform.__file__).parent
#: What the engine may import besides itself and the standard library (numpy + scipy;
#: pyamg for multigrid solves of large packings, numba for the linear-time
#: strand and face walks, orjson for the design file's encoding).
ENGINE_MAY_IMPORT = {"numpy", "scipy", "pyamg", "numba", "orjson"}


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    return grimp.build_graph(
        "freeform",
        include_external_packages=True,
        exclude_type_checking_imports=True,
        cache_dir=None,
    )


def ours(graph: grimp.ImportGraph) -> list[str]:
    return sorted(m for m in graph.modules if m == "freeform" or m.startswith("freeform."))


def circles(graph: grimp.ImportGraph) -> list[list[str]]:
    """The strongly connected components of freeform's import graph with more than one module
    (or a module importing itself), each sorted (Tarjan's algorithm, iterative)."""
    nodes = ours(graph)
    inside = set(nodes)
    succ = {
        m: sorted(n for n in graph.find_modules_directly_imported_by(m) if n in inside)
        for m in nodes
    }
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = []
    for root in nodes:
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = len(index)
                stack.append(v)
                on_stack.add(v)
            if i < len(succ[v]):
                work.append((v, i + 1))
                w = succ[v][i]
                if w not in index:
                    work.append((w, 0))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                if len(comp) > 1 or v in succ[v]:
                    out.append(sorted(comp))
            if work:  # back in the caller: pass the low link up
                u = work[-1][0]
                low[u] = min(low[u], low[v])
    return sorted(out)


def shortest_cycles(graph: grimp.ImportGraph, comp: list[str]) -> list[list[str]]:
    """One shortest cycle through each module of a circle, without repeats."""
    found = {}
    members = set(comp)
    for m in comp:
        best = None
        for n in graph.find_modules_directly_imported_by(m):
            if n not in members:
                continue
            chain = [m] if n == m else graph.find_shortest_chain(importer=n, imported=m)
            if chain is not None and (best is None or len(chain) < len(best) - 1):
                best = [m, *chain] if n != m else [m, m]
        if best:
            ring = best[:-1]
            k = ring.index(min(ring))  # the same cycle found from another module
            ring = ring[k:] + ring[:k]
            found[tuple(ring)] = [*ring, ring[0]]
    return sorted(found.values(), key=lambda c: (len(c), c))


def import_line(graph: grimp.ImportGraph, importer: str, imported: str) -> str:
    """'freeform/draw.py:115' for the first line where ``importer`` imports ``imported``."""
    details = graph.get_import_details(importer=importer, imported=imported)
    path = importer.replace(".", "/")
    if (PACKAGE.parent / path).is_dir():
        path += "/__init__"
    line = min((d["line_number"] for d in details), default=0)
    return f"{path}.py:{line}"


def describe_cycle(graph: grimp.ImportGraph, cycle: list[str]) -> str:
    """One line per import of the cycle, each with the line that makes it."""
    pairs = zip(cycle[:-1], cycle[1:], strict=True)
    steps = [f"{a} -> {b}  ({import_line(graph, a, b)})" for a, b in pairs]
    return "\n".join("      " + s for s in steps)


def test_no_import_circles(graph):
    """No module imports, directly or through others, a module that imports it back."""
    report = []
    for comp in circles(graph):
        report.append(f"circle of {len(comp)} modules: {', '.join(comp)}")
        for cycle in shortest_cycles(graph, comp):
            report.append("    cycle:\n" + describe_cycle(graph, cycle))
    assert not report, "import circles in freeform:\n" + "\n".join(report)


def test_the_circle_finder_finds_a_circle():
    """The harness itself, on a made-up graph: a ↔ b and c → c are circles, d → a is not."""
    g = grimp.ImportGraph()
    for m in ("freeform.a", "freeform.b", "freeform.c", "freeform.d"):
        g.add_module(m)
    for a, b in (
        ("freeform.a", "freeform.b"),
        ("freeform.b", "freeform.a"),
        ("freeform.c", "freeform.c"),
        ("freeform.d", "freeform.a"),
    ):
        g.add_import(importer=a, imported=b)
    assert circles(g) == [["freeform.a", "freeform.b"], ["freeform.c"]]
    assert shortest_cycles(g, ["freeform.a", "freeform.b"]) == [
        ["freeform.a", "freeform.b", "freeform.a"]
    ]


def test_the_engine_imports_only_itself_numpy_scipy_and_the_standard_library(graph):
    """freeform.engine never reaches render, viewer, GL or imgui (the geometry core
    knows nothing about drawing)."""
    bad = []
    for m in ours(graph):
        if not (m == "freeform.engine" or m.startswith("freeform.engine.")):
            continue
        for n in sorted(graph.find_modules_directly_imported_by(m)):
            top = n.split(".")[0]
            if n.startswith("freeform.engine.") or n == "freeform.engine":
                continue
            if top in ENGINE_MAY_IMPORT or (top in sys.stdlib_module_names and top != "freeform"):
                continue
            bad.append(f"{m} imports {n} ({import_line(graph, m, n)})")
    assert not bad, "the engine imports outside numpy, scipy and the standard library:\n" + (
        "\n".join(bad)
    )


# ----------------------------------------------------------------------------- the contracts


def test_the_import_linter_contracts_are_kept(capsys):
    """pyproject.toml's contracts: the packages in layers (cli, viewer, bench, quality, export,
    render, sources, shapes, engine), the command line's and the sources' own layers, and no GL,
    window or UI package in the engine. The report names each broken import and its line."""
    status = lint_imports(config_filename=str(REPO / "pyproject.toml"), no_cache=True, no_logo=True)
    assert status == 0, capsys.readouterr().out


def test_the_contracts_catch_an_upward_import(tmp_path, monkeypatch, capsys):
    """The harness itself: a made-up package whose bottom layer imports its top one breaks
    a layers contract of the same form."""
    pkg = tmp_path / "madeup"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "top.py").write_text("")
    (pkg / "bottom.py").write_text("from madeup import top\n")
    config = tmp_path / "contracts.toml"
    config.write_text(
        textwrap.dedent(
            """
            [tool.importlinter]
            root_package = "madeup"
            [[tool.importlinter.contracts]]
            name = "layers"
            type = "layers"
            layers = ["madeup.top", "madeup.bottom"]
            """
        )
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    assert lint_imports(config_filename=str(config), no_cache=True, no_logo=True) == 1
    assert "madeup.bottom is not allowed to import madeup.top" in capsys.readouterr().out


# ----------------------------------------------------------------------------- string imports


def string_imports(source: str) -> list[int]:
    """Lines of ``source`` that import a module named by a string: ``__import__(...)``,
    ``importlib.import_module(...)`` or a bare ``import_module(...)``."""
    lines = []
    for node in ast.walk(ast.parse(source)):
        if not isinstance(node, ast.Call):
            continue
        f = node.func
        name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""
        if name in ("__import__", "import_module"):
            lines.append(node.lineno)
    return lines


def test_no_module_is_imported_through_a_string():
    """Every import of freeform is a statement the import graph (and the contracts) can see."""
    bad = []
    for path in sorted(PACKAGE.rglob("*.py")):
        for line in string_imports(path.read_text()):
            bad.append(f"{path.relative_to(PACKAGE.parent)}:{line}")
    assert not bad, "modules imported through a string:\n" + "\n".join(bad)


def test_the_string_import_finder_finds_them():
    source = textwrap.dedent(
        """
        import importlib
        from importlib import import_module
        a = importlib.import_module("freeform.cli.view")
        b = __import__("freeform.bench.globe")
        c = import_module("freeform.x")
        import freeform.engine
        """
    )
    assert string_imports(source) == [4, 5, 6]
