"""The gallery's folder: what it may hold, and its manifest.

The gallery writes only files of its own names into its folder: each figure's ``ID.png`` and
``ID.svg``, ``index.html``, the tuned figure's complex file and the manifest ``gallery.json``
(the figures made, with their commands and numbers, so that ``--only`` can remake some and
keep the rest). It refuses, before any work, a folder that holds anything else, and a folder
with gallery names but no manifest (someone's own ``index.html``): a new or empty folder, or
one it made before, and nothing else, so that it never overwrites a file it did not write. Every
file is written atomically (``engine.io.atomic``: a ``.part`` file renamed over the target); the
parts that a killed run left behind are the only other names allowed.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from freeform.engine.errors import OutputError, cut
from freeform.gallery.figures import FIGURES, TUNED_FILE

MANIFEST = "gallery.json"
INDEX = "index.html"
FORMAT = "freeform-gallery"


def own_names() -> set[str]:
    """Every name the gallery writes."""
    names = {MANIFEST, INDEX, TUNED_FILE}
    for f in FIGURES:
        names |= {f"{f.id}.png", f"{f.id}.svg"}
    return names


def _is_part(name: str, names: set[str]) -> bool:
    """A part file of one of ``names`` (``engine.io.atomic``: ``.NAME.XXXXXXXX.part``)."""
    m = re.fullmatch(r"\.(.+)\.[a-z0-9_]{8}\.part(\.[A-Za-z0-9]{1,8})?", name)
    return m is not None and m.group(1) in names


def check_folder(folder: Path) -> dict[str, Any]:
    """Refuse a folder the gallery may not write into (module docstring), before any work;
    return its manifest's figures by id (empty for a new or empty folder)."""
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"gallery -o {cut(str(folder))}: not a folder")
    if not folder.exists():
        if not folder.parent.is_dir():
            raise OutputError(f"gallery -o {cut(str(folder))}: its parent folder does not exist")
        return {}
    names = own_names()
    entries = sorted(p.name for p in folder.iterdir())
    if not entries:
        return {}
    foreign = [n for n in entries if n not in names and not _is_part(n, names)]
    if foreign:
        shown = ", ".join(cut(n, 40) for n in foreign[:3]) + (", ..." if len(foreign) > 3 else "")
        raise OutputError(
            f"gallery -o {cut(str(folder))}: the folder holds files the gallery did not write "
            f"({shown}); give a new or empty folder"
        )
    manifest = read_manifest(folder)
    if manifest is None:
        raise OutputError(
            f"gallery -o {cut(str(folder))}: the folder holds {cut(entries[0], 40)} but no "
            f"{MANIFEST}, so not a gallery; give a new or empty folder"
        )
    return manifest


def read_manifest(folder: Path) -> dict[str, Any] | None:
    """The figures of a gallery's manifest by id, or None where there is no readable one."""
    try:
        doc = json.loads((folder / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        return None
    figures = doc.get("figures")
    known = {f.id for f in FIGURES}
    if not isinstance(figures, list):
        return None
    return {e["id"]: e for e in figures if isinstance(e, dict) and e.get("id") in known}


def manifest_text(made: dict[str, Any], version: str) -> str:
    """The manifest: the figures made (the table's order), each with its files, commands and
    numbers."""
    order = [f.id for f in FIGURES if f.id in made]
    doc = {"format": FORMAT, "program": f"freeform {version}", "figures": [made[i] for i in order]}
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"
