"""The `freeform` command (docs/formats.md, the README): render, export, view, quality, bench.

Every error the program expects (bad complex, bad parameter, unreadable file, missing GL) is
printed as one line naming what is wrong and where, with exit status 2; nothing is half-written.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from pathlib import Path

import numpy as np

from freeform.cli.flags import add_flags, values
from freeform.cli.progress import add_progress_flags, run_reporting
from freeform.cli.shape_flags import add_shape_flags, keeps_shape, shape_options
from freeform.cli.values import parse_size, parse_window
from freeform.engine.design.planar import Design
from freeform.engine.errors import FreeformError, ParameterError, cut, show
from freeform.engine.io.atomic import check_output, cleanup_on_signals
from freeform.engine.io.encode import params_from_dict
from freeform.engine.limits import check, limit
from freeform.engine.model import design_for
from freeform.engine.params import Params
from freeform.engine.pattern.fallbacks import warn_fallbacks
from freeform.render.style.look import Look
from freeform.sources import GENERATORS, Source, export_sphere, load, parse_grid, parse_probs


class UsageError(FreeformError):
    """A command line argparse cannot read (printed as one line, exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse, but an error is one line (raised, so that ``main`` prints it) instead of a
    usage block and ``SystemExit``."""

    def error(self, message: str):
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


#: Look fields whose flags kept their names from before the flags were generated
LOOK_FLAGS = {"fill_faces": "--no-fill"}


def _design_options() -> argparse.ArgumentParser:
    base = Source()
    p = _Parser(add_help=False)
    g = p.add_argument_group("design options")
    g.add_argument(
        "--complex",
        default="delaunay",
        metavar="NAME|FILE.json",
        help=f"generator ({', '.join(GENERATORS)}) or a design/complex file (default: delaunay)",
    )
    g.add_argument(
        "--points", type=int, default=None, help=f"number of random points ({base.points})"
    )
    g.add_argument(
        "--grid",
        type=str,
        default=None,
        metavar="WxH",
        help=f"lattice size in cells ({base.grid[0]}x{base.grid[1]})",
    )
    g.add_argument("--seed", type=int, default=None, help=f"random seed ({base.seed})")
    g.add_argument(
        "--sampler",
        choices=("blue", "uniform"),
        default=None,
        help=f"random point sampler ({base.sampler}: blue noise)",
    )
    g.add_argument(
        "--diagonals",
        choices=("alternate", "same"),
        default=None,
        help=f"square grid diagonals ({base.diagonals})",
    )
    # -- gadgets (grid-gadgets, bowtie-star)
    probs = ",".join(f"{x:g}" for x in base.gadget_probs)
    g.add_argument(
        "--gadget-probs",
        default=None,
        metavar="D,S,B",
        help=f"grid-gadgets: chances of a diagonal, a square and a bowtie per cell ({probs})",
    )
    g.add_argument(
        "--bowties",
        type=int,
        default=None,
        metavar="K",
        help="bowtie-star: bowtie gadgets around the centre, whose rosette has order 3K "
        f"({base.bowties})",
    )
    # -- end gadgets
    g.add_argument(
        "--rings",
        type=int,
        default=None,
        metavar="R",
        help="heptagonal: rings of degree-7 vertices around the centre, for --geometry disk; "
        f"bowtie-star: rings of ordinary vertices around the construction ({base.rings})",
    )
    add_shape_flags(g, base)  # bowtie-star's gaps, --gadgets, regions, points, centres
    # τ, θ, layers, solver, geometry, boundary: generated from the Params metadata (and panel)
    add_flags(g, Params)
    add_progress_flags(p)  # --quiet, --progress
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
        rings=a.rings if a.rings is not None else base.rings,
        **shape_options(a, base),
    )
    check_source(src)
    if not src.is_file:
        used = GENERATORS.get(src.complex, (None, ()))[1]
        opts = ("points", "grid", "seed", "sampler", "diagonals", "gadget_probs", "bowties")
        opts += ("gaps", "rings", "region", "points_file", "spacing", "density", "grade")
        for opt in opts:
            if getattr(a, opt) is not None and opt not in used and src.complex in GENERATORS:
                # printed once the command has succeeded (an error stays one line)
                notes = a.__dict__.setdefault("notes", [])
                notes.append(
                    f"freeform: note: --{opt.replace('_', '-')} is not used by "
                    f"--complex {src.complex}"
                )
    return src


def check_source(src: Source) -> None:
    """The generator options against the limits, before anything is generated."""
    if src.is_file:
        return
    if not 0 <= src.seed <= limit("seed"):
        raise ParameterError(
            f"--seed must be between 0 and {int(limit('seed'))} (got {_num(src.seed)})"
        )
    uses = GENERATORS.get(src.complex, (None, ()))[1]
    if "points" in uses:
        check("points", src.points, "--points")
    if "grid" in uses:
        w, h = src.grid
        if w >= 1 and h >= 1:
            check("grid_cells", w * h, f"--grid {w}x{h}")
    if "bowties" in uses:
        check("bowties", src.bowties, "--bowties")


def _num(v: int) -> str:
    return show(v, 40)


def params_from_args(a: argparse.Namespace, stored: dict, source: str | None = None) -> Params:
    """File params first (errors name the file and the field), then whatever the command line
    gives explicitly (errors name the flag)."""
    if source is None and getattr(a, "complex", None) and Source(complex=a.complex).is_file:
        source = a.complex
    p = params_from_dict(stored, Params(), source=source)
    if keeps_shape(a) and "boundary" not in stored:
        p = p.with_(boundary="shape")  # regions, points and centrepieces
    return p.with_(**values(Params, a))


def design_from_args(a: argparse.Namespace, src: Source | None = None) -> Design:
    cx, stored = load(src or source_from_args(a))
    params = params_from_args(a, stored)
    try:
        return design_for(cx, params)
    except ParameterError as e:
        if "no circle is kept" in str(e) and cx.keep is not None:
            deep = cx.topology.depth >= params.layers
            if deep.any() and not (deep & cx.keep).any():
                raise ParameterError(
                    f"{a.complex}: no circle is kept: complex.keep keeps none of the "
                    f"{int(deep.sum())} circles {params.layers} or more layers from the boundary"
                ) from None
        raise


def _summary(d: Design) -> str:
    ros = d.rosettes()
    orders = sorted({r["order"] for r in ros})
    span = f"{orders[0]}–{orders[-1]}" if len(orders) > 1 else f"{orders[0]}" if orders else "-"
    return (
        f"{len(ros)} rosettes (orders {span}), {len(d.geometry.seg_index)} segments, "
        f"{d.geometry.broken_fillers} filler{'' if d.geometry.broken_fillers == 1 else 's'} "
        "used the fallback"
    )


# ----------------------------------------------------------------------------- commands


def cmd_export(a: argparse.Namespace) -> int:
    from freeform.engine.io.atomic import atomic_write
    from freeform.engine.io.encode import encode

    out = Path(a.output)
    gz = out.name.lower().endswith(".json.gz")
    if out.suffix.lower() != ".json" and not gz:
        raise ParameterError(
            f"-o {show(str(out))[1:-1]}: the design file must end in .json or .json.gz"
        )
    check_output(out)
    # a sphere's design (3D points), else the plane's or the disk's
    d = export_sphere(a, src := source_from_args(a), params_from_args) or design_from_args(a, src)
    atomic_write(out, encode(d, gz=gz))
    print(f"wrote {out}: {_summary(d)}")
    warn_fallbacks(d)
    return 0


def _look_options(p: argparse.ArgumentParser) -> None:
    """The appearance flags, one per ``Look`` field, generated from its metadata."""
    g = p.add_argument_group("appearance (widths in units of the median strand segment)")
    add_flags(g, Look, LOOK_FLAGS)


def look_from_args(a: argparse.Namespace):
    return Look(**values(Look, a, LOOK_FLAGS)).validated()


def look_for_design(look, a: argparse.Namespace, d: Design):
    """The look with the design's geometry defaults for flags not given (render/style/look.py)."""
    from freeform.render.style.look import look_for_geometry

    return look_for_geometry(look, d.structure.packing.geometry, values(Look, a, LOOK_FLAGS))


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
    from freeform.engine.io.atomic import atomic_write

    if a.list_palettes:
        print(list_palettes())
        return 0
    if a.output is None:
        raise ParameterError("render: give -o FILE.png or -o FILE.svg (or --list-palettes)")
    out = Path(a.output)
    ext = out.suffix.lower()
    if ext not in (".svg", ".png"):
        raise ParameterError(f"-o {show(str(out))[1:-1]}: choose a .png or .svg file name")
    look = look_from_args(a)
    size = parse_size(a.size)
    check_output(out)
    from freeform.cli.render_globe import globe_design_from_args, render_globe_command, wants_globe

    if wants_globe(a, src := source_from_args(a)):  # a sphere complex, or --view: a globe
        build = lambda: globe_design_from_args(a, src, design_from_args, params_from_args)  # noqa: E731
        return render_globe_command(a, look, size, out, build, _summary)
    d = design_from_args(a)
    look = look_for_design(look, a, d)
    if look.tile and not d.periodic:
        raise ParameterError(
            "--tile needs a periodic design (a torus complex, such as --complex torus-hex)"
        )
    cut = ext == ".svg" and a.svg_mode == "cut"  # every period's outlines written out
    if cut and d.periodic and a.window is None and not look.tile:
        w, h = look.periods
        check("periodic_circles", w * h * d.structure.complex.n_vertices, f"--periods {w}x{h}")
    window = parse_window(a.window, d, cut)
    if ext == ".svg":
        from freeform.export.svg import design_svg

        atomic_write(out, design_svg(d, look, size, window=window, mode=a.svg_mode))
    else:
        from freeform.export.png import write_png

        written = write_png(d, look, out, size, window=window)
        for extra in written[1:]:
            print(f"wrote {extra}: the tile's rectangular repeat")
    print(f"wrote {out}: {_summary(d)}")
    warn_fallbacks(d)
    return 0


def cmd_bench(a: argparse.Namespace) -> int:
    from freeform.bench import run_bench

    if a.json:
        check_output(a.json, "--json")
    return run_bench(a)


def build_parser() -> argparse.ArgumentParser:
    opts = _design_options()
    p = _Parser(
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
        "--view",
        default=None,
        metavar="LON,LAT",
        help="a globe (a sphere complex; any other design lifted onto the sphere): the point "
        "facing the eye, in degrees (30,20)",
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
    "freeform.cli.view",
    "freeform.cli.quality",
    "freeform.cli.video",
)


def main(argv: list[str] | None = None) -> int:
    """Run the command; every error is one line on stderr: status 2 for bad input (the line
    names what and where), 1 for an internal error (a bug: the line says so; set
    FREEFORM_DEBUG=1 for the traceback). No numpy warning is printed."""
    args = list(sys.argv[1:] if argv is None else argv)
    with cleanup_on_signals(), warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            parser = build_parser()
            a = parser.parse_args(_values_joined(args, parser))
            rc = run_reporting(a)  # progress on stderr as the flags ask
            for note in getattr(a, "notes", ()):
                print(note, file=sys.stderr)
            return rc
        except (FreeformError, FileNotFoundError) as e:
            _error(str(e))
            return 2
        except OSError as e:  # a file named on the command line: too long a name, unreadable
            where = cut(e.filename) if e.filename else "input"
            _error(f"{where}: {e.strerror or type(e).__name__}")
            return 2
        except RecursionError:
            _error("the input is nested too deeply")
            return 2
        except MemoryError:
            _error("out of memory (see the README's Limits for sizes that fit)")
            return 2
        except KeyboardInterrupt:
            return 130
        except SystemExit as e:  # --help, --version, or SIGTERM (fileio.cleanup_on_signals)
            return e.code if isinstance(e.code, int) else 0
        except Exception as e:
            if os.environ.get("FREEFORM_DEBUG"):
                raise
            _error(f"internal error (a bug; FREEFORM_DEBUG=1 shows where): {type(e).__name__}: {e}")
            return 1


def _error(message: str) -> None:
    """One line, whatever the message holds: newlines escaped, very long words cut."""
    words = []
    for w in message.replace("\r", "\\r").replace("\n", "\\n").split(" "):
        words.append(w if len(w) <= 100 else f"{w[:60]}…({len(w)} chars)")
    line = " ".join(words).removeprefix("freeform: ")
    print(f"freeform: error: {line}", file=sys.stderr)


def _values_joined(args: list[str], parser: argparse.ArgumentParser) -> list[str]:
    """``--tau -1`` → ``--tau=-1``: a value that starts with '-' (a negative number, ``-1x5``)
    is taken as the option's value, to be range-checked, instead of an unknown option."""
    takes, known = set(), set()
    stack = [parser]
    while stack:
        p = stack.pop()
        for act in p._actions:
            known.update(act.option_strings)
            if act.option_strings and act.nargs is None:
                takes.update(act.option_strings)
            if isinstance(act, argparse._SubParsersAction):
                stack.extend(act.choices.values())
    out, i = [], 0
    while i < len(args):
        tok = args[i]
        if tok == "--":
            out += args[i:]
            break
        if (
            tok in takes
            and i + 1 < len(args)
            and args[i + 1].startswith("-")
            and args[i + 1] not in known
            and args[i + 1].split("=", 1)[0] not in known
        ):
            out.append(f"{tok}={args[i + 1]}")
            i += 2
            continue
        out.append(tok)
        i += 1
    return out
