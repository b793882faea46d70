"""Where a complex comes from: a generator name with its options, or a file.

This is the `--complex NAME|FILE.json` contract of the command line, shared by the viewer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .engine import generators, torus
from .engine.complex import Complex
from .engine.designfile import read_file
from .engine.errors import ParameterError
from .engine.limits import check

#: generator name → (function, the options it uses)
GENERATORS: dict[str, tuple[Any, tuple[str, ...]]] = {
    "delaunay": (
        lambda o: generators.delaunay(o.points, o.seed, o.sampler),
        ("points", "seed", "sampler"),
    ),
    "hex": (lambda o: generators.hex_lattice(o.grid), ("grid",)),
    "square": (lambda o: generators.square_lattice(o.grid, o.diagonals), ("grid", "diagonals")),
    "grid-gadgets": (
        lambda o: generators.grid_gadgets(o.grid, o.seed, o.gadget_probs),
        ("grid", "seed", "gadget_probs"),
    ),
    "bowtie-star": (lambda o: generators.bowtie_star(o.bowties), ("bowties",)),
    "torus-hex": (lambda o: torus.torus_hex(o.grid), ("grid",)),
    "torus-random": (
        lambda o: torus.torus_random(o.points, o.seed, o.sampler),
        ("points", "seed", "sampler"),
    ),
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
        opts = ", ".join(f"{k}={_show(getattr(self, k))}" for k in used)
        return f"{self.complex}({opts})"


def _show(v) -> str:
    if isinstance(v, tuple) and len(v) == 3:
        return ",".join(f"{x:g}" for x in v)
    return f"{v[0]}x{v[1]}" if isinstance(v, tuple) else str(v)


def load(src: Source) -> tuple[Complex, dict[str, Any]]:
    """The complex of a source and the params stored with it (files only; else {})."""
    if src.is_file:
        return read_file(src.complex)
    if src.complex not in GENERATORS:
        names = ", ".join(sorted(GENERATORS))
        raise ParameterError(
            f"--complex: unknown generator {src.complex!r}; choose one of "
            f"{names}, or give a .json file"
        )
    fn, used = GENERATORS[src.complex]
    check_sizes(src, used)
    return fn(src), {}


def check_sizes(src: Source, used: tuple[str, ...]) -> None:
    """The user-facing size limits (engine/limits.py), checked before a generator allocates.
    The generators themselves take any size (the benchmarks pack a million circles)."""
    if "points" in used:
        check("points", src.points, "--points")
    if "grid" in used:
        w, h = src.grid
        check("grid_cells", int(w) * int(h), f"--grid {w}x{h}")
    if "bowties" in used:
        check("bowties", src.bowties, "--bowties")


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
