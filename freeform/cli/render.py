"""``freeform render [design options] -o FILE.png|FILE.svg``: a design drawn headlessly, a PNG
through EGL (tiled beyond the GPU's limit) or an SVG of vectors; a sphere complex (or any
design given ``--view``) as a globe."""

from __future__ import annotations

import argparse
from pathlib import Path

from freeform.cli.args import (
    add_look_options,
    design_from_args,
    look_for,
    look_from_args,
    source_from_args,
    summary,
    warn_design,
)
from freeform.cli.globe import globe_design_from_args, view_from_args, view_lonlat, wants_globe
from freeform.cli.values import parse_size, parse_window
from freeform.engine.errors import ParameterError, show
from freeform.engine.io.atomic import check_output
from freeform.engine.limits import check

#: the largest side of a globe image (drawn in one framebuffer, not in tiles)
MAX_GLOBE_PX = 4096


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``render`` subcommand."""
    r = subparsers.add_parser(
        "render", parents=[design_options], help="render a design to PNG or SVG"
    )
    r.add_argument("-o", "--output", default=None, metavar="FILE.png|FILE.svg")
    r.add_argument(
        "--size",
        default="1600x1600",
        metavar="WxH",
        help="PNG size in pixels (up to 65536 a side, tiled beyond the GPU's limit); an SVG "
        "gets the same width and height",
    )
    r.add_argument(
        "--svg-mode",
        choices=("paint", "cut"),
        default="paint",
        help="SVG output: the drawing as painted, or closed outlines (each edge once) for laser "
        "cutters and plotters (paint)",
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
    if out.suffix.lower() not in (".svg", ".png"):
        raise ParameterError(f"-o {show(str(out))[1:-1]}: choose a .png or .svg file name")
    look = look_from_args(a)
    size = parse_size(a.size)
    check_output(out)
    src = source_from_args(a)
    if wants_globe(a, src):  # a sphere complex, or --view: a globe
        return _render_globe(a, src, look, size, out)
    return _render_plane(a, src, look, size, out)


def _render_plane(a: argparse.Namespace, src, look, size: tuple[int, int], out: Path) -> int:
    """The plane's or the disk's design (a torus: its wallpaper) as a PNG or an SVG."""
    from freeform.engine.io.atomic import atomic_write

    d = design_from_args(a, src)
    look = look_for(look, a, d.structure.packing.geometry)
    if look.tile and not d.periodic:
        raise ParameterError(
            "--tile needs a periodic design (a torus complex, such as --complex torus-hex)"
        )
    svg = out.suffix.lower() == ".svg"
    cut = svg and a.svg_mode == "cut"  # every period's outlines written out
    if cut and d.periodic and a.window is None and not look.tile:
        w, h = look.periods
        check("periodic_circles", w * h * d.structure.complex.n_vertices, f"--periods {w}x{h}")
    window = parse_window(a.window, d, cut)
    if svg:
        from freeform.export.svg import design_svg

        atomic_write(out, design_svg(d, look, size, window=window, mode=a.svg_mode))
    else:
        from freeform.export.png import write_png

        written = write_png(d, look, out, size, window=window)
        for extra in written[1:]:
            print(f"wrote {extra}: the tile's rectangular repeat")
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
