"""The generators: every complex that a name on the command line (``--complex NAME``) makes.

One :class:`Generator` per name, in :data:`GENERATORS`: the kind of surface it makes, the
:class:`Source` options it reads, its builder and a one-line doc. A :class:`Source` is what a user
asks for: a generator's name with its options, or a file. The command line's ``--complex`` help and
its unknown-generator error, the notes on options a generator does not use, the viewer panel's list
and the README's generator table (a test compares the two) all come from this table, so a new
generator is one entry here and a test.

Builders import the engine when they run: reading the table (``freeform --help``) costs nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from freeform.engine.errors import ParameterError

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


@dataclass(frozen=True)
class Source:
    """A complex source: a generator and its options, or a file path (``complex``). Each
    generator reads some of the options (``GENERATORS[name].options``); the command line's
    design options and ``freeform.design``'s keyword arguments have these names."""

    complex: str = "delaunay"
    points: int | None = 300  # None: the generator's own choice (a region: its auto spacing)
    seed: int = 1
    sampler: str = "blue"
    aspect: float | None = None  # delaunay: width over height of its rectangle (None: a square)
    grid: tuple[int, int] = (12, 12)
    diagonals: str = "alternate"
    # grid-gadgets' chances of a diagonal, a square, a bowtie: the engine's GADGET_PROBS, written
    # out so that reading the options (freeform --help) needs no scipy (a test compares them)
    gadget_probs: tuple[float, float, float] = (0.4, 0.3, 0.3)
    bowties: int = 5
    subdivisions: int = 2  # icosphere
    rings: int = 5  # heptagonal; bowtie-star: rings of ordinary vertices around it
    tiling: tuple[int, int] = (7, 3)  # regular: the tessellation {p, q}
    gaps: tuple[int, ...] = (0,)  # bowtie-star: plain ring vertices after each bowtie
    order: int = 20  # web: the centre's rosette order
    # (freeform/shapes): regions, points files, centrepieces, gadgets anywhere
    region: str = ""  # --region FILE.svg|FILE.json
    points_file: str = ""  # --points-file FILE.csv|FILE.json
    spacing: float | None = None  # --spacing S (else about --points points)
    density: str = ""  # --density FILE.png
    grade: float = 1.0  # --grade R
    centres: tuple[str, ...] = ()  # --centre X,Y:ORDER, as written
    gadgets: tuple[float, float] | None = None  # --gadgets S,B
    boundary: str = "shape"  # the packing a region's keep mask is computed for
    #: --symmetry: exact rosette symmetry cN|dN (delaunay, region), or a wallpaper group p4, p6m,
    #: ... (torus-random)
    symmetry: str = ""

    @property
    def is_file(self) -> bool:
        """A generator name always means the generator, even if a file of that name exists."""
        if self.complex in GENERATORS:
            return False
        return self.complex.lower().endswith(".json") or Path(self.complex).is_file()

    def provenance(self) -> dict:
        """Where a design came from, for its design file: the generator and the options it reads
        (JSON values), or the file it was read from."""
        from freeform.version import __version__

        if self.is_file:
            return {"file": self.complex, "program": f"freeform {__version__}"}
        opts = {}
        for k in options_of(self.complex):
            v = getattr(self, k)
            if v in (None, "", ()):
                continue
            opts[k] = list(v) if isinstance(v, tuple) else v
        return {"generator": self.complex, "options": opts, "program": f"freeform {__version__}"}

    def describe(self) -> str:
        """``delaunay(points=300, seed=1, sampler=blue)``: the generator and the options it
        reads; a file's name."""
        if self.is_file:
            return self.complex
        used = options_of(self.complex)
        given = [k for k in used if getattr(self, k) not in (None, "", ())]
        opts = ", ".join(f"{k}={_show(getattr(self, k))}" for k in given)
        return f"{self.complex}({opts})"


def _show(v) -> str:
    if isinstance(v, tuple) and len(v) == 2 and all(isinstance(x, int) for x in v):
        return f"{v[0]}x{v[1]}"  # a grid
    if isinstance(v, tuple):
        return ",".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) or "none"
    return str(v)


# ----------------------------------------------------------------------------- builders


def _delaunay(o: Source):
    if o.symmetry:
        from freeform.shapes.make import make_symmetric_delaunay

        return make_symmetric_delaunay(
            o.points, o.seed, o.sampler, o.symmetry, o.centres, o.gadgets, o.aspect
        )
    if not o.centres and not o.gadgets:
        from freeform.engine.complex.generators import delaunay

        return delaunay(o.points, o.seed, o.sampler, o.aspect)
    from freeform.shapes.make import make_delaunay

    return make_delaunay(o.points, o.seed, o.sampler, o.centres, o.gadgets, o.aspect).complex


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
        symmetry=o.symmetry,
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


def _decagonal(o: Source):
    from freeform.engine.complex.decagonal import decagonal

    return decagonal(o.grid)


def _bowtie_star(o: Source):
    from freeform.engine.complex.generators import bowtie_star

    gaps = o.gaps[0] if len(o.gaps) == 1 else list(o.gaps)
    return bowtie_star(o.bowties, gaps, o.rings)


def _web(o: Source):
    from freeform.engine.complex.web import web

    return web(o.order, o.rings)


def _regular(o: Source):
    from freeform.engine.complex.regular import regular_tessellation

    return regular_tessellation(o.tiling[0], o.tiling[1], o.rings)


def _heptagonal(o: Source):
    from freeform.engine.complex.hyperbolic import hyperbolic_triangulation

    return hyperbolic_triangulation(o.rings)


def _torus_hex(o: Source):
    from freeform.engine.complex.torus import torus_hex

    return torus_hex(o.grid)


def _torus_random(o: Source):
    from freeform.engine.complex.torus import torus_random

    return torus_random(o.points, o.seed, o.sampler, o.symmetry)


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
            ("points", "seed", "sampler", "aspect", "centres", "gadgets", "symmetry"),
            _delaunay,
            "Delaunay triangulation of random points in the unit square or an --aspect rectangle "
            "(blue noise or uniform)",
        ),
        Generator(
            "region",
            "plane",
            (
                "region",
                "spacing",
                "points",
                "density",
                "grade",
                "centres",
                "gadgets",
                "seed",
                "symmetry",
            ),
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
            "decagonal",
            "plane",
            ("grid",),
            _decagonal,
            "a bowtie gadget in every grid cell, all one way: the classical decagonal pattern, "
            "freeform (paper §6)",
        ),
        Generator(
            "bowtie-star",
            "plane",
            ("bowties", "gaps", "rings"),
            _bowtie_star,
            "bowtie gadgets hung from one vertex: an odd-order centrepiece (paper §5)",
        ),
        Generator(
            "web",
            "plane",
            ("order", "rings"),
            _web,
            "a centre of the chosen order in rings of as many vertices: the web-like "
            "sub-complex (paper §8)",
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
            ("points", "seed", "sampler", "symmetry"),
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
        Generator(
            "regular",
            "disk",
            ("tiling", "rings"),
            _regular,
            "a patch of the regular tessellation {p,q} (--tiling P,Q), tiles fanned from their "
            "centres, with its regular packing: congruent rosettes for --geometry disk",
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
    """The one-line error for a ``--complex`` that names no generator and no file: the nearest
    generator's name, or that a file name names no file."""
    import difflib

    if Path(name).suffix:  # a file's name, and no such file
        return ParameterError(f"--complex {name}: no such file (a design or complex file, .json)")
    near = difflib.get_close_matches(name, list(GENERATORS), n=1)
    hint = f"did you mean {near[0]}? " if near else ""
    return ParameterError(
        f"--complex: unknown generator {name!r}; {hint}choose one of "
        f"{', '.join(sorted(GENERATORS))}, or give a .json file"
    )
