"""The files the commands write, by suffix: one table each for pictures and videos, from which
the help's ``-o`` metavars, the commands' one-line descriptions and the error for another
suffix are all made, and the videos' default frame rates and encodings, which the help shows
(no numpy here: ``freeform --help`` reads it).

>>> metavar(VIDEOS), names(VIDEOS), choose(PICTURES)
('FILE.mp4|FILE.gif|FILE.webp', 'MP4, GIF, WebP', 'a .png or .svg')
"""

from __future__ import annotations

from dataclasses import dataclass, fields

from freeform.engine.errors import ParameterError

#: ``freeform render -o``: suffix → format
PICTURES = {".png": "PNG", ".svg": "SVG"}
#: the workshop's files, also ``freeform render -o`` (cli/workshop.py): suffix → format
WORKSHOP = {".pdf": "PDF", ".dxf": "DXF", ".stl": "STL", ".3mf": "3MF"}
#: everything ``freeform render -o`` writes
RENDERS = {**PICTURES, **WORKSHOP}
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


#: frames per second by format when none is asked for: a GIF or a WebP holds every frame's
#: pixels (no motion coding), so fewer frames keep a loop's file small (a 6 s 640x640 torus-hex
#: loop at its default 12x12 grid: MP4 4.5 MB at 30 fps, GIF 6.8 MB and WebP 6.0 MB at 12.5 fps;
#: at --grid 6x6, larger rosettes moving across more pixels: 7.6, 8.7 and 9.2 MB; measured)
DEFAULT_FPS = {".mp4": 30.0, ".gif": 12.5, ".webp": 12.5}


@dataclass(frozen=True)
class Encoding:
    """How each format trades size for quality.

    crf     MP4 (H.264): 0 (lossless) to 51; 20 shows no loss on line art
    quality WebP: 0 to 100; with each frame coded as its change from the last, lossy or
            lossless, whichever is smaller (90: no visible loss, measured; on line art most
            changes are coded lossless, so a lower quality saves little)
    colors  GIF: the one palette's size, 2 to 255 (one index more marks unchanged pixels);
            the designs' flat colours need few: 18, in a palette made from frames over the
            whole loop and refined by k-means (encoders), keep the flat colours within 5 of
            the frame's (in the sum of the channels) and the outlines' antialiasing
    """

    crf: int = 20
    quality: int = 90
    colors: int = 18

    def __post_init__(self) -> None:
        for name, lo, hi in (("crf", 0, 51), ("quality", 0, 100), ("colors", 2, 255)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                raise ParameterError.about(name, f" must be an integer from {lo} to {hi} (got {v})")


def default_encoding(name: str) -> int:
    """An :class:`Encoding` field's default (``crf``, ``quality``, ``colors``), for the help."""
    return next(f.default for f in fields(Encoding) if f.name == name)
