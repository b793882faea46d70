"""Design parameters as data: one definition feeds the engine, the command line, the design file
and the viewer's panel (label, range, unit and help live in the field metadata).

Angles are radians inside the engine and degrees at the edges; fields carry a unit suffix.

Metadata keys: ``label`` (panel), ``help`` (panel tooltip and ``--help``), ``lo``/``hi`` and
``open_range`` (the valid range), ``least`` (a smallest value inside an open range, below which
float64 geometry degenerates), ``unit``, ``choices``; for the command line, ``flag`` (its name
when not ``--`` + the field name without ``_deg``; None: no flag of its own) and ``word`` (a
word the flag also takes, naming the bool field it sets, as ``--tau auto``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, fields, replace

from freeform.engine.errors import ParameterError, not_one_of, show

#: the geometries packed in the Poincaré disk: motifs built hyperbolically, or in the plane's way
DISK_GEOMETRIES = ("disk", "disk-euclidean")


def _param(default, label, help, lo=None, hi=None, unit="", open_range=True, choices=None, **cli):
    return field(
        default=default,
        metadata=dict(
            label=label,
            help=help,
            lo=lo,
            hi=hi,
            unit=unit,
            open_range=open_range,
            choices=choices,
            **cli,
        ),
    )


@dataclass(frozen=True)
class Params:
    """What shapes a design once the complex is fixed; a bad value is refused when the record
    is made (a ``ParameterError`` naming the field).

    tau       scale of each cyclic polygon in its circle, in (0, 1) (0.8)
    tau_auto  choose τ per cyclic polygon, starting from ``tau`` (False)
    theta_deg contact angle in degrees, in (0, 90) (72)
    layers    circles closer than this to the boundary are not rosettes, 1 to 50 (2)
    solver    circle packing solver: "newton" or "cs" (Collins–Stephenson)
    boundary  "formula" (the paper's boundary radii) or "shape" (keep the drawing's outline)
    geometry  "plane", "disk" (the Poincaré disk's maximal packing, motifs in hyperbolic
              geometry) or "disk-euclidean" (that packing, the plane's construction)
    """

    # the range over which every design is drawn whole (a sweep of τ and θ checks it, paper
    # §4.4): below τ 0.5 the fillers between small polygons turn too sharp for PIC and many
    # fall back (88 of about 1,000 at τ 0.3 on the default design); above 0.95 the polygons
    # nearly touch at every tangency (per-circle tuning may still go to 0.99: pattern/tuning.py)
    tau: float = _param(
        0.8,
        "τ (scale)",
        "scale of each cyclic polygon inside its circle",
        0.5,
        0.95,
        word=("auto", "tau_auto", "choose τ per polygon"),
    )
    # quality branch: per-polygon τ (`--tau auto`, design file params.tau "auto"); τ above is
    # then the optimisation's start (freeform.engine.quality.autotau)
    tau_auto: bool = _param(
        False,
        "auto τ",
        "choose τ per cyclic polygon to make the fillers regular (starts from τ)",
        choices=(False, True),
        flag=None,
    )
    # the wheel star joins midpoints two apart: its lines meet inside an n-gon only for
    # θ > π/n, and the lowest order is 5 (a bowtie's odd rosettes, paper §5): θ > 36°
    theta_deg: float = _param(
        72.0,
        "θ (contact angle)",
        "angle between a motif line and the polygon edge it leaves",
        36.0,
        90.0,
        "°",
        least=1e-6,
    )
    layers: int = _param(
        2, "layers", "drop circles closer than this to the boundary", 1, 50, open_range=False
    )
    solver: str = _param("newton", "solver", "circle packing solver", choices=("newton", "cs"))
    # boundary radii by the paper's formula, or boundary angle sums from the drawing
    # (engine/packing/shape.py); region and points designs default to shape (cli/args.py)
    boundary: str = _param(
        "formula",
        "boundary",
        "packing boundary: the paper's radii (formula), or angle sums from the complex's own "
        "drawing so the packing keeps its shape (shape; the default for regions and points)",
        choices=("formula", "shape"),
    )
    geometry: str = _param(
        "plane",
        "geometry",
        "where the circles are packed: the plane, or the Poincaré disk (the maximal packing: "
        "boundary circles touch the unit circle and rosettes shrink toward the rim; the motifs "
        "built in hyperbolic geometry and drawn along geodesics; disk-euclidean: the same "
        "packing with the plane's construction inside each circle's Euclidean image)",
        choices=("plane", *DISK_GEOMETRIES),
    )

    def __post_init__(self) -> None:
        validate(self)  # a bad value is refused here, naming the parameter

    @property
    def theta(self) -> float:
        """θ in radians (the engine's unit; ``theta_deg`` at the edges)."""
        return math.radians(self.theta_deg)

    def with_(self, **changes) -> Params:
        """These parameters with ``changes`` (validated: a ParameterError names the field)."""
        return replace(self, **changes)


def flag_name(name: str, metadata) -> str | None:
    """The command-line flag of a field: ``--tau``, ``--theta`` (units dropped), or None."""
    if "flag" in metadata:
        return metadata["flag"]
    return "--" + name.removesuffix("_deg").replace("_", "-")


def validate(p: Params, name: Callable[[str], str] | None = None) -> Params:
    """Check every field against its metadata; raise ParameterError naming the parameter as
    ``name(field)`` says (the field's name by default; ``design.json: params.tau`` for a file,
    the flag on the command line)."""
    for f in fields(p):
        problem = field_problem(f, getattr(p, f.name))
        if problem is not None:
            e = ParameterError.about(f.name, problem)
            raise e.named(name) if name else e
    return p


def field_problem(f, value) -> str | None:
    """What is wrong with ``value`` for the field ``f``, as the text after its name (``" must
    be …"``, ``": … is not one of …"``), or None."""
    meta = f.metadata
    if meta.get("choices"):
        # of the same type: 0 is not False, 1.0 is not a solver
        if not any(type(value) is type(c) and value == c for c in meta["choices"]):
            return not_one_of(value, meta["choices"])
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return f": {show(value)} is not a number"
    if isinstance(value, float) and not math.isfinite(value):
        return f": {show(value)} is not a finite number"
    if f.type in (int, "int") and not isinstance(value, int):
        return f" must be an integer (got {show(value)})"
    lo, hi, unit = meta["lo"], meta["hi"], meta["unit"]
    if meta["open_range"]:
        ok, rng = lo < value < hi, f"strictly between {lo:g} and {hi:g}"
    else:
        ok, rng = lo <= value <= hi, f"between {lo:g} and {hi:g}"
    if not ok:
        return f" must be {rng}{unit} (got {_num(value)})"
    least = meta.get("least")
    if least is not None and not (lo + least <= value <= hi - least):
        return (
            f" must be between {lo + least:.10g} and {hi - least:.10g}{unit} "
            f"(got {_num(value)}): closer to {lo:g} or {hi:g} the geometry degenerates"
        )
    return None


def inner_range(name: str) -> tuple[float, float]:
    """The closed range just inside a number field's open range where the viewer's keys,
    knobs and remote control stop: one round step in from each end (the power of ten at or
    below a thousandth of the range).

    >>> inner_range("tau"), inner_range("theta_deg")
    ((0.5001, 0.9499), (36.01, 89.99))
    """
    meta = {f.name: f.metadata for f in fields(Params)}[name]
    lo, hi = float(meta["lo"]), float(meta["hi"])
    step = 10.0 ** math.floor(math.log10(1e-3 * (hi - lo)))
    return round(lo + step, 12), round(hi - step, 12)


def _num(v) -> str:
    if isinstance(v, int) and abs(v) > 10**15:
        return show(v, 40)
    return f"{v:.12g}"
