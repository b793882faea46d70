"""Design parameters as data: one definition feeds the engine, the command line, the design file
and the viewer's panel (label, range, unit and help live in the field metadata).

Angles are radians inside the engine and degrees at the edges; fields carry a unit suffix.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

from .errors import ParameterError


def _param(default, label, help, lo=None, hi=None, unit="", open_range=True, choices=None):
    return field(
        default=default,
        metadata=dict(
            label=label, help=help, lo=lo, hi=hi, unit=unit, open_range=open_range, choices=choices
        ),
    )


@dataclass(frozen=True)
class Params:
    """What shapes a design once the complex is fixed."""

    tau: float = _param(
        0.8, "τ (scale)", "scale of each cyclic polygon inside its circle", 0.0, 1.0
    )
    # quality branch: per-polygon τ (`--tau auto`, design file params.tau "auto"); τ above is
    # then the optimisation's start (freeform.engine.autotau)
    tau_auto: bool = _param(
        False,
        "auto τ",
        "choose τ per cyclic polygon to make the fillers regular (starts from τ)",
        choices=(False, True),
    )
    theta_deg: float = _param(
        72.0,
        "θ (contact angle)",
        "angle between a motif line and the polygon edge it leaves",
        0.0,
        90.0,
        "°",
    )
    layers: int = _param(
        2, "layers", "drop circles closer than this to the boundary", 1, 50, open_range=False
    )
    solver: str = _param("newton", "solver", "circle packing solver", choices=("newton", "cs"))
    geometry: str = _param(
        "plane",
        "geometry",
        "where the circles are packed: the plane, or the Poincaré disk (the maximal packing: "
        "boundary circles touch the unit circle and rosettes shrink toward the rim)",
        choices=("plane", "disk"),
    )

    @property
    def theta(self) -> float:
        return math.radians(self.theta_deg)

    def with_(self, **changes) -> Params:
        return validate(replace(self, **changes))


def validate(p: Params) -> Params:
    """Check every field against its metadata; raise ParameterError naming the parameter."""
    for f in fields(p):
        meta, value = f.metadata, getattr(p, f.name)
        flag = "--" + f.name.replace("_deg", "").replace("_", "-")
        if meta.get("choices"):
            if value not in meta["choices"]:
                names = ", ".join(map(str, meta["choices"]))
                raise ParameterError(f"{flag}: {value!r} is not one of {names}")
            continue
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not number or not math.isfinite(value):
            raise ParameterError(f"{flag}: {value!r} is not a finite number")
        lo, hi = meta["lo"], meta["hi"]
        if meta["open_range"]:
            ok = lo < value < hi
            rng = f"strictly between {lo:g} and {hi:g}"
        else:
            ok = lo <= value <= hi
            rng = f"between {lo:g} and {hi:g}"
        if not ok:
            raise ParameterError(f"{flag} must be {rng}{meta['unit']} (got {value:g})")
    if not isinstance(p.layers, int):
        raise ParameterError(f"--layers must be an integer (got {p.layers!r})")
    return p
