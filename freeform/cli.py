"""The `freeform` command (DESIGN *Contracts*): render, export, view, quality, bench.

Every error the program expects (bad complex, bad parameter, unreadable file, missing GL) is
printed as one line naming what is wrong and where, with exit status 2; nothing is half-written.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path

import numpy as np

from .engine.design import Design
from .engine.designfile import params_from_dict
from .engine.errors import FreeformError, ParameterError
from .engine.fallbacks import warn_fallbacks
from .engine.model import design_for
from .engine.params import Params
from .sources import GENERATORS, Source, load, parse_grid, parse_probs


def _design_options() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    g = p.add_argument_group("design options")
    g.add_argument(
        "--complex",
        default="delaunay",
        metavar="NAME|FILE.json",
        help=f"generator ({', '.join(GENERATORS)}) or a design/complex file",
    )
    g.add_argument("--points", type=int, default=None, help="number of random points (300)")
    g.add_argument(
        "--grid", type=str, default=None, metavar="WxH", help="lattice size in cells (12x12)"
    )
    g.add_argument("--seed", type=int, default=None, help="random seed (1)")
    g.add_argument(
        "--sampler",
        choices=("blue", "uniform"),
        default=None,
        help="random point sampler (blue noise)",
    )
    g.add_argument(
        "--diagonals",
        choices=("alternate", "same"),
        default=None,
        help="square grid diagonals (alternate)",
    )
    # -- gadgets (grid-gadgets, bowtie-star)
    g.add_argument(
        "--gadget-probs",
        default=None,
        metavar="D,S,B",
        help="grid-gadgets: chances of a diagonal, a square and a bowtie per cell (0.4,0.3,0.3)",
    )
    g.add_argument(
        "--bowties",
        type=int,
        default=None,
        metavar="K",
        help="bowtie-star: bowtie gadgets around the centre, whose rosette has order 3K (5)",
    )
    # -- end gadgets
    g.add_argument(
        "--tau", type=str, default=None, help="cyclic polygon scale τ (0.8), or auto (per polygon)"
    )
    g.add_argument(
        "--theta", type=float, default=None, metavar="DEG", help="contact angle θ in degrees (72)"
    )
    g.add_argument(
        "--layers", type=int, default=None, help="boundary layers of circles to drop (2)"
    )
    g.add_argument(
        "--solver", choices=("newton", "cs"), default=None, help="circle packing solver (newton)"
    )
    return p


def source_from_args(a: argparse.Namespace) -> Source:
    base = Source()
    src = Source(
        complex=a.complex,
        points=a.points if a.points is not None else base.points,
        seed=a.seed if a.seed is not None else base.seed,
        sampler=a.sampler or base.sampler,
        grid=parse_grid(a.grid) if a.grid else base.grid,
        diagonals=a.diagonals or base.diagonals,
        gadget_probs=parse_probs(a.gadget_probs) if a.gadget_probs else base.gadget_probs,
        bowties=a.bowties if a.bowties is not None else base.bowties,
    )
    if not src.is_file:
        used = GENERATORS.get(src.complex, (None, ()))[1]
        opts = ("points", "grid", "seed", "sampler", "diagonals", "gadget_probs", "bowties")
        for opt in opts:
            if getattr(a, opt) is not None and opt not in used and src.complex in GENERATORS:
                print(
                    f"freeform: note: --{opt.replace('_', '-')} is not used by "
                    f"--complex {src.complex}",
                    file=sys.stderr,
                )
    return src


def params_from_args(a: argparse.Namespace, stored: dict) -> Params:
    """File params first, then whatever the command line gives explicitly."""
    p = params_from_dict(stored, Params())
    changes = {}
    if a.tau is not None and a.tau.strip().lower() == "auto":  # quality branch: per-polygon τ
        changes["tau_auto"] = True
    elif a.tau is not None:
        try:
            changes["tau"] = float(a.tau)
        except ValueError:
            raise ParameterError(f"--tau: expected a number or auto (got {a.tau!r})") from None
        changes["tau_auto"] = False
    if a.theta is not None:
        changes["theta_deg"] = a.theta
    if a.layers is not None:
        changes["layers"] = a.layers
    if a.solver is not None:
        changes["solver"] = a.solver
    return p.with_(**changes)


def design_from_args(a: argparse.Namespace) -> Design:
    cx, stored = load(source_from_args(a))
    return design_for(cx, params_from_args(a, stored))


def _summary(d: Design) -> str:
    ros = d.rosettes()
    orders = sorted({r["order"] for r in ros})
    span = f"{orders[0]}–{orders[-1]}" if len(orders) > 1 else f"{orders[0]}" if orders else "-"
    return (
        f"{len(ros)} rosettes (orders {span}), {len(d.segments)} segments, "
        f"{d.geometry.broken_fillers} filler{'' if d.geometry.broken_fillers == 1 else 's'} "
        "used the fallback"
    )


# ----------------------------------------------------------------------------- commands


def cmd_export(a: argparse.Namespace) -> int:
    from .engine.designfile import dumps
    from .fileio import atomic_write

    out = Path(a.output)
    if out.suffix.lower() != ".json":
        raise ParameterError(f"-o {out}: the design file must end in .json")
    d = design_from_args(a)
    atomic_write(out, dumps(d))
    print(f"wrote {out}: {_summary(d)}")
    warn_fallbacks(d)
    return 0


def _look_options(p: argparse.ArgumentParser) -> None:
    from .look import STYLES, Look

    g = p.add_argument_group("appearance (widths in units of the median strand segment)")
    g.add_argument("--style", choices=STYLES, default=None, help="drawing style (interlaced)")
    g.add_argument(
        "--palette", default=None, help="colour scheme (ivory-indigo); see --list-palettes"
    )
    g.add_argument("--background", default=None, metavar="#RRGGBB", help="background colour")
    for name in ("line_width", "band_width", "outline", "gap", "margin"):
        f = Look.__dataclass_fields__[name]
        g.add_argument(
            "--" + name.replace("_", "-"),
            type=_band_width if name == "band_width" else float,
            default=None,
            help=f"{f.metadata['help']} ({f.default})"
            + ("; or 'local' (scaled by each rosette's size)" if name == "band_width" else ""),
        )
    g.add_argument(
        "--color-by",
        choices=("kind", "parity", "order", "size"),
        default=None,
        help="colour faces by region kind, checkerboard parity, or per rosette by its order or "
        "size (kind)",
    )
    g.add_argument(
        "--gap-fill",
        choices=("outline", "under"),
        default=None,
        help="what shows in the gap at a crossing: the outline colour, or what lies beneath "
        "(outline)",
    )
    g.add_argument(
        "--no-fill",
        dest="fill_faces",
        action="store_const",
        const=False,
        default=None,
        help="do not fill the faces (filled and interlaced styles)",
    )
    g.add_argument(
        "--periods",
        type=_periods,
        default=None,
        metavar="WxH",
        help="periodic designs: how many periods of the wallpaper to show (2x2)",
    )
    g.add_argument(
        "--finish",
        choices=("rosettes", "frame", "none"),
        default=None,
        help="edge of a freeform design: pared to whole rosettes, clipped to a frame with a "
        "border band, or all the patch draws (rosettes)",
    )
    g.add_argument(
        "--show",
        default=None,
        metavar="STAGES",
        help="draw intermediate stages over the motifs: any of complex,packing,patch",
    )
    g.add_argument(
        "--frame",
        choices=("rect", "circle"),
        default=None,
        help="--finish frame: the frame's shape (rect)",
    )
    g.add_argument(
        "--tile",
        action="store_const",
        const=True,
        default=None,
        help="periodic designs: exactly one period, a tile that repeats without seams",
    )


def _band_width(text: str):
    """--band-width W (in ℓ) or 'local' (Look.band_scale)."""
    if text.strip().lower() == "local":
        return "local"
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a width in ℓ such as 0.2, or 'local' (got {text!r})"
        ) from None


def _periods(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxH such as 3x2 (got {text!r})") from None
    return w, h


def look_from_args(a: argparse.Namespace):
    from .look import Look

    given = {k: getattr(a, k) for k in Look.__dataclass_fields__ if getattr(a, k, None) is not None}
    if given.get("band_width") == "local":  # --band-width local: the look's default width, local
        del given["band_width"]
        given["band_scale"] = "local"
    return Look(**given).validated()


def _window(text: str | None, design):
    """--window X0,Y0,X1,Y1 (world units) for a periodic design, else None."""
    if text is None:
        return None
    if not design.periodic:
        raise ParameterError(
            "--window needs a periodic design (a torus complex); a finite "
            "design is always drawn whole"
        )
    try:
        x0, y0, x1, y1 = (float(v) for v in text.split(","))
    except ValueError:
        raise ParameterError(
            f"--window: expected X0,Y0,X1,Y1 in world units (got {text!r})"
        ) from None
    if not (x1 > x0 and y1 > y0) or not all(map(np.isfinite, (x0, y0, x1, y1))):
        raise ParameterError(f"--window: {text} is not a rectangle (need X1 > X0, Y1 > Y0)")
    return (x0, y0, x1, y1)


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise ParameterError(
            f"--size: expected WxH in pixels such as 1600x1200 (got {text!r})"
        ) from None
    if not (1 <= w <= 65536 and 1 <= h <= 65536):
        raise ParameterError(f"--size: {w}x{h} is out of range (1 to 65536 pixels a side)")
    return w, h


def list_palettes() -> str:
    """The built-in palettes, one per line: name, then its background and main colours."""
    from .render.palettes import PALETTES

    width = max(len(n) for n in PALETTES)
    return "\n".join(
        f"{name:<{width}}  background {p.background}  faces {' '.join(p.kind)}  "
        f"bands {p.band_fills[0]}/{p.band_outline}  lines {p.line}"
        for name, p in sorted(PALETTES.items())
    )


def cmd_render(a: argparse.Namespace) -> int:
    from .fileio import atomic_write

    if a.list_palettes:
        print(list_palettes())
        return 0
    if a.output is None:
        raise ParameterError("render: give -o FILE.png or -o FILE.svg (or --list-palettes)")
    out = Path(a.output)
    ext = out.suffix.lower()
    if ext not in (".svg", ".png"):
        raise ParameterError(f"-o {out}: choose a .png or .svg file name")
    look = look_from_args(a)
    size = parse_size(a.size)
    d = design_from_args(a)
    if look.tile and not d.periodic:
        raise ParameterError(
            "--tile needs a periodic design (a torus complex, such as --complex torus-hex)"
        )
    window = _window(a.window, d)
    if ext == ".svg":
        from .export.svg import design_svg

        atomic_write(out, design_svg(d, look, size, window=window, mode=a.svg_mode))
    else:
        from .export.png import write_png

        written = write_png(d, look, out, size, window=window)
        for extra in written[1:]:
            print(f"wrote {extra}: the tile's rectangular repeat")
    print(f"wrote {out}: {_summary(d)}")
    warn_fallbacks(d)
    return 0


def cmd_bench(a: argparse.Namespace) -> int:
    from .bench import run_bench

    return run_bench(a)


def build_parser() -> argparse.ArgumentParser:
    opts = _design_options()
    p = argparse.ArgumentParser(
        prog="freeform",
        description="Freeform Islamic geometric patterns (Lin & Kaplan): render, export, view.",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    r = sub.add_parser("render", parents=[opts], help="render a design to PNG or SVG")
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
        "--list-palettes", action="store_true", help="print the built-in palettes and exit"
    )
    _look_options(r)
    r.set_defaults(func=cmd_render)

    e = sub.add_parser("export", parents=[opts], help="write the design file (JSON)")
    e.add_argument("-o", "--output", required=True, metavar="FILE.json")
    e.set_defaults(func=cmd_export)

    b = sub.add_parser("bench", help="run the benchmarks")
    b.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    b.add_argument("--quick", action="store_true", help="smaller sizes (for smoke tests)")
    b.set_defaults(func=cmd_bench)
    for module in COMMAND_MODULES:
        importlib.import_module(module).add_command(sub, opts, _look_options)
    return p


#: modules that add a subcommand: each has add_command(subparsers, design_options, look_options)
COMMAND_MODULES: tuple[str, ...] = (
    "freeform.viewer.cli",
    "freeform.quality.command",
    "freeform.video",
)


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    a = parser.parse_args(argv)
    try:
        return a.func(a)
    except FreeformError as e:
        print(f"freeform: error: {e}", file=sys.stderr)
        return 2
    except FileNotFoundError as e:
        print(f"freeform: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130
