"""Circle packing in the plane (paper §4.2): the entry point for planar and torus complexes.

A planar complex gets the paper's boundary radii and interior angle sums of 2π
(:mod:`freeform.engine.packing.radii`: Newton on log-radii, or Collins–Stephenson as the
reference), then a breadth-first layout (:mod:`freeform.engine.packing.layout`), turned to stand
the way the complex was drawn. A torus complex is packed in a flat torus
(:mod:`freeform.engine.packing.torus`, paper §6).
"""

from __future__ import annotations

from freeform.engine.complex.triangulation import Complex
from freeform.engine.packing.layout import Packing, align_to, finite_packing, layout
from freeform.engine.packing.radii import angle_error, solve_radii
from freeform.engine.packing.symmetry import symmetrised
from freeform.engine.packing.torus import pack_torus


def pack(cx: Complex, solver: str = "newton") -> Packing:
    """Solve radii and lay out the circles of a complex (planar, or a torus: pack_torus; the
    maximal packing in the unit disk is .disk.pack_disk)."""
    if cx.torus:
        return pack_torus(cx, solver)
    topo = cx.topology
    r, iters = solve_radii(topo, solver)
    err = angle_error(r, topo)
    z = layout(topo, r)
    if cx.drawing is not None:  # normalised: only the drawing's orientation matters
        z = align_to(z, cx.drawing)
    if cx.symmetry is not None:
        r, z = symmetrised(cx.symmetry, r, z)
    return finite_packing(topo, r, z, err, solver, iters)
