"""What an exhibition shows: design files from a folder, or generated designs from seeds.

A playlist is an endless iterator of :class:`Item` s. A folder playlist lists ``*.json`` files
(sorted by name) afresh at the start of every cycle, so files can be added or removed while an
exhibition runs; a seed playlist walks a list of seeds, or counts up from one forever. Items only
*describe* designs; building them (and skipping the ones that fail) is the viewer's job.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from dataclasses import dataclass, replace
from pathlib import Path

from freeform.engine.errors import ParameterError
from freeform.sources import Source


@dataclass(frozen=True)
class Item:
    """One design to show: a source; ``file_params`` when a file's stored τ/θ/layers apply."""

    source: Source
    file_params: bool
    position: int  # 0, 1, 2, … over the whole run

    def describe(self) -> str:
        return self.source.describe()


def parse_seeds(text: str) -> list[int] | None:
    """``"A:B"`` (A to B inclusive), ``"3,5,8"``, or ``"A:"`` (from A forever → None).

    >>> parse_seeds("2:4"), parse_seeds("7,1"), parse_seeds("5:")
    ([2, 3, 4], [7, 1], None)
    """
    try:
        if ":" in text:
            a, b = text.split(":", 1)
            if not b.strip():
                int(a)
                return None
            lo, hi = int(a), int(b)
            if hi < lo:
                raise ValueError
            return list(range(lo, hi + 1))
        seeds = [int(s) for s in text.split(",") if s.strip()]
        if not seeds:
            raise ValueError
        return seeds
    except ValueError:
        raise ParameterError(
            f"--seeds: expected A:B, A: (from A on) or a list such as 3,5,8 (got {text!r})"
        ) from None


def folder_files(folder: Path) -> list[Path]:
    """The design files of a playlist folder, sorted by name."""
    return sorted(p for p in folder.iterdir() if p.suffix.lower() == ".json" and p.is_file())


def from_folder(folder: str | Path, base: Source) -> Iterator[Item]:
    """Every ``*.json`` of ``folder`` in name order, then again, forever.

    The folder is checked at once (not a folder, or no design file: ``ParameterError``). A later
    cycle that finds no file ends the playlist (the caller reports it).
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ParameterError(f"--playlist: {folder} is not a folder")
    if not folder_files(folder):
        raise ParameterError(f"--playlist: {folder} holds no .json design files")
    return _cycle_folder(folder, base)


def _cycle_folder(folder: Path, base: Source) -> Iterator[Item]:
    position = itertools.count()
    while True:
        files = folder_files(folder) if folder.is_dir() else []
        if not files:
            return
        for f in files:
            yield Item(replace(base, complex=str(f)), True, next(position))


def from_seeds(base: Source, seeds: list[int] | None) -> Iterator[Item]:
    """``base`` with each seed in turn (cycling a list), or counting up from ``base.seed``."""
    it = itertools.cycle(seeds) if seeds else itertools.count(base.seed)
    for position, seed in enumerate(it):
        yield Item(replace(base, seed=int(seed)), False, position)
