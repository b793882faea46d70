"""The one table of size limits (README, *Limits*), checked before anything is allocated.

Every input that sets a size (points, lattice cells, faces, periods, window, sweep steps, image
pixels, file size and nesting) is compared with its row here first, so that a typo such as
``--points 1000000000`` fails in a millisecond with a line naming the limit instead of running
for minutes and then failing (a vertex index of 10^12, which once asked for 931 GiB, is checked
against the faces: engine/complex/validation.py). They bound what a command or a file may ask
for; the engine's functions themselves take any size (the benchmarks pack a million circles).
A size at its limit is accepted but may take minutes (an SVG draws about 70 circles a second
on the development machine, measured under load).
"""

from __future__ import annotations

from dataclasses import dataclass

from freeform.engine.errors import LimitError


@dataclass(frozen=True)
class Limit:
    value: float
    what: str  # what is counted, for the message and the README table
    where: str  # the options or file fields it applies to


#: name → limit. The README's *Limits* table is this table (a test keeps them equal).
LIMITS: dict[str, Limit] = {
    "points": Limit(100_000, "random points", "`--points`"),
    "file_points": Limit(100_000, "points of a points file", "`--points-file`"),
    "grid_cells": Limit(50_000, "lattice cells W×H", "`--grid`"),
    "bowties": Limit(1_000, "bowtie gadgets around the centre", "`--bowties`"),
    "faces": Limit(400_000, "faces of a complex", "`complex.faces` of a file"),
    # a painted SVG wallpaper holds one period and a <use> per period (export/svg.py); a cut
    # SVG writes every period's outlines
    "periodic_circles": Limit(
        200_000,
        "circles drawn of a periodic design in a cut SVG (periods × circles per period)",
        "`--periods`, `--window` with `-o FILE.svg --svg-mode cut`",
    ),
    # a PNG wallpaper is drawn as GL instances of one period (render/wallpaper/stamped.py), or,
    # where its periods are a few pixels across, from one period's image: its memory does not grow
    # with the periods; its time grows with the primitives drawn as instances (about 1.5 million a
    # second under load, so 300 million take minutes)
    "wallpaper_primitives": Limit(
        300_000_000,
        "primitives a PNG wallpaper draws (periods in the image × its runs × 2 and face "
        "triangles; none where periods are drawn from one period's image)",
        "`--periods`, `--window`, `--size` with `-o FILE.png`",
    ),
    "window_periods": Limit(
        1_000_000, "periods a window covers (its area / the period's)", "`--window`"
    ),
    "sweep_steps": Limit(100_000, "values in a sweep", "`--tau-sweep`, `--offset-sweep`"),
    "image_side": Limit(65_536, "pixels a side of an image", "`--size`"),
    "image_pixels": Limit(2**32, "pixels of an image (W×H)", "`--size`"),
    "file_bytes": Limit(512 * 2**20, "bytes of a design or complex file", "`--complex FILE`"),
    # the files beside a design: read whole, then parsed (an SVG into Python objects)
    "input_bytes": Limit(
        64 * 2**20,
        "bytes of a region, frame, points or density file",
        "`--region`, `--frame`, `--points-file`, `--density`",
    ),
    "text_rows": Limit(
        1_000_000, "rows of a points CSV (blank and comment rows too)", "`--points-file`"
    ),
    # an outline is resampled at the design's spacing, but read whole first; the geometry on
    # it (validity, crossings, corners) is O(n log n): 10^5 points of JSON take seconds, of
    # SVG (svgelements parses each path command into objects) about ten under load
    "outline_points": Limit(
        100_000,
        "points of a region's outlines (curves once flattened, `<use>` copies counted)",
        "`--region`, `--frame`",
    ),
    "region_holes": Limit(2_000, "holes of a region", "`--region`, `--frame`"),
    "svg_elements": Limit(
        50_000, "elements of an SVG, every `<use>` copy counted", "`--region`, `--frame`"
    ),
    # the grey levels are held as float64: 16 M pixels are 128 MiB
    "density_pixels": Limit(2**24, "pixels of a density image (W×H)", "`--density`"),
    "json_depth": Limit(32, "levels of nested brackets in a file", "`--complex FILE`"),
    "number_chars": Limit(40, "characters of one number in a file", "`--complex FILE`"),
    # every frame is drawn; at 1280x720 a frame takes tens of milliseconds
    "video_frames": Limit(108_000, "frames of a video (seconds × fps)", "`--seconds`, `--fps`"),
    # a GIF is held whole while it is written, one byte a pixel
    "gif_pixels": Limit(
        2**30, "pixels of all a GIF's frames (frames × W × H)", "`-o FILE.gif`, `--size`"
    ),
    "playlist": Limit(1_000_000, "designs of an exhibition playlist", "`--seeds A:B`"),
    "seed": Limit(2**63 - 1, "the random seed (at least 0)", "`--seed`"),
}


def limit(name: str) -> float:
    return LIMITS[name].value


def check(name: str, value: float, where: str) -> None:
    """Raise :class:`LimitError` if ``value`` is over the limit ``name``; ``where`` names the
    option or field (``--points``, ``design.json: complex.faces``).

    >>> check("points", 10, "--points")
    >>> check("points", 10**9, "--points")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    freeform.engine.errors.LimitError: --points: 1,000,000,000 is over the limit of 100,000 ...
    """
    lim = LIMITS[name]
    if value > lim.value:
        raise LimitError(
            f"{where}: {_num(value)} is over the limit of {_num(lim.value)} {lim.what}"
        )


def over(name: str, where: str) -> LimitError:
    """The error of a count known only to be over the limit ``name`` (counting stopped there).

    >>> over("faces", "c.json: complex.faces")
    LimitError('c.json: complex.faces: more than the limit of 400,000 faces of a complex')
    """
    lim = LIMITS[name]
    return LimitError(f"{where}: more than the limit of {_num(lim.value)} {lim.what}")


def _num(v: float) -> str:
    if isinstance(v, int) or float(v).is_integer() and abs(v) < 1e18:
        return f"{int(v):,}"
    return f"{v:.3g}"


def table_markdown() -> str:
    """The README's *Limits* table (tests compare the two)."""
    rows = ["| limit | value | applies to |", "| --- | --- | --- |"]
    rows += [f"| {lim.what} | {_num(lim.value)} | {lim.where} |" for lim in LIMITS.values()]
    return "\n".join(rows)
