"""The README's first lines are the two commands a new user runs; CI runs the second one."""

import re
from pathlib import Path

from helpers import REPO

ROOT = REPO


def readme_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    return re.findall(r"```sh\n(.*?)\n```", text, re.S)[:2]


def test_readme_opens_with_install_and_test_commands():
    lines = (ROOT / "README.md").read_text().splitlines()
    assert lines[0].startswith("# ")
    install, test = readme_commands()
    assert "pip install" in install and "freeform render" in install
    assert "pip install" in test and "pytest" in test
    # the first fenced block is right under the title
    assert lines[2] == "```sh" and lines[3] == install


def test_ci_runs_the_readme_test_command():
    _, test = readme_commands()
    ci = (ROOT / ".ci" / "run").read_text()
    assert test in ci.splitlines()


def test_readme_picture_exists():
    text = (ROOT / "README.md").read_text()
    pics = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert pics and all((ROOT / p).is_file() for p in pics)


def markdown_links(path: Path) -> list[str]:
    """Targets of the relative links and pictures in a markdown file (no URLs, no anchors)."""
    text = path.read_text()
    targets = re.findall(r"\]\(([^)\s]+)\)", text)
    return [t.split("#")[0] for t in targets if not re.match(r"[a-z]+:", t) and t.split("#")[0]]


def test_the_docs_link_only_to_files_in_the_repository():
    """A user has the repository alone: README and docs/ never link outside it, and every link
    resolves (tests/test_repository.py checks that no text names an outside document)."""
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    for page in pages:
        for target in markdown_links(page):
            resolved = (page.parent / target).resolve()
            assert resolved.is_relative_to(ROOT), (page.name, target)
            assert resolved.exists(), (page.name, target)
    assert "docs/formats.md" in (ROOT / "README.md").read_text()


def keys_in_backticks(text: str) -> set[str]:
    """Every `name`, and each part of every `a.b.name`, written in backticks."""
    out = set()
    for word in re.findall(r"`([A-Za-z_][A-Za-z0-9_.]*)`", text):
        out |= {word, *word.split(".")}
    return out


def test_the_formats_page_documents_every_key_the_design_file_has():
    """Every key export writes (top level, params, complex, packing, polygons, rosettes,
    strands, crossings, stats; an auto-τ design's too) and every key the reader accepts is
    named in docs/formats.md: a new key cannot go undocumented."""
    import json

    from freeform.engine.complex.generators import grid_gadgets
    from freeform.engine.design.planar import build_structure, evaluate
    from freeform.engine.io.encode import encode
    from freeform.engine.params import Params
    from freeform.sources.generators import Source

    s = build_structure(grid_gadgets((5, 4), seed=1))
    documented = keys_in_backticks((ROOT / "docs" / "formats.md").read_text())
    keys = set()
    for auto in (False, True):
        d = evaluate(s, Params(tau_auto=auto))
        data = json.loads(encode(d, with_geometry=True, source=Source().provenance()))
        keys |= set(data) | set(data["params"]) | set(data["complex"]) | set(data["packing"])
        keys |= set(data["complex"]["gadgets"]) | set(data["stats"]) | set(data["source"])
        for name in ("polygons", "rosettes", "strands", "crossings"):
            keys |= set(data[name])
    keys |= {"keep", "n_vertices", "torus", "tau_start"}  # read, written only sometimes
    missing = sorted(keys - documented)
    assert not missing, f"docs/formats.md does not name: {', '.join(missing)}"


def test_the_suite_runs_the_doctests():
    """`pytest` collects the package's docstring examples too; the package comes first, so an
    installed copy is never imported beside the source tree's."""
    import tomllib

    opts = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["pytest"]["ini_options"]
    assert "--doctest-modules" in opts["addopts"].split()
    assert opts["testpaths"][0] == "freeform" and "tests" in opts["testpaths"]


def test_the_suite_runs_on_every_core():
    """`pytest` (the README's command) spreads the tests over the machine's cores: pytest-xdist
    is in the test extra and ``-n auto`` in the suite's options."""
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())
    opts = project["tool"]["pytest"]["ini_options"]["addopts"].split()
    assert opts[opts.index("-n") + 1] == "auto"
    extra = project["project"]["optional-dependencies"]["test"]
    assert any(re.match(r"pytest-xdist\b", dep) for dep in extra)


def test_the_readme_names_the_styles_and_video_formats_of_the_tables():
    """The README's `--style a|b|...` is the style table, and its video formats the video
    format table (help and errors are made from the same tables: tests/cli/test_cli.py)."""
    from freeform.export.formats import VIDEOS, names
    from freeform.render.style.look import STYLES

    text = " ".join((ROOT / "README.md").read_text().split())
    assert re.findall(r"`--style ([a-z]+(?:\|[a-z]+)+)`", text) == ["|".join(STYLES)]
    assert f"({names(VIDEOS)})" in text
