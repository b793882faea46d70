"""The circle packing (paper §4.2): radii whose angle sums close, then centres.

``plane`` packs a disk complex in the plane (Newton on log-radii, or Collins–Stephenson as the
reference) and a torus complex in a flat torus (paper §6), and lays the circles out; ``shape``
packs with boundary angle sums taken from the drawing, so the packing keeps its outline;
``disk`` is the maximal packing in the Poincaré disk and ``polish`` refines its layout;
``sphere`` packs a triangulated sphere. ``spd`` solves the sparse symmetric Laplacian systems
that every Newton step needs and ``settle`` fits a layout to all its edges at once.
"""
