"""Where a complex comes from: a generator name with its options, or a file.

This is the `--complex NAME|FILE.json` contract of the command line, shared by the viewer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from freeform.engine.complex import generators, hyperbolic, sphere, torus
from freeform.engine.complex.triangulation import Complex
from freeform.engine.errors import ParameterError
from freeform.engine.io.encode import read_file
from freeform.engine.limits import check

#: generator name → (function, the options it uses)
GENERATORS: dict[str, tuple[Any, tuple[str, ...]]] = {
    "delaunay": (lambda o: _delaunay(o), ("points", "seed", "sampler", "centres", "gadgets")),
    # a region filled with a design, and the user's own points (freeform/shapes)
    "region": (
        lambda o: _region(o),
        ("region", "spacing", "points", "density", "grade", "centres", "gadgets", "seed"),
    ),
    "points": (lambda o: _points(o), ("points_file", "centres", "gadgets", "seed")),
    "hex": (lambda o: generators.hex_lattice(o.grid), ("grid",)),
    "square": (lambda o: generators.square_lattice(o.grid, o.diagonals), ("grid", "diagonals")),
    "grid-gadgets": (
        lambda o: generators.grid_gadgets(o.grid, o.seed, o.gadget_probs),
        ("grid", "seed", "gadget_probs"),
    ),
    "bowtie-star": (
        lambda o: generators.bowtie_star(o.bowties, _gaps(o), o.rings),
        ("bowties", "gaps", "rings"),
    ),
    "heptagonal": (lambda o: hyperbolic.hyperbolic_triangulation(o.rings), ("rings",)),
    "torus-hex": (lambda o: torus.torus_hex(o.grid), ("grid",)),
    "torus-random": (
        lambda o: torus.torus_random(o.points, o.seed, o.sampler),
        ("points", "seed", "sampler"),
    ),
}

#: generators of triangulated spheres: packed by engine.packing.sphere and drawn as globes
#: (render, view, video: ``is_sphere`` / ``load_globe``), kept apart from GENERATORS (the plane's)
SPHERE_GENERATORS: dict[str, tuple[Any, tuple[str, ...]]] = {
    "sphere": (lambda o: sphere.sphere(o.points, o.seed), ("points", "seed")),
    "icosphere": (lambda o: sphere.icosphere(o.subdivisions), ("subdivisions",)),
}


@dataclass(frozen=True)
class Source:
    """A complex source: a generator and its options, or a file path."""

    complex: str = "delaunay"
    points: int = 300
    seed: int = 1
    sampler: str = "blue"
    grid: tuple[int, int] = (12, 12)
    diagonals: str = "alternate"
    gadget_probs: tuple[float, float, float] = generators.GADGET_PROBS
    bowties: int = 5
    subdivisions: int = 2  # icosphere
    rings: int = 5  # heptagonal; bowtie-star: rings of ordinary vertices around it
    gaps: tuple[int, ...] = (0,)  # bowtie-star: plain ring vertices after each bowtie
    # (freeform/shapes): regions, points files, centrepieces, gadgets anywhere
    region: str = ""  # --region FILE.svg|FILE.json
    points_file: str = ""  # --points-file FILE.csv|FILE.json
    spacing: float | None = None  # --spacing S (else about --points points)
    density: str = ""  # --density FILE.png
    grade: float = 1.0  # --grade R
    centres: tuple[str, ...] = ()  # --centre X,Y:ORDER, as written
    gadgets: tuple[float, float] | None = None  # --gadgets S,B
    boundary: str = "shape"  # the packing a region's keep mask is computed for

    @property
    def is_file(self) -> bool:
        """A generator name always means the generator, even if a file of that name exists."""
        if self.complex in GENERATORS:
            return False
        return self.complex.lower().endswith(".json") or Path(self.complex).is_file()

    def describe(self) -> str:
        if self.is_file:
            return self.complex
        _, used = GENERATORS.get(self.complex, (None, ()))
        given = [k for k in used if getattr(self, k) not in (None, "", ())]
        opts = ", ".join(f"{k}={_show(getattr(self, k))}" for k in given)
        return f"{self.complex}({opts})"


def _show(v) -> str:
    if isinstance(v, tuple) and len(v) == 2 and all(isinstance(x, int) for x in v):
        return f"{v[0]}x{v[1]}"  # a grid
    if isinstance(v, tuple):
        return ",".join(f"{x:g}" if isinstance(x, float) else str(x) for x in v) or "none"
    return str(v)


def load(src: Source) -> tuple[Complex, dict[str, Any]]:
    """The complex of a source and the params stored with it (files only; else {})."""
    if src.is_file:
        if src.centres:
            raise ParameterError(
                f"--centre: not available for a complex file ({src.complex}); use delaunay, "
                "region or points"
            )
        cx, stored = read_file(src.complex)
        return _placed(cx, src), stored
    if src.complex in SPHERE_GENERATORS:
        raise ParameterError(
            f"--complex {src.complex}: a sphere complex makes a globe (freeform render, view, "
            "video); this takes plane and disk complexes"
        )
    if src.complex not in GENERATORS:
        names = ", ".join(sorted(GENERATORS))
        raise ParameterError(
            f"--complex: unknown generator {src.complex!r}; choose one of "
            f"{names}, or give a .json file"
        )
    fn, used = GENERATORS[src.complex]
    check_sizes(src, used)
    if src.centres and "centres" not in used:
        raise ParameterError(
            f"--centre: not available for --complex {src.complex}; use delaunay, region or points"
        )
    cx = fn(src)
    return (cx if "gadgets" in used else _placed(cx, src)), {}


def _placed(cx: Complex, src: Source) -> Complex:
    """--gadgets S,B on any other complex (a file, a lattice): placed after it is made."""
    if not src.gadgets:
        return cx
    from freeform.engine.complex.random_gadgets import place_gadgets

    return place_gadgets(cx, *src.gadgets, seed=src.seed)


def _delaunay(o: Source) -> Complex:
    if not o.centres and not o.gadgets:
        return generators.delaunay(o.points, o.seed, o.sampler)
    from freeform.shapes.make import make_delaunay

    return make_delaunay(o.points, o.seed, o.sampler, o.centres, o.gadgets).complex


def _region(o: Source) -> Complex:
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


def _points(o: Source) -> Complex:
    from freeform.shapes.make import make_points

    if not o.points_file:
        raise ParameterError("--complex points needs --points-file FILE.csv|FILE.json")
    made = make_points(
        o.points_file, centres=o.centres, gadgets=o.gadgets, boundary=o.boundary, seed=o.seed
    )
    return made.complex


def _gaps(o: Source):
    return o.gaps[0] if len(o.gaps) == 1 else list(o.gaps)


def parse_gaps(text: str) -> tuple[int, ...]:
    """'G' or 'G1,G2,...' → plain ring vertices after each bowtie (bowtie-star)."""
    try:
        g = tuple(int(x) for x in text.split(","))
    except ValueError:
        g = ()
    if not g:
        raise ParameterError(f"--gaps: expected G or G1,G2,... such as 1 or 0,2,0 (got {text!r})")
    return g


def load_sphere(src: Source) -> sphere.SphereComplex:
    """The triangulated sphere of a sphere generator (``sphere``, ``icosphere``)."""
    if src.complex not in SPHERE_GENERATORS:
        names = ", ".join(sorted(SPHERE_GENERATORS))
        raise ParameterError(f"--complex: {src.complex!r} is not a sphere generator ({names})")
    fn, used = SPHERE_GENERATORS[src.complex]
    check_sizes(src, used)
    return fn(src)


def is_sphere(src: Source) -> bool:
    """Whether a source is a triangulated sphere (the drawing commands draw it as a globe): a
    sphere generator, or a file on the sphere (``engine.io.sphere.is_sphere_data``). A
    file that cannot be read is left to the reader that reports it."""
    if src.complex in SPHERE_GENERATORS:
        return True
    if not src.is_file:
        return False
    from freeform.engine.io.decode import loads, read_bytes
    from freeform.engine.io.sphere import is_sphere_data

    try:
        data = loads(read_bytes(Path(src.complex)), src.complex)
    except Exception:  # noqa: BLE001 - the ordinary reader names what is wrong
        return False
    return is_sphere_data(data)


def load_any(src: Source) -> tuple[Complex | sphere.SphereComplex, dict[str, Any]]:
    """``load`` for the viewer, which draws spheres too: a sphere source's triangulated sphere
    and its file's params (a generator: none), else the plane or disk complex and its params."""
    if not is_sphere(src):
        return load(src)
    if not src.is_file:
        return load_sphere(src), {}
    from freeform.engine.io.decode import loads, read_bytes
    from freeform.engine.io.sphere import parse_sphere

    return parse_sphere(loads(read_bytes(Path(src.complex)), src.complex), src.complex)


def load_globe(src: Source) -> sphere.SphereComplex:
    """The triangulated sphere of a sphere source (``is_sphere``): a generator or a file."""
    return load_any(src)[0]


def check_sizes(src: Source, used: tuple[str, ...]) -> None:
    """The user-facing size limits (engine/limits.py), checked before a generator allocates.
    The generators themselves take any size (the benchmarks pack a million circles)."""
    if "points" in used:
        check("points", src.points, "--points")
    k = src.subdivisions
    if "subdivisions" in used and isinstance(k, int) and 0 <= k <= 8:  # 10·4^K + 2 vertices
        check("points", 10 * 4**k + 2, f"--subdivisions {k}")
    if "grid" in used:
        w, h = src.grid
        check("grid_cells", int(w) * int(h), f"--grid {w}x{h}")
    if "bowties" in used:
        check("bowties", src.bowties, "--bowties")
    if "rings" in used and "bowties" in used:  # bowtie-star: about R·(3R + 4K) vertices
        check("points", src.rings * (3 * src.rings + 4 * src.bowties), f"--rings {src.rings}")


def parse_grid(text: str) -> tuple[int, int]:
    """'WxH' → (W, H)."""
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise ParameterError(f"--grid: expected WxH such as 12x8 (got {text!r})") from None


def parse_probs(text: str) -> tuple[float, float, float]:
    """'DIAG,SQUARE,BOWTIE' → three chances (checked by the generator)."""
    try:
        p = tuple(float(x) for x in text.split(","))
    except ValueError:
        p = ()
    if len(p) != 3:
        raise ParameterError(
            f"--gadget-probs: expected three numbers DIAG,SQUARE,BOWTIE such as 0.4,0.3,0.3 "
            f"(got {text!r})"
        )
    return p


def export_sphere(a, src: Source, params_from_args):
    """``freeform export`` of a sphere: the :class:`SphereDesign` of a sphere
    generator or of a file on the sphere (``"geometry": "sphere"``, or a complex with
    ``"sphere": true``) at the file's params and then the flags (``params_from_args(a,
    stored)``), else None (a plane or disk complex, for :func:`load`). Only ``export`` takes
    spheres here; the drawing commands have their own gate."""
    from freeform.engine.model import design_for

    if src.complex in SPHERE_GENERATORS:
        sc, stored = load_sphere(src), {}
    elif not src.is_file:
        return None
    else:
        from freeform.engine.io.decode import loads, read_bytes
        from freeform.engine.io.sphere import is_sphere_data, parse_sphere

        data = loads(read_bytes(Path(src.complex)), src.complex)
        if not is_sphere_data(data):
            return None
        sc, stored = parse_sphere(data, src.complex)
    if src.centres or src.gadgets:
        flag = "--centre" if src.centres else "--gadgets"
        raise ParameterError(f"{flag}: not available for a sphere complex ({src.complex})")
    params = params_from_args(a, stored)
    if params.geometry != "plane":
        raise ParameterError(
            f"--geometry {params.geometry}: {src.complex} is a sphere complex, packed on the sphere"
        )
    return design_for(sc, params)
