"""The command-line options of designs of any shape: bowtie-star's ``--gaps`` (its
``--rings`` is the heptagonal generator's flag, in cli/main.py), ``--gadgets`` for any complex,
``--region``, ``--points-file``, ``--spacing``,
``--density``, ``--grade`` and ``--centre``. They are source options (they shape the complex),
so, like ``--grid`` or ``--bowties``, they are written here by hand; ``--boundary`` is a
design parameter and comes from the Params metadata with the others (cli/main.py).
"""

from __future__ import annotations

import argparse

from freeform.sources import Source, parse_gaps

#: sources whose packing keeps the shape of their drawing unless --boundary says otherwise
SHAPED_SOURCES = ("region", "points")


def keeps_shape(a: argparse.Namespace) -> bool:
    """Whether the design packs with ``--boundary shape`` by default: regions and points, and
    designs with a centrepiece (whose X, Y are the drawing's coordinates, so the design must
    stay in them)."""
    return getattr(a, "complex", None) in SHAPED_SOURCES or bool(getattr(a, "centre", None))


def add_shape_flags(g, base: Source) -> None:
    """The flags, in the "design options" group ``g`` (and the icosphere's ``--subdivisions``)."""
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
    g.add_argument(
        "--gadgets",
        default=None,
        metavar="S,B",
        help="chances that each suitable quad of two triangles becomes a square / bowtie "
        "gadget, in any complex with coordinates (e.g. 0.1,0.1)",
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


def shape_options(a: argparse.Namespace, base: Source) -> dict:
    """The shaped-design source options: regions, points files, centrepieces, gadgets (absent
    on namespaces made by older callers)."""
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
        subdivisions=get("subdivisions") if get("subdivisions") is not None else base.subdivisions,
    )
