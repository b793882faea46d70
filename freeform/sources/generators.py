"""The generators: every complex that a name on the command line (``--complex NAME``) makes.

One :class:`Generator` per name, in :data:`GENERATORS`: the kind of surface it makes, the
:class:`~freeform.sources.source.Source` options it reads, its builder and a one-line doc. The
command line's ``--complex`` help and its unknown-generator error, the notes on options a
generator does not use, the viewer panel's list and the README's generator table (a test
compares the two) all come from this table, so a new generator is one entry here and a test.

Builders import the engine when they run: reading the table (``freeform --help``) costs nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from freeform.engine.errors import ParameterError

if TYPE_CHECKING:
    from freeform.sources.source import Source

#: kinds of surface a generator makes: a finite piece of the plane, a complex meant for the
#: Poincaré disk (``--geometry disk``), a triangulated torus (a periodic pattern, paper §6), a
#: triangulated sphere (drawn as a globe)
KINDS = ("plane", "disk", "torus", "sphere")


@dataclass(frozen=True)
class Generator:
    """One named generator of complexes."""

    name: str  # --complex NAME
    kind: str  # one of KINDS
    options: tuple[str, ...]  # the Source fields its builder reads
    build: Callable[[Source], Any]  # Source → Complex (a SphereComplex for the sphere kind)
    doc: str  # one line, for --help, the viewer and the README


# ----------------------------------------------------------------------------- builders


def _delaunay(o: Source):
    if not o.centres and not o.gadgets:
        from freeform.engine.complex.generators import delaunay

        return delaunay(o.points, o.seed, o.sampler)
    from freeform.shapes.make import make_delaunay

    return make_delaunay(o.points, o.seed, o.sampler, o.centres, o.gadgets).complex


def _region(o: Source):
    from freeform.shapes.make import make_region

    if not o.region:
        raise ParameterError("--complex region needs --region FILE.svg|FILE.json")
    made = make_region(
        o.region,
        spacing=o.spacing,
        points=o.points,
        density=o.density or None,
        grade=o.grade,
        centres=o.centres,
        gadgets=o.gadgets,
        boundary=o.boundary,
        seed=o.seed,
    )
    return made.complex


def _points(o: Source):
    from freeform.shapes.make import make_points

    if not o.points_file:
        raise ParameterError("--complex points needs --points-file FILE.csv|FILE.json")
    made = make_points(
        o.points_file, centres=o.centres, gadgets=o.gadgets, boundary=o.boundary, seed=o.seed
    )
    return made.complex


def _hex(o: Source):
    from freeform.engine.complex.generators import hex_lattice

    return hex_lattice(o.grid)


def _square(o: Source):
    from freeform.engine.complex.generators import square_lattice

    return square_lattice(o.grid, o.diagonals)


def _grid_gadgets(o: Source):
    from freeform.engine.complex.generators import grid_gadgets

    return grid_gadgets(o.grid, o.seed, o.gadget_probs)


def _bowtie_star(o: Source):
    from freeform.engine.complex.generators import bowtie_star

    gaps = o.gaps[0] if len(o.gaps) == 1 else list(o.gaps)
    return bowtie_star(o.bowties, gaps, o.rings)


def _heptagonal(o: Source):
    from freeform.engine.complex.hyperbolic import hyperbolic_triangulation

    return hyperbolic_triangulation(o.rings)


def _torus_hex(o: Source):
    from freeform.engine.complex.torus import torus_hex

    return torus_hex(o.grid)


def _torus_random(o: Source):
    from freeform.engine.complex.torus import torus_random

    return torus_random(o.points, o.seed, o.sampler)


def _sphere(o: Source):
    from freeform.engine.complex.sphere import sphere

    return sphere(o.points, o.seed)


def _icosphere(o: Source):
    from freeform.engine.complex.sphere import icosphere

    return icosphere(o.subdivisions)


# ----------------------------------------------------------------------------- the table

#: name → generator, in the order the command line's help and the viewer's menu list them
GENERATORS: dict[str, Generator] = {
    g.name: g
    for g in (
        Generator(
            "delaunay",
            "plane",
            ("points", "seed", "sampler", "centres", "gadgets"),
            _delaunay,
            "Delaunay triangulation of random points in the unit square (blue noise or uniform)",
        ),
        Generator(
            "region",
            "plane",
            ("region", "spacing", "points", "density", "grade", "centres", "gadgets", "seed"),
            _region,
            "a region (closed SVG paths, or JSON rings with holes) filled with blue-noise points",
        ),
        Generator(
            "points",
            "plane",
            ("points_file", "centres", "gadgets", "seed"),
            _points,
            "Delaunay triangulation of your points (a CSV or JSON file)",
        ),
        Generator(
            "hex",
            "plane",
            ("grid",),
            _hex,
            "triangular lattice: every interior vertex of degree 6, rosettes of order 12",
        ),
        Generator(
            "square",
            "plane",
            ("grid", "diagonals"),
            _square,
            "square grid with one diagonal per cell: rosettes of orders 8 and 16 (alternate)",
        ),
        Generator(
            "grid-gadgets",
            "plane",
            ("grid", "seed", "gadget_probs"),
            _grid_gadgets,
            "square grid, each cell a random diagonal, square gadget or bowtie gadget (paper §5)",
        ),
        Generator(
            "bowtie-star",
            "plane",
            ("bowties", "gaps", "rings"),
            _bowtie_star,
            "bowtie gadgets hung from one vertex: an odd-order centrepiece (paper §5)",
        ),
        Generator(
            "heptagonal",
            "disk",
            ("rings",),
            _heptagonal,
            "rings of degree-7 vertices around a centre: a hyperbolic complex for --geometry disk",
        ),
        Generator(
            "torus-hex",
            "torus",
            ("grid",),
            _torus_hex,
            "hexagonal triangulation of the torus: a wallpaper of order-12 rosettes (paper §6)",
        ),
        Generator(
            "torus-random",
            "torus",
            ("points", "seed", "sampler"),
            _torus_random,
            "periodic Delaunay triangulation of random points: a wallpaper (paper §6)",
        ),
        Generator(
            "sphere",
            "sphere",
            ("points", "seed"),
            _sphere,
            "convex hull of blue-noise points on the unit sphere: a globe",
        ),
        Generator(
            "icosphere",
            "sphere",
            ("subdivisions",),
            _icosphere,
            "icosahedron with each face cut into four K times: a globe",
        ),
    )
}


def options_of(name: str) -> tuple[str, ...]:
    """The Source options generator ``name`` reads (none for a file or an unknown name)."""
    g = GENERATORS.get(name)
    return g.options if g is not None else ()


def is_sphere_generator(name: str) -> bool:
    """Whether ``name`` is a generator of triangulated spheres (drawn as globes)."""
    g = GENERATORS.get(name)
    return g is not None and g.kind == "sphere"


def unknown_generator(name: str) -> ParameterError:
    """The one-line error for a ``--complex`` that names no generator and no file."""
    return ParameterError(
        f"--complex: unknown generator {name!r}; choose one of "
        f"{', '.join(sorted(GENERATORS))}, or give a .json file"
    )
