"""What every design offers, whatever its geometry: :class:`DesignProtocol`.

A design is a structure (what does not depend on τ and θ), its parameters and the coordinates
they give. :class:`~freeform.engine.design.planar.Design` (the plane, a flat torus, the Poincaré
disk) and :class:`~freeform.engine.design.sphere.SphereDesign` both satisfy the protocol; code that
must treat them differently asks a capability, never the type:

- ``is_globe``: every point is a unit vector (x, y, z) on the sphere: ``geometry.points3`` and
  ``segments3`` exist, ``strand_points()`` is (P, 3), ``segments`` is (K, 2, 3), and the design
  file is the 3D one; otherwise points are complex numbers (x + iy) and ``segments`` is (K, 4);
- ``periodic``: the design repeats under ``structure.packing.lattice`` (a flat torus, paper §6);
- ``geometry_kind``: "plane", "disk" (the Poincaré disk) or "sphere".

Structures carry ``is_globe`` and ``periodic`` too, for code that holds only a structure.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from freeform.engine.params import Params
from freeform.engine.quality.autotau import TauField

#: the values of ``geometry_kind``
GEOMETRY_KINDS = ("plane", "disk", "sphere")


@runtime_checkable
class DesignProtocol(Protocol):
    """The members every design has (see the module docstring for the capabilities).

    params      the parameters it was evaluated at
    structure   what does not depend on τ and θ (patch, motifs, strands, packing)
    geometry    the coordinates for these (τ, θ): the motif point table and its flags
    auto_tau    the optimised per-circle τ when ``params.tau_auto``, else None
    tuned_tau   (V,) the τ drawn when rosettes are tuned, else None
    """

    params: Params
    structure: Any
    geometry: Any
    auto_tau: TauField | None
    tuned_tau: np.ndarray | None

    @property
    def tau(self) -> float | np.ndarray:
        """The τ the design was evaluated with: one number, or (V,) per circle."""

    @property
    def tau_field(self) -> np.ndarray | None:
        """(V,) float64 per-circle τ, or None for one global τ."""

    @property
    def kept(self) -> np.ndarray:
        """(V,) bool: the circles drawn as rosettes."""

    @property
    def segments(self) -> np.ndarray:
        """The drawn motif segments: (K, 4) [x0, y0, x1, y1], or (K, 2, 3) unit vectors on a
        globe."""

    @property
    def broken_fillers(self) -> int:
        """How many fillers fall back (their strands bend)."""

    @property
    def periodic(self) -> bool:
        """Whether the design repeats under a lattice (a flat torus)."""

    @property
    def is_globe(self) -> bool:
        """Whether every point is a unit vector on the sphere."""

    @property
    def geometry_kind(self) -> str:
        """ "plane", "disk" or "sphere"."""

    def strand_points(self) -> np.ndarray:
        """(P,) complex, or (P, 3) on a globe: the strands' vertices (CSR by
        ``structure.strands.ptr``)."""

    def rosettes(self) -> list[dict]:
        """One entry per drawn rosette: its circle, order (number of star points), centre."""

    def polygons(self) -> list[dict]:
        """The drawn polygons of the patch (counter-clockwise), at this τ."""

    def strands(self) -> list[dict]:
        """The strands as the design file lists them: points, closed."""

    def crossings(self) -> list[dict]:
        """The crossings as the design file lists them: point, over, under."""

    def faces(self) -> list[dict]:
        """The faces of the strands' arrangement: points, kind, parity."""
