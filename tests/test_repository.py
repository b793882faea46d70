"""The repository stands alone: its code, tests and documents never point a reader at documents
they do not have (ticket numbers, the design notes and style guide the project was built from,
the folder those were shared in, the labels of the work sessions that wrote it). Comments cite
the paper's sections or files in docs/ instead.

A failure prints every offending line as ``file:line: [what] text``.
"""

from __future__ import annotations

import re
from pathlib import Path

from helpers import REPO

#: what points outside the repository, by name; written so that this file matches none of them
OUTSIDE = {
    "a ticket number": re.compile(r"\bissues?[\s#-]*\d+", re.IGNORECASE),
    "a section of the design notes": re.compile(r"\bDESIGN\s*§"),
    "the design notes": re.compile(r"\bDESIGN\.md\b"),
    "the style guide": re.compile(r"\bSTYLE\.md\b"),
    "the shared folder": re.compile(r"\.\./shared\b"),
    "a work-session label": re.compile(r"\bstop\s+\d+", re.IGNORECASE),
}
#: what is scanned: the package, the tests, the documents and examples, the build and CI files
SCANNED = ("freeform", "tests", "docs", "examples", ".ci", "README.md", "pyproject.toml")
SKIPPED_DIRS = {"__pycache__", ".pytest_cache", ".hypothesis"}


def offences(text: str) -> list[tuple[int, str, str]]:
    """(line number, what, the line) of every line of ``text`` that points outside."""
    found = []
    for number, line in enumerate(text.splitlines(), 1):
        for what, pattern in OUTSIDE.items():
            if pattern.search(line):
                found.append((number, what, line.strip()))
    return found


def scanned_files(root: Path) -> list[Path]:
    """The text files under ``SCANNED`` (a file with a NUL byte, an image say, is not text)."""
    files = []
    for name in SCANNED:
        top = root / name
        paths = [top] if top.is_file() else sorted(top.rglob("*"))
        for path in paths:
            if not path.is_file() or SKIPPED_DIRS & set(path.relative_to(root).parts):
                continue
            if b"\0" not in path.read_bytes()[:8192]:
                files.append(path)
    return files


def report(root: Path) -> list[str]:
    """``file:line: [what] text`` for every offence in the repository at ``root``."""
    out = []
    for path in scanned_files(root):
        text = path.read_text(encoding="utf-8", errors="replace")
        for number, what, line in offences(text):
            out.append(f"{path.relative_to(root)}:{number}: [{what}] {line[:160]}")
    return out


def test_nothing_points_outside_the_repository():
    found = report(REPO)
    assert not found, "references to documents outside the repository:\n" + "\n".join(found)


def test_the_scan_reads_the_code_tests_and_documents():
    names = {p.relative_to(REPO).as_posix() for p in scanned_files(REPO)}
    assert {"README.md", "pyproject.toml", "docs/development.md"} <= names
    assert "freeform/engine/tolerances.py" in names and "tests/test_repository.py" in names
    assert not any(n.endswith(".png") for n in names)  # images are not text


def test_the_scan_catches_each_kind_of_offence(tmp_path):
    """Control: a made-up repository with one offence of each kind (built from pieces, so that
    this file holds none), beside lines that only look alike."""
    bad = [
        "# see " + "issue" + " 12 for why",
        "Fixed in " + "Issue" + " #7.",
        "the " + "issue" + "-11 sources",
        "as " + "DESIGN" + " §4 says",
        "the contract in " + "DESIGN" + ".md",
        "per " + "STYLE" + ".md",
        "read " + "../" + "shared/paper",
        "measured at " + "stop" + " 8",
    ]
    good = [
        "the issue is the rounding",
        "strands stop short of the over band",
        "the paper's §4.4 (modular motifs: §3)",
        "see docs/development.md",
        "a design, a style",
    ]
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "notes.md").write_text("\n".join(good + bad) + "\n")
    (tmp_path / "README.md").write_text("\n".join(good) + "\n")
    (tmp_path / "docs" / "picture.png").write_bytes(b"\x89PNG\0" + bad[0].encode())
    found = report(tmp_path)
    whats = [re.search(r"\[(.*?)\]", line).group(1) for line in found]
    assert sorted(whats) == sorted([*OUTSIDE, "a ticket number", "a ticket number"]), found
    first = len(good) + 1
    assert found[0].startswith(f"docs/notes.md:{first}: [a ticket number] # see ")
    assert all(line.startswith("docs/notes.md:") for line in found)


def test_the_package_metadata_names_its_licence_and_authors():
    """``pip show`` tells a user what they may do with the package and who made it: the
    installed metadata carries the licence the LICENSE file grants, the authors and a summary."""
    from importlib.metadata import metadata

    meta = metadata("freeform-rosettes")
    assert meta["License-Expression"] == "MIT"
    assert "LICENSE" in (meta.get_all("License-File") or [])
    assert (REPO / "LICENSE").read_text().startswith("MIT License")
    assert meta["Author"] and meta["Summary"]
