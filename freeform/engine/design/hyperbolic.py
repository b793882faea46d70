"""The disk design's coordinates in the hyperbolic plane (``engine.pattern.hyperbolic``).

A structure packed in the Poincaré disk keeps the planar combinatorics (built from the Euclidean
images of its circles); :func:`hyperbolic_geometry` evaluates its motifs with the hyperbolic
construction instead of the Euclidean one. Its per-structure tables (the hyperbolic patch, the
fillers' Klein charts) are made on first use and kept on ``structure.derived``.
"""

from __future__ import annotations

from freeform.engine.pattern.hyperbolic.motifs import (
    HyperbolicTables,
    evaluate_hyperbolic_motifs,
    hyperbolic_tables,
    supports,
)
from freeform.engine.pattern.hyperbolic.patch import HyperbolicPatch, build_hyperbolic_patch
from freeform.engine.pattern.motifs import MotifGeometry


def hyperbolic_parts(structure) -> tuple[HyperbolicPatch, HyperbolicTables] | None:
    """The structure's hyperbolic patch and tables, or None where the construction does not
    apply (not a disk packing; gadgets or bowtie barrels, which only the plane's construction
    draws)."""

    def make():
        s = structure
        if s.packing.geometry != "disk" or not s.complex.gadgets.empty or not supports(s.motifs):
            return None
        pk = s.packing
        hp = build_hyperbolic_patch(s.patch, len(s.complex.topology.flower), pk.z, pk.radii)
        return hp, hyperbolic_tables(hp, s.motifs, s.tau)

    return structure.derived.get(("hyperbolic", "parts"), make)


def hyperbolic_geometry(structure, tau, theta: float) -> MotifGeometry | None:
    """The motif coordinates (Poincaré-disk points) for τ (scalar or (V,)) and θ (radians), or
    None where :func:`hyperbolic_parts` does not apply."""
    parts = hyperbolic_parts(structure)
    if parts is None:
        return None
    hp, tables = parts
    return evaluate_hyperbolic_motifs(hp, structure.motifs, tables, tau, float(theta))
