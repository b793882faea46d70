"""``freeform render [design options] -o FILE.png|.svg|.pdf|.dxf|.stl|.3mf``: a design drawn
headlessly, a PNG through EGL (tiled beyond the GPU's limit), an SVG or a PDF of vectors, a DXF
to cut or plot, a printed relief (the workshop's options: cli/workshop.py); a sphere complex
(or any design given ``--view``) as a globe."""

from __future__ import annotations

import argparse
from pathlib import Path

from freeform.cli.args import (
    add_look_options,
    design_from_args,
    look_for,
    look_from_args,
    periodic_source,
    refuse_unused_look,
    source_from_args,
    summary,
    warn_design,
)
from freeform.cli.globe import globe_design_from_args, view_from_args, view_lonlat, wants_globe
from freeform.cli.values import parse_size, parse_window
from freeform.cli.workshop import (
    add_workshop_options,
    png_size,
    workshop_from_args,
    write_workshop,
)
from freeform.engine.errors import ParameterError, show
from freeform.engine.io.atomic import check_output
from freeform.engine.limits import check
from freeform.export.formats import PICTURES, RENDERS, WORKSHOP, choose, metavar, names

#: the largest side of a globe image (drawn in one framebuffer, not in tiles)
MAX_GLOBE_PX = 4096


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``render`` subcommand."""
    r = subparsers.add_parser(
        "render",
        parents=[design_options],
        help=f"render a design to {' or '.join(PICTURES.values())}; for the workshop, "
        f"{names(WORKSHOP)} (cut, plot, relief)",
    )
    r.add_argument(
        "-o",
        "--output",
        default=None,
        metavar=metavar(RENDERS),
        help="the file, by its suffix: a PNG, an SVG or PDF of vectors, a DXF to cut or plot, "
        "an STL or 3MF relief (the design file is freeform export's)",
    )
    r.add_argument(
        "--size",
        default="1600x1600",
        metavar="WxH",
        help="PNG size in pixels (up to 65536 a side, tiled beyond the GPU's limit); an SVG "
        "gets the same width and height (default: 1600x1600)",
    )
    r.add_argument(
        "--svg-mode",
        "--mode",
        dest="svg_mode",
        choices=("paint", "cut", "plot"),
        default="paint",
        help="vector output (SVG, PDF; a DXF is cut unless plot): the drawing as painted, the "
        "piece to cut (closed outlines, each edge once, by layer: cut, frame, engrave), or a "
        "pen's strokes (few, long, in a short order) (default: paint)",
    )
    r.add_argument(
        "--window",
        default=None,
        metavar="X0,Y0,X1,Y1",
        help="periodic designs: the part of the wallpaper to draw, in world units (the design "
        "file's coordinates)",
    )
    r.add_argument(
        "--view",
        default=None,
        metavar="LON,LAT",
        help="a globe (a sphere complex; any other design lifted onto the sphere): the point "
        "facing the eye, in degrees (30,20)",
    )
    r.add_argument(
        "--list-palettes", action="store_true", help="print the built-in palettes and exit"
    )
    add_look_options(r)
    add_workshop_options(r)
    r.set_defaults(func=cmd_render)


def list_palettes() -> str:
    """The built-in palettes, one per line: name, then its background and main colours."""
    from freeform.render.style.palettes import PALETTES

    width = max(len(n) for n in PALETTES)
    return "\n".join(
        f"{name:<{width}}  background {p.background}  faces {' '.join(p.kind)}  "
        f"bands {p.band_fills[0]}/{p.band_outline}  lines {p.line}"
        for name, p in sorted(PALETTES.items())
    )


def cmd_render(a: argparse.Namespace) -> int:
    """Check the output and the options, then draw the globe or the plane's design."""
    if a.list_palettes:
        print(list_palettes())
        return 0
    if a.output is None:
        raise ParameterError("render: give -o FILE.png or -o FILE.svg (or --list-palettes)")
    out = Path(a.output)
    if out.suffix.lower() not in RENDERS:
        also = ""
        if out.name.lower().endswith((".json", ".json.gz")):
            also = "; the design file is written by freeform export -o FILE.json"
        name = show(str(out))[1:-1]
        raise ParameterError(f"-o {name}: choose {choose(RENDERS)} file name{also}")
    look = look_from_args(a)
    size = parse_size(a.size)
    check_output(out)
    ws = workshop_from_args(a, out)
    src = source_from_args(a)
    refuse_unused_look(a, periodic_source(src))
    if wants_globe(a, src):  # a sphere complex, or --view: a globe
        if out.suffix.lower() not in (".png", ".svg") or ws.mode != "paint":
            raise ParameterError("a globe is written as a painted .png or .svg")
        return _render_globe(a, src, look, size, out)
    return _render_plane(a, src, look, size, out, ws)


def _render_plane(a: argparse.Namespace, src, look, size: tuple[int, int], out: Path, ws) -> int:
    """The plane's or the disk's design (a torus: its wallpaper) as a PNG or a workshop file
    (``cli/workshop.py``: SVG, PDF, DXF, STL, 3MF)."""

    d = design_from_args(a, src)
    refuse_unused_look(a, d.periodic)  # a file's design: known once it is read
    look = look_for(look, a, d.structure.packing.geometry)
    if look.tile and not d.periodic:
        raise ParameterError(
            "--tile needs a periodic design (a torus complex, such as --complex torus-hex)"
        )
    cut = ws.mode != "paint"  # every period's outlines written out
    if cut and d.periodic and a.window is None and not look.tile:
        w, h = look.periods
        check("periodic_circles", w * h * d.structure.complex.n_vertices, f"--periods {w}x{h}")
    window = parse_window(a.window, d, cut)
    if ws.suffix != ".png":
        lines = write_workshop(d, look, out, ws, size, window)
    else:
        from freeform.export.png import write_png

        dpi = ws.physical.dpi if ws.physical is not None else a.dpi
        written = write_png(d, look, out, png_size(ws, size), window=window, dpi=dpi)
        lines = [f"wrote {extra}: the tile's rectangular repeat" for extra in written[1:]]
    for line in lines:
        print(line)
    for extra in (ws.report, ws.overlay):
        if extra is not None:
            print(f"wrote {extra}")
    print(f"wrote {out}: {summary(d, look)}")
    warn_design(d, src)
    return 0


def _render_globe(a: argparse.Namespace, src, look, size: tuple[int, int], out: Path) -> int:
    """A globe: the PNG of the view, or the SVG of its visible side."""
    from freeform.engine.io.atomic import atomic_write
    from freeform.engine.pattern.fallbacks import warn_fallbacks
    from freeform.export.globe import globe_svg, write_globe_png

    if look.tile:
        raise ParameterError("--tile needs a periodic design, not a globe")
    if getattr(a, "window", None) is not None:
        raise ParameterError("--window is for periodic designs; a globe takes --view LON,LAT")
    view = view_from_args(a, size)
    if max(size) > MAX_GLOBE_PX:
        raise ParameterError(
            f"--size {size[0]}x{size[1]}: a globe is drawn in one piece, at most "
            f"{MAX_GLOBE_PX} pixels a side"
        )
    d = globe_design_from_args(a, src)
    if out.suffix.lower() == ".svg":
        atomic_write(out, globe_svg(d, look, view))
    else:
        write_globe_png(d, look, out, view)
    lon, lat = view_lonlat(a)
    print(f"wrote {out}: a globe seen from longitude {lon:g}°, latitude {lat:g}°; {summary(d)}")
    warn_fallbacks(d)
    return 0
