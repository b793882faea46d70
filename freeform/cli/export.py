"""``freeform export [design options] -o FILE.json``: the design file (docs/formats.md); a
sphere complex's design on the sphere, else the plane's or the disk's."""

from __future__ import annotations

import argparse
from pathlib import Path

from freeform.cli.args import (
    design_from_args,
    source_from_args,
    sphere_design_from_args,
    summary,
    warn_design,
)
from freeform.engine.errors import ParameterError, show
from freeform.engine.io.atomic import check_output


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``export`` subcommand."""
    e = subparsers.add_parser(
        "export", parents=[design_options], help="write the design file (JSON)"
    )
    e.add_argument(
        "-o",
        "--output",
        required=True,
        metavar="FILE.json",
        help="the design file (docs/formats.md): a recipe that rebuilds the design; "
        "FILE.json.gz compressed",
    )
    e.add_argument(
        "--with-geometry",
        action="store_true",
        help="also write the derived geometry (packing, polygons, rosettes, segments, strands, "
        "crossings) for other programs to read, in columns",
    )
    e.set_defaults(func=cmd_export)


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
    src = source_from_args(a)
    d = sphere_design_from_args(a, src) or design_from_args(a, src)
    origin = src.provenance()
    if src.is_file:  # where the design was first made, as its file says
        from freeform.engine.io.decode import file_source

        origin = file_source(src.complex) or origin
    atomic_write(out, encode(d, gz=gz, with_geometry=a.with_geometry, source=origin))
    print(f"wrote {out}: {summary(d)}")
    warn_design(d, src)
    return 0
