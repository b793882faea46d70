"""The circle packing (paper §4.2): radii whose angle sums close, then centres.

``plane`` packs a planar or torus complex: ``radii`` solves the Euclidean radii (Newton on
log-radii, or Collins–Stephenson as the reference), ``layout`` lays the circles out and holds the
:class:`~.layout.Packing` record, ``torus`` packs a torus complex in a flat torus and holds its
lattice arithmetic (paper §6). ``shape`` packs with boundary angle sums taken from the drawing,
so the packing keeps its outline; ``disk`` is the maximal packing in the Poincaré disk and
``polish`` refines its layout; ``sphere`` packs a triangulated sphere. ``newton`` is the one
damped Newton every packing solves with, ``spd`` solves the sparse symmetric Laplacian systems
of its steps, and ``settle`` fits a layout to all its edges at once.
"""
