"""The options the commands share, and reading them back: the design options (where the
complex comes from, the parameters), the appearance options (the ``Look``) and the animation
of ``view`` and ``video``.

``design_options()`` is the parent parser of every design command: the generator options by hand
(their defaults from :class:`~freeform.sources.Source`), the shape options of regions, points
files and centrepieces, then one flag per ``Params`` field (cli/flags.py) and the progress flags.
``source_from_args``, ``params_from_args``, ``design_from_args`` and ``look_from_args`` turn the
parsed namespace into the records the engine and the renderer take; every error is one line
naming the flag (or the file and its field).

Heavy imports (the engine's design, the generators) happen inside the functions that need them,
so building the parser (``freeform --help``) stays quick.
"""

from __future__ import annotations

import argparse
import os
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from freeform.cli.flags import add_flags, values
from freeform.cli.progress import add_progress_flags
from freeform.cli.values import (
    parse_aspect,
    parse_gaps,
    parse_grid,
    parse_probs,
    parse_tiling,
)
from freeform.engine.errors import FreeformError, ParameterError, cut, show
from freeform.engine.limits import check, limit
from freeform.engine.params import DISK_GEOMETRIES, Params
from freeform.render.style.look import Look
from freeform.sources.generators import GENERATORS, Source, options_of

if TYPE_CHECKING:
    from freeform.engine.animation import Animation
    from freeform.engine.design.planar import Design
    from freeform.engine.design.sphere import SphereDesign


class UsageError(FreeformError):
    """A command line argparse cannot read (printed as one line, exit status 2)."""


class Parser(argparse.ArgumentParser):
    """argparse, but an error is one line (raised, so that ``main`` prints it) instead of a
    usage block and ``SystemExit``."""

    def error(self, message: str):
        import difflib
        import re

        bad = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if bad:  # the nearest choice: a misspelt command or style
            choices = re.findall(r"'([^']*)'", bad.group(2))
            near = difflib.get_close_matches(bad.group(1), choices, n=1)
            if near:
                message += f"; did you mean {near[0]}?"
        raise UsageError(f"{self.prog}: {message} (see {self.prog} --help)")


#: Look fields whose flags kept their names from before the flags were generated
LOOK_FLAGS = {"fill_faces": "--no-fill"}


def flag_names() -> dict[str, str]:
    """Every parameter's flag, by the name the library and the records use (``tau`` →
    ``--tau``, ``theta_deg`` → ``--theta``, ``fill_faces`` → ``--no-fill``; a field set by a
    word of another flag, as ``tau_auto`` by ``--tau auto``, is named by that flag): errors
    raised by the records name the parameter, and the command line names it by its flag."""
    from dataclasses import fields

    from freeform.cli.flags import flags_of

    out = {**flags_of(Params), **flags_of(Look, LOOK_FLAGS)}
    for cls in (Params, Look):
        for f in fields(cls):
            word = f.metadata.get("word")
            if word:
                out[word[1]] = out[f.name]
    for f in fields(Source):
        out.setdefault(f.name, "--" + f.name.replace("_", "-"))
    out["centres"] = "--centre"
    return out


#: sources whose packing keeps the shape of their drawing unless --boundary says otherwise
SHAPED_SOURCES = ("region", "points")
#: generator options refused when the chosen generator does not read them
NOTED_OPTIONS = (
    "points",
    "grid",
    "seed",
    "sampler",
    "aspect",
    "diagonals",
    "gadget_probs",
    "bowties",
    "gaps",
    "rings",
    "order",
    "tiling",
    "region",
    "points_file",
    "spacing",
    "density",
    "grade",
    "symmetry",
)


# ----------------------------------------------------------------------------- design options


def design_options() -> argparse.ArgumentParser:
    """The parent parser of every command that builds a design."""
    base = Source()
    p = Parser(add_help=False)
    g = p.add_argument_group("design options")
    _complex_flags(g, base)
    _gadget_flags(g, base)
    _shape_flags(g)
    # τ, θ, layers, solver, geometry, boundary: generated from the Params metadata (and panel)
    add_flags(g, Params)
    add_progress_flags(p)  # --quiet, --progress
    return p


def _complex_flags(g, base: Source) -> None:
    """--complex and the options of the random and lattice generators."""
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
        "--aspect",
        default=None,
        metavar="W:H",
        help="delaunay: points in a rectangle of this width to height (16:10) instead of a "
        "square (an exhibition: the screen's)",
    )
    g.add_argument(
        "--diagonals",
        choices=("alternate", "same"),
        default=None,
        help=f"square grid diagonals ({base.diagonals})",
    )


def _gadget_flags(g, base: Source) -> None:
    """The options of grid-gadgets, bowtie-star, heptagonal and icosphere."""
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
    g.add_argument(
        "--rings",
        type=int,
        default=None,
        metavar="R",
        help="heptagonal: rings of degree-7 vertices around the centre, for --geometry disk; "
        "bowtie-star: rings of ordinary vertices around the construction; web: the web's rings; "
        f"regular: its rings of tiles ({base.rings})",
    )
    g.add_argument(
        "--order",
        type=int,
        default=None,
        metavar="N",
        help=f"web: the centre's rosette order, even, 8 to 48 ({base.order})",
    )
    g.add_argument(
        "--tiling",
        default=None,
        metavar="P,Q",
        help="regular: the tessellation {P,Q} of regular P-gons, Q at a vertex, "
        f"P·Q > 2(P + Q) ({base.tiling[0]},{base.tiling[1]}); --rings: its rings of tiles (3)",
    )
    g.add_argument(
        "--subdivisions",
        type=int,
        default=None,
        metavar="K",
        help=f"icosphere: times each icosahedron face is cut into four ({base.subdivisions})",
    )
    g.add_argument(
        "--gaps",
        default=None,
        metavar="G[,G...]",
        help="bowtie-star: plain ring vertices after each bowtie, one number or one per bowtie "
        "(0); the rosette has order 3K + 2·(sum of gaps)",
    )


def _shape_flags(g) -> None:
    """Designs of any shape: gadgets anywhere, regions, points files, centrepieces. They are
    source options (they shape the complex); ``--boundary`` is a design parameter and comes
    from the Params metadata with the others."""
    g.add_argument(
        "--gadgets",
        default=None,
        metavar="S,B",
        help="chances that each suitable quad of two triangles becomes a square / bowtie "
        "gadget, in any complex with coordinates (e.g. 0.1,0.1)",
    )
    g.add_argument(
        "--symmetry",
        default=None,
        metavar="cN|dN|pG",
        help="exact rosette symmetry, N from 2 to 24: N rotations (cN) or N rotations and N "
        "mirrors (dN) about the centre (delaunay: a disk; region: one that has it); for "
        "torus-random a wallpaper group: p1, p2, p3, p4, p6, p31m, p3m1, p4m, p4g, p6m",
    )
    g.add_argument(
        "--region",
        default=None,
        metavar="FILE.svg|FILE.json",
        help='--complex region: every closed path of an SVG, or {"region": [outer, hole...]}',
    )
    g.add_argument(
        "--points-file",
        default=None,
        metavar="FILE.csv|FILE.json",
        help="--complex points: x,y per row (or [[x, y], ...]), triangulated by Delaunay",
    )
    g.add_argument(
        "--spacing",
        type=float,
        default=None,
        metavar="S",
        help="region: smallest distance between points, in the region's units "
        "(default: about --points points)",
    )
    g.add_argument(
        "--density",
        default=None,
        metavar="FILE.png",
        help="region: grey image over the region's bounding box, dark = small rosettes",
    )
    g.add_argument(
        "--grade",
        type=float,
        default=None,
        metavar="R",
        help="region with --density: largest / smallest spacing (1)",
    )
    g.add_argument(
        "--centre",
        action="append",
        default=None,
        metavar="X,Y:ORDER",
        help="a rosette of exactly ORDER points near (X, Y): even 8-48, odd 5-45 "
        "(delaunay, region, points; repeatable)",
    )


# ----------------------------------------------------------------------------- files

#: the options that name files a command reads (flag, namespace field); ``--complex`` when it
#: names a file, ``--frame`` when it is not one of its shapes, ``--playlist`` a folder
INPUT_OPTIONS = (
    ("--complex", "complex"),
    ("--region", "region"),
    ("--points-file", "points_file"),
    ("--density", "density"),
    ("--frame", "frame"),
    ("--playlist", "playlist"),
)
#: the options that name files a command writes (a new output's option goes here too)
OUTPUT_OPTIONS = (
    ("-o", "output"),
    ("--json", "json"),
    ("--screenshot", "screenshot"),
    ("--report", "report"),
    ("--log", "log"),
)
#: what a folder input reads of the files in it (the playlist's designs)
FOLDER_READS = (".json", ".json.gz")


def check_outputs(a: argparse.Namespace) -> None:
    """Before any work: no output is one of the command's inputs (however spelled, or linked:
    ``engine.io.atomic.check_not_input``), a design file in an input folder, or another of
    its outputs."""
    from freeform.engine.io.atomic import check_not_input, same_file

    inputs = [(flag, v) for flag, v in _named(a, INPUT_OPTIONS) if _is_path(v)]
    outputs = _named(a, OUTPUT_OPTIONS)
    for i, (flag, path) in enumerate(outputs):
        check_not_input(path, inputs, flag)
        for in_flag, folder in inputs:
            if _reads_in_folder(path, folder):
                raise ParameterError(
                    f"{flag} {cut(path)}: lies in the {in_flag} folder, whose design files "
                    "are read; give another name or folder"
                )
        for other_flag, other in outputs[:i]:
            if same_file(path, other):
                raise ParameterError(f"{other_flag} and {flag} name the same file ({cut(path)})")


def _named(a: argparse.Namespace, options) -> list[tuple[str, str]]:
    return [(flag, str(v)) for flag, name in options if (v := getattr(a, name, None))]


def _is_path(value: str) -> bool:
    """An input value that is a file or folder (not a generator's or a frame shape's name)."""
    try:
        return os.path.exists(value)
    except (OSError, ValueError):
        return False


def _reads_in_folder(path: str, folder: str) -> bool:
    from freeform.engine.io.atomic import same_file

    p = Path(path)
    return (
        Path(folder).is_dir()
        and p.name.lower().endswith(FOLDER_READS)
        and same_file(p.parent if str(p.parent) else ".", folder)
    )


# ----------------------------------------------------------------------------- the source


def source_from_args(a: argparse.Namespace) -> Source:
    """The source the design options name, its sizes checked; an option the generator does not
    read is refused, naming the generators that read it."""
    base = Source()
    src = Source(
        complex=a.complex,
        # a region without --points or --spacing chooses its spacing from its shape
        points=a.points if a.points is not None else None if a.complex == "region" else base.points,
        seed=a.seed if a.seed is not None else base.seed,
        sampler=a.sampler or base.sampler,
        aspect=parse_aspect(a.aspect) if getattr(a, "aspect", None) else base.aspect,
        grid=parse_grid(a.grid) if a.grid else base.grid,
        diagonals=a.diagonals or base.diagonals,
        gadget_probs=parse_probs(a.gadget_probs) if a.gadget_probs else base.gadget_probs,
        bowties=a.bowties if a.bowties is not None else base.bowties,
        rings=a.rings if a.rings is not None else base.rings,
        order=a.order if getattr(a, "order", None) is not None else base.order,
        tiling=parse_tiling(a.tiling) if a.tiling else base.tiling,
        **shape_options(a, base),
    )
    check_source(src)
    if not src.is_file and src.complex in GENERATORS:
        used = options_of(src.complex)
        for opt in NOTED_OPTIONS:
            if getattr(a, opt, None) is not None and opt not in used:
                users = [n for n, g in GENERATORS.items() if opt in g.options]
                raise ParameterError(
                    f"--{opt.replace('_', '-')} is not used by --complex {src.complex} (it is "
                    f"for {', '.join(users)})"
                )
    return src


def shape_options(a: argparse.Namespace, base: Source) -> dict:
    """The Source fields of the shape options (absent on namespaces made by older callers)."""
    get = lambda name: getattr(a, name, None)  # noqa: E731
    gadgets = get("gadgets")
    if gadgets:
        from freeform.engine.complex.random_gadgets import parse_gadget_probs

        gadgets = parse_gadget_probs(gadgets)
    return dict(
        gaps=parse_gaps(get("gaps")) if get("gaps") else base.gaps,
        region=get("region") or "",
        points_file=get("points_file") or "",
        spacing=get("spacing"),
        density=get("density") or "",
        grade=get("grade") if get("grade") is not None else base.grade,
        centres=tuple(get("centre") or ()),
        gadgets=gadgets or None,
        boundary=get("boundary") or base.boundary,
        symmetry=get("symmetry") or "",
        subdivisions=get("subdivisions") if get("subdivisions") is not None else base.subdivisions,
    )


def check_source(src: Source) -> None:
    """The generator options against the limits, before anything is generated."""
    if src.is_file:
        return
    if not 0 <= src.seed <= limit("seed"):
        raise ParameterError(
            f"--seed must be between 0 and {int(limit('seed'))} (got {show(src.seed, 40)})"
        )
    uses = options_of(src.complex)
    if "points" in uses and src.points is not None:
        check("points", src.points, "--points")
    if "aspect" in uses and src.aspect is not None:
        from freeform.engine.complex.sampling import check_aspect

        check_aspect(src.aspect)
    if "grid" in uses:
        w, h = src.grid
        if w >= 1 and h >= 1:
            check("grid_cells", w * h, f"--grid {w}x{h}")
    if "bowties" in uses:
        check("bowties", src.bowties, "--bowties")
    if src.symmetry and GENERATORS.get(src.complex) and GENERATORS[src.complex].kind == "torus":
        from freeform.engine.complex.wallpaper import parse_wallpaper

        parse_wallpaper(src.symmetry)
    elif src.symmetry:
        from freeform.engine.complex.symmetry import parse_group

        parse_group(src.symmetry)


def keeps_shape(a: argparse.Namespace) -> bool:
    """Whether the design packs with ``--boundary shape`` by default: regions and points, and
    designs with a centrepiece (whose X, Y are the drawing's coordinates, so the design must
    stay in them)."""
    return getattr(a, "complex", None) in SHAPED_SOURCES or bool(getattr(a, "centre", None))


# ----------------------------------------------------------------------------- the design


def params_from_args(a: argparse.Namespace, stored: dict, source: str | None = None) -> Params:
    """File params first (errors name the file and the field), then whatever the command line
    gives explicitly (errors name the flag)."""
    from freeform.engine.io.encode import params_from_dict

    if source is None and getattr(a, "complex", None) and Source(complex=a.complex).is_file:
        source = a.complex
    p = params_from_dict(stored, Params(), source=source)
    if keeps_shape(a) and "boundary" not in stored:
        p = p.with_(boundary="shape")  # regions, points and centrepieces
    if getattr(a, "complex", None) == "region" and "layers" not in stored:
        # a region's boundary circles sit on its outline (its keep mask leaves out what is
        # not inside): the rosettes next to them are whole, and a second ring would strip
        # every narrow part of the region
        p = p.with_(layers=1)
    try:
        return p.with_(**values(Params, a))
    except ParameterError as e:  # Params names the field; the command line, the flag
        raise e.named(flag_names()) from None


def design_from_args(a: argparse.Namespace, src: Source | None = None) -> Design:
    """The plane's or the disk's design the options describe (a torus: one period)."""
    from freeform.engine.model import design_for
    from freeform.sources.load import load

    src = src or source_from_args(a)
    cx, stored = load(src)
    params = params_from_args(a, stored)
    check_geometry(a, cx, params, stored)
    try:
        d = design_for(cx, params)
    except ParameterError as e:
        if "no circle is kept" in str(e) and cx.keep is not None:
            deep = cx.topology.depth >= params.layers
            if deep.any() and not (deep & cx.keep).any():
                raise ParameterError(
                    f"{a.complex}: no circle is kept: complex.keep keeps none of the "
                    f"{int(deep.sum())} circles {params.layers} or more layers from the boundary"
                ) from None
        raise
    _check_rebuilt(a, src, d)
    return d


def _check_rebuilt(a: argparse.Namespace, src: Source, d) -> None:
    """A design file's recipe rebuilt: a note if its packing is not the file's (unless a flag
    asked for another packing)."""
    from freeform.engine.io.decode import rebuilt_check

    if not src.is_file or {"solver", "geometry", "boundary"} & set(values(Params, a)):
        return
    note = rebuilt_check(src.complex, d)
    if note is not None:
        a.__dict__.setdefault("notes", []).append(f"freeform: warning: {note}")


def check_geometry(a: argparse.Namespace, cx, params: Params, stored: dict) -> None:
    """The disk's maximal packing takes neither a torus nor the ``cs`` solver: refused before
    any work, naming whichever asked for it, the flag or the file's field."""
    if params.geometry not in DISK_GEOMETRIES:
        return
    given = values(Params, a)
    name = getattr(a, "complex", None) or "the complex"
    is_file = Source(complex=name).is_file

    def where(field: str, flag: str, value: str) -> str:
        if field in given or not is_file or field not in stored:
            return f"{flag} {value}"
        return f"{name}: {'params.' if field != 'geometry' else ''}{field} {value}"

    if cx.torus:
        raise ParameterError(
            f"{where('geometry', '--geometry', 'disk')}: {cut(name, 60)} is a torus, which has no "
            "maximal packing in the disk (use --geometry plane)"
        )
    if params.solver != "newton":
        raise ParameterError(
            f"{where('solver', '--solver', params.solver)}: the disk packing is solved by "
            "newton only"
        )


def sphere_design_from_args(a: argparse.Namespace, src: Source) -> SphereDesign | None:
    """The design on the sphere of a sphere source (a generator, or a file on the sphere) at the
    file's params and then the flags; None for a plane or disk source."""
    from freeform.engine.model import design_for
    from freeform.sources.load import sphere_source

    found = sphere_source(src)
    if found is None:
        return None
    sc, stored = found
    params = params_from_args(a, stored)
    if params.geometry != "plane":
        raise ParameterError(
            f"--geometry {params.geometry}: {src.complex} is a sphere complex, packed on the sphere"
        )
    d = design_for(sc, params)
    _check_rebuilt(a, src, d)
    return d


def summary(d: Design, look=None) -> str:
    """One line about a design: its rosettes and their orders, segments, motif fallbacks. With
    a ``look`` the rosettes are those it draws (its finish may pare some at the edge)."""
    ros = d.rosettes()
    if look is not None and not getattr(d, "is_globe", False):
        from freeform.render.scene.compose import pared

        p = pared(d.structure, look)
        if p is not None:
            drawn = set(p.rosettes.tolist())
            ros = [r for r in ros if r["vertex"] in drawn]
    orders = sorted({r["order"] for r in ros})
    span = f"{orders[0]}–{orders[-1]}" if len(orders) > 1 else f"{orders[0]}" if orders else "-"
    n, segs, broken = len(ros), len(d.geometry.seg_index), d.geometry.broken_fillers
    return (
        f"{plural(n, 'rosette')} ({'orders' if len(orders) > 1 else 'order'} {span}), "
        f"{plural(segs, 'segment')}, {plural(broken, 'filler')} used the fallback"
    )


def plural(n: int, word: str) -> str:
    """``1 rosette``, ``2 rosettes``.

    >>> plural(1, "design"), plural(0, "design")
    ('1 design', '0 designs')
    """
    return f"{n} {word}{'' if n == 1 else 's'}"


def _warn_euclidean_in_disk(d: Design) -> None:
    """A ``--geometry disk`` design the hyperbolic construction cannot draw (square and bowtie
    gadgets, barrels: docs/hyperbolic.md) is drawn with the plane's, in straight chords: say
    so rather than let a user take it for the hyperbolic one."""
    import sys

    s = d.structure
    if getattr(d.params, "geometry", None) != "disk" or getattr(s, "hyperbolic", True):
        return
    print(
        "freeform: warning: --geometry disk: this design's gadgets are drawn with the plane's "
        "construction (straight chords, θ measured in the picture), not the hyperbolic one; "
        "--geometry disk-euclidean says so explicitly",
        file=sys.stderr,
    )


def warn_design(d: Design, src: Source | None = None) -> None:
    """The warning lines of a finished design on stderr: fillers that fall back, and the parts
    of its region (a ``--complex region`` design, or a file that carries its region) that hold
    no rosette."""
    import sys

    import numpy as np

    from freeform.engine.pattern.fallbacks import warn_fallbacks

    warn_fallbacks(d)
    _warn_euclidean_in_disk(d)
    rings = getattr(getattr(d.structure, "complex", None), "region", None)
    if rings is None or getattr(d, "is_globe", False) or d.periodic:
        return
    from freeform.shapes.coverage import lost_warning
    from freeform.shapes.region import make_region

    where = (src.region or src.complex) if src is not None else ""
    line = lost_warning(d, make_region([np.asarray(r) for r in rings], where), where)
    if line is not None:
        print(f"freeform: warning: {line}", file=sys.stderr)


# ----------------------------------------------------------------------------- appearance


def add_look_options(p: argparse.ArgumentParser) -> None:
    """The appearance flags, one per ``Look`` field, generated from its metadata."""
    g = p.add_argument_group("appearance (widths in units of the median strand segment)")
    add_flags(g, Look, LOOK_FLAGS)


def look_from_args(a: argparse.Namespace) -> Look:
    """The look the appearance flags give (range-checked, one line naming the flag)."""
    try:
        return Look(**values(Look, a, LOOK_FLAGS))
    except ParameterError as e:  # Look names the field; the command line, the flag
        raise e.named(flag_names()) from None


def periodic_source(src: Source) -> bool | None:
    """Whether a generator makes a periodic design (a torus); None for a file (known once it
    is read)."""
    if src.is_file or src.complex not in GENERATORS:
        return None
    return GENERATORS[src.complex].kind == "torus"


def refuse_unused_look(a: argparse.Namespace, periodic: bool | None) -> None:
    """Appearance flags given that the design or the look cannot use are refused with the
    reason: ``--periods`` and ``--tile`` need a periodic design (``periodic``: None when not
    known yet), ``--frame`` goes with ``--finish frame``, ``--show-mode`` with ``--show``."""
    given = values(Look, a, LOOK_FLAGS)
    if periodic is False:
        for name in ("periods", "tile"):
            if name in given:
                raise ParameterError(
                    f"--{name} needs a periodic design (a torus complex, such as --complex "
                    "torus-hex); this one is drawn whole"
                )
    if "frame" in given and given.get("finish", Look().finish) != "frame":
        raise ParameterError("--frame shapes the frame of --finish frame: give that too")
    if "show_mode" in given and given.get("show", "none") == "none":
        raise ParameterError("--show-mode places the stages of --show: give --show too")


def look_for(look: Look, a: argparse.Namespace, geometry: str) -> Look:
    """The look with ``geometry``'s defaults for the flags not given (the disk's local band
    widths: render/style/look.py)."""
    from freeform.render.style.look import look_for_geometry

    return look_for_geometry(look, geometry, values(Look, a, LOOK_FLAGS))


# ----------------------------------------------------------------------------- animation


def animation_from_args(a: argparse.Namespace, exhibition: bool) -> Animation:
    """The animation of ``view`` and ``video``: the defaults (slower in an exhibition), then the
    flags given (``--tau-range``, ``--theta-range``, the periods, ``--waveform``, ``--still``)."""
    from freeform.engine.animation import EXHIBITION_ANIMATION, Animation

    anim = EXHIBITION_ANIMATION if exhibition else Animation()
    for name, flag in (("tau", "tau"), ("theta_deg", "theta")):
        m = getattr(anim, name)
        rng = getattr(a, f"{flag}_range")
        if rng is not None:
            lo, hi = _range(rng, f"--{flag}-range")
            m = replace(m, lo=lo, hi=hi)
        period = getattr(a, f"{flag}_period")
        if period is not None:
            m = replace(m, period_s=period)
        if a.waveform:
            m = replace(m, waveform=a.waveform)
        if a.still == flag:
            m = replace(m, enabled=False)
        anim = replace(anim, **{name: m})
    return anim.validated()


def _range(text: str, flag: str) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in text.split(":"))
    except ValueError:
        raise ParameterError(f"{flag}: expected A:B such as 0.7:0.9 (got {show(text)})") from None
    return a, b
