"""The files the commands write, by suffix: one table each for pictures and videos, from which
the help's ``-o`` metavars, the commands' one-line descriptions and the error for another
suffix are all made (no numpy here: ``freeform --help`` reads it).

>>> metavar(VIDEOS), names(VIDEOS), choose(PICTURES)
('FILE.mp4|FILE.gif|FILE.webp', 'MP4, GIF, WebP', 'a .png or .svg')
"""

from __future__ import annotations

#: ``freeform render -o``: suffix → format
PICTURES = {".png": "PNG", ".svg": "SVG"}
#: ``freeform video -o``: suffix → format
VIDEOS = {".mp4": "MP4", ".gif": "GIF", ".webp": "WebP"}


def metavar(table: dict[str, str]) -> str:
    """``FILE.png|FILE.svg``: the ``-o`` metavar of a command writing the table's formats."""
    return "|".join(f"FILE{suffix}" for suffix in table)


def names(table: dict[str, str]) -> str:
    """``MP4, GIF, WebP``: the formats by name."""
    return ", ".join(table.values())


def choose(table: dict[str, str]) -> str:
    """``a .mp4, .gif or .webp``: the suffixes, for an error naming another one."""
    *head, last = table
    return f"a {', '.join(head)} or {last}" if head else f"a {last}"
