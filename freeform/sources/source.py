"""Where a complex comes from: a generator name with its options, or a file (``--complex
NAME|FILE.json``), as one frozen record shared by the command line and the viewer."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from freeform.sources.generators import GENERATORS, options_of


@dataclass(frozen=True)
class Source:
    """A complex source: a generator and its options, or a file path."""

    complex: str = "delaunay"
    points: int = 300
    seed: int = 1
    sampler: str = "blue"
    grid: tuple[int, int] = (12, 12)
    diagonals: str = "alternate"
    # grid-gadgets' chances of a diagonal, a square, a bowtie: the engine's GADGET_PROBS, written
    # out so that reading the options (freeform --help) needs no scipy (a test compares them)
    gadget_probs: tuple[float, float, float] = (0.4, 0.3, 0.3)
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
