"""`freeform gallery -o DIR [--quick] [--only ID[,ID...]]`: the paper's figures that the method
makes, each as PNG and SVG, with DIR/index.html giving the paper's figure, a caption, the exact
command that makes it and the numbers measured (freeform/gallery/).

DIR must be new, empty or a gallery made before: a folder holding any other file is refused,
so nothing but the gallery's own files is ever overwritten.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from freeform.cli.progress import add_progress_flags


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``gallery`` subcommand (it takes no design options: its designs are the paper's)."""
    g = subparsers.add_parser(
        "gallery",
        help="regenerate the paper's figures (PNG, SVG) with an index page",
        description=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    g.add_argument("-o", "--output", required=True, metavar="DIR", help="the gallery's folder")
    g.add_argument("--quick", action="store_true", help="small designs and pictures (for CI)")
    g.add_argument(
        "--only", metavar="ID[,ID...]", help="make only these figures (the index keeps the rest)"
    )
    add_progress_flags(g)
    g.set_defaults(func=cmd_gallery)


def cmd_gallery(a: argparse.Namespace) -> int:
    from freeform.cli.args import flag_names
    from freeform.gallery.make import make_gallery

    only = [s.strip() for s in a.only.split(",") if s.strip()] if a.only else None
    say = (lambda line: None) if a.quiet else print  # noqa: E731
    made = make_gallery(Path(a.output), a.quick, flag_names(), only, say)
    print(f"wrote {Path(a.output) / 'index.html'}: {len(made)} figures")
    return 0
