"""``freeform bench [--json FILE] [--quick]``: the benchmarks (freeform/bench), with the viewer's
own sections (freeform/viewer/bench) passed in: the benchmarks sit below the viewer."""

from __future__ import annotations

import argparse

from freeform.engine.io.atomic import check_output


def add_command(
    subparsers: argparse._SubParsersAction, design_options: argparse.ArgumentParser
) -> None:
    """Add the ``bench`` subcommand (it takes no design options)."""
    b = subparsers.add_parser("bench", help="run the benchmarks")
    b.add_argument("--json", metavar="FILE", help="also write the results as JSON")
    b.add_argument("--quick", action="store_true", help="smaller sizes (for smoke tests)")
    b.add_argument(
        "--gpu",
        action="store_true",
        help="only the frame rows: the viewer's drawing at 720p, 1080p and 4K, headless "
        "(EGL: the GPU's driver where there is one; scripts/gpu_bench.sh), and its window's "
        "rows where there is a display",
    )
    b.set_defaults(func=cmd_bench)


def cmd_bench(a: argparse.Namespace) -> int:
    from freeform.bench.run import run_bench
    from freeform.viewer.bench.sections import SECTIONS as VIEWER_SECTIONS

    if a.json:
        check_output(a.json, "--json")
    only = ("frame", "viewer") if a.gpu else None
    return run_bench(a.quick, a.json, VIEWER_SECTIONS, only)
