"""docs/library.md runs as written: every python block, in order, in one namespace, and each
output the text quotes ("prints `...`") is printed."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

DOC = Path(__file__).parents[2] / "docs" / "library.md"


def blocks(text: str) -> list[str]:
    """The python code blocks of a Markdown text, in order."""
    return re.findall(r"```python\n(.*?)```", text, re.S)


def quoted_outputs(text: str) -> list[str]:
    """What the text says a block prints: ``prints `X` ``."""
    return re.findall(r"prints `([^`]+)`", text)


def test_the_block_finder_finds_blocks():
    text = "a\n```python\nx = 1\n```\nprints `1`\n```sh\nls\n```\n```python\ny = 2\n```\n"
    assert blocks(text) == ["x = 1\n", "y = 2\n"]
    assert quoted_outputs(text) == ["1"]


def test_the_library_walkthrough_runs_as_written(tmp_path, monkeypatch, gl_session):
    text = DOC.read_text(encoding="utf-8")
    code = blocks(text)
    assert len(code) >= 5
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        for i, block in enumerate(code):
            exec(compile(block, f"{DOC.name} block {i + 1}", "exec"), namespace)  # noqa: S102
    printed = out.getvalue()
    for quoted in quoted_outputs(text):
        assert quoted in printed, f"docs/library.md says it prints {quoted!r}"
    for name in ("rosettes.png", "rosettes.svg", "rosettes.json"):
        assert (tmp_path / name).stat().st_size > 0


def test_the_readme_library_example_runs_and_its_repr_is_the_designs(
    tmp_path, monkeypatch, gl_session
):
    """The README's python block runs as written; the repr its comment quotes is the design's."""
    text = (DOC.parents[1] / "README.md").read_text(encoding="utf-8")
    (code,) = blocks(text)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)  # noqa: S102
    quoted = re.search(r"# (<Design: [^>]+>)", code).group(1)
    assert repr(namespace["d"]) == quoted
    assert namespace["img"].shape == (800, 800, 4)
    assert (tmp_path / "design.svg").stat().st_size > 0
