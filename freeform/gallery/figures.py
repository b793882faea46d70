"""The figure table: every figure of the paper that the method makes, as the options that make it.

One :class:`Figure` per picture, in the paper's order. A figure is one of four kinds:

- ``render``: a design drawn by ``freeform render`` with its ``options`` (the library's option
  names, which are the command line's: ``points``, ``theta_deg``, ``style``, ``show``, ...);
- ``sweep``: ``freeform quality`` with the same options and ``--tau-sweep``, its plot the picture;
- ``regular`` and ``offset``: the paper's §7 alternatives to the scaled patch (regular polygons in
  the circles, cyclic polygons offset inward), drawn by the gallery itself from
  ``engine.quality`` (the command that makes them is ``freeform gallery --only ID``);
- ``tuned``: a design from a complex file the gallery writes first (the hand-tuned centrepiece:
  the tuning lives in the complex file, ``complex.rosettes``).

``quick`` holds the options that ``--quick`` changes (smaller designs and pictures, for CI).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

KINDS = ("render", "sweep", "regular", "offset", "tuned")
#: the side of a picture, in pixels, full and quick
SIZE, QUICK_SIZE = 1200, 360
#: the τ sweep: full and quick (A, B, STEP)
SWEEP, QUICK_SWEEP = (0.6, 0.95, 0.005), (0.6, 0.95, 0.025)
#: the file the tuned figure reads, written into the gallery's folder
TUNED_FILE = "centrepiece-16.json"

#: the designs most figures share: blue-noise Delaunay points (the paper's generative designs)
_POINTS = {"points": 200, "seed": 7}
_QUICK_POINTS = {"points": 100}
#: the stage panels draw the whole complex: every circle's polygon (--layers 1, --finish none)
_PANEL = {**_POINTS, "layers": 1, "finish": "none", "show_mode": "instead", "style": "lines"}


@dataclass(frozen=True)
class Figure:
    """One picture of the gallery."""

    id: str  # the files' stem: ID.png, ID.svg
    paper: str  # the paper's figure (its LaTeX label) and section
    caption: str
    kind: str  # one of KINDS
    options: dict[str, Any] = field(default_factory=dict)  # design and look options
    quick: dict[str, Any] = field(default_factory=dict)  # what --quick changes

    def options_for(self, quick: bool) -> dict[str, Any]:
        """The figure's options, with the quick ones when ``quick``."""
        return {**self.options, **self.quick} if quick else dict(self.options)


FIGURES: tuple[Figure, ...] = (
    Figure(
        "overview-complex",
        "Fig. overview (a), §4.1",
        "The input: a complex, here the Delaunay triangulation of blue-noise points.",
        "render",
        {**_PANEL, "show": "complex"},
        _QUICK_POINTS,
    ),
    Figure(
        "overview-packing",
        "Fig. overview (b), §4.2",
        "Its circle packing: one circle per vertex, tangent along every edge of the complex.",
        "render",
        {**_PANEL, "show": "packing", "margin": 0.12},  # the boundary circles reach out
        _QUICK_POINTS,
    ),
    Figure(
        "overview-patch",
        "Fig. overview (c), Fig. freeform-patch, §4.3",
        "The patch: a cyclic polygon in every circle scaled by τ = 0.8, and three filler "
        "pentagons in every gap between three circles.",
        "render",
        {**_PANEL, "show": "patch"},
        _QUICK_POINTS,
    ),
    Figure(
        "overview-motifs",
        "Fig. overview (d), Fig. motif-construction, §4.4",
        "The motifs: a wheel star in every cyclic polygon, PIC in every filler, pared to whole "
        "rosettes away from the boundary.",
        "render",
        {**_POINTS, "style": "lines"},
        _QUICK_POINTS,
    ),
    Figure(
        "overview-styled",
        "Fig. overview (e), §4.4",
        "The same design interlaced and filled.",
        "render",
        {**_POINTS, "style": "interlaced"},
        _QUICK_POINTS,
    ),
    Figure(
        "circle-selection",
        "Fig. circle-selection, §7",
        "Every circle with a polygon kept (--layers 1, --finish none): the circles at the "
        "boundary distort their rosettes, which is why the design drops its outer layers.",
        "render",
        {**_POINTS, "layers": 1, "finish": "none", "style": "filled"},
        _QUICK_POINTS,
    ),
    Figure(
        "tau-sweep",
        "Fig. scale-factor (inset), §7",
        "The mean deviation of the drawn pentagons from the regular pentagon against τ, with "
        "the motif fallback count: least near τ = 0.8, and much larger outside (0.7, 0.9).",
        "sweep",
        dict(_POINTS),
        _QUICK_POINTS,
    ),
    *(
        Figure(
            f"deviation-tau-{tau}",
            "Fig. scale-factor (a), §7",
            f"Fillers coloured by their deviation from regularity (green regular, red far), "
            f"cyclic polygons scaled by τ = {tau}.",
            "render",
            {**_POINTS, "tau": tau, "style": "deviation"},
            _QUICK_POINTS,
        )
        for tau in (0.7, 0.8, 0.9)
    ),
    Figure(
        "offset-patch",
        "Fig. scale-factor (b), §7",
        "Cyclic polygons offset inward by one distance (the best for this design) instead of "
        "scaled, coloured by deviation as in (a): the pentagons between circles of different "
        "sizes suffer most.",
        "offset",
        dict(_POINTS),
        _QUICK_POINTS,
    ),
    Figure(
        "regular-polygons",
        "§7 \u201cCyclic vs. regular polygons\u201d (inset)",
        "Regular polygons fitted to the cyclic ones and centred on their circles, at τ = 0.8 on "
        "uniform points: perfect stars, but distorted fillers, some no longer convex.",
        "regular",
        {**_POINTS, "sampler": "uniform"},
        _QUICK_POINTS,
    ),
    Figure(
        "cyclic-polygons",
        "§7 \u201cCyclic vs. regular polygons\u201d",
        "The same uniform points with the method's cyclic polygons, for comparison.",
        "render",
        {**_POINTS, "sampler": "uniform", "style": "deviation"},
        _QUICK_POINTS,
    ),
    Figure(
        "square-gadget",
        "Fig. square-gadget, §5",
        "Square gadgets: a degree-4 vertex's circle removed and its hole re-tiled with four "
        "pentagons; each gives a squarish region with an octagon among four rosettes.",
        "render",
        {"complex": "grid-gadgets", "grid": (6, 6), "gadget_probs": (0.5, 0.5, 0.0), "seed": 3},
        {"grid": (4, 4)},
    ),
    Figure(
        "square-gadget-patch",
        "Fig. square-gadget (c), §5",
        "Their patch: where a square gadget removed a circle, four pentagons meet at one "
        "point between four polygons.",
        "render",
        {
            "complex": "grid-gadgets",
            "grid": (6, 6),
            "gadget_probs": (0.5, 0.5, 0.0),
            "seed": 3,
            "show": "patch",
            "show_mode": "instead",
        },
        {"grid": (4, 4)},
    ),
    Figure(
        "bowtie-gadget",
        "Fig. bowtie-gadget, §5",
        "Bowtie gadgets' patch: two adjacent degree-4 circles removed, their hole re-tiled with "
        "four pentagons and a barrel hexagon, and the polygons beside it of odd size.",
        "render",
        {
            "complex": "grid-gadgets",
            "grid": (6, 6),
            "gadget_probs": (0.5, 0.0, 0.5),
            "seed": 3,
            "show": "patch",
            "show_mode": "instead",
        },
        {"grid": (4, 4)},
    ),
    Figure(
        "odd-orders",
        "§5 (insets: odd orders, perfect X)",
        "Five bowties hung from one vertex: a 15-fold rosette (any odd number of bowties "
        "gives an odd order), its neighbours of odd orders too; the bowties' barrels are thin, "
        "so their crossing lines become a perfect X.",
        "render",
        {"complex": "bowtie-star", "bowties": 5, "rings": 4, "style": "interlaced"},
        {"rings": 3},
    ),
    Figure(
        "grid-gadgets",
        "Fig. grid-gadgets, §5",
        "A square grid, every cell split at random by a diagonal, a square gadget or a bowtie "
        "gadget.",
        "render",
        {"complex": "grid-gadgets", "grid": (12, 12), "seed": 1, "style": "interlaced"},
        {"grid": (6, 6)},
    ),
    Figure(
        "decagonal-complex",
        "Fig. freeform-classical (left), §6",
        "A periodic arrangement of bowtie gadgets: a bowtie in every cell of a square grid, all "
        "along one diagonal (drawn on its packing's centres, whose lattice is rhombic).",
        "render",
        {
            "complex": "decagonal",
            "grid": (9, 9),
            "show": "complex",
            "show_mode": "instead",
            "finish": "none",
            "layers": 1,
        },
        {"grid": (6, 6)},
    ),
    Figure(
        "decagonal",
        "Fig. freeform-classical (right), Fig. hankins-method (a), §6",
        "Its design: the classical pattern of decagons, pentagons and barrel hexagons, made "
        "freeform (every rosette 10-fold, their sizes drifting across the finite piece).",
        "render",
        {"complex": "decagonal", "grid": (9, 9), "style": "interlaced"},
        {"grid": (6, 6)},
    ),
    Figure(
        "ordered-pattern",
        "Fig. ordered-pattern, §8",
        "A finite piece of a conceptually periodic complex (a square grid with alternating "
        "diagonals): close to periodic, 8- and 16-fold rosettes.",
        "render",
        {"complex": "square", "grid": (12, 12), "style": "interlaced"},
        {"grid": (7, 7)},
    ),
    Figure(
        "periodic-torus",
        "Fig. periodic-pattern-complex (d), §6",
        "A triangulation of the torus packs in the flat torus: a truly periodic pattern, "
        "several periods shown.",
        "render",
        {
            "complex": "torus-random",
            "points": 40,
            "seed": 5,
            "periods": (2, 2),
            "style": "interlaced",
        },
        {"points": 24},
    ),
    Figure(
        "web",
        "Fig. high-order (b), §8",
        "The web-like sub-complex: a 24-fold centrepiece held by rings of as many circles, "
        "the rosettes growing outward like the threads of a web.",
        "render",
        {"complex": "web", "order": 24, "rings": 6, "style": "interlaced"},
        {"order": 16, "rings": 5},
    ),
    Figure(
        "web-composition",
        "Fig. high-order (c), §8",
        "A composition with two instances of the web-like sub-complex (--centre X,Y:ORDER:web), "
        "24- and 32-fold, in a blue-noise field.",
        "render",
        {
            "points": 400,
            "seed": 3,
            "centres": ("0.3,0.35:24:web", "0.72,0.62:32:web"),
            "style": "interlaced",
        },
        {},  # fewer points would leave the webs too little room
    ),
    Figure(
        "tuned-centrepiece",
        "Fig. high-order (a), §8",
        "A 16-fold centrepiece among rings of 12-fold rosettes, tuned by hand as the paper's "
        "(its polygon scaled by τ = 0.96, its star's inner circle α = 0.75) and coloured.",
        "tuned",
        {"complex": TUNED_FILE, "style": "interlaced"},
        {},
    ),
    Figure(
        "colour-by-size",
        "Fig. colour-by-size (right), §8",
        "A generative design with random bowtie gadgets, filled and coloured by rosette order.",
        "render",
        {**_POINTS, "gadgets": (0.0, 0.3), "style": "filled", "color_by": "order"},
        _QUICK_POINTS,
    ),
)

#: the tuned figure's complex: a centre of degree 8 in rings of 8k points (k = 1 ... RINGS)
TUNED_RINGS, TUNED_QUICK_RINGS = 6, 4
#: the paper's tuning of its high-order rosette (§8), and a colour to tell it
TUNED = {"tau": 0.96, "alpha": 0.75, "color": "#8c1c24"}


def by_id(ids: list[str]) -> tuple[Figure, ...]:
    """The figures named (in the table's order); an unknown id raises KeyError naming it."""
    known = {f.id for f in FIGURES}
    for i in ids:
        if i not in known:
            raise KeyError(i)
    return tuple(f for f in FIGURES if f.id in ids)
