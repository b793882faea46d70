"""The pattern stages in the hyperbolic plane: points on the hyperboloid, lines along geodesics.

A disk design's circles are packed in the Poincaré disk (``engine.packing.disk``); each is a
hyperbolic circle too, with its own hyperbolic centre and radius. The planar combinatorial tables
(patch, motifs, strands) are built unchanged from the Euclidean images of the circles; only the
coordinates differ, as on the sphere (``engine.pattern.sphere``). ``lorentz`` holds the
hyperboloid model and the maps to the Poincaré, Klein, half-plane and band pictures; ``patch``
scales the polygons by τ along geodesics from the hyperbolic centres; ``motifs`` places the
hyperbolic wheel stars and solves the fillers' apexes in Klein charts; ``geodesics`` subdivides
the drawn segments along their geodesics for the pictures. docs/hyperbolic.md says what is
measured where, and the doubts.
"""
